//! The readouts: at the knobs, the phase (and the critical domain), φ_s, τ*, ω_D, D*,
//! δ = (ξ*−1)/√h, m0/m, ε0/ε; for a scene with a run of its own
//! ([`crate::dashboard::scenes::SceneView::fixed`]), the readouts it asks for at the run's
//! (ξ*, h) and what the run has measured.

use super::Ctx;
use crate::dashboard::memo::Current;
use crate::real;
use crate::term::cells;
use crate::theme::Role;
use hcs_model::maxent;
use hcs_model::params::Collision;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

/// Height of the panel: borders and eight readouts.
pub(crate) const HEIGHT: u16 = 10;

/// A readout of the theory at a point (ξ*, h).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Readout {
    /// h (2.3).
    H,
    /// ξ* (2.6).
    Xi,
    Phase,
    PhiS,
    Tau,
    Omega,
    Diffusion,
    Delta,
    MassRatio,
    EnergyRatio,
}

/// The readouts at the knobs.
const AT_KNOBS: [Readout; 8] = [
    Readout::Phase,
    Readout::PhiS,
    Readout::Tau,
    Readout::Omega,
    Readout::Diffusion,
    Readout::Delta,
    Readout::MassRatio,
    Readout::EnergyRatio,
];

/// Readout `r` at `p` as (name, value), formatted for a panel `width` columns wide inside its
/// borders.
fn value(
    r: Readout,
    ctx: &Ctx,
    p: &Current,
    collision: &Collision,
    width: usize,
) -> (String, String) {
    let g = &ctx.glyphs;
    let st = &p.st;
    let (xi, h) = (st.xi, st.h);
    let num = |v: f64| real::readout(v, g.infinity);
    // m0/m (2.3): at h = 0, ∞; "-" where no mass ratio gives h.
    let mass_ratio = collision.mass_ratio_from_h(h);
    let shown = |v: Option<f64>| v.map_or_else(|| "-".to_string(), num);
    match r {
        Readout::H => ("h (2.3)".into(), num(h)),
        Readout::Xi => (format!("{} (2.6)", g.xi), num(xi)),
        // The name, a space either side and two of padding leave the rest to the value.
        Readout::Phase => ("phase".into(), phase_text(st, width.saturating_sub(9))),
        Readout::PhiS => (g.phi_s.into(), num(st.phi)),
        Readout::Tau => (g.tau.into(), num(st.tau())),
        Readout::Omega => (g.omega.into(), num(p.omega)),
        Readout::Diffusion => (
            "D*".into(),
            p.diffusion.map_or_else(|| g.infinity.into(), num),
        ),
        // ±∞ at h = 0, "-" (undefined) at the critical point.
        Readout::Delta => (g.delta.into(), num(maxent::delta(xi, h))),
        Readout::MassRatio => ("m0/m".into(), shown(mass_ratio)),
        // ε0/ε: at h = 0 the limit h → 0.
        Readout::EnergyRatio => (
            g.eps_ratio.into(),
            shown(mass_ratio.map(|m| st.energy_ratio(m, collision.alpha0))),
        ),
    }
}

/// The readouts on screen as (name, value) pairs, values formatted for a panel `width`
/// columns wide inside its borders: those of the current scene's own run when it has one,
/// else those at the knobs (with the dashboard's `collision` rule).
pub(crate) fn values(ctx: &Ctx, collision: &Collision, width: usize) -> Vec<(String, String)> {
    match &ctx.fixed {
        Some(f) => f
            .theory
            .iter()
            .map(|&r| value(r, ctx, &f.point, &f.collision, width))
            .chain(f.measured.iter().cloned())
            .map(|(n, v)| (ctx.text(&n), ctx.text(&v)))
            .collect(),
        None => AT_KNOBS
            .iter()
            .map(|&r| value(r, ctx, ctx.now, collision, width))
            .collect(),
    }
}

/// The phase by ξ* (the paper's two phases and the critical point) and, off ξ* = 1 where |δ| ≤ 1
/// at small h ([`hcs_model::maxent::in_critical_domain`]), "critical domain", shortened to fit
/// `room` columns (down to the phase alone).
fn phase_text(st: &maxent::Stationary, room: usize) -> String {
    let phase = st.phase();
    let name = phase.name();
    if !st.critical_domain() || phase == maxent::Phase::Critical {
        return name.to_string();
    }
    [", critical domain", ", crit. domain", ", crit."]
        .iter()
        .map(|tail| format!("{name}{tail}"))
        .find(|t| cells(t) <= room)
        .unwrap_or_else(|| name.to_string())
}

/// Draws a bordered panel titled `title` of (name, value) rows, the names muted on the left,
/// the values bold on the right, as many as fit.
pub(crate) fn list(
    title: &str,
    rows: &[(String, String)],
    area: Rect,
    buf: &mut Buffer,
    ctx: &Ctx,
) {
    let th = ctx.theme;
    super::titled(title, th).render(area, buf);
    let inner_w = area.width.saturating_sub(2);
    for (i, (name, value)) in rows.iter().enumerate() {
        let y = area.y + 1 + i as u16;
        if y >= area.bottom().saturating_sub(1) {
            break;
        }
        let pad = usize::from(inner_w).saturating_sub(cells(name) + cells(value) + 2);
        let line = Line::from(vec![
            Span::styled(format!(" {name}"), th.style(Role::Muted)),
            Span::raw(" ".repeat(pad)),
            Span::styled(
                format!("{value} "),
                th.style(Role::Text).add_modifier(Modifier::BOLD),
            ),
        ]);
        buf.set_line(area.x + 1, y, &line, inner_w);
    }
}

/// Draws the panel.
pub fn render(area: Rect, buf: &mut Buffer, ctx: &Ctx, collision: &Collision) {
    let rows = values(ctx, collision, usize::from(area.width.saturating_sub(2)));
    list("Readouts", &rows, area, buf, ctx);
}
