//! A chart with exactly placed ticks: log axes as whole decades with decade labels, a legend
//! in the emptiest corner (beside or below a map drawn with equal scales, where it leaves
//! room), solid, dashed and dotted strokes, and a marker cell.
//!
//! ratatui's `Chart` has no log axes and spreads its labels evenly over the axis, which puts
//! intermediate labels off their ticks; so the axes are drawn here and the curves on a
//! ratatui `Canvas`. A [`Plot`] holds plotted coordinates (log10 of the value on a log axis).

/// How text output looks: the theme and the chart markers (ASCII mode is 7-bit throughout).
#[derive(Clone, Copy)]
pub struct Look<'a> {
    pub theme: &'a Theme,
    pub marker: MarkerKind,
}

impl Look<'_> {
    /// False in ASCII mode.
    pub fn unicode(&self) -> bool {
        self.marker != MarkerKind::Ascii
    }
}

use super::grid::{grid, layout};
use super::{AxisSpec, CELL_ASPECT, Panel, Role, Scale, Stroke, fit};
use crate::term::{MarkerKind, cells, head_in};
use crate::theme::{Role as Ink, Theme};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Painter, Shape};
use ratatui::widgets::{Block, Borders, Widget};

/// One axis: title, bounds (plotted coordinates) and scale.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    pub(crate) title: String,
    pub(crate) bounds: [f64; 2],
    pub(crate) scale: Scale,
}

impl Stroke {
    /// The on/off pattern along the curve, one flag per dot (`None`: solid).
    fn pattern(self) -> Option<&'static [bool]> {
        const T: bool = true;
        const F: bool = false;
        match self {
            Stroke::Solid | Stroke::Points => None,
            Stroke::Dashed => Some(&[T, T, T, F, F, F]),
            Stroke::Dotted => Some(&[T, F, F]),
            Stroke::DashDot => Some(&[T, T, T, T, F, F, T, F, F]),
            Stroke::DashDotDot => Some(&[T, T, T, T, F, F, T, F, F, T, F, F]),
        }
    }

    /// Every stroke, in the order a curve that shares its stroke and colour with an earlier one
    /// of its chart takes a free one.
    pub(crate) const ALL: [Stroke; 5] = [
        Stroke::Solid,
        Stroke::Dashed,
        Stroke::Dotted,
        Stroke::DashDot,
        Stroke::DashDotDot,
    ];

    /// The legend's sample of the stroke (two cells).
    pub(crate) fn sample(self, unicode: bool) -> &'static str {
        match (self, unicode) {
            (Stroke::Solid, true) => "━━",
            (Stroke::Dashed, true) => "╌╌",
            (Stroke::Dotted, true) => "┈┈",
            (Stroke::DashDot, true) => "━·",
            (Stroke::DashDotDot, true) => "━:",
            (Stroke::Solid, false) => "**",
            (Stroke::Dashed, false) => "--",
            (Stroke::Dotted, false) => "::",
            (Stroke::DashDot, false) => "oo",
            (Stroke::DashDotDot, false) => "~~",
            (Stroke::Points, true) => "··",
            (Stroke::Points, false) => "..",
        }
    }

    /// The character an ASCII chart draws the stroke's dots with, its legend sample's: without
    /// Unicode's dashes and dots every curve is told apart by its character as well as by its
    /// pattern (and, with colour, its colour).
    fn ascii_mark(self) -> &'static str {
        &self.sample(false)[..1]
    }
}

/// Glyphs set along a solid curve when a chart has more curves of one colour than there are
/// strokes: (Unicode, ASCII).
const GLYPHS: [(&str, &str); 4] = [("+", "+"), ("×", "x"), ("◇", "<>"), ("△", "^")];

/// Columns between two glyphs along a curve.
const GLYPH_EVERY: u16 = 8;

/// A named curve in plotted coordinates. Non-finite points break the curve.
#[derive(Debug, Clone)]
pub struct Series<'a> {
    pub name: String,
    pub(crate) points: &'a [(f64, f64)],
    pub stroke: Stroke,
    /// The glyph set along the curve (an index into the glyph list), when strokes ran out.
    pub(crate) glyph: Option<usize>,
    pub(crate) color: Color,
}

impl Series<'_> {
    /// The legend's sample of the curve (two cells): its stroke's, or the glyph after a dash.
    pub fn sample(&self, unicode: bool) -> String {
        match self.glyph {
            None => self.stroke.sample(unicode).to_string(),
            Some(g) => {
                let (u, a) = GLYPHS[g % GLYPHS.len()];
                if unicode {
                    format!("━{u}")
                } else {
                    format!("*{}", a.chars().next().unwrap_or('*'))
                }
            }
        }
    }
}

/// Gives each curve of `series` whose stroke and colour an earlier one already has a look of
/// its own: the first stroke no other curve of the chart has (neither an earlier one as drawn
/// nor a later one as asked), else a solid line with the next glyph along it. Without colour
/// (the monochrome theme, `--color never`) every curve of a chart is so told apart by its
/// stroke alone; with colour, only curves that also share their colour change.
fn distinct_pens(series: &mut [Series]) {
    for i in 0..series.len() {
        let (before, rest) = series.split_at(i);
        let me = &rest[0];
        // Points stay points: only lines take another stroke.
        let clashes = me.stroke != Stroke::Points
            && before
                .iter()
                .any(|b| b.color == me.color && b.stroke == me.stroke && b.glyph.is_none());
        if !clashes {
            continue;
        }
        let taken = |st: Stroke| {
            before.iter().any(|b| b.stroke == st && b.glyph.is_none())
                || rest[1..].iter().any(|l| l.stroke == st)
        };
        let glyphs = before.iter().filter(|b| b.glyph.is_some()).count();
        match Stroke::ALL.into_iter().find(|&st| !taken(st)) {
            Some(st) => series[i].stroke = st,
            None => {
                series[i].stroke = Stroke::Solid;
                series[i].glyph = Some(glyphs);
            }
        }
    }
}

/// A mark's symbol (unless it has its own): a ring.
fn ring_symbol(unicode: bool) -> &'static str {
    if unicode { "○" } else { "o" }
}

/// The current point's symbol: a filled circle.
fn now_symbol(unicode: bool) -> &'static str {
    if unicode { "●" } else { "O" }
}

/// The most of an equal-scale plot's height given up to put its legend below it instead of
/// inside it ([`Plot::geometry`]).
const LEGEND_SHRINK: f64 = 0.25;

/// Where a chart goes inside its border ([`Plot::geometry`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Geometry {
    /// The plotting rectangle.
    plot: Rect,
    /// The rectangle the plot, its axes and their labels take (the whole inner area unless the
    /// scales are equal).
    used: Rect,
    /// The width of the y labels.
    label_w: u16,
    /// The legend's rectangle when it goes beside or below the plot; `None`: inside it.
    legend: Option<Rect>,
}

/// A chart: title, axes, curves, an optional marker at the current parameters, and an
/// optional note (shown at the foot of the plot, e.g. why the marker is off the axis).
#[derive(Debug, Clone)]
pub struct Plot<'a> {
    pub(crate) title: String,
    /// The title used when `title` does not fit the border.
    pub(crate) short_title: String,
    pub(crate) x: Axis,
    pub(crate) y: Axis,
    pub series: Vec<Series<'a>>,
    /// Marked points (plotted coordinates): a circle, or their own symbol.
    pub(crate) marks: Vec<(f64, f64, Option<char>)>,
    /// The legend's entry for the marks drawn as circles (which stands for a series of the
    /// same name too, [`Plot::legend_entries`]).
    pub(crate) marks_label: Option<String>,
    pub(crate) marker: Option<(f64, f64)>,
    pub(crate) note: Option<String>,
    /// The plot's height over its width as drawn (one unit of y as long as one of x), or
    /// `None`: the plot fills its rectangle.
    pub(crate) aspect: Option<f64>,
}

/// `text` in at most `width` cells: as it is when it fits, else cut after the last whole clause
/// (up to a comma) that keeps at least half the width, or else the last whole word, with an
/// ellipsis (`…`, or `...` in ASCII; after a number, a space before it where it fits); a first
/// word longer than the width is cut inside.
pub(crate) fn shorten(text: &str, width: usize, unicode: bool) -> String {
    if cells(text) <= width {
        return text.to_string();
    }
    let ellipsis = if unicode { "…" } else { "..." };
    let room = width.saturating_sub(cells(ellipsis));
    let mut cut = head_in(text, room + 1).to_string();
    if cut.ends_with([',', ';', ':']) {
        // The first `room` cells end a word.
        cut.pop();
        cut.push(' ');
    }
    // A whole clause (up to a comma) when that keeps at least half the room, else whole words.
    let clause = cut.rfind(", ").filter(|&i| cells(&cut[..i]) * 2 >= room);
    let head = match clause.or_else(|| cut.rfind(' ')) {
        Some(i) if i > 0 => cut[..i]
            .trim_end_matches([',', ';', ':', '=', ' '])
            .to_string(),
        _ => head_in(&cut, room).to_string(),
    };
    // After a number a space, where it fits, so that the ellipsis is not read as its digits.
    let gap = head.ends_with(|c: char| c.is_ascii_digit()) && cells(&head) < room;
    format!("{head}{}{ellipsis}", if gap { " " } else { "" })
}

/// The label of 10^e: `10⁻³` with superscripts, or `1e-3` in ASCII.
pub(crate) fn decade_label(e: i32, unicode: bool) -> String {
    if !unicode {
        return format!("1e{e}");
    }
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let digits: String = e
        .unsigned_abs()
        .to_string()
        .chars()
        .map(|d| SUP[d.to_digit(10).unwrap_or(0) as usize])
        .collect();
    format!("10{}{digits}", if e < 0 { "⁻" } else { "" })
}

/// The label of the linear tick `v` on a grid of spacing `step`: exactly as many decimals as
/// the spacing needs (0.025 → three, so −0.075 is "-0.075", never "-0.08"), in scientific form
/// (mantissa trimmed) when |v| ≥ 10⁴ or the spacing is below 10⁻³.
pub(crate) fn linear_label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    // The fewest decimals that write the step exactly (steps are 1, 2, 2.5 or 5 × 10^k).
    let decimals = (0..=15)
        .find(|&d| {
            let scaled = step * 10f64.powi(d);
            (scaled - scaled.round()).abs() <= 1e-9 * scaled
        })
        .unwrap_or(15);
    if v.abs() >= 1e4 || step < 1e-3 {
        let exponent = v.abs().log10().floor() as i32;
        let digits = (decimals + exponent).max(0) as usize;
        let text = format!("{v:.digits$e}");
        let (mantissa, exp) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        format!("{mantissa}e{exp}")
    } else {
        format!("{v:.prec$}", prec = decimals as usize)
    }
}

/// Nice numbers m·10^k, m ∈ `mantissas`, in increasing order from the decade of `x` down.
fn nice_from(x: f64, mantissas: &'static [f64]) -> impl Iterator<Item = f64> {
    let mag = 10f64.powf(x.log10().floor());
    (0..3).flat_map(move |k| mantissas.iter().map(move |m| m * mag * 10f64.powi(k)))
}

/// The smallest of 1, 1.5, 2, 3, 4, 5, 6, 8 × 10^k that is ≥ `x` (an axis end that
/// [`nice_step`] divides).
pub fn nice_ceil(x: f64) -> f64 {
    const M: &[f64] = &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0];
    nice_from(x, M)
        .find(|&v| v >= x * (1.0 - 1e-12))
        .unwrap_or(x)
}

/// A tick step of 1, 2, 2.5 or 5 × 10^k giving at most `max_ticks` intervals over `span`,
/// preferring one that divides `span` so that both ends are ticks.
pub fn nice_step(span: f64, max_ticks: usize) -> f64 {
    const M: &[f64] = &[1.0, 2.0, 2.5, 5.0];
    let raw = span / max_ticks.max(1) as f64;
    let divides = |s: f64| ((span / s) - (span / s).round()).abs() < 1e-9;
    let mut candidates = nice_from(raw, M).filter(|&s| s >= raw * (1.0 - 1e-12));
    let first = candidates.next().unwrap_or(raw);
    std::iter::once(first)
        .chain(candidates)
        .take(3)
        .find(|&s| divides(s))
        .unwrap_or(first)
}

/// The most ticks an axis lists. An axis whose plotted extent is not finite and positive, or
/// would need more decades (log) or steps (linear) than this, gets none: a panel at the edge
/// of the doubles (h near 1e-308, bounds at ±∞ or ±1e308) would otherwise loop over 2³¹
/// decades.
const MOST_TICKS: f64 = 1e4;

/// Whether the ticks every `step` over the plotted range `lo..hi` are few enough to list
/// ([`MOST_TICKS`]); false for a range that is not finite and positive.
pub(crate) fn listable(lo: f64, hi: f64, step: f64) -> bool {
    let span = hi - lo;
    span.is_finite() && span > 0.0 && step > 0.0 && span / step <= MOST_TICKS
}

/// Ticks of an axis: (plotted coordinate, label), with a label stride chosen so that labels of
/// width `room(label)` fit in `cells` cells.
fn ticks(axis: &Axis, cells: u16, unicode: bool, along_x: bool) -> Vec<(f64, Option<String>)> {
    let [lo, hi] = axis.bounds;
    let span = hi - lo;
    // Decades on a log axis; on a linear one the step is checked below.
    let extent = match axis.scale {
        Scale::Log => listable(lo, hi, 1.0),
        Scale::Linear => listable(lo, hi, span),
    };
    if cells < 2 || !extent {
        return Vec::new();
    }
    let per_unit = f64::from(cells) / span;
    match axis.scale {
        Scale::Log => {
            let (a, b) = (lo.ceil() as i32, hi.floor() as i32);
            let width = (a..=b)
                .map(|e| crate::term::cells(&decade_label(e, unicode)))
                .max()
                .unwrap_or(1) as f64;
            let need = if along_x { width + 1.0 } else { 2.0 };
            let stride = [1, 2, 3, 4, 5, 10, 20, 50, 100]
                .into_iter()
                .find(|&k| f64::from(k) * per_unit >= need)
                .unwrap_or(100);
            (a..=b)
                .map(|e| {
                    let labelled = (e - b).rem_euclid(stride) == 0;
                    (f64::from(e), labelled.then(|| decade_label(e, unicode)))
                })
                .collect()
        }
        Scale::Linear => {
            let max_ticks = if along_x {
                (cells / 8).max(1)
            } else {
                (cells / 2).max(1)
            };
            let step = nice_step(span, max_ticks as usize);
            if !listable(lo, hi, step) {
                return Vec::new();
            }
            let first = (lo / step).ceil() as i64;
            let last = (hi / step + 1e-9).floor() as i64;
            (first..=last)
                .map(|i| {
                    let v = i as f64 * step;
                    (v, Some(linear_label(v, step)))
                })
                .collect()
        }
    }
}

/// Column (or row from the top) of plotted coordinate `v` in a span of `cells` cells, as the
/// canvas rounds it.
fn cell_of(v: f64, bounds: [f64; 2], cells: u16, flip: bool) -> u16 {
    let f = ((v - bounds[0]) / (bounds[1] - bounds[0])).clamp(0.0, 1.0);
    let f = if flip { 1.0 - f } else { f };
    (f * f64::from(cells.saturating_sub(1))).round() as u16
}

/// Liang–Barsky clipping of the segment a–b to the box; `None` if it misses.
fn clip(
    a: (f64, f64),
    b: (f64, f64),
    xb: [f64; 2],
    yb: [f64; 2],
) -> Option<((f64, f64), (f64, f64))> {
    // A box with a NaN or reversed side (a degenerate panel's bounds) holds nothing.
    if !(xb[0] <= xb[1] && yb[0] <= yb[1]) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - xb[0]),
        (dx, xb[1] - a.0),
        (-dy, a.1 - yb[0]),
        (dy, yb[1] - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| {
        let at = |t: f64| {
            (
                (a.0 + t * dx).clamp(xb[0], xb[1]),
                (a.1 + t * dy).clamp(yb[0], yb[1]),
            )
        };
        (at(t0), at(t1))
    })
}

/// A polyline painted dot by dot (Bresenham) so that dashes are even in screen space.
struct Polyline<'a> {
    points: &'a [(f64, f64)],
    color: Color,
    pattern: Option<&'static [bool]>,
}

impl<'a> Polyline<'a> {
    /// The line of a series: its points, colour and stroke pattern.
    fn of(s: &Series<'a>) -> Self {
        Self {
            points: s.points,
            color: s.color,
            pattern: s.stroke.pattern(),
        }
    }
}

impl Shape for Polyline<'_> {
    fn draw(&self, painter: &mut Painter) {
        let (xb, yb) = painter.bounds();
        let (xb, yb) = (*xb, *yb);
        let mut phase = 0u32;
        let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let single = self.points.len() == 1;
        for w in self.points.windows(if single { 1 } else { 2 }) {
            let (a, b) = (w[0], *w.last().unwrap_or(&w[0]));
            if !(finite(&a) && finite(&b)) {
                continue;
            }
            let Some((a, b)) = clip(a, b, xb, yb) else {
                continue;
            };
            let (Some((x0, y0)), Some((x1, y1))) =
                (painter.get_point(a.0, a.1), painter.get_point(b.0, b.1))
            else {
                continue;
            };
            let (x0, y0, x1, y1) = (x0 as i64, y0 as i64, x1 as i64, y1 as i64);
            let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
            let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
            let (mut x, mut y, mut err) = (x0, y0, dx + dy);
            loop {
                let on = self.pattern.is_none_or(|p| p[phase as usize % p.len()]);
                if on {
                    painter.paint(x as usize, y as usize, self.color);
                }
                if x == x1 && y == y1 {
                    break;
                }
                phase += 1;
                let e2 = 2 * err;
                if e2 >= dy {
                    err += dy;
                    x += sx;
                }
                if e2 <= dx {
                    err += dx;
                    y += sy;
                }
            }
        }
    }
}

/// A canvas over the bounds `x`, `y` drawing with `marker`.
fn canvas<'a, F: Fn(&mut Context)>(marker: Marker, x: [f64; 2], y: [f64; 2]) -> Canvas<'a, F> {
    Canvas::default().marker(marker).x_bounds(x).y_bounds(y)
}

/// The ratatui marker for a marker kind (ASCII draws dots, set afterwards in each curve's
/// [`Stroke::ascii_mark`]).
fn canvas_marker(m: MarkerKind) -> Marker {
    use MarkerKind as K;
    match m {
        K::Braille => Marker::Braille,
        K::Halfblock => Marker::HalfBlock,
        K::Dot | K::Ascii => Marker::Dot,
    }
}

impl Plot<'_> {
    /// Draws the chart into `area` of `buf`.
    pub fn render(&self, area: Rect, buf: &mut Buffer, ctx: &Look) {
        let th = ctx.theme;
        let unicode = ctx.unicode();
        let room = usize::from(area.width).saturating_sub(4);
        let title = if cells(&self.title) <= room {
            self.title.clone()
        } else {
            shorten(&self.short_title, room, unicode)
        };
        let block = Block::default()
            .borders(Borders::ALL)
            .border_style(th.style(Ink::Border))
            .style(th.style(Ink::Text))
            .title(Line::from(Span::styled(
                format!(" {title} "),
                th.style(Ink::Title).add_modifier(Modifier::BOLD),
            )))
            .title_bottom(Line::from(Span::styled(
                format!(" {} {} ", if unicode { "↑" } else { "^" }, self.y.title),
                th.style(Ink::Muted),
            )))
            .title_bottom(
                Line::from(Span::styled(
                    format!(" {} {} ", self.x.title, if unicode { "→" } else { ">" }),
                    th.style(Ink::Muted),
                ))
                .right_aligned(),
            );
        let inner = block.inner(area);
        block.render(area, buf);
        let Some(Geometry {
            plot,
            used,
            label_w,
            legend,
        }) = self.geometry(inner, unicode)
        else {
            return;
        };
        let marker = canvas_marker(ctx.marker);
        let series = &self.series;
        // A later layer covers an earlier one where both have dots: the dashed and dotted
        // guides first, so the solid curves stay whole where they meet them.
        let guides = series.iter().filter(|s| s.stroke != Stroke::Solid);
        let layers: Vec<&Series> = guides
            .chain(series.iter().filter(|s| s.stroke == Stroke::Solid))
            .collect();
        let (xb, yb) = (self.x.bounds, self.y.bounds);
        if ctx.unicode() {
            canvas(marker, xb, yb)
                .background_color(th.color(Ink::Background))
                .paint(|c| {
                    for s in &layers {
                        c.draw(&Polyline::of(s));
                        c.layer();
                    }
                })
                .render(plot, buf);
        } else {
            // One curve at a time into a scratch buffer, its dots set in its own character.
            canvas::<fn(&mut Context)>(marker, xb, yb)
                .background_color(th.color(Ink::Background))
                .render(plot, buf);
            for s in layers {
                let mut scratch = Buffer::empty(plot);
                canvas(marker, xb, yb)
                    .paint(|c| c.draw(&Polyline::of(s)))
                    .render(plot, &mut scratch);
                for pos in plot.positions() {
                    if scratch[pos].symbol() != " " {
                        buf[pos].set_symbol(s.stroke.ascii_mark()).set_fg(s.color);
                    }
                }
            }
        }
        self.render_glyphs(plot, buf, ctx);
        self.render_axes(used, plot, label_w, buf, ctx);
        self.render_marks(plot, buf, ctx);
        if let Some((mx, my)) = self.marker
            && mx.is_finite()
            && my.is_finite()
            && (self.x.bounds[0]..=self.x.bounds[1]).contains(&mx)
            && (self.y.bounds[0]..=self.y.bounds[1]).contains(&my)
        {
            let col = plot.x + cell_of(mx, self.x.bounds, plot.width, false);
            let row = plot.y + cell_of(my, self.y.bounds, plot.height, true);
            if let Some(cell) = buf.cell_mut((col, row)) {
                cell.set_symbol(now_symbol(unicode))
                    .set_style(th.style(Ink::Marker).add_modifier(Modifier::BOLD));
            }
        }
        let lines = self.note_lines(plot);
        self.render_legend(plot, lines.len() as u16, legend, buf, ctx);
        for (k, line) in lines.iter().enumerate() {
            let w = cells(line) as u16 + 2;
            let x = plot.x + plot.width.saturating_sub(w) / 2;
            buf.set_stringn(
                x,
                plot.bottom() - (lines.len() - k) as u16,
                format!(" {line} "),
                usize::from(plot.width),
                th.style(Ink::Warning),
            );
        }
    }

    /// The note's lines at the foot of `plot`, each fitting the plot's width with a space each
    /// side ([`super::note_lines`]; a word still too wide is cut at the plot's edge), when the
    /// plot has a row above them left, else the note on one line, cut; none without a note.
    fn note_lines(&self, plot: Rect) -> Vec<String> {
        let Some(note) = &self.note else {
            return Vec::new();
        };
        let parts = super::note_lines(note, |line| cells(line) + 2 <= usize::from(plot.width));
        if parts.len() < usize::from(plot.height) {
            parts
        } else {
            vec![note.clone()]
        }
    }

    /// Where the chart goes inside the border's `inner` area ([`Geometry`]), or `None` when the
    /// area is too small to plot. With equal scales the plot and its axes are centred, with the
    /// legend beside them where the plot leaves room across for it, else below where it leaves
    /// room down (the plot and the legend centred together), else below a plot made shorter
    /// for it when that costs at most [`LEGEND_SHRINK`] of the plot's height (a legend inside
    /// an equal-scale plot, a map of points, covers some of them); else the legend goes inside.
    fn geometry(&self, inner: Rect, unicode: bool) -> Option<Geometry> {
        let full = self.fit(inner, unicode, 0)?;
        let Some((_, rows)) = self.aspect.and(self.legend_size()) else {
            return Some(full);
        };
        if full.legend.is_some() {
            return Some(full);
        }
        let shorter = self.fit(inner, unicode, rows + 1).filter(|g| {
            g.legend.is_some()
                && f64::from(g.plot.height) >= (1.0 - LEGEND_SHRINK) * f64::from(full.plot.height)
        });
        Some(shorter.unwrap_or(full))
    }

    /// [`Self::geometry`] with the plot kept `reserve` rows shorter than the area allows.
    fn fit(&self, inner: Rect, unicode: bool, reserve: u16) -> Option<Geometry> {
        if inner.width < 12 || inner.height < 4 + reserve {
            return None;
        }
        // The widest y label of the ticks a plot `rows` tall has.
        let label_w_at = |rows: u16| {
            ticks(&self.y, rows, unicode, false)
                .iter()
                .filter_map(|(_, l)| l.as_ref().map(|l| cells(l)))
                .max()
                .unwrap_or(1) as u16
        };
        // The plot's size beside labels `label_w` wide.
        let size = |label_w: u16| {
            let (width, height) = (
                inner.width.saturating_sub(label_w + 1),
                inner.height - 2 - reserve,
            );
            self.aspect.map_or((width, height), |a| {
                let (w, h) = fit(f64::from(width), CELL_ASPECT * f64::from(height), a);
                (w.round() as u16, (h / CELL_ASPECT).round() as u16)
            })
        };
        let mut label_w = label_w_at(inner.height - 2 - reserve);
        let (mut width, mut height) = size(label_w);
        // A plot shorter than its area (equal scales) has ticks of its own, whose labels may be
        // wider: the labels take the widest, the plot what is left (the widths only grow).
        while height < inner.height - 2 - reserve {
            let wider = label_w_at(height);
            if wider <= label_w {
                break;
            }
            label_w = wider;
            (width, height) = size(label_w);
        }
        let (used_w, used_h) = (width + label_w + 1, height + 2);
        let (spare_w, spare_h) = (
            inner.width.saturating_sub(used_w),
            inner.height.saturating_sub(used_h),
        );
        // The legend's size with its gap of one cell from the axes: across, or down.
        let size = self.aspect.and(self.legend_size());
        let beside = size.filter(|&(w, r)| w < spare_w && r <= used_h);
        let below = size.filter(|&(w, r)| r < spare_h && w <= inner.width);
        let (across, down) = match (beside, below) {
            (Some((w, _)), _) => (w + 1, 0),
            (None, Some((_, r))) => (0, r + 1),
            (None, None) => (0, 0),
        };
        let used = Rect {
            x: inner.x + (spare_w - across) / 2,
            y: inner.y + (spare_h - down) / 2,
            width: used_w,
            height: used_h,
        };
        let plot = Rect {
            x: used.x + label_w + 1,
            y: used.y,
            width,
            height,
        };
        let legend = match (beside, below) {
            (Some((w, r)), _) => Some(Rect::new(
                used.right() + 1,
                plot.y + plot.height.saturating_sub(r) / 2,
                w,
                r,
            )),
            (None, Some((w, r))) => Some(Rect::new(
                (plot.x + plot.width.saturating_sub(w) / 2).min(inner.right() - w),
                used.bottom() + 1,
                w,
                r,
            )),
            (None, None) => None,
        };
        (plot.width >= 4 && plot.height >= 2).then_some(Geometry {
            plot,
            used,
            label_w,
            legend,
        })
    }

    /// The marks, over the curves whatever their marker (a mark on a cell another mark took
    /// is left out); the legend, drawn after, stays readable.
    fn render_marks(&self, plot: Rect, buf: &mut Buffer, ctx: &Look) {
        let ring = ring_symbol(ctx.unicode());
        let style = ctx.theme.style(Ink::Marker).add_modifier(Modifier::BOLD);
        let inside = |v: f64, b: [f64; 2]| v.is_finite() && (b[0]..=b[1]).contains(&v);
        let mut taken = Vec::new();
        for &(x, y, symbol) in &self.marks {
            if !(inside(x, self.x.bounds) && inside(y, self.y.bounds)) {
                continue;
            }
            let cell = (
                plot.x + cell_of(x, self.x.bounds, plot.width, false),
                plot.y + cell_of(y, self.y.bounds, plot.height, true),
            );
            if !taken.contains(&cell) {
                taken.push(cell);
                let own = symbol.map(String::from);
                buf[cell]
                    .set_symbol(own.as_deref().unwrap_or(ring))
                    .set_style(style);
            }
        }
    }

    fn render_axes(&self, inner: Rect, plot: Rect, label_w: u16, buf: &mut Buffer, ctx: &Look) {
        let th = ctx.theme;
        let unicode = ctx.unicode();
        let axis_style = th.style(Ink::Border);
        let label_style = th.style(Ink::Muted);
        let axis_x = plot.x - 1;
        let axis_y = plot.bottom();
        for row in plot.y..plot.bottom() {
            buf[(axis_x, row)].set_symbol("│").set_style(axis_style);
        }
        for col in plot.x..plot.right() {
            buf[(col, axis_y)].set_symbol("─").set_style(axis_style);
        }
        buf[(axis_x, axis_y)].set_symbol("└").set_style(axis_style);
        for (v, label) in ticks(&self.y, plot.height, unicode, false) {
            let row = plot.y + cell_of(v, self.y.bounds, plot.height, true);
            buf[(axis_x, row)].set_symbol("┤").set_style(axis_style);
            if let Some(l) = label {
                let w = cells(&l) as u16;
                buf.set_string(inner.x + label_w - w, row, l, label_style);
            }
        }
        let mut free_from = inner.x;
        let label_row = axis_y + 1;
        for (v, label) in ticks(&self.x, plot.width, unicode, true) {
            let col = plot.x + cell_of(v, self.x.bounds, plot.width, false);
            buf[(col, axis_y)].set_symbol("┬").set_style(axis_style);
            if let Some(l) = label {
                let w = cells(&l) as u16;
                let start = col
                    .saturating_sub(w / 2)
                    .clamp(inner.x, inner.right().saturating_sub(w));
                if start >= free_from {
                    buf.set_string(start, label_row, l, label_style);
                    free_from = start + w + 1;
                }
            }
        }
    }

    /// The glyphs along the curves that have one: every [`GLYPH_EVERY`] columns (offset per
    /// glyph, so that two glyphed curves never share a column), where the curve crosses the
    /// column (interpolated along its segments).
    fn render_glyphs(&self, plot: Rect, buf: &mut Buffer, ctx: &Look) {
        let [x0, x1] = self.x.bounds;
        let last_col = f64::from(plot.width.saturating_sub(1)).max(1.0);
        for s in &self.series {
            let Some(g) = s.glyph else { continue };
            let (u, a) = GLYPHS[g % GLYPHS.len()];
            let glyph = if ctx.unicode() { u } else { &a[..1] };
            let style = Style::new()
                .fg(s.color)
                .bg(ctx.theme.color(Ink::Background));
            let offset = (g as u16 * 3) % GLYPH_EVERY;
            for col in (offset..plot.width).step_by(usize::from(GLYPH_EVERY)) {
                let x = x0 + (x1 - x0) * f64::from(col) / last_col;
                let y = s.points.windows(2).find_map(|w| {
                    let (a, b) = (w[0], w[1]);
                    let within = (a.0.min(b.0)..=a.0.max(b.0)).contains(&x) && a.0 != b.0;
                    within.then(|| a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0))
                });
                if let Some(y) = y.filter(|y| (self.y.bounds[0]..=self.y.bounds[1]).contains(y)) {
                    let row = cell_of(y, self.y.bounds, plot.height, true);
                    buf[(plot.x + col, plot.y + row)]
                        .set_symbol(glyph)
                        .set_style(style);
                }
            }
        }
    }

    /// The legend's entries: the named series, but for one named as the marks are (their error
    /// bars), which the marks' row lists with the glyph drawn for them.
    pub fn legend_entries(&self) -> Vec<&Series<'_>> {
        self.series
            .iter()
            .filter(|s| super::listed_apart(&s.name, self.marks_label.as_deref()))
            .collect()
    }

    /// The legend's rows of symbols after the series, as (symbol, name): the marks drawn as
    /// circles when they are listed, then the current point.
    fn legend_symbols(&self, unicode: bool) -> Vec<(&'static str, &str)> {
        let marks = self
            .marks_label
            .as_deref()
            .map(|l| (ring_symbol(unicode), l));
        let now = self.marker.map(|_| (now_symbol(unicode), "now"));
        marks.into_iter().chain(now).collect()
    }

    /// The legend's width (a sample of two cells, a space, the longest name) and rows (one a
    /// named series, one each for the listed marks and the current point), or `None` when it
    /// has none.
    fn legend_size(&self) -> Option<(u16, u16)> {
        let entries = self.legend_entries();
        let symbols = self.legend_symbols(true);
        let rows = (entries.len() + symbols.len()) as u16;
        let width = entries
            .iter()
            .map(|s| cells(&s.name))
            .chain(symbols.iter().map(|(.., name)| cells(name)))
            .max()
            .unwrap_or(0) as u16
            + 3;
        (rows > 0).then_some((width, rows))
    }

    /// The legend: at `outside` when the geometry placed it beside or below the plot, else in
    /// whichever corner of the plot above the note's `note_rows` holds the fewest painted cells.
    fn render_legend(
        &self,
        plot: Rect,
        note_rows: u16,
        outside: Option<Rect>,
        buf: &mut Buffer,
        ctx: &Look,
    ) {
        let plot = Rect {
            height: plot.height - note_rows.min(plot.height.saturating_sub(1)),
            ..plot
        };
        let th = ctx.theme;
        let unicode = ctx.unicode();
        let entries = self.legend_entries();
        let Some((width, rows)) = self.legend_size() else {
            return;
        };
        let (x, y) = match outside {
            Some(r) => (r.x, r.y),
            None if width + 2 > plot.width || rows > plot.height => return,
            None => self.legend_corner(plot, width, rows, buf),
        };
        let bg = th.style(Ink::Text);
        for (i, s) in entries.iter().enumerate() {
            let row = y + i as u16;
            buf.set_stringn(x, row, " ".repeat(width as usize), width as usize, bg);
            buf.set_string(
                x,
                row,
                s.sample(unicode),
                Style::new().fg(s.color).bg(th.color(Ink::Background)),
            );
            buf.set_stringn(
                x + 3,
                row,
                &s.name,
                (width - 3) as usize,
                th.style(Ink::Text),
            );
        }
        for (i, (symbol, name)) in self.legend_symbols(unicode).into_iter().enumerate() {
            let row = y + (entries.len() + i) as u16;
            buf.set_stringn(x, row, " ".repeat(width as usize), width as usize, bg);
            buf.set_string(
                x,
                row,
                symbol,
                th.style(Ink::Marker).add_modifier(Modifier::BOLD),
            );
            buf.set_stringn(x + 3, row, name, (width - 3) as usize, th.style(Ink::Text));
        }
    }

    /// The corner of `plot` where a legend of `width` × `rows` covers the fewest painted
    /// cells.
    fn legend_corner(&self, plot: Rect, width: u16, rows: u16, buf: &Buffer) -> (u16, u16) {
        let corners = [
            (plot.right() - width, plot.y),
            (plot.x + 1, plot.y),
            (plot.right() - width, plot.bottom() - rows),
            (plot.x + 1, plot.bottom() - rows),
        ];
        let busy = |(x, y): (u16, u16)| {
            let mut n = 0;
            for r in y..y + rows {
                for c in x..x + width {
                    if buf[(c, r)].symbol() != " " && buf[(c, r)].symbol() != "\u{2800}" {
                        n += 1;
                    }
                }
            }
            n
        };
        corners
            .into_iter()
            .min_by_key(|&c| busy(c))
            .unwrap_or(corners[0])
    }
}

/// Theme colours given to a panel's curves in order (cycled).
const PALETTE: [Ink; 6] = [
    Ink::Curve,
    Ink::Curve2,
    Ink::Marker,
    Ink::Title,
    Ink::Focus,
    Ink::Lock,
];

/// `s` for the screen: as is in Unicode, else in 7-bit ASCII ([`crate::term::to_ascii`]: ξ* →
/// xi*, η̄ → etabar, ΔΦ → DeltaPhi, …).
pub(crate) fn label(s: &str, unicode: bool) -> String {
    if unicode {
        s.to_string()
    } else {
        crate::term::to_ascii(s).into_owned()
    }
}

/// A value in the plotted coordinate of `scale` (log10 on a log axis; NaN where ≤ 0).
fn plotted(v: f64, scale: Scale) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log if v > 0.0 => v.log10(),
        Scale::Log => f64::NAN,
    }
}

/// A panel's curves in plotted coordinates, which the [`Plot`] borrows.
pub struct Plotted<'p> {
    panel: &'p Panel,
    curves: Vec<Vec<(f64, f64)>>,
}

impl<'p> Plotted<'p> {
    /// Transforms the panel's points to plotted coordinates.
    pub fn new(panel: &'p Panel) -> Self {
        let (sx, sy) = (panel.x.scale, panel.y.scale);
        let curves = panel
            .curves
            .iter()
            .map(|c| {
                c.points
                    .iter()
                    .map(|p| (plotted(p[0], sx), plotted(p[1], sy)))
                    .collect()
            })
            .collect();
        Self { panel, curves }
    }

    /// The chart of the panel.
    pub fn plot(&self, ctx: &Look) -> Plot<'_> {
        let u = ctx.unicode();
        let p = self.panel;
        let axis = |a: &AxisSpec| {
            let b = a.bounds.map(|v| plotted(v, a.scale));
            Axis {
                title: label(&a.label, u),
                // Decades are whole: log10 of the double nearest 10^k may be off by an ulp.
                bounds: if a.scale == Scale::Log {
                    b.map(f64::round)
                } else {
                    b
                },
                scale: a.scale,
            }
        };
        let mut series: Vec<Series> = p
            .curves
            .iter()
            .zip(&self.curves)
            .enumerate()
            .map(|(i, (c, pts))| Series {
                name: label(&c.label, u),
                points: pts,
                stroke: c.stroke,
                glyph: None,
                color: ctx.theme.color(match c.role {
                    Role::Auto => PALETTE[i % PALETTE.len()],
                    Role::Main => Ink::Curve,
                    Role::Second => Ink::Curve2,
                    Role::Reference => Ink::Asymptote,
                    Role::Highlight => Ink::Marker,
                }),
            })
            .collect();
        distinct_pens(&mut series);
        let title = label(&p.title, u);
        Plot {
            short_title: p
                .short_title
                .as_ref()
                .map_or_else(|| title.clone(), |t| label(t, u)),
            title,
            x: axis(&p.x),
            y: axis(&p.y),
            series,
            marks: p
                .marks
                .iter()
                .map(|m| (plotted(m.x, p.x.scale), plotted(m.y, p.y.scale), m.symbol))
                .collect(),
            marks_label: p.marks_label.as_ref().map(|l| label(l, u)),
            marker: p
                .now
                .as_ref()
                .map(|m| (plotted(m.x, p.x.scale), plotted(m.y, p.y.scale))),
            note: p.note.as_ref().map(|n| label(n, u)),
            aspect: p.aspect(),
        }
    }

    /// Draws the chart into `area`.
    pub fn render(&self, area: Rect, buf: &mut Buffer, ctx: &Look) {
        self.plot(ctx).render(area, buf, ctx);
    }
}

/// Draws `panels` over `area`: all of them by [`layout`] when they fit, else
/// [`grid`] from chart page `page`.
pub fn panels(panels: &[&Panel], area: Rect, buf: &mut Buffer, ctx: &Look, page: usize) {
    if panels.is_empty() {
        return;
    }
    let cells: Vec<(usize, Rect)> = match layout(area, panels.len()) {
        Some(rects) => rects.into_iter().enumerate().collect(),
        None => grid(area, panels.len(), page),
    };
    for (i, rect) in cells {
        Plotted::new(panels[i]).render(rect, buf, ctx);
    }
}

/// Whole-decade bounds [floor(log10 lo), ceil(log10 hi)] covering positive values in `ys`
/// (plotted as log10), with at most `max_decades` decades counted down from the top, and at
/// least one decade.
pub fn decade_bounds(log_values: impl Iterator<Item = f64>, max_decades: f64) -> [f64; 2] {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in log_values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return [-1.0, 0.0];
    }
    let top = (hi - 1e-9).ceil();
    let bottom = (lo + 1e-9).floor().max(top - max_decades);
    [bottom.min(top - 1.0), top]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An empty map of [0, `side`]² drawn with equal scales.
    fn square(side: f64) -> Panel {
        let axis = |label: &str| AxisSpec {
            label: label.into(),
            scale: Scale::Linear,
            bounds: [0.0, side],
        };
        Panel {
            x: axis("x"),
            y: axis("y"),
            equal_scale: true,
            ..Panel::default()
        }
    }

    /// A solid curve named `label` through (1, 1) and (2, 2).
    fn curve(label: &str) -> crate::chart::Curve {
        crate::chart::Curve {
            role: Role::Auto,
            label: label.into(),
            params: Vec::new(),
            stroke: Stroke::Solid,
            points: vec![[1.0, 1.0], [2.0, 2.0]],
        }
    }

    /// `theme` with braille markers.
    fn braille(theme: &Theme) -> Look<'_> {
        Look {
            theme,
            marker: MarkerKind::Braille,
        }
    }

    /// With equal scales a square of the data is a square on screen: twice as many cells
    /// across as down (to the nearest cell), the plot and its axes centred, in a wide area
    /// and in a tall one.
    #[test]
    fn equal_scales_draw_a_square_as_a_square() {
        let panel = square(20.0);
        let theme = Theme::builtin_default();
        let look = braille(&theme);
        let plotted = Plotted::new(&panel);
        let plot = plotted.plot(&look);
        for inner in [Rect::new(3, 2, 120, 30), Rect::new(3, 2, 30, 60)] {
            let Geometry {
                plot: p,
                used,
                legend,
                ..
            } = plot.geometry(inner, true).unwrap();
            assert_eq!(legend, None, "no legend without curves");
            assert!(p.width.abs_diff(2 * p.height) <= 1, "{p:?} in {inner:?}");
            assert!(
                p.width == inner.width - (used.width - p.width) || p.height == inner.height - 2
            );
            let (left, right) = (used.x - inner.x, inner.right() - used.right());
            let (top, bottom) = (used.y - inner.y, inner.bottom() - used.bottom());
            assert!(
                left.abs_diff(right) <= 1 && top.abs_diff(bottom) <= 1,
                "{used:?}"
            );
        }
        let free = Panel {
            equal_scale: false,
            ..panel.clone()
        };
        let wide = Rect::new(0, 0, 120, 30);
        let g = Plotted::new(&free)
            .plot(&look)
            .geometry(wide, true)
            .unwrap();
        assert_eq!(
            (g.used, g.plot.height),
            (wide, 28),
            "without equal scales the plot fills"
        );
    }

    /// With equal scales the legend goes where the square leaves room: beside the plot in a
    /// wide area, below it in a tall one, the plot as large as without a legend and the two
    /// centred together, apart by one cell; below a plot made shorter by at most a quarter when
    /// the plot fills its area; inside it where no such room can be made.
    #[test]
    fn an_equal_scale_legend_goes_beside_or_below_the_plot_when_there_is_room() {
        let bare = square(20.0);
        let panel = Panel {
            curves: vec![curve("a curve of some length"), curve("another")],
            ..bare.clone()
        };
        let theme = Theme::builtin_default();
        let look = braille(&theme);
        let (with, without) = (Plotted::new(&panel), Plotted::new(&bare));
        let (with, without) = (with.plot(&look), without.plot(&look));
        // Legend: 3 + 22 cells across, 2 rows.
        let (wide, tall, tight) = (
            Rect::new(3, 2, 80, 20),
            Rect::new(3, 2, 40, 40),
            Rect::new(0, 0, 30, 10),
        );
        for (inner, beside) in [(wide, true), (tall, false)] {
            let g = with.geometry(inner, true).unwrap();
            let bare = without.geometry(inner, true).unwrap();
            assert_eq!(g.plot.width, bare.plot.width);
            assert_eq!(g.plot.height, bare.plot.height);
            let l = g.legend.unwrap();
            assert_eq!((l.width, l.height), (25, 2));
            assert!(
                inner.intersection(l) == l && !l.intersects(g.used),
                "{l:?} {g:?}"
            );
            let (left, right, top, bottom) = if beside {
                assert_eq!(l.x, g.used.right() + 1);
                assert!(l.y >= g.plot.y && l.bottom() <= g.plot.bottom());
                (g.used.x, l.right(), g.used.y, g.used.bottom())
            } else {
                assert_eq!(l.y, g.used.bottom() + 1);
                (g.used.x, g.used.right(), g.used.y, l.bottom())
            };
            let centred = |a: u16, b: u16, lo: u16, hi: u16| (a - lo).abs_diff(hi - b) <= 1;
            assert!(
                centred(left, right, inner.x, inner.right())
                    && centred(top, bottom, inner.y, inner.bottom()),
                "{g:?} in {inner:?}"
            );
        }
        // A square filling its area leaves no room: a plot a quarter shorter or less makes it.
        let snug = Rect::new(0, 0, 46, 22);
        let (g, bare) = (
            with.geometry(snug, true).unwrap(),
            without.geometry(snug, true).unwrap(),
        );
        let l = g.legend.expect("below a shorter plot");
        assert_eq!(l.y, g.used.bottom() + 1, "{g:?}");
        assert!(snug.intersection(l) == l);
        assert!(
            g.plot.height < bare.plot.height
                && f64::from(g.plot.height) >= (1.0 - LEGEND_SHRINK) * f64::from(bare.plot.height),
            "{g:?} {bare:?}"
        );
        assert_eq!(with.geometry(tight, true).unwrap().legend, None);
    }

    /// Marks drawn as circles are listed in the legend when the panel names them, after the
    /// series; unnamed they are not. A series named as they are (their error bars) is that one
    /// row, showing the circle drawn, not the bars' stroke (scene 7 listed its Monte Carlo
    /// points as `━·` while drawing ○).
    #[test]
    fn named_marks_have_a_legend_row() {
        let mark = crate::chart::Mark {
            label: "one".into(),
            x: 10.0,
            y: 10.0,
            symbol: None,
        };
        let theme = Theme::builtin_default();
        let look = braille(&theme);
        for (named, bars) in [(true, false), (false, false), (true, true)] {
            let mut curves = vec![curve("a curve")];
            curves.extend(bars.then(|| curve("impurity")));
            let panel = Panel {
                curves,
                marks: vec![mark.clone()],
                marks_label: named.then(|| "impurity".into()),
                equal_scale: false,
                ..square(20.0)
            };
            let plotted = Plotted::new(&panel);
            let area = Rect::new(0, 0, 60, 20);
            let mut buf = Buffer::empty(area);
            plotted.plot(&look).render(area, &mut buf, &look);
            let text = crate::snapshot::plain(&buf);
            let lines: Vec<&str> = text.lines().collect();
            let series = lines.iter().position(|l| l.contains("━━ a curve"));
            let ring = lines.iter().position(|l| l.contains("○  impurity"));
            assert!(series.is_some(), "{text}");
            assert_eq!(ring, named.then(|| series.unwrap() + 1), "{text}");
            let rows = lines.iter().filter(|l| l.contains("impurity")).count();
            assert_eq!(rows, usize::from(named), "{text}");
        }
    }

    /// A note wider than its plot breaks after its colon, and every word of it shows, in the
    /// plot's last rows; a note that fits stays on one row.
    #[test]
    fn a_note_too_wide_for_its_plot_breaks_after_its_colon() {
        let note = "h > 0.01: Fokker–Planck off by > 1 %";
        let panel = Panel {
            note: Some(note.into()),
            equal_scale: false,
            ..square(20.0)
        };
        let theme = Theme::builtin_default();
        let look = braille(&theme);
        let plotted = Plotted::new(&panel);
        let plot = plotted.plot(&look);
        let text = |area: Rect| {
            let mut buf = Buffer::empty(area);
            plot.render(area, &mut buf, &look);
            crate::snapshot::plain(&buf)
        };
        let narrow = text(Rect::new(0, 0, 38, 16));
        for part in ["h > 0.01:", "Fokker–Planck off by > 1 %"] {
            assert!(
                narrow.lines().any(|l| l.contains(part)),
                "{part} in\n{narrow}"
            );
        }
        let wide = text(Rect::new(0, 0, 100, 30));
        assert!(wide.lines().any(|l| l.contains(note)), "{wide}");
    }

    /// A square plot shorter than its area has ticks of its own (0, 2.5, … where the area's
    /// height would give 0, 2, …): its y labels, however wide, stay inside the border.
    #[test]
    fn equal_scale_labels_fit_the_ticks_drawn() {
        let panel = square(21.5);
        let theme = Theme::builtin_default();
        let look = braille(&theme);
        for (w, h) in [(42, 38), (62, 46), (52, 22), (40, 60)] {
            let area = Rect::new(0, 0, w, h);
            let mut buf = Buffer::empty(area);
            Plotted::new(&panel).render(area, &mut buf, &look);
            for row in 1..h - 1 {
                assert_eq!(buf[(0, row)].symbol(), "│", "{w}x{h}, row {row}");
            }
        }
    }

    #[test]
    fn titles_are_shortened_at_word_boundaries() {
        let t = "Order parameter φ_s(h), ξ* = 0.9000";
        assert_eq!(shorten(t, 40, true), t);
        assert_eq!(shorten(t, 30, true), "Order parameter φ_s(h)…");
        assert_eq!(
            shorten("φP(φ, s) from φ0 = 1, λ1 = 0.091", 27, true),
            "φP(φ, s) from φ0 = 1 …"
        );
        assert_eq!(shorten(t, 23, true), "Order parameter φ_s(h)…");
        assert_eq!(shorten(t, 22, true), "Order parameter…");
        assert_eq!(shorten(t, 16, false), "Order...");
        assert_eq!(shorten("Supercalifragilistic", 8, true), "Superca…");
        for w in 0..40 {
            assert!(cells(&shorten(t, w, true)) <= w.max(1), "{w}");
        }
    }

    /// A title with φ̄ (φ and a combining bar, one cell) that fits exactly is kept whole, and
    /// one cell fewer cuts it after a whole word, the bar kept with its φ.
    #[test]
    fn a_barred_phi_takes_one_cell_in_a_title() {
        let t = "Order parameter φ̄_s(h), ξ* = 0.9000";
        let w = t.chars().count() - 1;
        assert_eq!(shorten(t, w, true), t);
        assert_eq!(shorten(t, w - 1, true), "Order parameter φ̄_s(h)…");
        assert_eq!(shorten("φ̄_sφ̄_sφ̄_s", 5, true), "φ̄_sφ̄…");
    }

    #[test]
    fn decade_labels() {
        assert_eq!(decade_label(-8, true), "10⁻⁸");
        assert_eq!(decade_label(12, true), "10¹²");
        assert_eq!(decade_label(0, false), "1e0");
        assert_eq!(decade_label(-3, false), "1e-3");
    }

    #[test]
    fn linear_ticks_end_on_the_axis_end() {
        assert_eq!(nice_ceil(24.1), 30.0);
        assert_eq!(nice_ceil(31.0), 40.0);
        assert_eq!(nice_ceil(100.0), 100.0);
        assert_eq!(nice_step(30.0, 4), 10.0);
        assert_eq!(nice_step(5.0, 4), 2.5);
        assert_eq!(nice_step(60.0, 4), 20.0);
    }

    /// An axis with bounds at ±∞, NaN, reversed or ±1e308 apart (a panel at the edge of the
    /// doubles) gets no ticks, at once; an axis of all the doubles' decades still gets them.
    #[test]
    fn degenerate_axes_get_no_ticks() {
        let axis = |bounds, scale| Axis {
            title: String::new(),
            bounds,
            scale,
        };
        for scale in [Scale::Log, Scale::Linear] {
            for bounds in [
                [f64::NEG_INFINITY, 0.0],
                [0.0, f64::INFINITY],
                [f64::NAN, 1.0],
                [1.0, 0.0],
            ] {
                assert!(
                    ticks(&axis(bounds, scale), 80, true, true).is_empty(),
                    "{bounds:?}"
                );
            }
        }
        // 2·10³⁰⁰ decades are not listed; as a linear range the same bounds are a few steps.
        assert!(ticks(&axis([-1e300, 1e300], Scale::Log), 80, true, true).is_empty());
        let linear = ticks(&axis([-1e300, 1e300], Scale::Linear), 80, true, true);
        assert!((2..=11).contains(&linear.len()), "{linear:?}");
        let all = ticks(&axis([-324.0, 308.0], Scale::Log), 80, true, true);
        assert_eq!(all.len(), 633);
    }

    /// Every linear tick label reads back as its tick's value (to a millionth of the spacing),
    /// over axes of every magnitude and offset the charts use and beyond: spans 10⁻⁶ … 10⁶,
    /// bounds from −10 to +10 spans off zero, 8 to 120 cells.
    #[test]
    fn linear_tick_labels_are_their_ticks_values() {
        let mut checked = 0;
        for exp in -6..=6 {
            for mantissa in [1.0, 1.3, 2.0, 2.5, 3.0, 4.5, 6.0, 7.5] {
                let span = mantissa * 10f64.powi(exp);
                for offset in [-10.0, -1.0, -0.5, -0.3, 0.0, 0.1, 0.7, 3.0, 10.0] {
                    for cells in [8, 13, 24, 40, 81, 120] {
                        for along_x in [true, false] {
                            let lo = offset * span;
                            let axis = Axis {
                                title: String::new(),
                                bounds: [lo, lo + span],
                                scale: Scale::Linear,
                            };
                            let t = ticks(&axis, cells, false, along_x);
                            let step = t.get(1).map_or(span, |b| b.0 - t[0].0);
                            for (v, label) in &t {
                                let label = label.as_deref().unwrap();
                                let read: f64 = label.parse().unwrap_or(f64::NAN);
                                assert!(
                                    (read - v).abs() <= 1e-6 * step,
                                    "tick {v} (step {step}) labelled {label:?}"
                                );
                                checked += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
        assert_eq!(linear_label(-0.075, 0.025), "-0.075");
        assert_eq!(linear_label(0.5, 0.5), "0.5");
        assert_eq!(linear_label(20.0, 10.0), "20");
        assert_eq!(linear_label(12500.0, 2500.0), "1.25e4");
        assert_eq!(linear_label(2.5e-5, 2.5e-5), "2.5e-5");
    }

    #[test]
    fn seven_bit_labels_spell_out_the_symbols() {
        assert_eq!(label("φ̄_s", false), "phibar_s");
        assert_eq!(label("Monte Carlo ± σ", false), "Monte Carlo +- sigma");
        assert_eq!(label("Fokker–Planck, O(h)", false), "Fokker-Planck, O(h)");
    }

    #[test]
    fn bounds_are_whole_decades() {
        let b = decade_bounds([-7.3, -0.2, 0.5].into_iter(), 20.0);
        assert_eq!(b, [-8.0, 1.0]);
        let b = decade_bounds([-30.0, 2.0].into_iter(), 10.0);
        assert_eq!(b, [-8.0, 2.0]);
        assert_eq!(decade_bounds([3.0].into_iter(), 10.0), [2.0, 3.0]);
    }

    #[test]
    fn clipping() {
        let c = clip((-1.0, 0.5), (2.0, 0.5), [0.0, 1.0], [0.0, 1.0]).unwrap();
        assert_eq!(c, ((0.0, 0.5), (1.0, 0.5)));
        assert!(clip((-1.0, 2.0), (-0.5, 3.0), [0.0, 1.0], [0.0, 1.0]).is_none());
    }

    #[test]
    fn x_log_labels_sit_on_their_ticks() {
        let axis = Axis {
            title: "h".into(),
            bounds: [-8.0, 0.0],
            scale: Scale::Log,
        };
        let t = ticks(&axis, 81, false, true);
        assert_eq!(t.len(), 9);
        // 80 cells over 8 decades: every decade 10 cells apart, labels fit.
        assert!(t.iter().all(|(_, l)| l.is_some()));
        assert_eq!(cell_of(-4.0, axis.bounds, 81, false), 40);
        let sparse = ticks(&axis, 17, false, true);
        assert!(sparse.iter().filter(|(_, l)| l.is_some()).count() < 9);
    }
}
