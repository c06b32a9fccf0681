//! The chart description every output draws: panels with their axes (linear or log, bounds in
//! data coordinates), curves (label, parameters, stroke, points in data coordinates), marked
//! points and the current point. It holds no colours, glyphs or cells: [`text`] draws it into
//! a ratatui buffer (the dashboard, `hcs figure`, `hcs snapshot`), [`svg`] into an SVG
//! document, and the exported data
//! (`hcs export`, `s`) are these values as computed.
//!
//! - [`text`]: the text renderer (log axes as whole decades, legend, strokes, marker);
//! - [`svg`]: the vector renderer (a figure for a paper: `hcs figure --format svg`);
//! - [`grid`]: how several charts share an area;
//! - [`ascii`]: the 7-bit transliteration of a drawn buffer.

pub mod ascii;
mod font;
pub mod grid;
pub mod svg;
pub mod text;

pub use text::{decade_bounds, nice_ceil, nice_step};

use serde::{Serialize, Serializer};

/// How an axis maps values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Decades equally spaced; bounds are whole decades.
    Log,
    #[default]
    Linear,
}

/// How a curve is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    /// Dashes (asymptotes).
    Dashed,
    /// Dots (comparison lines, crossovers).
    Dotted,
    /// A dash and one dot (the paper's Fig. 12, "–·–").
    DashDot,
    /// A dash and two dots (the paper's Fig. 12, "–··–").
    DashDotDot,
    /// Points, not a line: each point a segment of length 0 between NaN breaks (a scatter, such
    /// as the particles of a slab).
    Points,
}

/// What a curve is to its chart, for a renderer to choose its ink: `Auto` takes the next of the
/// renderer's inks in order; the others are the chart's main quantity, a second quantity, a
/// reference line (an asymptote, a comparison) and a highlighted guide (a crossover).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Role {
    #[default]
    Auto,
    Main,
    Second,
    Reference,
    Highlight,
}

/// One chart: its title, axes, curves, marked points, the current point, and what is shown
/// instead of what cannot be plotted. Labels are written in Unicode with the paper's symbols; a
/// renderer transliterates them where it must.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Panel {
    pub title: String,
    /// The title used where `title` does not fit (`None`: `title`).
    #[serde(skip)]
    pub short_title: Option<String>,
    pub x: AxisSpec,
    pub y: AxisSpec,
    pub curves: Vec<Curve>,
    /// Points marked with circles (the paper's marks) or their own symbols.
    pub marks: Vec<Mark>,
    /// What the marks drawn as circles are, as the legend lists them, with a circle (`None`: not
    /// listed). A curve of the same name (the marks' error bars) is listed in that row only.
    #[serde(skip)]
    pub marks_label: Option<String>,
    /// The point at the current parameters (the dashboard's scenes only).
    pub now: Option<Mark>,
    /// Shown at the foot of the plot: why the current point is off the axes, why there is
    /// nothing to plot, or where a theory drawn is outside its validity (in the JSON too, when
    /// there is one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// One unit of y is drawn as long as one unit of x (a map: a square of the data is a
    /// square on screen), the plot centred in its rectangle; false: the plot fills it.
    #[serde(skip)]
    pub equal_scale: bool,
}

/// Whether a legend lists a curve named `name` in a row of its own: it is named, and not as
/// the marks are ([`Panel::marks_label`]: their error bars, which the marks' row stands for,
/// with the glyph drawn for them).
pub(crate) fn listed_apart(name: &str, marks_label: Option<&str>) -> bool {
    !name.is_empty() && Some(name) != marks_label
}

/// A terminal cell's height over its width, about 2 in the usual fonts (a braille cell's 2×4
/// dots are then equally spaced both ways).
pub const CELL_ASPECT: f64 = 2.0;

impl Panel {
    /// The plot's height over its width when [`Panel::equal_scale`]: the span of y over the
    /// span of x as plotted (decades on a log axis); `None` otherwise or for an empty span.
    pub fn aspect(&self) -> Option<f64> {
        let span = |a: &AxisSpec| match a.scale {
            Scale::Linear => a.bounds[1] - a.bounds[0],
            Scale::Log => (a.bounds[1] / a.bounds[0]).log10(),
        };
        let a = span(&self.y) / span(&self.x);
        (self.equal_scale && a.is_finite() && a > 0.0).then_some(a)
    }
}

/// The largest width × height within `width` × `height` whose height over width is `aspect`
/// (all in one unit of length).
pub(crate) fn fit(width: f64, height: f64, aspect: f64) -> (f64, f64) {
    if height > width * aspect {
        (width, width * aspect)
    } else {
        (height / aspect, height)
    }
}

/// An axis: label, scale and bounds in data coordinates (whole decades on a log axis).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct AxisSpec {
    pub label: String,
    #[serde(serialize_with = "scale_name")]
    pub scale: Scale,
    pub bounds: [f64; 2],
}

/// A curve: label, the parameters it was computed at, stroke and points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    pub label: String,
    #[serde(serialize_with = "param_map")]
    pub params: Vec<(String, f64)>,
    #[serde(serialize_with = "stroke_name")]
    pub stroke: Stroke,
    /// (x, y) in data coordinates (a value that is not finite, ±∞ or NaN: a break in the drawn
    /// curve).
    #[serde(serialize_with = "crate::real::json_points")]
    pub points: Vec<[f64; 2]>,
    #[serde(skip)]
    pub role: Role,
}

/// A marked point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mark {
    pub label: String,
    #[serde(serialize_with = "crate::real::json")]
    pub x: f64,
    #[serde(serialize_with = "crate::real::json")]
    pub y: f64,
    /// Drawn as this character instead of a circle (`hcs bench`'s method letters, which its
    /// table names).
    #[serde(skip)]
    pub(crate) symbol: Option<char>,
}

/// A note in lines that `fits`: the note, or, when it is too wide, the note broken after each
/// colon when every part then fits, else the whole note broken between words ([`wrap_words`]:
/// no line left with a word or two before a colon).
pub(crate) fn note_lines(note: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    if fits(note) {
        return vec![note.to_string()];
    }
    let parts: Vec<String> = note
        .split_inclusive(':')
        .map(|part| part.trim().to_string())
        .filter(|part| !part.is_empty())
        .collect();
    if parts.iter().all(|part| fits(part)) {
        parts
    } else {
        wrap_words(note, fits)
    }
}

/// `text` broken between words into lines that `fits`, each as long as it can be (a word too
/// wide stands alone, for the renderer to cut); no line for a text without words.
pub(crate) fn wrap_words(text: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if line.is_empty() {
            line.push_str(word);
            continue;
        }
        let longer = format!("{line} {word}");
        if fits(&longer) {
            line = longer;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// The double nearest 10^`e` (parsed from `1e{e}`; `powf` may be an ulp off): the bounds of a
/// log axis.
pub fn decade(e: i32) -> f64 {
    format!("1e{e}").parse().unwrap_or_else(|_| 10f64.powi(e))
}

/// Whole-decade bounds, as data, covering the positive values of `values` (at most
/// `max_decades` decades counted down from the top; see [`decade_bounds`]).
pub(crate) fn log_bounds_of(values: impl Iterator<Item = f64>, max_decades: f64) -> [f64; 2] {
    let logs = values.filter(|v| *v > 0.0).map(f64::log10);
    decade_bounds(logs, max_decades).map(|e| decade(e as i32))
}

/// The name of a stroke in the exported data.
pub fn stroke_label(s: Stroke) -> &'static str {
    match s {
        Stroke::Solid => "solid",
        Stroke::Dashed => "dashed",
        Stroke::Dotted => "dotted",
        Stroke::DashDot => "dash-dot",
        Stroke::DashDotDot => "dash-dot-dot",
        Stroke::Points => "points",
    }
}

/// The name of a scale in the exported data.
pub fn scale_label(s: Scale) -> &'static str {
    match s {
        Scale::Log => "log",
        Scale::Linear => "linear",
    }
}

fn stroke_name<S: Serializer>(s: &Stroke, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(stroke_label(*s))
}

fn scale_name<S: Serializer>(s: &Scale, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(scale_label(*s))
}

/// Parameters as a JSON object, the values by [`crate::real`] (Fig. 12's δ = −∞ is `"-inf"`).
fn param_map<S: Serializer>(params: &[(String, f64)], ser: S) -> Result<S::Ok, S::Error> {
    ser.collect_map(params.iter().map(|(k, v)| (k, crate::real::Real(*v))))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A note is one line when it fits, else broken after colons when the parts fit, else
    /// between words.
    #[test]
    fn notes_break_after_colons_then_between_words() {
        let within = |width: usize| move |line: &str| crate::term::cells(line) <= width;
        let note = "h > 0.1: Fokker–Planck off by > 1 %";
        assert_eq!(note_lines(note, within(40)), [note]);
        assert_eq!(
            note_lines(note, within(30)),
            ["h > 0.1:", "Fokker–Planck off by > 1 %"]
        );
        // A part too wide for a line: the whole note between words, not a colon's short line.
        assert_eq!(
            note_lines(note, within(14)),
            ["h > 0.1:", "Fokker–Planck", "off by > 1 %"]
        );
        assert_eq!(
            note_lines("a note of width ~√h: short", within(12)),
            ["a note of", "width ~√h:", "short"]
        );
        assert_eq!(
            note_lines("a long note of width ~√h: and more words", within(16)),
            ["a long note of", "width ~√h: and", "more words"]
        );
        // A word wider than the room stays whole, on its own line.
        assert_eq!(
            note_lines("see Fokker–Planck", within(5)),
            ["see", "Fokker–Planck"]
        );
        for lines in [3, 10, 25, 60].map(|c| note_lines(note, within(c))) {
            assert_eq!(lines.join(" "), note, "no word lost or added");
        }
    }
}
