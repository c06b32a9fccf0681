//! Chart: the mean square displacement MSD(s) = (2/ω_D²)(ω_D s − 1 + e^{−ω_D s}) (4.11),
//! log–log, with the ballistic s² and diffusive 6D*s asymptotes (4.12) dashed and the
//! crossover s = 1/ω_D dotted. The s range is six decades centred on the crossover.
//!
//! The curves are the model's values; where MSD exceeds the largest double (s ~ 1/ω_D ~ 1/h
//! ≥ 10¹⁵⁴ at h ≲ 10⁻¹⁵⁴) a point is a break, and a chart with no finite point says so.

use super::{Ctx, glyphs};
use crate::chart::{AxisSpec, Curve, Mark, Panel, Role, Scale, Stroke, decade, log_bounds_of};
use crate::dashboard::memo::{Current, Deps};
use crate::term::MarkerKind;
use hcs_model::diffusion;

/// ω_D and D* depend on ξ* and h.
pub(crate) const DEPS: Deps = Deps {
    xi: true,
    h: true,
    phi0: false,
};

/// Samples per decade of s.
const PER_DECADE: usize = 40;

/// The curves as computed, (s, ·), with the axes' whole-decade bounds (data).
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub msd: Vec<[f64; 2]>,
    pub(crate) ballistic: Vec<[f64; 2]>,
    pub(crate) diffusive: Vec<[f64; 2]>,
    /// The crossover s = 1/ω_D as a vertical segment (empty when ω_D = 0).
    pub(crate) crossover: Vec<[f64; 2]>,
    /// The marker: MSD at the crossover s = 1/ω_D.
    pub(crate) crossover_point: Option<[f64; 2]>,
    pub(crate) x: [f64; 2],
    pub y: [f64; 2],
}

/// Computes the curves at the current point.
pub fn compute(p: &Current) -> Data {
    let omega = p.omega;
    // Centre on the crossover when there is one; ballistic motion (ω_D = 0) shows s ∈ [1e-2, 1e4].
    let centre = if omega > 0.0 {
        (1.0 / omega).log10().round() as i32
    } else {
        1
    };
    let x = [decade(centre - 3), decade(centre + 3)];
    let n = 6 * PER_DECADE + 1;
    let s: Vec<f64> = (0..n)
        .map(|i| {
            let l = f64::from(centre - 3) + 6.0 * i as f64 / (n - 1) as f64;
            if l.fract() == 0.0 {
                decade(l as i32)
            } else {
                10f64.powf(l)
            }
        })
        .collect();
    let finite = |v: f64| if v.is_finite() { v } else { f64::NAN };
    let msd: Vec<[f64; 2]> = s.iter().map(|&s| [s, finite(msd_at(omega, s))]).collect();
    let ballistic = s.iter().map(|&s| [s, finite(s * s)]).collect();
    let diffusive = match p.diffusion {
        Some(d) => s.iter().map(|&s| [s, finite(6.0 * d * s)]).collect(),
        None => Vec::new(),
    };
    let y = log_bounds_of(msd.iter().map(|p| p[1]).filter(|v| v.is_finite()), 14.0);
    let crossover = if omega > 0.0 {
        vec![[1.0 / omega, y[0]], [1.0 / omega, y[1]]]
    } else {
        Vec::new()
    };
    let crossover_point = (omega > 0.0).then(|| [1.0 / omega, finite(msd_at(omega, 1.0 / omega))]);
    Data {
        crossover_point,
        msd,
        ballistic,
        diffusive,
        crossover,
        x,
        y,
    }
}

/// MSD(s) (4.11); s² at ω_D = 0.
fn msd_at(omega: f64, s: f64) -> f64 {
    if omega > 0.0 {
        diffusion::msd(omega, s)
    } else {
        s * s
    }
}

/// The chart for the current state.
pub(crate) fn panel(d: &Data, ctx: &Ctx) -> Panel {
    let g = glyphs(MarkerKind::Braille);
    let params = vec![
        ("xi".to_string(), ctx.knobs.xi),
        ("h".to_string(), ctx.knobs.h),
    ];
    let curve = |label: String, stroke, points: &Vec<[f64; 2]>, role| Curve {
        label,
        params: params.clone(),
        stroke,
        points: points.clone(),
        role,
    };
    let mut curves = vec![
        curve("MSD (4.11)".into(), Stroke::Solid, &d.msd, Role::Main),
        curve(
            "s² ballistic".into(),
            Stroke::Dashed,
            &d.ballistic,
            Role::Reference,
        ),
    ];
    if !d.diffusive.is_empty() {
        curves.push(curve(
            "6D*s diffusive".into(),
            Stroke::Dashed,
            &d.diffusive,
            Role::Second,
        ));
    }
    if !d.crossover.is_empty() {
        curves.push(curve(
            format!("s = 1/{}", g.omega),
            Stroke::Dotted,
            &d.crossover,
            Role::Highlight,
        ));
    }
    let p = ctx.now;
    let overflow = d.msd.iter().all(|p| !p[1].is_finite());
    Panel {
        equal_scale: false,
        title: "Mean square displacement MSD(s)".into(),
        short_title: Some("MSD(s)".into()),
        x: AxisSpec {
            label: "s".into(),
            scale: Scale::Log,
            bounds: d.x,
        },
        y: AxisSpec {
            label: "MSD".into(),
            scale: Scale::Log,
            bounds: d.y,
        },
        curves,
        marks: Vec::new(),
        marks_label: None,
        now: d
            .crossover_point
            .filter(|p| p[1].is_finite())
            .map(|[x, y]| Mark {
                label: "now".into(),
                x,
                y,
                symbol: None,
            }),
        note: if p.omega == 0.0 {
            Some(format!("{} = 0: ballistic, D* = {}", g.omega, g.infinity))
        } else if overflow {
            Some("MSD beyond the largest double".into())
        } else {
            None
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The curves are (4.11) itself, and at the smallest h, where MSD exceeds the largest
    /// double over the whole s range (h = 10⁻³⁰⁰: s ~ 10³⁰⁰), the axes stay finite and the
    /// chart says why it is empty.
    #[test]
    fn curves_are_the_model_and_overflow_is_said() {
        let p = Current::at(1.5, 0.01);
        for [s, y] in compute(&p).msd {
            assert_eq!(y.to_bits(), diffusion::msd(p.omega, s).to_bits());
        }
        let d = compute(&Current::at(1.5, 1e-300));
        assert!(d.x.iter().chain(&d.y).all(|v| v.is_finite()));
        assert!(d.msd.iter().all(|p| p[0].is_finite() && p[1].is_nan()));
    }
}
