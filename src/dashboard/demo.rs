//! `hcs demo`: the dashboard that runs itself, for a lecture, and the timed advance it shares
//! with the tour (`T`).
//!
//! The demo sweeps ξ* from [`SWEEP`]`.0` up to [`SWEEP`]`.1` and back at a fixed h, one slider
//! step ([`SWEEP_STEP`]) every [`SWEEP_TICKS`]-th of the interval, with a caption naming what
//! the charts show (the phase, or the critical domain where χ and τ* peak); then it walks the
//! tour of the paper's figures, one every interval; with `--loop` it starts again, else it
//! stops on the last figure. Space pauses and resumes; ←/→ step (in the sweep, ξ* by one step,
//! which pauses it; in the tour, the figures); any other key of the dashboard takes over (the
//! demo pauses and the key acts); `q` quits.
//!
//! Time comes in as an argument (`now`), so every step is a pure function of the state and the
//! clock: the terminal loop sleeps until [`Timer::due`] and calls [`tick`].

use super::app::{App, Control};
use super::gallery::{self, Mode};
use super::scenes::Scene;
use hcs_model::maxent::{Phase, in_critical_domain};
use std::time::{Duration, Instant};

/// The ξ* range of the sweep: through the transition at ξ* = 1.
pub const SWEEP: (f64, f64) = (0.5, 1.5);
/// One step of the sweep: the ξ* slider's fine step.
pub(crate) const SWEEP_STEP: f64 = 0.01;
/// Sweep steps per interval (at the default 8 s, four a second: the sweep up and back takes
/// 200 steps, 50 s).
pub const SWEEP_TICKS: u32 = 32;
/// The interval between figures when none is given (`--interval`, and the tour `T`).
pub(crate) const DEFAULT_INTERVAL: Duration = Duration::from_secs(8);
/// The range of `--interval`, in seconds.
pub(crate) const INTERVAL_RANGE: (f64, f64) = (1.0, 3600.0);

/// A step every `every`, paused or running.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Timer {
    pub(crate) every: Duration,
    /// When the next step is due; `None` while paused.
    pub(crate) due: Option<Instant>,
}

impl Timer {
    /// A timer whose first step is due `every` after `now`.
    pub fn running(every: Duration, now: Instant) -> Self {
        Self {
            every,
            due: Some(now + every),
        }
    }

    pub(crate) fn paused(&self) -> bool {
        self.due.is_none()
    }

    /// Pauses a running timer; resumes a paused one (the next step a whole interval away).
    pub(crate) fn toggle(&mut self, now: Instant) {
        self.due = match self.due {
            Some(_) => None,
            None => Some(now + self.every),
        };
    }

    pub(crate) fn pause(&mut self) {
        self.due = None;
    }

    /// After a step by hand: a running timer waits a whole interval again.
    pub(crate) fn restart(&mut self, now: Instant) {
        if self.due.is_some() {
            self.due = Some(now + self.every);
        }
    }

    /// Whether a step is due at `now`; if so the next is scheduled one interval on (from the
    /// due time, so steps keep their pace; from `now` when the loop fell behind).
    pub(crate) fn fire(&mut self, now: Instant) -> bool {
        match self.due {
            Some(t) if t <= now => {
                let next = t + self.every;
                self.due = Some(if next <= now { now + self.every } else { next });
                true
            }
            _ => false,
        }
    }
}

/// Where the demo is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Sweeping ξ*, upwards or back down.
    Sweep { up: bool },
    /// Walking the tour of the figures (the tour's own timer advances it).
    Tour,
    /// Stopped after the last figure (without `--loop`).
    End,
}

/// The running demo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demo {
    pub stage: Stage,
    /// The sweep's steps (one every interval / [`SWEEP_TICKS`]).
    pub(crate) sweep: Timer,
    /// The interval between figures.
    pub(crate) interval: Duration,
    /// Start again after the last figure.
    pub(crate) looping: bool,
}

impl Demo {
    /// A demo starting its sweep at `now`.
    pub(crate) fn new(interval: Duration, looping: bool, now: Instant) -> Self {
        Self {
            stage: Stage::Sweep { up: true },
            sweep: Timer::running(interval / SWEEP_TICKS, now),
            interval,
            looping,
        }
    }
}

/// Starts (or restarts) the demo in `app` at `now`: the first scene at ξ* = [`SWEEP`]`.0`.
pub fn start(app: &mut App, interval: Duration, looping: bool, now: Instant) {
    app.gallery = None;
    app.help = false;
    app.open_scene(Scene::MaxEntropy, None);
    set_xi(app, SWEEP.0);
    app.demo = Some(Demo::new(interval, looping, now));
}

fn set_xi(app: &mut App, xi: f64) {
    app.knobs.lock = super::Lock::Xi;
    // ξ* in the sweep's range is always a valid value.
    let _ = super::update::set(&mut app.knobs, &app.collision, Control::Xi, xi);
    app.refresh();
}

/// Advances the demo and the tour's timed advance to `now`; returns whether anything changed.
pub fn tick(app: &mut App, now: Instant) -> bool {
    let mut changed = false;
    if let Some(mut demo) = app.demo
        && let Stage::Sweep { up } = demo.stage
        && demo.sweep.fire(now)
    {
        let xi = ((app.knobs.xi / SWEEP_STEP).round() + if up { 1.0 } else { -1.0 }) * SWEEP_STEP;
        if up && xi >= SWEEP.1 {
            demo.stage = Stage::Sweep { up: false };
        }
        if !up && xi <= SWEEP.0 {
            set_xi(app, SWEEP.0);
            demo.stage = Stage::Tour;
            gallery::open_at(app, Mode::Tour, 1);
            if let Some(g) = app.gallery.as_mut() {
                g.timer = Some(Timer::running(demo.interval, now));
            }
        } else {
            set_xi(app, xi.clamp(SWEEP.0, SWEEP.1));
        }
        app.demo = Some(demo);
        changed = true;
    }
    if let Some(mut g) = app.gallery
        && let Some(mut timer) = g.timer
        && timer.fire(now)
    {
        g.timer = Some(timer);
        app.gallery = Some(g);
        let last = g.selected == crate::figures::COUNT;
        match app.demo {
            Some(d) if last && d.looping => start(app, d.interval, true, now),
            Some(mut d) if last => {
                d.stage = Stage::End;
                app.demo = Some(d);
                if let Some(g) = app.gallery.as_mut()
                    && let Some(t) = g.timer.as_mut()
                {
                    t.pause();
                }
            }
            _ => {
                gallery::update(app, gallery::Move::Step(1));
                // The step keeps the pace of the timer, not of a step by hand.
                if let Some(g) = app.gallery.as_mut() {
                    g.timer = Some(timer);
                }
            }
        }
        changed = true;
    }
    changed
}

/// The earliest time something is due (the loop sleeps until then at most).
pub(crate) fn due(app: &App) -> Option<Instant> {
    let sweep = app
        .demo
        .filter(|d| matches!(d.stage, Stage::Sweep { .. }))
        .and_then(|d| d.sweep.due);
    let tour = app.gallery.and_then(|g| g.timer).and_then(|t| t.due);
    match (sweep, tour) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// Space: pauses or resumes whatever is running (the sweep, or the tour's advance); at the end
/// of the demo, starts it again.
pub(crate) fn toggle(app: &mut App, now: Instant) {
    if let Some(g) = app.gallery.as_mut()
        && let Some(t) = g.timer.as_mut()
    {
        match app.demo {
            Some(d) if d.stage == Stage::End => start(app, d.interval, d.looping, now),
            _ => t.toggle(now),
        }
        return;
    }
    match app.demo {
        Some(d) if d.stage == Stage::Tour => {
            gallery::open_at(app, Mode::Tour, app.figure);
            if let Some(g) = app.gallery.as_mut() {
                g.timer = Some(Timer::running(d.interval, now));
            }
        }
        Some(mut d) => {
            d.sweep.toggle(now);
            app.demo = Some(d);
        }
        None => {}
    }
}

/// Pauses the demo for a key that takes over (the sweep, and the tour's advance).
pub(crate) fn pause(app: &mut App) {
    if let Some(d) = app.demo.as_mut() {
        d.sweep.pause();
    }
    if let Some(g) = app.gallery.as_mut()
        && let Some(t) = g.timer.as_mut()
    {
        t.pause();
    }
}

/// Whether the demo (or the tour's advance) is running, not paused.
pub fn running(app: &App) -> bool {
    let sweeping = app
        .demo
        .is_some_and(|d| matches!(d.stage, Stage::Sweep { .. }) && !d.sweep.paused());
    sweeping
        || app
            .gallery
            .and_then(|g| g.timer)
            .is_some_and(|t| !t.paused())
}

/// The one-line caption of the sweep at (ξ*, h): what the charts show.
pub(crate) fn caption(xi: f64, h: f64, unicode: bool) -> &'static str {
    match (in_critical_domain(xi, h), Phase::of(xi), unicode) {
        (true, _, true) | (false, Phase::Critical, true) => "critical: χ and τ* peak",
        (true, _, false) | (false, Phase::Critical, false) => "critical: chi and tau* peak",
        (false, Phase::Normal, true) => "normal phase: φ̄_s ∝ h",
        (false, Phase::Normal, false) => "normal phase: phibar_s ~ h",
        (false, Phase::Ordered, true) => "ordered: φ̄_s → ξ*² − 1",
        (false, Phase::Ordered, false) => "ordered: phibar_s -> xi*^2 - 1",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_timer_fires_once_per_interval_and_pauses() {
        let t0 = Instant::now();
        let s = Duration::from_secs(1);
        let mut t = Timer::running(s, t0);
        assert!(!t.fire(t0));
        assert!(t.fire(t0 + s));
        assert!(!t.fire(t0 + s));
        assert!(t.fire(t0 + 2 * s));
        t.toggle(t0 + 2 * s);
        assert!(t.paused());
        assert!(!t.fire(t0 + 10 * s));
        t.toggle(t0 + 10 * s);
        assert!(!t.fire(t0 + 10 * s));
        assert!(t.fire(t0 + 11 * s));
        // Far behind: one step, the next an interval from now.
        assert!(t.fire(t0 + 100 * s));
        assert!(!t.fire(t0 + 100 * s + s / 2));
    }

    #[test]
    fn captions_follow_the_phase_and_the_critical_domain() {
        assert_eq!(caption(0.5, 1e-2, true), "normal phase: φ̄_s ∝ h");
        assert_eq!(caption(0.95, 1e-2, true), "critical: χ and τ* peak");
        assert_eq!(caption(1.0, 1e-2, true), "critical: χ and τ* peak");
        assert_eq!(caption(1.2, 1e-2, true), "ordered: φ̄_s → ξ*² − 1");
        assert!(caption(1.2, 1e-2, false).is_ascii());
    }
}
