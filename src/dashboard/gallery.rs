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
use crate::chart::text::label;
use crate::figures;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget, Wrap};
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
    let h = area.height.saturating_sub(2).min(24);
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
            super::keymap::hints(super::keymap::Modes::BROWSE, true)
                .iter()
                .map(|h| super::keymap::pair(h, u))
                .collect::<String>(),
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
    Paragraph::new(label(figures::text(g.selected).caption, u))
        .style(th.style(Role::Muted))
        .wrap(Wrap { trim: true })
        .block(
            Block::default()
                .borders(Borders::TOP)
                .border_style(th.style(Role::Border)),
        )
        .render(caption, buf);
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
    let [head, body, foot, keys] = Layout::vertical([
        Constraint::Length(2),
        Constraint::Fill(1),
        Constraint::Length(5),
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
        title,
        th.style(Role::Title).add_modifier(Modifier::BOLD),
    )))
    .centered()
    .render(head, buf);
    let view = app.scene_view();
    view.render(body, buf, ctx, app.chart_page());
    let pages = super::scenes::page_hint(body, view.charts(), app.chart_page());
    let text = figures::text(g.selected).explanation;
    Paragraph::new(label(text, u))
        .style(th.style(Role::Text).add_modifier(Modifier::BOLD))
        .wrap(Wrap { trim: true })
        .block(
            Block::default()
                .borders(Borders::TOP)
                .border_style(th.style(Role::Border)),
        )
        .render(foot, buf);
    let advance = match g.timer {
        Some(t) if !t.paused() => {
            let s = t.every.as_secs_f64();
            let every = if s.fract() == 0.0 {
                format!("{s:.0}")
            } else {
                format!("{s:.1}")
            };
            format!("a figure every {every} s   Space pause")
        }
        Some(_) if app.demo.is_some_and(|d| d.stage == super::demo::Stage::End) => {
            "the end   Space again   q quit".into()
        }
        Some(_) => "paused   Space resume".into(),
        None => String::new(),
    };
    let pages = pages.map_or_else(String::new, |p| format!("  {}", p.trim()));
    let keys_text = if u {
        format!("{advance}   → next   ← previous{pages}   Esc leave the tour")
    } else {
        format!("{advance}   Right next   Left previous{pages}   Esc leave the tour")
    };
    Paragraph::new(Line::from(Span::styled(
        label(&keys_text, u),
        th.style(Role::Muted),
    )))
    .centered()
    .render(keys, buf);
}
