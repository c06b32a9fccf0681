//! What the terminal and the locale allow (Unicode, colour), the text-output choices that
//! follow from them ([`MarkerKind`], [`ColorMode`], [`Size`]), and the one way messages reach
//! stderr.
//!
//! Every error and warning goes through [`error`] or [`warning`]: one line `error: …` or
//! `warning: …`, in ASCII where the terminal or locale cannot show Unicode ([`ascii_from_env`]),
//! written so that a stderr that cannot be written (a closed pipe, a full disk) never turns into
//! a panic. User text quoted in a message goes through [`quote`].

use clap::ValueEnum;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::io::Write;

/// The most characters of user text a message quotes ([`quote`]).
pub(crate) const QUOTE_MAX: usize = 80;

/// The most characters of one message line; longer lines are cut with an ellipsis. Messages
/// quote user text through [`quote`] and long words are shortened, so a line is rarely cut.
const LINE_MAX: usize = 500;

/// True when the environment cannot show Unicode: TERM is `linux` or `dumb`, or the locale
/// (the first of LC_ALL, LC_CTYPE, LANG that is set and non-empty) is not UTF-8.
pub(crate) fn ascii_environment(term: Option<&str>, locale: Option<&str>) -> bool {
    let utf8 = locale.is_some_and(|l| {
        let l = l.to_ascii_lowercase();
        l.contains("utf-8") || l.contains("utf8")
    });
    matches!(term, Some("linux" | "dumb")) || !utf8
}

/// [`ascii_environment`] for this process's environment.
pub(crate) fn ascii_from_env() -> bool {
    let term = std::env::var("TERM").ok();
    let locale = ["LC_ALL", "LC_CTYPE", "LANG"]
        .iter()
        .filter_map(|k| std::env::var(k).ok())
        .find(|v| !v.is_empty());
    ascii_environment(term.as_deref(), locale.as_deref())
}

/// Whether the environment allows colour at all: not when NO_COLOR is set and non-empty
/// (<https://no-color.org>) or TERM is `dumb`.
pub(crate) fn color_from_env() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
        && std::env::var_os("TERM").is_none_or(|t| t != "dumb")
}

/// Leaves the choice of colour to [`use_color`] alone. crossterm reads NO_COLOR too and, when
/// it is set, writes every colour change as an empty SGR (`ESC[m`), a reset of bold and reverse
/// as well: `--color always` under NO_COLOR then lost its colours and the focus highlight with
/// them. With colour off the renderer asks for no colour but the default.
pub(crate) fn decide_colour_here() {
    ratatui::crossterm::style::Colored::set_ansi_color_disabled(false);
}

/// The cells `text` takes on a terminal, as ratatui's buffer draws it: a combining mark (the bar
/// of φ̄) takes none, a wide character two. Every width of drawn text is measured with this.
pub(crate) fn cells(text: &str) -> usize {
    unicode_width::UnicodeWidthStr::width(text)
}

/// The longest start of `text` in at most `width` [`cells`], with the combining marks that
/// follow its last character (so that φ̄ is never cut from its bar).
pub(crate) fn head_in(text: &str, width: usize) -> &str {
    let mut used = 0;
    for (i, c) in text.char_indices() {
        let w = unicode_width::UnicodeWidthChar::width(c).unwrap_or(0);
        if w > 0 && used + w > width {
            return &text[..i];
        }
        used += w;
    }
    text
}

/// `text` in 7-bit ASCII: Greek letters by name (ξ → xi, φ → phi), mathematical signs by
/// their ASCII forms (− → -, ≤ → <=, √ → sqrt, ² → ^2, … → ...), a combining macron as `bar`
/// (η̄ → etabar), and `?` for anything else outside ASCII. A name is kept apart from a letter
/// next to it by a space (Δη → Delta eta, √h → sqrt h), so that words do not run together.
pub(crate) fn to_ascii(text: &str) -> Cow<'_, str> {
    if text.is_ascii() {
        return Cow::Borrowed(text);
    }
    let is_name = |s: &str| s.len() > 1 && s.bytes().all(|b| b.is_ascii_alphabetic());
    let mut out = String::with_capacity(text.len());
    // The last thing written was a name (a letter after it gets a space).
    let mut after_name = false;
    for c in text.chars() {
        let piece = if c.is_ascii() {
            c.encode_utf8(&mut [0; 4]).to_owned()
        } else {
            ascii_of(c).to_owned()
        };
        // The macron's `bar` is a suffix of the letter it marks; an accent's "" nothing.
        let suffix = matches!(c, '\u{300}'..='\u{36f}');
        let name = !c.is_ascii() && is_name(&piece);
        let letter_first = piece.starts_with(|d: char| d.is_ascii_alphabetic());
        let letter_before = out.ends_with(|d: char| d.is_ascii_alphabetic());
        if !suffix && letter_first && ((name && letter_before) || after_name) {
            out.push(' ');
        }
        out.push_str(&piece);
        after_name = name || (suffix && after_name);
    }
    Cow::Owned(out)
}

fn ascii_of(c: char) -> &'static str {
    match c {
        'α' => "alpha",
        'β' => "beta",
        'γ' => "gamma",
        'Γ' => "Gamma",
        'δ' => "delta",
        'Δ' => "Delta",
        'ε' => "epsilon",
        'η' => "eta",
        'θ' => "theta",
        'κ' => "kappa",
        'λ' => "lambda",
        'μ' => "mu",
        'ν' => "nu",
        'ξ' => "xi",
        'π' => "pi",
        'ρ' => "rho",
        'σ' => "sigma",
        'Σ' => "Sigma",
        'τ' => "tau",
        'φ' | 'ϕ' => "phi",
        'Φ' => "Phi",
        'χ' => "chi",
        'ψ' => "psi",
        'Ψ' => "Psi",
        'ω' => "omega",
        'Ω' => "Omega",
        '\u{304}' => "bar",
        '\u{301}' | '\u{300}' | '\u{302}' | '\u{308}' => "",
        '−' | '–' | '‐' => "-",
        '—' => "--",
        '≤' => "<=",
        '≥' => ">=",
        '≠' => "!=",
        '≈' | '∝' | '∼' => "~",
        '≡' => "=",
        '≪' => "<<",
        '≫' => ">>",
        '∈' => "in",
        '√' => "sqrt",
        '∞' => "inf",
        '±' => "+-",
        '×' => "x",
        '·' | '•' => "*",
        '○' => "o",
        '…' => "...",
        '→' => "->",
        '←' => "<-",
        '↔' => "<->",
        '⟨' => "<",
        '⟩' => ">",
        '∂' => "d",
        '∫' => "int",
        '′' | '‘' | '’' => "'",
        '″' | '“' | '”' => "\"",
        '°' => "deg",
        '½' => "1/2",
        '¼' => "1/4",
        '¾' => "3/4",
        '⁰' => "^0",
        '¹' => "^1",
        '²' => "^2",
        '³' => "^3",
        '⁴' => "^4",
        '⁵' => "^5",
        '⁶' => "^6",
        '⁷' => "^7",
        '⁸' => "^8",
        '⁹' => "^9",
        '⁻' => "^-",
        '₀' => "0",
        '₁' => "1",
        '₂' => "2",
        '₃' => "3",
        '\u{a0}' | '\u{2009}' | '\u{202f}' => " ",
        'é' | 'è' => "e",
        _ => "?",
    }
}

/// `text` for this terminal: [`to_ascii`] when [`ascii_from_env`], else unchanged.
pub(crate) fn for_terminal(text: &str) -> Cow<'_, str> {
    if ascii_from_env() {
        to_ascii(text)
    } else {
        Cow::Borrowed(text)
    }
}

/// User text as a message quotes it: in double quotes with control characters escaped, and cut
/// to [`QUOTE_MAX`] characters and an ellipsis.
pub(crate) fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_MAX) {
        None => format!("{text:?}"),
        Some((end, _)) => format!("{:?}", format!("{}…", &text[..end])),
    }
}

/// Writes `error: {message}` as one line on stderr.
pub fn error(message: &str) {
    line("error", message);
}

/// Writes `warning: {message}` as one line on stderr.
pub(crate) fn warning(message: &str) {
    line("warning", message);
}

/// `{prefix}: {message}` as one line on stderr: the message's lines joined with spaces, each
/// word longer than [`QUOTE_MAX`] shortened in its middle ([`shorten_word`]), other control
/// characters shown as `?`, cut to [`LINE_MAX`] characters, in ASCII where
/// [`ascii_from_env`]. A failed write is ignored: there is nowhere left to report it, and the
/// exit code still tells.
fn line(prefix: &str, message: &str) {
    let joined: Vec<&str> = message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let mut text: String = joined
        .join(" ")
        .split(' ')
        .map(shorten_word)
        .collect::<Vec<_>>()
        .join(" ")
        .chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    if let Some((end, _)) = text.char_indices().nth(LINE_MAX) {
        text.truncate(end);
        text.push('…');
    }
    let text = for_terminal(&text);
    let _ = writeln!(std::io::stderr().lock(), "{prefix}: {text}");
}

/// A word (a path, a value) of at most [`QUOTE_MAX`] characters: a longer one keeps its first
/// and last halves around an ellipsis, so the words after it (the cause) still fit the line.
fn shorten_word(word: &str) -> Cow<'_, str> {
    let n = word.chars().count();
    if n <= QUOTE_MAX {
        return word.into();
    }
    let head: String = word.chars().take(QUOTE_MAX / 2).collect();
    let tail: String = word.chars().skip(n - (QUOTE_MAX / 2 - 1)).collect();
    format!("{head}…{tail}").into()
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

/// `--marker` and `--color`: the drawing flags of every command that draws charts as text (the
/// dashboard, `hcs snapshot`, `hcs figure`).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub(crate) struct Drawing {
    /// Chart markers; ascii (pure 7-bit) is chosen automatically when the locale is not UTF-8
    /// or TERM is linux or dumb.
    #[arg(long, value_enum)]
    pub(crate) marker: Option<MarkerKind>,
    /// Colour: auto (on a terminal, unless NO_COLOR is set), always, never.
    #[arg(long, value_enum, default_value_t = ColorMode::Auto)]
    pub(crate) color: ColorMode,
}

impl Drawing {
    /// The marker: the flag, else ASCII where the terminal or locale needs it
    /// ([`ascii_from_env`]), else `otherwise`.
    pub(crate) fn marker_or(&self, otherwise: MarkerKind) -> MarkerKind {
        self.marker.unwrap_or(if ascii_from_env() {
            MarkerKind::Ascii
        } else {
            otherwise
        })
    }
}

/// A size `WxH` (`--size`): terminal cells for a text frame or picture, px for an SVG figure;
/// each side a whole number in 1 ..= [`Size::MAX`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    pub width: u16,
    pub height: u16,
}

impl Size {
    /// The largest width or height, in cells or px.
    pub const MAX: u16 = 1000;
    /// Why a `--size` is refused with a data format (csv, json): only a picture has a size.
    pub(crate) const NOT_FOR_DATA: &str =
        "--size sets the size of a picture (text, or --format svg); csv and json have no size";
}

impl std::str::FromStr for Size {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (w, h) = s
            .split_once(['x', 'X'])
            .ok_or_else(|| format!("expected WxH such as 120x40, got {}", quote(s)))?;
        let parse = |v: &str| {
            crate::args::count_in(v, 1, u64::from(Self::MAX), "cells for text, px for SVG")
                .map_err(|why| format!("{} {why}", quote(v)))
        };
        Ok(Self {
            width: parse(w)?,
            height: parse(h)?,
        })
    }
}

/// Whether to colour: `always`/`never` as given; `auto` colours when `tty` and the environment
/// allows it ([`color_from_env`]: NO_COLOR unset or empty, TERM not `dumb`).
pub fn use_color(mode: ColorMode, tty: bool) -> bool {
    match mode {
        ColorMode::Always => true,
        ColorMode::Never => false,
        ColorMode::Auto => tty && color_from_env(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bar of φ̄ (U+0304 after φ) takes no cell, and a start of the text keeps it with its φ.
    #[test]
    fn a_combining_bar_takes_no_cell() {
        assert_eq!("φ̄_s".chars().count(), 4);
        assert_eq!(cells("φ̄_s"), 3);
        assert_eq!(cells("φ̄_s ≈ (2h)^½"), 12);
        assert_eq!(head_in("φ̄_s", 1), "φ̄");
        assert_eq!(head_in("φ̄_s", 2), "φ̄_");
        assert_eq!(head_in("φ̄_s", 0), "");
        assert_eq!(head_in("ab", 5), "ab");
    }

    #[test]
    fn ascii_is_chosen_for_plain_terminals_and_locales() {
        assert!(!ascii_environment(
            Some("xterm-256color"),
            Some("en_US.UTF-8")
        ));
        assert!(!ascii_environment(Some("screen"), Some("C.utf8")));
        assert!(ascii_environment(Some("linux"), Some("en_US.UTF-8")));
        assert!(ascii_environment(Some("dumb"), Some("en_US.UTF-8")));
        assert!(ascii_environment(Some("xterm"), Some("C")));
        assert!(ascii_environment(Some("xterm"), None));
    }

    #[test]
    fn transliteration_is_ascii_and_readable() {
        assert_eq!(
            to_ascii("ξ* = κ(1−α²)/(4√2 h) ∈ [0, 1e6], η̄_s, φ ≥ 0 …"),
            "xi* = kappa(1-alpha^2)/(4sqrt2 h) in [0, 1e6], etabar_s, phi >= 0 ..."
        );
        assert_eq!(
            to_ascii("Δη_s, ∝ √h, n σ³, nσ, σ0, ξ*"),
            "Delta eta_s, ~ sqrt h, n sigma^3, n sigma, sigma0, xi*"
        );
        assert!(to_ascii("漢字 ☃").is_ascii());
        assert!(matches!(to_ascii("plain"), Cow::Borrowed("plain")));
    }

    #[test]
    fn quotes_are_cut_and_escaped() {
        assert_eq!(quote("dark"), "\"dark\"");
        assert_eq!(quote("a\nb\x1b"), "\"a\\nb\\u{1b}\"");
        let long = "é".repeat(10 * QUOTE_MAX);
        let q = quote(&long);
        assert_eq!(q.chars().count(), QUOTE_MAX + 3, "{q}");
        assert!(q.ends_with("…\""));
    }

    /// A long path in a message is shortened in its middle; the words after it stay.
    #[test]
    fn long_words_are_shortened_in_the_middle() {
        let path = format!("/tmp/{}/config.toml", "x".repeat(1000));
        let w = shorten_word(&path);
        assert_eq!(w.chars().count(), QUOTE_MAX);
        assert!(
            w.starts_with("/tmp/xx") && w.ends_with("x/config.toml"),
            "{w}"
        );
        assert_eq!(shorten_word("short"), "short");
    }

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
