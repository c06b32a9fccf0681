//! Figs. 8–12: the kinetic theory of Sec. V and App. B, with the maximum-entropy fluid
//! (`hcs_model::kinetic`, `deterministic`, `critical`).

use super::{Curve, Figure, Live, Mark, Panel, SAMPLES, curve, linear, linspace, nice_bounds};
use crate::chart::Stroke;
use crate::real;
use hcs_model::{critical, deterministic, kinetic, maxent};

/// The φ range of Figs. 8 and 10.
pub(crate) const PHI_RANGE: [f64; 2] = [0.0, 2.0];
/// The ξ* range of Fig. 9.
pub(crate) const XI_RANGE: [f64; 2] = [0.0, 2.0];
/// The δ range of Fig. 11.
pub(crate) const DELTA_RANGE: [f64; 2] = [-5.0, 5.0];
/// The x range of Fig. 12.
pub const X_RANGE: [f64; 2] = [0.0, 3.0];

/// Fig. 12's values of δ with the caption's strokes: −∞ (···), −1 (–··–), 0 (–·–), 2 (– –),
/// 5 (—).
pub(crate) const DELTAS: [(f64, Stroke); 5] = [
    (f64::NEG_INFINITY, Stroke::Dotted),
    (-1.0, Stroke::DashDotDot),
    (0.0, Stroke::DashDot),
    (2.0, Stroke::Dashed),
    (5.0, Stroke::Solid),
];

fn panel(title: &str, x: super::AxisSpec, y_label: &str, curves: Vec<Curve>) -> Panel {
    let y = linear(y_label, nice_bounds(&curves));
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

fn figure(number: u8, p: Panel) -> Figure {
    super::figure(number, vec![p])
}

fn phis(samples: usize) -> Vec<f64> {
    linspace(PHI_RANGE[0], PHI_RANGE[1], samples)
}

fn fig8(samples: usize) -> Figure {
    let xs = phis(samples);
    let curves = vec![
        curve("γ*", &[], Stroke::Solid, &xs, kinetic::gamma),
        curve("n1*", &[], Stroke::Dashed, &xs, kinetic::n1),
        curve("n2*", &[], Stroke::Dotted, &xs, kinetic::n2),
    ];
    figure(
        8,
        panel(
            "γ*, n1*, n2* versus φ",
            linear("φ", PHI_RANGE),
            "γ*, n*",
            curves,
        ),
    )
}

fn fig9(samples: usize) -> Figure {
    let xs = linspace(XI_RANGE[0], XI_RANGE[1], samples);
    let curves = vec![
        curve("φ_0s", &[], Stroke::Solid, &xs, deterministic::phi_0s),
        curve(
            "ξ*² − 1 (max. entropy)",
            &[("h", 0.0)],
            Stroke::Dashed,
            &xs,
            |xi| super::maxent_figs::st(xi, 0.0).phi,
        ),
    ];
    figure(
        9,
        panel("φ_0s versus ξ*", linear("ξ*", XI_RANGE), "φ_0s", curves),
    )
}

fn fig10(samples: usize) -> Figure {
    let curves = vec![curve("B", &[], Stroke::Solid, &phis(samples), kinetic::b)];
    figure(10, panel("B versus φ", linear("φ", PHI_RANGE), "B", curves))
}

/// The phenomenological scaling function δ + (δ² + 2)^½ (2.9b at h = 1).
fn phenomenological(delta: f64) -> f64 {
    maxent::asymptotes::crossover(1.0 + delta, 1.0)
}

fn fig11(samples: usize) -> Figure {
    let xs = linspace(DELTA_RANGE[0], DELTA_RANGE[1], samples);
    let curves = vec![
        curve("η̄_s", &[], Stroke::Solid, &xs, critical::eta_s),
        curve("Δη_s", &[], Stroke::Dotted, &xs, critical::width),
        curve(
            "δ + (δ² + 2)^½ (max. entropy)",
            &[],
            Stroke::Dashed,
            &xs,
            phenomenological,
        ),
    ];
    figure(
        11,
        panel(
            "η̄_s and Δη_s versus δ",
            linear("δ", DELTA_RANGE),
            "η",
            curves,
        ),
    )
}

fn p_star_curve(delta: f64, stroke: Stroke, label: String, samples: usize) -> Curve {
    let xs = linspace(X_RANGE[0], X_RANGE[1], samples);
    curve(label, &[("delta", delta)], stroke, &xs, |x| {
        critical::p_star(delta, x)
    })
}

fn fig12(samples: usize) -> Figure {
    let curves = DELTAS
        .iter()
        .map(|&(d, s)| p_star_curve(d, s, format!("δ = {}", real::label(d)), samples))
        .collect();
    figure(
        12,
        panel("P*_s versus x", linear("x", X_RANGE), "P*_s", curves),
    )
}

/// Figs. 8–12 as printed, their curves sampled at `samples` points.
///
/// # Panics
/// For `n` outside 8 ..= 12.
pub fn paper(n: u8, samples: usize) -> Figure {
    match n {
        8 => fig8(samples),
        9 => fig9(samples),
        10 => fig10(samples),
        11 => fig11(samples),
        12 => fig12(samples),
        _ => panic!("Fig. {n} is not one of Figs. 8-12"),
    }
}

fn now(x: f64, y: f64) -> Option<Mark> {
    (x.is_finite() && y.is_finite()).then(|| Mark {
        label: "now".into(),
        x,
        y,
        symbol: None,
    })
}

/// Marks the current point: the deterministic stationary state φ_0s(ξ*) on Figs. 8–10, the
/// current δ on Fig. 11, and adds P*_s at the current δ to Fig. 12.
pub(crate) fn overlay(f: &mut Figure, at: &Live) {
    let phi = deterministic::phi_0s(at.xi);
    let delta = at.delta();
    let p = &mut f.panels[0];
    match f.number {
        8 => p.now = now(phi, kinetic::gamma(phi)),
        9 => p.now = now(at.xi, phi),
        10 => p.now = now(phi, kinetic::b(phi)),
        11 => p.now = now(delta, critical::eta_s(delta)),
        12 if !DELTAS.iter().any(|&(d, _)| d == delta) => {
            let label = format!("now δ = {}", real::readout(delta, "∞"));
            p.curves
                .push(p_star_curve(delta, Stroke::Solid, label, SAMPLES));
            p.y.bounds = nice_bounds(&p.curves);
        }
        _ => {}
    }
}
