//! The readouts at the current parameters: phase, φ_s, τ*, ω_D, D*, δ = (ξ*−1)/√h, m0/m, ε0/ε.

use super::{Ctx, num};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Widget};

/// Height of the panel: borders and eight readouts.
pub const HEIGHT: u16 = 10;

/// The readouts as (name, value) pairs, values formatted for the screen.
pub fn values(ctx: &Ctx, mass_ratio: Option<f64>) -> [(String, String); 8] {
    let g = &ctx.glyphs;
    let p = ctx.now;
    let st = &p.st;
    let (xi, h) = (st.xi, st.h);
    // δ = (ξ*−1)/√h; at h = 0 it is ±∞ (or undefined exactly at ξ* = 1).
    let delta = if h > 0.0 {
        num((xi - 1.0) / h.sqrt(), g)
    } else if xi == 1.0 {
        "-".into()
    } else {
        num(
            if xi > 1.0 {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            },
            g,
        )
    };
    let none = || "-".to_string();
    [
        ("phase".into(), st.phase().name().into()),
        (g.phi_s.into(), num(st.phi, g)),
        (g.tau.into(), num(st.tau(), g)),
        (g.omega.into(), num(p.omega, g)),
        (
            "D*".into(),
            p.diffusion.map_or_else(|| g.infinity.into(), |d| num(d, g)),
        ),
        (g.delta.into(), delta),
        ("m0/m".into(), mass_ratio.map_or_else(none, |m| num(m, g))),
        (
            g.eps_ratio.into(),
            mass_ratio.map_or_else(none, |m| num(st.energy_ratio(m), g)),
        ),
    ]
}

/// Draws the panel.
pub fn render(area: Rect, buf: &mut Buffer, ctx: &Ctx, mass_ratio: Option<f64>) {
    let th = ctx.theme;
    Block::default()
        .borders(Borders::ALL)
        .border_style(th.style("border"))
        .title(Span::styled(
            " Readouts ",
            th.style("title").add_modifier(Modifier::BOLD),
        ))
        .render(area, buf);
    let inner_w = area.width.saturating_sub(2);
    for (i, (name, value)) in values(ctx, mass_ratio).into_iter().enumerate() {
        let y = area.y + 1 + i as u16;
        if y >= area.bottom().saturating_sub(1) {
            break;
        }
        let pad =
            (inner_w as usize).saturating_sub(name.chars().count() + value.chars().count() + 2);
        let line = Line::from(vec![
            Span::styled(format!(" {name}"), th.style("muted")),
            Span::raw(" ".repeat(pad)),
            Span::styled(
                format!("{value} "),
                th.style("text").add_modifier(Modifier::BOLD),
            ),
        ]);
        buf.set_line(area.x + 1, y, &line, inner_w);
    }
}
