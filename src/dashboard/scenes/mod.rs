//! Scenes: what the chart area shows. The parameter panel, readouts and status line are
//! common (a scene that runs parameters of its own says what in [`SceneView::fixed`], and they
//! show that); a scene owns its charts and their caches.
//!
//! Adding a scene is one new file implementing [`SceneView`] plus one arm of [`Scene`] (the
//! variant, listed in [`Scene::ALL`], built in [`Scene::build`]); the number keys select
//! scenes in the order of [`Scene::ALL`].

pub mod distribution;
pub mod dynamics;
pub mod figures;
pub(crate) mod max_entropy;
pub mod md;
pub mod simulation;

use super::app::Knobs;
use super::memo::{Current, Shared};
use super::render::Ctx;
use super::render::readouts::Readout;
pub use crate::chart::grid::{MIN_CHART, grid};
use hcs_model::params::Collision;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

/// What a scene does: recompute what changed, draw from its caches.
pub trait SceneView {
    /// Brings the scene's cached data up to date with `knobs` (each chart checks its own
    /// inputs; nothing is recomputed when they did not change).
    fn refresh(&mut self, knobs: &Knobs, shared: &Shared);
    /// Draws the scene into `area` from its caches; `page` picks which charts show first when
    /// the area holds fewer than all of them. By default: the panels of [`SceneView::data`].
    fn render(&self, area: Rect, buf: &mut Buffer, ctx: &Ctx, page: usize) {
        let panels = self.data(ctx);
        let list: Vec<&crate::figures::Panel> = panels.iter().collect();
        crate::chart::text::panels(&list, area, buf, &ctx.look(), page);
    }
    /// How many charts the scene has (the grid pages through them).
    fn charts(&self) -> usize;
    /// How many times each chart's data has been computed, by chart name.
    fn computes(&self) -> Vec<(&'static str, u64)>;
    /// The data of the scene's charts (for `s` and `hcs export`), as drawn for `ctx`.
    fn data(&self, ctx: &Ctx) -> Vec<crate::figures::Panel>;
    /// For a scene that shows one figure of the gallery: show Fig. `figure` instead.
    fn select(&mut self, _figure: u8) {}
    /// For a scene that runs parameters of its own, not the knobs: what it runs (the parameter
    /// panel, the readouts and the exported parameters show it, and the keys that move the
    /// knobs say they do not act). By default `None`: the scene follows the knobs.
    fn fixed(&self) -> Option<Fixed> {
        None
    }
    /// The scene's Monte Carlo runs, if it has any: the background work of the defaults of
    /// [`SceneView::hide`], [`SceneView::headless`] and [`SceneView::poll`].
    fn runs(&mut self) -> Option<&mut simulation::Runs> {
        None
    }
    /// How far the scene's background runs are: blocks received and asked for, while any runs.
    fn progress(&self) -> Option<(usize, usize)> {
        None
    }
    /// Called on every refresh while another scene is shown: stop background work (a scene
    /// with none has nothing to do).
    fn hide(&mut self) {
        if let Some(runs) = self.runs() {
            runs.hide();
        }
    }
    /// Bounds the background work for a headless frame (`hcs snapshot`, `hcs export`), which
    /// waits for it; called before the scene is first refreshed. A scene with no background
    /// work has nothing to do.
    fn headless(&mut self) {
        if let Some(runs) = self.runs() {
            runs.headless();
        }
    }
    /// True while the scene changes by itself (a simulation shown as it runs): the loop then
    /// polls it for a new frame [`LIVE_FRAMES`] times a second.
    fn live(&self) -> bool {
        false
    }
    /// Takes in what a background computation finished (`wait`: blocks until it has);
    /// returns whether anything changed (a redraw is needed).
    fn poll(&mut self, wait: bool) -> bool {
        self.runs().is_some_and(|runs| runs.poll(wait))
    }
}

/// What a scene with a run of its own runs ([`SceneView::fixed`]), as drawn in place of the
/// knobs. Names and values are written in Unicode; the panels transliterate them in ASCII mode.
#[derive(Debug, Clone)]
pub struct Fixed {
    /// The parameter panel's title.
    pub(crate) title: &'static str,
    /// The run's parameters, as (name, value): the parameter panel's rows.
    pub(crate) params: Vec<(String, String)>,
    /// The theory at the run's (ξ*, h), its collision rule and the run's start φ0.
    pub(crate) point: Current,
    pub(crate) collision: Collision,
    pub(crate) phi0: f64,
    /// The readouts of the theory at `point` to show, in order, before `measured`.
    pub(crate) theory: &'static [Readout],
    /// What the run has measured so far, as (name, value).
    pub(crate) measured: Vec<(String, String)>,
    /// The ξ* the run has measured, once it has one (`point` is at the theory's).
    pub(crate) xi_measured: Option<f64>,
}

/// Frames a second of a live scene ([`SceneView::live`]).
pub(crate) const LIVE_FRAMES: u32 = 10;

/// The scenes, selected with the number keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scene {
    /// The maximum-entropy theory (Sec. II) and diffusion (Sec. IV): four live charts.
    MaxEntropy,
    /// Friction and noise γ*, n1*, n2* and B(φ) (Figs. 8, 10).
    Kinetic,
    /// The deterministic limit φ_0s(ξ*) beside ξ*² − 1 (Fig. 9).
    Deterministic,
    /// Critical scaling η̄_s(δ), Δη_s(δ) beside δ + (δ² + 2)^½ (Fig. 11).
    Critical,
    /// The stationary distribution P*_s(x) at the current δ (Fig. 12).
    Distribution,
    /// One figure of the paper, opened from the gallery (`g`).
    Figure,
    /// Monte Carlo against the theories at the current h.
    Simulation,
    /// The Monte Carlo's relaxation rate and diffusion against the theories.
    Dynamics,
    /// The molecular dynamics of the fluid and its impurity, live.
    MolecularDynamics,
}

impl Scene {
    /// Every scene, in number-key order.
    pub const ALL: [Scene; 9] = [
        Scene::MaxEntropy,
        Scene::Kinetic,
        Scene::Deterministic,
        Scene::Critical,
        Scene::Distribution,
        Scene::Figure,
        Scene::Simulation,
        Scene::Dynamics,
        Scene::MolecularDynamics,
    ];

    /// Position in [`Scene::ALL`] (its number key minus one).
    pub fn index(self) -> usize {
        Self::ALL.iter().position(|&s| s == self).unwrap_or(0)
    }

    /// The name in the title bar.
    pub fn title(self) -> &'static str {
        match self {
            Scene::MaxEntropy => "max-entropy",
            Scene::Kinetic => "kinetic",
            Scene::Deterministic => "deterministic",
            Scene::Critical => "critical",
            Scene::Distribution => "distribution",
            Scene::Figure => "figure",
            Scene::Simulation => "simulation",
            Scene::Dynamics => "dynamics",
            Scene::MolecularDynamics => "md",
        }
    }

    /// A fresh view of this scene.
    pub(crate) fn build(self) -> Box<dyn SceneView> {
        match self {
            Scene::MaxEntropy => Box::new(max_entropy::MaxEntropy::default()),
            Scene::Kinetic => Box::new(figures::FigureScene::new(&[8, 10])),
            Scene::Deterministic => Box::new(figures::FigureScene::new(&[9])),
            Scene::Critical => Box::new(figures::FigureScene::new(&[11])),
            Scene::Distribution => Box::new(distribution::Distribution::default()),
            Scene::Figure => Box::new(figures::FigureScene::new(&[1])),
            Scene::Simulation => Box::new(simulation::Simulation::default()),
            Scene::Dynamics => Box::new(dynamics::Dynamics::default()),
            Scene::MolecularDynamics => Box::new(md::MolecularDynamics::default()),
        }
    }
}

/// When only some of `n` charts fit in `area` (as [`crate::chart::text::panels`] draws them:
/// all by the layout where they fit, else a page of the grid): the text saying which page shows
/// and that `c` shows the next (for the title bar).
pub(crate) fn page_hint(area: Rect, n: usize, page: usize) -> Option<String> {
    if crate::chart::grid::layout(area, n).is_some() {
        return None;
    }
    let shown = grid(area, n, page);
    let first = shown.first()?.0;
    (shown.len() < n).then(|| {
        format!(
            " c: charts {}/{} ",
            first / shown.len() + 1,
            n.div_ceil(shown.len())
        )
    })
}
