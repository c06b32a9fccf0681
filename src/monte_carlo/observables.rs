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
//! - the velocity autocorrelation C(τ_j) = ⟨c0(s_r + τ_j)·c0(s_r)⟩/⟨c0²(s_r)⟩, τ_j = j Δs;
//! - the mean square displacement in units of ℓ = ⟨v0²⟩_s^½/ν_c (Sec. IV): dr*/ds = c0/φ̄_s^½
//!   (module docs of `monte_carlo`), so MSD*(τ) = ⟨|∫_{s_r}^{s_r+τ} c0 ds|²⟩/φ̄_s, ballistic
//!   MSD* → τ² for ω_D τ ≪ 1 and 6D*τ for ω_D τ ≫ 1 (4.12);
//! - D* = (1/6) dMSD*/dτ from the slope over the last quarter of the lags, reported only where
//!   it is finite in the sense of (4.7): C(τ) has fallen below [`DECORRELATED`] at the start of
//!   that quarter (for C = e^{−ω_D τ} the slope is then within 5 % of 6D*);
//! - the collision rate per unit s in the stationary window, which for ξ* = 0 must equal
//!   3(1+φ̄_s)^½/(8h) (the Maxwellian average of 3⟨|c0 − c1|⟩/(8h⟨c⟩)).

use serde::{Deserialize, Serialize};

use super::bath::dot;

/// The velocity autocorrelation below which the MSD slope is reported as D*.
pub const DECORRELATED: f64 = 0.05;

/// The sums of one block of particles (sufficient statistics; see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlockTally {
    /// The block's index in 0..blocks.
    pub index: usize,
    /// Number of particles summed.
    pub particles: u64,
    /// Hard-sphere collisions over the whole run.
    pub collisions: u64,
    /// Candidates of the majorant process (collisions + null events).
    pub candidates: u64,
    /// Collisions in the stationary window (s_r, s_max].
    pub stationary_collisions: u64,
    /// Σ c0²(s_k), k = 0..=K.
    pub phi: Vec<f64>,
    /// Σ c0⁴ over the stationary samples k_r ≤ k ≤ K.
    pub phi_sq: f64,
    /// Σ c0(s_r + τ_j)·c0(s_r), j = 0..=L (L = K − k_r).
    pub vacf: Vec<f64>,
    /// Σ |∫_{s_r}^{s_r+τ_j} c0 ds|², j = 0..=L.
    pub msd: Vec<f64>,
    /// Counts of the stationary samples of φ = c0² in the bins [i w, (i+1) w).
    pub hist: Vec<u64>,
    /// Stationary samples with φ beyond the last bin.
    pub hist_overflow: u64,
}

impl BlockTally {
    /// An empty block with `points` + 1 grid times, `lags` + 1 lags and `bins` bins.
    pub fn new(index: usize, points: usize, lags: usize, bins: usize) -> Self {
        Self {
            index,
            particles: 0,
            collisions: 0,
            candidates: 0,
            stationary_collisions: 0,
            phi: vec![0.0; points + 1],
            phi_sq: 0.0,
            vacf: vec![0.0; lags + 1],
            msd: vec![0.0; lags + 1],
            hist: vec![0; bins],
            hist_overflow: 0,
        }
    }

    /// Adds a particle's c0 at grid time k.
    #[inline]
    pub fn record(&mut self, k: usize, c0: [f64; 3]) {
        self.phi[k] += dot(c0, c0);
    }

    /// Adds a stationary sample at lag j: velocity `c0`, velocity `c_ref` at s_r, displacement
    /// `r` = ∫_{s_r} c0 ds, into bins of width `bin_width`.
    #[inline]
    pub fn record_stationary(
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

    /// True when the vectors have the lengths of a run with these sizes.
    pub fn has_shape(&self, points: usize, lags: usize, bins: usize) -> bool {
        self.phi.len() == points + 1
            && self.vacf.len() == lags + 1
            && self.msd.len() == lags + 1
            && self.hist.len() == bins
    }
}

/// The grid and window that turn sums into estimates.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Grid spacing Δs.
    pub ds: f64,
    /// Number of intervals K.
    pub points: usize,
    /// Relaxation index k_r (stationary samples are k_r..=K).
    pub relax: usize,
    /// Histogram bin width.
    pub bin_width: f64,
}

impl Layout {
    /// Number of lags L = K − k_r ≥ 1.
    pub fn lags(&self) -> usize {
        self.points - self.relax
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
        axpy(&mut self.msd, &b.msd, sign);
        self.hist
            .iter_mut()
            .zip(&b.hist)
            .for_each(|(y, &n)| *y += sign * n as f64);
        self.hist_overflow += sign * b.hist_overflow as f64;
    }

    /// The estimates from these sums, flattened in the order of [`Summary`]'s fields.
    fn estimates(&self, layout: &Layout) -> Vec<f64> {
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
        let mut out = vec![phi_mean, width, rate, d_star];
        out.extend(self.phi.iter().map(|p| p / n));
        out.extend(self.vacf.iter().map(|v| v / self.vacf[0]));
        out.extend((0..=lags).map(msd));
        let per_bin = 1.0 / (samples * layout.bin_width);
        out.extend(self.hist.iter().map(|c| c * per_bin));
        out.push(self.hist_overflow / samples);
        out
    }
}

/// Estimates with jackknife errors (module docs). Series are on the grid `s` (φ̄) and on the
/// lags `lag` (C, MSD*).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Particles summed.
    pub particles: u64,
    /// Blocks summed.
    pub blocks: usize,
    /// Hard-sphere collisions.
    pub collisions: u64,
    /// Candidates of the majorant process.
    pub candidates: u64,
    /// Stationary φ̄_s.
    pub phi_mean: f64,
    /// Its standard error.
    pub phi_mean_err: f64,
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
    pub hist_overflow: f64,
}

impl Summary {
    /// Whether every estimate is finite (D* and its error where present). A run's always are,
    /// within the parameters' ranges; a part edited by hand may not be.
    pub fn is_finite(&self) -> bool {
        let scalars = [
            self.phi_mean,
            self.phi_mean_err,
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
        ];
        scalars
            .iter()
            .chain(self.d_star.iter())
            .chain(self.d_star_err.iter())
            .chain(series.into_iter().flatten())
            .all(|x| x.is_finite())
    }

    /// The estimates over `blocks` (at least two, all of the same shape) on `layout`.
    ///
    /// # Panics
    /// If fewer than two blocks are given (the caller guarantees two or more).
    pub fn new(blocks: &[BlockTally], layout: &Layout) -> Self {
        assert!(blocks.len() >= 2, "a jackknife needs two blocks or more");
        let all = Sums::of(blocks);
        let est = all.estimates(layout);
        let nb = blocks.len() as f64;
        let mut sq = vec![0.0; est.len()];
        let mut mean = vec![0.0; est.len()];
        let leave_out: Vec<Vec<f64>> = blocks
            .iter()
            .map(|b| {
                let mut s = all.clone();
                s.add(b, -1.0);
                s.estimates(layout)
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
        let (v, e) = (&est[4..], &err[4..]);
        let quarter = (lags / 4).max(1);
        let decorrelated = est[4 + k + lags - quarter] <= DECORRELATED;
        Self {
            particles: blocks.iter().map(|b| b.particles).sum(),
            blocks: blocks.len(),
            collisions: blocks.iter().map(|b| b.collisions).sum(),
            candidates: blocks.iter().map(|b| b.candidates).sum(),
            phi_mean: est[0],
            phi_mean_err: err[0],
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
        }
    }
}
