//! Starting the dashboard (or its snapshot) from the command line: the starting point from the
//! parameter flags and the saved settings, the themes, the marker, colour; saving on exit.

use super::app::{App, Knobs, Tone};
use super::scenes::Scene;
use super::{DashArgs, Lock, MarkerKind, Size, use_color};
use crate::background::Shade;
use crate::config::{Opened, Origin, Settings, Store, config_dir};
use crate::error::Error;
use crate::theme::{AUTO, Theme};
use hcs_model::params::Inputs;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

/// Where no flag or saved setting says otherwise: the paper's ξ* = 0.9 at h = 10⁻² (Fig. 1).
const DEFAULT_XI: f64 = 0.9;
const DEFAULT_H: f64 = 1e-2;
const DEFAULT_PHI0: f64 = 1.0;
/// Size of a snapshot when none is given and stdout is not a terminal.
pub(crate) const DEFAULT_SNAPSHOT: Size = Size {
    width: 120,
    height: 40,
};

/// The config file: `--config PATH`, else `<config dir>/config.toml`.
fn config_path(args: &DashArgs) -> Option<(PathBuf, Origin)> {
    match &args.config {
        Some(p) => Some((p.clone(), Origin::Flag)),
        None => config_dir().map(|d| (d.join("config.toml"), Origin::Default)),
    }
}

/// The saved settings (see [`Store::open`]); `set_aside` for the dashboard, which saves.
///
/// # Errors
/// A usage [`Error`] naming `--config` when it is not a settings file.
fn open_settings(args: &DashArgs, set_aside: bool) -> Result<Opened, Error> {
    match config_path(args) {
        Some((p, origin)) => Store::open(p, origin, set_aside).map_err(Error::usage),
        None => Ok(Opened {
            settings: Settings::default(),
            store: None,
            warnings: vec!["no config directory; settings are not saved".into()],
        }),
    }
}

/// The starting knobs: parameter flags first, then the saved settings, then the defaults.
///
/// # Errors
/// A usage [`Error`] naming the flag when the parameters are out of the model's domain.
pub(crate) fn starting_knobs(
    inputs: &Inputs,
    saved: &Settings,
) -> Result<(Knobs, hcs_model::params::Collision), Error> {
    let mut i = *inputs;
    let flag_xi = i.xi.is_some() || i.alpha.is_some();
    if !flag_xi {
        i.xi = Some(saved.xi.unwrap_or(DEFAULT_XI));
    }
    if i.h.is_none() && i.mass_ratio.is_none() {
        i.h = Some(saved.h.unwrap_or(DEFAULT_H));
    }
    let r = i.resolve()?;
    let (xi, h) = (r.params.xi(), r.params.h());
    let lock = if flag_xi {
        if inputs.alpha.is_some() {
            Lock::Alpha
        } else {
            Lock::Xi
        }
    } else {
        saved.lock.unwrap_or_default()
    };
    let alpha = r.alpha.or_else(|| r.collision.alpha_from_xi(xi, h));
    let knobs = Knobs {
        xi,
        h,
        alpha,
        phi0: saved.phi0.unwrap_or(DEFAULT_PHI0),
        lock: if alpha.is_none() { Lock::Xi } else { lock },
    };
    Ok((knobs, r.collision))
}

/// Refuses parameter flags for a headless frame of `scene` when that scene runs parameters of
/// its own ([`super::scenes::SceneView::fixed`]: the molecular dynamics), which they would not
/// move.
///
/// # Errors
/// A usage [`Error`] naming the flags given.
pub(crate) fn refuse_fixed(app: &App, scene: Scene, inputs: &Inputs) -> Result<(), Error> {
    let flags = crate::args::given(inputs);
    if flags.is_empty() || app.scenes[scene.index()].fixed().is_none() {
        return Ok(());
    }
    Err(Error::usage(format!(
        "{}: the {} scene runs its own fixed parameters; the parameter flags act on the other scenes",
        flags.join(", "),
        scene.title()
    )))
}

/// The themes available, and which one to start with.
struct Themes {
    themes: Vec<Theme>,
    index: usize,
    /// The theme was chosen by [`AUTO`] (and is saved as `auto`).
    auto: bool,
    /// Messages of the themes that failed.
    msgs: Vec<String>,
}

/// Every theme available, the index of the one asked for (the flag, else the saved one, else
/// [`AUTO`]: `light` on a light terminal background, else `default`; the terminal is asked only
/// when `tty`), and the messages of any that failed. A saved theme that is missing or broken,
/// and a flag's theme that is broken, are reported and the default theme is used.
///
/// # Errors
/// A usage [`Error`] naming `--theme` when the flag names no theme at all (neither [`AUTO`], a
/// builtin nor a user theme's file), with the names there are.
fn themes(asked: Option<&str>, saved: Option<&str>, tty: bool) -> Result<Themes, Error> {
    let dir = config_dir().map(|d| d.join("themes"));
    let available = Theme::available(dir.as_deref());
    if let Some(name) = asked
        && name != AUTO
        && !available.iter().any(|n| n == name)
    {
        return Err(Error::usage(format!(
            "--theme {}: {}",
            crate::term::quote(name),
            Theme::unknown(dir.as_deref())
        )));
    }
    let mut want = asked.or(saved).unwrap_or(AUTO);
    let auto = want == AUTO;
    if auto {
        want = match tty.then(crate::background::detect) {
            Some(Shade::Light) => "light",
            _ => "default",
        };
    }
    let fallback = "; using the default theme";
    let mut msgs = Vec::new();
    let mut themes = Vec::new();
    for name in &available {
        match Theme::load(name, dir.as_deref()) {
            Ok(t) => themes.push(t),
            // A broken user file that shadows a builtin leaves the builtin in its place.
            Err(e) if let Ok(builtin) = Theme::load(name, None) => {
                msgs.push(format!("{e}; using the builtin {name}"));
                themes.push(builtin);
            }
            // One message a broken theme: the one asked for says what is used instead.
            Err(e) if name == want => msgs.push(format!("{e}{fallback}")),
            Err(e) => msgs.push(format!("{e}; skipped")),
        }
    }
    let index = themes
        .iter()
        .position(|t| t.name == want)
        .unwrap_or_else(|| {
            if !available.iter().any(|n| n == want) {
                match Theme::load(want, dir.as_deref()) {
                    Err(e) => msgs.push(format!("{e}{fallback}")),
                    Ok(_) => msgs.push(format!("theme {want} is not available{fallback}")),
                }
            }
            0
        });
    Ok(Themes {
        themes,
        index,
        auto,
        msgs,
    })
}

/// The marker: the flag, else ASCII when the terminal or locale needs it, else the saved one.
fn marker(args: &DashArgs, saved: &Settings) -> MarkerKind {
    args.drawing.marker_or(saved.marker.unwrap_or_default())
}

/// An [`App`] for the given flags and settings, with the messages to show.
fn build(
    inputs: &Inputs,
    args: &DashArgs,
    saved: &Settings,
    tty: bool,
) -> Result<(App, Vec<String>), Error> {
    let (knobs, collision) = starting_knobs(inputs, saved)?;
    if let Some(name) = &args.theme {
        crate::theme::check_name(name).map_err(|why| Error::usage(format!("--theme: {why}")))?;
    }
    let Themes {
        themes,
        index,
        auto,
        msgs,
    } = themes(args.theme.as_deref(), saved.theme.as_deref(), tty)?;
    let mut app = App::new(knobs, collision, themes, index, marker(args, saved));
    app.auto_theme = auto;
    app.color = use_color(args.drawing.color, tty);
    app.inverse_tau = saved.inverse_tau.unwrap_or(false);
    Ok((app, msgs))
}

/// What is saved on exit.
fn settings_of(app: &App) -> Settings {
    let k = &app.knobs;
    Settings {
        xi: Some(k.xi),
        h: Some(k.h),
        alpha: k.alpha,
        phi0: Some(k.phi0),
        lock: Some(k.lock),
        theme: Some(if app.auto_theme {
            AUTO.to_string()
        } else {
            app.themes[app.theme_index].name.clone()
        }),
        marker: Some(app.marker),
        inverse_tau: Some(app.inverse_tau),
    }
}

/// `hcs snapshot` (and plain `hcs` when stdout is not a terminal): prints the frame.
///
/// # Errors
/// A usage [`Error`] for parameters outside the model's domain, a `--theme` that names no
/// theme, or parameter flags for a scene that runs its own ([`refuse_fixed`]).
pub fn snapshot(
    inputs: &Inputs,
    args: &DashArgs,
    size: Option<Size>,
    scene: Option<(Scene, Option<u8>)>,
) -> Result<String, Error> {
    let Opened {
        settings: saved,
        warnings,
        ..
    } = open_settings(args, false)?;
    let tty = std::io::stdout().is_terminal();
    let (mut app, msgs) = build(inputs, args, &saved, tty)?;
    if let Some((scene, _)) = scene {
        refuse_fixed(&app, scene, inputs)?;
    }
    for m in warnings.into_iter().chain(msgs) {
        crate::term::warning(&m);
    }
    if let Some((scene, figure)) = scene {
        app.headless();
        app.open_scene(scene, figure);
        // A frame, not a moment: background work (the Monte Carlo) is waited for.
        app.poll_background(true);
    }
    let size = size.unwrap_or(DEFAULT_SNAPSHOT);
    let buf = crate::dashboard::render::frame(&app, size.width, size.height);
    Ok(if app.color {
        crate::snapshot::ansi(&buf)
    } else {
        crate::snapshot::plain(&buf)
    })
}

/// Plain `hcs` on a terminal: runs the dashboard, saves the settings on the way out, and
/// returns the exit status: 0 when the user quit, 128 + the signal's number when one ended it
/// (129 for a lost terminal).
///
/// # Errors
/// An [`Error`]: exit code 2 for bad parameters, 1 for a terminal I/O error (the terminal is
/// restored before either is returned).
pub(crate) fn interactive(inputs: &Inputs, args: &DashArgs) -> Result<u8, Error> {
    let Opened {
        settings: saved,
        store,
        warnings: msg,
    } = open_settings(args, true)?;
    let (mut app, msgs) = build(inputs, args, &saved, true)?;
    if let Some(m) = msg.iter().chain(&msgs).next_back() {
        app.say(m.clone(), Tone::Warning);
    }
    // What ending saves: the settings as of the last change. Ending runs once, after the
    // terminal is restored, on this thread or, when the terminal is lost and the event loop
    // stuck, on the lifeline's (see `terminal::run`).
    let latest = Arc::new(Mutex::new(settings_of(&app)));
    let store = store.filter(|_| !args.no_save);
    let finish = {
        let latest = Arc::clone(&latest);
        Box::new(move || {
            for m in msg.iter().chain(&msgs) {
                crate::term::warning(m);
            }
            let settings = latest.lock().unwrap_or_else(PoisonError::into_inner);
            if let Some(store) = &store
                && let Err(e) = store.save(&settings)
            {
                crate::term::warning(&e);
            }
        })
    };
    let changed = |app: &App| {
        *latest.lock().unwrap_or_else(PoisonError::into_inner) = settings_of(app);
    };
    run(&mut app, args, changed, finish)
}

/// Runs the dashboard `app` on the terminal; the exit status as [`interactive`] returns it.
fn run(
    app: &mut App,
    args: &DashArgs,
    changed: impl FnMut(&App),
    finish: Box<dyn Fn() + Send + Sync>,
) -> Result<u8, Error> {
    let ended_by = super::terminal::run(app, !args.no_mouse, changed, finish)
        .map_err(|e| Error::failure(format!("terminal: {e}")))?;
    // As the shell reports a process a signal ended: 128 + its number.
    Ok(ended_by.map_or(0, crate::error::signal_status))
}

/// `hcs demo` on a terminal: the dashboard running itself ([`super::demo`]) at the field
/// `--h`, from the saved look (theme, marker) but never saving: a lecture leaves the settings
/// as they were.
///
/// # Errors
/// An [`Error`]: exit code 2 for a bad field or no terminal, 1 for a terminal I/O error.
pub fn demo(a: &super::DemoArgs) -> Result<u8, Error> {
    let inputs = Inputs {
        xi: Some(super::demo::SWEEP.0),
        h: Some(a.h.unwrap_or(DEFAULT_H)),
        ..Inputs::default()
    };
    inputs.resolve()?;
    if !std::io::stdout().is_terminal() {
        return Err(Error::usage(
            "hcs demo needs a terminal (stdout is not one)",
        ));
    }
    let Opened {
        settings: saved,
        warnings,
        ..
    } = open_settings(&a.dash, false)?;
    let (mut app, msgs) = build(&inputs, &a.dash, &saved, true)?;
    let interval = std::time::Duration::from_secs_f64(
        a.interval
            .unwrap_or(super::demo::DEFAULT_INTERVAL.as_secs_f64()),
    );
    super::demo::start(&mut app, interval, a.looping, std::time::Instant::now());
    let finish = Box::new(move || {
        for m in warnings.iter().chain(&msgs) {
            crate::term::warning(m);
        }
    });
    run(&mut app, &a.dash, |_| {}, finish)
}
