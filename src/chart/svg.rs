//! The SVG renderer: a sheet of panels as a vector figure for a paper or slides.
//!
//! White background; each panel a framed plot with ticks on all four sides, log axes in
//! whole decades labelled 10⁻⁸ … 10⁰ (the exponent a raised `<tspan>`) with minor ticks at
//! 2…9 × 10ᵏ, linear axes on the text renderer's tick rules; the paper's symbols in the axis
//! labels (`φ_s` set as φ with a subscript s); one `<path>` per curve (a break in the data
//! starts a new subpath), clipped to the plot; strokes told apart by dash pattern as well as
//! colour (the colours are the Okabe–Ito palette, which stays distinct in colour blindness,
//! and the dashes keep curves apart in greyscale); the paper's marks as open circles (a mark with a symbol as that letter), the
//! current point as a filled one; a legend in the plot corner the curves cross least; the
//! title above and the caption (with the parameters) below.
//!
//! Coordinates are user units of 1 px (the `width`/`height` given); curves are written as
//! sampled, vertex for vertex, to 0.01 px. Each curve's path carries `data-panel` and
//! `data-curve` (indices into the panels) and each plot rectangle `class="plot"`, so a reader
//! can map the path back to the data.

use super::text::{linear_label, listable, nice_step, shorten};
use super::{Panel, Role, Scale, Stroke};
use std::fmt::Write;

/// What one SVG holds: a title, panels and a caption, at `width` × `height` px.
pub struct Sheet<'a> {
    pub(crate) title: &'a str,
    pub(crate) caption: &'a str,
    /// The title drawn above the panels and the caption below them; without, the panels alone
    /// (for a paper, whose own caption says them), the document's `<title>` still the title.
    pub(crate) framed: bool,
    pub(crate) panels: &'a [Panel],
    pub(crate) width: u32,
    pub(crate) height: u32,
}

/// The colours of curves by role; `Auto` takes [`PALETTE`] in order.
const BLACK: &str = "#000000";
/// Okabe–Ito: black, blue, vermillion, bluish green, reddish purple, orange, sky blue.
const PALETTE: [&str; 7] = [
    BLACK, "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
];

const FONT: &str = "font-family=\"'Times New Roman', Times, 'DejaVu Serif', serif\"";
const TITLE_PX: f64 = 15.0;
const LABEL_PX: f64 = 13.0;
const TICK_PX: f64 = 11.0;
const CAPTION_PX: f64 = 11.0;

/// The dash pattern of a stroke (`None`: solid), in px.
fn dashes(s: Stroke) -> Option<&'static str> {
    match s {
        Stroke::Solid => None,
        Stroke::Dashed => Some("7 4"),
        Stroke::Dotted => Some("1.2 3"),
        Stroke::DashDot => Some("7 3 1.2 3"),
        Stroke::DashDotDot => Some("7 3 1.2 3 1.2 3"),
        // Dots with round caps: a point's segment of length 0 is one, the legend's sample a row.
        Stroke::Points => Some("0 4"),
    }
}

/// `s` escaped for XML text and attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// A piece of a label: text on the line, or raised or lowered at 75 % of the size.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece<'a> {
    Text(char),
    Sub(&'a str),
    Sup(&'a str),
}

/// A label's pieces: `_x` (a run of letters, digits and `*`) a subscript, `^x` or `^(…)` a
/// superscript (without the parentheses); a `_` or `^` with nothing after it is text.
fn pieces(label: &str) -> Vec<Piece<'_>> {
    let mut out = Vec::new();
    let mut rest = label;
    while let Some(c) = rest.chars().next() {
        let after = &rest[c.len_utf8()..];
        let (run, next) = match c {
            '^' if after.starts_with('(') => {
                let end = after.find(')').unwrap_or(after.len());
                (&after[1..end], &after[(end + 1).min(after.len())..])
            }
            '_' | '^' => {
                let end = after
                    .find(|d: char| !(d.is_alphanumeric() || d == '*'))
                    .unwrap_or(after.len());
                (&after[..end], &after[end..])
            }
            _ => ("", after),
        };
        out.push(match c {
            _ if run.is_empty() => Piece::Text(c),
            '_' => Piece::Sub(run),
            _ => Piece::Sup(run),
        });
        rest = if run.is_empty() { after } else { next };
    }
    out
}

/// A label's numbers as a paper sets them: a sign as the minus −, and a number in exponent form
/// (the terminal's `1e-3`, `2.5e6`) as 10^(−3), 2.5×10^(6). A number is a run of digits with at
/// most one `.` that no letter, digit or `.` adjoins; a sign is a `-` before a digit, `.` or ∞
/// at the start or after a space, `(`, `=`, `,` or `[` (so `n1*-like` and `x−y` stay as they are).
fn typeset(label: &str) -> String {
    let chars: Vec<char> = label.chars().collect();
    let word = |c: Option<&char>| c.is_some_and(|c| c.is_alphanumeric() || *c == '.');
    let digits = |from: usize| (from..chars.len()).find(|&k| !chars[k].is_ascii_digit());
    let mut out = String::with_capacity(label.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let opens = i == 0 || matches!(chars[i - 1], ' ' | '(' | '=' | ',' | '[');
        if c == '-'
            && opens
            && chars
                .get(i + 1)
                .is_some_and(|d| d.is_ascii_digit() || *d == '.' || *d == '∞')
        {
            out.push('\u{2212}');
            i += 1;
            continue;
        }
        if c.is_ascii_digit() && !word(i.checked_sub(1).map(|k| &chars[k])) {
            // The mantissa: digits, optionally a '.' and more digits.
            let mut end = digits(i).unwrap_or(chars.len());
            if chars.get(end) == Some(&'.') {
                end = digits(end + 1).unwrap_or(chars.len());
            }
            let sign = usize::from(matches!(chars.get(end + 1), Some('-' | '+')));
            let exp_from = end + 1 + sign;
            let exp_end = digits(exp_from).unwrap_or(chars.len());
            let exponent =
                chars.get(end) == Some(&'e') && exp_end > exp_from && !word(chars.get(exp_end));
            if exponent {
                let mantissa: String = chars[i..end].iter().collect();
                let power: String = chars[exp_from..exp_end].iter().collect();
                let minus = if chars[end + 1] == '-' {
                    "\u{2212}"
                } else {
                    ""
                };
                if mantissa != "1" {
                    out.push_str(&mantissa);
                    out.push('×');
                }
                let _ = write!(out, "10^({minus}{power})");
                i = exp_end;
                continue;
            }
            out.extend(&chars[i..end]);
            i = end;
            continue;
        }
        out.push(c);
        i += 1;
    }
    out
}

/// A label as SVG text content ([`pieces`] of it [`typeset`]): each sub- or superscript a
/// `<tspan>` shifted by `dy` and shifted back after.
pub(crate) fn rich(label: &str) -> String {
    let mut out = String::new();
    let label = typeset(label);
    for piece in pieces(&label) {
        let (run, dy) = match piece {
            Piece::Text(c) => {
                out.push_str(&escape(c.encode_utf8(&mut [0; 4])));
                continue;
            }
            Piece::Sub(run) => (run, 0.3),
            Piece::Sup(run) => (run, -0.45),
        };
        let _ = write!(
            out,
            "<tspan dy=\"{dy}em\" font-size=\"75%\">{}</tspan><tspan dy=\"{}em\">\u{200B}</tspan>",
            escape(run),
            -dy
        );
    }
    out
}

/// 10^e as SVG text: "10" and the exponent raised (− for minus).
fn decade_text(e: i32) -> String {
    let exp = if e < 0 {
        format!("\u{2212}{}", -e)
    } else {
        e.to_string()
    };
    format!(
        "10<tspan dy=\"-0.45em\" font-size=\"75%\">{exp}</tspan><tspan dy=\"0.45em\">\u{200B}</tspan>"
    )
}

/// The map of one axis onto a pixel span.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AxisMap {
    pub(crate) scale: Scale,
    /// Bounds in plotted coordinates (log10 on a log axis).
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    /// Pixel of `lo` and of `hi`.
    pub(crate) from: f64,
    pub(crate) to: f64,
}

impl AxisMap {
    /// An axis with data bounds `bounds` drawn from pixel `from` to `to`.
    pub(crate) fn new(scale: Scale, bounds: [f64; 2], from: f64, to: f64) -> Self {
        let [lo, hi] = match scale {
            Scale::Linear => bounds,
            // Decades are whole: log10 of the double nearest 10^k may be off by an ulp.
            Scale::Log => bounds.map(|b| b.log10().round()),
        };
        Self {
            scale,
            lo,
            hi,
            from,
            to,
        }
    }

    /// The plotted coordinate of a data value (NaN where a log axis has none).
    pub(crate) fn plotted(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log if v > 0.0 => v.log10(),
            Scale::Log => f64::NAN,
        }
    }

    /// The pixel of a data value (NaN where it has none).
    pub(crate) fn px(&self, v: f64) -> f64 {
        let t = (self.plotted(v) - self.lo) / (self.hi - self.lo);
        self.from + t * (self.to - self.from)
    }

    fn px_plotted(&self, t: f64) -> f64 {
        self.from + (t - self.lo) / (self.hi - self.lo) * (self.to - self.from)
    }

    /// Major ticks (plotted coordinate, label) and minor ticks (plotted coordinate).
    fn ticks(&self, max_labels: usize) -> (Vec<(f64, String)>, Vec<f64>) {
        let span = self.hi - self.lo;
        let none = (Vec::new(), Vec::new());
        match self.scale {
            Scale::Log if !listable(self.lo, self.hi, 1.0) => none,
            Scale::Log => {
                let (a, b) = (self.lo.ceil() as i32, self.hi.floor() as i32);
                let stride = [1, 2, 3, 4, 5, 10, 20, 50, 100]
                    .into_iter()
                    .find(|&k| ((b - a) / k + 1) as usize <= max_labels)
                    .unwrap_or(100);
                let major = (a..=b)
                    .filter(|e| (e - b).rem_euclid(stride) == 0)
                    .map(|e| (f64::from(e), decade_text(e)))
                    .collect();
                // Unlabelled decades as minor ticks, unless they would crowd into a bar (at
                // most ten a label, a few px apart).
                let mut minor: Vec<f64> = (a..=b)
                    .filter(|e| (e - b).rem_euclid(stride) != 0 && b - a <= 10 * max_labels as i32)
                    .map(f64::from)
                    .collect();
                if stride == 1 && b - a <= 12 {
                    for e in (a - 1)..=b {
                        for m in 2..=9 {
                            let t = f64::from(e) + f64::from(m).log10();
                            if t > self.lo && t < self.hi {
                                minor.push(t);
                            }
                        }
                    }
                }
                (major, minor)
            }
            Scale::Linear => {
                let step = nice_step(span, max_labels.saturating_sub(1).max(1));
                if !listable(self.lo, self.hi, step) {
                    return none;
                }
                let first = (self.lo / step - 1e-9).ceil() as i64;
                let last = (self.hi / step + 1e-9).floor() as i64;
                let major = (first..=last)
                    .map(|i| {
                        let v = i as f64 * step;
                        (v, linear_label(v, step).replace('-', "\u{2212}"))
                    })
                    .collect();
                let minor = (first * 2 - 1..=last * 2 + 1)
                    .filter(|i| i % 2 != 0)
                    .map(|i| i as f64 * step / 2.0)
                    .filter(|&t| t > self.lo && t < self.hi)
                    .collect();
                (major, minor)
            }
        }
    }
}

/// The colour of curve `i` of a panel.
fn colour(role: Role, i: usize) -> &'static str {
    match role {
        Role::Auto => PALETTE[i % PALETTE.len()],
        Role::Main => BLACK,
        Role::Second => PALETTE[1],
        Role::Reference => "#555555",
        Role::Highlight => PALETTE[2],
    }
}

/// How a mark is drawn (an open circle) and the current point (a filled one), on the plot and
/// in the legend.
const MARK_LOOK: &str = "r=\"3.5\" fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"1.2\"";
const NOW_LOOK: &str = "r=\"3.5\" fill=\"#000000\"";

/// The least gap between the titles of two panels side by side (px).
const TITLE_GAP: f64 = 12.0;

/// Margins of a panel's plot inside its cell: left, right, top, bottom (px).
const MARGIN: [f64; 4] = [62.0, 14.0, 26.0, 44.0];

/// The plot rectangle (x, y, w, h) of a panel drawn in the cell (x, y, w, h).
pub(crate) fn plot_rect(cell: [f64; 4]) -> [f64; 4] {
    let [x, y, w, h] = cell;
    [
        x + MARGIN[0],
        y + MARGIN[2],
        (w - MARGIN[0] - MARGIN[1]).max(10.0),
        (h - MARGIN[2] - MARGIN[3]).max(10.0),
    ]
}

/// The columns and rows of cells for `n` panels: one column for one panel, else two.
fn grid(n: usize) -> (usize, usize) {
    let cols = if n <= 1 { 1 } else { 2 };
    (cols, n.div_ceil(cols).max(1))
}

/// Cells (x, y, w, h) for `n` panels in `area` ([`grid`]).
fn cells(n: usize, area: [f64; 4]) -> Vec<[f64; 4]> {
    let (cols, rows) = grid(n);
    let (w, h) = (area[2] / cols as f64, area[3] / rows as f64);
    (0..n)
        .map(|i| {
            [
                area[0] + (i % cols) as f64 * w,
                area[1] + (i / cols) as f64 * h,
                w,
                h,
            ]
        })
        .collect()
}

/// `text` broken at spaces into lines at most `room` px wide in a font of `font_px` (a word
/// wider stands alone).
fn wrap(text: &str, room: f64, font_px: f64) -> Vec<String> {
    super::wrap_words(text, |line| text_px(line, font_px) <= room)
}

/// A pixel coordinate as written.
fn c(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The least cell a panel is laid out in (px): a smaller sheet is laid out larger, as much as
/// this needs, and drawn scaled down to its size (its text with it), so that labels, legends
/// and titles keep their room.
const LEAST_CELL: [f64; 2] = [320.0, 200.0];

/// The room the sheet's title and a two-line caption take (px), for [`layout_scale`].
const FRAME_PX: f64 = TITLE_PX + 14.0 + 2.0 * (CAPTION_PX + 3.0) + 8.0;

/// The factor ≥ 1 by which a sheet of `n` panels, `w` × `h` px, is laid out larger so that each
/// panel's cell is at least [`LEAST_CELL`].
fn layout_scale(n: usize, w: f64, h: f64) -> f64 {
    let (cols, rows) = grid(n);
    let across = LEAST_CELL[0] * cols as f64 / w;
    // Solving k h − FRAME_PX ≥ rows · LEAST_CELL[1] for k.
    let down = (rows as f64 * LEAST_CELL[1] + FRAME_PX) / h;
    across.max(down).max(1.0)
}

/// The sheet as an SVG document.
pub fn render(sheet: &Sheet) -> String {
    let k = layout_scale(
        sheet.panels.len(),
        f64::from(sheet.width),
        f64::from(sheet.height),
    );
    // Whole pixels, as every coordinate is written to 0.01 px.
    let (w, h) = (
        (f64::from(sheet.width) * k).ceil(),
        (f64::from(sheet.height) * k).ceil(),
    );
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
         width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" {FONT}>",
        sheet.width,
        sheet.height,
        c(w),
        c(h)
    );
    let _ = writeln!(out, "<title>{}</title>", escape(sheet.title));
    let _ = writeln!(
        out,
        "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>"
    );
    let mut top = 6.0;
    if sheet.framed && !sheet.title.is_empty() {
        let _ = writeln!(
            out,
            "<text class=\"title\" x=\"{}\" y=\"{}\" font-size=\"{TITLE_PX}\" text-anchor=\"middle\" font-weight=\"bold\">{}</text>",
            c(w / 2.0),
            c(top + TITLE_PX),
            rich(sheet.title)
        );
        top += TITLE_PX + 8.0;
    }
    let caption = if sheet.framed {
        wrap(sheet.caption, w - 20.0, CAPTION_PX)
    } else {
        Vec::new()
    };
    let caption_h = caption.len() as f64 * (CAPTION_PX + 3.0) + 8.0;
    let area = [0.0, top, w, (h - top - caption_h).max(40.0)];
    for (i, (panel, cell)) in sheet
        .panels
        .iter()
        .zip(cells(sheet.panels.len(), area))
        .enumerate()
    {
        draw_panel(&mut out, panel, i, cell);
    }
    if !caption.is_empty() {
        let _ = write!(
            out,
            "<text class=\"caption\" x=\"10\" y=\"{}\" font-size=\"{CAPTION_PX}\">",
            c(area[1] + area[3] + 4.0)
        );
        for line in &caption {
            let _ = write!(
                out,
                "<tspan x=\"10\" dy=\"{}\">{}</tspan>",
                CAPTION_PX + 3.0,
                rich(line)
            );
        }
        out.push_str("</text>\n");
    }
    out.push_str("</svg>\n");
    out
}

fn draw_panel(out: &mut String, p: &Panel, index: usize, cell: [f64; 4]) {
    let [px, py, pw, ph] = plot_rect(cell);
    // The title's room: centred over the plot, it may reach the cell's nearer edge, less a gap
    // to the next cell's title. A title wider gives way to the short one when there is one.
    let centre = px + pw / 2.0;
    let room = 2.0 * (centre - cell[0]).min(cell[0] + cell[2] - centre) - TITLE_GAP;
    let title = match &p.short_title {
        Some(short) if text_px(&p.title, LABEL_PX) > room => short,
        _ => &p.title,
    };
    let title = fit_text(title, room, LABEL_PX);
    // With equal scales, the largest plot of its aspect, centred.
    let (fw, fh) = p.aspect().map_or((pw, ph), |a| super::fit(pw, ph, a));
    let [px, py, pw, ph] = [px + (pw - fw) / 2.0, py + (ph - fh) / 2.0, fw, fh];
    let xm = AxisMap::new(p.x.scale, p.x.bounds, px, px + pw);
    let ym = AxisMap::new(p.y.scale, p.y.bounds, py + ph, py);
    let _ = writeln!(out, "<g class=\"panel\" data-panel=\"{index}\">");
    let clip = format!("clip{index}");
    let _ = writeln!(
        out,
        "<clipPath id=\"{clip}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        c(px),
        c(py),
        c(pw),
        c(ph)
    );
    let _ = writeln!(
        out,
        "<text class=\"panel-title\" x=\"{}\" y=\"{}\" font-size=\"{LABEL_PX}\" text-anchor=\"middle\">{}</text>",
        c(px + pw / 2.0),
        c(py - 9.0),
        rich(&title)
    );
    // Ticks, inward on all four sides, labels left and below.
    let mut ticks = String::new();
    let (xmajor, xminor) = xm.ticks(((pw / 55.0) as usize).clamp(2, 9));
    let (ymajor, yminor) = ym.ticks(((ph / 28.0) as usize).clamp(2, 9));
    for (t, label) in &xmajor {
        let x = xm.px_plotted(*t);
        let _ = write!(ticks, "M{} {}v-6M{} {}v6", c(x), c(py + ph), c(x), c(py));
        let _ = writeln!(
            out,
            "<text class=\"tick\" x=\"{}\" y=\"{}\" font-size=\"{TICK_PX}\" text-anchor=\"middle\">{label}</text>",
            c(x),
            c(py + ph + TICK_PX + 5.0)
        );
    }
    for t in &xminor {
        let x = xm.px_plotted(*t);
        let _ = write!(ticks, "M{} {}v-3M{} {}v3", c(x), c(py + ph), c(x), c(py));
    }
    for (t, label) in &ymajor {
        let y = ym.px_plotted(*t);
        let _ = write!(ticks, "M{} {}h6M{} {}h-6", c(px), c(y), c(px + pw), c(y));
        let _ = writeln!(
            out,
            "<text class=\"tick\" x=\"{}\" y=\"{}\" font-size=\"{TICK_PX}\" text-anchor=\"end\">{label}</text>",
            c(px - 4.0),
            c(y + TICK_PX * 0.35)
        );
    }
    for t in &yminor {
        let y = ym.px_plotted(*t);
        let _ = write!(ticks, "M{} {}h3M{} {}h-3", c(px), c(y), c(px + pw), c(y));
    }
    let _ = writeln!(
        out,
        "<path class=\"ticks\" d=\"{ticks}\" stroke=\"#000000\" stroke-width=\"0.8\" fill=\"none\"/>"
    );
    let _ = writeln!(
        out,
        "<text class=\"axis-label\" x=\"{}\" y=\"{}\" font-size=\"{LABEL_PX}\" text-anchor=\"middle\" font-style=\"italic\">{}</text>",
        c(px + pw / 2.0),
        c(py + ph + TICK_PX + LABEL_PX + 12.0),
        rich(&p.x.label)
    );
    let _ = writeln!(
        out,
        "<text class=\"axis-label\" transform=\"translate({} {}) rotate(-90)\" font-size=\"{LABEL_PX}\" text-anchor=\"middle\" font-style=\"italic\">{}</text>",
        c(px - 46.0),
        c(py + ph / 2.0),
        rich(&p.y.label)
    );
    // Curves: one path each, clipped.
    let _ = writeln!(out, "<g clip-path=\"url(#{clip})\">");
    for (i, curve) in p.curves.iter().enumerate() {
        let mut d = String::new();
        let mut pen_down = false;
        for pt in &curve.points {
            let (x, y) = (xm.px(pt[0]), ym.px(pt[1]));
            if x.is_finite() && y.is_finite() {
                let _ = write!(d, "{}{} {}", if pen_down { "L" } else { "M" }, c(x), c(y));
                pen_down = true;
            } else {
                pen_down = false;
            }
        }
        let dash = dashes(curve.stroke)
            .map(|d| format!(" stroke-dasharray=\"{d}\""))
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "<path class=\"curve\" data-panel=\"{index}\" data-curve=\"{i}\" d=\"{d}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.4\" stroke-linecap=\"round\" stroke-linejoin=\"round\"{dash}><title>{}</title></path>",
            colour(curve.role, i),
            escape(&curve.label)
        );
    }
    for m in &p.marks {
        let (x, y) = (xm.px(m.x), ym.px(m.y));
        if m.symbol.is_none() && x.is_finite() && y.is_finite() {
            let _ = writeln!(
                out,
                "<circle class=\"mark\" cx=\"{}\" cy=\"{}\" {MARK_LOOK}/>",
                c(x),
                c(y)
            );
        }
    }
    if let Some(m) = &p.now {
        let (x, y) = (xm.px(m.x), ym.px(m.y));
        if x.is_finite() && y.is_finite() {
            let _ = writeln!(
                out,
                "<circle class=\"now\" cx=\"{}\" cy=\"{}\" {NOW_LOOK}/>",
                c(x),
                c(y)
            );
        }
    }
    out.push_str("</g>\n");
    // Marks drawn as symbols: unclipped, so that one on the plot's edge (a failed method at
    // the top) stays whole, but only within the plot.
    let within = |v: f64, lo: f64, len: f64| (lo - 1e-9..=lo + len + 1e-9).contains(&v);
    for m in &p.marks {
        let (x, y) = (xm.px(m.x), ym.px(m.y));
        if let Some(symbol) = m.symbol.filter(|_| within(x, px, pw) && within(y, py, ph)) {
            let _ = writeln!(
                out,
                "<text class=\"mark\" x=\"{}\" y=\"{}\" font-size=\"{LABEL_PX}\" text-anchor=\"middle\" font-weight=\"bold\">{}<title>{}</title></text>",
                c(x),
                c(y + LABEL_PX * 0.35),
                escape(&symbol.to_string()),
                escape(&m.label)
            );
        }
    }
    let _ = writeln!(
        out,
        "<rect class=\"plot\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\" stroke-width=\"0.8\"/>",
        c(px),
        c(py),
        c(pw),
        c(ph)
    );
    legend(out, p, &xm, &ym, [px, py, pw, ph]);
    // The note over the curves, on a white halo that keeps it legible (the same text outlined
    // in white, drawn first as an element of its own: renderers without `paint-order`, such as
    // librsvg before 2.50, would paint a single element's outline over its letters); in lines
    // ([`super::note_lines`]) when it is wider than the plot.
    if let Some(note) = &p.note {
        let room = pw - 8.0;
        let lines = super::note_lines(note, |line| text_px(line, TICK_PX) <= room);
        for (k, line) in lines.iter().enumerate() {
            let up = (lines.len() - 1 - k) as f64 * (TICK_PX + 3.0);
            let (x, y) = (c(px + pw / 2.0), c(py + ph - 8.0 - up));
            let text = rich(&fit_text(line, room, TICK_PX));
            let _ = writeln!(
                out,
                "<text class=\"note-halo\" x=\"{x}\" y=\"{y}\" font-size=\"{TICK_PX}\" text-anchor=\"middle\" fill=\"#ffffff\" stroke=\"#ffffff\" stroke-width=\"3\" stroke-linejoin=\"round\" aria-hidden=\"true\">{text}</text>\n<text class=\"note\" x=\"{x}\" y=\"{y}\" font-size=\"{TICK_PX}\" text-anchor=\"middle\">{text}</text>",
            );
        }
    }
    out.push_str("</g>\n");
}

/// `text` as it is when it is at most `room` px wide in a font of `font_px`, else shortened
/// ([`shorten`]: after a whole clause or word, with an ellipsis) to the most that is.
fn fit_text(text: &str, room: f64, font_px: f64) -> String {
    if text_px(text, font_px) <= room {
        return text.to_string();
    }
    (1..crate::term::cells(text))
        .rev()
        .map(|n| shorten(text, n, true))
        .find(|s| text_px(s, font_px) <= room)
        .unwrap_or_default()
}

/// The width of label `text` as [`rich`] draws it in a font of `font_px`, at most: the sum of
/// its characters' advance widths in DejaVu Serif, the widest of the fonts named
/// ([`super::font`]; a character it lacks counts as its widest), sub- and superscripts at 75 %.
fn text_px(text: &str, font_px: f64) -> f64 {
    use super::font::{ASCII, OTHERS, WIDEST};
    let width = |c: char| match c {
        ' '..='~' => ASCII[c as usize - 0x20],
        _ => OTHERS
            .binary_search_by_key(&c, |&(d, _)| d)
            .map_or(WIDEST, |k| OTHERS[k].1),
    };
    let em = |run: &str| -> f64 { run.chars().map(|c| f64::from(width(c))).sum() };
    let total: f64 = pieces(&typeset(text))
        .into_iter()
        .map(|p| match p {
            Piece::Text(c) => f64::from(width(c)),
            Piece::Sub(run) | Piece::Sup(run) => 0.75 * em(run),
        })
        .sum();
    total * font_px / 1000.0
}

/// The legend: a sample of each labelled curve's stroke and its label (not the marks' error
/// bars, [`super::listed_apart`]), the marks' circle when they are listed, and the current
/// point, in the corner of the plot where the fewest curve points fall.
fn legend(out: &mut String, p: &Panel, xm: &AxisMap, ym: &AxisMap, rect: [f64; 4]) {
    let [px, py, pw, ph] = rect;
    let entries: Vec<(usize, &super::Curve)> = p
        .curves
        .iter()
        .enumerate()
        .filter(|(_, c)| super::listed_apart(&c.label, p.marks_label.as_deref()))
        .collect();
    let marks = p.marks_label.as_deref();
    let rows = entries.len() + usize::from(marks.is_some()) + usize::from(p.now.is_some());
    if rows == 0 {
        return;
    }
    let row_h = TICK_PX + 4.0;
    // The widest label, the marks' and "now".
    let text = entries
        .iter()
        .map(|(_, c)| c.label.as_str())
        .chain(marks)
        .map(|l| text_px(l, TICK_PX))
        .fold(text_px("now", TICK_PX), f64::max);
    // Labels wider than the plot leaves them are shortened.
    let room = text.min(pw - 30.0);
    let (lw, lh) = (30.0 + room, rows as f64 * row_h + 6.0);
    let corners = [
        (px + pw - lw - 4.0, py + 4.0),
        (px + 4.0, py + 4.0),
        (px + pw - lw - 4.0, py + ph - lh - 4.0),
        (px + 4.0, py + ph - lh - 4.0),
    ];
    let inside = |(x, y): (f64, f64), (cx, cy): (f64, f64)| {
        x >= cx && x <= cx + lw && y >= cy && y <= cy + lh
    };
    let busy = |corner: (f64, f64)| {
        p.curves
            .iter()
            .flat_map(|c| &c.points)
            .filter(|pt| inside((xm.px(pt[0]), ym.px(pt[1])), corner))
            .count()
    };
    let (lx, ly) = corners
        .into_iter()
        .min_by_key(|&c| busy(c))
        .unwrap_or(corners[0]);
    let _ = writeln!(
        out,
        "<g class=\"legend\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#999999\" stroke-width=\"0.5\"/>",
        c(lx),
        c(ly),
        c(lw),
        c(lh)
    );
    for (row, (i, curve)) in entries.iter().enumerate() {
        let y = ly + 3.0 + (row as f64 + 0.5) * row_h;
        let dash = dashes(curve.stroke)
            .map(|d| format!(" stroke-dasharray=\"{d}\""))
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "<path d=\"M{} {}h20\" stroke=\"{}\" stroke-width=\"1.4\" stroke-linecap=\"round\"{dash}/><text class=\"legend-entry\" x=\"{}\" y=\"{}\" font-size=\"{TICK_PX}\">{}</text>",
            c(lx + 4.0),
            c(y),
            colour(curve.role, *i),
            c(lx + 28.0),
            c(y + TICK_PX * 0.35),
            rich(&fit_text(&curve.label, room, TICK_PX))
        );
    }
    if let Some(label) = marks {
        let y = ly + 3.0 + (entries.len() as f64 + 0.5) * row_h;
        let _ = writeln!(
            out,
            "<circle cx=\"{}\" cy=\"{}\" {MARK_LOOK}/><text class=\"legend-entry\" x=\"{}\" y=\"{}\" font-size=\"{TICK_PX}\">{}</text>",
            c(lx + 14.0),
            c(y),
            c(lx + 28.0),
            c(y + TICK_PX * 0.35),
            rich(&fit_text(label, room, TICK_PX))
        );
    }
    if p.now.is_some() {
        let y = ly + 3.0 + ((rows - 1) as f64 + 0.5) * row_h;
        let _ = writeln!(
            out,
            "<circle cx=\"{}\" cy=\"{}\" {NOW_LOOK}/><text class=\"legend-entry\" x=\"{}\" y=\"{}\" font-size=\"{TICK_PX}\">now</text>",
            c(lx + 14.0),
            c(y),
            c(lx + 28.0),
            c(y + TICK_PX * 0.35)
        );
    }
    out.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_set_subscripts_and_superscripts() {
        assert_eq!(
            rich("φ_s"),
            "φ<tspan dy=\"0.3em\" font-size=\"75%\">s</tspan><tspan dy=\"-0.3em\">\u{200B}</tspan>"
        );
        assert!(rich("e^(-2s/τ*)").contains(">\u{2212}2s/τ*</tspan>"));
        assert_eq!(rich("a < b & c"), "a &lt; b &amp; c");
        assert!(decade_text(-8).contains(">\u{2212}8</tspan>"));
    }

    #[test]
    fn numbers_are_set_as_in_print() {
        for (label, set) in [
            ("h = 1e-3", "h = 10^(−3)"),
            ("δ = -1, -∞ and -0.5", "δ = −1, −∞ and −0.5"),
            ("N = 2.5e6", "N = 2.5×10^(6)"),
            ("1 − 1e-6", "1 − 10^(−6)"),
            ("x = 1e+20)", "x = 10^(20))"),
            ("h = 0.01", "h = 0.01"),
            // Not numbers: in words, after letters, an exponent with no digits.
            ("n1*-like DP45 rtol 1e-9x", "n1*-like DP45 rtol 1e-9x"),
            ("x-1 e-3 1e 1e-", "x-1 e-3 1e 1e-"),
        ] {
            assert_eq!(typeset(label), set, "{label}");
        }
        // The width the legend reserves is the width drawn.
        assert_eq!(text_px("h = 1e-3", 11.0), text_px("h = 10^(−3)", 11.0));
    }

    #[test]
    fn log_axes_map_decades_to_equal_spans() {
        let m = AxisMap::new(Scale::Log, [1e-8, 1.0], 0.0, 800.0);
        assert_eq!(m.px(1e-4), 400.0);
        let (major, minor) = m.ticks(9);
        assert_eq!(major.len(), 9);
        assert_eq!(minor.len(), 8 * 8);
        // 300 decades on 9 labels: every 50th labelled, no bar of minor ticks.
        let wide = AxisMap::new(Scale::Log, [1e-17, 1e283], 0.0, 300.0);
        let (major, minor) = wide.ticks(9);
        assert_eq!(major.len(), 7);
        assert!(minor.is_empty());
    }

    /// Bounds that are not finite and positive in extent (a panel at the edge of the doubles)
    /// give no ticks, at once, on either scale.
    #[test]
    fn degenerate_axes_get_no_ticks() {
        for scale in [Scale::Log, Scale::Linear] {
            for (lo, hi) in [(f64::NEG_INFINITY, 0.0), (0.0, f64::NAN), (1.0, 0.0)] {
                let m = AxisMap {
                    scale,
                    lo,
                    hi,
                    from: 0.0,
                    to: 300.0,
                };
                assert_eq!(m.ticks(9), (Vec::new(), Vec::new()), "{lo} {hi}");
            }
        }
    }

    /// Marks and the curve of their error bars, named alike, are one legend row, the marks'
    /// circle (not also the bars' stroke).
    #[test]
    fn marks_and_their_error_bars_are_one_legend_row() {
        let name = "Monte Carlo ± σ";
        let panels = [Panel {
            x: crate::figures::linear("x", [0.0, 2.0]),
            y: crate::figures::linear("y", [0.0, 2.0]),
            curves: vec![super::super::Curve {
                label: name.into(),
                params: Vec::new(),
                stroke: Stroke::Solid,
                points: vec![[1.0, 0.5], [1.0, 1.5]],
                role: Role::Auto,
            }],
            marks: vec![super::super::Mark {
                label: "one".into(),
                x: 1.0,
                y: 1.0,
                symbol: None,
            }],
            marks_label: Some(name.into()),
            ..Panel::default()
        }];
        let svg = render(&Sheet {
            title: "",
            caption: "",
            framed: true,
            panels: &panels,
            width: 800,
            height: 600,
        });
        let rows: Vec<&str> = svg
            .lines()
            .filter(|l| l.contains("legend-entry") && l.contains(name))
            .collect();
        assert_eq!(rows.len(), 1, "{svg}");
        assert!(rows[0].starts_with("<circle"), "{}", rows[0]);
    }

    /// A panel title wider than its room in the panel's cell gives way to its short title; one
    /// that fits stays.
    #[test]
    fn a_title_too_wide_for_its_panel_gives_way_to_the_short_one() {
        let (long, short) = (
            "a panel title of some sixty characters, far too wide here",
            "short",
        );
        for (width, shown, hidden) in [(300, short, long), (1600, long, short)] {
            let panels = [Panel {
                title: long.into(),
                short_title: Some(short.into()),
                ..Panel::default()
            }];
            let svg = render(&Sheet {
                title: "",
                caption: "",
                framed: true,
                panels: &panels,
                width,
                height: 300,
            });
            let titles: Vec<&str> = svg
                .lines()
                .filter(|l| l.contains("class=\"panel-title\""))
                .collect();
            assert!(
                titles.len() == 1 && titles[0].contains(shown) && !titles[0].contains(hidden),
                "{width}: {titles:?}"
            );
        }
    }

    /// A sheet too small for its panels is laid out larger and drawn scaled down to the size
    /// asked (the viewBox larger than the width and height, in the same proportion to a pixel);
    /// at the default size it is laid out as asked; a note wider than its plot is broken after
    /// its colon.
    #[test]
    fn a_small_sheet_is_laid_out_larger_and_scaled() {
        let panels = vec![
            Panel {
                note: Some("h > 0.01: Fokker–Planck off by more than one per cent here".into()),
                ..Panel::default()
            };
            5
        ];
        let view = |width: u32, height: u32| {
            let svg = render(&Sheet {
                title: "t",
                caption: "",
                framed: true,
                panels: &panels,
                width,
                height,
            });
            let head = svg
                .lines()
                .find(|l| l.starts_with("<svg"))
                .unwrap()
                .to_owned();
            let num = |key: &str| -> f64 {
                let at = head.find(key).unwrap() + key.len();
                head[at..]
                    .split(['"', ' '])
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            };
            let notes = svg.lines().filter(|l| l.contains("class=\"note\"")).count();
            (
                num("width=\""),
                num("height=\""),
                num("viewBox=\"0 0 "),
                notes,
            )
        };
        let (w, h, vw, notes) = view(500, 400);
        assert_eq!((w, h), (500.0, 400.0));
        assert!(
            vw >= 2.0 * LEAST_CELL[0] && (vw / w - 1.0).abs() > 0.2,
            "{vw}"
        );
        assert_eq!(notes, 10, "each note in two lines");
        let (w, _, vw, _) = view(900, 675);
        assert_eq!(vw, w);
        let (_, _, _, notes) = view(2000, 1500);
        assert_eq!(notes, 5, "each note in one line");
    }

    /// Text widths come from the font table: a binary search needs it in code point order; a
    /// combining mark adds nothing, a character the font lacks counts as the widest.
    #[test]
    fn text_widths_are_the_fonts_advance_widths() {
        use crate::chart::font::{ASCII, OTHERS, WIDEST};
        assert!(OTHERS.windows(2).all(|w| w[0].0 < w[1].0));
        let em = |c: char| text_px(&c.to_string(), 1000.0);
        assert_eq!(em('M'), f64::from(ASCII[usize::from(b'M' - b' ')]));
        assert_eq!(text_px("φ\u{304}", 1000.0), em('φ'));
        assert_eq!(em('\u{10ffff}'), f64::from(WIDEST));
        assert_eq!(text_px("ab", 1000.0), em('a') + em('b'));
        // Sub- and superscripts at three quarters, their marks not drawn.
        assert_eq!(
            pieces("v_rms^(1/2) x_"),
            [
                Piece::Text('v'),
                Piece::Sub("rms"),
                Piece::Sup("1/2"),
                Piece::Text(' '),
                Piece::Text('x'),
                Piece::Text('_'),
            ]
        );
        let rms = em('r') + em('m') + em('s');
        assert!((text_px("v_rms", 1000.0) - (em('v') + 0.75 * rms)).abs() < 1e-9);
    }

    #[test]
    fn captions_wrap_at_spaces() {
        let room = text_px("aa bb", 10.0);
        assert_eq!(wrap("aa bb cc", room, 10.0), vec!["aa bb", "cc"]);
    }
}
