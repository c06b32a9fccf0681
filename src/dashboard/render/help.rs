//! The help overlay (`?`), listing every key of the keymap, and the short key panel under the
//! readouts.

use super::Ctx;
use crate::term::cells;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

/// Every key, as (keys, what they do, whether they move the knobs): the keymap's rows
/// ([`crate::dashboard::keymap`]).
pub(crate) fn keys(ctx: &Ctx) -> Vec<(&'static str, String, bool)> {
    crate::dashboard::keymap::help_rows(&ctx.glyphs, ctx.unicode())
}

/// The help overlay, centred over `area`: every row of the keymap, then a note on the time s
/// when the window has the two rows more it takes.
pub(crate) fn overlay(area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let th = ctx.theme;
    let keys = keys(ctx);
    let note = keys.len() + 4 <= usize::from(area.height);
    let key_w = keys.iter().map(|(k, ..)| cells(k)).max().unwrap_or(0);
    let lines: Vec<Line> = keys
        .iter()
        .map(|(k, what, _)| {
            Line::from(vec![
                Span::styled(
                    format!(" {k:<key_w$}  "),
                    th.style(Role::Focus).add_modifier(Modifier::BOLD),
                ),
                Span::styled(what.clone(), th.style(Role::Text)),
            ])
        })
        .chain(
            [
                Line::raw(""),
                Line::from(Span::styled(
                    if ctx.unicode() {
                        " s: time, ds = ν_c dt (2.5), not a collision count"
                    } else {
                        " s: time, ds = nu_c dt (2.5), not a collision count"
                    },
                    th.style(Role::Muted),
                )),
            ]
            .into_iter()
            .filter(|_| note),
        )
        .collect();
    let w = (lines.iter().map(Line::width).max().unwrap_or(0) as u16 + 3).min(area.width);
    let h = (lines.len() as u16 + 2).min(area.height);
    let rect = super::centered(area, w, h);
    Clear.render(rect, buf);
    Paragraph::new(lines)
        .style(th.style(Role::Text))
        .block(
            Block::default()
                .borders(Borders::ALL)
                .border_style(th.style(Role::Focus))
                .title(Span::styled(
                    " Keys (Esc or ? closes) ",
                    th.style(Role::Title).add_modifier(Modifier::BOLD),
                )),
        )
        .render(rect, buf);
}

/// The width of the key panel's column of keys (a longer key pushes its text on).
const KEY_COLUMN: usize = 11;

/// The key panel under the readouts, in the wider side panel ([`super::PANEL_WIDTH`]) when the
/// window leaves room for it; on a scene with a run of its own, without the keys that move the
/// knobs (they do not act there), which a last line says. When the rows do not all fit, the
/// last one that does says how many more there are, and that `?` lists them.
pub(crate) fn hints(area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    if area.height < 4 || area.width < super::PANEL_WIDTH[1] {
        return;
    }
    let th = ctx.theme;
    let block = super::titled("Keys", th);
    let inner = block.inner(area);
    block.render(area, buf);
    let fixed = ctx.fixed.is_some();
    let rows = keys(ctx)
        .into_iter()
        .filter(|(.., knobs)| !(fixed && *knobs));
    let note = fixed.then(|| ("", "knob keys: not here".to_string(), false));
    let mut rows: Vec<_> = rows.chain(note).collect();
    let height = usize::from(inner.height);
    if rows.len() > height {
        // The last row that fits says how many are left out, and where they are.
        let more = rows.len() - (height - 1);
        rows.truncate(height - 1);
        let ellipsis = if ctx.unicode() { "…" } else { "..." };
        rows.push((ellipsis, format!("{more} more keys: ?"), false));
    }
    for (i, (k, what, _)) in rows.into_iter().enumerate() {
        let line = Line::from(vec![
            Span::styled(format!(" {k:<KEY_COLUMN$} "), th.style(Role::Focus)),
            Span::styled(what, th.style(Role::Muted)),
        ]);
        buf.set_line(inner.x, inner.y + i as u16, &line, inner.width);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::MarkerKind;

    /// The help overlay shows every row of the keymap whole, from the smallest window up, in
    /// both glyph sets.
    #[test]
    fn the_help_overlay_shows_every_row() {
        use crate::dashboard::update::{Action, preset_knobs, update};
        let c = hcs_model::params::Collision::default();
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let themes = vec![crate::theme::Theme::builtin_default()];
            let mut app =
                crate::dashboard::App::new(preset_knobs(0, &c, 1.0), c, themes, 0, marker);
            update(&mut app, Action::ToggleHelp);
            let g = super::super::glyphs(marker);
            let rows = crate::dashboard::keymap::help_rows(&g, marker != MarkerKind::Ascii);
            for (w, h) in [(60, 20), (80, 24), (160, 48)] {
                let text = crate::snapshot::plain(&super::super::frame(&app, w, h));
                for (k, what, _) in &rows {
                    let k = crate::chart::text::label(k, marker != MarkerKind::Ascii);
                    let what = crate::chart::text::label(what, marker != MarkerKind::Ascii);
                    assert!(
                        text.lines().any(|l| l.contains(&k) && l.contains(&what)),
                        "{w}x{h}: {k} {what}\n{text}"
                    );
                }
            }
        }
    }

    /// Every row of the key panel, its keys and what they do, fits the panel's width in both
    /// glyph sets: nothing is cut at the panel's edge.
    #[test]
    fn every_key_fits_the_key_panel() {
        let inner = usize::from(super::super::PANEL_WIDTH[1]) - 2;
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let g = super::super::glyphs(marker);
            let unicode = marker != MarkerKind::Ascii;
            for (k, what, _) in crate::dashboard::keymap::help_rows(&g, unicode) {
                let width = 2 + cells(k).max(KEY_COLUMN) + cells(&what);
                assert!(width <= inner, "{k} {what}: {width} columns of {inner}");
            }
        }
    }
}
