//! The simulation scene: Monte Carlo against the theories at the current h. On the left φ̄_s
//! against ξ* from the maximum-entropy theory (2.8), the Fokker–Planck equation (3.4) and the
//! deterministic limit φ_0s (h = 0, Fig. 9), with Monte Carlo points at [`XI`] whose error bars
//! shrink as blocks arrive; on the right the Monte Carlo P(φ) at the current ξ* over the
//! Fokker–Planck P_s(φ).
//!
//! The Monte Carlo ([`crate::monte_carlo`]) runs in background [`Job`]s (one per parameter
//! change): block b of every ξ* in turn, each sent back as a [`Tally`] and merged with
//! [`Tally::merge`], so all points get error bars after two rounds and the merged result is
//! that of `hcs mc` with the same [`spec`]. A run is cancelled (its job dropped) when its
//! parameters change, and paused when the scene is hidden ([`SceneView::hide`]: no work then,
//! and what it received is kept for when the scene is shown again); only this scene and the
//! dynamics scene start it, and only while shown.

use super::SceneView;
use crate::chart::{Scale, Stroke};
use crate::dashboard::app::Knobs;
use crate::dashboard::job::Job;
use crate::dashboard::memo::Shared;
use crate::dashboard::render::Ctx;
use crate::figures::{self, AxisSpec, Curve, Mark, Panel, linear, nice_bounds};
use crate::monte_carlo::{self, Schedule, Spec, Summary, Tally};
use crate::real;
use hcs_model::fokker_planck::{self, FokkerPlanck};
use hcs_model::params::Params;
use hcs_model::{deterministic, maxent};

/// The ξ* of the Monte Carlo points: both phases and the critical region.
pub const XI: [f64; 6] = [0.5, 0.9, 1.0, 1.1, 1.5, 2.0];
/// Blocks per run (the jackknife's error bars need two; 8 give them to ~25 %).
pub(crate) const BLOCKS: usize = 8;
/// Shortest and longest run in s (see [`s_max`]).
pub(crate) const S_MAX: (f64, f64) = (40.0, 250.0);
/// Histogram bins.
pub(crate) const HIST_BINS: usize = 40;
/// Hard-sphere collisions per particle per unit s are ≥ 3/(8h) (the rate at c0 = 0, growing
/// with |c0|, module docs of [`crate::monte_carlo`]); a block is given about this many
/// collisions, so that the run's cost does not grow as h → 0.
const BLOCK_COLLISIONS: f64 = 2e5;
/// Fewest and most particles in a block.
const BLOCK_PARTICLES: (u64, u64) = (8, 250);
/// The work a headless frame (`hcs snapshot`, `hcs export`) waits for, per run, in estimated
/// events ([`Spec::events`]): 10⁷, about half a CPU-second at the measured 2×10⁷ collisions per
/// second, so that the scene's seven runs finish in seconds at any (ξ*, h). A run above it is
/// not started there (the panel titles say "capped").
pub(crate) const HEADLESS_EVENTS: f64 = 1e7;
/// The work of one run in the live dashboard: 10⁹ events, under a minute per ξ*; a cancel then
/// takes effect within ~10⁹/(pairs · grid times) ≲ 10⁶ events (a grid step of a pair). Below
/// h ≈ 10⁻⁵ (where the blocks' particles hit their floor) or for ξ* ≳ 10⁵ the runs are capped:
/// those are for `hcs mc`.
pub(crate) const LIVE_EVENTS: f64 = 1e9;
/// The theory curves' ξ* grid: [0, 2.5] in steps of 1/16.
const THEORY_XI: (f64, f64, usize) = (0.0, 2.5, 41);

/// The length of a run at (ξ*, h): the [`Schedule`]'s s_max (relaxation 10/λ, then a window
/// of max(10/λ, 25), λ = min(λ1, 1/τ*) the slowest rate of the theories) within [`S_MAX`] =
/// [40, 250]; the window starts at the schedule's s_r, at most s_max/2 ([`Spec`]'s default).
/// The cap keeps a run responsive as h → 0 (λ ∝ h^½ at ξ* = 1), where the window may start
/// before the run has relaxed: the points then say "not stationary" ([`Summary::stationary`]).
/// A fixed s_max = 40 was too short near ξ* = 1: at h = 10⁻² it gave φ̄_s = 0.185 against the
/// Fokker–Planck 0.168.
pub(crate) fn s_max(xi: f64, h: f64) -> f64 {
    let s = Params::new(xi, h).map_or(f64::NAN, |p| Schedule::new(p).s_max);
    // max/min, not clamp: a NaN (invalid parameters) gives the shortest run.
    s.max(S_MAX.0).min(S_MAX.1)
}

/// The Monte Carlo run of the scene at (ξ*, h): [`BLOCKS`] blocks of particles chosen so a
/// block costs about `BLOCK_COLLISIONS` (2×10⁵) collisions, the run length [`s_max`] on a
/// grid of ds ≤ 1 (a cancel takes effect within one step), a Maxwellian start with φ0 = 1,
/// seed 1, [`HIST_BINS`] bins up to the default histogram end.
pub fn spec(xi: f64, h: f64) -> Spec {
    let s_max = s_max(xi, h);
    let per_block = (BLOCK_COLLISIONS * 8.0 * h / (3.0 * s_max))
        .clamp(BLOCK_PARTICLES.0 as f64, BLOCK_PARTICLES.1 as f64) as u64;
    Spec {
        particles: per_block * BLOCKS as u64,
        s_max: Some(s_max),
        points: s_max.ceil() as usize,
        blocks: BLOCKS,
        hist_bins: HIST_BINS,
        ..Spec::new(xi, h)
    }
}

/// A running (or finished) Monte Carlo at some ξ* and one h: the blocks received so far (also
/// the dynamics scene's).
pub(super) struct Run {
    /// The worker: (run index, one block).
    job: Job<(usize, Tally)>,
    /// Per run: the merged blocks and their summary (from two blocks on).
    tallies: Vec<Option<(Tally, Option<Summary>)>>,
    /// Per run: (ξ*, h).
    at: Vec<(f64, f64)>,
    /// Per run: whether it was left out, over the work cap.
    capped: Vec<bool>,
}

impl Run {
    /// Starts the worker: rounds b = 0 … [`BLOCKS`] − 1, block b of each ξ* in order, leaving
    /// out the runs whose [`Spec::events`] exceed `cap`.
    ///
    /// # Errors
    /// A message when the runs are invalid (h = 0: the Monte Carlo needs h > 0).
    pub(super) fn start(xis: &[f64], h: f64, cap: f64) -> Result<Self, String> {
        let at: Vec<(f64, f64)> = xis.iter().map(|&xi| (xi, h)).collect();
        Self::start_at(&at, cap)
    }

    /// As [`Run::start`], for runs at any (ξ*, h).
    ///
    /// # Errors
    /// As [`Run::start`].
    pub(super) fn start_at(at: &[(f64, f64)], cap: f64) -> Result<Self, String> {
        let configs = at
            .iter()
            .map(|&(xi, h)| {
                spec(xi, h).validate().map_err(|_| {
                    format!(
                        "h = {}: the Monte Carlo needs h > 0 (no noise at h = 0)",
                        real::label(h)
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let capped: Vec<bool> = at
            .iter()
            .map(|&(xi, h)| spec(xi, h).events() > cap)
            .collect();
        let configs: Vec<_> = configs
            .into_iter()
            .zip(&capped)
            .map(|(c, &capped)| (!capped).then_some(c))
            .collect();
        let job = Job::spawn(move |w| {
            for b in 0..BLOCKS {
                for (i, c) in configs.iter().enumerate() {
                    let Some(c) = c else { continue };
                    w.checkpoint()?;
                    w.send((i, monte_carlo::run_tally_block(c, b, w.control())?))?;
                }
            }
            Ok(())
        });
        Ok(Self {
            job,
            tallies: vec![None; at.len()],
            at: at.to_vec(),
            capped,
        })
    }

    /// Merges what arrived (`wait`: until the worker is done, unless it is paused: then what
    /// has arrived); returns whether anything did.
    pub(super) fn poll(&mut self, wait: bool) -> bool {
        let polled = self.job.poll(wait && !self.job.control().is_paused());
        let changed = polled.changed();
        for (i, block) in polled.got {
            let merged = match self.tallies[i].take() {
                // The worker sends each block of a config once, so merging succeeds.
                Some((old, s)) => match Tally::merge(vec![old.clone(), block]) {
                    Ok(t) => t,
                    Err(_) => {
                        self.tallies[i] = Some((old, s));
                        continue;
                    }
                },
                None => block,
            };
            let summary = merged.summary();
            self.tallies[i] = Some((merged, summary));
        }
        changed
    }

    /// True while the worker may still send blocks.
    pub(super) fn running(&self) -> bool {
        self.job.running()
    }

    /// Blocks received over blocks asked for.
    pub(super) fn progress(&self) -> (usize, usize) {
        let got = self
            .tallies
            .iter()
            .flatten()
            .map(|(t, _)| t.blocks().len())
            .sum();
        (got, BLOCKS * (self.at.len() - self.capped()))
    }

    /// How many ξ* were left out, over the work cap.
    pub(super) fn capped(&self) -> usize {
        self.capped.iter().filter(|&&c| c).count()
    }

    /// What a panel title says of a sweep (or why there is none): the blocks received, the ξ*
    /// left out over the cap and the points that are not stationary.
    pub(super) fn status(run: Option<&Result<Self, String>>) -> String {
        match run {
            None => String::new(),
            Some(Err(e)) => format!("; {e}"),
            Some(Ok(r)) => {
                let (got, all) = r.progress();
                let drifting = match r.points().filter(|(_, s)| s.drifted()).count() {
                    0 => String::new(),
                    n => format!(", {n} not stationary"),
                };
                match r.capped() {
                    0 => format!(", MC {got}/{all}{drifting}"),
                    n if n == r.at.len() => ", MC capped".into(),
                    n => format!(", MC {got}/{all}, {n} capped{drifting}"),
                }
            }
        }
    }

    /// (ξ*, summary) of the points with error bars so far.
    pub(super) fn points(&self) -> impl Iterator<Item = (f64, &Summary)> {
        self.points_at().map(|((xi, _), s)| (xi, s))
    }

    /// ((ξ*, h), summary) of the runs with error bars so far.
    pub(super) fn points_at(&self) -> impl Iterator<Item = ((f64, f64), &Summary)> {
        self.at
            .iter()
            .zip(&self.tallies)
            .filter_map(|(&at, t)| Some((at, t.as_ref()?.1.as_ref()?)))
    }
}

/// The Monte Carlo of a scene: the sweep over [`XI`] at the current h and the run at the
/// current ξ*, each restarted when its parameters change (the old one is cancelled as it is
/// dropped), and paused when the scene is hidden: what it received is kept, and it goes on
/// where it stopped when the scene is shown again at the same parameters.
#[derive(Default)]
pub struct Runs {
    /// h of the sweep.
    h_key: Option<u64>,
    /// (ξ*, h) of the run at the current ξ*.
    xi_h_key: Option<[u64; 2]>,
    /// The sweep, or why there is none.
    pub(super) sweep: Option<Result<Run, String>>,
    /// The run at the current ξ*, or why there is none.
    pub(super) here: Option<Result<Run, String>>,
    /// The (ξ*, h) of runs that do not follow the knobs (none for the simulation scene).
    fixed_at: Vec<(f64, f64)>,
    /// Those runs, started with the first refresh while shown.
    pub(super) fixed: Option<Result<Run, String>>,
    /// Runs started.
    started: u64,
    /// A headless frame: runs are capped at [`HEADLESS_EVENTS`], not [`LIVE_EVENTS`].
    headless: bool,
}

impl Runs {
    /// Blocks received over blocks asked for, summed over every run (the finished ones too, so
    /// that the total does not drop as one ends); `None` when none is still going (the status
    /// line shows it while the scene fills in).
    pub(super) fn progress(&self) -> Option<(usize, usize)> {
        self.all().any(Run::running).then(|| {
            self.all()
                .map(Run::progress)
                .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
        })
    }

    /// With runs at the fixed points `at` as well.
    pub(super) fn with_fixed(at: &[(f64, f64)]) -> Self {
        Self {
            fixed_at: at.to_vec(),
            ..Self::default()
        }
    }

    /// Resumes the runs paused by [`Runs::hide`] and restarts those whose parameters changed;
    /// returns whether h changed and whether (ξ*, h) did.
    pub(super) fn refresh(&mut self, xi: f64, h: f64) -> (bool, bool) {
        for run in self.all() {
            run.job.control().resume();
        }
        let cap = if self.headless {
            HEADLESS_EVENTS
        } else {
            LIVE_EVENTS
        };
        let h_changed = self.h_key != Some(h.to_bits());
        if h_changed {
            self.h_key = Some(h.to_bits());
            self.sweep = Some(Run::start(&XI, h, cap));
            self.started += 1;
        }
        let key = [xi.to_bits(), h.to_bits()];
        let here_changed = self.xi_h_key != Some(key);
        if here_changed {
            self.xi_h_key = Some(key);
            self.here = Some(Run::start(&[xi], h, cap));
            self.started += 1;
        }
        if self.fixed.is_none() && !self.fixed_at.is_empty() {
            self.fixed = Some(Run::start_at(&self.fixed_at, cap));
            self.started += 1;
        }
        (h_changed, here_changed)
    }

    /// Pauses the runs: each worker stops before its next block (the block under way is
    /// finished and kept), and nothing is lost; [`Runs::refresh`] resumes them.
    pub(super) fn hide(&mut self) {
        for run in self.all() {
            run.job.control().pause();
        }
    }

    /// The runs there are.
    fn all(&self) -> impl Iterator<Item = &Run> {
        [&self.sweep, &self.here, &self.fixed]
            .into_iter()
            .flatten()
            .flatten()
    }

    /// True while a run's worker may compute: not done and not paused.
    pub fn working(&self) -> bool {
        self.all()
            .any(|run| run.running() && !run.job.control().is_paused())
    }

    /// Caps the runs for a headless frame.
    pub(super) fn headless(&mut self) {
        self.headless = true;
    }

    /// Merges what arrived (`wait`: until the workers are done); returns whether anything did.
    pub(super) fn poll(&mut self, wait: bool) -> bool {
        let mut changed = false;
        for run in [&mut self.sweep, &mut self.here, &mut self.fixed]
            .into_iter()
            .flatten()
            .flatten()
        {
            changed |= run.poll(wait);
        }
        changed
    }

    /// How many runs were started.
    pub(super) fn started(&self) -> u64 {
        self.started
    }

    /// The sweep's points with error bars so far.
    pub(super) fn sweep_points(&self) -> Vec<(f64, &Summary)> {
        let run = self.sweep.as_ref().and_then(|r| r.as_ref().ok());
        run.map(|r| r.points().collect()).unwrap_or_default()
    }

    /// The summary of the run at the current ξ*, once it has error bars.
    pub(super) fn here_summary(&self) -> Option<&Summary> {
        let run = self.here.as_ref()?.as_ref().ok()?;
        run.points().next().map(|(_, s)| s)
    }
}

/// The theory curves at one h: φ̄_s(ξ*) from the maximum-entropy theory (2.8)
/// ([`maxent::stationary`], a few ulp), the Fokker–Planck equation (3.4)
/// ([`fokker_planck::stationary_mean`] on the solver's default grid, ~0.2 ms a point) and the
/// deterministic limit φ_0s ([`deterministic::phi_0s`], ≤ 1e−12), on the grid `THEORY_XI`
/// (41 points: a few ms on the UI thread when h changes). Values are the functions' own; NaN
/// (a break) where one has none (Fokker–Planck at h = 0, φ_0s = 0 below ξ* = 1).
pub fn theory(h: f64) -> Vec<Curve> {
    let xs = figures::linspace(THEORY_XI.0, THEORY_XI.1, THEORY_XI.2);
    let p = [("h", h)];
    vec![
        figures::curve(figures::MAX_ENTROPY, &p, Stroke::Solid, &xs, |xi| {
            Params::new(xi, h).map_or(f64::NAN, |p| maxent::stationary(p).phi)
        }),
        figures::curve(figures::FOKKER_PLANCK, &p, Stroke::Dashed, &xs, |xi| {
            fokker_planck::stationary_mean(xi, h).unwrap_or(f64::NAN)
        }),
        // 0 below ξ* = 1: off a log axis, so a break.
        figures::curve("φ̄_0s (h = 0)", &[("h", 0.0)], Stroke::Dotted, &xs, |xi| {
            let phi = deterministic::phi_0s(xi);
            if phi > 0.0 { phi } else { f64::NAN }
        }),
    ]
}

/// The legend's name of Monte Carlo points with their error bars: the marks' and the bars'
/// (listed once, with the marks' circle: [`crate::chart::Panel::marks_label`]).
pub(super) const MC_POINTS: &str = "Monte Carlo ± σ";

/// Vertical segments (x, y − σ) – (x, y + σ), separated by NaN points (breaks); a lower end
/// below `floor` is drawn from `floor` (the axis bottom of a log axis).
pub(super) fn error_bars(
    points: impl Iterator<Item = (f64, f64, f64)>,
    floor: f64,
) -> Vec<[f64; 2]> {
    points
        .flat_map(|(x, y, e)| [[x, (y - e).max(floor)], [x, y + e], [x, f64::NAN]])
        .collect()
}

/// Simulation against theory at the current (ξ*, h).
#[derive(Default)]
pub(crate) struct Simulation {
    theory: Vec<Curve>,
    stationary: Option<fokker_planck::Stationary>,
    /// The Monte Carlo at [`XI`] and at the current ξ* (its histogram).
    runs: Runs,
    /// Computations of the theory curves and of P_s.
    computes: [u64; 2],
}

impl Simulation {
    /// φ̄_s against ξ*: the theories and the Monte Carlo points.
    fn sweep_panel(&self, h: f64) -> Panel {
        let mut curves = self.theory.clone();
        let points = self.runs.sweep_points();
        let marks: Vec<Mark> = points
            .iter()
            .map(|(xi, s)| Mark {
                label: format!(
                    "Monte Carlo ξ* = {}{}",
                    real::label(*xi),
                    if s.drifted() { ", not stationary" } else { "" }
                ),
                x: *xi,
                y: s.phi_mean,
                symbol: None,
            })
            .collect();
        let mut bounds = figures::log_bounds(&curves, 6.0);
        for m in &marks {
            if m.y > 0.0 {
                bounds[0] = bounds[0].min(figures::decade(m.y.log10().floor() as i32));
                bounds[1] = bounds[1].max(figures::decade(m.y.log10().ceil() as i32));
            }
        }
        curves.push(Curve {
            role: crate::chart::Role::Auto,
            label: MC_POINTS.into(),
            params: vec![("h".into(), h)],
            stroke: Stroke::Solid,
            points: error_bars(
                points.iter().map(|(x, s)| (*x, s.phi_mean, s.phi_mean_err)),
                bounds[0],
            ),
        });
        let status = Run::status(self.runs.sweep.as_ref());
        Panel {
            equal_scale: false,
            short_title: None,
            note: figures::fokker_planck_note(h),
            title: format!("φ̄_s(ξ*), h = {}{status}", real::label(h)),
            x: linear("ξ*", [THEORY_XI.0, THEORY_XI.1]),
            y: AxisSpec {
                label: "φ̄_s".into(),
                scale: Scale::Log,
                bounds,
            },
            curves,
            marks,
            marks_label: Some(MC_POINTS.into()),
            now: None,
        }
    }

    /// P(φ) at the current ξ*: the Monte Carlo histogram over the Fokker–Planck P_s.
    fn hist_panel(&self, xi: f64, h: f64) -> Panel {
        let summary = self.runs.here_summary();
        let top = monte_carlo::default_hist_max(xi, h);
        let p = vec![("xi".to_string(), xi), ("h".to_string(), h)];
        let mut curves = Vec::new();
        if let Some(st) = &self.stationary {
            curves.push(Curve {
                role: crate::chart::Role::Auto,
                label: format!("P_s ({})", figures::FOKKER_PLANCK),
                params: p.clone(),
                stroke: Stroke::Solid,
                points: st
                    .phi
                    .iter()
                    .zip(&st.density)
                    .filter(|(phi, _)| **phi <= top)
                    .map(|(&phi, &d)| [phi, d])
                    .collect(),
            });
        }
        if let Some(s) = summary {
            let w = s.hist_bin_width;
            let bins = || s.hist_density.iter().zip(&s.hist_density_err).enumerate();
            curves.push(Curve {
                role: crate::chart::Role::Auto,
                label: "Monte Carlo".into(),
                params: p.clone(),
                stroke: Stroke::Solid,
                points: bins()
                    .flat_map(|(j, (&d, _))| [[j as f64 * w, d], [(j + 1) as f64 * w, d]])
                    .collect(),
            });
            curves.push(Curve {
                role: crate::chart::Role::Auto,
                label: "Monte Carlo ± σ".into(),
                params: p,
                stroke: Stroke::Solid,
                points: error_bars(
                    bins().map(|(j, (&d, &e))| ((j as f64 + 0.5) * w, d, e)),
                    0.0,
                ),
            });
        }
        let title = match &self.runs.here {
            Some(Err(e)) => e.clone(),
            Some(Ok(r)) if r.capped() > 0 => {
                format!(
                    "P(φ) at ξ* = {}, h = {}: MC capped",
                    real::label(xi),
                    real::label(h)
                )
            }
            Some(Ok(r)) if r.running() => {
                let (got, all) = r.progress();
                format!("P(φ) at ξ* = {}, MC {got}/{all}", real::label(xi))
            }
            _ if summary.is_some_and(Summary::drifted) => {
                format!(
                    "P(φ) at ξ* = {}, h = {}: not stationary",
                    real::label(xi),
                    real::label(h)
                )
            }
            _ => format!("P(φ) at ξ* = {}, h = {}", real::label(xi), real::label(h)),
        };
        Panel {
            equal_scale: false,
            short_title: None,
            note: figures::fokker_planck_note(h),
            title,
            y: linear("P", nice_bounds(&curves)),
            x: linear("φ", [0.0, top]),
            curves,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        }
    }
}

impl SceneView for Simulation {
    fn refresh(&mut self, k: &Knobs, _shared: &Shared) {
        let (h_changed, here_changed) = self.runs.refresh(k.xi, k.h);
        if h_changed {
            self.theory = theory(k.h);
            self.computes[0] += 1;
        }
        if here_changed {
            self.stationary = FokkerPlanck::new(k.xi, k.h, super::distribution::CELLS)
                .ok()
                .map(|fp| fp.stationary());
            self.computes[1] += 1;
        }
    }

    fn runs(&mut self) -> Option<&mut Runs> {
        Some(&mut self.runs)
    }

    fn progress(&self) -> Option<(usize, usize)> {
        self.runs.progress()
    }

    fn charts(&self) -> usize {
        2
    }

    fn computes(&self) -> Vec<(&'static str, u64)> {
        vec![
            ("theory", self.computes[0]),
            ("stationary", self.computes[1]),
            ("monte-carlo", self.runs.started()),
        ]
    }

    fn data(&self, ctx: &Ctx) -> Vec<Panel> {
        let (xi, h) = (ctx.knobs.xi, ctx.knobs.h);
        vec![self.sweep_panel(h), self.hist_panel(xi, h)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monte_carlo::Control;
    use std::time::Duration;

    #[test]
    fn a_cancelled_run_stops_its_worker() {
        let mut run = Run::start(&XI, 1e-3, LIVE_EVENTS).unwrap();
        let control = std::sync::Arc::clone(run.job.control());
        control.cancel();
        // The worker stops within one grid step of its particle: the job ends with the sweep
        // unfinished.
        while run.running() {
            run.poll(true);
        }
        let done = control.particles_done();
        let all: u64 = XI.iter().map(|&xi| spec(xi, 1e-3).particles).sum();
        assert!(done < all, "the sweep ran to its end: {done} of {all}");
        std::thread::sleep(Duration::from_millis(50));
        assert_eq!(
            control.particles_done(),
            done,
            "no particle runs after the cancel"
        );
    }

    #[test]
    fn runs_follow_the_schedule_within_bounds() {
        let schedule = |xi, h| Schedule::new(Params::new(xi, h).unwrap()).s_max;
        // Fast relaxation (elastic bath, large h): the floor; at the critical point the
        // schedule, and the cap as h → 0.
        assert!(schedule(0.0, 0.5) < S_MAX.0);
        assert_eq!(s_max(0.0, 0.5), S_MAX.0);
        assert_eq!(s_max(1.0, 1e-2), schedule(1.0, 1e-2));
        assert!(s_max(1.0, 1e-2) > S_MAX.0);
        assert_eq!(s_max(1.0, 1e-5), S_MAX.1);
        let spec = spec(1.0, 1e-3);
        assert!(spec.s_max.unwrap() / spec.points as f64 <= 1.0);
    }

    #[test]
    fn a_block_costs_about_block_collisions() {
        // Unclamped: N_b · s_max · 3/(8h) = BLOCK_COLLISIONS to rounding, and a real block
        // (the rate grows with |c0| above 3/(8h)) costs between that and a few times it.
        let h = 1e-2;
        let config = spec(0.5, h).validate().unwrap();
        let n = config.particles() / BLOCKS as u64;
        let bound = n as f64 * s_max(0.5, h) * 3.0 / (8.0 * h);
        assert!((bound / BLOCK_COLLISIONS - 1.0).abs() < 0.01, "{bound}");
        let block = monte_carlo::run_tally_block(&config, 0, &Control::new()).unwrap();
        let got = block.blocks()[0].collisions as f64;
        assert!((bound..3.0 * bound).contains(&got), "{got} vs {bound}");
        // Small h: the fewest particles; h = 0: no run.
        assert_eq!(spec(0.5, 1e-4).particles, BLOCK_PARTICLES.0 * BLOCKS as u64);
        assert!(Run::start(&XI, 0.0, LIVE_EVENTS).is_err());
    }

    /// The estimate bounds a real run's candidates (plus the part ends) without overstating them
    /// much, at cheap points in each phase; a capped run leaves the expensive ξ* out (h = 1e-10
    /// ran for hours).
    #[test]
    fn events_estimate_the_work_and_the_cap_leaves_costly_runs_out() {
        for (xi, h) in [(0.5, 0.3), (1.5, 0.3), (1.5, 0.05)] {
            let sp = spec(xi, h);
            let config = sp.validate().unwrap();
            let block = monte_carlo::run_tally_block(&config, 0, &Control::new()).unwrap();
            let candidates = block.blocks()[0].candidates as f64 * BLOCKS as f64;
            // At most this many part ends, which the tally does not count.
            let ends = sp.particles as f64 * (sp.s_max.unwrap() * 0.5 * xi + sp.points as f64);
            let estimate = sp.events();
            assert!(
                (candidates..3.0 * candidates + ends).contains(&estimate),
                "ξ* = {xi}, h = {h}: {estimate:e} for {candidates:e} candidates, {ends:e} ends"
            );
        }
        let run = Run::start(&XI, 1e-10, HEADLESS_EVENTS).unwrap();
        assert_eq!(run.capped(), XI.len());
        assert_eq!(run.progress(), (0, 0));
        let run = Run::start(&XI, 0.3, HEADLESS_EVENTS).unwrap();
        assert_eq!(run.capped(), 0);
        assert!(spec(1e6, 0.01).events() > HEADLESS_EVENTS);
        assert!(spec(1.0, 1e-6).events() > LIVE_EVENTS);
        assert!(spec(1.0, 1e-4).events() < LIVE_EVENTS);
    }
}
