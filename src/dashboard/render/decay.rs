//! Chart: the Lyapunov free-energy decay ΔΦ(s) = Φ(φ(s)) − Φ(φ_s) ≥ 0 (2.24b) from φ(0) = φ0,
//! log y against linear s, with the linear-relaxation slope ∝ e^{−2s/τ*} (2.26) dotted for
//! comparison, from the same ΔΦ(0). ΔΦ comes from `hcs_model::relaxation`, exact down to the
//! underflow limit (no subtraction, so no noise floor), and the y axis shows 20 decades below
//! ΔΦ(0): s_max = 20 ln 10 · τ*/2 rounded up (10³ at the critical point h = 0, ξ* = 1, where
//! τ* = ∞ and the decay is a power law).

use super::{Ctx, glyphs};
use crate::chart::{AxisSpec, Curve, Mark, Panel, Role, Scale, Stroke, decade, nice_ceil};
use crate::dashboard::memo::{Current, Deps};
use crate::real;
use crate::term::MarkerKind;
use hcs_model::relaxation;

/// The decay depends on all three knobs.
pub(crate) const DEPS: Deps = Deps {
    xi: true,
    h: true,
    phi0: true,
};

/// Decades of ΔΦ the y axis shows below its top.
const DECADES: i32 = 20;
/// Samples of s.
const SAMPLES: usize = 241;

/// The curves as computed, (s, ΔΦ), with the axes' bounds (data).
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub decay: Vec<[f64; 2]>,
    pub(crate) linear: Vec<[f64; 2]>,
    /// The marker: the start (0, ΔΦ(0)).
    pub(crate) start: Option<[f64; 2]>,
    pub(crate) x: [f64; 2],
    pub y: [f64; 2],
}

/// The s range: enough for the linear decay e^{−2s/τ*} to fall [`DECADES`] decades, rounded
/// up to a nice number; 10³ when τ* is infinite (the critical point).
fn s_max(tau: f64) -> f64 {
    let target = if tau.is_finite() {
        (f64::from(DECADES) * std::f64::consts::LN_10 * tau / 2.0).clamp(1e-3, 1e8)
    } else {
        1e3
    };
    nice_ceil(target)
}

/// Computes the decay at the current point from φ0.
pub fn compute(p: &Current, phi0: f64) -> Data {
    let tau = p.st.tau();
    let x = [0.0, s_max(tau)];
    let s: Vec<f64> = (0..SAMPLES)
        .map(|i| x[1] * i as f64 / (SAMPLES - 1) as f64)
        .collect();
    let dphi = relaxation::trajectory(&p.st, phi0, &s)
        .into_iter()
        .map(|q| q.delta_free_energy);
    let decay: Vec<[f64; 2]> = s.iter().zip(dphi).map(|(&s, d)| [s, d]).collect();
    let start = decay.first().map(|d| d[1]).filter(|&d| d > 0.0);
    let top = match start {
        Some(d) => (d.log10() - 1e-9).ceil() as i32,
        None => 0,
    };
    let y = [decade(top - DECADES), decade(top)];
    // The linear relaxation from the same start: ΔΦ(0) e^{−2s/τ*}; late in the decay the two
    // are parallel, the offset is what the nonlinear early stage did.
    let linear = match start {
        Some(d0) if tau.is_finite() => s
            .iter()
            .map(|&s| [s, d0 * (-2.0 * s / tau).exp()])
            .collect(),
        _ => Vec::new(),
    };
    Data {
        start: start.map(|d| [0.0, d]),
        decay,
        linear,
        x,
        y,
    }
}

/// The chart for the current state.
pub(crate) fn panel(d: &Data, ctx: &Ctx) -> Panel {
    let g = glyphs(MarkerKind::Braille);
    let k = ctx.knobs;
    let params = vec![
        ("xi".to_string(), k.xi),
        ("h".to_string(), k.h),
        ("phi0".to_string(), k.phi0),
    ];
    let mut curves = vec![Curve {
        label: format!("{}(s) (2.24b)", g.dphi),
        params: params.clone(),
        stroke: Stroke::Solid,
        points: d.decay.clone(),
        role: Role::Main,
    }];
    if !d.linear.is_empty() {
        curves.push(Curve {
            label: format!("e^(-2s/{})", g.tau),
            params,
            stroke: Stroke::Dotted,
            points: d.linear.clone(),
            role: Role::Reference,
        });
    }
    Panel {
        equal_scale: false,
        title: format!(
            "Free-energy decay from {} = {}",
            g.phi0,
            real::readout(k.phi0, g.infinity)
        ),
        short_title: Some(format!("{}(s)", g.dphi)),
        x: AxisSpec {
            label: "s".into(),
            scale: Scale::Linear,
            bounds: d.x,
        },
        y: AxisSpec {
            label: g.dphi.into(),
            scale: Scale::Log,
            bounds: d.y,
        },
        curves,
        marks: Vec::new(),
        marks_label: None,
        now: d.start.map(|[x, y]| Mark {
            label: "now".into(),
            x,
            y,
            symbol: None,
        }),
        note: d
            .start
            .is_none()
            .then(|| format!("{} = {}: nothing to relax", g.phi0, g.phi_s)),
    }
}
