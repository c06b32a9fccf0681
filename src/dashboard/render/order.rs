//! Chart: the order parameter φ_s versus h (log–log) at the current ξ* (Fig. 1), with the
//! small-h asymptote of (2.9) that holds at this ξ* dashed: normal h/(1−ξ*) for ξ* < 1, critical
//! (2h)^½ at ξ* = 1, ordered ξ*²−1+2ξ*⁴h/(ξ*²−1) for ξ* > 1; and, off ξ* = 1 but near it, the
//! critical domain's ξ*−1 + ((ξ*−1)² + 2h)^½ (2.9b). The marker is the current (h, φ_s).

use super::{Ctx, glyphs};
use crate::chart::{AxisSpec, Curve, Mark, Panel, Role, Scale, Stroke, log_bounds_of};
use crate::dashboard::memo::{Deps, SWEEP_BOUNDS};
use crate::real;
use crate::term::MarkerKind;
use hcs_model::maxent::{CRITICAL_DOMAIN_H_MAX, Phase, Stationary, asymptotes, in_critical_domain};

/// The curve depends on ξ* alone (the marker is read from the shared point).
pub(crate) const DEPS: Deps = Deps {
    xi: true,
    h: false,
    phi0: false,
};

/// The largest h whose φ_s sets the y bounds.
const HALF: f64 = 0.5;

/// The curves as the model computes them: (h, φ_s) and the asymptotes, with the y bounds.
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub(crate) phi: Vec<[f64; 2]>,
    /// (name, curve) for the asymptotes that hold at this ξ*.
    pub asymptotes: Vec<(&'static str, Vec<[f64; 2]>)>,
    /// Whole-decade y bounds (data).
    pub y: [f64; 2],
}

/// Computes the curves from the shared h-sweep at ξ* = `xi`.
pub fn compute(xi: f64, sweep: &[Stationary]) -> Data {
    let phi: Vec<[f64; 2]> = sweep.iter().map(|s| [s.h, s.phi]).collect();
    let mut asy: Vec<(&'static str, Vec<[f64; 2]>)> = Vec::new();
    let curve = |f: &dyn Fn(f64) -> f64| sweep.iter().map(|s| [s.h, f(s.h)]).collect();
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
    let y = log_bounds_of(phi.iter().filter(|p| p[0] <= HALF).map(|p| p[1]), 12.0);
    Data {
        phi,
        asymptotes: asy,
        y,
    }
}

/// The chart for the current state.
pub(crate) fn panel(d: &Data, ctx: &Ctx) -> Panel {
    let g = glyphs(MarkerKind::Braille);
    let xi = ctx.knobs.xi;
    let params = vec![("xi".to_string(), xi)];
    let mut curves = vec![Curve {
        label: g.phi_s.to_string(),
        params: params.clone(),
        stroke: Stroke::Solid,
        points: d.phi.clone(),
        role: Role::Main,
    }];
    for (name, pts) in &d.asymptotes {
        curves.push(Curve {
            label: (*name).to_string(),
            params: params.clone(),
            stroke: Stroke::Dashed,
            points: pts.clone(),
            role: Role::Reference,
        });
    }
    let st = &ctx.now.st;
    let mut y = d.y;
    let (now, note) = if st.h > 0.0 && st.phi > 0.0 {
        let [lo, hi] = log_bounds_of([st.phi].into_iter(), 1.0);
        y = [y[0].min(lo), y[1].max(hi)];
        (
            Some(Mark {
                label: "now".into(),
                x: st.h,
                y: st.phi,
                symbol: None,
            }),
            None,
        )
    } else {
        (
            None,
            Some(format!(
                "h = 0: {} = {} (off axis)",
                g.phi_s,
                real::readout(st.phi, g.infinity)
            )),
        )
    };
    Panel {
        equal_scale: false,
        title: format!(
            "Order parameter {}(h), {} = {}",
            g.phi_s,
            g.xi,
            real::apart_from_one(
                xi,
                real::readout(xi, g.infinity),
                ctx.unicode(),
                real::READOUT_CELLS,
            )
        ),
        short_title: Some(format!("{}(h)", g.phi_s)),
        x: AxisSpec {
            label: "h".into(),
            scale: Scale::Log,
            bounds: SWEEP_BOUNDS,
        },
        y: AxisSpec {
            label: g.phi_s.into(),
            scale: Scale::Log,
            bounds: y,
        },
        curves,
        marks: Vec::new(),
        marks_label: None,
        now,
        note,
    }
}
