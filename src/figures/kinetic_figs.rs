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
        curve("φ̄_0s", &[], Stroke::Solid, &xs, deterministic::phi_0s),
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
        panel("φ̄_0s versus ξ*", linear("ξ*", XI_RANGE), "φ̄_0s", curves),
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

/// P*_s(x) at δ over [`X_RANGE`]: `samples` evenly spaced x, and, where the peak at x = 1 is
/// less than four spacings wide (its relative width Δη_s/η̄_s falls as 1/δ: from δ ≈ 15 at
/// 401 samples, never for Fig. 12's own δ), as many again within eight widths of it, so that
/// no peak is stepped over.
fn p_star_curve(delta: f64, stroke: Stroke, label: String, samples: usize) -> Curve {
    let mut xs = linspace(X_RANGE[0], X_RANGE[1], samples);
    let spacing = (X_RANGE[1] - X_RANGE[0]) / (samples - 1) as f64;
    let w = critical::width(delta) / critical::eta_s(delta);
    if w > 0.0 && w < 4.0 * spacing {
        let near = linspace(1.0 - 8.0 * w, 1.0 + 8.0 * w, samples);
        xs.extend(
            near.into_iter()
                .filter(|x| (X_RANGE[0]..=X_RANGE[1]).contains(x)),
        );
        xs.sort_by(f64::total_cmp);
        xs.dedup();
    }
    curve(label, &[("delta", delta)], stroke, &xs, |x| {
        critical::p_star(delta, x)
    })
}

/// How much higher than Fig. 12's own curves the curve at the current δ may peak for the y
/// axis to grow to it; above that the axis stays the figure's and a note gives the peak.
const NOW_PEAK_MOST: f64 = 4.0;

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
            let shown = real::readout(delta, "∞");
            let now = p_star_curve(delta, Stroke::Solid, format!("now δ = {shown}"), SAMPLES);
            let top = |c: &Curve| c.points.iter().map(|p| p[1]).fold(0.0, f64::max);
            let paper = p.curves.iter().map(top).fold(0.0, f64::max);
            let peak = critical::p_star(delta, 1.0).max(top(&now));
            p.curves.push(now);
            if peak <= NOW_PEAK_MOST * paper {
                p.y.bounds = nice_bounds(&p.curves);
            } else if peak.is_finite() {
                p.note = Some(format!(
                    "now δ = {shown}: its peak, P*_s = {} at x ≈ 1, is above the axis",
                    real::readout(peak, "∞")
                ));
            } else {
                p.note = Some(format!("now δ = {shown}: a Dirac mass at x = 1"));
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fig. 12 with the curve at the current δ: the peak at x = 1 is sampled however narrow it
    /// is; the y axis grows to it up to [`NOW_PEAK_MOST`] times the figure's own curves, and
    /// past that stays the figure's with a note giving the peak; δ = +∞ is named a Dirac mass.
    #[test]
    fn the_current_delta_keeps_its_peak_and_the_figure_its_axis() {
        let at = |xi: f64, h: f64| {
            let mut f = paper(12, SAMPLES);
            overlay(&mut f, &Live { xi, h, phi0: 1.0 });
            f.panels.remove(0)
        };
        let figure_top = paper(12, SAMPLES).panels[0].y.bounds[1];
        for (xi, h) in [(1.01, 1e-4), (1.2, 3e-8), (2.0, 1e-12f64)] {
            let delta = (xi - 1.0) / h.sqrt();
            let p = at(xi, h);
            let now = p.curves.last().unwrap();
            let sampled = now.points.iter().map(|q| q[1]).fold(0.0, f64::max);
            let peak = critical::p_star(delta, 1.0);
            assert!(sampled > 0.9 * peak, "δ = {delta}: {sampled} of {peak}");
            let paper_top = p.curves[..DELTAS.len()]
                .iter()
                .flat_map(|c| c.points.iter().map(|q| q[1]))
                .fold(0.0, f64::max);
            if peak <= NOW_PEAK_MOST * paper_top {
                assert!(p.y.bounds[1] >= peak && p.note.is_none(), "δ = {delta}");
            } else {
                assert_eq!(p.y.bounds[1], figure_top, "δ = {delta}");
                let note = p.note.unwrap_or_default();
                assert!(note.contains("above the axis"), "δ = {delta}: {note}");
            }
        }
        let dirac = at(1.2, 0.0);
        assert!(dirac.note.unwrap_or_default().contains("Dirac"));
    }
}
