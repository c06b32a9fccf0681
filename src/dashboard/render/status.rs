//! The title bar (program, scene list, theme) and the status line (message or key hints).

use super::Ctx;
use crate::dashboard::app::{App, Tone};
use crate::dashboard::keymap::{self, Hint, Modes};
use crate::dashboard::scenes::Scene;
use crate::term::cells;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};

/// The title bar: `hcs`, the scenes with their number keys (the current one highlighted),
/// the chart page when the window holds only some charts, and the theme.
pub(crate) fn title(app: &App, area: Rect, buf: &mut Buffer, ctx: &Ctx, pages: Option<&str>) {
    let th = ctx.theme;
    let mut spans = vec![Span::styled(
        " hcs ",
        th.style(Role::Title)
            .add_modifier(Modifier::BOLD | Modifier::REVERSED),
    )];
    const SUBTITLE: &str = " heavy impurity in a cooling granular fluid ";
    // While the scene's Monte Carlo fills in, how far it is.
    let running = app
        .scene_view()
        .progress()
        .map_or_else(String::new, |(got, all)| format!(" MC {got}/{all} "));
    let right = format!(
        "{running} theme {}  ? help ",
        app.themes[app.theme_index].name
    );
    let list: usize = Scene::ALL
        .iter()
        .enumerate()
        .map(|(i, s)| cells(&format!(" {} {} ", i + 1, s.title())))
        .sum();
    // What the scene list may use: the width less " hcs ", the page hint and the right text.
    let room = usize::from(area.width).saturating_sub(5 + pages.map_or(0, cells) + cells(&right));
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
    let used: usize = spans.iter().map(|s| cells(&s.content)).sum();
    buf.set_line(area.x, area.y, &Line::from(spans), area.width);
    let w = cells(&right) as u16;
    if usize::from(area.width) >= used + usize::from(w) {
        buf.set_string(area.right() - w, area.y, right, th.style(Role::Muted));
    }
}

/// The status line: the current message (cut to the width with an ellipsis,
/// [`crate::chart::text::shorten`]), or what the keys do (how to quit and to get help first,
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
                    e.control.range_text(&ctx.glyphs)
                ),
                th.style(Role::Text),
            ),
        ]),
        (None, _) if app.demo.is_some() => demo_line(app, ctx),
        (None, Some((text, tone))) => {
            let style = match tone {
                Tone::Warning => th.style(Role::Warning).add_modifier(Modifier::BOLD),
                Tone::Info => th.style(Role::Ok),
            };
            // Cut to the width after a whole word, ending in "…", rather than clipped.
            let fitted = crate::chart::text::shorten(
                &format!(" {}", ctx.text(text)),
                usize::from(area.width),
                ctx.unicode(),
            );
            Line::from(Span::styled(fitted, style))
        }
        (None, None) => Line::from(Span::styled(
            hint_line(usize::from(area.width), ctx),
            th.style(Role::Muted),
        )),
    };
    buf.set_line(area.x, area.y, &line, area.width);
}

/// The demo's line: what the sweep shows, and how to pause, step and quit.
fn demo_line(app: &App, ctx: &Ctx) -> Line<'static> {
    let th = ctx.theme;
    let running = crate::dashboard::demo::running(app);
    let caption = crate::dashboard::demo::caption(app.knobs.xi, app.knobs.h, ctx.unicode());
    let keys = if ctx.unicode() {
        "  Space pause  ←→ step  q quit"
    } else {
        "  Space pause  left/right step  q quit"
    };
    Line::from(vec![
        Span::styled(
            if running { " demo " } else { " paused " },
            th.style(Role::Focus).add_modifier(Modifier::REVERSED),
        ),
        Span::styled(
            format!(" {caption}"),
            th.style(Role::Text).add_modifier(Modifier::BOLD),
        ),
        Span::styled(
            if running {
                keys
            } else {
                "  Space resume  q quit"
            },
            th.style(Role::Muted),
        ),
    ])
}

/// The key hints in at most `width` cells: `q quit  ? help` first, then each key with what it
/// does while the keys after it still fit alone, then the keys alone, as many as fit
/// ([`mode_hints`]); on a scene with a run of its own, without the keys that move the knobs.
pub fn hint_line(width: usize, ctx: &Ctx) -> String {
    mode_hints(Modes::DASHBOARD, ctx.fixed.is_none(), width, ctx.unicode())
}

/// The hints of `mode` ([`keymap::hints`], with the keys that move the knobs when `knobs`) in
/// at most `width` cells ([`fit_hints`]): the first two, the ways out (the dashboard's quit and
/// help, the gallery's Esc and quit), whole, the others as they fit.
pub(crate) fn mode_hints(mode: Modes, knobs: bool, width: usize, unicode: bool) -> String {
    let hints: Vec<(&str, &str)> = keymap::hints(mode, knobs)
        .iter()
        .map(|h: &Hint| (h.keys(unicode), h.word))
        .collect();
    fit_hints(&hints, 2, width)
}

/// Hints as (keys, what they do) in at most `width` cells, each as ` keys what ` (the dashboard's
/// hint line, the gallery's and the tour's): the first `keep` whole (even when they alone are
/// wider), then each of the others with what it does while the keys of those after it still fit
/// alone, then the keys alone, as many as fit. So the hints last in the list lose their words
/// first, and then go.
pub(crate) fn fit_hints(hints: &[(&str, &str)], keep: usize, width: usize) -> String {
    let pair = |(k, w): &(&str, &str)| format!(" {k} {w} ");
    let alone = |(k, _): &(&str, &str)| format!(" {k}");
    let keep = keep.min(hints.len());
    let mut line: String = hints[..keep].iter().map(pair).collect();
    for (i, h) in hints.iter().enumerate().skip(keep) {
        let rest: usize = hints[i + 1..].iter().map(|h| cells(&alone(h))).sum();
        let (p, a) = (pair(h), alone(h));
        if cells(&line) + cells(&p) + rest <= width {
            line.push_str(&p);
        } else if cells(&line) + cells(&a) <= width {
            line.push_str(&a);
        } else {
            break;
        }
    }
    line
}

#[cfg(test)]
mod tests {
    use super::{cells, fit_hints};

    /// The kept hints stay whole; the last ones lose their words first, then go; nothing is
    /// cut inside a word.
    #[test]
    fn hints_shorten_from_the_end_and_keep_the_first() {
        let hints = [("Esc", "leave"), ("Space", "pause"), ("→", "next")];
        let whole = " Esc leave  Space pause  → next ";
        assert_eq!(fit_hints(&hints, 1, 80), whole);
        assert_eq!(fit_hints(&hints, 1, cells(whole)), whole);
        assert_eq!(fit_hints(&hints, 1, 30), " Esc leave  Space pause  →");
        assert_eq!(fit_hints(&hints, 1, 20), " Esc leave  Space →");
        assert_eq!(fit_hints(&hints, 1, 17), " Esc leave  Space");
        assert_eq!(fit_hints(&hints, 1, 16), " Esc leave ");
        assert_eq!(
            fit_hints(&hints, 1, 4),
            " Esc leave ",
            "the kept one stays whole"
        );
    }
}
