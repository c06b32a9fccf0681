//! Chart: the Lyapunov free-energy decay ΔΦ(s) = Φ(φ(s)) − Φ(φ_s) ≥ 0 (2.24b) from φ(0) = φ0,
//! log y against linear s, with the linear-relaxation slope ∝ e^{−2s/τ*} (2.26) dotted for
//! comparison, from the same ΔΦ(0). ΔΦ comes from `hcs_model::relaxation`, exact down to the
//! underflow limit (no subtraction, so no noise floor), and the y axis shows 20 decades below
//! ΔΦ(0): s_max = 20 ln 10 · τ*/2 rounded up (10³ at the critical point h = 0, ξ* = 1, where
//! τ* = ∞ and the decay is a power law).

use super::{Ctx, num};
use crate::chart::text::{Axis, Plot, Series};
use crate::chart::{Scale, Stroke, nice_ceil};
use crate::dashboard::model::{Deps, Point};
use hcs_model::relaxation;

/// The decay depends on all three knobs.
pub const DEPS: Deps = Deps {
    xi: true,
    h: true,
    phi0: true,
};

/// Decades of ΔΦ the y axis shows below its top.
const DECADES: f64 = 20.0;
/// Samples of s.
const SAMPLES: usize = 241;

/// The curves in plotted coordinates (s, log10 ΔΦ).
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub decay: Vec<(f64, f64)>,
    pub linear: Vec<(f64, f64)>,
    /// The marker: the start (0, ΔΦ(0)).
    pub start: Option<(f64, f64)>,
    pub x: [f64; 2],
    pub y: [f64; 2],
}

/// The s range: enough for the linear decay e^{−2s/τ*} to fall [`DECADES`] decades, rounded
/// up to a nice number; 10³ when τ* is infinite (the critical point).
fn s_max(tau: f64) -> f64 {
    let target = if tau.is_finite() {
        (DECADES * std::f64::consts::LN_10 * tau / 2.0).clamp(1e-3, 1e8)
    } else {
        1e3
    };
    nice_ceil(target)
}

/// Computes the decay at the current point from φ0.
pub fn compute(p: &Point, phi0: f64) -> Data {
    let tau = p.st.tau();
    let x = [0.0, s_max(tau)];
    let s: Vec<f64> = (0..SAMPLES)
        .map(|i| x[1] * i as f64 / (SAMPLES - 1) as f64)
        .collect();
    let dphi = relaxation::trajectory(&p.st, phi0, &s)
        .into_iter()
        .map(|q| q.delta_free_energy);
    let log = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
    let decay: Vec<(f64, f64)> = s.iter().zip(dphi).map(|(&s, d)| (s, log(d))).collect();
    let top = decay.first().map_or(0.0, |d| d.1);
    let y = if top.is_finite() {
        let t = (top - 1e-9).ceil();
        [t - DECADES, t]
    } else {
        [-DECADES, 0.0]
    };
    // The linear relaxation from the same start: ΔΦ(0) e^{−2s/τ*}; late in the decay the two
    // are parallel, the offset is what the nonlinear early stage did.
    let linear = match decay.first() {
        Some(&(_, l0)) if l0.is_finite() && tau.is_finite() => {
            let slope = -2.0 / tau / std::f64::consts::LN_10;
            s.iter().map(|&s| (s, l0 + slope * s)).collect()
        }
        _ => Vec::new(),
    };
    Data {
        start: top.is_finite().then_some((0.0, top)),
        decay,
        linear,
        x,
        y,
    }
}

/// The chart for the current state.
pub fn plot<'a>(d: &'a Data, ctx: &Ctx) -> Plot<'a> {
    let g = &ctx.glyphs;
    let th = ctx.theme;
    let mut series = vec![Series {
        name: format!("{}(s) (2.24b)", g.dphi),
        points: &d.decay,
        stroke: Stroke::Solid,
        color: th.color("curve"),
    }];
    if !d.linear.is_empty() {
        series.push(Series {
            name: format!("e^(-2s/{})", g.tau),
            points: &d.linear,
            stroke: Stroke::Dotted,
            color: th.color("asymptote"),
        });
    }
    Plot {
        title: format!(
            "Free-energy decay from {} = {}",
            g.phi0,
            num(ctx.knobs.phi0, g)
        ),
        short_title: format!("{}(s)", g.dphi),
        x: Axis {
            title: "s".into(),
            bounds: d.x,
            scale: Scale::Linear,
        },
        y: Axis {
            title: g.dphi.into(),
            bounds: d.y,
            scale: Scale::Log,
        },
        series,
        marker: d.start,
        note: d
            .start
            .is_none()
            .then(|| format!("{} = {}: nothing to relax", g.phi0, g.phi_s)),
    }
}
