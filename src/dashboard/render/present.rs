//! Presentation mode (`z`): one chart of the current scene over the whole window, with the
//! knobs (every one the arrow keys move, the focused one marked ▶) and readouts beside it (below
//! it in a narrow window, as many as its rows hold), for the back of a room.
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
    let (chart, side, strip) = if area.width >= SIDE_FROM {
        let [chart, side] =
            Layout::horizontal([Constraint::Fill(1), Constraint::Length(SIDE)]).areas(body);
        (chart, Some(side), None)
    } else {
        // Three rows for the knobs and the readouts where the chart keeps its minimum height.
        let rows = if body.height >= crate::chart::grid::MIN_CHART.1 + 3 {
            3
        } else {
            2
        };
        let [chart, strip] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(rows)]).areas(body);
        (chart, None, Some(strip))
    };
    if let Some(p) = panels.get(k) {
        Plotted::new(p).render(chart, buf, &ctx.look());
    }
    let (title, params, focus) = parameters(app, ctx);
    let mark = if ctx.unicode() { "▶" } else { ">" };
    if let Some(side) = side {
        let [block, values] = Layout::vertical([
            Constraint::Length(params.len() as u16 + 2),
            Constraint::Length(readouts::HEIGHT),
        ])
        .areas(side);
        readouts::list(&title, &params, block, buf, ctx);
        if let Some(i) = focus {
            buf.set_string(
                block.x + 1,
                block.y + 1 + i as u16,
                mark,
                th.style(Role::Focus),
            );
        }
        readouts::render(values, buf, ctx, &app.collision);
    }
    if let Some(strip) = strip {
        let width = usize::from(strip.width);
        let pairs = params
            .into_iter()
            .chain(readouts::values(ctx, &app.collision, width));
        let mut lines = vec![String::new(); usize::from(strip.height)];
        let mut row = 0;
        for (i, (name, value)) in pairs.enumerate() {
            let lead = if focus == Some(i) { mark } else { " " };
            let item = format!("{lead}{name} {value} ");
            if cells(&lines[row]) + cells(&item) > width {
                row += 1;
                if row == lines.len() {
                    break;
                }
            }
            lines[row].push_str(&item);
        }
        for (i, l) in lines.iter().enumerate() {
            buf.set_string(
                strip.x,
                strip.y + i as u16,
                l,
                th.style(Role::Text).add_modifier(Modifier::BOLD),
            );
        }
    }
    status::render(app, foot, buf, ctx);
}

/// The parameters panel's title, its rows as (name, value) and the row of the focused control:
/// every knob the arrow keys move (ξ*, h, α, φ0; α "unreachable" where no α gives ξ*), or the
/// run's parameters, without a focus, for a scene with a run of its own.
fn parameters(app: &App, ctx: &Ctx) -> (String, Vec<(String, String)>, Option<usize>) {
    if let Some((title, rows)) = super::controls::fixed_rows(ctx) {
        return (title, rows, None);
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
    let focus = Control::ALL.iter().position(|&c| c == app.focus);
    ("Parameters".into(), knobs, focus)
}
