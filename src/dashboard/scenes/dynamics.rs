//! The dynamics scene: the Monte Carlo's relaxation and diffusion against the theories at the
//! current h and ξ*.
//!
//! - the relaxation rate against ξ*: the Fokker–Planck λ1 (3.4) and the maximum-entropy 1/τ*
//!   (2.26), with the Monte Carlo's rate ([`Summary::relaxation_rate`]) at the ξ* of the
//!   simulation scene ([`super::simulation::XI`]), each with its error bar, the minimum at the
//!   transition (critical slowing down);
//! - D* against ξ*: (4.7) and the Monte Carlo's MSD slope where the velocity has decorrelated
//!   within the window;
//! - MSD*(s) at the current ξ*: the Monte Carlo over (4.11), with its ballistic s² and
//!   diffusive 6D*s asymptotes (4.12), which cross at s = 1/ω_D;
//! - the autocorrelations at the current ξ*: the velocity's against e^{−ω_D s} (4.3) and
//!   φ's against e^{−λ1 s} (3.4's slowest mode), both over the lag s in the paper's time
//!   (2.5), as (4.6) and (4.11) write it (the s′ of (4.3));
//! - the rate against h at the critical point ξ* = 1, log–log: λ1, 1/τ* and the critical
//!   domain's √h law, with Monte Carlo runs at [`CRITICAL_H`] = 10⁻¹ … 3 × 10⁻³ (started
//!   once, whatever the knobs).
//!
//! The runs are the simulation scene's ([`super::simulation::spec`]: the default schedule within
//! [40, 250] in s, capped in work as there), run on worker threads, cancelled when the
//! parameters change and when the scene is dropped, paused (and kept) while it is hidden; the
//! panel titles say how far they are.

use super::SceneView;
use super::simulation::{MC_POINTS, Run, Runs, error_bars};
use crate::chart::{Role, Scale, Stroke};
use crate::dashboard::app::Knobs;
use crate::dashboard::memo::Shared;
use crate::dashboard::render::Ctx;
use crate::figures::{self, AxisSpec, Curve, Mark, Panel, linear, nice_bounds};
use crate::monte_carlo::Summary;
use crate::real;
use hcs_model::fokker_planck::{DEFAULT_CELLS, FokkerPlanck};
use hcs_model::params::Params;
use hcs_model::{diffusion, maxent};

/// The theory curves' ξ* grid: [0, 2.5] in steps of 1/16 (λ1 on the solver's default grid,
/// ~1 ms a point: ~40 ms on the UI thread when h changes).
const THEORY_XI: (f64, f64, usize) = (0.0, 2.5, 41);

/// Samples of the lag curves.
const LAG_SAMPLES: usize = 100;

/// The h of the Monte Carlo runs at the critical point ξ* = 1 (rate against h). Not 10⁻³:
/// its rate needs a window of ~2 × 2/λ1 = 120 after a relaxation of 10/λ1 = 300, beyond the
/// scene's runs (s ≤ 250); `hcs mc --xi 1 --h 1e-3` has it (README).
pub const CRITICAL_H: [f64; 4] = [0.1, 0.03, 0.01, 3e-3];

/// The h range of the rate-against-h panel, in decades.
const H_DECADES: (i32, i32) = (-4, 0);

/// The rate against h at ξ* = 1: λ1 and 1/τ*, and the critical domain's √h law through λ1 at
/// the smallest h (10⁻⁴).
pub(crate) fn critical_theory() -> Vec<Curve> {
    let hs = figures::logspace(f64::from(H_DECADES.0), -0.5, THEORY_XI.2);
    let p = [("xi", 1.0)];
    let lambda1 =
        |h| FokkerPlanck::new(1.0, h, DEFAULT_CELLS).map_or(f64::NAN, |fp| fp.relaxation_rate());
    let low = figures::decade(H_DECADES.0);
    let scale = lambda1(low) / low.sqrt();
    vec![
        figures::curve("Fokker–Planck λ1, O(h)", &p, Stroke::Solid, &hs, lambda1),
        figures::curve("max-entropy estimate 1/τ*", &p, Stroke::Dashed, &hs, |h| {
            Params::new(1.0, h).map_or(f64::NAN, |p| maxent::stationary(p).inv_tau())
        }),
        figures::curve("∝ √h", &p, Stroke::Dotted, &hs, |h| scale * h.sqrt()),
    ]
}

/// The theory curves against ξ* at one h: (λ1, 1/τ*) and (D*).
pub fn theory(h: f64) -> [Vec<Curve>; 2] {
    let xs = figures::linspace(THEORY_XI.0, THEORY_XI.1, THEORY_XI.2);
    let p = [("h", h)];
    let st = |xi| Params::new(xi, h).ok().map(maxent::stationary);
    [
        vec![
            figures::curve("Fokker–Planck λ1, O(h)", &p, Stroke::Solid, &xs, |xi| {
                FokkerPlanck::new(xi, h, DEFAULT_CELLS).map_or(f64::NAN, |fp| fp.relaxation_rate())
            }),
            figures::curve("max-entropy estimate 1/τ*", &p, Stroke::Dashed, &xs, |xi| {
                st(xi).map_or(f64::NAN, |s| s.inv_tau())
            }),
        ],
        vec![figures::curve("D* (4.7)", &p, Stroke::Solid, &xs, |xi| {
            st(xi)
                .and_then(|s| diffusion::diffusion(diffusion::omega_d(&s)))
                .unwrap_or(f64::NAN)
        })],
    ]
}

/// The Monte Carlo's relaxation and diffusion against the theories.
pub(crate) struct Dynamics {
    theory: Option<[Vec<Curve>; 2]>,
    /// The rate against h at ξ* = 1 ([`critical_theory`]), computed once.
    critical: Vec<Curve>,
    /// The Monte Carlo at the simulation scene's ξ* and at the current ξ* (its MSD and
    /// autocorrelations).
    runs: Runs,
    /// Computations of the theory curves.
    computes: u64,
}

impl Default for Dynamics {
    fn default() -> Self {
        let at: Vec<(f64, f64)> = CRITICAL_H.iter().map(|&h| (1.0, h)).collect();
        Self {
            theory: None,
            critical: Vec::new(),
            runs: Runs::with_fixed(&at),
            computes: 0,
        }
    }
}

/// A value ± error at x, as a mark and an error bar.
struct Estimate {
    label: String,
    x: f64,
    y: f64,
    err: f64,
}

/// The error bars of `points` ([`MC_POINTS`]), lower ends clamped at `floor`, and their
/// marks (a panel lists both under that name: `marks_label`).
fn monte_carlo(
    points: Vec<Estimate>,
    floor: f64,
    params: Vec<(String, f64)>,
) -> (Curve, Vec<Mark>) {
    let bars = Curve {
        role: Role::Auto,
        label: MC_POINTS.into(),
        params,
        stroke: Stroke::Solid,
        points: error_bars(points.iter().map(|p| (p.x, p.y, p.err)), floor),
    };
    let marks = points
        .into_iter()
        .map(|p| Mark {
            label: p.label,
            x: p.x,
            y: p.y,
            symbol: None,
        })
        .collect();
    (bars, marks)
}

/// A panel against ξ*: `curves` and the Monte Carlo `points` with their error bars on a log
/// axis.
fn xi_panel(
    title: String,
    y: &str,
    mut curves: Vec<Curve>,
    points: Vec<Estimate>,
    h: f64,
) -> Panel {
    let mut bounds = figures::log_bounds(&curves, 4.0);
    for p in points.iter().filter(|p| p.y > 0.0) {
        bounds[0] = bounds[0].min(figures::decade(p.y.log10().floor() as i32));
        bounds[1] = bounds[1].max(figures::decade(p.y.log10().ceil() as i32));
    }
    let (bars, marks) = monte_carlo(points, bounds[0], vec![("h".into(), h)]);
    curves.push(bars);
    Panel {
        equal_scale: false,
        short_title: None,
        note: None,
        title,
        x: linear("ξ*", [THEORY_XI.0, THEORY_XI.1]),
        y: AxisSpec {
            label: y.into(),
            scale: Scale::Log,
            bounds,
        },
        curves,
        marks,
        marks_label: Some(MC_POINTS.into()),
        now: None,
    }
}

/// The label of a Monte Carlo point at ξ*.
fn label(xi: f64, s: &Summary) -> String {
    let drift = if s.drifted() { ", not stationary" } else { "" };
    format!("Monte Carlo ξ* = {}{drift}", real::label(xi))
}

impl Dynamics {
    /// The sweep's points where `value` gives a (value, error).
    fn points(&self, value: impl Fn(&Summary) -> Option<(f64, f64)>) -> Vec<Estimate> {
        self.runs
            .sweep_points()
            .into_iter()
            .filter_map(|(xi, s)| {
                let (y, err) = value(s)?;
                Some(Estimate {
                    label: label(xi, s),
                    x: xi,
                    y,
                    err,
                })
            })
            .collect()
    }

    fn rate_panel(&self, h: f64) -> Panel {
        let points = self.points(|s| Some((s.relaxation_rate?, s.relaxation_rate_err?)));
        let curves = self
            .theory
            .as_ref()
            .map(|t| t[0].clone())
            .unwrap_or_default();
        let title = format!(
            "relaxation rate(ξ*), h = {}{}",
            real::label(h),
            Run::status(self.runs.sweep.as_ref())
        );
        xi_panel(title, "rate", curves, points, h)
    }

    /// The rate against h at ξ* = 1, log–log: the theories and the Monte Carlo at
    /// [`CRITICAL_H`].
    fn critical_panel(&self) -> Panel {
        let run = self.runs.fixed.as_ref().and_then(|r| r.as_ref().ok());
        let points: Vec<Estimate> = run
            .into_iter()
            .flat_map(Run::points_at)
            .filter_map(|((_, h), s)| {
                Some(Estimate {
                    label: format!("Monte Carlo h = {}", real::label(h)),
                    x: h,
                    y: s.relaxation_rate?,
                    err: s.relaxation_rate_err?,
                })
            })
            .collect();
        let mut curves = self.critical.clone();
        let (bars, marks) = monte_carlo(points, figures::decade(-3), vec![("xi".into(), 1.0)]);
        curves.push(bars);
        Panel {
            equal_scale: false,
            short_title: None,
            note: None,
            title: format!(
                "rate(h) at ξ* = 1: √h{}",
                Run::status(self.runs.fixed.as_ref())
            ),
            x: figures::log("h", H_DECADES.0, H_DECADES.1),
            y: figures::log("rate", -3, 0),
            curves,
            marks,
            marks_label: Some(MC_POINTS.into()),
            now: None,
        }
    }

    fn diffusion_panel(&self, h: f64) -> Panel {
        let points = self.points(|s| Some((s.d_star?, s.d_star_err?)));
        let curves = self
            .theory
            .as_ref()
            .map(|t| t[1].clone())
            .unwrap_or_default();
        let title = format!("D*(ξ*), h = {}, MC where C(s) decorrelates", real::label(h));
        xi_panel(title, "D*", curves, points, h)
    }

    /// The status of the run at the current ξ* for its panels' titles.
    fn here_status(&self) -> String {
        match &self.runs.here {
            Some(Err(e)) => format!(": {e}"),
            Some(Ok(r)) if r.capped() > 0 => ": MC capped".into(),
            Some(Ok(r)) if r.running() => {
                let (got, all) = r.progress();
                format!(", MC {got}/{all}")
            }
            _ if self.runs.here_summary().is_some_and(Summary::drifted) => {
                ": not stationary".into()
            }
            _ => String::new(),
        }
    }

    fn msd_panel(&self, xi: f64, h: f64) -> Panel {
        let p = vec![("xi".to_string(), xi), ("h".to_string(), h)];
        let st = Params::new(xi, h).ok().map(maxent::stationary);
        let omega = st.as_ref().map_or(f64::NAN, diffusion::omega_d);
        let summary = self.runs.here_summary();
        let top = summary.and_then(|s| s.lag.last().copied()).unwrap_or(50.0);
        let taus = figures::logspace(-2.0, top.log10(), LAG_SAMPLES);
        let pp: Vec<(&str, f64)> = vec![("xi", xi), ("h", h)];
        let mut curves = vec![
            figures::curve("MSD (4.11)", &pp, Stroke::Solid, &taus, |t| {
                diffusion::msd(omega, t)
            }),
            figures::curve("ballistic s²", &pp, Stroke::Dotted, &taus, |t| t * t),
        ];
        if let Some(d) = diffusion::diffusion(omega) {
            curves.push(figures::curve(
                "diffusive 6D*s",
                &pp,
                Stroke::Dashed,
                &taus,
                |t| 6.0 * d * t,
            ));
        }
        let mut bounds = figures::log_bounds(&curves, 8.0);
        if let Some(s) = summary {
            let lagged = || s.lag.iter().zip(s.msd.iter().zip(&s.msd_err)).skip(1);
            curves.push(Curve {
                role: Role::Auto,
                label: "Monte Carlo".into(),
                params: p.clone(),
                stroke: Stroke::Solid,
                points: lagged().map(|(&t, (&m, _))| [t, m]).collect(),
            });
            bounds[0] = bounds[0].max(figures::decade(-4));
            curves.push(Curve {
                role: Role::Auto,
                label: "Monte Carlo ± σ".into(),
                params: p,
                stroke: Stroke::Solid,
                points: error_bars(lagged().map(|(&t, (&m, &e))| (t, m, e)), bounds[0]),
            });
        }
        let crossover = if omega > 0.0 {
            format!(", 1/ω_D = {}", real::label(1.0 / omega))
        } else {
            String::new()
        };
        Panel {
            equal_scale: false,
            short_title: None,
            note: None,
            title: format!(
                "MSD*(s) at ξ* = {}{crossover}{}",
                real::label(xi),
                self.here_status()
            ),
            x: AxisSpec {
                label: "s".into(),
                scale: Scale::Log,
                bounds: [
                    figures::decade(-2),
                    figures::decade(top.log10().ceil() as i32),
                ],
            },
            y: AxisSpec {
                label: "MSD*".into(),
                scale: Scale::Log,
                bounds,
            },
            curves,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        }
    }

    fn correlation_panel(&self, xi: f64, h: f64) -> Panel {
        let pp: Vec<(&str, f64)> = vec![("xi", xi), ("h", h)];
        let p = vec![("xi".to_string(), xi), ("h".to_string(), h)];
        let st = Params::new(xi, h).ok().map(maxent::stationary);
        let omega = st.as_ref().map_or(f64::NAN, diffusion::omega_d);
        let lambda1 =
            FokkerPlanck::new(xi, h, DEFAULT_CELLS).map_or(f64::NAN, |fp| fp.relaxation_rate());
        let summary = self.runs.here_summary();
        let top = summary.and_then(|s| s.lag.last().copied()).unwrap_or(50.0);
        let taus = figures::linspace(0.0, top, LAG_SAMPLES);
        let mut curves = vec![
            figures::curve("exp(−ω_D s)", &pp, Stroke::Solid, &taus, |t| {
                (-omega * t).exp()
            }),
            figures::curve("exp(−λ1 s)", &pp, Stroke::Dashed, &taus, |t| {
                (-lambda1 * t).exp()
            }),
        ];
        if let Some(s) = summary {
            for (name, lags, values, errors) in [
                ("velocity", &s.lag, &s.vacf, &s.vacf_err),
                ("φ", &s.phi_acf_lag, &s.phi_acf, &s.phi_acf_err),
            ] {
                curves.push(Curve {
                    role: Role::Auto,
                    label: format!("Monte Carlo {name}"),
                    params: p.clone(),
                    stroke: Stroke::Solid,
                    points: lags.iter().zip(values).map(|(&t, &c)| [t, c]).collect(),
                });
                curves.push(Curve {
                    role: Role::Auto,
                    label: format!("Monte Carlo {name} ± σ"),
                    params: p.clone(),
                    stroke: Stroke::Solid,
                    points: error_bars(
                        lags.iter()
                            .zip(values.iter().zip(errors))
                            .map(|(&t, (&c, &e))| (t, c, e)),
                        f64::NEG_INFINITY,
                    ),
                });
            }
        }
        let mut y = nice_bounds(&curves);
        y[0] = y[0].max(-0.5);
        Panel {
            equal_scale: false,
            short_title: None,
            note: None,
            title: format!(
                "autocorrelations at ξ* = {}{}",
                real::label(xi),
                self.here_status()
            ),
            x: linear("s", [0.0, top]),
            y: linear("C", y),
            curves,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        }
    }
}

impl SceneView for Dynamics {
    fn refresh(&mut self, k: &Knobs, _shared: &Shared) {
        if self.runs.refresh(k.xi, k.h).0 {
            self.theory = Some(theory(k.h));
            self.computes += 1;
        }
        if self.critical.is_empty() {
            self.critical = critical_theory();
        }
    }

    fn runs(&mut self) -> Option<&mut Runs> {
        Some(&mut self.runs)
    }

    fn progress(&self) -> Option<(usize, usize)> {
        self.runs.progress()
    }

    fn charts(&self) -> usize {
        5
    }

    fn computes(&self) -> Vec<(&'static str, u64)> {
        vec![
            ("theory", self.computes),
            ("monte-carlo", self.runs.started()),
        ]
    }

    fn data(&self, ctx: &Ctx) -> Vec<Panel> {
        let (xi, h) = (ctx.knobs.xi, ctx.knobs.h);
        vec![
            self.rate_panel(h),
            self.diffusion_panel(h),
            self.msd_panel(xi, h),
            self.correlation_panel(xi, h),
            self.critical_panel(),
        ]
    }
}
