//! Chart: the order parameter φ_s versus h (log–log) at the current ξ* (Fig. 1), with the
//! small-h asymptote of (2.9) that holds at this ξ* dashed: normal h/(1−ξ*) for ξ* < 1, critical
//! (2h)^½ at ξ* = 1, ordered ξ*²−1+2ξ*⁴h/(ξ*²−1) for ξ* > 1; and, off ξ* = 1 but near it, the
//! critical domain's ξ*−1 + ((ξ*−1)² + 2h)^½ (2.9b). The marker is the current (h, φ_s).

use super::{Ctx, num};
use crate::chart::text::{Axis, Plot, Series};
use crate::chart::{Scale, Stroke, decade_bounds};
use crate::dashboard::model::{Deps, SWEEP_DECADES};
use hcs_model::maxent::{CRITICAL_DOMAIN_H_MAX, Phase, Stationary, asymptotes, in_critical_domain};

/// The curve depends on ξ* alone (the marker is read from the shared point).
pub const DEPS: Deps = Deps {
    xi: true,
    h: false,
    phi0: false,
};

/// log10(1/2): the largest h whose φ_s sets the y bounds.
const HALF_LOG10: f64 = -std::f64::consts::LOG10_2;

/// The curves in plotted coordinates (log10 h, log10 φ).
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub phi: Vec<(f64, f64)>,
    /// (name, curve) for the asymptotes that hold at this ξ*.
    pub asymptotes: Vec<(&'static str, Vec<(f64, f64)>)>,
    pub y: [f64; 2],
}

/// Computes the curves from the shared h-sweep at ξ* = `xi`.
pub fn compute(xi: f64, sweep: &[Stationary]) -> Data {
    let log = |h: f64, v: f64| (h.log10(), if v > 0.0 { v.log10() } else { f64::NAN });
    let phi: Vec<(f64, f64)> = sweep.iter().map(|s| log(s.h, s.phi)).collect();
    let mut asy: Vec<(&'static str, Vec<(f64, f64)>)> = Vec::new();
    let curve = |f: &dyn Fn(f64) -> f64| sweep.iter().map(|s| log(s.h, f(s.h))).collect();
    match Phase::of(xi) {
        Phase::Normal => asy.push(("normal (2.9)", curve(&|h| asymptotes::normal(xi, h)))),
        Phase::Critical => asy.push(("critical (2.9)", curve(&|h| asymptotes::critical(h)))),
        Phase::Ordered => asy.push(("ordered (2.9)", curve(&|h| asymptotes::ordered(xi, h)))),
    }
    // Off ξ* = 1, the critical domain's form where the chart has one: some h ≤ 10⁻² with
    // |δ| ≤ 1; |δ| falls as h grows, so the largest such h tells.
    if xi != 1.0 && in_critical_domain(xi, CRITICAL_DOMAIN_H_MAX) {
        asy.push((
            "critical domain (2.9b)",
            curve(&|h| asymptotes::crossover(xi, h)),
        ));
    }
    // φ_s diverges as h → 1; bound the axis by h ≤ 1/2 so that the small-h behaviour the chart
    // is about keeps its room (the marker widens the bounds when it lies above).
    let y = decade_bounds(phi.iter().filter(|p| p.0 <= HALF_LOG10).map(|p| p.1), 12.0);
    Data {
        phi,
        asymptotes: asy,
        y,
    }
}

/// The chart for the current state.
pub fn plot<'a>(d: &'a Data, ctx: &Ctx) -> Plot<'a> {
    let g = &ctx.glyphs;
    let th = ctx.theme;
    let mut series = vec![Series {
        name: g.phi_s.to_string(),
        points: &d.phi,
        stroke: Stroke::Solid,
        color: th.color("curve"),
    }];
    for (name, pts) in &d.asymptotes {
        series.push(Series {
            name: (*name).to_string(),
            points: pts,
            stroke: Stroke::Dashed,
            color: th.color("asymptote"),
        });
    }
    let st = &ctx.now.st;
    let mut y = d.y;
    let (marker, note) = if st.h > 0.0 && st.phi > 0.0 {
        let m = st.phi.log10();
        y = [y[0].min(m.floor()), y[1].max(m.ceil())];
        (Some((st.h.log10(), m)), None)
    } else {
        (
            None,
            Some(format!(
                "h = 0: {} = {} (off axis)",
                g.phi_s,
                num(st.phi, g)
            )),
        )
    };
    Plot {
        title: format!(
            "Order parameter {}(h), {} = {}",
            g.phi_s,
            g.xi,
            num(ctx.knobs.xi, g)
        ),
        short_title: format!("{}(h)", g.phi_s),
        x: Axis {
            title: "h".into(),
            bounds: [SWEEP_DECADES.0, SWEEP_DECADES.1],
            scale: Scale::Log,
        },
        y: Axis {
            title: g.phi_s.into(),
            bounds: y,
            scale: Scale::Log,
        },
        series,
        marker,
        note,
    }
}
