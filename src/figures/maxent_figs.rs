//! Figs. 1–7: the maximum-entropy theory of Sec. II (`hcs_model::maxent`).
//!
//! Where a caption gives no line styles (Figs. 1, 6, 7) the three values of ξ* are drawn
//! dotted (0.9), dashed (1) and solid (1.1), in the order Figs. 4 and 5 use for h.

use super::{
    AxisSpec, Curve, Figure, Live, Mark, Panel, SAMPLES, curve, linear, linspace, log, log_bounds,
    logspace, nice_bounds,
};
use crate::chart::Stroke;
use crate::real;
use hcs_model::maxent::{self, Stationary};
use hcs_model::params::{Collision, Params};

/// The paper's three values of the control parameter, with their strokes.
pub(crate) const XIS: [(f64, Stroke); 3] = [
    (0.9, Stroke::Dotted),
    (1.0, Stroke::Dashed),
    (1.1, Stroke::Solid),
];

/// The paper's three fields of Figs. 2, 4 and 5, with the captions' strokes.
pub(crate) const HS: [(f64, Stroke); 3] = [
    (1e-2, Stroke::Dotted),
    (1e-3, Stroke::Dashed),
    (0.0, Stroke::Solid),
];

/// Fig. 3's fluid restitution coefficients, with α = 1 (equipartition) dotted as in the text.
pub(crate) const ALPHAS: [(f64, Stroke); 3] = [
    (1.0, Stroke::Dotted),
    (0.99, Stroke::Dashed),
    (0.95, Stroke::Solid),
];

/// log10 of the h range of Figs. 1, 3 and 7.
pub(crate) const H_DECADES: (i32, i32) = (-5, -1);
/// The ξ* range of Figs. 4 and 5.
pub(crate) const XI_RANGE: [f64; 2] = [0.5, 1.5];
/// The φ range of Fig. 2.
pub(crate) const FIG2_PHI: [f64; 2] = [0.0, 0.5];
/// The ξ0* range of Fig. 2 (ξ0* → −∞ as φ → 0 at h > 0).
pub(crate) const FIG2_Y: [f64; 2] = [0.8, 1.3];
/// The φ range of Fig. 6.
pub const FIG6_PHI: [f64; 2] = [0.0, 0.3];

/// The stationary state at (ξ*, h), which the figures' parameters keep inside the domain.
///
/// # Panics
/// Outside the model's domain (ξ* ∉ [0, 10⁶] or h ∉ [0, 1)), which no figure asks for.
pub(crate) fn st(xi: f64, h: f64) -> Stationary {
    let p = Params::new(xi, h).unwrap_or_else(|e| panic!("figure parameters: {e}"));
    maxent::stationary(p)
}

fn h_grid(samples: usize) -> Vec<f64> {
    logspace(f64::from(H_DECADES.0), f64::from(H_DECADES.1), samples)
}

fn h_axis() -> AxisSpec {
    log("h", H_DECADES.0, H_DECADES.1)
}

fn panel(title: &str, x: AxisSpec, y: AxisSpec, curves: Vec<Curve>) -> Panel {
    Panel {
        equal_scale: false,
        short_title: None,
        note: None,
        title: title.into(),
        x,
        y,
        curves,
        marks: Vec::new(),
        marks_label: None,
        now: None,
    }
}

/// A panel of `f(st(ξ*, h))` versus h (log–log) for the three ξ* of the paper.
fn versus_h(title: &str, y_label: &str, f: fn(&Stationary) -> f64, samples: usize) -> Panel {
    let hs = h_grid(samples);
    let curves: Vec<Curve> = XIS
        .iter()
        .map(|&(xi, stroke)| {
            curve(
                format!("ξ* = {}", real::label(xi)),
                &[("xi", xi)],
                stroke,
                &hs,
                |h| f(&st(xi, h)),
            )
        })
        .collect();
    let y = log(y_label, 0, 0);
    let bounds = log_bounds(&curves, 12.0);
    panel(title, h_axis(), AxisSpec { bounds, ..y }, curves)
}

/// A panel of `f(st(ξ*, h))` versus ξ* (linear) for the three h of Figs. 4 and 5.
fn versus_xi(title: &str, y_label: &str, f: fn(&Stationary) -> f64, samples: usize) -> Panel {
    let xs = linspace(XI_RANGE[0], XI_RANGE[1], samples);
    let curves: Vec<Curve> = HS
        .iter()
        .map(|&(h, stroke)| {
            curve(
                format!("h = {}", real::label(h)),
                &[("h", h)],
                stroke,
                &xs,
                |xi| f(&st(xi, h)),
            )
        })
        .collect();
    let bounds = nice_bounds(&curves);
    panel(
        title,
        linear("ξ*", XI_RANGE),
        linear(y_label, bounds),
        curves,
    )
}

fn phi_s(s: &Stationary) -> f64 {
    s.phi
}
fn entropy(s: &Stationary) -> f64 {
    s.entropy()
}
/// 1/χ: 0 at the critical point, where χ = ∞.
fn inv_chi(s: &Stationary) -> f64 {
    1.0 / s.susceptibility()
}
/// α_h, NaN (a break in the curve) at the critical point, where it jumps from 0 to 2.
fn alpha_h(s: &Stationary) -> f64 {
    s.expansion_coefficient().unwrap_or(f64::NAN)
}
fn heat_capacity(s: &Stationary) -> f64 {
    s.heat_capacity()
}
fn inv_tau(s: &Stationary) -> f64 {
    s.inv_tau()
}

fn fig1(samples: usize) -> Figure {
    super::figure(1, vec![versus_h("φ̄_s versus h", "φ̄_s", phi_s, samples)])
}

/// The intercepts of ξ0*(φ) at field h with the line ξ*: (φ_s, ξ*) where ξ0*(φ_s) = ξ*
/// (2.8ab), i.e. where φ_s is a root of ξ0* − ξ* (not the h = 0, ξ* < 1 edge φ_s = 0).
fn intercept(xi: f64, h: f64) -> Option<Mark> {
    let phi = st(xi, h).phi;
    let on_curve = (maxent::xi0(h, phi) - xi).abs() <= 1e-9;
    let shown = (FIG2_PHI[0]..=FIG2_PHI[1]).contains(&phi);
    (on_curve && shown).then(|| Mark {
        label: format!("φ̄_s(ξ* = {}, h = {})", real::label(xi), real::label(h)),
        x: phi,
        y: xi,
        symbol: None,
    })
}

fn xi0_curve(h: f64, stroke: Stroke, phis: &[f64], label: String) -> Curve {
    curve(label, &[("h", h)], stroke, phis, |phi| maxent::xi0(h, phi))
}

fn xi_line(xi: f64, label: String) -> Curve {
    curve(label, &[("xi", xi)], Stroke::Solid, &FIG2_PHI, |_| xi)
}

fn fig2(samples: usize) -> Figure {
    let phis = phi_grid_fig2(samples);
    let mut curves: Vec<Curve> = HS
        .iter()
        .map(|&(h, stroke)| xi0_curve(h, stroke, &phis, format!("ξ0*, h = {}", real::label(h))))
        .collect();
    curves.extend(
        XIS.iter()
            .map(|&(xi, _)| xi_line(xi, format!("ξ* = {}", real::label(xi)))),
    );
    let marks = HS
        .iter()
        .flat_map(|&(h, _)| XIS.iter().filter_map(move |&(xi, _)| intercept(xi, h)))
        .collect();
    let mut p = panel(
        "ξ0*(φ̄) and the lines ξ*",
        linear("φ̄", FIG2_PHI),
        linear("ξ0*", FIG2_Y),
        curves,
    );
    p.marks = marks;
    super::figure(2, vec![p])
}

/// Fig. 3's (φ_s, ε0/ε) at restitution α and field h (α0 = 1, σ = σ0, g = g0 = 1).
fn fig3_point(alpha: f64, h: f64) -> (f64, f64) {
    let c = Collision::default();
    let xi = c
        .xi_from_alpha(alpha, h)
        .unwrap_or_else(|| panic!("Fig. 3 has h > 0"));
    let m = c.mass_ratio_from_h(h).unwrap_or(f64::NAN);
    let s = st(xi, h);
    (s.phi, s.energy_ratio(m, c.alpha0))
}

fn fig3(samples: usize) -> Figure {
    let hs = h_grid(samples);
    let params = |a: f64| {
        [
            ("alpha", a),
            ("alpha0", 1.0),
            ("sigma_ratio", 1.0),
            ("g", 1.0),
            ("g0", 1.0),
        ]
    };
    let series = |pick: fn((f64, f64)) -> f64| -> Vec<Curve> {
        ALPHAS
            .iter()
            .map(|&(a, stroke)| {
                curve(
                    format!("α = {}", real::label(a)),
                    &params(a),
                    stroke,
                    &hs,
                    |h| pick(fig3_point(a, h)),
                )
            })
            .collect()
    };
    let phi = series(|p| p.0);
    let energy = series(|p| p.1);
    let (yp, mut ye) = (log_bounds(&phi, 12.0), log_bounds(&energy, 12.0));
    // A decade below equipartition, so that α = 1's line ε0/ε = 1 is inside the frame, not on it.
    ye[0] = ye[0].min(0.1);
    super::figure(
        3,
        vec![
            panel(
                "φ̄_s versus h",
                h_axis(),
                AxisSpec {
                    bounds: yp,
                    ..log("φ̄_s", 0, 0)
                },
                phi,
            ),
            panel(
                "ε0/ε versus h",
                h_axis(),
                AxisSpec {
                    bounds: ye,
                    ..log("ε0/ε", 0, 0)
                },
                energy,
            ),
        ],
    )
}

fn fig4(samples: usize) -> Figure {
    super::figure(4, vec![versus_xi("Σ versus ξ*", "Σ", entropy, samples)])
}

fn fig5(samples: usize) -> Figure {
    super::figure(
        5,
        vec![
            versus_xi("1/χ versus ξ*", "1/χ", inv_chi, samples),
            versus_xi("α_h versus ξ*", "α_h", alpha_h, samples),
            versus_xi("C_h versus ξ*", "C_h", heat_capacity, samples),
        ],
    )
}

fn phi_grid(samples: usize) -> Vec<f64> {
    linspace(FIG6_PHI[0], FIG6_PHI[1], samples)
}

fn free_energy_curve(xi: f64, h: f64, stroke: Stroke, label: String, samples: usize) -> Curve {
    curve(
        label,
        &[("xi", xi), ("h", h)],
        stroke,
        &phi_grid(samples),
        |phi| maxent::free_energy(xi, h, phi),
    )
}

fn fig6(samples: usize) -> Figure {
    let curves: Vec<Curve> = XIS
        .iter()
        .map(|&(xi, stroke)| {
            free_energy_curve(
                xi,
                0.0,
                stroke,
                format!("ξ* = {}", real::label(xi)),
                samples,
            )
        })
        .collect();
    let y = nice_bounds(&curves);
    super::figure(
        6,
        vec![panel(
            "Φ versus φ̄",
            linear("φ̄", FIG6_PHI),
            linear("Φ", y),
            curves,
        )],
    )
}

fn fig7(samples: usize) -> Figure {
    super::figure(7, vec![versus_h("1/τ* versus h", "1/τ*", inv_tau, samples)])
}

/// Figs. 1–7 as printed, their curves sampled at `samples` points.
///
/// # Panics
/// For `n` outside 1 ..= 7.
pub fn paper(n: u8, samples: usize) -> Figure {
    match n {
        1 => fig1(samples),
        2 => fig2(samples),
        3 => fig3(samples),
        4 => fig4(samples),
        5 => fig5(samples),
        6 => fig6(samples),
        7 => fig7(samples),
        _ => panic!("Fig. {n} is not one of Figs. 1-7"),
    }
}

/// The current point (x, y) as a mark, when both are finite.
fn now(label: &str, x: f64, y: f64) -> Option<Mark> {
    (x.is_finite() && y.is_finite()).then(|| Mark {
        label: label.into(),
        x,
        y,
        symbol: None,
    })
}

/// Whether `v` is one of the paper's values already drawn.
fn drawn(v: f64, list: &[(f64, Stroke)]) -> bool {
    list.iter().any(|&(w, _)| w == v)
}

/// Adds the curve at the current ξ* (Figs. 1, 7), h (Figs. 2, 4, 5) or both (Fig. 6) when it
/// is not one of the paper's, and marks the current point.
pub(crate) fn overlay(f: &mut Figure, at: &Live) {
    let s = st(at.xi, at.h);
    let now_xi = format!("now ξ* = {}", real::label(at.xi));
    let now_h = format!("now h = {}", real::label(at.h));
    match f.number {
        1 | 7 => {
            let p = &mut f.panels[0];
            let g: fn(&Stationary) -> f64 = if f.number == 1 { phi_s } else { inv_tau };
            if !drawn(at.xi, &XIS) {
                let hs = h_grid(SAMPLES);
                p.curves
                    .push(curve(now_xi, &[("xi", at.xi)], Stroke::Solid, &hs, |h| {
                        g(&st(at.xi, h))
                    }));
                p.y.bounds = log_bounds(&p.curves, 12.0);
            }
            p.now = now("now", at.h, g(&s)).filter(|_| at.h > 0.0);
        }
        2 => {
            let p = &mut f.panels[0];
            if !drawn(at.h, &HS) {
                p.curves.push(xi0_curve(
                    at.h,
                    Stroke::Solid,
                    &phi_grid_fig2(SAMPLES),
                    now_h,
                ));
            }
            if !drawn(at.xi, &XIS) {
                p.curves.push(xi_line(at.xi, now_xi));
            }
            p.now = intercept(at.xi, at.h).map(|m| Mark {
                label: "now".into(),
                ..m
            });
        }
        3 => {
            f.panels[0].now = now("now", at.h, s.phi).filter(|_| at.h > 0.0);
        }
        4 | 5 => {
            let picks: &[fn(&Stationary) -> f64] = if f.number == 4 {
                &[entropy]
            } else {
                &[inv_chi, alpha_h, heat_capacity]
            };
            let xs = linspace(XI_RANGE[0], XI_RANGE[1], SAMPLES);
            for (p, &g) in f.panels.iter_mut().zip(picks) {
                if !drawn(at.h, &HS) {
                    p.curves.push(curve(
                        now_h.clone(),
                        &[("h", at.h)],
                        Stroke::Solid,
                        &xs,
                        |xi| g(&st(xi, at.h)),
                    ));
                    p.y.bounds = nice_bounds(&p.curves);
                }
                p.now = now("now", at.xi, g(&s));
            }
        }
        6 => {
            let p = &mut f.panels[0];
            if !(at.h == 0.0 && drawn(at.xi, &XIS)) {
                let label = format!("now ξ* = {}, h = {}", real::label(at.xi), real::label(at.h));
                p.curves.push(free_energy_curve(
                    at.xi,
                    at.h,
                    Stroke::Solid,
                    label,
                    SAMPLES,
                ));
                p.y.bounds = nice_bounds(&p.curves);
            }
            p.now = now("now", s.phi, s.free_energy());
        }
        _ => {}
    }
}

fn phi_grid_fig2(samples: usize) -> Vec<f64> {
    linspace(FIG2_PHI[0], FIG2_PHI[1], samples)
}
