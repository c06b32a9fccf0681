//! Monte Carlo of the Boltzmann–Lorentz equation: N independent heavy impurities in a bath in
//! its homogeneous cooling state, the direct test of the phase transition the paper asks for
//! (Sec. V). Independent of both theories: no friction, noise or maximum-entropy closure for
//! the impurity enters, only the hard-sphere collision rule and rate.
//!
//! # Model
//! Velocities are scaled by the bath's v_f(t) = ⟨v²⟩^½: c = v/v_f. The bath is the Maxwellian
//! f(c) = (3/2π)^{3/2} e^{−3c²/2} (⟨c²⟩ = 1, the maximum-entropy fluid (a28)); time is the
//! paper's s, ds = ν_c dt (2.5).
//!
//! - **Free flight.** Between collisions v0 is constant while the bath cools,
//!   ∂_t ln v_f = −ξ/2 (2.2), so dc0/ds = (ξ*/2) c0 with ξ* = ξ/ν_c (2.5), integrated exactly:
//!   c0(s + τ) = c0(s) e^{ξ*τ/2}.
//! - **Collisions** with a bath particle c1 at impact direction σ̂ (g = c0 − c1 approaching,
//!   g·σ̂ > 0): c0′ = c0 − 2h (g·σ̂) σ̂, from (a8)–(a9) with h = μ(1 + α0)/2 (2.3); the bath
//!   particle is not updated (Lorentz limit).
//! - **Rate.** The Enskog–Lorentz collision operator (a6) gives the impurity–fluid collision
//!   frequency at fixed v0: ν(v0) = n σ̄² g0 ∫d³v1 f(v1) ∫dΩ Θ(g·σ̂)(g·σ̂)
//!   = n σ̄² g0 π ⟨|v0 − v1|⟩_{v1}, since ∫dΩ Θ(g·σ̂)(g·σ̂) = π|g|. With
//!   ν_c = (8/3) h n π σ̄² g0 ⟨v⟩ (2.3), the rate per unit s is
//!
//!   ```text
//!   ν(v0)/ν_c = 3⟨|v0 − v1|⟩/(8h⟨v⟩) = 3⟨|c0 − c1|⟩_{c1}/(8h⟨c⟩),   ⟨c⟩ = (8/3π)^½,
//!   ```
//!
//!   (the ratio is scale free, so it holds in scaled velocities at every t), i.e. the density
//!   per unit s, d³c1 and dΩ is K f(c1)Θ(g·σ̂)(g·σ̂) with K = 3/(8πh⟨c⟩). It grows with |c0|: the
//!   true hard-sphere rate, not a mean rate (with a velocity-independent rate there is no
//!   transition; Ben-Naim & Krapivsky, cond-mat/0203099). Collisions are drawn by exact
//!   thinning of a majorant process ([`collision`] proves the bound), with no time step.
//!
//! - **Position.** dr/dt = v0 and r* = r/ℓ, ℓ = ⟨v0²⟩_s^½/ν_c (Sec. IV). Both ⟨v0²⟩_s^½ =
//!   φ̄_s^½ v_f and ν_c are ∝ v_f, so ℓ is constant in time and dr*/ds = v0/(ℓν_c) = c0/φ̄_s^½.
//!   Then ⟨|Δr*|²⟩ = ⟨|∫c0 ds|²⟩/φ̄_s, consistent with (4.2) and (4.11):
//!   ∂_s⟨|Δr*|²⟩ = (2/φ̄_s)∫₀^s⟨c0(s′)·c0(s)⟩ds′ = 6D*(s) in the stationary state.
//!
//! # Run
//! Each particle starts from a Maxwellian with ⟨c0²⟩ = φ0 (default) or from |c0|² = φ0 in a
//! random direction ([`Start`]), runs to s_max, and is observed on
//! the grid s_k = k s_max/K; samples from s_r (the relaxation time, rounded to the grid) on
//! are averaged as stationary ([`observables`] lists the estimates and their errors). By
//! default s_r and s_max come from the slowest relaxation rate the theories predict
//! ([`schedule`]), and every summary says whether the two halves of the window agree
//! ([`Summary::stationary`]). Each
//! particle has its own random stream from (seed, index) ([`bath::Stream`]); within a block
//! particles run two at a time, side by side in the lanes of SSE2 registers for speed
//! ([`collision::Dynamics::run`]), and are summed in index order; blocks run in parallel
//! (rayon) and are summed in block order, so the output is bit for bit the same for any thread
//! count and for any sharding merged back ([`shard`]).
//!
//! # Live use (the dashboard)
//! Run off the UI thread with a shared [`Control`]: [`Control::cancel`] stops the run within
//! one grid step ([`Cancelled`]); [`Control::particles_done`] and [`Control::collisions`] are
//! progress counters (total: [`Config::shard_particles`]). For error bars that shrink as the
//! run goes, run blocks one at a time with [`run_tally_block`], fold them with
//! [`Tally::merge`] and redraw [`Tally::summary`] (available from two blocks on); the result
//! after all blocks is identical to [`run`]'s.
//!
//! # Clusters
//! `--shard i/n` runs the blocks b ≡ i (mod n) and `hcs mc merge` combines the parts exactly
//! (the JSON carries every block's sums). A Slurm job array:
//!
//! ```text
//! #!/bin/bash
//! #SBATCH --job-name=hcs-mc --array=0-15 --cpus-per-task=8 --time=01:00:00
//! export RAYON_NUM_THREADS=$SLURM_CPUS_PER_TASK
//! hcs mc --xi 1.5 --h 0.01 --particles 1000000 --s-max 100 --blocks 128 --seed 42 \
//!     --shard "$SLURM_ARRAY_TASK_ID/16" > part-$SLURM_ARRAY_TASK_ID.json
//! # afterwards: sbatch --dependency=afterok:<jobid> --wrap 'hcs mc merge part-*.json > mc.json'
//! ```
//!
//! With GNU parallel on a few hosts (`{#}` counts from 1):
//!
//! ```text
//! seq 0 15 | parallel -S host1,host2 'RAYON_NUM_THREADS=1 hcs mc --xi 1.5 --h 0.01 \
//!     --particles 1000000 --blocks 64 --seed 42 --shard {}/16 > part-{}.json' \
//!     && hcs mc merge part-*.json > mc.json
//! ```
//!
//! A shard runs its blocks one a thread ([`run`]), so it keeps at most as many threads busy as
//! it has blocks: 16 shards of 8 CPUs need `--blocks` ≥ 128; GNU parallel runs one job a core,
//! so each job gets one thread ([`crate::threads`]).
//!
//! Every shard must use the same parameters, `--particles`, `--blocks` and `--seed`
//! (`merge` checks it); each shard needs at least two blocks (n ≤ blocks/2).

pub(crate) mod bath;
pub mod cli;
pub(crate) mod collision;
pub(crate) mod observables;
pub(crate) mod schedule;
pub mod shard;
pub mod theory;

use hcs_model::params::{ParamError, Params};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use bath::{Stream, dot};
use collision::{Dynamics, Impurity};
pub use observables::{BlockTally, Layout, Summary};
pub use schedule::Schedule;
pub use shard::{MergeError, Shard};
pub use theory::Theory;

/// The initial velocity distribution of the impurities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// Maxwellian with ⟨c0²⟩ = φ0 (the default).
    Maxwellian,
    /// Sharp, |c0|² = φ0 in a uniform random direction (P(φ, 0) = δ(φ − φ0), as in (3.6)):
    /// in the ordered phase it relaxes in O(1) time, while a Maxwellian's slow particles first
    /// have to escape φ ≈ 0 at the rate ξ* − 1.
    Sharp,
}

/// The largest φ0: the error bars square sums of φ, so φ0 ≤ 10¹⁰⁰ keeps them finite (far above
/// any physical start: φ_s ≤ 1.6 ξ*² ≤ 1.6 × 10¹²).
pub const PHI0_MAX: f64 = 1e100;

/// The shortest run, in s: it keeps the grid step s_max/K ≥ 10⁻¹¹, far from underflow, so the
/// collision rate and D* (divided by the window's length) are finite.
pub(crate) const S_MAX_MIN: f64 = 1e-6;

/// The ranges of the fields of a [`Spec`], in the words of [`Spec::validate`]'s errors: each
/// is both what the check says and what `hcs mc`'s flag says when its text is not a number.
pub(crate) mod range {
    use hcs_model::params::Domain;

    /// The range of the histogram's upper end: with bins of width hist_max/bins the densities
    /// count/(samples · width) stay finite and nonzero for any accepted run, so no sample's mass is
    /// lost to underflow or overflow (φ above hist_max goes to the overflow count). `hcs md`'s
    /// histogram has the same.
    pub(crate) const HIST_MAX: Domain =
        Domain::closed(1e-100, 1e100, "a finite number in [1e-100, 1e100]");

    /// The range of h, in the words of [`super::Spec::validate`]'s errors (and of `--h`'s): the model's
    /// [`hcs_model::params::H_DOMAIN`] without h = 0.
    pub(crate) const H: &str = "a finite number in (0, 1) for the Monte Carlo";

    /// The range of φ0: (0, [`super::PHI0_MAX`]].
    pub(crate) const PHI0: &str = "a finite number in (0, 1e100]";

    /// The range of s_max: at least [`super::S_MAX_MIN`].
    pub(crate) const S_MAX: &str = "a finite number ≥ 1e-6";

    /// The range of s_relax.
    pub(crate) const S_RELAX: &str = "a finite number in [0, s-max)";

    /// The range of the grid intervals K.
    pub(crate) const POINTS: &str = "an integer in [2, 100000]";

    /// The range of the blocks.
    pub(crate) const BLOCKS: &str = "an integer in [2, 10000]";

    /// The range of the particles N.
    pub(crate) const PARTICLES: &str = "an integer ≥ blocks";

    /// The range of the histogram's bins.
    pub(crate) const HIST_BINS: &str = "an integer in [1, 100000]";
}

/// What a caller asks for; [`Spec::validate`] turns it into a [`Config`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spec {
    /// ξ* ∈ [0, 10⁶].
    pub xi: f64,
    /// h ∈ (0, 1).
    pub h: f64,
    /// Initial ⟨c0²⟩ ∈ (0, [`PHI0_MAX`]].
    pub phi0: f64,
    /// Initial distribution (with mean φ0).
    pub start: Start,
    /// Number of impurities N ≥ blocks.
    pub particles: u64,
    /// Length of the run in s, ≥ [`S_MAX_MIN`]; `None`: the [`Schedule`]'s.
    pub s_max: Option<f64>,
    /// Start of the stationary window, in [0, s_max); `None`: the [`Schedule`]'s, at most
    /// s_max/2.
    pub s_relax: Option<f64>,
    /// Grid intervals K ∈ [2, 10⁵].
    pub points: usize,
    /// Blocks of particles for the error bars, in [2, 10⁴].
    pub blocks: usize,
    /// Seed of the random streams.
    pub seed: u64,
    /// Histogram bins ∈ [1, 10⁵].
    pub hist_bins: usize,
    /// Upper end of the histogram, in [`range::HIST_MAX`]; `None`: [`default_hist_max`].
    pub hist_max: Option<f64>,
}

impl Spec {
    /// A run at (ξ*, h) with the CLI's defaults: Maxwellian start with φ0 = 1, N = 10⁴, the
    /// [`Schedule`]'s relaxation and window, K = 200, 32 blocks, seed 1, 200 bins.
    pub fn new(xi: f64, h: f64) -> Self {
        Self {
            xi,
            h,
            phi0: 1.0,
            start: Start::Maxwellian,
            particles: 10_000,
            s_max: None,
            s_relax: None,
            points: 200,
            blocks: 32,
            seed: 1,
            hist_bins: 200,
            hist_max: None,
        }
    }

    /// The estimated work of the run, in events (collision candidates and the ends of the
    /// parts of the grid's stretches): particles · (s_max · (rate + ξ*/2) + points). The
    /// candidate rate per unit s is about 3(1 + φ)^½/(8h⟨c⟩) (ν(c0)/ν_c = 3⟨|c0 − c1|⟩/(8h⟨c⟩) ≤
    /// 3(|c0|² + 1)^½/(8h⟨c⟩), [`collision`]), taken at ⟨c0²⟩ = φ = max(φ_s, φ0) with the
    /// maximum-entropy φ_s; a stretch Δs = s_max/points has ⌈Δs ξ*/2⌉ ≤ Δs ξ*/2 + 1 parts
    /// ([`collision`]). +∞ outside the model's domain.
    pub(crate) fn events(&self) -> f64 {
        let Ok(params) = Params::new(self.xi, self.h) else {
            return f64::INFINITY;
        };
        let phi = hcs_model::maxent::stationary(params).phi.max(self.phi0);
        let rate = 3.0 * (1.0 + phi).sqrt() / (8.0 * self.h * bath::MEAN_SPEED);
        let (s_max, _) = self.window(params);
        self.particles as f64 * (s_max * (rate + 0.5 * self.xi) + self.points as f64)
    }

    /// (s_max, s_relax) as given, or from the [`Schedule`] at `params` where not (module docs
    /// of [`schedule`]).
    fn window(&self, params: Params) -> (f64, f64) {
        let schedule =
            (self.s_max.is_none() || self.s_relax.is_none()).then(|| Schedule::new(params));
        let s_max = self.s_max.or(schedule.map(|s| s.s_max)).unwrap_or(f64::NAN);
        let s_relax = self
            .s_relax
            .or(schedule.map(|s| s.s_relax.min(0.5 * s_max)))
            .unwrap_or(f64::NAN);
        (s_max, s_relax)
    }

    /// Validates every field (ranges in the field docs).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] (or [`ParamError::CountOutOfRange`] for the integers) naming
    /// the first bad field by its CLI name (`h`, `xi`, `phi0`, `particles`, `s-max`, `s-relax`,
    /// `points`, `blocks`, `hist-bins`, `hist-max`).
    pub fn validate(&self) -> Result<Config, ParamError> {
        let need = ParamError::need;
        let count = ParamError::need_count;
        // h first: the model's own range for h, [0, 1), is wider than the Monte Carlo's.
        need("h", range::H, self.h, self.h > 0.0 && self.h < 1.0)?;
        let params = Params::new(self.xi, self.h)?;
        need(
            "phi0",
            range::PHI0,
            self.phi0,
            self.phi0 > 0.0 && self.phi0 <= PHI0_MAX,
        )?;
        let (s_max, s_relax) = self.window(params);
        need("s-max", range::S_MAX, s_max, s_max >= S_MAX_MIN)?;
        need(
            "s-relax",
            range::S_RELAX,
            s_relax,
            (0.0..s_max).contains(&s_relax),
        )?;
        count(
            "points",
            range::POINTS,
            self.points as u64,
            (2..=100_000).contains(&self.points),
        )?;
        count(
            "blocks",
            range::BLOCKS,
            self.blocks as u64,
            (2..=10_000).contains(&self.blocks),
        )?;
        count(
            "particles",
            range::PARTICLES,
            self.particles,
            self.particles >= self.blocks as u64,
        )?;
        count(
            "hist-bins",
            range::HIST_BINS,
            self.hist_bins as u64,
            (1..=100_000).contains(&self.hist_bins),
        )?;
        let hist_max = self
            .hist_max
            .unwrap_or_else(|| default_hist_max(params.xi(), params.h()));
        range::HIST_MAX.check("hist-max", hist_max)?;
        let ds = s_max / self.points as f64;
        let relax = ((s_relax / ds).round() as usize).min(self.points - 1);
        Ok(Config {
            xi: params.xi(),
            h: params.h(),
            phi0: self.phi0,
            start: self.start,
            particles: self.particles,
            s_max,
            relax,
            points: self.points,
            blocks: self.blocks,
            seed: self.seed,
            hist_bins: self.hist_bins,
            hist_max,
        })
    }
}

/// The default upper end of the histogram: 5 × a scale of φ_s that needs no solver,
/// max(h/(1−h), h/max(1−ξ*, √h), 1.6(ξ*² − 1)) (equipartition (2.8a) at ξ* = 0; the normal
/// phase h/(1−ξ*) (2.8b) capped by the critical √h; the ordered phase φ_0s ≤ 1.6(ξ*² − 1),
/// since γ*(φ) ≥ 1 and grows like 0.81 φ^½), within [`range::HIST_MAX`] (the clamp acts only at
/// h < 2·10⁻¹⁰¹). The run keeps the overflow count.
pub(crate) fn default_hist_max(xi: f64, h: f64) -> f64 {
    let normal = h / (1.0 - xi).max(h.sqrt());
    let ordered = 1.6 * (xi * xi - 1.0);
    (5.0 * (h / (1.0 - h)).max(normal).max(ordered)).clamp(range::HIST_MAX.min, range::HIST_MAX.max)
}

/// A validated run (see [`Spec`]); serialised into every output so parts can be merged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Config {
    xi: f64,
    h: f64,
    phi0: f64,
    start: Start,
    particles: u64,
    s_max: f64,
    /// The relaxation index k_r on the grid.
    relax: usize,
    points: usize,
    blocks: usize,
    seed: u64,
    hist_bins: usize,
    hist_max: f64,
}

impl Config {
    /// The spec this config came from (with s_relax on the grid): validating it gives the
    /// config back, which checks a config read from a file.
    pub fn spec(&self) -> Spec {
        Spec {
            xi: self.xi,
            h: self.h,
            phi0: self.phi0,
            start: self.start,
            particles: self.particles,
            s_max: Some(self.s_max),
            s_relax: Some(self.relax as f64 * self.s_max / self.points as f64),
            points: self.points,
            blocks: self.blocks,
            seed: self.seed,
            hist_bins: self.hist_bins,
            hist_max: Some(self.hist_max),
        }
    }

    /// ξ* and h.
    pub(crate) fn params(&self) -> Params {
        Params::new(self.xi, self.h).expect("a config holds valid parameters")
    }

    /// The theories' predictions for this run ([`Theory`]), on the lags of `summary`.
    pub fn theory(&self, summary: &Summary) -> Theory {
        Theory::new(self.params(), &summary.lag)
    }

    /// Number of particles N.
    pub(crate) fn particles(&self) -> u64 {
        self.particles
    }

    /// Number of blocks.
    pub fn blocks(&self) -> usize {
        self.blocks
    }

    /// Grid intervals K.
    pub fn points(&self) -> usize {
        self.points
    }

    /// Histogram bins.
    pub(crate) fn hist_bins(&self) -> usize {
        self.hist_bins
    }

    /// The grid and window of the estimates.
    pub fn layout(&self) -> Layout {
        Layout {
            ds: self.s_max / self.points as f64,
            points: self.points,
            relax: self.relax,
            bin_width: self.hist_max / self.hist_bins as f64,
        }
    }

    /// The particle indices of block `b`: ⌊bN/n_b⌋ .. ⌊(b+1)N/n_b⌋.
    pub(crate) fn block_particles(&self, b: usize) -> std::ops::Range<u64> {
        let cut = |b: usize| (b as u128 * u128::from(self.particles) / self.blocks as u128) as u64;
        cut(b)..cut(b + 1)
    }

    /// Number of particles in a shard's blocks.
    pub(crate) fn shard_particles(&self, shard: Shard) -> u64 {
        shard
            .blocks(self.blocks)
            .map(|b| self.block_particles(b).count() as u64)
            .sum()
    }
}

pub use crate::control::{Cancelled, Control};

/// The sums of some blocks of one run, in block order (see [`shard`] for the merge).
pub type Tally = crate::shard::Tally<Config>;

impl Tally {
    /// The estimates with errors; `None` with fewer than two blocks (no error bar yet). The
    /// stationarity verdict only when every block is present ([`Summary::stationary`]).
    pub fn summary(&self) -> Option<Summary> {
        (self.blocks().len() >= 2)
            .then(|| Summary::new(self.blocks(), &self.config().layout(), self.is_complete()))
    }
}

/// Runs the blocks of `shard` in parallel on the current rayon pool.
///
/// # Errors
/// [`Cancelled`] when `control` was cancelled before the run ended.
pub fn run(config: &Config, shard: Shard, control: &Control) -> Result<Tally, Cancelled> {
    let blocks: Vec<usize> = shard.blocks(config.blocks).collect();
    let blocks = blocks
        .par_iter()
        .map(|&b| run_block(config, b, control))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Tally::new(*config, blocks))
}

/// Runs one block (sequentially): a [`Tally`] of that block alone, to merge with others (a
/// dashboard can accumulate blocks one by one and show the error bars as they shrink).
///
/// # Errors
/// [`Cancelled`] when `control` was cancelled.
///
/// # Panics
/// If `block` ≥ `config.blocks()`.
pub fn run_tally_block(
    config: &Config,
    block: usize,
    control: &Control,
) -> Result<Tally, Cancelled> {
    assert!(block < config.blocks, "block {block} out of range");
    Ok(Tally::new(
        *config,
        vec![run_block(config, block, control)?],
    ))
}

fn run_block(config: &Config, block: usize, control: &Control) -> Result<BlockTally, Cancelled> {
    let layout = config.layout();
    let mut tally = BlockTally::new(block, &layout, config.hist_bins);
    let dynamics = Dynamics::new(config.xi, config.h);
    // Groups of particles, run two at a time side by side ([`Dynamics::run`]); a group's grid
    // samples are kept until it ends, so groups are smaller on finer grids (at most 2²⁰
    // samples, 48 MiB).
    let group = (1 << 20) / config.points.max(1) as u64;
    let group = group.clamp(2, 64);
    let particles = config.block_particles(block);
    let mut next = particles.start;
    while next < particles.end {
        let before = tally.collisions;
        let end = (next + group).min(particles.end);
        simulate(config, &dynamics, &layout, next..end, &mut tally, control)?;
        control.add_done(end - next);
        control.add_collisions(tally.collisions - before);
        next = end;
    }
    Ok(tally)
}

/// The impurities `indices` from s = 0 to s_max, run side by side ([`Dynamics::run`]), then
/// added to `tally` one after the other, each in grid order (so the sums do not depend on the
/// grouping).
fn simulate(
    config: &Config,
    dynamics: &Dynamics,
    layout: &Layout,
    indices: std::ops::Range<u64>,
    tally: &mut BlockTally,
    control: &Control,
) -> Result<(), Cancelled> {
    let imps: Vec<Impurity> = indices
        .map(|index| {
            let mut rng = Stream::new(config.seed, index);
            let c0 = match config.start {
                Start::Maxwellian => rng.maxwellian(config.phi0),
                Start::Sharp => rng.direction().map(|x| x * config.phi0.sqrt()),
            };
            Impurity::new(c0, rng)
        })
        .collect();
    let starts: Vec<[f64; 3]> = imps.iter().map(|imp| imp.c0).collect();
    // (c0, r) after each grid step, per impurity.
    let mut samples = vec![Vec::with_capacity(layout.points); imps.len()];
    let mut cancelled = false;
    dynamics.run(
        imps,
        layout.ds,
        layout.points,
        layout.relax,
        |i, k, c0, r, counts| {
            samples[i].push((c0, r));
            tally.collisions += counts.collisions;
            tally.candidates += counts.candidates;
            if k > layout.relax {
                tally.stationary_collisions += counts.collisions;
            }
            cancelled |= control.is_cancelled();
            !cancelled
        },
    );
    if cancelled {
        return Err(Cancelled);
    }
    let (_, stride) = layout.acf();
    // φ(s_k) of one particle's window, k_r ≤ k ≤ K.
    let mut phi = Vec::with_capacity(layout.lags() + 1);
    for (start, path) in starts.into_iter().zip(&samples) {
        tally.particles += 1;
        tally.record(0, start);
        let mut c_ref = start;
        if layout.relax == 0 {
            tally.record_stationary(0, start, c_ref, [0.0; 3], layout.bin_width);
        }
        phi.clear();
        if layout.relax == 0 {
            phi.push(dot(start, start));
        }
        for (k, &(c0, r)) in (1..).zip(path) {
            tally.record(k, c0);
            if k == layout.relax {
                c_ref = c0;
            }
            if k >= layout.relax {
                tally.record_stationary(k - layout.relax, c0, c_ref, r, layout.bin_width);
                phi.push(dot(c0, c0));
            }
        }
        tally.record_phi_acf(&phi, stride);
    }
    Ok(())
}
