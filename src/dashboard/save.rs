//! The current scene's data: for `s` (saved with its SVG figure next to a text snapshot, never
//! overwriting) and for `hcs export`.

use super::app::{App, Tone};
use super::render::Ctx;
use super::scenes::Scene;
use crate::chart::svg::Sheet;
use crate::figures::{Panel, table};
use crate::files::create_new;
use crate::real;
use serde::Serialize;
use std::io;
use std::path::{Path, PathBuf};

/// A scene's data: its name, the parameters it was drawn at, and its charts.
#[derive(Debug, Clone, Serialize)]
pub struct SceneData {
    pub scene: String,
    /// The knobs' ξ*, or for a scene with a run of its own the theory's ξ* of that run ((2.6)
    /// for the molecular dynamics).
    pub(crate) xi: f64,
    /// The ξ* a scene's own run has measured, when it has one (the molecular dynamics' Monte
    /// Carlo runs there).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) xi_measured: Option<f64>,
    pub(crate) h: f64,
    pub(crate) phi0: f64,
    /// δ = (ξ* − 1)/h^½ ([`hcs_model::maxent::delta`]: ±∞ at h = 0, undefined at the critical
    /// point).
    #[serde(serialize_with = "crate::real::json")]
    pub delta: f64,
    pub panels: Vec<Panel>,
}

/// The name of the current scene, as `hcs export --scene` takes it: the title in the title bar,
/// or `figN` for a figure opened from the gallery.
pub(crate) fn scene_name(app: &App) -> String {
    match app.scene {
        Scene::Figure => format!("fig{}", app.figure),
        s => s.title().to_string(),
    }
}

/// The current scene's data, as drawn.
pub fn scene_data(app: &App) -> SceneData {
    let theme = app.theme();
    let ctx = Ctx::of(app, &theme);
    // A scene with a run of its own is drawn at its run's parameters, not at the knobs.
    let (xi, h, phi0) = ctx
        .fixed
        .as_ref()
        .map_or((app.knobs.xi, app.knobs.h, app.knobs.phi0), |f| {
            (f.point.st.xi, f.point.st.h, f.phi0)
        });
    SceneData {
        scene: scene_name(app),
        xi,
        xi_measured: ctx.fixed.as_ref().and_then(|f| f.xi_measured),
        h,
        phi0,
        delta: hcs_model::maxent::delta(xi, h),
        panels: app.scene_view().data(&ctx),
    }
}

/// The scene's data as an SVG figure of `width` × `height` px: the scene's panels, titled by
/// the scene, with the parameters as the caption (those given as [`real::label`]s, those
/// computed or measured, δ and the measured ξ*, as [`real::readout`]s); the panels alone
/// unless `framed`.
pub fn svg(data: &SceneData, width: u32, height: u32, framed: bool) -> String {
    let xi = match data.xi_measured {
        Some(m) => format!(
            "the theory's ξ* = {} (measured {})",
            real::label(data.xi),
            real::readout(m, "∞")
        ),
        None => format!("ξ* = {}", real::label(data.xi)),
    };
    let caption = format!(
        "Scene {} at {xi}, h = {}, φ0 = {}, δ = {}.",
        data.scene,
        real::label(data.h),
        real::label(data.phi0),
        real::readout(data.delta, "∞")
    );
    crate::chart::svg::render(&Sheet {
        title: &format!("hcs: {}", data.scene),
        caption: &caption,
        framed,
        panels: &data.panels,
        width,
        height,
    })
}

/// The default size of a scene's SVG, px.
pub const SVG_SIZE: (u32, u32) = (900, 675);

/// Carries out [`super::update::Effect::Save`]: saves the current scene with a text snapshot
/// of the frame at the terminal's size (120×40 before one is known) into `app.save_dir` (the
/// working directory), and says where (or why not) in the status line.
pub fn save_scene(app: &mut App) {
    let (w, h) = if app.size.0 > 0 && app.size.1 > 0 {
        app.size
    } else {
        (120, 40)
    };
    let frame = crate::snapshot::plain(&super::render::frame(app, w, h));
    match save(app, &frame, &app.save_dir) {
        // The three share their stem: one name, as a shell would expand it, fits 80 columns.
        Ok([j, ..]) => app.say(
            format!("saved {}.{{json,svg,txt}}", j.with_extension("").display()),
            Tone::Info,
        ),
        Err(e) => app.say(format!("could not save: {e}"), Tone::Warning),
    }
}

/// How many numbers `save` tries before giving up.
const MAX_NUMBER: u32 = 9999;

/// Saves the current scene's data (JSON), its figure (SVG) and the text snapshot `frame` into
/// `dir` as `hcs-<scene>-NNN.json`, `.svg` and `.txt`, NNN the first number for which none
/// exists. Existing files are never touched, and a name appears only with its complete file
/// ([`create_new`]): a failed save (a full disk) leaves nothing behind. Returns the paths
/// (.json, .svg, .txt).
///
/// # Errors
/// An I/O error other than an existing file, or all numbers up to 9999 taken.
pub fn save(app: &App, frame: &str, dir: &Path) -> io::Result<[PathBuf; 3]> {
    let name = scene_name(app);
    let data = scene_data(app);
    let json = table::json(&data);
    let svg = svg(&data, SVG_SIZE.0, SVG_SIZE.1, true);
    let files = [
        ("json", json.as_bytes()),
        ("svg", svg.as_bytes()),
        ("txt", frame.as_bytes()),
    ];
    'numbers: for n in 1..=MAX_NUMBER {
        let stem = format!("hcs-{name}-{n:03}");
        let paths = files.map(|(ext, _)| dir.join(format!("{stem}.{ext}")));
        for (i, (path, (_, bytes))) in paths.iter().zip(&files).enumerate() {
            if let Err(e) = create_new(path, bytes) {
                // The files before this one are ours (just created): take them back.
                for made in &paths[..i] {
                    std::fs::remove_file(made)?;
                }
                if e.kind() == io::ErrorKind::AlreadyExists {
                    continue 'numbers;
                }
                return Err(e);
            }
        }
        return Ok(paths);
    }
    Err(io::Error::other(format!(
        "hcs-{name}-001 … {MAX_NUMBER} all exist"
    )))
}
