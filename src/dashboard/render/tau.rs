//! Chart: the relaxation time τ* (or 1/τ*, as in Fig. 7; key `i`) versus h (log–log) at the
//! current ξ*, 1/τ* = [(1+φ_s)^½ − ξ*(1 − φ_s/2)]/(1+φ_s) (2.26). Critical slowing down shows
//! as τ* growing like h^{−½} at ξ* = 1.

use super::{Ctx, glyphs};
use crate::chart::{AxisSpec, Curve, Mark, Panel, Role, Scale, Stroke, log_bounds_of};
use crate::dashboard::memo::{Deps, SWEEP_BOUNDS};
use crate::real;
use crate::term::MarkerKind;
use hcs_model::maxent::Stationary;

/// Both curves depend on ξ* alone (the toggle picks one at render time).
pub(crate) const DEPS: Deps = Deps {
    xi: true,
    h: false,
    phi0: false,
};

/// τ* and 1/τ* against h as the model computes them, with their whole-decade y bounds.
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub(crate) tau: Vec<[f64; 2]>,
    pub(crate) inv_tau: Vec<[f64; 2]>,
    pub(crate) y_tau: [f64; 2],
    pub(crate) y_inv: [f64; 2],
}

/// Computes both curves from the shared h-sweep.
pub fn compute(sweep: &[Stationary]) -> Data {
    let tau: Vec<[f64; 2]> = sweep.iter().map(|s| [s.h, s.tau()]).collect();
    let inv_tau: Vec<[f64; 2]> = sweep.iter().map(|s| [s.h, s.inv_tau()]).collect();
    Data {
        y_tau: log_bounds_of(tau.iter().map(|p| p[1]).filter(|v| v.is_finite()), 12.0),
        y_inv: log_bounds_of(inv_tau.iter().map(|p| p[1]).filter(|v| v.is_finite()), 12.0),
        tau,
        inv_tau,
    }
}

/// The chart for the current state.
pub(crate) fn panel(d: &Data, ctx: &Ctx) -> Panel {
    let g = glyphs(MarkerKind::Braille);
    let st = &ctx.now.st;
    let (name, points, y, value) = if ctx.inverse_tau {
        (g.inv_tau, &d.inv_tau, d.y_inv, st.inv_tau())
    } else {
        (g.tau, &d.tau, d.y_tau, st.tau())
    };
    let (now, note) = if st.h > 0.0 && value.is_finite() && value > 0.0 {
        (
            Some(Mark {
                label: "now".into(),
                x: st.h,
                y: value,
                symbol: None,
            }),
            None,
        )
    } else {
        (
            None,
            Some(format!(
                "h = 0: {name} = {}",
                real::readout(value, g.infinity)
            )),
        )
    };
    Panel {
        equal_scale: false,
        title: format!(
            "{} {name}(h), {} = {}",
            if ctx.inverse_tau {
                "Relaxation rate"
            } else {
                "Relaxation time"
            },
            g.xi,
            real::readout(ctx.knobs.xi, g.infinity)
        ),
        short_title: Some(format!("{name}(h)")),
        x: AxisSpec {
            label: "h".into(),
            scale: Scale::Log,
            bounds: SWEEP_BOUNDS,
        },
        y: AxisSpec {
            label: name.into(),
            scale: Scale::Log,
            bounds: y,
        },
        curves: vec![Curve {
            label: format!("{name} (2.26)"),
            params: vec![("xi".to_string(), ctx.knobs.xi)],
            stroke: Stroke::Solid,
            points: points.clone(),
            role: if ctx.inverse_tau {
                Role::Second
            } else {
                Role::Main
            },
        }],
        marks: Vec::new(),
        marks_label: None,
        now,
        note,
    }
}
