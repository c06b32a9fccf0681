//! The molecular dynamics scene: the granular fluid and its impurity as they run
//! ([`crate::md`]), beside what the theories and the Monte Carlo say of them.
//!
//! - the box seen as a slab: the fluid particles within [`SLAB`]/2 of the impurity's height
//!   (minimum image) projected on the x–y plane as dots, the impurity as a ring with its
//!   velocity as a segment ([`ARROW`] σ per fluid v_rms) and its speed c0 = |v0|/v_rms in the
//!   title; drawn square, in the whole left column where the charts are laid out two by two
//!   ([`SceneView::render`]);
//! - φ̄(s) from the start φ0 = m/m0 (the impurity at the fluid's temperature): the molecular
//!   dynamics' φ = v0²/⟨v²⟩ averaged over log-spaced bins of s, the Monte Carlo of the
//!   Boltzmann–Lorentz equation ([`crate::monte_carlo`]) at the run's h and measured ξ* from a
//!   Maxwellian φ0 ([`McXi`]), the Fokker–Planck φ̄(s) (3.4) and the maximum-entropy
//!   relaxation (2.7) at (2.6)'s ξ*;
//! - the fluid's Sonine coefficient a2(s) over the first-order Sonine a2 of the homogeneous
//!   cooling state (van Noije & Ernst) and the Maxwellian a2 = 0 the theories assume.
//!
//! The run is [`spec`]: N = 1000 fluid spheres at n σ³ = 0.1, α = 0.85, one impurity of mass
//! 12 m and diameter σ/2 (h = 1/13, ξ* = 1.164 by (2.6) with the Enskog contact values: the
//! ordered side of the transition, where φ̄_s ≈ 0.9 against φ0 = 1/12, and the normal phase
//! at ξ* = 0.5 would give 0.17). Measured with `hcs md` at these parameters over 4×10⁶
//! collisions: φ̄ = 0.98 ± 0.09, a2 = −0.0114 ± 0.0008, the impurity holds 1.2 % of the
//! fluid's energy and the state stays homogeneous. The knobs do not move it: the parameter panel
//! shows the run's parameters in place of the sliders, the readouts the theory at its (ξ*, h)
//! and what it has measured ([`SceneView::fixed`]).
//!
//! The run measures its own ξ* ([`Summary::xi_measured`], from two blocks on): about 1.24 ±
//! 0.03 over 3×10⁶ collisions, above (2.6)'s 1.164 because the σ/2 impurity's contact value
//! g0 ≈ 1.04 is below Enskog's 1.114. The Monte Carlo is the Boltzmann–Lorentz equation at the
//! run's parameters, so it runs at the measured ξ*: at (2.6)'s until there is one, then,
//! after each block, again at the new value when it has moved by more than [`RESTART`] of its
//! error bar from the one the Monte Carlo runs at (the one in flight is cancelled, so one
//! runs at a time; a run of [`mc_spec`] is about 0.1 s of a core with the release build, and
//! the live run to [`LIVE_S`] starts about 30). Its legend, the chart's title and the readout
//! `ξ* MC` say which ξ* the curve drawn is at; the theory curves stay at (2.6)'s ξ*, what the
//! theories predict from α with the Enskog contact values.
//!
//! Time: s = (ν_c/v_rms) τ with the predicted ν_c ([`Config::nu_c`], Enskog g0 and a
//! Maxwellian ⟨v⟩), τ = ∫v_rms dt. The run goes in chunks of one unit of s (in collisions,
//! at the predicted rates), at most [`PACE`] chunks a second, on a worker thread
//! ([`Job`]); it pauses when the scene is hidden (the worker waits at its checkpoint between
//! chunks, using no CPU, and goes on from there when the scene is shown again) and stops at
//! [`LIVE_S`]. A headless frame (`hcs snapshot`,
//! `hcs export`) runs [`HEADLESS_S`] chunks as fast as it can, then waits for the Monte Carlo
//! at the ξ* measured at its end: the trajectory is the same whatever the chunks and pauses
//! (samples at fixed τ, blocks at fixed collision counts), and so is that ξ*, so the frame
//! depends on the seed only. Error bars: blocks of [`BLOCK_S`] after a warm-up of
//! [`WARMUP_S`] ([`Summary`], jackknife).

use super::{Fixed, SceneView};
use crate::chart::text::Plotted;
use crate::chart::{Role, Scale, Stroke};
use crate::dashboard::app::Knobs;
use crate::dashboard::job::Job;
use crate::dashboard::memo::{Current, Shared};
use crate::dashboard::render::Ctx;
use crate::dashboard::render::readouts::Readout;
use crate::figures::{self, AxisSpec, Curve, Mark, Panel, decade, linear};
use crate::md::system::System;
use crate::md::{BlockTally, Cancelled, Config, Control, Replica, Spec, Summary};
use crate::monte_carlo;
use crate::real;
use crate::shard::Shard;
use hcs_model::fokker_planck::{DEFAULT_CELLS, FokkerPlanck, Initial};
use hcs_model::params::{Collision, Params};
use hcs_model::{maxent, relaxation};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use std::time::{Duration, Instant};

/// Thickness of the slab shown, in σ.
pub(crate) const SLAB: f64 = 3.0;
/// Length of the impurity's velocity segment per fluid v_rms, in σ.
pub(crate) const ARROW: f64 = 4.0;
/// Chunks (units of s) a second at most in the live dashboard: the relaxation (τ* = 2.4) takes
/// under a second, and the run uses about a sixth of a core (release build, 4×10⁵ collisions
/// per second at N = 1000).
pub(crate) const PACE: f64 = 10.0;
/// The live run stops here (in s: 6.7×10⁶ collisions, 100 s at [`PACE`]).
pub(crate) const LIVE_S: u64 = 1000;
/// What a headless frame runs (in s: 2×10⁵ collisions).
pub(crate) const HEADLESS_S: u64 = 30;
/// Untallied start, in s (four relaxation times).
pub(crate) const WARMUP_S: u64 = 10;
/// Block length for the error bars, in s (long against the relaxation time τ* = 2.4).
pub(crate) const BLOCK_S: u64 = 10;
/// Bins of s per decade in the φ̄(s) and a2(s) curves.
const BINS_PER_DECADE: f64 = 10.0;
/// The s axis starts here (the first sample is at s ≈ 0.075).
const S_MIN_DECADE: i32 = -1;
/// The least s axis end (decades).
const S_MAX_DECADE: i32 = 2;

/// The run the scene shows (module docs).
pub fn spec() -> Spec {
    Spec {
        alpha0: 1.0,
        sigma_ratio: 0.5,
        density: 0.1,
        fluid: 1000,
        impurities: 1,
        seed: 1,
        hist_bins: 1,
        blocks: (LIVE_S - WARMUP_S).div_ceil(BLOCK_S) as usize,
        ..Spec::new(0.85, 12.0)
    }
}

/// The Monte Carlo restarts at a new measured ξ* when it has moved from the one it runs at by
/// more than this fraction of its error bar.
pub(crate) const RESTART: f64 = 0.25;

/// The ξ* the Monte Carlo runs at: (2.6)'s with the Enskog contact values until the run has
/// measured its own ([`Summary::xi_measured`]), then the measured one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct McXi {
    pub(crate) xi: f64,
    /// True when `xi` is the run's measured ξ*.
    pub(crate) measured: bool,
}

impl McXi {
    /// Where the Monte Carlo should run for `summary`, when it runs at `now`: (2.6)'s ξ* before
    /// a measured one; the measured one, unless `now` is a measured ξ* within `tolerance` of
    /// its error bar ([`RESTART`] live: the curve would not move; 0 for a headless frame,
    /// drawn once at the run's last ξ*).
    fn wanted(
        config: &Config,
        summary: Option<&Summary>,
        now: Option<McXi>,
        tolerance: f64,
    ) -> Self {
        let Some((xi, err)) = summary.and_then(|s| Some((s.xi_measured?, s.xi_measured_err)))
        else {
            return Self {
                xi: config.xi_theory(),
                measured: false,
            };
        };
        match now {
            Some(now) if now.measured && (now.xi - xi).abs() <= tolerance * err.unwrap_or(0.0) => {
                now
            }
            _ => Self { xi, measured: true },
        }
    }

    /// The value and where it is from, as the legend and the readouts show it: "1.305 (MD)",
    /// "1.164 (2.6)".
    fn shown(&self) -> String {
        let from = if self.measured { "MD" } else { "2.6" };
        format!("{} ({from})", real::readout(self.xi, "∞"))
    }
}

/// The Monte Carlo at ξ* = `xi` and the run's h from a Maxwellian φ0 = m/m0 over s ∈ [0, 100]
/// on a grid of ds = 0.1 (about 6×10⁵ events).
pub(crate) fn mc_spec(config: &Config, xi: f64) -> monte_carlo::Spec {
    monte_carlo::Spec {
        phi0: phi0(config),
        particles: 512,
        s_max: Some(100.0),
        points: 1000,
        blocks: 8,
        hist_bins: 1,
        ..monte_carlo::Spec::new(xi, config.h())
    }
}

/// The impurity's start: the fluid's temperature, φ0 = m/m0 = h/(1 − h) at α0 = 1.
fn phi0(config: &Config) -> f64 {
    1.0 / config.spec().mass_ratio
}

/// One sample of the run: s, φ averaged over the impurities, the fluid's ⟨v⁴⟩/⟨v²⟩² · 3/5 − 1.
#[derive(Debug, Clone, Copy)]
struct Sample {
    s: f64,
    phi: f64,
    a2: f64,
}

/// The slab as drawn: the fluid's (x, y) and each impurity's (x, y), (v_x, v_y)/v_rms and c0.
#[derive(Debug, Clone, Default)]
struct View {
    s: f64,
    fluid: Vec<[f64; 2]>,
    impurities: Vec<([f64; 2], [f64; 2], f64)>,
}

impl View {
    /// The slab of `sys` through the first impurity at time s.
    fn of(sys: &System, s: f64) -> Self {
        let p = *sys.physics();
        let side = p.side;
        let wrap = |x: f64| x.rem_euclid(side);
        let v_rms = sys.v_rms();
        let z0 = sys.position(p.fluid)[2];
        let fluid = (0..p.fluid)
            .filter_map(|i| {
                let r = sys.position(i);
                let dz = (r[2] - z0) - side * ((r[2] - z0) / side).round();
                (dz.abs() < 0.5 * SLAB).then(|| [wrap(r[0]), wrap(r[1])])
            })
            .collect();
        let impurities = (p.fluid..p.fluid + p.impurities)
            .map(|i| {
                let (r, v) = (sys.position(i), sys.velocity(i));
                let c = v.map(|x| x / v_rms);
                let speed = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                ([wrap(r[0]), wrap(r[1])], [c[0], c[1]], speed)
            })
            .collect();
        Self {
            s,
            fluid,
            impurities,
        }
    }
}

/// What the worker sends after each chunk: its samples, the slab at its end, and the block it
/// ended, if any.
struct Chunk {
    samples: Vec<Sample>,
    view: View,
    block: Option<Box<BlockTally>>,
}

/// Collisions in one unit of s at the predicted rates ([`Config::collision_rate`] over
/// [`Config::nu_c`]), the length of a chunk.
fn chunk_collisions(config: &Config) -> u64 {
    (config.collision_rate() / config.nu_c()).round().max(1.0) as u64
}

/// The run between chunks: the box, the block being summed and the samples not yet sent.
struct Engine {
    config: Config,
    rep: Replica,
    /// Collisions in one unit of s (a chunk), at the predicted rates.
    chunk: u64,
    block: BlockTally,
    pending: Vec<Sample>,
}

impl Engine {
    fn new(config: Config) -> Self {
        Self {
            rep: Replica::new(&config, 0),
            chunk: chunk_collisions(&config),
            block: BlockTally::new(0, 1),
            pending: Vec::new(),
            config,
        }
    }

    /// Chunks (units of s) done.
    fn chunks(&self) -> u64 {
        self.rep.collisions() / self.chunk
    }

    /// s of the box now.
    fn s(&self) -> f64 {
        self.rep.tau() * self.config.nu_c()
    }

    /// Runs to the end of the current chunk; ends a block there when one is due (the warm-up's
    /// end included, whose sums are dropped).
    ///
    /// # Errors
    /// [`Cancelled`]: the chunk is unfinished, and the next call finishes it.
    fn chunk(&mut self, control: &Control) -> Result<Chunk, Cancelled> {
        let end = (self.chunks() + 1) * self.chunk;
        let (nu_c, k) = (self.config.nu_c(), self.config.impurities() as f64);
        let width = self.config.bin_width();
        // τ of the blocks ended: the box's counters start again at each block.
        let tau0 = self.rep.tau() - self.rep.system().counts().tau;
        let (block, pending) = (&mut self.block, &mut self.pending);
        self.rep
            .run(end - self.rep.collisions(), control, |sys: &System| {
                let (phi, fourth) = (block.phi, block.fourth);
                block.sample(sys, width);
                pending.push(Sample {
                    s: (tau0 + sys.counts().tau) * nu_c,
                    phi: (block.phi - phi) / k,
                    a2: 0.6 * (block.fourth - fourth) - 1.0,
                });
            })?;
        let chunks = self.chunks();
        let block = if chunks >= WARMUP_S && (chunks - WARMUP_S).is_multiple_of(BLOCK_S) {
            let counts = self.rep.end_block();
            let index = (chunks - WARMUP_S) / BLOCK_S;
            let next = BlockTally::new(index as usize, 1);
            let mut done = std::mem::replace(&mut self.block, next);
            done.add_counts(&counts);
            // The warm-up's sums are not a block.
            (index > 0).then(|| Box::new(done))
        } else {
            None
        };
        Ok(Chunk {
            samples: std::mem::take(&mut self.pending),
            view: View::of(self.rep.system(), self.s()),
            block,
        })
    }
}

/// The run of `config` chunk by chunk up to `cap` chunks, at most `pace` chunks a second
/// (`None`: as fast as it can), each sent to the scene; it waits at its checkpoint between
/// chunks while the scene is hidden.
fn run(config: Config, cap: u64, pace: Option<f64>) -> Job<Chunk> {
    Job::spawn(move |w| {
        let mut engine = Engine::new(config);
        let period = pace.map(|p| Duration::from_secs_f64(1.0 / p));
        while engine.chunks() < cap {
            w.checkpoint()?;
            let started = Instant::now();
            w.send(engine.chunk(w.control())?)?;
            if let Some(p) = period {
                std::thread::sleep(p.saturating_sub(started.elapsed()));
            }
        }
        Ok(())
    })
}

/// The theory curves of φ̄(s) from φ0 on a log grid of s over [0.1, 10³]: the Fokker–Planck
/// mean (3.4) from a Maxwellian φ0 ([`FokkerPlanck::evolve`], first order in its step) and the
/// maximum-entropy relaxation (2.7) ([`relaxation::trajectory`]); NaN (a break) where the
/// model has none.
pub fn theory(config: &Config) -> Vec<Curve> {
    let (xi, h, phi0) = (config.xi_theory(), config.h(), phi0(config));
    let s = figures::logspace(f64::from(S_MIN_DECADE), 3.0, 41);
    let fp: Vec<f64> = FokkerPlanck::new(xi, h, DEFAULT_CELLS).map_or_else(
        |_| vec![f64::NAN; s.len()],
        |fp| {
            let snapshots = fp.evolve(&Initial::Maxwellian(phi0), &s);
            snapshots.iter().map(|q| q.mean).collect()
        },
    );
    let me: Vec<f64> = Params::new(xi, h).map_or_else(
        |_| vec![f64::NAN; s.len()],
        |params| {
            let st = maxent::stationary(params);
            let points = relaxation::trajectory(&st, phi0, &s);
            points.iter().map(|q| q.phi).collect()
        },
    );
    let params = vec![
        ("xi".to_string(), xi),
        ("h".to_string(), h),
        ("phi0".to_string(), phi0),
    ];
    let curve = |label: &str, stroke, values: Vec<f64>| Curve {
        role: Role::Auto,
        label: label.into(),
        params: params.clone(),
        stroke,
        points: s
            .iter()
            .zip(values)
            .map(|(&x, y)| [x, if y.is_finite() { y } else { f64::NAN }])
            .collect(),
    };
    vec![
        curve(figures::FOKKER_PLANCK, Stroke::Dashed, fp),
        curve("max-entropy (2.7)", Stroke::Dotted, me),
    ]
}

/// Log-spaced bins of s ([`BINS_PER_DECADE`] a decade from 10^[`S_MIN_DECADE`]): the mean of
/// `value` over the samples of each bin with any, at the bin's geometric centre.
fn binned(samples: &[Sample], value: impl Fn(&Sample) -> f64) -> Vec<[f64; 2]> {
    let bin = |s: f64| ((s.log10() - f64::from(S_MIN_DECADE)) * BINS_PER_DECADE).floor();
    let mut out: Vec<[f64; 2]> = Vec::new();
    let mut current: Option<(f64, f64, usize)> = None;
    let mut flush = |c: Option<(f64, f64, usize)>| {
        if let Some((b, sum, n)) = c {
            let centre = 10f64.powf(f64::from(S_MIN_DECADE) + (b + 0.5) / BINS_PER_DECADE);
            out.push([centre, sum / n as f64]);
        }
    };
    for p in samples.iter().filter(|p| p.s >= decade(S_MIN_DECADE)) {
        let b = bin(p.s);
        match &mut current {
            Some((cb, sum, n)) if *cb == b => {
                *sum += value(p);
                *n += 1;
            }
            _ => {
                flush(current.take());
                current = Some((b, value(p), 1));
            }
        }
    }
    flush(current);
    out
}

/// The molecular dynamics live, against the Monte Carlo and the theories (module docs).
pub(crate) struct MolecularDynamics {
    config: Config,
    /// The theory at the run's (ξ*, h) (2.6, 2.3).
    point: Current,
    /// The run, from the first time the scene is shown (paused while it is hidden).
    run: Option<Job<Chunk>>,
    /// The Monte Carlo running, at its ξ* and the run's h, until it has answered.
    mc_job: Option<(McXi, Job<Option<monte_carlo::Summary>>)>,
    /// Its last answer and the ξ* it ran at (`None` inside: the run was refused).
    mc: Option<(McXi, Option<monte_carlo::Summary>)>,
    theory: Vec<Curve>,
    headless: bool,
    samples: Vec<Sample>,
    view: View,
    blocks: Vec<BlockTally>,
    summary: Option<Summary>,
    /// Computations of the theory curves, starts of the molecular dynamics and of the Monte
    /// Carlo.
    computes: [u64; 3],
}

impl Default for MolecularDynamics {
    fn default() -> Self {
        // The scene's own run: its spec is valid (a test checks it).
        let config = spec().validate().unwrap_or_else(|e| panic!("{e:?}"));
        Self {
            config,
            point: Current::at(config.xi_theory(), config.h()),
            run: None,
            mc_job: None,
            mc: None,
            theory: Vec::new(),
            headless: false,
            samples: Vec::new(),
            view: View::default(),
            blocks: Vec::new(),
            summary: None,
            computes: [0; 3],
        }
    }
}

impl MolecularDynamics {
    /// Takes in a chunk.
    fn take(&mut self, chunk: Chunk) {
        self.samples.extend(chunk.samples);
        self.view = chunk.view;
        if let Some(b) = chunk.block {
            self.blocks.push(*b);
            self.summary = Some(Summary::new(&self.blocks, &self.config));
            self.follow();
        }
    }

    /// The ξ* of the Monte Carlo curve drawn and where it is from ("1.305 (MD)", "1.164
    /// (2.6)"), or "…" before it has answered.
    fn mc_readout(&self) -> String {
        match &self.mc {
            Some((at, Some(_))) => at.shown(),
            _ => "…".into(),
        }
    }

    /// The ξ* of the Monte Carlo running, else of the one drawn.
    fn mc_xi(&self) -> Option<McXi> {
        self.mc_job
            .as_ref()
            .map(|(at, _)| *at)
            .or(self.mc.as_ref().map(|(at, _)| *at))
    }

    /// Starts the Monte Carlo at the ξ* the run has now ([`McXi::wanted`]) unless the one
    /// running or drawn is there; a run in flight elsewhere is dropped (cancelled).
    fn follow(&mut self) {
        let now = self.mc_xi();
        let tolerance = if self.headless { 0.0 } else { RESTART };
        let want = McXi::wanted(&self.config, self.summary.as_ref(), now, tolerance);
        if now == Some(want) {
            return;
        }
        let mc = mc_spec(&self.config, want.xi);
        let job = Job::spawn(move |w| {
            let summary = mc.validate().ok().and_then(|c| {
                monte_carlo::run(&c, Shard::ALL, w.control())
                    .ok()
                    .and_then(|t| t.summary())
            });
            w.send(summary)
        });
        self.mc_job = Some((want, job));
        self.computes[2] += 1;
    }

    /// Starts the run the first time, resumes it after a pause; starts the Monte Carlo at the
    /// run's ξ* unless it is there ([`MolecularDynamics::follow`]).
    fn resume(&mut self) {
        match &self.run {
            Some(job) => job.control().resume(),
            None => {
                let (cap, pace) = if self.headless {
                    (HEADLESS_S, None)
                } else {
                    (LIVE_S, Some(PACE))
                };
                self.run = Some(run(self.config, cap, pace));
                self.computes[1] += 1;
            }
        }
        self.follow();
    }

    /// The slab through the impurity.
    fn slab_panel(&self) -> Panel {
        let side = self.config.physics().side;
        let v = &self.view;
        let fluid = Curve {
            role: Role::Second,
            label: format!("fluid, |z − z0| < {}σ", real::label(0.5 * SLAB)),
            params: Vec::new(),
            stroke: Stroke::Points,
            // A point drawn as a segment of length 0, one per particle.
            points: v
                .fluid
                .iter()
                .flat_map(|&p| [p, p, [f64::NAN; 2]])
                .collect(),
        };
        let arrows = Curve {
            role: Role::Main,
            label: format!("velocity, {}σ per v_rms", real::label(ARROW)),
            params: Vec::new(),
            stroke: Stroke::Solid,
            points: v
                .impurities
                .iter()
                .flat_map(|&(r, c, _)| {
                    [r, [r[0] + ARROW * c[0], r[1] + ARROW * c[1]], [f64::NAN; 2]]
                })
                .collect(),
        };
        let marks = v
            .impurities
            .iter()
            .map(|&(r, _, speed)| Mark {
                label: format!("impurity, c0 = {}", real::label(speed)),
                x: r[0],
                y: r[1],
                symbol: None,
            })
            .collect();
        let speeds: Vec<String> = v.impurities.iter().map(|i| format!("{:.2}", i.2)).collect();
        Panel {
            equal_scale: true,
            title: format!(
                "Slab through the impurity, s = {:.1}: speed c0 = {}",
                v.s,
                speeds.join(", ")
            ),
            short_title: Some(format!("s = {:.1}, c0 = {}", v.s, speeds.join(", "))),
            x: linear("x/σ", [0.0, side]),
            y: linear("y/σ", [0.0, side]),
            curves: vec![fluid, arrows],
            marks,
            marks_label: Some("impurity".into()),
            now: None,
            note: None,
        }
    }

    /// The end of the s axis: the decade above the run's s, at least 10^[`S_MAX_DECADE`].
    fn s_axis(&self) -> AxisSpec {
        let top = (self.view.s.max(1.0).log10().ceil() as i32).max(S_MAX_DECADE);
        AxisSpec {
            label: "s".into(),
            scale: Scale::Log,
            bounds: [decade(S_MIN_DECADE), decade(top)],
        }
    }

    /// An estimate and its error as text, both to the error's second significant digit, or
    /// "…" before two blocks.
    fn estimate(value: Option<f64>, err: Option<f64>) -> String {
        match (value, err) {
            (Some(v), Some(e)) if e > 0.0 => {
                let d = (1 - e.log10().floor() as i32).clamp(0, 12) as usize;
                format!("{v:.d$} ± {e:.d$}")
            }
            (Some(v), Some(_)) => real::label(v),
            _ => "…".into(),
        }
    }

    /// φ̄(s): the molecular dynamics, the Monte Carlo and the theories.
    fn phi_panel(&self) -> Panel {
        let x = self.s_axis();
        let within = |c: &Curve| Curve {
            points: c
                .points
                .iter()
                .copied()
                .filter(|p| p[0] <= x.bounds[1])
                .collect(),
            ..c.clone()
        };
        let (xi, h) = (self.config.xi_theory(), self.config.h());
        let params = |xi: f64| vec![("xi".to_string(), xi), ("h".to_string(), h)];
        let mut curves = vec![Curve {
            role: Role::Main,
            label: format!("MD, N = {}", self.config.fluid()),
            params: params(xi),
            stroke: Stroke::Solid,
            points: binned(&self.samples, |p| p.phi),
        }];
        let drawn = self
            .mc
            .as_ref()
            .and_then(|(at, mc)| Some((*at, mc.as_ref()?)));
        if let Some((at, mc)) = drawn {
            curves.push(within(&Curve {
                role: Role::Auto,
                label: format!("Monte Carlo, ξ* = {}", at.shown()),
                params: params(at.xi),
                stroke: Stroke::Solid,
                points: mc
                    .s
                    .iter()
                    .zip(&mc.phi)
                    .filter(|(s, _)| **s >= decade(S_MIN_DECADE))
                    .map(|(&s, &phi)| [s, phi])
                    .collect(),
            }));
        }
        curves.extend(self.theory.iter().map(within));
        let s = self.summary.as_ref();
        let y = figures::nice_bounds(&curves);
        let at = match drawn {
            Some((at, _)) if at.measured => format!(
                "Monte Carlo at measured ξ* = {}, theories",
                real::label(at.xi)
            ),
            _ => "Monte Carlo and theories".into(),
        };
        Panel {
            equal_scale: false,
            title: format!(
                "φ̄(s) from φ0 = {}: MD φ̄ = {} (s > {WARMUP_S}); {at} at ξ* (2.6) = {}, h = {}",
                real::label(phi0(&self.config)),
                Self::estimate(s.and_then(|s| s.phi_mean), s.and_then(|s| s.phi_mean_err)),
                real::label(xi),
                real::label(h)
            ),
            short_title: Some(format!(
                "φ̄(s): MD {}",
                Self::estimate(s.and_then(|s| s.phi_mean), s.and_then(|s| s.phi_mean_err))
            )),
            note: figures::fokker_planck_note(h),
            x,
            y: linear("φ̄", y),
            curves,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        }
    }

    /// The fluid's a2(s) over the Sonine a2 and the Maxwellian 0.
    fn a2_panel(&self) -> Panel {
        let x = self.s_axis();
        let alpha = self.config.alpha();
        let p = vec![("alpha".to_string(), alpha)];
        let line = |label: &str, stroke, role, y: f64| Curve {
            role,
            label: label.into(),
            params: p.clone(),
            stroke,
            points: vec![[x.bounds[0], y], [x.bounds[1], y]],
        };
        let curves = vec![
            Curve {
                role: Role::Main,
                label: "MD fluid".into(),
                params: p.clone(),
                stroke: Stroke::Solid,
                points: binned(&self.samples, |p| p.a2),
            },
            line(
                "Sonine, van Noije–Ernst",
                Stroke::Dashed,
                Role::Auto,
                crate::md::observables::sonine_a2(alpha),
            ),
            line("Maxwellian a2 = 0", Stroke::Dotted, Role::Reference, 0.0),
        ];
        let s = self.summary.as_ref();
        let homogeneous = match s {
            Some(s) if !s.homogeneous => ", not homogeneous",
            _ => "",
        };
        let y = figures::nice_bounds(&curves);
        Panel {
            equal_scale: false,
            title: format!(
                "Fluid a2(s), α = {}: MD a2 = {} (s > {WARMUP_S}){homogeneous}",
                real::label(alpha),
                Self::estimate(s.and_then(|s| s.a2), s.and_then(|s| s.a2_err)),
            ),
            short_title: Some(format!(
                "a2(s): MD {}{homogeneous}",
                Self::estimate(s.and_then(|s| s.a2), s.and_then(|s| s.a2_err))
            )),
            note: None,
            x,
            y: linear("a2", y),
            curves,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        }
    }
}

impl SceneView for MolecularDynamics {
    fn refresh(&mut self, _knobs: &Knobs, _shared: &Shared) {
        if self.theory.is_empty() {
            self.theory = theory(&self.config);
            self.computes[0] += 1;
        }
        self.resume();
    }

    fn charts(&self) -> usize {
        3
    }

    fn computes(&self) -> Vec<(&'static str, u64)> {
        vec![
            ("theory", self.computes[0]),
            ("molecular-dynamics", self.computes[1]),
            ("monte-carlo", self.computes[2]),
        ]
    }

    fn data(&self, _ctx: &Ctx) -> Vec<Panel> {
        vec![self.slab_panel(), self.phi_panel(), self.a2_panel()]
    }

    /// As every scene ([`crate::chart::text::panels`]), except where the three charts are laid
    /// out two by two with the last cell empty (from 120×40 on): the slab then takes the whole
    /// left column, where its square is as large as the column's width allows and its legend
    /// goes below it, and φ̄(s) and a2(s) share the right one.
    fn render(&self, area: Rect, buf: &mut Buffer, ctx: &Ctx, page: usize) {
        let panels = self.data(ctx);
        let list: Vec<&Panel> = panels.iter().collect();
        let look = ctx.look();
        match crate::chart::grid::layout(area, list.len()).as_deref() {
            Some(&[slab, phi, a2]) if a2.x == slab.x && phi.y == slab.y => {
                let column = Rect {
                    height: area.bottom() - slab.y,
                    ..slab
                };
                let under_phi = Rect {
                    x: phi.x,
                    width: phi.width,
                    ..a2
                };
                for (panel, rect) in list.into_iter().zip([column, phi, under_phi]) {
                    Plotted::new(panel).render(rect, buf, &look);
                }
            }
            _ => crate::chart::text::panels(&list, area, buf, &look, page),
        }
    }

    /// The run's N, n σ³, α, m0/m and σ0/σ; the theory's h (2.3), ξ* (2.6), phase, φ_s and τ*
    /// there; the measured ξ* once two blocks are in, the ξ* of the Monte Carlo drawn, and the
    /// measured φ̄ (the readouts' eight rows: δ, which follows from h and ξ*, is left out).
    fn fixed(&self) -> Option<Fixed> {
        let c = &self.config;
        let (g, g0) = c.contact_theory();
        let s = self.summary.as_ref();
        let measured = |value: fn(&Summary) -> (Option<f64>, Option<f64>)| {
            let (v, e) = s.map_or((None, None), value);
            Self::estimate(v, e)
        };
        Some(Fixed {
            title: "MD run (fixed)",
            params: vec![
                ("N".into(), c.fluid().to_string()),
                ("n σ³".into(), real::label(c.density())),
                ("α".into(), real::label(c.alpha())),
                ("m0/m".into(), real::label(c.spec().mass_ratio)),
                ("σ0/σ".into(), real::label(c.sigma_ratio())),
            ],
            point: self.point,
            collision: Collision {
                alpha0: c.spec().alpha0,
                sigma_ratio: c.sigma_ratio(),
                g,
                g0,
            },
            phi0: phi0(c),
            theory: &[
                Readout::H,
                Readout::Xi,
                Readout::Phase,
                Readout::PhiS,
                Readout::Tau,
            ],
            measured: vec![
                (
                    "ξ* MD".into(),
                    measured(|s| (s.xi_measured, s.xi_measured_err)),
                ),
                ("ξ* MC".into(), self.mc_readout()),
                ("φ̄ MD".into(), measured(|s| (s.phi_mean, s.phi_mean_err))),
            ],
            xi_measured: s.and_then(|s| s.xi_measured),
        })
    }

    fn hide(&mut self) {
        if let Some(job) = &self.run {
            job.control().pause();
        }
        // A Monte Carlo in flight is cancelled; it starts again, at the run's ξ* then, when
        // the scene is shown.
        self.mc_job = None;
    }

    fn headless(&mut self) {
        self.headless = true;
    }

    /// The run first, whose blocks may move the Monte Carlo to a new ξ*, then the Monte Carlo:
    /// with `wait`, the one at the run's last ξ*.
    fn poll(&mut self, wait: bool) -> bool {
        let mut changed = false;
        if let Some(job) = &mut self.run {
            let polled = job.poll(wait);
            changed |= polled.changed();
            for chunk in polled.got {
                self.take(chunk);
            }
        }
        if let Some((at, job)) = &mut self.mc_job {
            let polled = job.poll(wait);
            changed |= polled.changed();
            if let Some(summary) = polled.got.into_iter().next() {
                self.mc = Some((*at, summary));
            }
            if polled.ended {
                self.mc_job = None;
            }
        }
        changed
    }

    fn live(&self) -> bool {
        self.run
            .as_ref()
            .is_some_and(|job| job.running() && !job.control().is_paused())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// The scene's run is valid, on the ordered side of the transition, and its stationary φ̄
    /// stands out from the normal phase's and from its start.
    #[test]
    fn the_run_is_ordered_and_far_from_the_normal_phase() {
        let config = spec().validate().unwrap();
        let (xi, h) = (config.xi_theory(), config.h());
        assert!(xi > 1.0 && xi < 1.5, "ξ* = {xi}");
        assert_eq!(h, 1.0 / 13.0);
        let phi = |xi| maxent::stationary(Params::new(xi, h).unwrap()).phi;
        assert!(phi(xi) > 5.0 * phi(0.5), "{} vs {}", phi(xi), phi(0.5));
        assert!(phi(xi) > 10.0 * phi0(&config));
        // The live run's blocks fit the config's block count (one replica).
        assert_eq!(
            config.blocks() as u64,
            (LIVE_S - WARMUP_S).div_ceil(BLOCK_S)
        );
    }

    /// The (name, value) rows of the left column of a frame `w` wide (parameter panel and
    /// readouts), split at the first run of two spaces.
    fn left_rows(app: &crate::dashboard::App, w: u16, h: u16) -> Vec<(String, String)> {
        let frame = crate::dashboard::render::frame(app, w, h);
        let panel = crate::dashboard::render::layout(frame.area)
            .unwrap()
            .readouts;
        crate::snapshot::plain(&frame)
            .lines()
            .skip(1)
            .map(|l| crate::term::head_in(l, usize::from(panel.width)).to_string())
            .filter_map(|l| {
                let inner = l.trim_matches(['│', '|']).trim();
                let (name, value) = inner.split_once("  ")?;
                Some((name.trim().to_string(), value.trim().to_string()))
            })
            .collect()
    }

    /// The parameter panel and the readouts are the run's, whatever the knobs: its config's
    /// N, n σ³, α, m0/m and σ0/σ, and the theory at its (ξ*, h) (to the readouts' four
    /// significant digits); the frame's left column is the same at two far-apart knob
    /// settings, and the exported parameters are the run's.
    #[test]
    fn the_panels_show_the_run_not_the_knobs() {
        use crate::dashboard::{App, Lock, MarkerKind};
        let config = spec().validate().unwrap();
        let at = |xi: f64, h: f64| {
            let knobs = Knobs {
                xi,
                h,
                alpha: None,
                phi0: 3.0,
                lock: Lock::Xi,
            };
            let mut app = App::new(
                knobs,
                Collision::default(),
                Vec::new(),
                0,
                MarkerKind::Braille,
            );
            app.open_scene(super::super::Scene::MolecularDynamics, None);
            app
        };
        let (a, b) = (at(0.5, 1e-4), at(2.0, 0.3));
        for (w, h) in [(80, 24), (120, 40), (160, 48)] {
            assert_eq!(left_rows(&a, w, h), left_rows(&b, w, h), "{w}x{h}");
        }
        let rows = left_rows(&a, 80, 24);
        let get = |name: &str| -> f64 {
            let (_, v) = rows.iter().find(|(n, _)| n == name).unwrap_or_else(|| {
                panic!("no {name} in {rows:?}");
            });
            v.parse().unwrap_or_else(|_| panic!("{name} = {v}"))
        };
        let s = config.spec();
        assert_eq!(get("N"), s.fluid as f64);
        assert_eq!(get("n σ³"), s.density);
        assert_eq!(get("α"), s.alpha);
        assert_eq!(get("m0/m"), s.mass_ratio);
        assert_eq!(get("σ0/σ"), s.sigma_ratio);
        let (xi, h) = (config.xi_theory(), config.h());
        let phi = maxent::stationary(Params::new(xi, h).unwrap()).phi;
        for (name, want) in [("h (2.3)", h), ("ξ* (2.6)", xi), ("φ̄_s", phi)] {
            let got = get(name);
            assert!((got / want - 1.0).abs() < 5e-4, "{name}: {got} vs {want}");
        }
        // The knobs' own readout would be φ̄_s at (0.5, 10⁻⁴), far from the run's.
        let knob_phi = maxent::stationary(Params::new(0.5, 1e-4).unwrap()).phi;
        assert!((get("φ̄_s") / knob_phi - 1.0).abs() > 0.5);
        // Before the run has two blocks, what it measures is not yet known.
        let measured = rows.iter().find(|(n, _)| n == "ξ* MD").unwrap();
        assert_eq!(measured.1, "…");
        let data = crate::dashboard::save::scene_data(&a);
        assert_eq!((data.xi, data.h, data.phi0), (xi, h, phi0(&config)));
    }

    /// Both theory curves start at φ0 and end at their stationary values.
    #[test]
    fn the_theory_curves_relax_from_phi0_to_their_stationary_values() {
        let config = spec().validate().unwrap();
        let (xi, h) = (config.xi_theory(), config.h());
        let curves = theory(&config);
        let fp = FokkerPlanck::new(xi, h, DEFAULT_CELLS).unwrap();
        let me = maxent::stationary(Params::new(xi, h).unwrap()).phi;
        for (curve, end) in curves.iter().zip([fp.stationary_mean(), me]) {
            let last = curve.points.last().unwrap();
            assert_eq!(last[0], 1e3);
            assert!(
                (last[1] / end - 1.0).abs() < 1e-6,
                "{}: {last:?}",
                curve.label
            );
            // At s = 0.1 still within a few per cent of φ0 (the rate is O(1)).
            let first = curve.points[0][1] / phi0(&config);
            assert!((1.0..1.2).contains(&first), "{}: {first}", curve.label);
        }
    }

    #[test]
    fn bins_average_their_samples() {
        let at = |s, phi| Sample { s, phi, a2: 0.0 };
        // 0.1 and 0.11 share the first bin [0.1, 10^-0.9); 1 and 1.2 the bin [1, 10^0.1).
        let samples = [
            at(0.05, 9.0),
            at(0.1, 1.0),
            at(0.11, 3.0),
            at(1.0, 5.0),
            at(1.2, 7.0),
        ];
        let b = binned(&samples, |p| p.phi);
        assert_eq!(b.len(), 2);
        assert_eq!(b[0][1], 2.0);
        assert_eq!(b[1][1], 6.0);
        assert!((b[1][0] - 10f64.powf(0.05)).abs() < 1e-12);
    }

    /// A run paused while hidden does no work until it is shown again, and is then the run
    /// that was never paused, sample for sample.
    #[test]
    fn a_paused_run_waits_and_resumes_as_the_uninterrupted_run() {
        let run = |pause: bool| {
            let mut scene = MolecularDynamics::default();
            scene.headless();
            scene.resume();
            if pause {
                while scene.samples.is_empty() {
                    scene.poll(false);
                    std::thread::sleep(Duration::from_millis(5));
                }
                scene.hide();
                assert!(!scene.live());
                let control = Arc::clone(scene.run.as_ref().unwrap().control());
                // The chunks done so far (counted as each ends); the one under way may end,
                // then nothing more runs however long the pause.
                let (done, chunk) = (control.collisions(), chunk_collisions(&scene.config));
                assert!(
                    done / chunk + 1 < HEADLESS_S,
                    "paused before the end: {done}"
                );
                std::thread::sleep(Duration::from_millis(300));
                assert!(control.collisions() <= done + chunk, "work while paused");
                scene.resume();
            }
            scene.poll(true);
            let s = |p: &Sample| [p.s, p.phi, p.a2].map(f64::to_bits);
            let samples: Vec<_> = scene.samples.iter().map(s).collect();
            (samples, scene.blocks.clone(), scene.computes[1])
        };
        let (straight, blocks, starts) = run(false);
        let (paused, paused_blocks, restarts) = run(true);
        assert_eq!((starts, restarts), (1, 1));
        assert_eq!(straight.len(), paused.len());
        assert!(straight == paused, "the samples differ");
        assert_eq!(blocks, paused_blocks);
        assert_eq!(blocks.len() as u64, (HEADLESS_S - WARMUP_S) / BLOCK_S);
    }

    /// A headless scene: run to its end, Monte Carlo at the run's last ξ* received.
    fn headless_scene() -> MolecularDynamics {
        let mut scene = MolecularDynamics::default();
        scene.headless();
        scene.resume();
        // Before the run has measured ξ*, the Monte Carlo runs at (2.6)'s.
        let theory = McXi {
            xi: scene.config.xi_theory(),
            measured: false,
        };
        assert_eq!(scene.mc_xi(), Some(theory));
        scene.poll(true);
        scene
    }

    /// Once the run has measured ξ*, the Monte Carlo curve is `hcs mc`'s φ̄(s) at that ξ*, the
    /// run's h and φ0, and its legend, the chart's title and the readouts say so; it was
    /// started twice (at (2.6)'s ξ*, then at the measured one) and is not started again while
    /// ξ* stays.
    #[test]
    fn the_monte_carlo_curve_is_that_of_hcs_mc_at_the_measured_xi() {
        let mut scene = headless_scene();
        let xi = scene.summary.as_ref().unwrap().xi_measured.unwrap();
        assert!((xi / scene.config.xi_theory() - 1.0).abs() > 1e-3, "{xi}");
        let at = McXi { xi, measured: true };
        assert!(scene.mc_job.is_none());
        assert_eq!(scene.mc.as_ref().map(|m| m.0), Some(at));
        let mc = mc_spec(&scene.config, xi).validate().unwrap();
        let want = monte_carlo::run(&mc, Shard::ALL, &Control::new())
            .unwrap()
            .summary()
            .unwrap();
        let panel = scene.phi_panel();
        let label = format!("Monte Carlo, ξ* = {} (MD)", real::readout(xi, "∞"));
        let curve = panel.curves.iter().find(|c| c.label == label).unwrap();
        let expected: Vec<[f64; 2]> = want
            .s
            .iter()
            .zip(&want.phi)
            .filter(|(s, _)| **s >= 0.1 && **s <= panel.x.bounds[1])
            .map(|(&s, &p)| [s, p])
            .collect();
        assert_eq!(curve.points, expected);
        assert!(curve.params.contains(&("xi".to_string(), xi)));
        let title = format!(
            "Monte Carlo at measured ξ* = {}, theories at ξ* (2.6)",
            real::label(xi)
        );
        assert!(panel.title.contains(&title), "{}", panel.title);
        let fixed = scene.fixed().unwrap();
        let row = fixed.measured.iter().find(|(n, _)| n == "ξ* MC").unwrap();
        assert_eq!(row.1, format!("{} (MD)", real::readout(xi, "∞")));
        assert_eq!(fixed.xi_measured, Some(xi));
        assert_eq!(mc_spec(&scene.config, xi).phi0, 1.0 / 12.0);
        assert_eq!(scene.computes[2], 2);
        // Nothing moved: shown again, polled again, nothing restarts.
        scene.hide();
        scene.resume();
        scene.follow();
        assert!(!scene.poll(false));
        assert_eq!(scene.computes[2], 2);
        assert!(scene.mc_job.is_none());
    }

    /// The Monte Carlo follows the measured ξ*: to it from (2.6)'s however close they are, then
    /// only when it moves by more than [`RESTART`] of its error bar; a restart drops the run
    /// in flight.
    #[test]
    fn the_monte_carlo_restarts_only_when_the_measured_xi_moves() {
        let mut scene = headless_scene();
        let config = scene.config;
        let base = scene.summary.clone().unwrap();
        let err = base.xi_measured_err.unwrap();
        assert!(err > 0.0);
        let with = |xi: Option<f64>| Summary {
            xi_measured: xi,
            ..base.clone()
        };
        let theory = McXi {
            xi: config.xi_theory(),
            measured: false,
        };
        let wanted = |s: Option<&Summary>, now| McXi::wanted(&config, s, now, RESTART);
        assert_eq!(wanted(None, None), theory);
        assert_eq!(wanted(Some(&with(None)), None), theory);
        let near = config.xi_theory() + 1e-3 * err;
        assert_eq!(
            wanted(Some(&with(Some(near))), Some(theory)),
            McXi {
                xi: near,
                measured: true
            }
        );
        let now = scene.mc_xi().unwrap();
        let moved = |f: f64| with(Some(now.xi + f * err));
        for (f, stays) in [
            (0.9 * RESTART, true),
            (-0.9 * RESTART, true),
            (1.1 * RESTART, false),
        ] {
            let want = wanted(Some(&moved(f)), Some(now));
            assert_eq!(want == now, stays, "{f}: {want:?} against {now:?}");
            // A headless frame follows every move.
            let exact = McXi::wanted(&config, Some(&moved(f)), Some(now), 0.0);
            assert_eq!(exact.xi, now.xi + f * err);
        }
        // In the live scene: a move within the bar starts nothing, beyond it one run at the new
        // ξ*.
        scene.headless = false;
        let starts = scene.computes[2];
        scene.summary = Some(moved(0.9 * RESTART));
        scene.follow();
        assert_eq!((scene.computes[2], scene.mc_job.is_none()), (starts, true));
        scene.summary = Some(moved(1.1 * RESTART));
        scene.follow();
        let first = Arc::clone(scene.mc_job.as_ref().unwrap().1.control());
        scene.summary = Some(moved(3.0 * RESTART));
        scene.follow();
        assert_eq!(scene.computes[2], starts + 2);
        assert!(first.is_cancelled(), "the run it replaced goes on");
        scene.poll(true);
        let at = scene.mc.as_ref().unwrap().0;
        assert_eq!(at.xi, now.xi + 3.0 * RESTART * err);
        let label = format!("Monte Carlo, ξ* = {}", at.shown());
        let panel = scene.phi_panel();
        assert!(panel.curves.iter().any(|c| c.label == label), "{label}");
    }
}
