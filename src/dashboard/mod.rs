//! The interactive dashboard: sliders for ξ*, h, α and φ0, readouts, and the charts of a scene.
//!
//! The split follows the event-driven ratatui pattern:
//! - [`app`]: the state ([`App`]): parameters, focus, entry, overlays, theme, caches;
//! - [`update`]: pure functions from an [`update::Action`] to a state change (the slider
//!   coupling ξ* = κ(1−α²)/(4√2 h), the lock, clamping, typed entry), unit-tested without a terminal;
//! - [`input`]: terminal events (keys, mouse) to actions;
//! - [`model`]: what each chart needs from `hcs-model`, recomputed only when its inputs change;
//! - [`render`]: pure functions of the state and the cached data into a frame, one file per panel;
//! - [`scenes`]: the [`scenes::Scene`] enum; a scene owns its charts and their caches;
//! - [`terminal`]: raw mode, alternate screen, mouse capture, panic hook, the event loop;
//! - [`lifeline`]: signals and the loss of the terminal, which end or pause the loop from outside.

pub mod app;
pub mod gallery;
pub mod input;
pub mod lifeline;
pub mod model;
pub mod render;
pub mod save;
pub mod scenes;
pub mod start;
pub mod terminal;
pub mod update;

pub use app::App;

use clap::ValueEnum;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Which of ξ* and α stays fixed when h moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lock {
    #[default]
    Xi,
    Alpha,
}

/// How chart points are drawn. `Ascii` is pure 7-bit output (also for borders and labels).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum MarkerKind {
    #[default]
    Braille,
    Halfblock,
    Dot,
    Ascii,
}

/// `--color`: colour on a terminal unless NO_COLOR is set (`auto`), always, or never.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum ColorMode {
    #[default]
    Auto,
    Always,
    Never,
}

/// A terminal size `WxH` (for `hcs snapshot --size`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    pub width: u16,
    pub height: u16,
}

impl std::str::FromStr for Size {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (w, h) = s
            .split_once(['x', 'X'])
            .ok_or_else(|| format!("expected WxH such as 120x40, got {}", crate::term::quote(s)))?;
        let parse = |v: &str| {
            v.trim()
                .parse::<u16>()
                .ok()
                .filter(|&n| (1..=1000).contains(&n))
                .ok_or_else(|| format!("{} is not a size in 1..=1000", crate::term::quote(v)))
        };
        Ok(Self {
            width: parse(w)?,
            height: parse(h)?,
        })
    }
}

/// The dashboard's own flags (shared by `hcs` and `hcs snapshot`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct DashArgs {
    /// Colour theme: default, light, high-contrast, monochrome, or a user theme in
    /// CONFIG_DIR/themes/NAME.toml (CONFIG_DIR: $XDG_CONFIG_HOME/hcs if set, else the
    /// platform's, ~/.config/hcs on Linux).
    #[arg(long, value_name = "NAME")]
    pub theme: Option<String>,
    /// Chart markers; ascii (pure 7-bit) is chosen automatically when the locale is not UTF-8
    /// or TERM is linux or dumb.
    #[arg(long, value_enum)]
    pub marker: Option<MarkerKind>,
    /// Colour: auto (on a terminal, unless NO_COLOR is set), always, never.
    #[arg(long, value_enum, default_value_t = ColorMode::Auto)]
    pub color: ColorMode,
    /// Do not capture the mouse, so the terminal's own selection, copy and paste work.
    #[arg(long)]
    pub no_mouse: bool,
    /// Do not save the settings on exit.
    #[arg(long)]
    pub no_save: bool,
    /// Settings file to read and write instead of CONFIG_DIR/config.toml (/dev/null: none).
    #[arg(long, value_name = "PATH")]
    pub config: Option<PathBuf>,
}

/// `hcs snapshot`: the parameters, the dashboard flags and the size.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SnapshotArgs {
    #[command(flatten)]
    pub params: crate::args::ParamArgs,
    #[command(flatten)]
    pub dash: DashArgs,
    /// Size of the frame, WxH (default 120x40).
    #[arg(long, value_name = "WxH")]
    pub size: Option<Size>,
    /// The scene to draw, by its number key: 1 maximum entropy (default), 2 kinetic functions,
    /// 3 deterministic limit, 4 critical scaling, 5 distributions, 6 a figure, 7 Monte Carlo
    /// (waits for the simulation to finish, a few seconds).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(1..=7))]
    pub scene: Option<u8>,
    /// With --scene 6: the paper's figure to draw, 1-12 (default 1).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(1..=12))]
    pub figure: Option<u8>,
}

/// Whether to colour: `always`/`never` as given; `auto` colours when `tty` and the environment
/// allows it ([`crate::term::color_from_env`]: NO_COLOR unset or empty, TERM not `dumb`).
pub fn use_color(mode: ColorMode, tty: bool) -> bool {
    match mode {
        ColorMode::Always => true,
        ColorMode::Never => false,
        ColorMode::Auto => tty && crate::term::color_from_env(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(
            "120x40".parse::<Size>(),
            Ok(Size {
                width: 120,
                height: 40
            })
        );
        assert!("120".parse::<Size>().is_err());
        assert!("0x40".parse::<Size>().is_err());
    }
}
