//! Chart: the mean square displacement MSD(s) = (2/ω_D²)(ω_D s − 1 + e^{−ω_D s}) (4.11),
//! log–log, with the ballistic s² and diffusive 6D*s asymptotes (4.12) dashed and the
//! crossover s = 1/ω_D dotted. The s range is six decades centred on the crossover.

use super::Ctx;
use super::plot::{Axis, Plot, Scale, Series, Stroke, decade_bounds};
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
    let msd: Vec<(f64, f64)> = logs
        .iter()
        .map(|&l| (l, diffusion::msd(omega, 10f64.powf(l)).log10()))
        .collect();
    let ballistic = logs.iter().map(|&l| (l, 2.0 * l)).collect();
    let diffusive = match p.diffusion {
        Some(d) => logs.iter().map(|&l| (l, (6.0 * d).log10() + l)).collect(),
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
        (
            (1.0 / omega).log10(),
            diffusion::msd(omega, 1.0 / omega).log10(),
        )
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
            title: "s (collisions)".into(),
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
