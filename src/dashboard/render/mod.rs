//! Rendering: a pure function of the state and its cached data into a frame.
//!
//! [`draw`] is the one entry point, used by the terminal loop, `hcs snapshot` and the tests
//! alike, so a snapshot is exactly the frame the dashboard draws. [`layout`] is the geometry,
//! shared with the mouse hit tests. One file per panel: [`controls`], [`readouts`], [`help`],
//! [`status`]; charts draw through [`crate::chart::text`]. In ASCII mode
//! [`crate::chart::ascii::transliterate`] maps every
//! drawn cell to 7-bit characters after the widgets have drawn.

pub mod controls;
pub(crate) mod help;
pub(crate) mod present;
pub(crate) mod readouts;
pub mod status;

pub mod decay;
pub mod msd;
pub mod order;
pub(crate) mod tau;

use super::MarkerKind;
use super::app::{App, Knobs};
use super::memo::Current;
use super::scenes;
use crate::chart::text::Look;
use crate::theme::Role;
use crate::theme::Theme;
use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget};

/// Smallest usable window.
pub(crate) const MIN_SIZE: (u16, u16) = (60, 20);

/// Names of the quantities on screen, in Unicode or in ASCII.
#[derive(Debug, Clone, Copy)]
pub struct Glyphs {
    pub(crate) xi: &'static str,
    pub(crate) alpha: &'static str,
    pub(crate) phi_s: &'static str,
    pub(crate) phi0: &'static str,
    pub(crate) tau: &'static str,
    pub(crate) inv_tau: &'static str,
    pub(crate) omega: &'static str,
    pub(crate) delta: &'static str,
    pub(crate) eps_ratio: &'static str,
    pub(crate) dphi: &'static str,
    pub(crate) infinity: &'static str,
    pub(crate) times: &'static str,
}

const UNICODE: Glyphs = Glyphs {
    xi: "ξ*",
    alpha: "α",
    phi_s: "φ̄_s",
    phi0: "φ0",
    tau: "τ*",
    inv_tau: "1/τ*",
    omega: "ω_D",
    delta: "δ",
    eps_ratio: "ε0/ε",
    dphi: "ΔΦ",
    infinity: "∞",
    times: "×",
};

const ASCII: Glyphs = Glyphs {
    xi: "xi*",
    alpha: "alpha",
    phi_s: "phibar_s",
    phi0: "phi0",
    tau: "tau*",
    inv_tau: "1/tau*",
    omega: "w_D",
    delta: "delta",
    eps_ratio: "e0/e",
    dphi: "dPhi",
    infinity: "inf",
    times: "x",
};

/// What every panel reads while drawing.
pub struct Ctx<'a> {
    pub(crate) theme: &'a Theme,
    pub(crate) glyphs: Glyphs,
    pub(crate) marker: MarkerKind,
    pub(crate) knobs: &'a Knobs,
    pub(crate) now: &'a Current,
    pub(crate) inverse_tau: bool,
    /// The current scene's own run, when it runs one instead of following the knobs.
    pub(crate) fixed: Option<scenes::Fixed>,
}

impl<'a> Ctx<'a> {
    /// The context of the dashboard's current state, drawn with `theme`.
    pub fn of(app: &'a App, theme: &'a Theme) -> Self {
        Ctx {
            theme,
            glyphs: glyphs(app.marker),
            marker: app.marker,
            knobs: &app.knobs,
            now: app.shared.now(),
            inverse_tau: app.inverse_tau,
            fixed: app.scene_view().fixed(),
        }
    }

    /// False in ASCII mode.
    pub(crate) fn unicode(&self) -> bool {
        self.marker != MarkerKind::Ascii
    }

    /// `text` as drawn: in ASCII mode with its symbols spelled out ([`crate::term::to_ascii`]).
    pub(crate) fn text(&self, text: &str) -> String {
        crate::chart::text::label(text, self.unicode())
    }

    /// What the chart renderer needs of this context.
    pub(crate) fn look(&self) -> Look<'a> {
        Look {
            theme: self.theme,
            marker: self.marker,
        }
    }
}

/// The glyphs for a marker kind.
pub fn glyphs(marker: MarkerKind) -> Glyphs {
    if marker == MarkerKind::Ascii {
        ASCII
    } else {
        UNICODE
    }
}

/// Where everything goes in a window of `area`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Areas {
    pub(crate) title: Rect,
    pub controls: Rect,
    pub(crate) readouts: Rect,
    /// Key hints below the readouts when there is room (else empty).
    pub(crate) keys: Rect,
    pub(crate) scene: Rect,
    pub(crate) status: Rect,
}

/// The width of the side panel (controls, readouts, keys) in a window narrower than
/// [`WIDE_WINDOW`] columns, and in a window of that width or more (where the key panel fits).
pub(crate) const PANEL_WIDTH: [u16; 2] = [28, 36];

/// The window width from which the side panel is the wider of [`PANEL_WIDTH`].
const WIDE_WINDOW: u16 = 100;

/// The geometry of the dashboard, or `None` below [`MIN_SIZE`].
pub fn layout(area: Rect) -> Option<Areas> {
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        return None;
    }
    let [title, body, status] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let panel_w = PANEL_WIDTH[usize::from(area.width >= WIDE_WINDOW)];
    let [panel, scene] =
        Layout::horizontal([Constraint::Length(panel_w), Constraint::Fill(1)]).areas(body);
    let [controls, readouts, keys] = Layout::vertical([
        Constraint::Length(controls::HEIGHT),
        Constraint::Length(readouts::HEIGHT),
        Constraint::Fill(1),
    ])
    .areas(panel);
    Some(Areas {
        title,
        controls,
        readouts,
        keys,
        scene,
        status,
    })
}

/// Draws the whole dashboard for `app` into `frame`.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    render(app, area, frame.buffer_mut());
}

/// A bordered panel titled `title` (padded with a space each side), in the theme's border and
/// title styles.
pub(crate) fn titled(title: &str, theme: &Theme) -> ratatui::widgets::Block<'static> {
    ratatui::widgets::Block::default()
        .borders(ratatui::widgets::Borders::ALL)
        .border_style(theme.style(Role::Border))
        .title(ratatui::text::Span::styled(
            format!(" {title} "),
            theme
                .style(Role::Title)
                .add_modifier(ratatui::style::Modifier::BOLD),
        ))
}

/// A `w` × `h` rectangle centred in `area` (overlays: help, gallery); `w`, `h` ≤ the area's.
pub(crate) fn centered(area: Rect, w: u16, h: u16) -> Rect {
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// Draws the whole dashboard into `buf` over `area` (what [`draw`] does, without a terminal).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let theme = app.theme();
    let ctx = Ctx::of(app, &theme);
    buf.set_style(area, theme.style(Role::Text));
    match layout(area) {
        None => too_small(area, buf, &ctx),
        Some(_) if app.present => {
            present::render(app, area, buf, &ctx);
            overlays(app, area, buf, &ctx);
        }
        Some(a) => {
            let pages = scenes::page_hint(a.scene, app.scene_view().charts(), app.chart_page());
            status::title(app, a.title, buf, &ctx, pages.as_deref());
            controls::render(app, a.controls, buf, &ctx);
            readouts::render(a.readouts, buf, &ctx, &app.collision);
            help::hints(a.keys, buf, &ctx);
            app.scene_view()
                .render(a.scene, buf, &ctx, app.chart_page());
            status::render(app, a.status, buf, &ctx);
            overlays(app, area, buf, &ctx);
        }
    }
    if app.marker == MarkerKind::Ascii {
        crate::chart::ascii::transliterate(buf, area);
    }
}

/// The gallery or tour and the help, over whatever is drawn.
fn overlays(app: &App, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    if let Some(g) = app.gallery {
        super::gallery::render(app, g, area, buf, ctx);
    }
    if app.help {
        help::overlay(area, buf, ctx);
    }
}

/// The frame `app` draws at `width × height` (`hcs snapshot`, `s`, the tests): what
/// [`render`] draws into a fresh buffer.
pub fn frame(app: &App, width: u16, height: u16) -> Buffer {
    let area = Rect::new(0, 0, width, height);
    let mut buf = Buffer::empty(area);
    render(app, area, &mut buf);
    buf
}

/// The message shown instead of the dashboard below the minimum size.
fn too_small(area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let g = ctx.glyphs;
    let lines = vec![
        Line::from(format!(
            "terminal too small (need {}{}{})",
            MIN_SIZE.0, g.times, MIN_SIZE.1
        ))
        .style(ctx.theme.style(Role::Warning)),
        Line::from(format!(
            "now {}{}{}; q quits",
            area.width, g.times, area.height
        ))
        .style(ctx.theme.style(Role::Muted)),
    ];
    let y = area.y + area.height.saturating_sub(2) / 2;
    let rect = Rect {
        y,
        height: area.height.min(2),
        ..area
    };
    Paragraph::new(lines).centered().render(rect, buf);
}
