//! Presentation mode (`z`): one chart of the current scene over the whole window, with the
//! knobs (every one the arrow keys move, the focused one marked ▶, the locked one of ξ* and α
//! marked as on the dashboard's panel) and readouts beside it, for the back of a room. In a
//! narrow window they go below it, in as many rows as they take while the chart keeps its
//! minimum height, else ending in an ellipsis where some are left out.
//! `c` shows the scene's next chart, `z` goes back to the dashboard.

use super::{Ctx, readouts, status};
use crate::chart::text::{Plotted, shorten};
use crate::dashboard::app::{App, Control};
use crate::real;
use crate::term::cells;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};

/// Width of the readouts column beside the chart.
const SIDE: u16 = 30;
/// Narrowest window that keeps the readouts beside the chart (else they go below it).
const SIDE_FROM: u16 = 90;

/// The chart of the scene that presentation mode shows: `page` counts charts (wrapping).
pub(crate) fn chart_index(app: &App) -> usize {
    app.chart_page() % app.scene_view().charts().max(1)
}

/// Draws presentation mode over `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let th = ctx.theme;
    let [head, body, foot] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let panels = app.scene_view().data(ctx);
    let n = panels.len();
    let k = chart_index(app).min(n.saturating_sub(1));
    let keys = if n > 1 {
        " c next chart  z back "
    } else {
        " z back "
    };
    let title = format!(" {}: chart {} of {} ", app.scene.title(), k + 1, n.max(1));
    buf.set_string(
        head.x,
        head.y,
        shorten(&title, usize::from(head.width), ctx.unicode()),
        th.style(Role::Title).add_modifier(Modifier::BOLD),
    );
    let kw = cells(keys) as u16;
    if head.width >= cells(&title) as u16 + kw {
        buf.set_string(head.right() - kw, head.y, keys, th.style(Role::Muted));
    }
    let params = parameters(app, ctx);
    let (chart, side, strip) = if area.width >= SIDE_FROM {
        let [chart, side] =
            Layout::horizontal([Constraint::Fill(1), Constraint::Length(SIDE)]).areas(body);
        (chart, Some(side), None)
    } else {
        // As many rows as the knobs and readouts take where the chart keeps its minimum
        // height, else two, ending in an ellipsis.
        let room = body.height.saturating_sub(crate::chart::grid::MIN_CHART.1);
        let lines = strip_lines(app, ctx, &params, body.width, room.max(2));
        let [chart, strip] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(lines.len() as u16)])
                .areas(body);
        (chart, None, Some((strip, lines)))
    };
    if let Some(p) = panels.get(k) {
        Plotted::new(p).render(chart, buf, &ctx.look());
    }
    if let Some(side) = side {
        let [block, values] = Layout::vertical([
            Constraint::Length(params.rows.len() as u16 + 2),
            Constraint::Length(readouts::HEIGHT),
        ])
        .areas(side);
        // The locked value a cell to the left, for the lock mark in the row's last cell.
        let mut rows = params.rows.clone();
        if let Some((_, value)) = params.lock.and_then(|i| rows.get_mut(i)) {
            value.push(' ');
        }
        readouts::list(&params.title, &rows, block, buf, ctx);
        let row = |i: usize| block.y + 1 + i as u16;
        if let Some(i) = params.focus {
            buf.set_string(
                block.x + 1,
                row(i),
                super::controls::focus_mark(ctx),
                th.style(Role::Focus),
            );
        }
        if let Some(i) = params.lock {
            buf.set_span(
                block.right() - 2,
                row(i),
                &super::controls::lock_mark(ctx),
                1,
            );
        }
        readouts::render(values, buf, ctx, &app.collision);
    }
    if let Some((strip, lines)) = strip {
        for (i, line) in lines.iter().enumerate() {
            buf.set_line(strip.x, strip.y + i as u16, line, strip.width);
        }
    }
    status::render(app, foot, buf, ctx);
}

/// One knob or readout in the strip: its spans.
type Item = Vec<Span<'static>>;

/// The cells of an item.
fn item_cells(item: &[Span]) -> usize {
    item.iter().map(|s| cells(&s.content)).sum()
}

/// The cells of a row of items.
fn row_cells(row: &[Item]) -> usize {
    row.iter().map(|i| item_cells(i)).sum()
}

/// The strip under the chart: the knobs (the focused one marked, the locked one with the lock
/// mark) and the readouts, each item on the row it fits in `width` cells, else on the next, in
/// at most `rows` rows; where that leaves some out, the last row ends in an ellipsis (`…`, or
/// `...` in ASCII) in place of the items whose room it needs.
fn strip_lines(app: &App, ctx: &Ctx, params: &Params, width: u16, rows: u16) -> Vec<Line<'static>> {
    let width = usize::from(width);
    let bold = ctx.theme.style(Role::Text).add_modifier(Modifier::BOLD);
    let items = params
        .rows
        .iter()
        .cloned()
        .chain(readouts::values(ctx, &app.collision, width))
        .enumerate()
        .map(|(i, (name, value))| {
            let lead = if params.focus == Some(i) {
                super::controls::focus_mark(ctx)
            } else {
                " "
            };
            let mut item = vec![Span::styled(format!("{lead}{name} {value} "), bold)];
            if params.lock == Some(i) {
                item.extend([super::controls::lock_mark(ctx), Span::raw(" ")]);
            }
            item
        });
    let mut lines: Vec<Vec<Item>> = Vec::new();
    for item in items {
        match lines.last_mut() {
            Some(line) if row_cells(line) + item_cells(&item) <= width => {
                line.push(item);
            }
            _ => lines.push(vec![item]),
        }
    }
    if lines.len() > usize::from(rows) {
        lines.truncate(usize::from(rows));
        let ellipsis = vec![Span::styled(if ctx.unicode() { "…" } else { "..." }, bold)];
        if let Some(last) = lines.last_mut() {
            while last.len() > 1 && row_cells(last) + item_cells(&ellipsis) > width {
                last.pop();
            }
            last.push(ellipsis);
        }
    }
    lines
        .into_iter()
        .map(|items| Line::from(items.into_iter().flatten().collect::<Vec<_>>()))
        .collect()
}

/// The knobs or the run's parameters as presentation mode shows them.
struct Params {
    /// The panel's title.
    title: String,
    /// (name, value).
    rows: Vec<(String, String)>,
    /// The row of the focused control.
    focus: Option<usize>,
    /// The row of the locked one of ξ* and α.
    lock: Option<usize>,
}

/// The parameters: every knob the arrow keys move (ξ*, h, α, φ0; α "unreachable" where no α
/// gives ξ*) with the focus and the lock, or the run's parameters, without either, for a scene
/// with a run of its own.
fn parameters(app: &App, ctx: &Ctx) -> Params {
    if let Some((title, rows)) = super::controls::fixed_rows(ctx) {
        return Params {
            title,
            rows,
            focus: None,
            lock: None,
        };
    }
    let g = &ctx.glyphs;
    let knobs = Control::ALL
        .iter()
        .map(|c| {
            let value = c
                .value(&app.knobs)
                .map_or_else(|| "unreachable".into(), |v| real::readout(v, g.infinity));
            ((c.spec().name)(g).to_string(), value)
        })
        .collect();
    Params {
        title: "Parameters".into(),
        rows: knobs,
        focus: Control::ALL.iter().position(|&c| c == app.focus),
        lock: Control::ALL
            .iter()
            .position(|&c| super::controls::locked(c, app.knobs.lock)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::grid::MIN_CHART;
    use crate::chart::text::label;
    use crate::dashboard::{Lock, MarkerKind};

    fn app(marker: MarkerKind) -> App {
        let c = hcs_model::params::Collision::default();
        let themes = vec![crate::theme::Theme::builtin_default()];
        let knobs = crate::dashboard::update::preset_knobs(0, &c, 1.0);
        let mut app = App::new(knobs, c, themes, 0, marker);
        app.present = true;
        app
    }

    /// The text of row `y` of `buf` from column 0 up to `x`.
    fn before(buf: &Buffer, x: u16, y: u16) -> String {
        (0..x).map(|x| buf[(x, y)].symbol()).collect()
    }

    /// At 60×20, 80×24 and 160×48, in Unicode and in ASCII, with either of ξ* and α locked: the
    /// lock mark, once, right after the locked knob's name and value, in the dashboard's style;
    /// below the chart (60×20, 80×24) every readout, and the chart keeps its minimum height.
    #[test]
    fn presentation_mode_shows_the_lock_and_every_readout() {
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let u = marker != MarkerKind::Ascii;
            let mut app = app(marker);
            for (lock, control) in [(Lock::Xi, Control::Xi), (Lock::Alpha, Control::Alpha)] {
                app.knobs.lock = lock;
                for (w, h) in [(60, 20), (80, 24), (160, 48)] {
                    let buf = super::super::frame(&app, w, h);
                    let frame = crate::snapshot::plain(&buf);
                    let theme = app.theme();
                    let ctx = Ctx::of(&app, &theme);
                    let mark = super::super::controls::lock_mark(&ctx);
                    let marks: Vec<(u16, u16)> = (0..h)
                        .flat_map(|y| (0..w).map(move |x| (x, y)))
                        .filter(|&p| {
                            buf[p].symbol() == mark.content
                                && buf[p].style() == buf[p].style().patch(mark.style)
                        })
                        .collect();
                    assert_eq!(marks.len(), 1, "{w}x{h}, {lock:?}:\n{frame}");
                    let (x, y) = marks[0];
                    let (name, value) = &parameters(&app, &ctx).rows[control.index()];
                    let shown = before(&buf, x, y);
                    let (name, value) = (label(name, u), label(value, u));
                    let head = shown.trim_end().strip_suffix(value.as_str());
                    assert!(
                        head.is_some_and(|head| head.trim_end().ends_with(&name)),
                        "{w}x{h}, {lock:?}: {shown:?}\n{frame}"
                    );
                    if w >= SIDE_FROM {
                        continue;
                    }
                    let lines: Vec<&str> = frame.lines().collect();
                    // The chart's bottom border, the strip below it, the status line last.
                    let bottom = lines[..lines.len() - 1]
                        .iter()
                        .rposition(|l| l.starts_with(['└', '+']))
                        .unwrap();
                    assert!(bottom >= usize::from(MIN_CHART.1), "{w}x{h}:\n{frame}");
                    // Each row with the space its last item ends in (plain text drops it).
                    let strip: String = lines[bottom + 1..lines.len() - 1]
                        .iter()
                        .map(|l| format!("{l} \n"))
                        .collect();
                    for (name, value) in readouts::values(&ctx, &app.collision, usize::from(w)) {
                        let item = label(&format!(" {name} {value} "), u);
                        assert!(strip.contains(&item), "{w}x{h}: {item:?}\n{frame}");
                    }
                }
            }
        }
    }

    /// Where the strip has fewer rows than its knobs and readouts take, its last row ends in an
    /// ellipsis after whole items, within the width.
    #[test]
    fn a_strip_too_short_ends_in_an_ellipsis() {
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let app = app(marker);
            let theme = app.theme();
            let ctx = Ctx::of(&app, &theme);
            let params = parameters(&app, &ctx);
            let text = |l: &Line| {
                l.spans
                    .iter()
                    .map(|s| s.content.as_ref())
                    .collect::<String>()
            };
            let all: Vec<String> = strip_lines(&app, &ctx, &params, 60, u16::MAX)
                .iter()
                .map(text)
                .collect();
            assert!(all.len() > 2, "{all:?}");
            let ellipsis = if ctx.unicode() { "…" } else { "..." };
            assert!(all.iter().all(|l| !l.ends_with(ellipsis)), "{all:?}");
            let cut: Vec<String> = strip_lines(&app, &ctx, &params, 60, 2)
                .iter()
                .map(text)
                .collect();
            assert_eq!(cut.len(), 2);
            assert_eq!(cut[0], all[0]);
            let kept = cut[1].strip_suffix(ellipsis).unwrap();
            assert!(all[1].starts_with(kept) && kept.ends_with(' '), "{cut:?}");
            assert!(cells(&cut[1]) <= 60, "{cut:?}");
        }
    }
}
