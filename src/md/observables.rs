//! What the molecular dynamics measures: each block's sums, and the estimates with errors.
//!
//! The run samples its state at equal steps of τ = ∫v_rms dt (`sample`), where v_rms =
//! ⟨v²⟩^½ of the fluid at that moment. All sampled quantities are ratios free of the
//! temperature's scale, in the scaled variables c = v/v_rms of the paper's model:
//!
//! - φ = v0²/⟨v²⟩ for each impurity (c0², the paper's (2.1) without the average): φ̄ = ⟨φ⟩ over
//!   impurities and samples, its width and the histogram P(φ). Equipartition (elastic, any α0 =
//!   1 system) is m0⟨v0²⟩ = m⟨v²⟩, i.e. φ̄ = m/m0 = h/(1 − h), less the recoil of a box at
//!   zero total momentum ([`super::Config::equipartition`]);
//! - the fluid's a2 = (3/5)⟨v⁴⟩/⟨v²⟩² − 1 (the Sonine coefficient; each sample's ratio over
//!   the N fluid particles, averaged);
//! - ⟨|v|⟩/v_rms, and the mean relative speeds ⟨|v1 − v2|⟩/v_rms of fluid pairs (particles j,
//!   j + N/2: far apart in space, as the particles are numbered in the order of their cells) and ⟨|v0 − v1|⟩/v_rms of impurity–fluid pairs (each impurity with 64 fluid particles
//!   spread over the index range), which turn collision counts into contact values (below);
//! - the homogeneity of the fluid: the longest modes k = 2π/L along the three axes, density
//!   |Σ_j e^{ik x_j} + ĥ Σ_0 e^{ik x_0}|²/N (the structure factor S(k), ≤ 1 for a homogeneous
//!   hard-sphere fluid; each impurity at x_0 fills the hole it makes in the fluid, ĥ = n (4π/3)
//!   σ̄³ · 3(sin y − y cos y)/y³ at y = kσ̄, so that a wide impurity's hole is not a cluster)
//!   and
//!   the transverse momentum |Σ_j v_⊥j e^{ik x_j}|²/(N⟨v_⊥²⟩) (exactly 1 at equilibrium for any
//!   density); the HCS is unstable to shear and clustering in boxes above a critical size, where
//!   these grow with N. They change on the hydrodynamic time scale (many collisions per
//!   particle), so they are taken at every [`MODE_STRIDE`]th sample of a block (its first, then
//!   every [`MODE_STRIDE`]th: ⌈samples/[`MODE_STRIDE`]⌉ of them);
//! - the impurities' kinetic energy over the fluid's.
//!
//! Between samples the block counts fluid–fluid and impurity–fluid collisions, the fluid's
//! fractional energy loss Σ ΔE/E in fluid–fluid collisions (the integral of the cooling rate ξ of
//! (2.2), ξ = −∂_t ln⟨v²⟩), its gain from the impurities, and the elapsed τ. Then (rates per
//! unit τ are rates per unit t over v_rms, n the fluid's number density, σ̄ = (σ + σ0)/2):
//!
//! ```text
//! ξ/v_rms      = −Σ(ΔE/E)_ff / τ
//! g            = (2 C_ff/(N τ)) / (n π σ² ⟨|v1 − v2|⟩/v_rms)      (Enskog: ν = n π σ² g ⟨|v1 − v2|⟩)
//! g0           = (C_if/(K τ)) / (n π σ̄² ⟨|v0 − v1|⟩/v_rms)
//! ν_c/v_rms    = (8/3) h n π σ̄² g0 ⟨|v|⟩/v_rms                    (2.3)
//! ξ*           = ξ/ν_c,   s = (ν_c/v_rms) τ                        (2.5)
//! ```
//!
//! A block is inhomogeneous when the mean of either mode over its samples exceeds
//! [`HOMOGENEITY_LIMIT`], or when its collisions per unit τ exceed [`HOMOGENEITY_LIMIT`] times
//! the Enskog rate of a homogeneous fluid ([`Config::collision_rate`]): collisions that come
//! ever faster, so that time and τ stop advancing and the block may hold no sample to measure
//! the modes on (inelastic collapse, seen at α ≤ 0.1 with N = 200 and 1000; a jammed start at
//! the start lattice's densest density). In each replica the blocks from the first
//! inhomogeneous one on are left out of every estimate (the HCS does not come back once it
//! clusters), and the output says so. Errors are delete-one-block jackknife errors
//! ([`crate::jackknife`]) over the blocks kept, of all replicas; blocks in time of one replica
//! are treated as independent, which holds when a block is long against the slowest relaxation
//! time (the impurity's, of order one unit of s).
//!
//! A run is stationary when φ̄ over the later half of each replica's kept blocks agrees with φ̄
//! over the earlier half within [`STATIONARITY_Z`] jackknife errors of their difference, the
//! test `hcs mc` applies to the halves of its window: an impurity that had not relaxed by the
//! end of the warm-up leaves a drift, and a φ̄ that is biased by it.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use super::Config;
use super::events::{dot, sub};
use super::pages::Arrays;
use super::system::System;
use crate::monte_carlo::observables::STATIONARITY_Z;
use crate::shard::{SLACK, hist_sum_range};

/// The fluid an impurity keeps out of the density mode at wave number `k` (module docs): n (4π/3)
/// σ̄³ F(kσ̄), F(y) = 3(sin y − y cos y)/y³ (the sphere's form factor), by its series 1 − y²/10 +
/// y⁴/280 below y = 0.1 (error below y⁶/15120 < 1e-10, where the difference loses digits).
fn hole(p: &super::system::Physics, k: f64) -> f64 {
    let sigma_bar = 0.5 * (1.0 + p.sigma0);
    let y = k * sigma_bar;
    let form = if y < 0.1 {
        1.0 - y * y / 10.0 + y.powi(4) / 280.0
    } else {
        3.0 * (y.sin() - y * y.cos()) / y.powi(3)
    };
    let n = p.fluid as f64 / p.side.powi(3);
    n * 4.0 / 3.0 * std::f64::consts::PI * sigma_bar.powi(3) * form
}

/// The mean longest-mode amplitude (density or transverse momentum, over its homogeneous
/// value) above which a block is inhomogeneous. For a homogeneous state the per-sample values
/// are sums of a few exponential variates of mean ≤ 1: a block mean of 5 from chance alone has
/// probability below 10⁻⁴ even for a block of one sample.
pub(crate) const HOMOGENEITY_LIMIT: f64 = 5.0;

/// The impurities' energy over the fluid's above which they are not a small perturbation of it
/// and the run says so: at 0.016 (α = 0.9, m0/m = 10, K/N = 0.01) φ̄ is within its 2.6 % error
/// of the Monte Carlo's, at 0.074 (α = 0.9, m0/m = 44, K/N = 10⁻³) 25 % below it (README).
pub(crate) const ENERGY_FRACTION_SMALL: f64 = 0.05;

/// The longest modes are taken at every this many samples (module docs): between two of them
/// each fluid particle collides about this many times.
pub(crate) const MODE_STRIDE: u64 = 4;

/// Fluid particles each impurity's relative speed is averaged over, per sample.
const PARTNERS: usize = 64;

/// sin θ and cos θ from a table at the [`PHASES`] angles a_j ≈ 2πj/[`PHASES`] and the Taylor
/// series of the remainder y = θ − a_j − 2π·turns, |y| ≲ π/[`PHASES`] (sin to y⁷, cos to y⁸: the
/// first terms left out are below 10⁻¹⁷), combined by the addition theorem: fewer instructions
/// than the library's `sin_cos`, for the 3N phases of every mode sample. Within 2 ulp of 1 of
/// `sin_cos` for θ ∈ [−π, 3π] (the phases kx of positions within half a box of it; tested).
/// Below −2π it falls back to `sin_cos`.
struct Phases {
    /// (sin, cos) at a_j = j · `step`.
    table: [(f64, f64); PHASES],
    /// 2π/[`PHASES`] rounded to 47 fractional bits, so that j · `step` is exact for |j| < 2⁹.
    step: f64,
    /// 2π − [`PHASES`] · `step`, to double precision.
    turn_lo: f64,
}

/// Angles in the table of [`Phases`].
const PHASES: usize = 64;

impl Phases {
    fn new() -> Self {
        let per = PHASES as f64;
        let step = (TAU / per * 2f64.powi(47)).floor() / 2f64.powi(47);
        Self {
            table: std::array::from_fn(|j| (step * j as f64).sin_cos()),
            step,
            // TAU − 64 · step is exact (Sterbenz); 2π − TAU = 2.449…·10⁻¹⁶.
            turn_lo: (TAU - per * step) + 2.449_293_598_294_706_4e-16,
        }
    }

    #[inline(always)]
    fn sin_cos(&self, theta: f64) -> (f64, f64) {
        let per = PHASES as f64;
        let q = theta * (per / TAU);
        // Also NaN, which the library's sin_cos turns into NaN.
        if q.is_nan() || q <= -per {
            return theta.sin_cos();
        }
        // k = ⌊q + ½⌋ + PHASES, by truncation of a positive number (saturating far above);
        // j = k − PHASES = PHASES · turns + the table's index.
        let k = (q + per + 0.5) as u64;
        let turns = (k / PHASES as u64) as f64 - 1.0;
        // θ − j·step is exact (j·step is, and is within a factor 2 of θ).
        let y = (theta - (k as f64 - per) * self.step) - turns * self.turn_lo;
        let y2 = y * y;
        let sin_y = y * (1.0 - y2 / 6.0 * (1.0 - y2 / 20.0 * (1.0 - y2 / 42.0)));
        // cos y − 1, so that the sums below add small corrections to the table's values.
        let cos_y1 = -y2 / 2.0 * (1.0 - y2 / 12.0 * (1.0 - y2 / 30.0 * (1.0 - y2 / 56.0)));
        let (s0, c0) = self.table[k as usize % PHASES];
        (
            s0 + (s0 * cos_y1 + c0 * sin_y),
            c0 + (c0 * cos_y1 - s0 * sin_y),
        )
    }
}

/// The sums of one block of one replica.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlockTally {
    /// The block's index over the run: replica · blocks + block.
    pub(crate) index: usize,
    /// Samples of the state.
    pub(crate) samples: u64,
    /// Impurity samples (samples · K).
    pub(crate) impurity_samples: u64,
    /// Σ φ over impurity samples.
    pub(crate) phi: f64,
    /// Σ φ².
    pub(crate) phi_sq: f64,
    /// Counts of φ in the bins [i w, (i+1) w).
    pub(crate) hist: Vec<u64>,
    /// Impurity samples beyond the last bin.
    pub(crate) hist_overflow: u64,
    /// Σ over samples of ⟨v⁴⟩/⟨v²⟩² of the fluid.
    pub(crate) fourth: f64,
    /// Σ over samples of ⟨|v|⟩/v_rms.
    pub(crate) speed: f64,
    /// Σ over samples of ⟨|v1 − v2|⟩/v_rms (fluid pairs).
    pub(crate) relative_fluid: f64,
    /// Σ over samples of ⟨|v0 − v1|⟩/v_rms (impurity–fluid pairs).
    pub(crate) relative_impurity: f64,
    /// Σ over the mode samples (module docs) of the density mode.
    pub(crate) density_mode: f64,
    /// Σ over the mode samples of the transverse momentum mode.
    pub(crate) shear_mode: f64,
    /// Σ over samples of the impurities' kinetic energy over the fluid's.
    pub(crate) energy_fraction: f64,
    /// ∫ v_rms dt over the block.
    pub(crate) tau: f64,
    /// Fluid–fluid collisions.
    pub(crate) fluid_collisions: u64,
    /// Impurity–fluid collisions.
    pub(crate) impurity_collisions: u64,
    /// Σ ΔE/E of the fluid in fluid–fluid collisions.
    pub(crate) fluid_loss: f64,
    /// Σ ΔE/E of the fluid in impurity–fluid collisions.
    pub(crate) impurity_exchange: f64,
}

/// The number of scalar sums before the histogram in [`BlockTally::flat`].
const SCALARS: usize = 17;

impl BlockTally {
    /// An empty block with `bins` histogram bins.
    pub(crate) fn new(index: usize, bins: usize) -> Self {
        Self {
            index,
            samples: 0,
            impurity_samples: 0,
            phi: 0.0,
            phi_sq: 0.0,
            hist: vec![0; bins],
            hist_overflow: 0,
            fourth: 0.0,
            speed: 0.0,
            relative_fluid: 0.0,
            relative_impurity: 0.0,
            density_mode: 0.0,
            shear_mode: 0.0,
            energy_fraction: 0.0,
            tau: 0.0,
            fluid_collisions: 0,
            impurity_collisions: 0,
            fluid_loss: 0.0,
            impurity_exchange: 0.0,
        }
    }

    /// Adds a sample of `sys`'s state, φ into bins of width `bin_width`.
    pub(crate) fn sample<A: Arrays>(&mut self, sys: &System<A>, bin_width: f64) {
        let p = *sys.physics();
        let (n, k) = (p.fluid, p.impurities);
        let v = |i| sys.velocity(i);
        let (mut s1, mut s2, mut s4) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let v2 = dot(v(i), v(i));
            s1 += v2.sqrt();
            s2 += v2;
            s4 += v2 * v2;
        }
        let nf = n as f64;
        let mean2 = s2 / nf;
        let v_rms = mean2.sqrt();
        let modes = self.samples.is_multiple_of(MODE_STRIDE);
        self.samples += 1;
        self.fourth += s4 / nf / (mean2 * mean2);
        self.speed += s1 / nf / v_rms;
        let pairs = n / 2;
        let rel: f64 = (0..pairs)
            .map(|j| {
                let d = sub(v(j), v(j + pairs));
                dot(d, d).sqrt()
            })
            .sum();
        self.relative_fluid += rel / pairs.max(1) as f64 / v_rms;
        let partners = PARTNERS.min(n);
        let mut rel0 = 0.0;
        let mut e0 = 0.0;
        for v0 in (n..n + k).map(v) {
            let phi = dot(v0, v0) / mean2;
            e0 += p.mass0 * dot(v0, v0);
            self.impurity_samples += 1;
            self.phi += phi;
            self.phi_sq += phi * phi;
            // φ ≥ 0 and finite: the cast is exact for the in-range bins.
            match self.hist.get_mut((phi / bin_width) as usize) {
                Some(c) => *c += 1,
                None => self.hist_overflow += 1,
            }
            for q in 0..partners {
                let d = sub(v0, v(q * n / partners));
                rel0 += dot(d, d).sqrt();
            }
        }
        if k > 0 {
            self.relative_impurity += rel0 / (k * partners) as f64 / v_rms;
        }
        self.energy_fraction += e0 / s2;
        if modes {
            self.sample_modes(sys, s2);
        }
    }

    /// Adds a sample of the longest modes (module docs); `s2` = Σ_fluid v².
    fn sample_modes<A: Arrays>(&mut self, sys: &System<A>, s2: f64) {
        let n = sys.physics().fluid;
        let nf = n as f64;
        let wave = TAU / sys.physics().side;
        let phases = Phases::new();
        // Per axis: Σ e^{ik x}, and Σ v_b e^{ik x} for each velocity component b.
        let (mut c, mut s) = ([0.0; 3], [0.0; 3]);
        let (mut cv, mut sv) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        for i in 0..n {
            let (vi, ri) = (sys.velocity(i), sys.position(i));
            for axis in 0..3 {
                let (sin, cos) = phases.sin_cos(wave * ri[axis]);
                c[axis] += cos;
                s[axis] += sin;
                for b in 0..3 {
                    cv[axis][b] += vi[b] * cos;
                    sv[axis][b] += vi[b] * sin;
                }
            }
        }
        let hole = hole(sys.physics(), wave);
        for i in n..n + sys.physics().impurities {
            let ri = sys.position(i);
            for axis in 0..3 {
                let (sin, cos) = phases.sin_cos(wave * ri[axis]);
                c[axis] += hole * cos;
                s[axis] += hole * sin;
            }
        }
        let (mut density, mut shear) = (0.0, 0.0);
        for axis in 0..3 {
            density += (c[axis] * c[axis] + s[axis] * s[axis]) / nf;
            for b in (0..3).filter(|&b| b != axis) {
                let (cv, sv) = (cv[axis][b], sv[axis][b]);
                shear += (cv * cv + sv * sv) / (s2 / 3.0);
            }
        }
        self.density_mode += density / 3.0;
        self.shear_mode += shear / 6.0;
    }

    /// Adds the counters of the block's stretch.
    pub(crate) fn add_counts(&mut self, c: &super::system::Counts) {
        self.tau += c.tau;
        self.fluid_collisions += c.fluid;
        self.impurity_collisions += c.impurity;
        self.fluid_loss += c.fluid_loss;
        self.impurity_exchange += c.impurity_exchange;
    }

    /// What is wrong with this block as the block `name` of a run of `config`, as a sentence
    /// naming it and the field: another histogram length; impurity samples other than samples ×
    /// impurities; a histogram that does not count each impurity sample once; a negative sum of
    /// non-negative terms, or a positive fluid_loss (each term ΔE/E ≤ 0); collisions other
    /// than the block's share of the run's ([`Config::block_collisions`]); samples other than
    /// its τ allows, within one of τ/[`Config::sample_step`]; or sums that their terms' bounds
    /// rule out: Σφ outside what the histogram allows ([`hist_sum_range`]), Σφ² outside
    /// [(Σφ)²/n, (Σφ)²] (Cauchy–Schwarz over the n impurity samples, and φ ≥ 0), fourth below
    /// samples (each ⟨v⁴⟩/⟨v²⟩² ≥ 1), speed above samples (each ⟨|v|⟩/v_rms ≤ 1), or an
    /// energy_fraction other than (m0/m)/N · Σφ (each sample's K0/K is (m0/m)/N times its
    /// Σφ). `None` when it fits; sums that agree in exact arithmetic may differ by [`SLACK`].
    pub(crate) fn misfit(&self, name: &str, config: &Config) -> Option<String> {
        let bins = config.hist_bins();
        let impurities = config.impurities() as u64;
        if self.hist.len() != bins {
            return Some(format!(
                "{name}'s hist has {} values, its config asks for {bins}",
                self.hist.len()
            ));
        }
        let samples = u128::from(self.samples) * u128::from(impurities);
        if u128::from(self.impurity_samples) != samples {
            return Some(format!(
                "{name} has {} impurity_samples, its {} samples of {impurities} impurities make \
                 {samples}",
                self.impurity_samples, self.samples
            ));
        }
        let counted =
            self.hist.iter().map(|&c| u128::from(c)).sum::<u128>() + u128::from(self.hist_overflow);
        if counted != samples {
            return Some(format!(
                "{name}'s hist and hist_overflow count {counted} samples, its impurity_samples \
                 are {samples}"
            ));
        }
        let non_negative = [
            ("phi", self.phi),
            ("phi_sq", self.phi_sq),
            ("fourth", self.fourth),
            ("speed", self.speed),
            ("relative_fluid", self.relative_fluid),
            ("relative_impurity", self.relative_impurity),
            ("density_mode", self.density_mode),
            ("shear_mode", self.shear_mode),
            ("energy_fraction", self.energy_fraction),
            ("tau", self.tau),
        ];
        if let Some((field, x)) = non_negative.into_iter().find(|(_, x)| *x < 0.0) {
            return Some(format!(
                "{name}'s {field} is {x}, below 0 for a sum of non-negative terms"
            ));
        }
        if self.fluid_loss > 0.0 {
            return Some(format!(
                "{name}'s fluid_loss is {}, above 0 for a sum of energy losses",
                self.fluid_loss
            ));
        }
        let block = self.index % config.blocks().max(1);
        let runs = config.block_collisions(block);
        let collided = u128::from(self.fluid_collisions) + u128::from(self.impurity_collisions);
        if collided != u128::from(runs) {
            return Some(format!(
                "{name}'s fluid_collisions and impurity_collisions are {} and {}, {collided} in \
                 all, where its config runs {runs} collisions in it",
                self.fluid_collisions, self.impurity_collisions
            ));
        }
        let step = config.sample_step();
        let expected = self.tau / step;
        if (self.samples as f64 - expected).abs() > 1.0 + SLACK * expected {
            return Some(format!(
                "{name} has {} samples, where its tau of {} holds {expected} sample steps of {step}",
                self.samples, self.tau
            ));
        }
        let [lo, hi] = hist_sum_range(&self.hist, self.hist_overflow, config.bin_width());
        if !(lo..=hi).contains(&self.phi) {
            return Some(format!(
                "{name}'s phi is {}, outside the [{lo}, {hi}] that its hist allows",
                self.phi
            ));
        }
        let n = self.impurity_samples.max(1) as f64;
        let square = self.phi * self.phi;
        let (least, most) = (square / n * (1.0 - SLACK), square * (1.0 + SLACK));
        if !(least..=most).contains(&self.phi_sq) {
            return Some(format!(
                "{name}'s phi_sq is {}, outside the [(Σφ)²/n, (Σφ)²] = [{}, {square}] that its \
                 phi allows over {n} impurity samples",
                self.phi_sq,
                square / n
            ));
        }
        let count = self.samples as f64;
        if self.fourth < count * (1.0 - SLACK) {
            return Some(format!(
                "{name}'s fourth is {}, below its {count} samples (each ⟨v⁴⟩/⟨v²⟩² ≥ 1)",
                self.fourth
            ));
        }
        if self.speed > count * (1.0 + SLACK) {
            return Some(format!(
                "{name}'s speed is {}, above its {count} samples (each ⟨|v|⟩/v_rms ≤ 1)",
                self.speed
            ));
        }
        let physics = config.physics();
        let fraction = physics.mass0 / physics.fluid as f64 * self.phi;
        if (self.energy_fraction - fraction).abs() > SLACK * fraction {
            return Some(format!(
                "{name}'s energy_fraction is {}, where its phi makes (m0/m)/N · Σφ = {fraction}",
                self.energy_fraction
            ));
        }
        None
    }

    /// The sums as one vector (counts as f64, exact below 2⁵³), histogram last.
    fn flat(&self) -> Vec<f64> {
        let mut out = vec![
            self.samples as f64,
            self.impurity_samples as f64,
            self.phi,
            self.phi_sq,
            self.hist_overflow as f64,
            self.fourth,
            self.speed,
            self.relative_fluid,
            self.relative_impurity,
            self.density_mode,
            self.shear_mode,
            self.energy_fraction,
            self.tau,
            self.fluid_collisions as f64,
            self.impurity_collisions as f64,
            self.fluid_loss,
            self.impurity_exchange,
        ];
        debug_assert_eq!(out.len(), SCALARS);
        out.extend(self.hist.iter().map(|&c| c as f64));
        out
    }

    /// The block's mean density and transverse-momentum modes (0 without samples).
    pub(crate) fn modes(&self) -> (f64, f64) {
        let n = self.samples.div_ceil(MODE_STRIDE).max(1) as f64;
        (self.density_mode / n, self.shear_mode / n)
    }

    /// True when both modes, and the collisions per unit τ over `rate` (the homogeneous
    /// fluid's), are within [`HOMOGENEITY_LIMIT`] (module docs).
    pub(crate) fn is_homogeneous(&self, rate: f64) -> bool {
        let (d, s) = self.modes();
        let collisions = (self.fluid_collisions + self.impurity_collisions) as f64;
        d <= HOMOGENEITY_LIMIT
            && s <= HOMOGENEITY_LIMIT
            && collisions <= HOMOGENEITY_LIMIT * rate * self.tau
    }
}

/// The estimates of a run (module docs), with jackknife errors over the blocks kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// True when no block of any replica was inhomogeneous.
    pub homogeneous: bool,
    /// Blocks summed into the estimates (homogeneous, before any inhomogeneous one of their
    /// replica).
    pub(crate) blocks_kept: usize,
    /// Blocks present.
    pub(crate) blocks: usize,
    /// The largest block mean of the density mode (S(k) at k = 2π/L).
    pub density_mode_max: f64,
    /// The largest block mean of the transverse momentum mode.
    pub shear_mode_max: f64,
    /// Collisions in the blocks present (fluid–fluid + impurity–fluid; warm-up excluded).
    pub(crate) collisions: u64,
    /// Fluid–fluid collisions among them.
    pub(crate) fluid_collisions: u64,
    /// Impurity–fluid collisions among them.
    pub(crate) impurity_collisions: u64,
    /// φ̄ = ⟨v0²⟩/⟨v²⟩ (2.1); `None` when fewer than two blocks are kept.
    pub phi_mean: Option<f64>,
    pub phi_mean_err: Option<f64>,
    /// (⟨φ²⟩ − φ̄²)^½, the width of P(φ).
    pub phi_width: Option<f64>,
    pub phi_width_err: Option<f64>,
    /// φ̄ of the later half of each replica's kept blocks minus φ̄ of the earlier half (module
    /// docs), with its error.
    pub drift: Option<f64>,
    pub drift_err: Option<f64>,
    /// Whether the halves agree, |drift| ≤ [`STATIONARITY_Z`] drift_err (true when there is no
    /// drift to measure). A part written by a build before this field reads as true: a merge
    /// recomputes it from the blocks.
    #[serde(default = "no_drift_seen")]
    pub stationary: bool,
    /// The fluid's Sonine coefficient a2.
    pub a2: Option<f64>,
    pub a2_err: Option<f64>,
    /// The first-order Sonine a2 of the HCS at α (van Noije & Ernst), for comparison.
    pub a2_sonine: f64,
    /// Measured ξ* = ξ/ν_c.
    pub xi_measured: Option<f64>,
    pub xi_measured_err: Option<f64>,
    /// ξ* of (2.6) from α, h and the Enskog contact values g, g0 below.
    pub xi_theory: f64,
    /// h = (1 + α0)/2 · m/(m + m0) (2.3), fixed by the collision rule.
    pub h: f64,
    /// Cooling rate ξ σ/v_rms.
    pub(crate) cooling_rate: Option<f64>,
    pub(crate) cooling_rate_err: Option<f64>,
    /// ν_c σ/v_rms (2.3) from the measured g0 and ⟨|v|⟩.
    pub(crate) nu_c: Option<f64>,
    pub(crate) nu_c_err: Option<f64>,
    /// Measured fluid–fluid contact value g.
    pub g_measured: Option<f64>,
    pub g_measured_err: Option<f64>,
    /// Measured impurity–fluid contact value g0.
    pub g0_measured: Option<f64>,
    pub g0_measured_err: Option<f64>,
    /// Enskog (Carnahan–Starling) g at the packing fraction.
    pub g_theory: f64,
    /// Enskog (Boublík–Mansoori–Carnahan–Starling, infinite dilution) g0.
    pub g0_theory: f64,
    /// Impurities' kinetic energy over the fluid's.
    pub energy_fraction: Option<f64>,
    pub(crate) energy_fraction_err: Option<f64>,
    /// The fluid's energy change from impurity collisions over its loss in its own, ≥ 0 when the
    /// impurities heat it.
    pub(crate) impurity_heating: Option<f64>,
    /// The length of the blocks kept in s (2.5), per replica.
    pub s: Option<f64>,
    /// Histogram bin width of P(φ) (bins start at 0).
    pub hist_bin_width: f64,
    /// P(φ) on the bins.
    pub hist_density: Vec<f64>,
    pub hist_density_err: Vec<f64>,
    /// Fraction of samples beyond the last bin.
    pub(crate) hist_overflow: Option<f64>,
}

/// [`Summary::stationary`] of a part that does not say.
fn no_drift_seen() -> bool {
    true
}

/// Number of estimates before the histogram in `estimates`.
const ESTIMATES: usize = 13;

/// The sums after the scalars of [`BlockTally::flat`] that place a block in time
/// ([`Summary::new`]): its impurity samples and Σφ if it is in the earlier half of its
/// replica's kept blocks, then the same if it is in the later half (zeros in the other).
const HALVES: usize = 4;

/// The estimates from the flat sums `s` ([`BlockTally::flat`], with the [`HALVES`] after the
/// scalars) of `replicas` replicas.
fn estimates(s: &[f64], config: &Config, replicas: f64) -> Vec<f64> {
    let (samples, imp) = (s[0], s[1]);
    let phi = s[2] / imp;
    // clamp keeps the NaN of no samples (0/0), printed as null.
    let width = (s[3] / imp - phi * phi).clamp(0.0, f64::INFINITY).sqrt();
    let a2 = 0.6 * s[5] / samples - 1.0;
    let speed = s[6] / samples;
    let (rel_f, rel_i) = (s[7] / samples, s[8] / samples);
    let energy_fraction = s[11] / samples;
    let tau = s[12];
    let (cf, ci) = (s[13], s[14]);
    let (loss, exch) = (s[15], s[16]);
    let halves = &s[SCALARS..SCALARS + HALVES];
    let n = config.density();
    let nf = config.fluid() as f64;
    let k = config.impurities() as f64;
    let pi = std::f64::consts::PI;
    let sigma_bar = config.sigma_bar();
    let g = (2.0 * cf / (nf * tau)) / (n * pi * rel_f);
    let g0 = (ci / (k * tau)) / (n * pi * sigma_bar * sigma_bar * rel_i);
    let cooling = -loss / tau + 0.0;
    let nu_c = 8.0 / 3.0 * config.h() * n * pi * sigma_bar * sigma_bar * g0 * speed;
    let xi = cooling / nu_c;
    let heating = exch / -loss;
    let s_len = nu_c * tau / replicas;
    let mut out = vec![
        phi,
        width,
        a2,
        xi,
        cooling,
        nu_c,
        g,
        g0,
        energy_fraction,
        heating,
        s_len,
        s[4] / imp,
        halves[3] / halves[2] - halves[1] / halves[0],
    ];
    debug_assert_eq!(out.len(), ESTIMATES);
    let per_bin = 1.0 / (imp * config.bin_width());
    out.extend(s[SCALARS + HALVES..].iter().map(|c| c * per_bin));
    out
}

impl Summary {
    /// The estimates over `blocks` (sorted by index) of a run of `config`.
    pub(crate) fn new(blocks: &[BlockTally], config: &Config) -> Self {
        let per = config.blocks();
        // In each replica, the blocks before its first inhomogeneous one.
        let mut kept = Vec::new();
        let mut cut: Option<usize> = None;
        let rate = config.collision_rate();
        let homogeneous = |b: &BlockTally| b.is_homogeneous(rate);
        for b in blocks {
            let replica = b.index / per;
            if cut == Some(replica) {
                continue;
            }
            if homogeneous(b) {
                kept.push((replica, b.flat()));
            } else {
                cut = Some(replica);
            }
        }
        // Each kept block's half of its replica's kept blocks in time (the middle one of an odd
        // number goes to the earlier half).
        let mut count = std::collections::BTreeMap::new();
        for (replica, _) in &kept {
            *count.entry(*replica).or_insert(0) += 1;
        }
        let mut rank = std::collections::BTreeMap::new();
        let kept: Vec<Vec<f64>> = kept
            .into_iter()
            .map(|(replica, mut v)| {
                let k = rank.entry(replica).or_insert(0);
                let later = 2 * *k >= count[&replica];
                *k += 1;
                let (imp, phi) = (v[1], v[2]);
                let halves = if later {
                    [0.0, 0.0, imp, phi]
                } else {
                    [imp, phi, 0.0, 0.0]
                };
                v.splice(SCALARS..SCALARS, halves);
                v
            })
            .collect();
        let replicas: std::collections::BTreeSet<usize> =
            blocks.iter().map(|b| b.index / per).collect();
        let nrep = replicas.len().max(1) as f64;
        let bins = config.hist_bins();
        let (est, err) = if kept.len() >= 2 {
            let (e, r) = crate::jackknife::jackknife(&kept, |s| estimates(s, config, nrep));
            (Some(e), Some(r))
        } else {
            (None, None)
        };
        let pick =
            |v: &Option<Vec<f64>>, i: usize| v.as_ref().map(|v| v[i]).filter(|x| x.is_finite());
        let e = |i| pick(&est, i);
        let r = |i| pick(&err, i);
        let hist = |v: &Option<Vec<f64>>| {
            v.as_ref().map_or_else(
                || vec![0.0; bins],
                |v| {
                    v[ESTIMATES..]
                        .iter()
                        .map(|x| if x.is_finite() { *x } else { 0.0 })
                        .collect()
                },
            )
        };
        let alpha = config.alpha();
        let (g, g0) = config.contact_theory();
        let xi_theory = config.xi_theory();
        let collisions = |f: fn(&BlockTally) -> u64| blocks.iter().map(f).sum::<u64>();
        let (dmax, smax) = blocks
            .iter()
            .map(BlockTally::modes)
            .fold((0.0_f64, 0.0_f64), |(a, b), (d, s)| (a.max(d), b.max(s)));
        Self {
            homogeneous: blocks.iter().all(homogeneous),
            blocks_kept: kept.len(),
            blocks: blocks.len(),
            density_mode_max: dmax,
            shear_mode_max: smax,
            collisions: collisions(|b| b.fluid_collisions + b.impurity_collisions),
            fluid_collisions: collisions(|b| b.fluid_collisions),
            impurity_collisions: collisions(|b| b.impurity_collisions),
            phi_mean: e(0),
            phi_mean_err: r(0),
            phi_width: e(1),
            phi_width_err: r(1),
            drift: e(12),
            drift_err: r(12),
            stationary: match (e(12), r(12)) {
                (Some(d), Some(err)) => d.abs() <= STATIONARITY_Z * err,
                _ => true,
            },
            a2: e(2),
            a2_err: r(2),
            a2_sonine: sonine_a2(alpha),
            xi_measured: e(3),
            xi_measured_err: r(3),
            xi_theory,
            h: config.h(),
            cooling_rate: e(4),
            cooling_rate_err: r(4),
            nu_c: e(5),
            nu_c_err: r(5),
            g_measured: e(6),
            g_measured_err: r(6),
            g0_measured: e(7),
            g0_measured_err: r(7),
            g_theory: g,
            g0_theory: g0,
            energy_fraction: e(8),
            energy_fraction_err: r(8),
            impurity_heating: e(9),
            s: e(10),
            hist_bin_width: config.bin_width(),
            hist_density: hist(&est),
            hist_density_err: hist(&err),
            hist_overflow: e(11),
        }
    }

    /// The warning for a run that stopped being homogeneous: what grew, and how many blocks the
    /// estimates are left with; `None` for a homogeneous run.
    pub fn not_homogeneous(&self) -> Option<String> {
        (!self.homogeneous).then(|| {
            let left = if self.blocks_kept < 2 {
                ": too few, φ̄, ξ* and a2 are null"
            } else {
                ""
            };
            format!(
                "not homogeneous: clustering, shear, inelastic collapse or jamming (longest modes up to \
                 {:.3} density, {:.3} shear; the limit is {HOMOGENEITY_LIMIT}, and \
                 {HOMOGENEITY_LIMIT}× the homogeneous collision rate); the estimates are from the \
                 {} of {} blocks before it{left}; a smaller --n or α nearer 1 stays homogeneous \
                 longer",
                self.density_mode_max, self.shear_mode_max, self.blocks_kept, self.blocks
            )
        })
    }

    /// The warning for a run whose φ̄ still drifts between the halves of its blocks;
    /// `None` for a stationary run.
    pub fn not_stationary(&self) -> Option<String> {
        let (drift, err) = (self.drift?, self.drift_err?);
        (!self.stationary).then(|| {
            format!(
                "not stationary: φ̄ drifts by {drift:.2e} ± {err:.1e} between the earlier and the \
                 later half of the blocks, more than {STATIONARITY_Z} standard errors: the \
                 impurities had not relaxed and φ̄ is biased; lengthen --collisions (or --s-max) \
                 or --warmup"
            )
        })
    }

    /// The warning for impurities that hold more than [`ENERGY_FRACTION_SMALL`] of the fluid's
    /// energy; `None` when they hold less, or when it was not measured.
    pub fn impurities_not_small(&self) -> Option<String> {
        let fraction = self
            .energy_fraction
            .filter(|&f| f > ENERGY_FRACTION_SMALL)?;
        let heating = self.impurity_heating.map_or_else(String::new, |h| {
            if h >= 0.0 {
                format!(" and make up {:.1} % of its collisional loss", 100.0 * h)
            } else {
                format!(
                    " and take from it {:.1} % as much energy as it loses in its own collisions",
                    -100.0 * h
                )
            }
        });
        Some(format!(
            "the impurities hold {:.1} % of the fluid's energy (more than {} %){heating}: they \
             are not a small perturbation of the fluid, and φ̄ is not a lone impurity's; lower \
             --impurities",
            100.0 * fraction,
            100.0 * ENERGY_FRACTION_SMALL
        ))
    }
}

/// The first-order Sonine coefficient of the homogeneous cooling state of smooth inelastic
/// spheres, a2 = 16(1 − α)(1 − 2α²)/(81 − 17α + 30α²(1 − α)) (van Noije & Ernst, Granular
/// Matter 1, 57 (1998)).
pub(crate) fn sonine_a2(alpha: f64) -> f64 {
    // + 0 turns the −0 of α = 1 into 0.
    16.0 * (1.0 - alpha) * (1.0 - 2.0 * alpha * alpha)
        / (81.0 - 17.0 * alpha + 30.0 * alpha * alpha * (1.0 - alpha))
        + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks without a sample give no estimate at all, not a width of 0.
    #[test]
    fn blocks_without_samples_give_no_estimates() {
        let config = super::super::Spec::new(0.9, 4.0).validate().expect("valid");
        let bins = config.hist_bins();
        let blocks = [BlockTally::new(0, bins), BlockTally::new(1, bins)];
        let s = Summary::new(&blocks, &config);
        assert_eq!(s.blocks_kept, 2);
        assert_eq!(
            (s.phi_mean, s.phi_width, s.phi_width_err),
            (None, None, None)
        );
        assert_eq!((s.a2, s.xi_measured, s.energy_fraction), (None, None, None));
    }

    #[test]
    fn phases_agree_with_the_library_over_the_positions_of_a_box() {
        let p = Phases::new();
        let mut worst: f64 = 0.0;
        for k in -250_000..=750_000 {
            let theta = f64::from(k) * std::f64::consts::PI / 250_000.0 + 1e-7;
            let (s, c) = p.sin_cos(theta);
            let (s0, c0) = theta.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst <= 2.0 * f64::EPSILON, "{worst:e}");
        // Below −2π: the library's.
        assert_eq!(p.sin_cos(-7.0), (-7.0f64).sin_cos());
    }
}
