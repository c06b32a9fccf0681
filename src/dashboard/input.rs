//! Terminal events to [`Action`]s: keys (presses only; repeats and releases are ignored) and
//! mouse (click, drag and wheel over the sliders; plain moves are ignored).

use super::app::{App, Control};
use super::keymap::{self, Modes};
use super::render::{controls, layout};
use super::update::{Action, Outcome};
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Position, Rect};
use std::time::{Duration, Instant};

/// How soon after a lone Esc a `[` or `O` is taken for the rest of a split escape sequence.
pub(crate) const SPLIT_WINDOW: Duration = Duration::from_millis(100);

/// Drops the rest of an escape sequence that arrived split from its ESC.
///
/// Over a slow link the ESC of an arrow key (`ESC [ A`) can arrive alone; crossterm then reports
/// Esc, and the rest as the keys `[` and `A` (`[` is a coarse step). A `[` or `O` within
/// [`SPLIT_WINDOW`] of a lone Esc starts such a rest: it and what follows up to the sequence's
/// final character (a letter or `~`; the parameters between are digits, `;`, `<` and `?`) are
/// dropped. The Esc itself only closes or cancels, so it is kept.
///
/// A terminal's late answer to the background query (OSC 11: `ESC ] 11;rgb:…` ended by BEL or
/// `ESC \`) comes as Alt-`]` (or Esc, `]`) and keys: everything from there to its end, or for
/// [`SPLIT_WINDOW`] at most (an answer arrives in one burst; a person's next key later), is
/// dropped.
#[derive(Debug, Default)]
pub struct SplitEscape {
    esc_at: Option<Instant>,
    dropping: bool,
    /// When an OSC answer being dropped began.
    osc_since: Option<Instant>,
}

impl SplitEscape {
    /// Whether to act on `event`, which arrived at `now`.
    pub fn keep(&mut self, event: &Event, now: Instant) -> bool {
        let Event::Key(k) = event else {
            return true;
        };
        if k.kind != KeyEventKind::Press {
            return true;
        }
        if let Some(t) = self.osc_since {
            if now.duration_since(t) <= SPLIT_WINDOW {
                let ends = match k.code {
                    KeyCode::Char('g') => k.modifiers.contains(KeyModifiers::CONTROL),
                    KeyCode::Char('\\') => k.modifiers.contains(KeyModifiers::ALT),
                    KeyCode::Esc => true,
                    _ => false,
                };
                if ends {
                    self.osc_since = None;
                }
                return false;
            }
            self.osc_since = None;
        }
        if self.dropping {
            match k.code {
                KeyCode::Char(c) if c.is_ascii_digit() || ";<?".contains(c) => return false,
                KeyCode::Char(c) if c.is_ascii_alphabetic() || c == '~' => {
                    self.dropping = false;
                    return false;
                }
                _ => self.dropping = false,
            }
        }
        let after_esc = self
            .esc_at
            .take()
            .is_some_and(|t| now.duration_since(t) <= SPLIT_WINDOW);
        match k.code {
            KeyCode::Esc => {
                self.esc_at = Some(now);
                true
            }
            KeyCode::Char('[' | 'O') if after_esc => {
                self.dropping = true;
                false
            }
            KeyCode::Char(']') if after_esc || k.modifiers.contains(KeyModifiers::ALT) => {
                self.osc_since = Some(now);
                false
            }
            _ => true,
        }
    }
}

/// The action for a terminal event, if any. `app` gives the mode (typing or not) and, for the
/// mouse, the geometry of the last frame.
pub fn action(app: &App, event: &Event) -> Option<Action> {
    match event {
        Event::Key(k) if k.kind == KeyEventKind::Press => key(app, k),
        Event::Mouse(m) => mouse(app, m),
        Event::Resize(w, h) => Some(Action::Resize(*w, *h)),
        _ => None,
    }
}

fn key(app: &App, k: &KeyEvent) -> Option<Action> {
    let mode = match (&app.entry, app.gallery) {
        (Some(_), _) => Modes::ENTRY,
        (None, Some(g)) if g.mode == super::gallery::Mode::Browse => Modes::BROWSE,
        (None, Some(_)) => Modes::TOUR,
        (None, None) => Modes::DASHBOARD,
    };
    keymap::lookup(mode, k).or(match k.code {
        // Typing: the characters of a number.
        KeyCode::Char(c)
            if mode == Modes::ENTRY
                && (c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')) =>
        {
            Some(Action::EntryChar(c))
        }
        _ => None,
    })
}

/// The control whose row contains `pos`, and the row.
fn row_at(area: Rect, pos: Position) -> Option<(Control, Rect)> {
    let a = layout(area)?;
    Control::ALL
        .into_iter()
        .map(|c| (c, controls::row(a.controls, c)))
        .find(|(_, r)| r.contains(pos))
}

/// Where on the slider of `control` (in row `r`) column `x` points: `Some(None)` is the h = 0
/// stop, `Some(Some(f))` a fraction of the track, `None` outside the slider.
fn slider_at(control: Control, r: Rect, x: u16) -> Option<Option<f64>> {
    let pos = Position { x, y: r.y };
    if control.spec().zero_stop && controls::end_stop(r).contains(pos) {
        return Some(None);
    }
    let t = controls::track(r, control);
    t.contains(pos).then(|| Some(controls::fraction_at(t, x)))
}

fn mouse(app: &App, m: &MouseEvent) -> Option<Action> {
    // Presentation mode shows no sliders.
    if app.present {
        return None;
    }
    let area = Rect::new(0, 0, app.size.0, app.size.1);
    let pos = Position {
        x: m.column,
        y: m.row,
    };
    match m.kind {
        MouseEventKind::Down(MouseButton::Left) => {
            let (c, r) = row_at(area, pos)?;
            Some(match slider_at(c, r, m.column) {
                Some(f) => Action::Slide(c, f),
                None => Action::Select(c),
            })
        }
        MouseEventKind::Drag(MouseButton::Left) => {
            let c = app.dragging?;
            let a = layout(area)?;
            let r = controls::row(a.controls, c);
            let t = controls::track(r, c);
            // A drag left of the track pins to its start (for h: the end stop).
            if m.column < t.x && c.spec().zero_stop {
                return Some(Action::Slide(c, None));
            }
            Some(Action::Slide(
                c,
                Some(controls::fraction_at(t, m.column.max(t.x))),
            ))
        }
        MouseEventKind::ScrollUp => row_at(area, pos).map(|(c, _)| Action::StepControl(c, 1)),
        MouseEventKind::ScrollDown => row_at(area, pos).map(|(c, _)| Action::StepControl(c, -1)),
        _ => None,
    }
}

/// Updates the drag state for a mouse event (a press on a slider starts a drag, a release ends it).
pub(crate) fn track_drag(app: &mut App, event: &Event) {
    if let Event::Mouse(m) = event {
        match m.kind {
            MouseEventKind::Down(MouseButton::Left) => {
                let area = Rect::new(0, 0, app.size.0, app.size.1);
                let pos = Position {
                    x: m.column,
                    y: m.row,
                };
                app.dragging = row_at(area, pos)
                    .filter(|(c, r)| slider_at(*c, *r, m.column).is_some())
                    .map(|(c, _)| c);
            }
            MouseEventKind::Up(_) => app.dragging = None,
            _ => {}
        }
    }
}

/// Handles one event: drag bookkeeping, then the action; returns what the update did and
/// asks for.
pub fn handle(app: &mut App, event: &Event) -> Outcome {
    track_drag(app, event);
    match action(app, event) {
        Some(a) => super::update::update(app, a),
        None => Outcome::default(),
    }
}
