//! The title bar (program, scene list, theme) and the status line (message or key hints).

use super::Ctx;
use crate::dashboard::app::{App, Tone};
use crate::dashboard::scenes::Scene;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};

/// The title bar: `hcs`, the scenes with their number keys (the current one highlighted),
/// the chart page when the window holds only some charts, and the theme.
pub fn title(app: &App, area: Rect, buf: &mut Buffer, ctx: &Ctx, pages: Option<&str>) {
    let th = ctx.theme;
    let mut spans = vec![Span::styled(
        " hcs ",
        th.style(Role::Title)
            .add_modifier(Modifier::BOLD | Modifier::REVERSED),
    )];
    const SUBTITLE: &str = " heavy impurity in a cooling granular fluid ";
    let right = format!(" theme {}  ? help ", app.themes[app.theme_index].name);
    let list: usize = Scene::ALL
        .iter()
        .enumerate()
        .map(|(i, s)| format!(" {} {} ", i + 1, s.title()).chars().count())
        .sum();
    // What the scene list may use: the width less " hcs ", the page hint and the right text.
    let room = usize::from(area.width)
        .saturating_sub(5 + pages.map_or(0, |p| p.chars().count()) + right.chars().count());
    if area.width >= 100 && list + SUBTITLE.len() <= room {
        spans.push(Span::styled(SUBTITLE, th.style(Role::Muted)));
    }
    if list <= room {
        for (i, s) in Scene::ALL.iter().enumerate() {
            let style = if *s == app.scene {
                th.style(Role::Focus).add_modifier(Modifier::BOLD)
            } else {
                th.style(Role::Muted)
            };
            spans.push(Span::styled(format!(" {} {} ", i + 1, s.title()), style));
        }
    } else {
        // Too narrow for every scene: the current one, as "number/count name".
        spans.push(Span::styled(
            format!(
                " {}/{} {} ",
                app.scene.index() + 1,
                Scene::ALL.len(),
                app.scene.title()
            ),
            th.style(Role::Focus).add_modifier(Modifier::BOLD),
        ));
    }
    if let Some(p) = pages {
        spans.push(Span::styled(
            p.to_string(),
            th.style(Role::Focus).add_modifier(Modifier::REVERSED),
        ));
    }
    let used: usize = spans.iter().map(|s| s.content.chars().count()).sum();
    buf.set_line(area.x, area.y, &Line::from(spans), area.width);
    let w = right.chars().count() as u16;
    if usize::from(area.width) >= used + usize::from(w) {
        buf.set_string(area.right() - w, area.y, right, th.style(Role::Muted));
    }
}

/// The status line: the current message, or what the keys do (how to quit and to get help first,
/// so that a narrow window still shows them).
pub fn render(app: &App, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let th = ctx.theme;
    let line = match (&app.entry, &app.message) {
        (Some(e), _) => Line::from(vec![
            Span::styled(
                " typing ",
                th.style(Role::Focus).add_modifier(Modifier::REVERSED),
            ),
            Span::styled(
                format!(
                    " {}: Enter accepts, Esc cancels",
                    super::help::range_text(e.control, ctx)
                ),
                th.style(Role::Text),
            ),
        ]),
        (None, Some((text, tone))) => {
            let style = match tone {
                Tone::Warning => th.style(Role::Warning).add_modifier(Modifier::BOLD),
                Tone::Info => th.style(Role::Ok),
            };
            Line::from(Span::styled(format!(" {text}"), style))
        }
        (None, None) => Line::from(Span::styled(
            if ctx.unicode() {
                " q quit  ? help  ↑↓ select  ←→ step  ⇧/[ ] coarse  e type  l lock  p preset  t theme  i 1/τ*  c charts"
            } else {
                " q quit  ? help  up/down select  left/right step  shift/[ ] coarse  e type  l lock  p preset  t theme"
            },
            th.style(Role::Muted),
        )),
    };
    buf.set_line(area.x, area.y, &line, area.width);
}
