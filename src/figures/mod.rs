//! The paper's twelve figures as plain data, computed from `hcs-model` with the parameters of
//! their captions: title, caption, axes, every curve with its label, parameters, stroke and
//! points, and the marked points (Fig. 2's intercepts).
//!
//! - [`maxent_figs`]: Figs. 1–7, the maximum-entropy theory (Sec. II);
//! - [`kinetic_figs`]: Figs. 8–12, the kinetic theory (Sec. V, App. B);
//! - [`draw`]: a [`Figure`] as text, through [`crate::chart::text`];
//! - [`table`]: the plotted series as CSV or JSON.
//!
//! [`paper`] gives the figure as printed; [`live`] adds what the dashboard's parameters select
//! (a curve at the current ξ* or h, the current point marked), for the figure scenes.
//!
//! Points are in data coordinates (not log10); a point with a non-finite coordinate breaks the
//! curve (e.g. α_h at the critical point, where it jumps). Curves have [`SAMPLES`] points, so
//! the piecewise-linear curve is within a fraction of a braille dot of the exact one on a
//! 400-column terminal (2 dots per column, smooth curves), and within half a pixel of it in
//! an SVG at the default size (tests/svg.rs measures it against the exact values midway
//! between the points, from [`sampled`]).

pub mod draw;
pub mod kinetic_figs;
pub mod maxent_figs;
pub mod table;
pub(crate) mod texts;

pub use crate::chart::{
    AxisSpec, Curve, Mark, Panel, Scale, Stroke, decade, scale_label, stroke_label,
};
use hcs_model::maxent;
use serde::Serialize;

/// The number of figures in the paper.
pub const COUNT: u8 = 12;

/// The legend of a Fokker–Planck result at finite h: (3.4) is the Kramers–Moyal expansion of
/// the Boltzmann–Lorentz collision operator truncated after the first order in h (its error
/// is O(h²) in the equation), which the paper uses as h → 0; the h up to which its stationary
/// mean is measured to hold is [`hcs_model::fokker_planck::H_VALID`].
pub const FOKKER_PLANCK: &str = "Fokker–Planck, O(h)";

/// The note under a Fokker–Planck chart at h above [`hcs_model::fokker_planck::H_VALID`],
/// where its O(h) truncation error exceeds [`hcs_model::fokker_planck::MEAN_ACCURACY`].
pub(crate) fn fokker_planck_note(h: f64) -> Option<String> {
    use hcs_model::fokker_planck::{H_VALID, MEAN_ACCURACY};
    (h > H_VALID).then(|| {
        format!(
            "h > {H_VALID}: Fokker–Planck off by > {} %",
            MEAN_ACCURACY * 100.0
        )
    })
}

/// The legend of the maximum-entropy theory of Sec. II (2.8): the cooling rates are averaged
/// over a maximum-entropy ensemble, a "plausible but uncontrolled estimate" (Sec. III) that
/// the kinetic theory confirms only qualitatively.
pub const MAX_ENTROPY: &str = "max-entropy estimate";

/// Points per curve (an odd number, so that the middle of a symmetric range is a sample).
pub const SAMPLES: usize = 401;

/// A figure: one or more panels sharing a caption.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// 1 … 12.
    pub(crate) number: u8,
    pub(crate) title: String,
    /// The paper's caption, in plain text.
    pub caption: String,
    /// What the figure shows, in two or three sentences (the tour).
    pub(crate) explanation: String,
    pub panels: Vec<Panel>,
}

/// The dashboard's parameters that a figure scene follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Live {
    pub xi: f64,
    pub h: f64,
    pub phi0: f64,
}

impl Live {
    /// The scaled control parameter of the critical domain δ = (ξ* − 1)/h^½
    /// ([`maxent::delta`]), taken as 0 at the critical point itself: its value all along the
    /// critical isotherm ξ* = 1.
    pub(crate) fn delta(&self) -> f64 {
        let d = maxent::delta(self.xi, self.h);
        if d.is_nan() { 0.0 } else { d }
    }
}

/// Fig. `n` as printed in the paper, or `None` outside 1 ..= 12.
pub fn paper(n: u8) -> Option<Figure> {
    sampled(n, SAMPLES)
}

/// Fig. `n` as printed with its curves sampled at `samples` points instead of [`SAMPLES`]:
/// at 2·SAMPLES − 1 the odd points are the exact values midway between the drawn ones (in
/// the plotted coordinate), which measures how far the drawn polyline is from the curve.
pub fn sampled(n: u8, samples: usize) -> Option<Figure> {
    match n {
        1..=7 => Some(maxent_figs::paper(n, samples)),
        8..=12 => Some(kinetic_figs::paper(n, samples)),
        _ => None,
    }
}

/// Fig. `n` with what the parameters `at` select added (see the module docs), or `None`
/// outside 1 ..= 12.
pub fn live(n: u8, at: &Live) -> Option<Figure> {
    paper(n).map(|f| overlay(&f, at))
}

/// Adds `at`'s additions to a copy of the printed figure `f` (what [`live`] does, for a
/// cached printed figure).
pub(crate) fn overlay(f: &Figure, at: &Live) -> Figure {
    let mut f = f.clone();
    if f.number <= 7 {
        maxent_figs::overlay(&mut f, at);
    } else {
        kinetic_figs::overlay(&mut f, at);
    }
    f
}

/// Fig. `number` with its words from [`texts::TEXTS`] and these panels.
pub fn figure(number: u8, panels: Vec<Panel>) -> Figure {
    let t = text(number);
    Figure {
        number,
        title: t.title.into(),
        caption: t.caption.into(),
        explanation: t.explanation.into(),
        panels,
    }
}

/// The words of Fig. `n` (clamped to 1 ..= 12).
pub fn text(n: u8) -> &'static texts::Text {
    &texts::TEXTS[usize::from(n.clamp(1, COUNT)) - 1]
}

/// `n` values from `lo` to `hi`, equally spaced, both ends exact.
pub(crate) fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let last = (n - 1) as f64;
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / last
            }
        })
        .collect()
}

/// `n` values from 10^`lo` to 10^`hi`, equally spaced in log10; whole decades are the nearest
/// doubles to 10^k (parsed, not `powf`), so `1e-3` is a sample exactly.
pub(crate) fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    linspace(lo, hi, n)
        .into_iter()
        .map(|d| {
            if d.fract() == 0.0 {
                decade(d as i32)
            } else {
                10f64.powf(d)
            }
        })
        .collect()
}

/// A curve of `f` over the samples `xs`, each value as `f` gives it. A value that is not
/// finite is a break in the drawn curve; the data keep what it is ([`crate::real`]): ±∞, a
/// limit (ξ0* = −∞ at φ = 0 for h > 0, the Dirac mass of P*_s at x = 1 for δ = +∞), is written
/// `"-inf"`/`"inf"` in JSON and `-inf`/`inf` in CSV; NaN, a value that is undefined (α_h at the
/// critical point), `null` and an empty field.
pub(crate) fn curve(
    label: impl Into<String>,
    params: &[(&str, f64)],
    stroke: Stroke,
    xs: &[f64],
    f: impl Fn(f64) -> f64,
) -> Curve {
    Curve {
        role: crate::chart::Role::Auto,
        label: label.into(),
        params: params.iter().map(|(k, v)| ((*k).to_string(), *v)).collect(),
        stroke,
        points: xs.iter().map(|&x| [x, f(x)]).collect(),
    }
}

/// A linear axis.
pub(crate) fn linear(label: &str, bounds: [f64; 2]) -> AxisSpec {
    AxisSpec {
        label: label.into(),
        scale: Scale::Linear,
        bounds,
    }
}

/// A log axis from 10^`lo` to 10^`hi` (whole decades).
pub(crate) fn log(label: &str, lo: i32, hi: i32) -> AxisSpec {
    AxisSpec {
        label: label.into(),
        scale: Scale::Log,
        bounds: [decade(lo), decade(hi)],
    }
}

/// Linear bounds that hold every finite y of `curves`: from 0 (or the negative of a nice
/// number) to a nice number, via the chart's tick rules.
pub(crate) fn nice_bounds<'a>(curves: impl IntoIterator<Item = &'a Curve>) -> [f64; 2] {
    use crate::chart::nice_ceil;
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for p in curves.into_iter().flat_map(|c| &c.points) {
        if p[1].is_finite() {
            lo = lo.min(p[1]);
            hi = hi.max(p[1]);
        }
    }
    let up = if hi > 0.0 { nice_ceil(hi) } else { 0.0 };
    let down = if lo < 0.0 { -nice_ceil(-lo) } else { 0.0 };
    if up == down { [0.0, 1.0] } else { [down, up] }
}

/// Whole-decade log bounds that hold the finite positive y of `curves` (at most `decades`
/// decades, counted down from the top), via the chart's decade rule.
pub(crate) fn log_bounds<'a>(
    curves: impl IntoIterator<Item = &'a Curve>,
    decades: f64,
) -> [f64; 2] {
    use crate::chart::decade_bounds;
    let logs = curves
        .into_iter()
        .flat_map(|c| &c.points)
        .filter(|p| p[1] > 0.0)
        .map(|p| p[1].log10());
    decade_bounds(logs, decades).map(|e| decade(e as i32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_hit_their_ends_and_decades() {
        let l = linspace(-5.0, 5.0, SAMPLES);
        assert_eq!((l[0], l[200], l[400]), (-5.0, 0.0, 5.0));
        let g = logspace(-5.0, -1.0, SAMPLES);
        assert_eq!((g[0], g[200], g[400]), (1e-5, 1e-3, 1e-1));
    }

    #[test]
    fn delta_at_h_zero_is_its_limit() {
        let at = |xi, h| Live { xi, h, phi0: 1.0 }.delta();
        assert_eq!(at(0.9, 0.0), f64::NEG_INFINITY);
        assert_eq!(at(1.1, 0.0), f64::INFINITY);
        assert_eq!(at(1.0, 0.0), 0.0);
        assert!((at(1.1, 1e-2) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn only_twelve_figures() {
        assert!(paper(0).is_none());
        assert!(paper(13).is_none());
    }
}
