//! The interactive dashboard: sliders for ξ*, h, α and φ0, readouts, and the charts of a scene.
//!
//! The split follows the event-driven ratatui pattern:
//! - [`app`]: the state ([`App`]): parameters, focus, entry, overlays, theme, caches;
//! - [`control`]: the table of the controls (domain, slider, scale, steps, format);
//! - [`update`]: pure functions from an [`update::Action`] to a state change (the slider
//!   coupling ξ* = κ(1−α²)/(4√2 h), the lock, clamping, typed entry) and the
//!   [`update::Effect`] (save, quit, suspend) the event loop carries out, unit-tested without a
//!   terminal;
//! - [`input`]: terminal events (keys, mouse) to actions;
//! - [`keymap`]: the table of the keys (modes, actions, help and hint words);
//! - [`memo`]: what each chart needs from `hcs-model`, recomputed only when its inputs change;
//! - [`render`]: pure functions of the state and the cached data into a frame, one file per panel;
//! - [`scenes`]: the [`scenes::Scene`] enum; a scene owns its charts and their caches;
//! - [`terminal`]: raw mode, alternate screen, mouse capture, panic hook, the event loop (which
//!   carries out the effects);
//! - [`job`]: background work on its own thread (the Fokker–Planck and Monte Carlo runs), polled;
//! - [`lifeline`]: signals and the loss of the terminal, which end or pause the loop from outside;
//! - [`pacing`]: a round trip to the terminal after each frame, so that one frame at a time is
//!   on its way.

pub mod app;
pub mod control;
pub mod demo;
pub mod export;
pub mod gallery;
pub mod input;
pub(crate) mod job;
pub mod keymap;
pub(crate) mod lifeline;
pub mod memo;
mod pacing;
pub mod render;
pub mod save;
pub mod scenes;
pub mod start;
pub(crate) mod terminal;
pub mod update;

pub use crate::config::Lock;
pub use crate::term::{ColorMode, MarkerKind, Size, use_color};
pub use app::App;

use std::path::PathBuf;

/// The dashboard's own flags (shared by `hcs` and `hcs snapshot`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct DashArgs {
    /// Colour theme: auto (the default: light on a light terminal background, else default),
    /// default, light, high-contrast, monochrome, or a user theme in
    /// CONFIG_DIR/themes/NAME.toml (CONFIG_DIR: $XDG_CONFIG_HOME/hcs if set, else the
    /// platform's, ~/.config/hcs on Linux).
    #[arg(long, value_name = "NAME")]
    pub(crate) theme: Option<String>,
    #[command(flatten)]
    pub(crate) drawing: crate::term::Drawing,
    /// Do not capture the mouse, so the terminal's own selection, copy and paste work.
    #[arg(long)]
    pub(crate) no_mouse: bool,
    /// Do not save the settings on exit.
    #[arg(long)]
    pub(crate) no_save: bool,
    /// Settings file to read and write instead of CONFIG_DIR/config.toml (/dev/null: none).
    #[arg(long, value_name = "PATH")]
    pub(crate) config: Option<PathBuf>,
}

/// `hcs snapshot`: the parameters, the dashboard flags and the size.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SnapshotArgs {
    #[command(flatten)]
    pub(crate) params: crate::args::ParamArgs,
    #[command(flatten)]
    pub(crate) dash: DashArgs,
    /// Size of the frame, WxH (default 120x40).
    #[arg(long, value_name = "WxH")]
    pub(crate) size: Option<Size>,
    /// The scene to draw, by its number key: 1 maximum entropy (default), 2 kinetic functions,
    /// 3 deterministic limit, 4 critical scaling, 5 distributions, 6 a figure, 7 Monte Carlo,
    /// 8 its dynamics, 9 the molecular dynamics (7, 8 and 9 wait for their simulations to
    /// finish, a few seconds).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = scene_number)]
    pub(crate) scene: Option<u8>,
    /// With --scene 6: the paper's figure to draw, 1-12 (default 1).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = crate::commands::figure::figure_number)]
    pub(crate) figure: Option<u8>,
}

/// `hcs demo`: the field of the sweep, the interval, looping, and the dashboard flags.
#[derive(Debug, Clone, clap::Args)]
pub struct DemoArgs {
    /// Field h ∈ [0, 1) of the sweep (default 1e-2).
    #[arg(long, value_name = "H", allow_negative_numbers = true, value_parser = crate::args::number_in(hcs_model::params::H_DOMAIN.allowed))]
    pub(crate) h: Option<f64>,
    /// Seconds between the figures of the tour, in [1, 3600]; the sweep takes a step every
    /// 1/32 of it (default 8).
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = demo_interval)]
    pub(crate) interval: Option<f64>,
    /// Start again after the last figure, forever (a kiosk).
    #[arg(long = "loop")]
    pub(crate) looping: bool,
    #[command(flatten)]
    pub(crate) dash: DashArgs,
}

/// Parses `--scene` of `hcs snapshot`: a scene's number key, 1 ..= the number of scenes, as any
/// count is read ([`crate::args::count_in`]).
fn scene_number(text: &str) -> Result<u8, String> {
    let scenes = scenes::Scene::ALL.len() as u64;
    crate::args::count_in(text, 1, scenes, "a scene, by its number key")
}

/// Parses `--interval`: a number of seconds in [`demo::INTERVAL_RANGE`].
fn demo_interval(text: &str) -> Result<f64, String> {
    let (lo, hi) = demo::INTERVAL_RANGE;
    let range = || format!("in [{lo}, {hi}] seconds");
    let s = crate::args::number(text).map_err(|why| format!("{why}; it must be {}", range()))?;
    if (lo..=hi).contains(&s) {
        Ok(s)
    } else {
        Err(format!("must be {}", range()))
    }
}
