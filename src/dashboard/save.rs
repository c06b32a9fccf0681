//! The current scene's data: for `s` (saved next to a text snapshot, never overwriting) and for
//! `hcs export`.

use super::app::App;
use super::render::Ctx;
use super::scenes::Scene;
use crate::figures::{Live, Panel, table};
use crate::files::create_new;
use serde::Serialize;
use std::io;
use std::path::{Path, PathBuf};

/// A scene's data: its name, the parameters it was drawn at, and its charts.
#[derive(Debug, Clone, Serialize)]
pub struct SceneData {
    pub scene: String,
    pub xi: f64,
    pub h: f64,
    pub phi0: f64,
    /// δ = (ξ* − 1)/h^½ (JSON: "inf"/"-inf" at h = 0 off the critical point).
    #[serde(serialize_with = "finite_or_text")]
    pub delta: f64,
    pub panels: Vec<Panel>,
}

fn finite_or_text<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_str(&table::number(*v))
    }
}

/// The name of the current scene, as `hcs export --scene` takes it: the title in the title bar,
/// or `figN` for a figure opened from the gallery.
pub fn scene_name(app: &App) -> String {
    match app.scene {
        Scene::Figure => format!("fig{}", app.figure),
        s => s.title().to_string(),
    }
}

/// The current scene's data, as drawn.
pub fn scene_data(app: &App) -> SceneData {
    let theme = app.theme();
    let ctx = Ctx::of(app, &theme);
    let k = &app.knobs;
    SceneData {
        scene: scene_name(app),
        xi: k.xi,
        h: k.h,
        phi0: k.phi0,
        delta: Live {
            xi: k.xi,
            h: k.h,
            phi0: k.phi0,
        }
        .delta(),
        panels: app.scene_view().data(&ctx),
    }
}

/// How many numbers `save` tries before giving up.
const MAX_NUMBER: u32 = 9999;

/// Saves the current scene's data (JSON) and the text snapshot `frame` into `dir` as
/// `hcs-<scene>-NNN.json` and `.txt`, NNN the first number for which neither exists. Existing
/// files are never touched, and a name appears only with its complete file
/// ([`create_new`]): a failed save (a full disk) leaves nothing behind. Returns the two paths.
///
/// # Errors
/// An I/O error other than an existing file, or all numbers up to 9999 taken.
pub fn save(app: &App, frame: &str, dir: &Path) -> io::Result<(PathBuf, PathBuf)> {
    let name = scene_name(app);
    let json = table::json(&scene_data(app));
    for n in 1..=MAX_NUMBER {
        let stem = format!("hcs-{name}-{n:03}");
        let (j, t) = (
            dir.join(format!("{stem}.json")),
            dir.join(format!("{stem}.txt")),
        );
        match create_new(&j, json.as_bytes()) {
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            other => other?,
        }
        match create_new(&t, frame.as_bytes()) {
            Ok(()) => return Ok((j, t)),
            Err(e) => {
                // The .json is ours (just created): take it back, then try the next number.
                std::fs::remove_file(&j)?;
                if e.kind() != io::ErrorKind::AlreadyExists {
                    return Err(e);
                }
            }
        }
    }
    Err(io::Error::other(format!(
        "hcs-{name}-001 … {MAX_NUMBER} all exist"
    )))
}
