//! Observables: what each block of particles sums, and the estimates with error bars.
//!
//! A block's [`BlockTally`] holds plain sums over its particles (sufficient statistics), so
//! blocks from different threads, shards or machines combine exactly by concatenation. The
//! estimates are ratios of sums over all blocks; their errors are delete-one-block jackknife
//! errors, err² = (n−1)/n Σ_b (θ_(b) − θ̄)², n ≥ 2 blocks of independent particles (for a plain
//! mean with equal blocks this is the batch-means error). Every sum runs in block order, so a
//! result is bit-for-bit the same whatever the thread count or sharding.
//!
//! On the grid s_k = k Δs (Δs = s_max/K, k = 0..K) with the relaxation index k_r:
//!
//! - φ̄(s_k) = ⟨c0²(s_k)⟩ (2.1): the relaxation from the initial state;
//! - φ̄_s: the mean of c0² over the particles and the stationary samples k_r ≤ k ≤ K (a time
//!   average), with the width Δφ_s = (⟨φ²⟩ − φ̄_s²)^½ and the histogram P(φ);
//! - the stationarity test: the drift δ = φ̄(second half) − φ̄(first half) of the window
//!   (samples k_r ≤ k < k_m and k_m ≤ k ≤ K, k_m = k_r + ⌈(L+1)/2⌉) with its jackknife error
//!   (which counts the halves' correlation through the same particles); the run is
//!   [`Summary::stationary`] when |δ| ≤ [`STATIONARITY_Z`] σ_δ, judged only over all of a
//!   run's blocks (a shard's few blocks leave it to the merge). A transient left in the window
//!   sits mostly in its first half, so δ ≈ −2 × the bias of φ̄_s and σ_δ ≈ 2σ(φ̄_s): the test
//!   flags a bias above about 3σ(φ̄_s), and a stationary run fails it with probability 0.3 %;
//! - the velocity autocorrelation C(τ_j) = ⟨c0(s_r + τ_j)·c0(s_r)⟩/⟨c0²(s_r)⟩, τ_j = j Δs;
//! - the mean square displacement in units of ℓ = ⟨v0²⟩_s^½/ν_c (Sec. IV): dr*/ds = c0/φ̄_s^½
//!   (module docs of `monte_carlo`), so MSD*(τ) = ⟨|∫_{s_r}^{s_r+τ} c0 ds|²⟩/φ̄_s, ballistic
//!   MSD* → τ² for ω_D τ ≪ 1 and 6D*τ for ω_D τ ≫ 1 (4.12);
//! - the relaxation rate of φ: the stationary autocovariance C(t) = ⟨φ(s)φ(s + t)⟩ − φ̄_s²
//!   over every particle and every pair of window samples t apart, at lags t up to half the
//!   window ([`Layout::acf`]), normalised to ρ(t) = C(t)/C(0). The mean subtracted is the
//!   ensemble's over N(L+1) samples, so it biases C by Var(φ̄_s), below 10⁻³ C(0) for the
//!   default runs. The speed |c0| is a Markov process (the bath is isotropic), so ρ(t) =
//!   Σ_k a_k e^{−λ_k t} over the relaxation rates of the kinetic equation, and at late t it
//!   falls at the slowest, λ1. The estimate is the log-slope ln(ρ(t1)/ρ(t2))/(t2 − t1) between
//!   the first lags where ρ has fallen to e^{−1} and to e^{−2} ([`RATE_FIT`]); the lags are
//!   chosen once from all blocks and kept in the jackknife's leave-one-out estimates, so the
//!   error bar is that of a smooth function of block sums. The faster modes left at t1 bias it
//!   upward; the lags keep that bias small without the noise of ρ's tail (measured against the
//!   Fokker–Planck λ1 in tests/mc_dynamics.rs, and in the README's table);
//! - D* = (1/6) dMSD*/dτ from the slope over the last quarter of the lags, reported only where
//!   it is finite in the sense of (4.7): C(τ) has fallen below [`DECORRELATED`] at the start of
//!   that quarter (for C = e^{−ω_D τ} the slope is then within 5 % of 6D*);
//! - the collision rate per unit s in the stationary window, which for ξ* = 0 must equal
//!   3(1+φ̄_s)^½/(8h) (the Maxwellian average of 3⟨|c0 − c1|⟩/(8h⟨c⟩)).

use serde::{Deserialize, Serialize};

use super::bath::dot;
use crate::shard::{SLACK, hist_sum_range};

/// The velocity autocorrelation below which the MSD slope is reported as D*.
pub(crate) const DECORRELATED: f64 = 0.05;

/// The levels of the normalised φ autocorrelation between which its log-slope gives the
/// relaxation rate (module docs): e^{−1} and e^{−2}.
pub(crate) const RATE_FIT: (f64, f64) = (0.367_879_441_171_442_3, 0.135_335_283_236_612_7);

/// The most lags of the φ autocorrelation after lag 0 ([`Layout::acf`]).
pub(crate) const ACF_LAGS: usize = 200;

/// Standard errors of the drift between the window's halves beyond which a run is not
/// stationary (a two-sided 0.27 % false alarm for a Gaussian drift).
pub(crate) const STATIONARITY_Z: f64 = 3.0;

/// The sums of one block of particles (sufficient statistics; see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlockTally {
    /// The block's index in 0..blocks.
    pub(crate) index: usize,
    /// Number of particles summed.
    pub(crate) particles: u64,
    /// Hard-sphere collisions over the whole run.
    pub collisions: u64,
    /// Candidates of the majorant process (collisions + null events).
    pub(crate) candidates: u64,
    /// Collisions in the stationary window (s_r, s_max].
    pub(crate) stationary_collisions: u64,
    /// Σ c0²(s_k), k = 0..=K.
    pub(crate) phi: Vec<f64>,
    /// Σ c0⁴ over the stationary samples k_r ≤ k ≤ K.
    pub(crate) phi_sq: f64,
    /// Σ c0(s_r + τ_j)·c0(s_r), j = 0..=L (L = K − k_r).
    pub(crate) vacf: Vec<f64>,
    /// Σ_k φ(s_k) φ(s_k + t_i) over k_r ≤ k ≤ K − i·stride, at the autocorrelation's lags
    /// t_i = i·stride·Δs ([`Layout::acf`]).
    pub(crate) phi_acf: Vec<f64>,
    /// Σ |∫_{s_r}^{s_r+τ_j} c0 ds|², j = 0..=L.
    pub(crate) msd: Vec<f64>,
    /// Counts of the stationary samples of φ = c0² in the bins [i w, (i+1) w).
    pub(crate) hist: Vec<u64>,
    /// Stationary samples with φ beyond the last bin.
    pub(crate) hist_overflow: u64,
}

impl BlockTally {
    /// An empty block of a run on `layout` with `bins` bins.
    pub(crate) fn new(index: usize, layout: &Layout, bins: usize) -> Self {
        let (points, lags) = (layout.points, layout.lags());
        Self {
            index,
            particles: 0,
            collisions: 0,
            candidates: 0,
            stationary_collisions: 0,
            phi: vec![0.0; points + 1],
            phi_sq: 0.0,
            vacf: vec![0.0; lags + 1],
            phi_acf: vec![0.0; layout.acf().0],
            msd: vec![0.0; lags + 1],
            hist: vec![0; bins],
            hist_overflow: 0,
        }
    }

    /// Adds a particle's c0 at grid time k.
    #[inline]
    pub(crate) fn record(&mut self, k: usize, c0: [f64; 3]) {
        self.phi[k] += dot(c0, c0);
    }

    /// Adds a stationary sample at lag j: velocity `c0`, velocity `c_ref` at s_r, displacement
    /// `r` = ∫_{s_r} c0 ds, into bins of width `bin_width`.
    #[inline]
    pub(crate) fn record_stationary(
        &mut self,
        j: usize,
        c0: [f64; 3],
        c_ref: [f64; 3],
        r: [f64; 3],
        bin_width: f64,
    ) {
        let phi = dot(c0, c0);
        self.phi_sq += phi * phi;
        self.vacf[j] += dot(c0, c_ref);
        self.msd[j] += dot(r, r);
        // φ ≥ 0 and finite, so the cast is exact for the in-range bins.
        let bin = (phi / bin_width) as usize;
        match self.hist.get_mut(bin) {
            Some(n) => *n += 1,
            None => self.hist_overflow += 1,
        }
    }

    /// Adds a particle's stationary φ(s_k), k_r ≤ k ≤ K, to the autocorrelation sums.
    pub(crate) fn record_phi_acf(&mut self, phi: &[f64], stride: usize) {
        for (i, sum) in self.phi_acf.iter_mut().enumerate() {
            let lag = i * stride;
            *sum += phi.iter().zip(&phi[lag..]).map(|(a, b)| a * b).sum::<f64>();
        }
    }

    /// What is wrong with this block as the block `name` of `particles` particles of a run on
    /// `layout` with `bins` bins, as a sentence naming it and the field: an array's length other
    /// than the run's, another particle count, more stationary collisions than collisions or
    /// more collisions than candidates, a histogram that does not count each particle's L + 1
    /// stationary samples once, a negative sum of squares (φ, φ², the φ autocorrelation's
    /// products of φ's, the MSD), or sums that their terms' bounds rule out: a Σφ² below
    /// (Σφ)²/n for its n stationary samples (Cauchy–Schwarz), a stationary Σφ outside what the
    /// histogram allows ([`hist_sum_range`]), a `vacf[j]` beyond `(phi[k_r] phi[k_r + j])^½`
    /// (Cauchy–Schwarz over the particles), a `phi_acf[0]` other than `phi_sq` (both Σφ² over
    /// the stationary samples) or a `phi_acf[i]` above `phi_acf[0]` (Cauchy–Schwarz over the
    /// times).
    /// `None` when it fits; sums that agree in exact arithmetic may differ by [`SLACK`].
    pub(crate) fn misfit(
        &self,
        name: &str,
        layout: &Layout,
        bins: usize,
        particles: u64,
    ) -> Option<String> {
        let (points, lags) = (layout.points, layout.lags());
        let lengths = [
            ("phi", self.phi.len(), points + 1),
            ("vacf", self.vacf.len(), lags + 1),
            ("phi_acf", self.phi_acf.len(), layout.acf().0),
            ("msd", self.msd.len(), lags + 1),
            ("hist", self.hist.len(), bins),
        ];
        if let Some((field, len, want)) = lengths.into_iter().find(|&(_, len, want)| len != want) {
            return Some(format!(
                "{name}'s {field} has {len} values, its config asks for {want}"
            ));
        }
        if self.particles != particles {
            return Some(format!(
                "{name} sums {} particles, its config puts {particles} in it",
                self.particles
            ));
        }
        if self.stationary_collisions > self.collisions {
            return Some(format!(
                "{name} has more stationary_collisions ({}) than collisions ({})",
                self.stationary_collisions, self.collisions
            ));
        }
        if self.collisions > self.candidates {
            return Some(format!(
                "{name} has more collisions ({}) than candidates ({})",
                self.collisions, self.candidates
            ));
        }
        let samples = u128::from(particles) * (lags as u128 + 1);
        let counted =
            self.hist.iter().map(|&c| u128::from(c)).sum::<u128>() + u128::from(self.hist_overflow);
        if counted != samples {
            return Some(format!(
                "{name}'s hist and hist_overflow count {counted} samples, its {particles} \
                 particles at {} stationary times make {samples}",
                lags + 1
            ));
        }
        let squares = [
            ("phi", &self.phi[..]),
            ("phi_sq", std::slice::from_ref(&self.phi_sq)),
            ("phi_acf", &self.phi_acf[..]),
            ("msd", &self.msd[..]),
        ];
        let negative = squares.into_iter().find_map(|(field, sums)| {
            let (k, x) = sums.iter().enumerate().find(|(_, x)| **x < 0.0)?;
            let at = if field == "phi_sq" {
                field.to_owned()
            } else {
                format!("{field}[{k}]")
            };
            Some(format!(
                "{name}'s {at} is {x}, below 0 for a sum of squares"
            ))
        });
        if negative.is_some() {
            return negative;
        }
        // Cauchy–Schwarz: the n = particles · (L + 1) stationary samples of φ, summing to Σφ,
        // have Σφ² ≥ (Σφ)²/n (equality only when all are equal; the slack is the sums'
        // rounding).
        let sum: f64 = self
            .phi
            .get(layout.relax..)
            .unwrap_or_default()
            .iter()
            .sum();
        let least = sum * sum / samples as f64;
        if self.phi_sq < least * (1.0 - SLACK) {
            return Some(format!(
                "{name}'s phi_sq is {}, below the (Σφ)²/n = {} that its {samples} stationary \
                 samples of φ allow",
                self.phi_sq, least
            ));
        }
        let [lo, hi] = hist_sum_range(&self.hist, self.hist_overflow, layout.bin_width);
        if !(lo..=hi).contains(&sum) {
            return Some(format!(
                "{name}'s phi[{}..] sums to {sum}, outside the [{lo}, {hi}] that its hist allows",
                layout.relax
            ));
        }
        let at_relax = self.phi[layout.relax];
        let beyond = self.vacf.iter().enumerate().find(|&(j, c)| {
            let most = (at_relax * self.phi[layout.relax + j]).sqrt();
            c.abs() > most * (1.0 + SLACK)
        });
        if let Some((j, c)) = beyond {
            return Some(format!(
                "{name}'s vacf[{j}] is {c}, beyond the (phi[{}] phi[{}])^½ = {} that its \
                 velocities allow",
                layout.relax,
                layout.relax + j,
                (at_relax * self.phi[layout.relax + j]).sqrt()
            ));
        }
        let zero = self.phi_acf[0];
        if (zero - self.phi_sq).abs() > SLACK * self.phi_sq {
            return Some(format!(
                "{name}'s phi_acf[0] is {zero}, where its phi_sq, the same sum, is {}",
                self.phi_sq
            ));
        }
        self.phi_acf
            .iter()
            .enumerate()
            .find(|&(_, a)| *a > zero * (1.0 + SLACK))
            .map(|(i, a)| format!("{name}'s phi_acf[{i}] is {a}, above its phi_acf[0] = {zero}"))
    }
}

/// The grid and window that turn sums into estimates.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Grid spacing Δs.
    pub ds: f64,
    /// Number of intervals K.
    pub(crate) points: usize,
    /// Relaxation index k_r (stationary samples are k_r..=K).
    pub relax: usize,
    /// Histogram bin width.
    pub(crate) bin_width: f64,
}

impl Layout {
    /// Number of lags L = K − k_r ≥ 1.
    pub(crate) fn lags(&self) -> usize {
        self.points - self.relax
    }

    /// Samples in the first half of the window, ⌈(L+1)/2⌉ (the second has the rest, ≥ 1).
    pub(crate) fn halves(&self) -> usize {
        (self.lags() + 2) / 2
    }

    /// The lags of the φ autocorrelation, (count, stride): every stride-th grid lag from 0 to
    /// half the window, ⌊L/2⌋, at most [`ACF_LAGS`] + 1 of them (so its cost per particle,
    /// (L+1)·count products, stays within a few times the grid's).
    pub(crate) fn acf(&self) -> (usize, usize) {
        let half = self.lags() / 2;
        let stride = half.div_ceil(ACF_LAGS).max(1);
        (half / stride + 1, stride)
    }
}

/// Sums over a set of blocks, all as f64 (counts below 2⁵³ are exact).
#[derive(Debug, Clone)]
struct Sums {
    particles: f64,
    stationary_collisions: f64,
    phi: Vec<f64>,
    phi_sq: f64,
    vacf: Vec<f64>,
    phi_acf: Vec<f64>,
    msd: Vec<f64>,
    hist: Vec<f64>,
    hist_overflow: f64,
}

impl Sums {
    fn of(blocks: &[BlockTally]) -> Self {
        let b0 = &blocks[0];
        let mut s = Self {
            particles: 0.0,
            stationary_collisions: 0.0,
            phi: vec![0.0; b0.phi.len()],
            phi_sq: 0.0,
            vacf: vec![0.0; b0.vacf.len()],
            phi_acf: vec![0.0; b0.phi_acf.len()],
            msd: vec![0.0; b0.msd.len()],
            hist: vec![0.0; b0.hist.len()],
            hist_overflow: 0.0,
        };
        for b in blocks {
            s.add(b, 1.0);
        }
        s
    }

    /// self + sign · block.
    fn add(&mut self, b: &BlockTally, sign: f64) {
        fn axpy(y: &mut [f64], x: &[f64], a: f64) {
            y.iter_mut().zip(x).for_each(|(y, x)| *y += a * x);
        }
        self.particles += sign * b.particles as f64;
        self.stationary_collisions += sign * b.stationary_collisions as f64;
        axpy(&mut self.phi, &b.phi, sign);
        self.phi_sq += sign * b.phi_sq;
        axpy(&mut self.vacf, &b.vacf, sign);
        axpy(&mut self.phi_acf, &b.phi_acf, sign);
        axpy(&mut self.msd, &b.msd, sign);
        self.hist
            .iter_mut()
            .zip(&b.hist)
            .for_each(|(y, &n)| *y += sign * n as f64);
        self.hist_overflow += sign * b.hist_overflow as f64;
    }

    /// The normalised autocorrelation of φ, ρ(t_i) = C(t_i)/C(0) with C(t_i) =
    /// ⟨φ(s)φ(s + t_i)⟩ − φ̄_s² ([`Layout::acf`]).
    fn phi_acf(&self, layout: &Layout, phi_mean: f64) -> Vec<f64> {
        let (_, stride) = layout.acf();
        let cov = |i: usize| {
            let pairs = (layout.lags() + 1 - i * stride) as f64;
            self.phi_acf[i] / (self.particles * pairs) - phi_mean * phi_mean
        };
        let c0 = cov(0);
        (0..self.phi_acf.len()).map(|i| cov(i) / c0).collect()
    }

    /// The estimates from these sums, flattened in the order of [`Summary`]'s fields, with the
    /// relaxation rate from the autocorrelation's lags `fit` ([`rate_lags`]; NaN without).
    fn estimates(&self, layout: &Layout, fit: Option<(usize, usize)>) -> Vec<f64> {
        let n = self.particles;
        let lags = layout.lags();
        let samples = n * (lags + 1) as f64;
        let phi_mean = self.phi[layout.relax..].iter().sum::<f64>() / samples;
        let width = (self.phi_sq / samples - phi_mean * phi_mean)
            .max(0.0)
            .sqrt();
        let window = lags as f64 * layout.ds;
        let rate = self.stationary_collisions / (n * window);
        let quarter = (lags / 4).max(1);
        let j1 = lags - quarter;
        let msd = |j: usize| self.msd[j] / n / phi_mean;
        let d_star = (msd(lags) - msd(j1)) / (6.0 * quarter as f64 * layout.ds);
        let mid = layout.relax + layout.halves();
        let half = |k: std::ops::Range<usize>| {
            let len = k.len() as f64;
            self.phi[k].iter().sum::<f64>() / (n * len)
        };
        let drift = half(mid..layout.points + 1) - half(layout.relax..mid);
        let acf = self.phi_acf(layout, phi_mean);
        let relaxation_rate = fit.map_or(f64::NAN, |(i1, i2)| {
            let dt = ((i2 - i1) * layout.acf().1) as f64 * layout.ds;
            (acf[i1] / acf[i2]).ln() / dt
        });
        let mut out = vec![phi_mean, width, rate, d_star, drift, relaxation_rate];
        out.extend(self.phi.iter().map(|p| p / n));
        out.extend(self.vacf.iter().map(|v| v / self.vacf[0]));
        out.extend((0..=lags).map(msd));
        let per_bin = 1.0 / (samples * layout.bin_width);
        out.extend(self.hist.iter().map(|c| c * per_bin));
        out.push(self.hist_overflow / samples);
        out.extend(acf);
        out
    }
}

/// The lags (i1, i2) of the relaxation rate: the first where ρ falls to e^{−1}
/// ([`RATE_FIT`].0) and the first after it where ρ falls to e^{−2} (.1); `None` when ρ does not
/// fall that far within half the window.
fn rate_lags(acf: &[f64]) -> Option<(usize, usize)> {
    let below = |level: f64, from: usize| (from..acf.len()).find(|&i| acf[i] <= level);
    let i1 = below(RATE_FIT.0, 1)?;
    let i2 = below(RATE_FIT.1, i1 + 1)?;
    Some((i1, i2))
}

/// Estimates with jackknife errors (module docs). Series are on the grid `s` (φ̄) and on the
/// lags `lag` (C, MSD*).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Particles summed.
    pub(crate) particles: u64,
    /// Blocks summed.
    pub(crate) blocks: usize,
    /// Hard-sphere collisions.
    pub(crate) collisions: u64,
    /// Candidates of the majorant process.
    pub(crate) candidates: u64,
    /// Stationary φ̄_s.
    pub phi_mean: f64,
    /// Its standard error.
    pub phi_mean_err: f64,
    /// The drift of φ̄ across the window: second half minus first half (module docs).
    pub drift: f64,
    /// Its standard error.
    pub drift_err: f64,
    /// Whether the window's halves agree, |drift| ≤ [`STATIONARITY_Z`] drift_err: false means
    /// the run had not relaxed and φ̄_s (and what else the window gives) is biased. `None`
    /// (JSON `null`) for some of a run's blocks (a shard, a partial merge, a run still
    /// arriving): the verdict is the whole run's, since a few blocks' jackknife error is itself
    /// too uncertain for the test (two blocks fail it about one time in five).
    pub stationary: Option<bool>,
    /// Δφ_s = (⟨φ²⟩_s − φ̄_s²)^½, the width of P(φ).
    pub phi_width: f64,
    /// Its standard error.
    pub phi_width_err: f64,
    /// Collisions per particle per unit s in the stationary window.
    pub collision_rate: f64,
    /// Its standard error.
    pub collision_rate_err: f64,
    /// D* = MSD slope/6 (4.7, 4.11), when the velocity has decorrelated ([`DECORRELATED`]).
    pub d_star: Option<f64>,
    /// Its standard error.
    pub d_star_err: Option<f64>,
    /// The grid s_k.
    pub s: Vec<f64>,
    /// φ̄(s_k).
    pub phi: Vec<f64>,
    /// Its standard errors.
    pub phi_err: Vec<f64>,
    /// Start of the stationary window s_r.
    pub s_relax: f64,
    /// Lags τ_j = s − s_r.
    pub lag: Vec<f64>,
    /// C(τ_j).
    pub vacf: Vec<f64>,
    /// Its standard errors.
    pub vacf_err: Vec<f64>,
    /// MSD*(τ_j) in units of ℓ².
    pub msd: Vec<f64>,
    /// Its standard errors.
    pub msd_err: Vec<f64>,
    /// Histogram bin width (bins start at φ = 0).
    pub hist_bin_width: f64,
    /// P(φ) on the bins (normalised over all samples, overflow included).
    pub hist_density: Vec<f64>,
    /// Its standard errors.
    pub hist_density_err: Vec<f64>,
    /// Fraction of the samples beyond the last bin.
    pub(crate) hist_overflow: f64,
    /// The relaxation rate of φ: the log-slope of its stationary autocorrelation between the
    /// levels [`RATE_FIT`] (module docs); `None` when it does not decay that far within half
    /// the window.
    pub relaxation_rate: Option<f64>,
    /// Its standard error.
    pub relaxation_rate_err: Option<f64>,
    /// The lags t_i of the φ autocorrelation.
    pub(crate) phi_acf_lag: Vec<f64>,
    /// ρ(t_i) = C(t_i)/C(0), C the stationary autocovariance of φ.
    pub(crate) phi_acf: Vec<f64>,
    /// Its standard errors.
    pub(crate) phi_acf_err: Vec<f64>,
}

impl Summary {
    /// Whether every estimate is finite (D* and its error where present). A run's always are,
    /// within the parameters' ranges; a part edited by hand may not be.
    pub(crate) fn is_finite(&self) -> bool {
        let scalars = [
            self.phi_mean,
            self.phi_mean_err,
            self.drift,
            self.drift_err,
            self.phi_width,
            self.phi_width_err,
            self.collision_rate,
            self.collision_rate_err,
            self.s_relax,
            self.hist_bin_width,
            self.hist_overflow,
        ];
        let series = [
            &self.s,
            &self.phi,
            &self.phi_err,
            &self.lag,
            &self.vacf,
            &self.vacf_err,
            &self.msd,
            &self.msd_err,
            &self.hist_density,
            &self.hist_density_err,
            &self.phi_acf_lag,
            &self.phi_acf,
            &self.phi_acf_err,
        ];
        scalars
            .iter()
            .chain(self.d_star.iter())
            .chain(self.d_star_err.iter())
            .chain(self.relaxation_rate.iter())
            .chain(self.relaxation_rate_err.iter())
            .chain(series.into_iter().flatten())
            .all(|x| x.is_finite())
    }

    /// True for a run judged not [`Summary::stationary`] (false where there is no verdict).
    pub fn drifted(&self) -> bool {
        self.stationary == Some(false)
    }

    /// For a run that is not [`Summary::stationary`], the sentence that says so; `None` too
    /// where there is no verdict.
    pub fn not_stationary(&self) -> Option<String> {
        let end = self.s.last().copied().unwrap_or(self.s_relax);
        self.drifted().then(|| {
            format!(
                "not stationary: φ̄ drifts by {:.2e} ± {:.1e} between the halves of the window \
                 [{}, {end}], more than {STATIONARITY_Z} standard errors: the run had not \
                 relaxed and φ̄_s is biased; lengthen --s-max or --s-relax",
                self.drift, self.drift_err, self.s_relax,
            )
        })
    }

    /// The estimates over `blocks` (at least two, all of the same shape) on `layout`; with a
    /// stationarity verdict only when they are `complete`, all of the run's blocks.
    ///
    /// # Panics
    /// If fewer than two blocks are given (the caller guarantees two or more).
    pub(crate) fn new(blocks: &[BlockTally], layout: &Layout, complete: bool) -> Self {
        assert!(blocks.len() >= 2, "a jackknife needs two blocks or more");
        let all = Sums::of(blocks);
        let phi_mean = all.phi[layout.relax..].iter().sum::<f64>()
            / (all.particles * (layout.lags() + 1) as f64);
        let fit = rate_lags(&all.phi_acf(layout, phi_mean));
        let est = all.estimates(layout, fit);
        let nb = blocks.len() as f64;
        let mut sq = vec![0.0; est.len()];
        let mut mean = vec![0.0; est.len()];
        let leave_out: Vec<Vec<f64>> = blocks
            .iter()
            .map(|b| {
                let mut s = all.clone();
                s.add(b, -1.0);
                s.estimates(layout, fit)
            })
            .collect();
        for e in &leave_out {
            mean.iter_mut().zip(e).for_each(|(m, x)| *m += x / nb);
        }
        for e in &leave_out {
            sq.iter_mut()
                .zip(e.iter().zip(&mean))
                .for_each(|(q, (x, m))| *q += (x - m) * (x - m));
        }
        let err: Vec<f64> = sq.iter().map(|q| (q * (nb - 1.0) / nb).sqrt()).collect();

        let lags = layout.lags();
        let k = layout.points + 1;
        let l = lags + 1;
        let bins = blocks[0].hist.len();
        let (v, e) = (&est[6..], &err[6..]);
        let acf0 = k + 2 * l + bins + 1;
        let (count, stride) = layout.acf();
        let rate = (est[5].is_finite() && err[5].is_finite()).then_some((est[5], err[5]));
        let quarter = (lags / 4).max(1);
        let decorrelated = v[k + lags - quarter] <= DECORRELATED;
        Self {
            particles: blocks.iter().map(|b| b.particles).sum(),
            blocks: blocks.len(),
            collisions: blocks.iter().map(|b| b.collisions).sum(),
            candidates: blocks.iter().map(|b| b.candidates).sum(),
            phi_mean: est[0],
            phi_mean_err: err[0],
            drift: est[4],
            drift_err: err[4],
            stationary: complete.then(|| est[4].abs() <= STATIONARITY_Z * err[4]),
            phi_width: est[1],
            phi_width_err: err[1],
            collision_rate: est[2],
            collision_rate_err: err[2],
            d_star: decorrelated.then_some(est[3]),
            d_star_err: decorrelated.then_some(err[3]),
            s: (0..k).map(|i| i as f64 * layout.ds).collect(),
            phi: v[..k].to_vec(),
            phi_err: e[..k].to_vec(),
            s_relax: layout.relax as f64 * layout.ds,
            lag: (0..l).map(|j| j as f64 * layout.ds).collect(),
            vacf: v[k..k + l].to_vec(),
            vacf_err: e[k..k + l].to_vec(),
            msd: v[k + l..k + 2 * l].to_vec(),
            msd_err: e[k + l..k + 2 * l].to_vec(),
            hist_bin_width: layout.bin_width,
            hist_density: v[k + 2 * l..k + 2 * l + bins].to_vec(),
            hist_density_err: e[k + 2 * l..k + 2 * l + bins].to_vec(),
            hist_overflow: v[k + 2 * l + bins],
            relaxation_rate: rate.map(|r| r.0),
            relaxation_rate_err: rate.map(|r| r.1),
            phi_acf_lag: (0..count)
                .map(|i| (i * stride) as f64 * layout.ds)
                .collect(),
            phi_acf: v[acf0..acf0 + count].to_vec(),
            phi_acf_err: e[acf0..acf0 + count].to_vec(),
        }
    }
}
