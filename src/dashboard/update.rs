//! The update step: pure functions from an [`Action`] to a change of [`App`] state, and the
//! [`Effect`] (saving, quitting, suspending) the event loop is asked to carry out.
//!
//! The coupling of the sliders is the paper's ξ* = κ(1−α²)/(4√2 h) (2.6):
//! - moving α re-derives ξ* (refused, old values kept, when ξ* would be infinite or > 10⁶);
//! - moving ξ* re-derives α, which becomes "unreachable" when no α ∈ [0, 1] gives that ξ* at
//!   this h (ξ* is kept);
//! - moving h keeps the locked one of ξ* and α and re-derives the other.
//!
//! Each control's range, scale and steps are its row of [`super::control`]'s table.

use super::Lock;
use super::app::{App, Control, Entry, Knobs, PRESETS, Tone};
use hcs_model::params::{Collision, XI_MAX};

/// Every change the user can ask for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Move the focus by ±1 control.
    Focus(i8),
    /// Focus this control.
    Select(Control),
    /// Step the focused control by ±1 fine or coarse step.
    Step {
        dir: i8,
        coarse: bool,
    },
    /// Step `control` by ±1 fine step (mouse wheel).
    StepControl(Control, i8),
    /// Put `control` at this fraction of its slider (mouse click or drag); for h, `None` is the
    /// h = 0 end stop.
    Slide(Control, Option<f64>),
    BeginEntry,
    EntryChar(char),
    EntryBackspace,
    EntryCommit,
    /// Esc: closes the entry or the help overlay; never quits (over a slow link an arrow key's
    /// ESC can arrive alone, ahead of its `[A`).
    Escape,
    ToggleLock,
    Reset,
    NextPreset,
    NextTheme,
    ToggleHelp,
    ToggleInverseTau,
    NextCharts,
    /// Presentation mode on or off (`z`).
    TogglePresent,
    Scene(usize),
    /// Open the gallery of the paper's figures (`g`) or the tour (`T`).
    OpenGallery(super::gallery::Mode),
    /// A key in the open gallery or tour.
    Gallery(super::gallery::Move),
    /// Pause or resume the demo (Space).
    Pause,
    /// Save the current scene's data and a text snapshot (`s`).
    Save,
    Quit,
    /// A signal's key typed in raw mode, where the terminal sends it as a key rather than the
    /// signal (Ctrl-C for SIGINT, Ctrl-\ for SIGQUIT): quit as the signal would, with exit
    /// status 128 + its number.
    Interrupt(i32),
    /// Give the terminal back and stop the process until it is continued (Ctrl-Z).
    Suspend,
    /// The terminal is this size (columns, rows): the frame is drawn at it and the mouse hit
    /// tests read it.
    Resize(u16, u16),
}

impl Action {
    /// Whether the action moves the knobs (or the focus among them, or the lock): what a scene
    /// that runs parameters of its own ([`super::scenes::SceneView::fixed`]) does not follow.
    pub(crate) fn moves_knobs(self) -> bool {
        matches!(
            self,
            Action::Focus(_)
                | Action::Select(_)
                | Action::Step { .. }
                | Action::StepControl(..)
                | Action::Slide(..)
                | Action::BeginEntry
                | Action::ToggleLock
                | Action::Reset
                | Action::NextPreset
        )
    }
}

/// What an update asks of the world beyond the state, for the event loop to carry out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    /// Save the current scene's data, its figure and a text snapshot of the frame
    /// ([`super::save::save_scene`]).
    Save,
    /// End the dashboard.
    Quit,
    /// End the dashboard as signal N would have (a signal's key, [`Action::Interrupt`]): the
    /// process exits with status 128 + N.
    Interrupted(i32),
    /// Give the terminal back and stop the process until it is continued.
    Suspend,
}

/// What an update did: whether anything visible changed (a redraw is needed), and the effect
/// it asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Outcome {
    pub redraw: bool,
    pub effect: Option<Effect>,
}

/// Sets `control` to `v`, applying the coupling (2.6). On refusal the knobs are unchanged and
/// the reason is returned.
///
/// # Errors
/// When α would give ξ* = ∞ (h = 0, α < 1) or ξ* > 10⁶, or an α-locked h move would.
pub fn set(k: &mut Knobs, c: &Collision, control: Control, v: f64) -> Result<(), String> {
    let derived_xi = |alpha: f64, h: f64| -> Result<f64, String> {
        match c.xi_from_alpha(alpha, h) {
            Some(xi) if xi <= XI_MAX => Ok(xi),
            Some(xi) => Err(format!("α = {alpha} at h = {h} gives ξ* = {xi:.3e} > 1e6")),
            None => Err("at h = 0 every α < 1 gives ξ* = ∞ (press l to lock ξ* instead)".into()),
        }
    };
    match control {
        Control::Xi => {
            k.xi = v;
            k.alpha = c.alpha_from_xi(v, k.h);
        }
        Control::Alpha => {
            k.xi = derived_xi(v, k.h)?;
            k.alpha = Some(v);
        }
        Control::H => match (k.lock, k.alpha) {
            (Lock::Alpha, Some(a)) => {
                k.xi = derived_xi(a, v)?;
                k.h = v;
            }
            _ => {
                k.h = v;
                k.alpha = c.alpha_from_xi(k.xi, v);
            }
        },
        Control::Phi0 => k.phi0 = v,
    }
    Ok(())
}

/// Knobs for preset `p`, keeping φ0. ξ* presets lock ξ*, α presets lock α.
pub fn preset_knobs(p: usize, c: &Collision, phi0: f64) -> Knobs {
    let p = PRESETS[p % PRESETS.len()];
    let mut k = Knobs {
        xi: 0.0,
        h: p.h,
        alpha: None,
        phi0,
        lock: Lock::Xi,
    };
    let applied = match (p.xi, p.alpha) {
        (Some(xi), _) => set(&mut k, c, Control::Xi, xi),
        (None, Some(a)) => {
            k.lock = Lock::Alpha;
            set(&mut k, c, Control::Alpha, a)
        }
        (None, None) => Ok(()),
    };
    debug_assert!(applied.is_ok(), "presets lie inside the domain");
    k
}

/// Applies `action` to `app`: changes its state only, and returns the effect for the caller
/// to carry out.
pub fn update(app: &mut App, action: Action) -> Outcome {
    let mut effect = None;
    let redraw = change(app, action, &mut effect);
    Outcome { redraw, effect }
}

/// The state change of [`update`]; returns whether a redraw is needed, and sets `effect`.
fn change(app: &mut App, action: Action, effect: &mut Option<Effect>) -> bool {
    if app.demo.is_some() {
        match action {
            Action::Pause => {
                super::demo::toggle(app, std::time::Instant::now());
                return true;
            }
            // Keys that change only the view leave the demo running.
            Action::Quit
            | Action::Interrupt(_)
            | Action::Suspend
            | Action::Resize(..)
            | Action::Gallery(_)
            | Action::TogglePresent
            | Action::NextCharts => {}
            // Any other key takes over: the demo pauses, the key acts.
            _ => super::demo::pause(app),
        }
    }
    // A scene with a run of its own: the knobs stay, and the status line says why.
    if action.moves_knobs() && app.scene_view().fixed().is_some() {
        app.say(
            format!(
                "{} runs its own fixed parameters; the knobs act on the other scenes",
                app.scene.title()
            ),
            Tone::Warning,
        );
        return true;
    }
    if let Some(entry) = app.entry.as_mut() {
        match action {
            Action::EntryChar(ch) => {
                if entry.text.len() < 24 {
                    entry.text.push(ch);
                }
                return true;
            }
            Action::EntryBackspace => {
                entry.text.pop();
                return true;
            }
            Action::EntryCommit => {
                let Entry { control, text } = app.entry.take().expect("entry is open");
                match control.validate(&text) {
                    Ok(v) => apply(app, control, v),
                    Err(e) => app.say(format!("refused: {e} (kept the old value)"), Tone::Warning),
                }
                app.refresh();
                return true;
            }
            Action::Escape => {
                app.entry = None;
                app.say("entry cancelled", Tone::Info);
                return true;
            }
            Action::Quit | Action::Interrupt(_) | Action::Suspend | Action::Resize(..) => {}
            // Other keys are ignored while typing.
            _ => return false,
        }
    }
    match action {
        Action::Focus(d) => {
            let n = Control::ALL.len() as i32;
            let i = (app.focus.index() as i32 + i32::from(d)).rem_euclid(n);
            app.focus = Control::ALL[i as usize];
        }
        Action::Select(c) => app.focus = c,
        Action::Step { dir, coarse } => {
            let v = app.focus.stepped(&app.knobs, dir, coarse);
            apply(app, app.focus, v);
        }
        Action::StepControl(c, dir) => {
            app.focus = c;
            let v = c.stepped(&app.knobs, dir, false);
            apply(app, c, v);
        }
        Action::Slide(c, f) => {
            app.focus = c;
            let v = f.map_or(0.0, |f| c.value_at(f));
            apply(app, c, v);
        }
        Action::BeginEntry => {
            app.help = false;
            app.entry = Some(Entry {
                control: app.focus,
                text: String::new(),
            });
        }
        Action::EntryChar(_) | Action::EntryBackspace | Action::EntryCommit => return false,
        Action::Escape if app.help => app.help = false,
        Action::Escape => return false,
        Action::Quit => *effect = Some(Effect::Quit),
        Action::Interrupt(sig) => *effect = Some(Effect::Interrupted(sig)),
        Action::Suspend => {
            *effect = Some(Effect::Suspend);
            return false;
        }
        Action::ToggleLock => match (app.knobs.lock, app.knobs.alpha) {
            (Lock::Xi, None) => app.say(
                "α is unreachable at this ξ* and h: the lock stays on ξ*",
                Tone::Warning,
            ),
            (Lock::Xi, Some(_)) => {
                app.knobs.lock = Lock::Alpha;
                app.say("lock: α (moving h re-derives ξ*)", Tone::Info);
            }
            (Lock::Alpha, _) => {
                app.knobs.lock = Lock::Xi;
                app.say("lock: ξ* (moving h re-derives α)", Tone::Info);
            }
        },
        Action::Reset => {
            app.knobs = app.start;
            app.preset = None;
            app.say("reset to the starting point", Tone::Info);
        }
        Action::NextPreset => {
            let p = app.preset.map_or(0, |p| (p + 1) % PRESETS.len());
            app.knobs = preset_knobs(p, &app.collision, app.knobs.phi0);
            app.preset = Some(p);
            app.say(
                format!("preset {}/{}: {}", p + 1, PRESETS.len(), PRESETS[p].name),
                Tone::Info,
            );
            app.refresh();
            return true;
        }
        Action::NextTheme => {
            app.theme_index = (app.theme_index + 1) % app.themes.len();
            app.auto_theme = false;
            let name = app.themes[app.theme_index].name.clone();
            app.say(format!("theme: {name}"), Tone::Info);
        }
        Action::ToggleHelp => app.help = !app.help,
        Action::ToggleInverseTau => app.inverse_tau = !app.inverse_tau,
        Action::NextCharts => app.next_charts(),
        Action::TogglePresent => app.present = !app.present,
        Action::Scene(i) => match super::scenes::Scene::ALL.get(i) {
            Some(&s) => app.scene = s,
            None => {
                app.say(format!("no scene {}", i + 1), Tone::Warning);
            }
        },
        Action::OpenGallery(mode) => super::gallery::open(app, mode),
        Action::Gallery(m) => super::gallery::update(app, m),
        Action::Save => *effect = Some(Effect::Save),
        Action::Pause => return false,
        Action::Resize(w, h) => app.size = (w, h),
    }
    app.refresh();
    true
}

/// Sets a control through [`set`], reporting a refusal or an unreachable α.
fn apply(app: &mut App, control: Control, v: f64) {
    let before = app.knobs;
    match set(&mut app.knobs, &app.collision, control, v) {
        Ok(()) => {
            if app.knobs != before {
                app.preset = None;
                app.message = None;
            }
            if app.knobs.alpha.is_none() && control != Control::Phi0 {
                app.say(
                    "α unreachable: no α in [0, 1] gives this ξ* at this h (ξ* kept)",
                    Tone::Warning,
                );
            }
        }
        Err(e) => app.say(format!("refused: {e}"), Tone::Warning),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn knobs(xi: f64, h: f64) -> Knobs {
        let mut k = Knobs {
            xi: 0.0,
            h,
            alpha: None,
            phi0: 1.0,
            lock: Lock::Xi,
        };
        set(&mut k, &Collision::default(), Control::Xi, xi).unwrap();
        k
    }

    #[test]
    fn moving_alpha_rederives_xi_and_back() {
        let c = Collision::default();
        let mut k = knobs(0.5, 1e-2);
        set(&mut k, &c, Control::Alpha, 0.95).unwrap();
        let want = (1.0 - 0.95f64 * 0.95) / (4.0 * 2f64.sqrt() * 1e-2);
        assert!((k.xi - want).abs() < 1e-14 * want, "{}", k.xi);
        let xi = k.xi;
        set(&mut k, &c, Control::Xi, xi).unwrap();
        assert!((k.alpha.unwrap() - 0.95).abs() < 1e-15);
    }

    #[test]
    fn unreachable_alpha_keeps_xi() {
        let c = Collision::default();
        let mut k = knobs(0.5, 1e-2);
        // α = 0 gives the largest ξ* at this h: 1/(4√2·0.01) ≈ 17.7.
        set(&mut k, &c, Control::Xi, 20.0).unwrap();
        assert_eq!((k.xi, k.alpha), (20.0, None));
    }

    #[test]
    fn h_moves_keep_the_locked_one() {
        let c = Collision::default();
        let mut k = knobs(0.9, 1e-2);
        set(&mut k, &c, Control::H, 1e-3).unwrap();
        assert_eq!(k.xi, 0.9);
        let a = k.alpha.unwrap();
        k.lock = Lock::Alpha;
        set(&mut k, &c, Control::H, 1e-2).unwrap();
        assert_eq!(k.alpha, Some(a));
        assert!((k.xi - 0.09).abs() < 1e-14, "ξ* scales as 1/h: {}", k.xi);
        // With α locked below 1, h = 0 would make ξ* infinite: refused, nothing changes.
        let before = k;
        assert!(set(&mut k, &c, Control::H, 0.0).is_err());
        assert_eq!(k, before);
    }

    /// `s` writes nothing itself: it asks for the save, which the caller carries out; the
    /// size comes in as an action.
    #[test]
    fn save_and_quit_are_effects_for_the_loop() {
        let c = Collision::default();
        let mut app = App::new(
            preset_knobs(0, &c, 1.0),
            c,
            Vec::new(),
            0,
            super::super::MarkerKind::Braille,
        );
        let dir = std::env::temp_dir().join(format!("hcs-update-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        app.save_dir = dir.clone();
        let saved = update(&mut app, Action::Save);
        assert_eq!(saved.effect, Some(Effect::Save));
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "nothing written"
        );
        std::fs::remove_dir(&dir).unwrap();
        assert_eq!(update(&mut app, Action::Quit).effect, Some(Effect::Quit));
        assert_eq!(
            update(&mut app, Action::Interrupt(2)).effect,
            Some(Effect::Interrupted(2))
        );
        assert_eq!(
            update(&mut app, Action::Resize(80, 24)),
            Outcome {
                redraw: true,
                effect: None
            }
        );
        assert_eq!(app.size, (80, 24));
    }

    #[test]
    fn presets_are_the_papers() {
        let c = Collision::default();
        for (i, p) in PRESETS.iter().enumerate() {
            let k = preset_knobs(i, &c, 1.0);
            assert_eq!(k.h, p.h);
            if let Some(xi) = p.xi {
                assert_eq!((k.xi, k.lock), (xi, Lock::Xi));
            }
            if let Some(a) = p.alpha {
                assert_eq!((k.alpha, k.lock), (Some(a), Lock::Alpha));
            }
        }
    }
}
