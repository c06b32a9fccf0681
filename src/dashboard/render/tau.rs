//! Chart: the relaxation time τ* (or 1/τ*, as in Fig. 7; key `i`) versus h (log–log) at the
//! current ξ*, 1/τ* = [(1+φ_s)^½ − ξ*(1 − φ_s/2)]/(1+φ_s) (2.26). Critical slowing down shows
//! as τ* growing like h^{−½} at ξ* = 1.

use super::{Ctx, num};
use crate::chart::text::{Axis, Plot, Series};
use crate::chart::{Scale, Stroke, decade_bounds};
use crate::dashboard::model::{Deps, SWEEP_DECADES};
use hcs_model::maxent::Stationary;

/// Both curves depend on ξ* alone (the toggle picks one at render time).
pub const DEPS: Deps = Deps {
    xi: true,
    h: false,
    phi0: false,
};

/// τ* and 1/τ* in plotted coordinates (log10 h, log10 ·), with their y bounds.
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub tau: Vec<(f64, f64)>,
    pub inv_tau: Vec<(f64, f64)>,
    pub y_tau: [f64; 2],
    pub y_inv: [f64; 2],
}

/// Computes both curves from the shared h-sweep.
pub fn compute(sweep: &[Stationary]) -> Data {
    let tau: Vec<(f64, f64)> = sweep
        .iter()
        .map(|s| (s.h.log10(), s.tau().log10()))
        .collect();
    let inv_tau: Vec<(f64, f64)> = sweep
        .iter()
        .map(|s| (s.h.log10(), s.inv_tau().log10()))
        .collect();
    Data {
        y_tau: decade_bounds(tau.iter().map(|p| p.1), 12.0),
        y_inv: decade_bounds(inv_tau.iter().map(|p| p.1), 12.0),
        tau,
        inv_tau,
    }
}

/// The chart for the current state.
pub fn plot<'a>(d: &'a Data, ctx: &Ctx) -> Plot<'a> {
    let g = &ctx.glyphs;
    let th = ctx.theme;
    let st = &ctx.now.st;
    let (name, points, y, value) = if ctx.inverse_tau {
        (g.inv_tau, &d.inv_tau, d.y_inv, st.inv_tau())
    } else {
        (g.tau, &d.tau, d.y_tau, st.tau())
    };
    let (marker, note) = if st.h > 0.0 && value.is_finite() && value > 0.0 {
        (Some((st.h.log10(), value.log10())), None)
    } else {
        (None, Some(format!("h = 0: {name} = {}", num(value, g))))
    };
    Plot {
        title: format!(
            "{} {name}(h), {} = {}",
            if ctx.inverse_tau {
                "Relaxation rate"
            } else {
                "Relaxation time"
            },
            g.xi,
            num(ctx.knobs.xi, g)
        ),
        short_title: format!("{name}(h)"),
        x: Axis {
            title: "h".into(),
            bounds: [SWEEP_DECADES.0, SWEEP_DECADES.1],
            scale: Scale::Log,
        },
        y: Axis {
            title: name.into(),
            bounds: y,
            scale: Scale::Log,
        },
        series: vec![Series {
            name: format!("{name} (2.26)"),
            points,
            stroke: Stroke::Solid,
            color: th.color(if ctx.inverse_tau { "curve2" } else { "curve" }),
        }],
        marker,
        note,
    }
}
