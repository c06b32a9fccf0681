//! Chart: the mean square displacement MSD(s) = (2/ω_D²)(ω_D s − 1 + e^{−ω_D s}) (4.11),
//! log–log, with the ballistic s² and diffusive 6D*s asymptotes (4.12) dashed and the
//! crossover s = 1/ω_D dotted. The s range is six decades centred on the crossover.
//!
//! The curves are computed in log10 through the scaling of (4.11), MSD(ω_D, s) =
//! MSD(1, ω_D s)/ω_D² and 6D*s = 2s/ω_D, so that they stay finite where MSD itself exceeds the
//! largest double (s ~ 1/ω_D ~ 1/h ≥ 10¹⁵⁴ at h ≲ 10⁻¹⁵⁴).

use super::Ctx;
use crate::chart::text::{Axis, Plot, Series};
use crate::chart::{Scale, Stroke, decade_bounds};
use crate::dashboard::model::{Deps, Point};
use hcs_model::diffusion;

/// ω_D and D* depend on ξ* and h.
pub const DEPS: Deps = Deps {
    xi: true,
    h: true,
    phi0: false,
};

/// Samples per decade of s.
const PER_DECADE: usize = 40;

/// The curves in plotted coordinates (log10 s, log10 ·).
#[derive(Debug, Clone, Default)]
pub struct Data {
    pub msd: Vec<(f64, f64)>,
    pub ballistic: Vec<(f64, f64)>,
    pub diffusive: Vec<(f64, f64)>,
    /// The crossover s = 1/ω_D as a vertical segment (empty when ω_D = 0).
    pub crossover: Vec<(f64, f64)>,
    /// The marker: MSD at the crossover s = 1/ω_D.
    pub crossover_point: Option<(f64, f64)>,
    pub x: [f64; 2],
    pub y: [f64; 2],
}

/// Computes the curves at the current point.
pub fn compute(p: &Point) -> Data {
    let omega = p.omega;
    // Centre on the crossover when there is one; ballistic motion (ω_D = 0) shows s ∈ [1e-2, 1e4].
    let centre = if omega > 0.0 {
        (1.0 / omega).log10().round()
    } else {
        1.0
    };
    let x = [centre - 3.0, centre + 3.0];
    let n = 6 * PER_DECADE + 1;
    let logs: Vec<f64> = (0..n)
        .map(|i| x[0] + 6.0 * i as f64 / (n - 1) as f64)
        .collect();
    let msd: Vec<(f64, f64)> = logs.iter().map(|&l| (l, log_msd(omega, l))).collect();
    let ballistic = logs.iter().map(|&l| (l, 2.0 * l)).collect();
    let diffusive = match p.diffusion {
        Some(_) => logs
            .iter()
            .map(|&l| (l, 2f64.log10() - omega.log10() + l))
            .collect(),
        None => Vec::new(),
    };
    let y = decade_bounds(msd.iter().map(|p| p.1), 14.0);
    let crossover = if omega > 0.0 {
        let c = (1.0 / omega).log10();
        vec![(c, y[0]), (c, y[1])]
    } else {
        Vec::new()
    };
    let crossover_point = (omega > 0.0).then(|| {
        let c = -omega.log10();
        (c, log_msd(omega, c))
    });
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

/// log10 MSD(s) at log10 s = `l`: log10 MSD(1, ω_D s) − 2 log10 ω_D (module docs), s² at
/// ω_D = 0.
fn log_msd(omega: f64, l: f64) -> f64 {
    if omega > 0.0 {
        diffusion::msd(1.0, omega * 10f64.powf(l)).log10() - 2.0 * omega.log10()
    } else {
        2.0 * l
    }
}

/// The chart for the current state.
pub fn plot<'a>(d: &'a Data, ctx: &Ctx) -> Plot<'a> {
    let g = &ctx.glyphs;
    let th = ctx.theme;
    let mut series = vec![
        Series {
            name: "MSD (4.11)".into(),
            points: &d.msd,
            stroke: Stroke::Solid,
            color: th.color("curve"),
        },
        Series {
            name: if ctx.unicode() {
                "s² ballistic"
            } else {
                "s^2 ballistic"
            }
            .into(),
            points: &d.ballistic,
            stroke: Stroke::Dashed,
            color: th.color("asymptote"),
        },
    ];
    if !d.diffusive.is_empty() {
        series.push(Series {
            name: "6D*s diffusive".into(),
            points: &d.diffusive,
            stroke: Stroke::Dashed,
            color: th.color("curve2"),
        });
    }
    if !d.crossover.is_empty() {
        series.push(Series {
            name: format!("s = 1/{}", g.omega),
            points: &d.crossover,
            stroke: Stroke::Dotted,
            color: th.color("marker"),
        });
    }
    let p = ctx.now;
    Plot {
        title: "Mean square displacement MSD(s)".into(),
        short_title: "MSD(s)".into(),
        x: Axis {
            title: "s".into(),
            bounds: d.x,
            scale: Scale::Log,
        },
        y: Axis {
            title: "MSD".into(),
            bounds: d.y,
            scale: Scale::Log,
        },
        series,
        marker: d.crossover_point,
        note: (p.omega == 0.0).then(|| format!("{} = 0: ballistic, D* = {}", g.omega, g.infinity)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scaled form is log10 of (4.11) where MSD is finite (to a few ulp of its logarithm),
    /// and stays finite where MSD exceeds the largest double (h = 10⁻³⁰⁰: s ~ 10³⁰⁰).
    #[test]
    fn curves_are_finite_at_the_smallest_h() {
        let p = Point::at(1.5, 0.01);
        for (l, y) in compute(&p).msd {
            let want = diffusion::msd(p.omega, 10f64.powf(l)).log10();
            assert!(
                (y - want).abs() <= 1e-13 * want.abs().max(1.0),
                "{l}: {y} vs {want}"
            );
        }
        let d = compute(&Point::at(1.5, 1e-300));
        let all = d.msd.iter().chain(&d.diffusive).chain(&d.ballistic);
        assert!(all.clone().all(|&(x, y)| x.is_finite() && y.is_finite()));
        assert!(d.y.iter().all(|y| y.is_finite()));
        assert!(
            d.crossover_point
                .is_some_and(|(x, y)| x > 299.0 && y > 590.0)
        );
    }
}
