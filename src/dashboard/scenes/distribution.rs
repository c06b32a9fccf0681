//! The distribution scene: P*_s(x) at the current δ beside the paper's δ (Fig. 12), and the
//! Fokker–Planck equation (3.4) relaxing from a Maxwellian of mean φ0 towards P_s, with the
//! impurity's velocity distribution f0(v0) (3.3).
//!
//! The Fokker–Planck solution is computed in a background [`Job`] (one per parameter change),
//! so input never waits for it; the job of parameters that have since changed is dropped, and
//! its result with it. Only this scene starts it, and only while it is shown (the dashboard
//! refreshes the current scene alone).

use super::SceneView;
use super::figures::FigureScene;
use crate::chart::{Scale, Stroke, nice_ceil};
use crate::dashboard::app::Knobs;
use crate::dashboard::job::Job;
use crate::dashboard::memo::{Deps, Shared};
use crate::dashboard::render::Ctx;
use crate::figures::{self, AxisSpec, Curve, Panel, linear, nice_bounds};
use crate::real;
use hcs_model::fokker_planck::{FokkerPlanck, Initial};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

/// Cells of the Fokker–Planck grid, which are the curves' points: twice the solver's default
/// (whose λ1 is within ~3e-3 relative of the continuum value, mean and width to 1e-13), so
/// that the drawn polyline is within half a pixel of a smooth curve at the SVG's default size
/// (tests/svg.rs measures it).
pub(crate) const CELLS: usize = 2 * hcs_model::fokker_planck::DEFAULT_CELLS;
/// Output times in units of the relaxation time 1/λ1 (0: the initial Maxwellian).
pub(crate) const TIMES: [f64; 5] = [0.0, 0.1, 0.3, 1.0, 3.0];
/// Strokes of the output times, from the start to the latest.
const STROKES: [Stroke; 5] = [
    Stroke::Dotted,
    Stroke::DashDotDot,
    Stroke::DashDot,
    Stroke::Dashed,
    Stroke::Solid,
];
/// The relaxation depends on every knob: ξ*, h and the starting mean φ0.
const DEPS: Deps = Deps {
    xi: true,
    h: true,
    phi0: true,
};

/// The Fokker–Planck panels for one (ξ*, h, φ0), or why there are none.
pub(crate) type Relaxation = Result<Vec<Panel>, String>;

/// P(φ, s) and f0(v0) at the times [`TIMES`]/λ1 from a Maxwellian of mean `phi0`, with the
/// stationary state.
///
/// # Errors
/// A message at h = 0 (no noise: (3.4) is deterministic there, Fig. 9), and the solver's own
/// below [`hcs_model::fokker_planck::H_MIN`].
pub fn relaxation(xi: f64, h: f64, phi0: f64) -> Relaxation {
    let start = Initial::Maxwellian(phi0);
    let (lo, hi) = start.support();
    let fp = FokkerPlanck::covering(xi, h, CELLS, lo, hi).map_err(|e| {
        if h == 0.0 {
            "h = 0: no noise, the distribution stays sharp (see the deterministic scene)"
                .to_string()
        } else {
            e.to_string()
        }
    })?;
    let rate = fp.relaxation_rate();
    let times: Vec<f64> = TIMES.iter().map(|c| c / rate).collect();
    let snaps = fp.evolve(&start, &times);
    let st = fp.stationary();
    let phi = &st.phi;
    let mut energy = Vec::new();
    let mut velocity = Vec::new();
    let mut add = |label: String, density: &[f64], stroke: Stroke, params: &[(&str, f64)]| {
        let params: Vec<(String, f64)> = params.iter().map(|(k, v)| ((*k).into(), *v)).collect();
        energy.push(Curve {
            role: crate::chart::Role::Auto,
            label: label.clone(),
            params: params.clone(),
            stroke,
            points: phi.iter().zip(density).map(|(&p, &d)| [p, p * d]).collect(),
        });
        // (3.3) with ⟨v²⟩ = 1: f0(v0) = P(φ)/(2π φ^½) at v0 = φ^½.
        velocity.push(Curve {
            role: crate::chart::Role::Auto,
            label,
            params,
            stroke,
            points: phi
                .iter()
                .zip(density)
                .map(|(&p, &d)| [p.sqrt(), d / (std::f64::consts::TAU * p.sqrt())])
                .collect(),
        });
    };
    for ((snap, &c), &stroke) in snaps.iter().zip(&TIMES).zip(&STROKES) {
        add(
            format!("s = {}/λ1", real::label(c)),
            &snap.density,
            stroke,
            &[("s", snap.s)],
        );
    }
    add(
        "P_s".into(),
        &st.density,
        Stroke::Solid,
        &[("s", f64::INFINITY)],
    );
    // The φ range that holds the mass: where φP exceeds 1e-3 of its largest value.
    let peak = energy
        .iter()
        .flat_map(|c| &c.points)
        .map(|p| p[1])
        .fold(0.0, f64::max);
    let held = || {
        energy
            .iter()
            .flat_map(|c| &c.points)
            .filter(|p| p[1] > 1e-3 * peak)
    };
    let lo = held().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let hi = held().map(|p| p[0]).fold(0.0, f64::max);
    let x = AxisSpec {
        label: "φ".into(),
        scale: Scale::Log,
        bounds: [
            figures::decade(lo.log10().floor() as i32),
            figures::decade(hi.log10().ceil() as i32),
        ],
    };
    let v_max = nice_ceil(hi.sqrt());
    for c in &mut velocity {
        c.points.retain(|p| p[0] <= v_max);
    }
    let title = format!(
        "{}: φP(φ, s) from φ0 = {}, λ1 = {}",
        figures::FOKKER_PLANCK,
        real::label(phi0),
        real::label(rate)
    );
    Ok(vec![
        Panel {
            equal_scale: false,
            short_title: Some(format!("φP(φ, s), {}", figures::FOKKER_PLANCK)),
            note: figures::fokker_planck_note(h),
            title,
            y: linear("φP", nice_bounds(&energy)),
            x,
            curves: energy,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        },
        Panel {
            equal_scale: false,
            short_title: Some(format!("f0(v0), {}", figures::FOKKER_PLANCK)),
            note: figures::fokker_planck_note(h),
            title: format!(
                "impurity velocity distribution f0(v0), {}",
                figures::FOKKER_PLANCK
            ),
            y: linear("f0", nice_bounds(&velocity)),
            x: linear("v0", [0.0, v_max]),
            curves: velocity,
            marks: Vec::new(),
            marks_label: None,
            now: None,
        },
    ])
}

/// Fig. 12 at the current δ and the Fokker–Planck relaxation.
pub(crate) struct Distribution {
    figure: FigureScene,
    /// The knobs of the relaxation asked for last.
    key: Option<[u64; 3]>,
    pending: Option<Job<Relaxation>>,
    /// The last relaxation received, for the knobs `key` once `pending` is `None`.
    result: Option<Relaxation>,
    computes: u64,
}

impl Default for Distribution {
    fn default() -> Self {
        Self {
            figure: FigureScene::new(&[12]),
            key: None,
            pending: None,
            result: None,
            computes: 0,
        }
    }
}

impl Distribution {
    /// The Fokker–Planck panels: the result, or in their places two empty panels whose notes
    /// say why there is none yet (so that the scene's charts stay the same three).
    fn fp_panels(&self) -> Vec<Panel> {
        let placeholder = |title: &str, x: &str, y: &str, why: &str| Panel {
            equal_scale: false,
            short_title: None,
            note: Some(why.to_string()),
            title: format!("{title}, {}", figures::FOKKER_PLANCK),
            x: linear(x, [0.0, 1.0]),
            y: linear(y, [0.0, 1.0]),
            curves: Vec::new(),
            marks: Vec::new(),
            marks_label: None,
            now: None,
        };
        let why = match (&self.result, &self.pending) {
            (Some(Ok(p)), None) => return p.clone(),
            (Some(Err(e)), None) => e.as_str(),
            _ => "Fokker–Planck: computing...",
        };
        vec![
            placeholder("φP(φ, s)", "φ", "φP", why),
            placeholder("f0(v0)", "v0", "f0", why),
        ]
    }
}

impl SceneView for Distribution {
    fn refresh(&mut self, k: &Knobs, shared: &Shared) {
        self.figure.refresh(k, shared);
        let key = DEPS.key(k);
        if self.key == Some(key) {
            return;
        }
        self.key = Some(key);
        let (xi, h, phi0) = (k.xi, k.h, k.phi0);
        self.pending = Some(Job::spawn(move |w| w.send(relaxation(xi, h, phi0))));
        self.computes += 1;
    }

    fn poll(&mut self, wait: bool) -> bool {
        let Some(job) = &mut self.pending else {
            return false;
        };
        let polled = job.poll(wait);
        let result = match polled.got.into_iter().next() {
            Some(r) => r,
            None if polled.ended => Err("Fokker–Planck: the worker stopped".into()),
            None => return false,
        };
        self.result = Some(result);
        self.pending = None;
        true
    }

    fn render(&self, area: Rect, buf: &mut Buffer, ctx: &Ctx, page: usize) {
        let mut panels = self.figure.data(ctx);
        panels.extend(self.fp_panels());
        let list: Vec<&Panel> = panels.iter().collect();
        crate::chart::text::panels(&list, area, buf, &ctx.look(), page);
    }

    fn charts(&self) -> usize {
        3
    }

    fn computes(&self) -> Vec<(&'static str, u64)> {
        let mut c = self.figure.computes();
        c.push(("fokker-planck", self.computes));
        c
    }

    fn data(&self, ctx: &Ctx) -> Vec<Panel> {
        let mut panels = self.figure.data(ctx);
        panels.extend(self.fp_panels());
        panels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ over ln φ by the trapezoid rule (the grid is uniform in ln φ).
    fn integral_ln(points: &[[f64; 2]]) -> f64 {
        points
            .windows(2)
            .map(|w| 0.5 * (w[1][0] / w[0][0]).ln() * (w[0][1] + w[1][1]))
            .sum()
    }

    /// A relaxation refused (h below the solver's range) draws empty panels in the places of the
    /// two it would draw, whose notes, not their titles (cut to the panel's width), give the
    /// reason.
    #[test]
    fn a_refused_relaxation_says_why_in_its_note() {
        let refused = relaxation(1.2, 3e-8, 1.0);
        let why = refused
            .clone()
            .expect_err("h = 3e-8 is below the solver's range");
        let scene = Distribution {
            result: Some(refused),
            ..Distribution::default()
        };
        let panels = scene.fp_panels();
        let computed = relaxation(0.9, 1e-2, 1.0).unwrap();
        assert_eq!(
            panels.len(),
            computed.len(),
            "the scene's charts stay three"
        );
        for p in &panels {
            assert!(p.title.ends_with(figures::FOKKER_PLANCK), "{}", p.title);
            assert_eq!(p.note.as_deref(), Some(why.as_str()));
        }
        assert!(why.contains("1e-7"), "{why}");
    }

    #[test]
    fn relaxation_starts_maxwellian_and_ends_at_the_stationary_state() {
        let panels = relaxation(0.9, 1e-2, 1.0).unwrap();
        let energy = &panels[0].curves;
        assert_eq!(energy.len(), TIMES.len() + 1);
        // Every curve is a probability density in φ: φP integrates to 1 over ln φ (the grid's
        // own normalisation is a midpoint sum; the trapezoid differs by O(Δx²)).
        for c in energy {
            assert!((integral_ln(&c.points) - 1.0).abs() < 1e-3, "{}", c.label);
        }
        // The mean moves from φ0 = 1 to the stationary mean, which the last curve has reached
        // (3 relaxation times: within e^-3 of the way).
        let mean = |c: &Curve| {
            integral_ln(
                &c.points
                    .iter()
                    .map(|p| [p[0], p[0] * p[1]])
                    .collect::<Vec<_>>(),
            )
        };
        let (m0, m_end, m_s) = (mean(&energy[0]), mean(&energy[4]), mean(&energy[5]));
        assert!((m0 - 1.0).abs() < 1e-3, "{m0}");
        assert!(
            (m_end - m_s).abs() < 0.06 * (m0 - m_s).abs(),
            "{m_end} {m_s}"
        );
        // f0 is P(φ)/(2π φ^½) at v0 = φ^½ (3.3).
        let (e, v) = (&energy[5].points[100], &panels[1].curves[5].points[100]);
        assert_eq!(v[0], e[0].sqrt());
        assert!((v[1] - e[1] / e[0] / (std::f64::consts::TAU * v[0])).abs() <= 1e-14 * v[1]);
    }

    #[test]
    fn no_relaxation_without_noise() {
        assert!(relaxation(0.9, 0.0, 1.0).is_err());
    }
}
