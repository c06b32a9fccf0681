//! The gallery (`g`) of the paper's twelve figures and the tour (`T`).
//!
//! The gallery lists the figures with the selected one's caption; ↑↓ (or ←→) choose, Enter
//! opens the figure as the figure scene (whose sliders move its parameters), `t` starts the
//! tour there, Esc (or `g`) closes, `q` quits as everywhere. The tour shows one figure at a time over the whole window, large
//! and uncluttered for a projector, with a short explanation, and moves to the next figure by
//! itself every [`DEFAULT_INTERVAL`] (the demo's interval in `hcs demo`); Space pauses and
//! resumes that, → or Enter next, ← previous (either waits a whole interval again), Esc leaves
//! the tour on that figure's scene, `q` quits.

use super::app::App;
use super::demo::{DEFAULT_INTERVAL, Timer};
use super::render::Ctx;
use super::scenes::Scene;
use crate::chart::grid::MIN_CHART;
use crate::chart::text::{label, shorten};
use crate::figures;
use crate::figures::draw::wrapped;
use crate::term::cells;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};
use std::time::Instant;

/// Browsing the list, or touring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Browse,
    Tour,
}

/// The open gallery: its mode, the selected figure (1 … 12), and in the tour the timed advance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Gallery {
    pub mode: Mode,
    pub selected: u8,
    pub timer: Option<Timer>,
}

/// What a key does in the gallery.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Move {
    /// Select the figure ±1 (wrapping).
    Step(i8),
    /// Open the selected figure as the figure scene and close the gallery.
    Open,
    /// Start the tour at the selected figure.
    Tour,
    /// Close (the tour stays on its figure's scene).
    Close,
    /// Pause or resume the tour's timed advance.
    Pause,
    /// The tour's next page of charts, when the window holds fewer than the figure's panels.
    Charts,
}

/// Opens the gallery (`g`) at the current figure, or the tour (`T`) there.
pub(crate) fn open(app: &mut App, mode: Mode) {
    open_at(app, mode, app.figure);
}

/// Opens the gallery, or the tour with its timed advance running, at Fig. `figure`.
pub fn open_at(app: &mut App, mode: Mode, figure: u8) {
    app.help = false;
    app.gallery = Some(Gallery {
        mode,
        selected: figure,
        timer: (mode == Mode::Tour).then(|| Timer::running(DEFAULT_INTERVAL, Instant::now())),
    });
    if mode == Mode::Tour {
        app.open_scene(Scene::Figure, Some(figure));
    }
}

/// Applies a gallery move.
pub fn update(app: &mut App, m: Move) {
    let Some(mut g) = app.gallery else {
        return;
    };
    match m {
        Move::Step(d) => {
            let n = i16::from(figures::COUNT);
            g.selected = ((i16::from(g.selected) - 1 + i16::from(d)).rem_euclid(n) + 1) as u8;
            if let Some(t) = g.timer.as_mut() {
                t.restart(Instant::now());
            }
            app.gallery = Some(g);
            if g.mode == Mode::Tour {
                app.open_scene(Scene::Figure, Some(g.selected));
                *app.chart_page_mut() = 0;
            }
        }
        Move::Open => {
            app.gallery = None;
            app.open_scene(Scene::Figure, Some(g.selected));
        }
        Move::Tour => open_at(app, Mode::Tour, g.selected),
        Move::Close => app.gallery = None,
        Move::Pause => super::demo::toggle(app, Instant::now()),
        Move::Charts => app.next_charts(),
    }
}

/// Draws the gallery or the tour over the dashboard.
pub fn render(app: &App, g: Gallery, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    match g.mode {
        Mode::Browse => browse(g, area, buf, ctx),
        Mode::Tour => tour(app, g, area, buf, ctx),
    }
}

fn browse(g: Gallery, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let th = ctx.theme;
    let u = ctx.unicode();
    let w = area.width.saturating_sub(4).min(90);
    // The caption, wrapped inside a cell of padding each side as the list's rows have; the box
    // grows (up to the whole window's height) when the caption needs more rows than it leaves.
    let room = usize::from(w.saturating_sub(4));
    let caption_text = label(figures::text(g.selected).caption, u);
    let fixed = u16::from(figures::COUNT) + 3;
    let need = wrapped(&caption_text, room, usize::MAX, u).len() as u16;
    let h = area
        .height
        .saturating_sub(2)
        .min(24)
        .max(fixed + need)
        .min(area.height);
    let rect = super::render::centered(area, w, h);
    Clear.render(rect, buf);
    let block = Block::default()
        .borders(Borders::ALL)
        .border_style(th.style(Role::Focus))
        .style(th.style(Role::Text))
        .title(Span::styled(
            " Gallery: the paper's figures ",
            th.style(Role::Title).add_modifier(Modifier::BOLD),
        ))
        .title_bottom(Line::from(Span::styled(
            key_hints(usize::from(w.saturating_sub(2)), u),
            th.style(Role::Muted),
        )));
    let inner = block.inner(rect);
    block.render(rect, buf);
    let [list, caption] = Layout::vertical([
        Constraint::Length(u16::from(figures::COUNT)),
        Constraint::Fill(1),
    ])
    .areas(inner);
    let lines: Vec<Line> = (1..=figures::COUNT)
        .map(|n| {
            let text = format!(" Fig. {n:>2}  {}", label(figures::text(n).title, u));
            let text = shorten(&text, usize::from(list.width), u);
            if n == g.selected {
                Line::from(Span::styled(
                    text,
                    th.style(Role::Focus).add_modifier(Modifier::REVERSED),
                ))
            } else {
                Line::from(Span::styled(text, th.style(Role::Text)))
            }
        })
        .collect();
    Paragraph::new(lines).render(list, buf);
    let block = Block::default()
        .borders(Borders::TOP)
        .border_style(th.style(Role::Border));
    let text = block.inner(caption);
    block.render(caption, buf);
    let text = Rect {
        x: text.x + 1,
        width: text.width.saturating_sub(2),
        ..text
    };
    let lines = wrapped(&caption_text, room, usize::from(text.height), u);
    Paragraph::new(lines.into_iter().map(Line::from).collect::<Vec<_>>())
        .style(th.style(Role::Muted))
        .render(text, buf);
}

fn tour(app: &App, g: Gallery, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let th = ctx.theme;
    let u = ctx.unicode();
    Clear.render(area, buf);
    buf.set_style(area, th.style(Role::Text));
    let margin = (area.width / 20).max(1);
    let inner = Rect {
        x: area.x + margin,
        width: area.width.saturating_sub(2 * margin),
        ..area
    };
    let width = usize::from(inner.width);
    // The explanation gets the rows its wrapped text needs, taken from the charts down to
    // MIN_CHART's height, then the blank row under the title; what still does not fit ends in
    // an ellipsis.
    let text = label(figures::text(g.selected).explanation, u);
    let need = wrapped(&text, width, usize::MAX, u).len() as u16;
    // Title, the explanation's rule and the key line, around the charts and the explanation.
    let room = inner.height.saturating_sub(3 + MIN_CHART.1);
    let rows = need.min(room);
    let gap = u16::from(room > rows);
    let [head, body, foot, keys] = Layout::vertical([
        Constraint::Length(1 + gap),
        Constraint::Fill(1),
        Constraint::Length(rows + 1),
        Constraint::Length(1),
    ])
    .areas(inner);
    let title = format!(
        "Fig. {} of {}:  {}",
        g.selected,
        figures::COUNT,
        label(figures::text(g.selected).title, u)
    );
    Paragraph::new(Line::from(Span::styled(
        shorten(&title, width, u),
        th.style(Role::Title).add_modifier(Modifier::BOLD),
    )))
    .centered()
    .render(head, buf);
    let view = app.scene_view();
    view.render(body, buf, ctx, app.chart_page());
    let pages = super::scenes::page_hint(body, view.charts(), app.chart_page());
    let block = Block::default()
        .borders(Borders::TOP)
        .border_style(th.style(Role::Border));
    let lines = wrapped(&text, width, usize::from(rows), u);
    Paragraph::new(lines.into_iter().map(Line::from).collect::<Vec<_>>())
        .style(th.style(Role::Text).add_modifier(Modifier::BOLD))
        .block(block)
        .render(foot, buf);
    let keys = Rect {
        x: area.x,
        width: area.width,
        ..keys
    };
    Paragraph::new(Line::from(Span::styled(
        label(&key_line(app, g, pages, usize::from(keys.width), u), u),
        th.style(Role::Muted),
    )))
    .centered()
    .render(keys, buf);
}

/// The gallery's key line on its bottom border, in at most `width` cells: shortened as the
/// dashboard's ([`super::render::status::mode_hints`]; Esc close and q quit whole), and a key
/// left without its word kept apart from the border's line by a space where it fits.
fn key_hints(width: usize, u: bool) -> String {
    let mut line = super::render::status::mode_hints(super::keymap::Modes::BROWSE, true, width, u);
    if !line.ends_with(' ') && cells(&line) < width {
        line.push(' ');
    }
    line
}

/// The tour's key line in at most `width` cells: the state of the timed advance, then the keys,
/// shortened as the dashboard's hint line is ([`super::render::status::fit_hints`]): Esc, the
/// way out, always whole, then Space, `c` when the figure pages (its page), → and ←, and `q`.
fn key_line(app: &App, g: Gallery, pages: Option<String>, width: usize, u: bool) -> String {
    let ended = app.demo.is_some_and(|d| d.stage == super::demo::Stage::End);
    let (state, space) = match g.timer {
        Some(t) if !t.paused() => {
            let s = t.every.as_secs_f64();
            let every = if s.fract() == 0.0 {
                format!("{s:.0}")
            } else {
                format!("{s:.1}")
            };
            (format!("a figure every {every} s "), "pause")
        }
        Some(_) if ended => ("the end ".into(), "again"),
        Some(_) => ("paused ".into(), "resume"),
        None => (String::new(), "pause"),
    };
    // The page hint " c: charts 1/2 " as the hint `c` "charts 1/2".
    let charts = pages.map(|p| p.trim().trim_start_matches("c:").trim().to_string());
    let (next, previous) = if u { ("→", "←") } else { ("Right", "Left") };
    let mut hints = vec![("Esc", "leave the tour"), ("Space", space)];
    if let Some(c) = charts.as_deref() {
        hints.push(("c", c));
    }
    hints.extend([(next, "next"), (previous, "previous"), ("q", "quit")]);
    let room = width.saturating_sub(cells(&state));
    let line = super::render::status::fit_hints(&hints, 1, room);
    format!("{state}{}", line.trim_end())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dashboard::{MarkerKind, keymap};

    /// The words of `text` as one line.
    fn words(text: &str) -> String {
        text.split_whitespace().collect::<Vec<_>>().join(" ")
    }

    /// The rows of `frame` between the last rule and the line `below` from the bottom (0: the
    /// last), as one line of words: the explanation as drawn.
    fn after_rule(frame: &str, rule: &str, below: usize) -> String {
        let lines: Vec<&str> = frame.lines().collect();
        let end = lines.len() - below;
        let start = lines[..end].iter().rposition(|l| l.contains(rule)).unwrap() + 1;
        words(
            &lines[start..end]
                .iter()
                .map(|l| l.trim())
                .collect::<Vec<_>>()
                .join(" "),
        )
    }

    /// From 60×20 up, in Unicode and in ASCII, the tour shows each figure's explanation whole,
    /// or (only below 80×24) its start ending in an ellipsis, never silently cut; its key line
    /// always says how to leave, and fits the width. The gallery's caption is whole, or ends in
    /// an ellipsis, and is indented as the list's rows are; its key line starts with the ways
    /// out (Esc close, q quit) and cuts no word.
    #[test]
    fn the_tour_and_the_gallery_cut_no_text_silently() {
        let c = hcs_model::params::Collision::default();
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let u = marker != MarkerKind::Ascii;
            let (rule, ellipsis) = if u {
                ("────", "…")
            } else {
                ("----", "...")
            };
            let themes = vec![crate::theme::Theme::builtin_default()];
            let knobs = crate::dashboard::update::preset_knobs(0, &c, 1.0);
            let mut app = App::new(knobs, c, themes, 0, marker);
            for n in 1..=figures::COUNT {
                for (w, h) in [(60, 20), (70, 22), (80, 24), (160, 48)] {
                    open_at(&mut app, Mode::Tour, n);
                    let frame = crate::snapshot::plain(&super::super::render::frame(&app, w, h));
                    let keys = frame.lines().last().unwrap();
                    assert!(keys.contains("Esc leave the tour"), "{w}x{h}:\n{frame}");
                    assert!(cells(keys.trim_end()) <= usize::from(w));
                    let whole = words(&label(figures::text(n).explanation, u));
                    let shown = after_rule(&frame, rule, 1);
                    let fits = shown == whole
                        || (w < 80
                            && shown.ends_with(ellipsis)
                            && whole.starts_with(shown.trim_end_matches(ellipsis).trim_end()));
                    assert!(fits, "Fig. {n} at {w}x{h}:\n{shown}\n{whole}\n{frame}");
                    open_at(&mut app, Mode::Browse, n);
                    let buf = super::super::render::frame(&app, w, h);
                    let frame = crate::snapshot::plain(&buf);
                    let cell = |x: u16, y: u16| buf[(x, y)].symbol().to_string();
                    // The box's left border, its top corner, the rule under the list, the bottom.
                    let bx = (w - (w - 4).min(90)) / 2;
                    let bw = (w - 4).min(90);
                    let corner = |y: u16, top: bool| {
                        let c = cell(bx, y);
                        c == "+" || c == if top { "┌" } else { "└" }
                    };
                    let titled = |y: u16| (0..w).map(|x| cell(x, y)).collect::<String>();
                    let top = (0..h)
                        .find(|&y| corner(y, true) && titled(y).contains("Gallery"))
                        .unwrap();
                    let rule = top + 1 + u16::from(figures::COUNT);
                    let bottom = (rule..h).find(|&y| corner(y, false)).unwrap();
                    let row = |y: u16| {
                        (bx + 1..bx + bw - 1)
                            .map(|x| cell(x, y))
                            .collect::<String>()
                    };
                    let shown = words(&(rule + 1..bottom).map(row).collect::<Vec<_>>().join(" "));
                    let whole = words(&label(figures::text(n).caption, u));
                    let fits = shown == whole
                        || (shown.ends_with(ellipsis)
                            && whole.starts_with(shown.trim_end_matches(ellipsis).trim_end()));
                    assert!(fits, "Fig. {n} at {w}x{h}:\n{shown}\n{whole}\n{frame}");
                    let first = row(rule + 1);
                    assert!(
                        first.starts_with(' ') && !first.starts_with("  "),
                        "the caption is indented as the list is:\n{frame}"
                    );
                    assert!(row(rule - 1).starts_with(" Fig. "), "{frame}");
                    // The key line on the bottom border: the ways out whole, then only whole
                    // keys and words of the gallery's hints.
                    let keys = row(bottom);
                    let keys = keys.trim_end_matches(['─', '-']);
                    assert!(keys.starts_with(" Esc close  q quit "), "{frame}");
                    assert!(
                        keys.ends_with(' ') || cells(keys) == usize::from(bw - 2),
                        "a space before the border's line:\n{frame}"
                    );
                    let hints = keymap::hints(keymap::Modes::BROWSE, true);
                    let known: Vec<&str> = hints
                        .iter()
                        .flat_map(|h| [h.keys(u), h.word])
                        .flat_map(str::split_whitespace)
                        .collect();
                    for token in keys.split_whitespace() {
                        assert!(known.contains(&token), "{token:?} in {keys:?}:\n{frame}");
                    }
                    let all: String = hints
                        .iter()
                        .map(|h| format!(" {} {} ", h.keys(u), h.word))
                        .collect();
                    if cells(&all) <= usize::from(bw - 2) {
                        assert_eq!(keys, all, "every hint whole where they fit:\n{frame}");
                    }
                }
            }
        }
    }
}
