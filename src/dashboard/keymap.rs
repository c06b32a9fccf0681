//! The key bindings, one table: for each row of the help overlay (and each key of the gallery
//! and the tour) the keys with the mode each works in and the [`Action`] it asks for, the words
//! of the help overlay, and the hints the status line and the gallery show. [`lookup`] maps a key
//! press through it ([`super::input`]), [`help_rows`] lists it for the help overlay, [`hints`]
//! for the hint lines; `tests/readme.rs` checks the README's table of keys against it.
//!
//! Text typed into an entry (digits, `.`, `-`, `+`, `e`) is not a binding: the input reads it
//! when no binding of the entry mode matches.

use super::gallery::{Mode as Gallery, Move};
use super::render::Glyphs;
use super::update::Action;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use signal_hook::consts::{SIGINT, SIGQUIT};

/// The modes a binding works in, as a set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Modes(u8);

impl Modes {
    /// The dashboard itself (no entry, no gallery).
    pub const DASHBOARD: Modes = Modes(1);
    /// Typing a value for a control.
    pub(crate) const ENTRY: Modes = Modes(2);
    /// The gallery's list of figures.
    pub(crate) const BROWSE: Modes = Modes(4);
    /// The tour of the figures.
    pub(crate) const TOUR: Modes = Modes(8);
    /// Every mode.
    pub(crate) const ALL: Modes = Modes(15);
    const GALLERY: Modes = Modes(4 | 8);
    /// The dashboard, the gallery and the tour: every mode but typing a value.
    const VIEWS: Modes = Modes(1 | 4 | 8);
    const TYPING: Modes = Modes(1 | 2);

    /// Whether every mode of `other` is in `self`.
    pub fn contains(self, other: Modes) -> bool {
        self.0 & other.0 == other.0
    }
}

/// A key and the modifiers it needs (others may be held as well).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    pub code: KeyCode,
    pub mods: KeyModifiers,
}

/// One key: in these modes it asks for this action.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    pub key: Key,
    pub modes: Modes,
    pub(crate) action: Action,
}

/// A hint: the keys in Unicode and in ASCII and one word of what they do, in a mode.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hint {
    pub(crate) unicode: &'static str,
    pub(crate) ascii: &'static str,
    pub(crate) word: &'static str,
    pub(crate) modes: Modes,
}

impl Hint {
    /// The keys, in Unicode or in ASCII.
    pub(crate) fn keys(&self, unicode: bool) -> &'static str {
        if unicode { self.unicode } else { self.ascii }
    }
}

/// A row of the keymap: one line of the help overlay, or keys of the gallery and the tour whose
/// names the help overlay has in other rows (the test `the_help_names_every_key` checks that
/// every key of the keymap is named there).
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// The keys as the help overlay names them, in Unicode and in ASCII (`None`: not listed).
    pub(crate) keys: Option<(&'static str, &'static str)>,
    /// What they do, as the help overlay says it.
    pub(crate) help: fn(&Glyphs) -> String,
    pub(crate) hints: &'static [Hint],
    pub bindings: &'static [Binding],
}

impl Row {
    /// Whether every key of the row on the dashboard moves the knobs ([`Action::moves_knobs`]),
    /// or the row's keys work only while typing a value: keys that do not act on a scene running
    /// parameters of its own.
    pub(crate) fn moves_knobs(&self) -> bool {
        // Keys of typing a value only (Backspace) edit a knob's value.
        if !self.bindings.is_empty() && self.bindings.iter().all(|b| b.modes == Modes::ENTRY) {
            return true;
        }
        let mut on = self
            .bindings
            .iter()
            .filter(|b| b.modes.contains(Modes::DASHBOARD))
            .peekable();
        on.peek().is_some() && on.all(|b| b.action.moves_knobs())
    }
}

const NONE: KeyModifiers = KeyModifiers::NONE;

const fn key(code: KeyCode, modes: Modes, action: Action) -> Binding {
    Binding {
        key: Key { code, mods: NONE },
        modes,
        action,
    }
}

const fn char(c: char, modes: Modes, action: Action) -> Binding {
    key(KeyCode::Char(c), modes, action)
}

const fn with(mods: KeyModifiers, code: KeyCode, modes: Modes, action: Action) -> Binding {
    Binding {
        key: Key { code, mods },
        modes,
        action,
    }
}

const fn hint(unicode: &'static str, ascii: &'static str, word: &'static str) -> Hint {
    Hint {
        unicode,
        ascii,
        word,
        modes: Modes::DASHBOARD,
    }
}

const fn browse(unicode: &'static str, ascii: &'static str, word: &'static str) -> Hint {
    Hint {
        unicode,
        ascii,
        word,
        modes: Modes::BROWSE,
    }
}

const D: Modes = Modes::DASHBOARD;
const fn step(dir: i8, coarse: bool) -> Action {
    Action::Step { dir, coarse }
}
const fn scene(c: char) -> Binding {
    char(c, D, Action::Scene(c as usize - '1' as usize))
}
const fn gallery(code: KeyCode, modes: Modes, m: Move) -> Binding {
    key(code, modes, Action::Gallery(m))
}

/// The keymap, in the order of the help overlay.
pub static ROWS: [Row; 22] = [
    Row {
        keys: Some(("Tab ⇧Tab ↑ ↓", "Tab S-Tab Up Dn")),
        help: |_| "select a control".into(),
        hints: &[hint("↑↓", "up/down", "select")],
        bindings: &[
            key(KeyCode::Tab, D, Action::Focus(1)),
            key(KeyCode::Down, D, Action::Focus(1)),
            key(KeyCode::BackTab, D, Action::Focus(-1)),
            key(KeyCode::Up, D, Action::Focus(-1)),
        ],
    },
    Row {
        keys: Some(("← →", "Left Right")),
        help: |_| "step (fine)".into(),
        hints: &[hint("←→", "left/right", "step")],
        bindings: &[
            key(KeyCode::Left, D, step(-1, false)),
            key(KeyCode::Right, D, step(1, false)),
        ],
    },
    Row {
        keys: Some(("⇧← ⇧→  [ ]", "S-Left S-Right [ ]")),
        help: |_| "step (coarse)".into(),
        hints: &[hint("⇧/[ ]", "shift/[ ]", "coarse")],
        bindings: &[
            with(KeyModifiers::SHIFT, KeyCode::Left, D, step(-1, true)),
            with(KeyModifiers::SHIFT, KeyCode::Right, D, step(1, true)),
            char('[', D, step(-1, true)),
            char(']', D, step(1, true)),
        ],
    },
    Row {
        keys: Some(("Enter e", "Enter e")),
        help: |_| "type an exact value".into(),
        hints: &[hint("e", "e", "type")],
        bindings: &[
            key(KeyCode::Enter, D, Action::BeginEntry),
            char('e', D, Action::BeginEntry),
            key(KeyCode::Enter, Modes::ENTRY, Action::EntryCommit),
        ],
    },
    Row {
        keys: Some(("Backspace", "Backspace")),
        help: |_| "erase a typed digit".into(),
        hints: &[],
        bindings: &[key(
            KeyCode::Backspace,
            Modes::ENTRY,
            Action::EntryBackspace,
        )],
    },
    Row {
        keys: Some(("l", "l")),
        help: |g| format!("lock {} or {}", g.xi, g.alpha),
        hints: &[hint("l", "l", "lock")],
        bindings: &[char('l', D, Action::ToggleLock)],
    },
    Row {
        keys: Some(("r p", "r p")),
        help: |_| "reset; next preset".into(),
        hints: &[hint("p", "p", "preset")],
        bindings: &[
            char('r', D, Action::Reset),
            char('p', D, Action::NextPreset),
        ],
    },
    Row {
        keys: Some(("t", "t")),
        help: |_| "next theme".into(),
        hints: &[hint("t", "t", "theme")],
        bindings: &[char('t', D, Action::NextTheme)],
    },
    Row {
        keys: Some(("i", "i")),
        help: |g| format!("{} or {}", g.tau, g.inv_tau),
        hints: &[],
        bindings: &[char('i', D, Action::ToggleInverseTau)],
    },
    Row {
        keys: Some(("c z", "c z")),
        help: |_| "page charts; zoom one".into(),
        hints: &[hint("c", "c", "charts"), hint("z", "z", "present")],
        bindings: &[
            char('c', D, Action::NextCharts),
            char('c', Modes::TOUR, Action::Gallery(Move::Charts)),
            char('z', D, Action::TogglePresent),
        ],
    },
    Row {
        keys: Some(("1-9", "1-9")),
        help: |_| "scene".into(),
        hints: &[],
        bindings: &[
            scene('1'),
            scene('2'),
            scene('3'),
            scene('4'),
            scene('5'),
            scene('6'),
            scene('7'),
            scene('8'),
            scene('9'),
        ],
    },
    Row {
        keys: Some(("g T Space", "g T Space")),
        help: |_| "gallery; tour; pause".into(),
        hints: &[hint("g T", "g T", "figures")],
        bindings: &[
            char('g', D, Action::OpenGallery(Gallery::Browse)),
            char('T', D, Action::OpenGallery(Gallery::Tour)),
            char(' ', D, Action::Pause),
            char(' ', Modes::TOUR, Action::Gallery(Move::Pause)),
        ],
    },
    Row {
        keys: Some(("s", "s")),
        help: |_| "save data, SVG, text".into(),
        hints: &[],
        bindings: &[char('s', D, Action::Save)],
    },
    Row {
        keys: Some(("mouse", "mouse")),
        help: |_| "click, drag, wheel".into(),
        hints: &[],
        bindings: &[],
    },
    Row {
        keys: Some(("?", "?")),
        help: |_| "this help".into(),
        hints: &[hint("?", "?", "help")],
        bindings: &[char('?', D, Action::ToggleHelp)],
    },
    Row {
        keys: Some(("q Ctrl-C Ctrl-\\", "q Ctrl-C Ctrl-\\")),
        help: |_| "quit".into(),
        // The hint on the dashboard and in the gallery's list (q quits there too).
        hints: &[Hint {
            modes: Modes(Modes::DASHBOARD.0 | Modes::BROWSE.0),
            ..hint("q", "q", "quit")
        }],
        bindings: &[
            // q quits from the gallery and the tour too (Esc leaves them).
            char('q', Modes::VIEWS, Action::Quit),
            // Raw mode turns the terminal's signal keys into keys: Ctrl-C and Ctrl-\ quit as
            // SIGINT and SIGQUIT would, exit status 130 and 131; crossterm reads Ctrl-\ as
            // Ctrl-4.
            with(
                KeyModifiers::CONTROL,
                KeyCode::Char('c'),
                Modes::ALL,
                Action::Interrupt(SIGINT),
            ),
            with(
                KeyModifiers::CONTROL,
                KeyCode::Char('\\'),
                Modes::ALL,
                Action::Interrupt(SIGQUIT),
            ),
            with(
                KeyModifiers::CONTROL,
                KeyCode::Char('4'),
                Modes::ALL,
                Action::Interrupt(SIGQUIT),
            ),
        ],
    },
    Row {
        keys: Some(("Esc", "Esc")),
        help: |_| "close; cancel typing".into(),
        hints: &[],
        // Esc never quits: over a slow link an arrow key's ESC can arrive alone.
        bindings: &[key(KeyCode::Esc, Modes::TYPING, Action::Escape)],
    },
    Row {
        keys: Some(("Ctrl-Z", "Ctrl-Z")),
        help: |_| "suspend (fg resumes)".into(),
        hints: &[],
        // Ctrl-Z suspends, as SIGTSTP would.
        bindings: &[with(
            KeyModifiers::CONTROL,
            KeyCode::Char('z'),
            Modes::ALL,
            Action::Suspend,
        )],
    },
    Row {
        keys: None,
        help: |_| "choose a figure".into(),
        hints: &[browse("↑↓", "up/down", "choose")],
        bindings: &[
            gallery(KeyCode::Up, Modes::BROWSE, Move::Step(-1)),
            gallery(KeyCode::Left, Modes::BROWSE, Move::Step(-1)),
            gallery(KeyCode::BackTab, Modes::BROWSE, Move::Step(-1)),
            gallery(KeyCode::Down, Modes::BROWSE, Move::Step(1)),
            gallery(KeyCode::Right, Modes::BROWSE, Move::Step(1)),
            gallery(KeyCode::Tab, Modes::BROWSE, Move::Step(1)),
            gallery(KeyCode::Left, Modes::TOUR, Move::Step(-1)),
            gallery(KeyCode::Backspace, Modes::TOUR, Move::Step(-1)),
            gallery(KeyCode::Right, Modes::TOUR, Move::Step(1)),
            gallery(KeyCode::Enter, Modes::TOUR, Move::Step(1)),
        ],
    },
    Row {
        keys: None,
        help: |_| "open the figure".into(),
        hints: &[browse("Enter", "Enter", "open")],
        bindings: &[gallery(KeyCode::Enter, Modes::BROWSE, Move::Open)],
    },
    Row {
        keys: None,
        help: |_| "tour from the figure".into(),
        hints: &[browse("t", "t", "tour")],
        bindings: &[
            gallery(KeyCode::Char('t'), Modes::BROWSE, Move::Tour),
            gallery(KeyCode::Char('T'), Modes::BROWSE, Move::Tour),
        ],
    },
    Row {
        keys: None,
        help: |_| "close".into(),
        hints: &[browse("Esc", "Esc", "close")],
        bindings: &[
            gallery(KeyCode::Esc, Modes::GALLERY, Move::Close),
            gallery(KeyCode::Char('g'), Modes::GALLERY, Move::Close),
        ],
    },
];

/// The binding of `k` in `mode`: of the bindings whose key it is (holding at least their
/// modifiers), the one that needs the most modifiers (Shift-← before ←, Ctrl-C before c).
pub fn binding(mode: Modes, k: &KeyEvent) -> Option<&'static Binding> {
    ROWS.iter()
        .flat_map(|r| r.bindings)
        .filter(|b| {
            b.modes.contains(mode) && b.key.code == k.code && k.modifiers.contains(b.key.mods)
        })
        .max_by_key(|b| b.key.mods.bits().count_ones())
}

/// The action of `k` in `mode`, if any.
pub(crate) fn lookup(mode: Modes, k: &KeyEvent) -> Option<Action> {
    binding(mode, k).map(|b| b.action)
}

/// The help overlay's rows: (keys, what they do, whether they move the knobs).
pub(crate) fn help_rows(g: &Glyphs, unicode: bool) -> Vec<(&'static str, String, bool)> {
    ROWS.iter()
        .filter_map(|r| {
            let (u, a) = r.keys?;
            Some((if unicode { u } else { a }, (r.help)(g), r.moves_knobs()))
        })
        .collect()
}

/// The hints of `mode` in table order, except that the ways out come first (so that the
/// shortest hint line still says how to leave and where the rest is): in the gallery Esc
/// (close), then quit, then on the dashboard help; without the rows that move the knobs unless
/// `knobs`.
pub(crate) fn hints(mode: Modes, knobs: bool) -> Vec<Hint> {
    let rank = |r: &Row| match r.bindings.first().map(|b| b.action) {
        Some(Action::Gallery(Move::Close)) => 0,
        Some(Action::Quit) => 1,
        Some(Action::ToggleHelp) => 2,
        _ => 3,
    };
    let mut rows: Vec<&Row> = ROWS.iter().collect();
    rows.retain(|r| knobs || !r.moves_knobs());
    rows.sort_by_key(|r| rank(r));
    rows.into_iter()
        .flat_map(|r| r.hints)
        .filter(|h| h.modes.contains(mode))
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::MarkerKind;

    /// Each hint names keys of its row that work in the hint's mode, in both forms.
    #[test]
    fn each_hint_is_of_bound_keys() {
        for r in &ROWS {
            for h in r.hints {
                assert!(!h.unicode.is_empty() && !h.ascii.is_empty() && h.ascii.is_ascii());
                assert!(
                    r.bindings.iter().any(|b| b.modes.contains(h.modes)),
                    "{h:?}"
                );
            }
        }
        let dashboard: Vec<&str> = hints(Modes::DASHBOARD, true)
            .iter()
            .map(|h| h.word)
            .collect();
        assert_eq!(&dashboard[..2], ["quit", "help"]);
    }

    /// The name of `k` as the help overlay writes it, in Unicode or in ASCII (crossterm reads
    /// Ctrl-\\ as Ctrl-4).
    fn name(k: &Key, unicode: bool) -> String {
        let ctrl = k.mods.contains(KeyModifiers::CONTROL);
        let shift = k.mods.contains(KeyModifiers::SHIFT);
        let pick = |u: &str, a: &str| {
            if unicode {
                u.to_string()
            } else {
                a.to_string()
            }
        };
        let base = match k.code {
            KeyCode::BackTab => pick("⇧Tab", "S-Tab"),
            KeyCode::Tab => "Tab".into(),
            KeyCode::Enter => "Enter".into(),
            KeyCode::Esc => "Esc".into(),
            KeyCode::Backspace => "Backspace".into(),
            KeyCode::Up => pick("↑", "Up"),
            KeyCode::Down => pick("↓", "Dn"),
            KeyCode::Left => pick("←", "Left"),
            KeyCode::Right => pick("→", "Right"),
            KeyCode::Char(' ') => "Space".into(),
            KeyCode::Char('4') if ctrl => "\\".into(),
            KeyCode::Char(c) if ctrl => c.to_ascii_uppercase().to_string(),
            KeyCode::Char(c) => c.to_string(),
            other => panic!("no name for {other:?}"),
        };
        match (ctrl, shift) {
            (true, _) => format!("Ctrl-{base}"),
            (false, true) => pick(&format!("⇧{base}"), &format!("S-{base}")),
            _ => base,
        }
    }

    /// Every key of the keymap, in every mode, is named in the help overlay's column of keys
    /// (a range `1-9` names each digit), in Unicode and in ASCII: the overlay cannot leave a
    /// key out.
    #[test]
    fn the_help_names_every_key() {
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let unicode = marker != MarkerKind::Ascii;
            let rows = help_rows(&crate::dashboard::render::glyphs(marker), unicode);
            let mut named: Vec<String> = Vec::new();
            for (keys, ..) in &rows {
                for token in keys.split_whitespace() {
                    let ends: Vec<char> = token.chars().collect();
                    match ends[..] {
                        [a, '-', b] if a.is_ascii_digit() && b.is_ascii_digit() => {
                            named.extend((a..=b).map(String::from));
                        }
                        _ => named.push(token.to_string()),
                    }
                }
            }
            for b in ROWS.iter().flat_map(|r| r.bindings) {
                let n = name(&b.key, unicode);
                assert!(
                    named.contains(&n),
                    "the help does not name {n} ({:?})",
                    b.key
                );
            }
        }
    }

    /// No key means two things in one mode (with the same modifiers).
    #[test]
    fn each_key_has_one_action_per_mode() {
        let all: Vec<&Binding> = ROWS.iter().flat_map(|r| r.bindings).collect();
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                let shared = Modes(a.modes.0 & b.modes.0);
                assert!(
                    a.key != b.key || shared.0 == 0,
                    "{:?} is bound twice in modes {shared:?}",
                    a.key
                );
            }
        }
    }
}
