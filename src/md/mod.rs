//! Event-driven molecular dynamics of inelastic hard spheres with heavy impurities: the
//! homogeneous cooling state (HCS) of a real fluid, in which the paper's assumptions (a
//! Maxwellian fluid, molecular chaos, one impurity) are all measured instead of assumed.
//!
//! # Model
//! N fluid spheres (mass m, diameter σ, restitution α) and K impurities (mass m0, diameter σ0,
//! impurity–fluid restitution α0) in a periodic cube of side L at fluid number density n = N/L³.
//! Impurities meet only fluid particles (each is a Lorentz impurity); units are m = σ = 1. The
//! motion is free flight between instantaneous binary collisions ([`events`]: exact collision
//! times, the collision rule, and the stable treatment of round-off overlaps of Bannerman et al.
//! 2014). Cell lists ([`cells`]: one grid, or two when the impurities are much wider than the
//! fluid's particles) limit the partners of a particle to 27 cells of each grid and an event
//! calendar with lazy invalidation ([`calendar`]) orders the events; [`system`] holds the state
//! and the event loop.
//!
//! # Scaled variables
//! The fluid cools; the HCS is followed in the variables of the paper, velocities over the fluid's
//! v_rms(t) = ⟨v²⟩^½. For hard spheres multiplying every velocity by λ changes nothing but the
//! time scale (the trajectories are the same, run λ times faster), so the run multiplies every
//! velocity by (3N/Σv²)^½ — fluid temperature back to m⟨v²⟩/3 = 1 — whenever it has drifted by a
//! factor 4, and at the end of each block, and divides every predicted collision time from
//! now by the same λ ([`system::System::rebuild`]); at the same time it removes the
//! centre-of-mass velocity, so the total momentum stays zero beyond round-off. Time is counted
//! in τ = ∫v_rms dt, unchanged by a rescaling, and reported in the paper's s, ds = ν_c dt
//! (2.5), with ν_c measured ([`observables`]).
//!
//! # Run
//! Each replica starts from a random subset of the sites of an fcc lattice ([`lattice`]: an
//! impurity wider than the lattice's spacing clears the sites around its own) with Maxwellian
//! velocities (T0 = T), runs `warmup` of its collisions untallied (the lattice melts, the HCS
//! and the impurities' state form), then `blocks` blocks of equal collision counts; it samples
//! its state every τ step of about N/2 collisions. Replicas are independent (their own random
//! stream from (seed, replica)) and run in parallel (rayon); `--shard i/n` runs the replicas
//! r ≡ i (mod n) and the exact merge concatenates blocks in index order, so a complete merge is
//! bit for bit the unsharded run.

pub(crate) mod calendar;
pub(crate) mod cells;
pub mod cli;
pub(crate) mod events;
pub(crate) mod lattice;
pub(crate) mod observables;
pub mod pages;
pub(crate) mod replica;
pub mod system;

use hcs_model::params::{ParamError, Params, RESTITUTION_DOMAIN};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::monte_carlo::bath::Stream;
use crate::monte_carlo::range::HIST_MAX;
use crate::shard::Shard;
use lattice::Lattice;
pub use observables::{BlockTally, Summary};
use pages::{Arrays, Heap, Huge};
pub(crate) use replica::Replica;
use system::{Physics, System};

/// Close packing n σ³ = √2: densities at or above are refused.
pub(crate) const CLOSE_PACKING: f64 = std::f64::consts::SQRT_2;

/// Target fluid particles per cell: the fluid's cell side is max(σ, (CELL_OCCUPANCY/n)^⅓), and
/// impurities whose contact distance σ̄ is wider get cells of their own ([`Config::nest`]).
pub(crate) const CELL_OCCUPANCY: f64 = 0.2;

/// Cells per side at most, of either grid.
const MOST_CELLS: f64 = 1e4;

/// The share of the fluid's kinetic energy, and of its excluded volume, that the default number
/// of impurities keeps to by the theory ([`Config::default_impurities`]): below it MD and the
/// Monte Carlo agree within their joint error (README, the validation of `hcs md`). A run whose
/// impurity weighs more than this share of the whole fluid is warned of
/// ([`Config::impurity_weight`]).
pub const DEFAULT_SHARE: f64 = 0.01;

/// Samples (of about N/2 collisions each) between renumberings of the particles in the order
/// of their cells ([`System::reorder`]).
const REORDER_SAMPLES: u64 = 4;

/// The fewest fluid particles for which the renumbering is done: below, the state stays in the
/// caches well enough that its cost is not repaid (docs/performance/md.md).
const REORDER_MIN: usize = 60_000;

/// The fewest fluid particles for which the box's arrays are kept in huge pages ([`pages`]): a
/// state of about 180 bytes a particle that outgrows a last-level cache of tens of megabytes.
/// Below, the few instructions more at each access to a mapped array are not repaid
/// (docs/performance/md.md).
pub const HUGE_MIN: usize = 200_000;

/// The fluid temperature drifts by at most this factor before the velocities are rescaled.
const RESCALE_FACTOR: f64 = 4.0;

/// The ranges of the fields of a [`Spec`], in the words of [`Spec::validate`]'s errors: each
/// is both what the check says and what `hcs md`'s flag says when its text is not a number.
pub(crate) mod range {
    use hcs_model::params::Domain;

    /// The range of m0/m, in the words of [`super::Spec::validate`]'s errors (and of `--mass-ratio`'s).
    pub(crate) const MASS_RATIO: Domain =
        Domain::closed(1e-3, 1e6, "a finite number in [1e-3, 1e6]");

    /// The range of σ0/σ.
    pub(crate) const SIGMA_RATIO: Domain =
        Domain::closed(0.01, 100.0, "a finite number in [0.01, 100]");

    /// The range of n σ³: (0, [`super::CLOSE_PACKING`]).
    pub(crate) const DENSITY: &str = "a finite number in (0, 1.4142) (below close packing √2)";

    /// The range of N.
    pub(crate) const FLUID: &str = "an integer in [64, 100000000]";

    /// The range of K.
    pub(crate) const IMPURITIES: &str = "an integer in [1, n/2]";

    /// The range of the warm-up's fraction of the collisions.
    pub(crate) const WARMUP: Domain = Domain::closed(0.0, 0.9, "a finite number in [0, 0.9]");

    /// The range of the blocks per replica.
    pub(crate) const BLOCKS: &str = "an integer in [2, 10000]";

    /// The range of the replicas.
    pub(crate) const REPLICAS: &str = "an integer in [1, 10000]";

    /// The range of the collisions per replica.
    pub(crate) const COLLISIONS: &str = "an integer ≥ 1000 · blocks";

    /// The range of the histogram's bins.
    pub(crate) const HIST_BINS: &str = "an integer in [1, 100000]";
}

/// What a caller asks for; [`Spec::validate`] turns it into a [`Config`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    /// Fluid restitution α ∈ [0, 1].
    pub alpha: f64,
    /// Impurity–fluid restitution α0 ∈ [0, 1].
    pub(crate) alpha0: f64,
    /// m0/m ∈ [1e-3, 1e6].
    pub mass_ratio: f64,
    /// σ0/σ ∈ [0.01, 100].
    pub sigma_ratio: f64,
    /// n σ³ ∈ (0, √2).
    pub density: f64,
    /// Fluid particles N ∈ [64, 10⁸].
    pub fluid: u64,
    /// Impurities K ∈ [1, N/2].
    pub impurities: u64,
    /// Collisions per replica (warm-up included) ≥ 1000.
    pub collisions: u64,
    /// The fraction of the collisions run before tallying, in [0, 0.9].
    pub(crate) warmup: f64,
    /// Blocks per replica ∈ [2, 10⁴] (each ≥ 1 collision... see validate).
    pub blocks: usize,
    /// Independent replicas ∈ [1, 10⁴].
    pub replicas: usize,
    /// Seed.
    pub seed: u64,
    /// Histogram bins ∈ [1, 10⁵].
    pub hist_bins: usize,
    /// Upper end of the histogram; `None`: the Monte Carlo's default at the theory's ξ*, h.
    pub hist_max: Option<f64>,
}

impl Spec {
    /// The defaults of `hcs md` at (α, m0/m): α0 = 1, σ0/σ = 1, n σ³ = 0.05, N = 4000, K = 40,
    /// 2·10⁶ collisions, warm-up 0.2, 8 blocks, 1 replica, seed 1, 50 bins.
    pub fn new(alpha: f64, mass_ratio: f64) -> Self {
        Self {
            alpha,
            alpha0: 1.0,
            mass_ratio,
            sigma_ratio: 1.0,
            density: 0.05,
            fluid: 4000,
            impurities: 40,
            collisions: 2_000_000,
            warmup: 0.2,
            blocks: 8,
            replicas: 1,
            seed: 1,
            hist_bins: 50,
            hist_max: None,
        }
    }

    /// Validates every field.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] or [`ParamError::CountOutOfRange`] naming the flag.
    pub fn validate(&self) -> Result<Config, ParamError> {
        let need = ParamError::need;
        let count = ParamError::need_count;
        RESTITUTION_DOMAIN.check("alpha", self.alpha)?;
        RESTITUTION_DOMAIN.check("alpha0", self.alpha0)?;
        range::MASS_RATIO.check("mass-ratio", self.mass_ratio)?;
        range::SIGMA_RATIO.check("sigma-ratio", self.sigma_ratio)?;
        need(
            "density",
            range::DENSITY,
            self.density,
            self.density > 0.0 && self.density < CLOSE_PACKING,
        )?;
        count(
            "n",
            range::FLUID,
            self.fluid,
            (64..=100_000_000).contains(&self.fluid),
        )?;
        count(
            "impurities",
            range::IMPURITIES,
            self.impurities,
            self.impurities >= 1 && self.impurities <= self.fluid / 2,
        )?;
        range::WARMUP.check("warmup", self.warmup)?;
        count(
            "blocks",
            range::BLOCKS,
            self.blocks as u64,
            (2..=10_000).contains(&self.blocks),
        )?;
        count(
            "replicas",
            range::REPLICAS,
            self.replicas as u64,
            (1..=10_000).contains(&self.replicas),
        )?;
        count(
            "collisions",
            range::COLLISIONS,
            self.collisions,
            self.collisions >= 1000 * self.blocks as u64,
        )?;
        count(
            "hist-bins",
            range::HIST_BINS,
            self.hist_bins as u64,
            (1..=100_000).contains(&self.hist_bins),
        )?;
        let h = 0.5 * (1.0 + self.alpha0) / (1.0 + self.mass_ratio);
        let config = Config {
            spec: *self,
            h,
            side: (self.fluid as f64 / self.density).cbrt(),
        };
        let xi = config.xi_theory();
        let hist_max = self
            .hist_max
            .unwrap_or_else(|| crate::monte_carlo::default_hist_max(xi.min(1e6), h));
        HIST_MAX.check("hist-max", hist_max)?;
        let config = Config {
            spec: Spec {
                hist_max: Some(hist_max),
                ..*self
            },
            ..config
        };
        // The impurities pass through each other, so nothing but this keeps fluid and
        // impurities together below close packing, where the Enskog contact values (and the
        // rates derived from them) hold.
        let packed = self.density
            * (1.0 + self.impurities as f64 / self.fluid as f64 * self.sigma_ratio.powi(3));
        if packed >= CLOSE_PACKING {
            return Err(ParamError::Derived {
                name: "impurities",
                from: "impurities",
                reason: format!(
                    "{} impurities of --sigma-ratio {} with the fluid at --density {} fill \
                     n σ³ + n0 σ0³ = {packed:.4}, at or above close packing √2: fewer \
                     --impurities or a lower --density",
                    self.impurities,
                    crate::real::message(self.sigma_ratio),
                    crate::real::message(self.density),
                ),
            });
        }
        if config.cells() < 3 {
            let least = (self.density * (3.0 * config.cell_side()).powi(3)).ceil();
            return Err(ParamError::Derived {
                name: "n",
                from: "n",
                reason: format!(
                    "{} at --density {} is a box of side {:.4}σ, less than 3 cells of {:.4}σ \
                     (the cells are at least as wide as the contact distance σ̄ = {}σ): at least \
                     --n {least}, or a lower --density",
                    self.fluid,
                    crate::real::message(self.density),
                    config.side,
                    config.cell_side(),
                    crate::real::message(config.sigma_bar()),
                ),
            });
        }
        if config.lattice().is_none() {
            let densest = config.densest();
            let sigma_bar = config.sigma_bar();
            let hint = if sigma_bar <= 1.0 || self.impurities == 1 {
                "--n + --impurities = 4k³ for a whole number k fills the lattice, up to close \
                 packing"
                    .to_string()
            } else {
                format!(
                    "each impurity clears the sites within σ̄ = {}σ of its own, so fewer \
                     --impurities leave room for a denser fluid",
                    crate::real::message(sigma_bar)
                )
            };
            return Err(ParamError::Derived {
                name: "density",
                from: "density",
                reason: format!(
                    "{} is above {densest}, the densest at which the start (an fcc lattice, \
                     its sites σ apart) holds --n {} fluid spheres clear of --impurities {} of \
                     --sigma-ratio {}; {hint}",
                    crate::real::message(self.density),
                    self.fluid,
                    self.impurities,
                    crate::real::message(self.sigma_ratio)
                ),
            });
        }
        Ok(config)
    }
}

/// A validated run (see [`Spec`]); serialised into every output so parts can be merged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Config {
    #[serde(flatten)]
    spec: Spec,
    /// h = (1 + α0)/2 · m/(m + m0) (2.3).
    h: f64,
    /// Box side L/σ.
    side: f64,
}

impl Config {
    /// The spec (with the histogram's end filled in): validating it gives this config back.
    pub fn spec(&self) -> Spec {
        self.spec
    }

    /// The impurity–fluid contact distance σ̄/σ = (1 + σ0/σ)/2.
    pub(crate) fn sigma_bar(&self) -> f64 {
        0.5 * (1.0 + self.spec.sigma_ratio)
    }

    /// α.
    pub(crate) fn alpha(&self) -> f64 {
        self.spec.alpha
    }

    /// σ0/σ.
    pub(crate) fn sigma_ratio(&self) -> f64 {
        self.spec.sigma_ratio
    }

    /// n σ³.
    pub(crate) fn density(&self) -> f64 {
        self.spec.density
    }

    /// h (2.3).
    pub(crate) fn h(&self) -> f64 {
        self.h
    }

    /// N.
    pub(crate) fn fluid(&self) -> usize {
        self.spec.fluid as usize
    }

    /// K.
    pub(crate) fn impurities(&self) -> usize {
        self.spec.impurities as usize
    }

    /// Blocks per replica.
    pub(crate) fn blocks(&self) -> usize {
        self.spec.blocks
    }

    /// Replicas.
    pub(crate) fn replicas(&self) -> usize {
        self.spec.replicas
    }

    /// Collisions per replica, warm-up included.
    pub(crate) fn collisions(&self) -> u64 {
        self.spec.collisions
    }

    /// Histogram bins.
    pub fn hist_bins(&self) -> usize {
        self.spec.hist_bins
    }

    /// Histogram bin width.
    pub(crate) fn bin_width(&self) -> f64 {
        // Always Some after validation.
        self.spec.hist_max.unwrap_or(1.0) / self.spec.hist_bins as f64
    }

    /// The Enskog contact values (g, g0) of the Boublík–Mansoori–Carnahan–Starling mixture of
    /// the fluid (n, σ) and the impurities (K/L³, σ0):
    ///
    /// ```text
    /// g_ij = 1/(1−ζ3) + 3ζ2/(1−ζ3)² · d_ij + 2ζ2²/(1−ζ3)³ · d_ij²,  d_ij = σiσj/(σi+σj),
    /// ζk = (π/6) Σ_s n_s σ_s^k,
    /// ```
    ///
    /// (Carnahan–Starling's (1 − η/2)/(1 − η)³ for the pure fluid). For g the fluid sees the
    /// fluid and the impurities; for g0 the sum runs over the fluid alone, since impurities pass
    /// through each other (both up to corrections of order K/N; measured at n σ³ = 0.2, K/N =
    /// 0.05: g 1.3376 ± 0.0017 against 1.3403 and g0 1.324 ± 0.005 against 1.3206).
    pub(crate) fn contact_theory(&self) -> (f64, f64) {
        let pi6 = std::f64::consts::PI / 6.0;
        let n = self.spec.density;
        let n0 = n * self.spec.impurities as f64 / self.spec.fluid as f64;
        let s0 = self.spec.sigma_ratio;
        let bmcsl = |n0: f64, d: f64| {
            let z2 = pi6 * (n + n0 * s0 * s0);
            let q = 1.0 - pi6 * (n + n0 * s0 * s0 * s0);
            1.0 / q + 3.0 * z2 / (q * q) * d + 2.0 * z2 * z2 / (q * q * q) * d * d
        };
        (bmcsl(n0, 0.5), bmcsl(0.0, s0 / (1.0 + s0)))
    }

    /// ξ* of (2.6) with the Enskog contact values ([`Self::contact_theory`]): κ(1 − α²)/(4√2 h),
    /// κ = (g/g0)(σ/σ̄)².
    pub(crate) fn xi_theory(&self) -> f64 {
        let (g, g0) = self.contact_theory();
        let sigma_bar = self.sigma_bar();
        let kappa = (g / g0) / (sigma_bar * sigma_bar);
        let alpha = self.spec.alpha;
        kappa * (1.0 - alpha) * (1.0 + alpha) / (4.0 * std::f64::consts::SQRT_2 * self.h)
    }

    /// T0/T = (m0/m) φ_s by the theory: φ_s the maximum-entropy stationary φ̄ at (2.6)'s ξ* and
    /// h.
    fn temperature_ratio(&self) -> f64 {
        let phi = Params::new(self.xi_theory().min(1e6), self.h)
            .map_or(0.0, |p| hcs_model::maxent::stationary(p).phi);
        self.spec.mass_ratio * phi
    }

    /// The impurities' kinetic energy over the fluid's by the theory, K T0/(N T).
    pub(crate) fn energy_fraction_theory(&self) -> f64 {
        self.spec.impurities as f64 / self.spec.fluid as f64 * self.temperature_ratio()
    }

    /// An impurity's mass over the whole fluid's, m0/(N m). With the total momentum zero the
    /// fluid recoils from each impurity: at equipartition φ̄ is below m/m0 by about m0/(N m)
    /// ([`Self::equipartition`]); and the fluid's mean velocity, −Σ m0 v0/(N m), holds a share
    /// R ≈ K (m0/m)² φ/N² of its kinetic energy, which lowers the a2 of its velocities (those
    /// of a Maxwellian moving at that velocity) by (2/5) R².
    pub(crate) fn impurity_weight(&self) -> f64 {
        self.spec.mass_ratio / self.spec.fluid as f64
    }

    /// φ̄ at equipartition (α = α0 = 1) in this box, whose total momentum is zero: each particle's
    /// ⟨m_i v_i²⟩ is 3T (1 − m_i/M), M = N m + K m0 the total mass, so φ̄ = (m/m0)(1 − m0/M)/(1 −
    /// m/M), which is m/m0 as N → ∞.
    pub fn equipartition(&self) -> f64 {
        let m0 = self.spec.mass_ratio;
        let total = self.spec.fluid as f64 + self.spec.impurities as f64 * m0;
        (1.0 - m0 / total) / (1.0 - 1.0 / total) / m0
    }

    /// The impurities a run has when none are asked for: the most, up to N/100 and at least 1,
    /// that hold by the theory at most [`DEFAULT_SHARE`] of the fluid's kinetic energy and
    /// exclude at most that share of the volume the fluid excludes:
    /// - K T0/T ≤ 0.01 N ([`Self::temperature_ratio`]; in the ordered phase T0/T ≫ 1, and N/100
    ///   impurities would hold far more);
    /// - K σ̄³ ≤ 0.01 N σ³: impurities pass through each other, and large ones do not stay
    ///   independent (at σ0 = 5σ, n σ³ = 0.05, 24 impurities in 4000 give a measured g0 20 %
    ///   below Enskog's; one gives Enskog's within its 1 % error).
    pub(crate) fn default_impurities(&self) -> u64 {
        let most = (self.spec.fluid / 100).max(1);
        let share = DEFAULT_SHARE * self.spec.fluid as f64;
        // The margin keeps an exact fit (equipartition: T0/T = 1) from rounding down.
        let fit =
            (share / self.temperature_ratio()).min(share / self.sigma_bar().powi(3)) * (1.0 + 1e-9);
        if fit.is_finite() {
            (fit.floor() as u64).clamp(1, most)
        } else {
            most
        }
    }

    /// The fluid's least cell side max(σ, (CELL_OCCUPANCY/n)^⅓).
    fn fluid_cell_side(&self) -> f64 {
        (CELL_OCCUPANCY / self.spec.density).cbrt().max(1.0)
    }

    /// The least cell side max(σ̄, the fluid's): of the impurities' cells.
    fn cell_side(&self) -> f64 {
        self.sigma_bar().max(self.fluid_cell_side())
    }

    /// Cells per side M = ⌊L / [`Self::cell_side`]⌋, at most [`MOST_CELLS`]: of the one grid,
    /// or of the impurities' own ([`Self::nest`]).
    pub(crate) fn cells(&self) -> usize {
        (self.side / self.cell_side()).floor().min(MOST_CELLS) as usize
    }

    /// The fluid's cells per side of an impurity's cell, k: the nearest whole number to the
    /// impurities' cell side L/M (≥ σ̄) over the fluid's least one, kept to fluid cells at least
    /// σ wide and a fluid grid of at most [`MOST_CELLS`] a side. So k = 1 — both species in one
    /// grid — unless L/M is at least 1.5 times the fluid's least cell side (σ̄ is nearly as
    /// much: L/M < σ̄ (M + 1)/M); above, the fluid's cells stay near [`CELL_OCCUPANCY`]
    /// particles whatever σ̄ is ([`system`]).
    pub(crate) fn nest(&self) -> usize {
        let m = self.cells() as f64;
        let side = self.side / m;
        (side / self.fluid_cell_side())
            .round()
            .min(side.floor())
            .min((MOST_CELLS / m).floor())
            .max(1.0) as usize
    }

    /// The start lattice ([`Lattice::fitting`]), `None` when the density is too high for one.
    pub(crate) fn lattice(&self) -> Option<Lattice> {
        self.lattice_at(self.side)
    }

    fn lattice_at(&self, side: f64) -> Option<Lattice> {
        let (n, k) = (self.spec.fluid as usize, self.spec.impurities as usize);
        Lattice::fitting(n, k, side, self.sigma_bar())
    }

    /// The densest n σ³ (rounded down to 5 significant digits) at which this run has a start
    /// lattice: bisection in ln n between one that has and this run's. O(60) lattice searches.
    fn densest(&self) -> f64 {
        let fluid = self.spec.fluid as f64;
        let fits = |n: f64| self.lattice_at((fluid / n).cbrt()).is_some();
        let (mut lo, mut hi) = (self.spec.density, self.spec.density);
        while !fits(lo) && lo > 1e-300 {
            lo *= 0.5;
        }
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if fits(mid) { lo = mid } else { hi = mid }
        }
        let scale = 10f64.powi(4 - lo.log10().floor() as i32);
        (lo * scale).floor() / scale
    }

    /// The physical constants of a box of this run.
    pub(crate) fn physics(&self) -> Physics {
        Physics {
            fluid: self.fluid(),
            impurities: self.impurities(),
            alpha: self.spec.alpha,
            alpha0: self.spec.alpha0,
            mass0: self.spec.mass_ratio,
            sigma0: self.spec.sigma_ratio,
            side: self.side,
            cells: self.cells() * self.nest(),
            nest: self.nest(),
        }
    }

    /// τ between two samples: the time of N/2 collisions at the predicted rate
    /// ([`Self::collision_rate`]).
    pub(crate) fn sample_step(&self) -> f64 {
        0.5 * self.spec.fluid as f64 / self.collision_rate()
    }

    /// The collisions of block `block` of a replica (its index within the replica, from 0; the
    /// warm-up excluded) ([`cuts`]).
    pub(crate) fn block_collisions(&self, block: usize) -> u64 {
        cut(self, block + 1) - cut(self, block)
    }

    /// Predicted collisions per unit τ (Enskog, Maxwellian fluid at the impurities' T0 = T):
    /// N/2 · n π σ² g √2 ⟨v⟩ + K n π σ̄² g0 ⟨v⟩ (1 + m/m0)^½, with ⟨v⟩/v_rms = (8/3π)^½.
    pub(crate) fn collision_rate(&self) -> f64 {
        let (g, g0) = self.contact_theory();
        let pi = std::f64::consts::PI;
        let mean = (8.0 / (3.0 * pi)).sqrt();
        let sigma_bar = self.sigma_bar();
        let n = self.spec.density;
        0.5 * self.spec.fluid as f64 * n * pi * g * std::f64::consts::SQRT_2 * mean
            + self.spec.impurities as f64
                * n
                * pi
                * sigma_bar
                * sigma_bar
                * g0
                * mean
                * (1.0 + 1.0 / self.spec.mass_ratio).sqrt()
    }

    /// Predicted events per collision: 1 + the face crossings of the cells per collision. A
    /// Maxwellian particle at v_rms crosses 3⟨|v_x|⟩/w = 3 (2/3π)^½ v_rms/w faces of cells w
    /// wide per unit time (an impurity at its speed (T0 m/T m0)^½ v_rms = φ_s^½ v_rms, in its
    /// own cells), against [`Self::collision_rate`]: about 3λ/w crossings a collision, λ the
    /// mean free path (8 at n σ³ = 0.05, where w = 1.6σ; ∝ n^(−2/3) below). Within 1 % of the
    /// crossings counted in elastic runs at n σ³ = 0.05 and 0.002 (tests).
    pub(crate) fn events_per_collision(&self) -> f64 {
        let across = 3.0 * (2.0 / (3.0 * std::f64::consts::PI)).sqrt();
        let (m, k) = (self.cells() as f64, self.nest() as f64);
        let fluid = self.spec.fluid as f64 * m * k / self.side;
        let phi = self.temperature_ratio() / self.spec.mass_ratio;
        let impurity = self.spec.impurities as f64 * phi.sqrt() * m / self.side;
        1.0 + across * (fluid + impurity) / self.collision_rate()
    }

    /// Predicted ν_c per unit τ (2.3, Enskog g0, Maxwellian ⟨v⟩).
    pub(crate) fn nu_c(&self) -> f64 {
        let (_, g0) = self.contact_theory();
        let pi = std::f64::consts::PI;
        let sigma_bar = self.sigma_bar();
        8.0 / 3.0
            * self.h
            * self.spec.density
            * pi
            * sigma_bar
            * sigma_bar
            * g0
            * (8.0 / (3.0 * pi)).sqrt()
    }

    /// Bytes held by one replica's box (particles, cells, calendar).
    pub(crate) fn box_bytes(&self) -> f64 {
        let n = (self.spec.fluid + self.spec.impurities) as usize;
        let (m, k) = (self.cells(), self.nest());
        System::bytes(n, m * k, if k > 1 { m } else { 0 })
    }
}

/// The collisions that end the warm-up and each block of a replica: ⌊C·w⌋ then equal parts.
fn cuts(config: &Config) -> Vec<u64> {
    (0..=config.spec.blocks).map(|k| cut(config, k)).collect()
}

/// The collisions of a replica at the end of its `k`th stretch ([`cuts`]): the warm-up's,
/// ⌊C·w⌋, for k = 0, then that of block k − 1, ⌊C·w⌋ + ⌊(C − ⌊C·w⌋) k/B⌋.
fn cut(config: &Config, k: usize) -> u64 {
    let c = config.spec.collisions;
    let warm = (c as f64 * config.spec.warmup).floor() as u64;
    let b = config.spec.blocks as u64;
    warm + (u128::from(c - warm) * k as u128 / u128::from(b)) as u64
}

/// The start of replica `replica`: a random subset of the sites of an fcc lattice, Maxwellian
/// velocities (T0 = T), zero total momentum, fluid temperature 1, every event predicted.
pub fn start(config: &Config, replica: usize) -> System {
    start_in(config, replica)
}

/// [`start`] with the arrays in `A` (`hcs md` takes [`Huge`] from N = [`HUGE_MIN`] on).
pub fn start_in<A: Arrays>(config: &Config, replica: usize) -> System<A> {
    start_on(config, replica, config.physics())
}

/// [`start_in`] on the cell grids of `physics` (the run's own, or for a test the same box on
/// other grids).
fn start_on<A: Arrays>(config: &Config, replica: usize, physics: Physics) -> System<A> {
    let total = physics.fluid + physics.impurities;
    let mut rng = Stream::new(config.spec.seed, replica as u64);
    let lattice = config
        .lattice()
        .expect("a validated config has a start lattice");
    let pos = lattice.place(
        physics.fluid,
        physics.impurities,
        config.sigma_bar(),
        &mut rng,
    );
    let vel = (0..total)
        .map(|i| {
            let t = if i < physics.fluid {
                1.0
            } else {
                1.0 / physics.mass0
            };
            rng.maxwellian(3.0 * t)
        })
        .collect();
    let mut sys = System::new(physics, pos, vel);
    sys.rebuild((3.0 * physics.fluid as f64 / sys.fluid_v2()).sqrt());
    sys
}

pub use crate::control::{Cancelled, Control};

/// The sums of some blocks of one run (blocks of every replica, in index order).
pub type Tally = crate::shard::Tally<Config>;

impl crate::shard::Blocks for Config {
    type Block = BlockTally;
    const UNIT: &'static str = "replica";

    fn total(&self) -> usize {
        self.spec.blocks * self.spec.replicas
    }

    fn units(&self) -> usize {
        self.spec.replicas
    }

    fn index(block: &BlockTally) -> usize {
        block.index
    }

    fn validated(&self) -> Result<Self, ParamError> {
        self.spec.validate()
    }

    /// The spec's fields (the box side and h follow from them).
    fn settings(&self) -> serde_json::Value {
        serde_json::to_value(self.spec).unwrap_or_default()
    }

    /// Its histogram's length and the counts and sums that follow from it
    /// ([`BlockTally::misfit`]).
    fn misfit(&self, b: &BlockTally) -> Option<String> {
        b.misfit(&self.block_name(b.index), self)
    }
}

impl Tally {
    /// The estimates ([`Summary`]).
    pub fn summary(&self) -> Summary {
        Summary::new(self.blocks(), self.config())
    }
}

/// Runs the replicas of `shard` in parallel on the current rayon pool.
///
/// # Errors
/// [`Cancelled`] when `control` was cancelled before the run ended.
pub fn run(config: &Config, shard: Shard, control: &Control) -> Result<Tally, Cancelled> {
    let replicas: Vec<usize> = shard.blocks(config.spec.replicas).collect();
    let blocks = replicas
        .par_iter()
        .map(|&r| run_replica(config, r, control))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Tally::new(*config, blocks.into_iter().flatten().collect()))
}

/// One replica: warm-up, then its blocks.
///
/// # Errors
/// [`Cancelled`] when `control` was cancelled.
pub(crate) fn run_replica(
    config: &Config,
    replica: usize,
    control: &Control,
) -> Result<Vec<BlockTally>, Cancelled> {
    if config.spec.fluid as usize >= HUGE_MIN {
        run_replica_in::<Huge>(config, replica, control)
    } else {
        run_replica_in::<Heap>(config, replica, control)
    }
}

/// [`run_replica`] with the arrays in `A`.
fn run_replica_in<A: Arrays>(
    config: &Config,
    replica: usize,
    control: &Control,
) -> Result<Vec<BlockTally>, Cancelled> {
    let mut rep = Replica::<A>::new(config, replica);
    let mut out = Vec::with_capacity(config.spec.blocks);
    for (b, &end) in cuts(config).iter().enumerate() {
        let mut tally = (b > 0)
            .then(|| BlockTally::new(replica * config.spec.blocks + b - 1, config.spec.hist_bins));
        rep.run(end - rep.collisions(), control, |sys| {
            if let Some(tally) = tally.as_mut() {
                tally.sample(sys, config.bin_width());
            }
        })?;
        let counts = rep.end_block();
        if let Some(mut tally) = tally {
            tally.add_counts(&counts);
            out.push(tally);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
