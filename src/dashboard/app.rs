//! The dashboard state: the parameters under the user's hands and everything on screen.

pub use super::control::Control;
use super::memo::Shared;
use super::scenes::{Scene, SceneView};
use super::{Lock, MarkerKind};
use crate::theme::Theme;
use hcs_model::params::Collision;

/// The parameters the dashboard moves. ξ* and α are tied by ξ* = κ(1−α²)/(4√2 h) (2.6);
/// `alpha` is `None` when no α ∈ [0, 1] gives this ξ* at this h ("α unreachable").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knobs {
    pub xi: f64,
    pub h: f64,
    pub alpha: Option<f64>,
    /// Initial value φ(0) of the relaxation (2.7).
    pub phi0: f64,
    pub lock: Lock,
}

/// How serious a status message is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tone {
    Info,
    Warning,
}

/// An exact value being typed for a control.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub(crate) control: Control,
    pub(crate) text: String,
}

/// A named starting point (the paper's Figs. 1, 3 and 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    pub name: &'static str,
    pub(crate) xi: Option<f64>,
    pub(crate) alpha: Option<f64>,
    pub(crate) h: f64,
}

/// The presets `p` cycles through: ξ* = 0.9, 1, 1.1 at h = 10⁻² and 10⁻³ (Figs. 1, 7), and
/// α = 0.95, 0.99, 1 at h = 10⁻² (Fig. 3, with the α lock).
pub const PRESETS: [Preset; 9] = {
    const fn xi(name: &'static str, xi: f64, h: f64) -> Preset {
        Preset {
            name,
            xi: Some(xi),
            alpha: None,
            h,
        }
    }
    const fn alpha(name: &'static str, alpha: f64) -> Preset {
        Preset {
            name,
            xi: None,
            alpha: Some(alpha),
            h: 1e-2,
        }
    }
    [
        xi("xi=0.9 h=1e-2", 0.9, 1e-2),
        xi("xi=1 h=1e-2", 1.0, 1e-2),
        xi("xi=1.1 h=1e-2", 1.1, 1e-2),
        xi("xi=0.9 h=1e-3", 0.9, 1e-3),
        xi("xi=1 h=1e-3", 1.0, 1e-3),
        xi("xi=1.1 h=1e-3", 1.1, 1e-3),
        alpha("alpha=0.95 h=1e-2", 0.95),
        alpha("alpha=0.99 h=1e-2", 0.99),
        alpha("alpha=1 h=1e-2", 1.0),
    ]
};

/// Everything the dashboard shows and remembers.
pub struct App {
    pub knobs: Knobs,
    /// Where `r` goes back to: the starting point of this run.
    pub(crate) start: Knobs,
    pub(crate) collision: Collision,
    pub focus: Control,
    pub entry: Option<Entry>,
    pub help: bool,
    pub message: Option<(String, Tone)>,
    /// The preset last chosen with `p` (cleared by any other change).
    pub preset: Option<usize>,
    /// Themes `t` cycles through, loaded at start, and the index of the current one.
    pub(crate) themes: Vec<Theme>,
    pub theme_index: usize,
    /// The theme was chosen from the terminal's background (`auto`) and not changed since.
    pub(crate) auto_theme: bool,
    /// False for `--color never`/NO_COLOR: every colour is the terminal default.
    pub color: bool,
    pub(crate) marker: MarkerKind,
    /// Show 1/τ* instead of τ* (Fig. 7).
    pub(crate) inverse_tau: bool,
    /// Each scene's first chart shown when the window holds fewer than all of them (`c`
    /// pages); in presentation mode, the chart shown ([`App::chart_page`]). A scene keeps its
    /// own: leaving one and coming back finds it as it was, another starts at its own.
    chart_pages: [usize; Scene::ALL.len()],
    /// Presentation mode (`z`): one chart over the whole window.
    pub present: bool,
    pub scene: Scene,
    pub scenes: Vec<Box<dyn SceneView>>,
    /// Shared model quantities (φ_s and what derives from it), once per step.
    pub shared: Shared,
    /// The terminal's size, from [`super::update::Action::Resize`] (for mouse hit tests and
    /// the saved text snapshot; (0, 0) until known).
    pub size: (u16, u16),
    /// The control a mouse drag holds.
    pub(crate) dragging: Option<Control>,
    /// The figure the figure scene shows (1 … 12), chosen in the gallery.
    pub figure: u8,
    /// Where `s` saves (the working directory unless a test says otherwise).
    pub save_dir: std::path::PathBuf,
    /// The gallery or tour (`g`, `T`) when open.
    pub gallery: Option<super::gallery::Gallery>,
    /// `hcs demo`: the sweep and tour that run by themselves.
    pub demo: Option<super::demo::Demo>,
}

impl App {
    /// A dashboard at `knobs` with the given themes (at least one) and marker.
    pub fn new(
        knobs: Knobs,
        collision: Collision,
        themes: Vec<Theme>,
        theme_index: usize,
        marker: MarkerKind,
    ) -> Self {
        let themes = if themes.is_empty() {
            vec![Theme::builtin_default()]
        } else {
            themes
        };
        let mut app = Self {
            knobs,
            start: knobs,
            collision,
            focus: Control::Xi,
            entry: None,
            help: false,
            message: None,
            preset: None,
            theme_index: theme_index.min(themes.len() - 1),
            themes,
            auto_theme: false,
            color: true,
            marker,
            inverse_tau: false,
            chart_pages: [0; Scene::ALL.len()],
            present: false,
            scene: Scene::ALL[0],
            scenes: Scene::ALL.iter().map(|s| s.build()).collect(),
            shared: Shared::default(),
            size: (0, 0),
            dragging: None,
            figure: 1,
            save_dir: std::path::PathBuf::from("."),
            gallery: None,
            demo: None,
        };
        app.refresh();
        app
    }

    /// The theme in use (colours stripped when colour is off).
    pub fn theme(&self) -> Theme {
        let t = &self.themes[self.theme_index];
        if self.color {
            t.clone()
        } else {
            t.without_color()
        }
    }

    /// The view of the current scene.
    pub fn scene_view(&self) -> &dyn SceneView {
        self.scenes[self.scene.index()].as_ref()
    }

    /// Recomputes what the current parameters changed: the shared quantities, then the
    /// current scene's charts (each checks its own inputs); the other scenes stop their
    /// background work ([`SceneView::hide`]). Cheap when nothing changed.
    pub fn refresh(&mut self) {
        self.shared.refresh(&self.knobs);
        let i = self.scene.index();
        for (j, scene) in self.scenes.iter_mut().enumerate() {
            if j != i {
                scene.hide();
            }
        }
        self.scenes[i].refresh(&self.knobs, &self.shared);
    }

    /// Takes in the current scene's finished background work (`wait`: blocks until done);
    /// returns whether a redraw is needed.
    pub fn poll_background(&mut self, wait: bool) -> bool {
        let i = self.scene.index();
        self.scenes[i].poll(wait)
    }

    /// Bounds every scene's background work for a headless frame, which waits for it (see
    /// [`SceneView::headless`]); call before opening the scene to draw.
    pub fn headless(&mut self) {
        for scene in &mut self.scenes {
            scene.headless();
        }
    }

    /// Switches to `scene`; for the figure scene, to Fig. `figure` when given.
    pub fn open_scene(&mut self, scene: Scene, figure: Option<u8>) {
        if let Some(n) = figure {
            self.figure = n;
            self.scenes[Scene::Figure.index()].select(n);
        }
        self.scene = scene;
        self.refresh();
    }

    /// The current scene's chart page ([`App::chart_pages`]).
    pub fn chart_page(&self) -> usize {
        self.chart_pages[self.scene.index()]
    }

    /// The current scene's chart page, to turn (`c`) or reset.
    pub(crate) fn chart_page_mut(&mut self) -> &mut usize {
        &mut self.chart_pages[self.scene.index()]
    }

    /// Turns the current scene's chart page (`c`).
    pub(crate) fn next_charts(&mut self) {
        let page = self.chart_page_mut();
        *page = page.wrapping_add(1);
    }

    /// Sets a status message.
    pub(crate) fn say(&mut self, text: impl Into<String>, tone: Tone) {
        self.message = Some((text.into(), tone));
    }
}
