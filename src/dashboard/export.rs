//! `hcs export --scene NAME`: the data of any dashboard scene at the given parameters, as CSV
//! or JSON, or its charts as an SVG figure (what `s` saves from the dashboard). It lives in the dashboard because a scene's
//! data are what the dashboard's scenes compute, headless.

use super::App;
use super::save::{SVG_SIZE, scene_data, svg};
use super::scenes::Scene;
use super::start::starting_knobs;
use crate::args::ParamArgs;
use crate::commands::figure::Format;
use crate::config::Settings;
use crate::error::Error;
use crate::figures::{self, table};
use crate::term::{MarkerKind, Size};
use crate::theme::Theme;
use clap::Args;

/// Arguments of `hcs export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    /// The scene: max-entropy, kinetic, deterministic, critical, distribution, simulation, dynamics, md,
    /// or fig1 … fig12.
    #[arg(long, value_name = "NAME")]
    pub(crate) scene: String,
    #[command(flatten)]
    pub(crate) params: ParamArgs,
    /// csv, json, or svg (a vector figure of the scene's charts).
    #[arg(long, value_enum)]
    pub(crate) format: Format,
    /// With --format svg: the figure's size in px, WxH (default 900x675).
    #[arg(long, value_name = "WxH")]
    pub(crate) size: Option<Size>,
    #[command(flatten)]
    pub(crate) framing: crate::commands::figure::Framing,
}

/// Every scene name `--scene` takes.
pub fn scene_names() -> Vec<String> {
    Scene::ALL
        .iter()
        .filter(|s| **s != Scene::Figure)
        .map(|s| s.title().to_string())
        .chain((1..=figures::COUNT).map(|n| format!("fig{n}")))
        .collect()
}

/// The scene and, for `figN`, the figure.
fn parse_scene(name: &str) -> Option<(Scene, Option<u8>)> {
    if let Some(n) = name.strip_prefix("fig") {
        let n: u8 = n.parse().ok()?;
        return (1..=figures::COUNT)
            .contains(&n)
            .then_some((Scene::Figure, Some(n)));
    }
    Scene::ALL
        .iter()
        .find(|s| **s != Scene::Figure && s.title() == name)
        .map(|&s| (s, None))
}

/// Runs `hcs export`.
///
/// # Errors
/// A usage [`Error`] for an unknown scene, parameters outside the model's domain, parameter
/// flags for a scene that runs its own ([`super::start::refuse_fixed`]), or `--size` or
/// `--bare` with a data format.
pub fn run(args: &ExportArgs) -> Result<String, Error> {
    if args.size.is_some() && args.format != Format::Svg {
        return Err(Error::usage(Size::NOT_FOR_DATA));
    }
    let framing = args.framing.check(args.format == Format::Svg)?;
    let (scene, figure) = parse_scene(&args.scene).ok_or_else(|| {
        Error::usage(format!(
            "--scene must be one of {}, got {}",
            scene_names().join(", "),
            crate::term::quote(&args.scene)
        ))
    })?;
    let (knobs, collision) = starting_knobs(&args.params.inputs(), &Settings::default())?;
    let mut app = App::new(
        knobs,
        collision,
        vec![Theme::builtin_default()],
        0,
        MarkerKind::Braille,
    );
    super::start::refuse_fixed(&app, scene, &args.params.inputs())?;
    app.headless();
    app.open_scene(scene, figure);
    app.poll_background(true);
    let data = scene_data(&app);
    Ok(match args.format {
        Format::Csv => table::csv(&data.scene, &data.panels),
        Format::Json => table::json(&data),
        Format::Svg => {
            let (w, h) = args
                .size
                .map_or(SVG_SIZE, |s| (u32::from(s.width), u32::from(s.height)));
            svg(&data, w, h, !framing.bare)
        }
    })
}
