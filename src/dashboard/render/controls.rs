//! The parameter panel: a slider per control (ξ*, h, α, φ0) and the lock line.
//!
//! Row layout (inner width W): `▶ξ*    0.9000 ━━━━━●────── L`: focus mark, name, value in 7
//! cells, the slider, and the lock mark `L` on the locked one of ξ* and α. The h slider starts
//! with a `0` cell, the h = 0 end stop. The geometry functions here are shared with the mouse
//! hit tests. A scene with a run of its own shows the run's parameters instead.

use super::Ctx;
use crate::dashboard::Lock;
use crate::dashboard::app::{App, Control, Knobs};
use crate::dashboard::control::Format;
use crate::real;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

/// Height of the panel: borders, four sliders, the lock line.
pub(crate) const HEIGHT: u16 = 7;
/// Cells before the slider: focus mark, name (5), space, value (7), space.
const LEAD: u16 = 15;
/// Cells after the slider: space and the lock mark.
const TAIL: u16 = 2;

/// The row of `control` inside the panel at `area`.
pub fn row(area: Rect, control: Control) -> Rect {
    Rect {
        x: area.x + 1,
        y: area.y + 1 + control.index() as u16,
        width: area.width.saturating_sub(2),
        height: 1,
    }
}

/// The slider track of a row (for h, without its end-stop cell).
pub fn track(row: Rect, control: Control) -> Rect {
    let stop = u16::from(control.spec().zero_stop);
    Rect {
        x: row.x + LEAD + stop,
        width: row.width.saturating_sub(LEAD + TAIL + stop),
        ..row
    }
}

/// The h = 0 end-stop cell of the h row.
pub fn end_stop(row: Rect) -> Rect {
    Rect {
        x: row.x + LEAD,
        width: 1,
        ..row
    }
}

/// The slider fraction at column `x` of a track.
pub(crate) fn fraction_at(track: Rect, x: u16) -> f64 {
    if track.width <= 1 {
        return 0.0;
    }
    f64::from(x.saturating_sub(track.x).min(track.width - 1)) / f64::from(track.width - 1)
}

/// Cells of the value field.
const VALUE_CELLS: usize = 7;

/// A value in at most 7 cells: 4 significant digits in [10⁻³, 10⁵), else `1.0e-4`.
fn short(x: f64, ctx: &Ctx) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        real::readout(x, ctx.glyphs.infinity)
    } else {
        exponent_form(x, 1)
    }
}

/// `x` in exponent form with up to `decimals` mantissa decimals, fewer where the exponent needs
/// the room, so that the exponent is never cut: `1.00e-5`, `1.0e-10`, `1e-305`.
fn exponent_form(x: f64, decimals: usize) -> String {
    real::exponent_in(x, decimals, VALUE_CELLS)
}

fn value_text(control: Control, k: &Knobs, ctx: &Ctx) -> String {
    // No α ∈ [0, 1] gives this ξ* at this h: a whole word that fits, not "unreachable" cut.
    let Some(v) = control.value(k) else {
        return "none".into();
    };
    let text = match control.spec().format {
        Format::Short => short(v, ctx),
        Format::Exponent(_) if v == 0.0 => "0".into(),
        Format::Exponent(d) => exponent_form(v, d),
        Format::Fixed(d) => format!("{v:.d$}"),
    };
    real::apart_from_one(v, text, ctx.unicode(), VALUE_CELLS)
}

/// The mark before the focused control, here and in presentation mode.
pub(crate) fn focus_mark(ctx: &Ctx) -> &'static str {
    if ctx.unicode() { "▶" } else { ">" }
}

/// The mark of the locked one of ξ* and α, at the end of its row.
const LOCK_MARK: &str = "L";

/// Whether `control` is the locked one of ξ* and α (the one that moving h keeps).
pub(crate) fn locked(control: Control, lock: Lock) -> bool {
    matches!(
        (control, lock),
        (Control::Xi, Lock::Xi) | (Control::Alpha, Lock::Alpha)
    )
}

/// The lock mark as the locked control's row shows it, here and in presentation mode.
pub(crate) fn lock_mark(ctx: &Ctx) -> Span<'static> {
    Span::styled(
        LOCK_MARK,
        ctx.theme
            .style(Role::Lock)
            .add_modifier(Modifier::BOLD | Modifier::REVERSED),
    )
}

/// The run's parameters as drawn, for a scene with a run of its own.
pub(crate) fn fixed_rows(ctx: &Ctx) -> Option<(String, Vec<(String, String)>)> {
    let f = ctx.fixed.as_ref()?;
    let rows = f.params.iter();
    Some((
        ctx.text(f.title),
        rows.map(|(n, v)| (ctx.text(n), ctx.text(v))).collect(),
    ))
}

/// Draws the panel: the sliders, or, for a scene with a run of its own, the run's parameters
/// in their place (the knobs do not act there).
pub fn render(app: &App, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    if let Some((title, rows)) = fixed_rows(ctx) {
        super::readouts::list(&title, &rows, area, buf, ctx);
        return;
    }
    let th = ctx.theme;
    let g = &ctx.glyphs;
    super::titled("Parameters", th).render(area, buf);
    let k = &app.knobs;
    for control in Control::ALL {
        let r = row(area, control);
        if r.bottom() > area.bottom().saturating_sub(1) {
            break;
        }
        let focused = app.focus == control;
        let name = crate::term::head_in((control.spec().name)(g), 5);
        let mark = if focused { focus_mark(ctx) } else { " " };
        let name_style = if focused {
            th.style(Role::Focus).add_modifier(Modifier::BOLD)
        } else {
            th.style(Role::Text)
        };
        buf.set_string(r.x, r.y, mark, th.style(Role::Focus));
        buf.set_stringn(r.x + 1, r.y, format!("{name:<5}"), 5, name_style);
        let editing = app.entry.as_ref().filter(|e| e.control == control);
        let (value, style) = match editing {
            Some(e) => {
                let cursor = if ctx.unicode() { "▏" } else { "_" };
                let t = format!("{}{cursor}", e.text);
                let skip = t.chars().count().saturating_sub(VALUE_CELLS);
                (
                    t.chars().skip(skip).collect::<String>(),
                    th.style(Role::Focus).add_modifier(Modifier::REVERSED),
                )
            }
            None => {
                let unreachable = control.value(k).is_none();
                let style = if unreachable {
                    th.style(Role::Warning)
                } else if focused {
                    th.style(Role::Focus)
                        .add_modifier(crate::theme::FOCUS_MODIFIER)
                } else {
                    th.style(Role::Text)
                };
                (value_text(control, k, ctx), style)
            }
        };
        buf.set_stringn(
            r.x + 7,
            r.y,
            format!("{value:>VALUE_CELLS$}"),
            VALUE_CELLS,
            style,
        );
        slider(control, k, r, buf, ctx);
        if locked(control, k.lock) {
            buf.set_span(r.right() - 1, r.y, &lock_mark(ctx), 1);
        }
    }
    let lock_row = area.y + 1 + Control::ALL.len() as u16;
    if lock_row < area.bottom().saturating_sub(1) {
        let locked = match k.lock {
            Lock::Xi => g.xi,
            Lock::Alpha => g.alpha,
        };
        let line = Line::from(vec![
            Span::styled(
                format!(" {LOCK_MARK}"),
                th.style(Role::Lock).add_modifier(Modifier::BOLD),
            ),
            Span::styled(
                format!(" lock: {locked} (l toggles)"),
                th.style(Role::Muted),
            ),
        ]);
        buf.set_line(area.x + 1, lock_row, &line, area.width.saturating_sub(2));
    }
}

/// Draws a slider track: filled to the knob, the knob, the empty rest; for h the end stop.
fn slider(control: Control, k: &Knobs, r: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let th = ctx.theme;
    let t = track(r, control);
    if t.width < 2 {
        return;
    }
    let f = control.fraction(k);
    if control.spec().zero_stop {
        let s = end_stop(r);
        let style = if control.value(k) == Some(0.0) {
            th.style(Role::Marker)
                .add_modifier(Modifier::BOLD | Modifier::REVERSED)
        } else {
            th.style(Role::Muted)
        };
        buf.set_string(s.x, s.y, "0", style);
    }
    let knob = f.map(|f| (f * f64::from(t.width - 1)).round() as u16);
    for i in 0..t.width {
        let (sym, style) = match knob {
            Some(kx) if i < kx => ("━", th.style(Role::Slider)),
            Some(kx) if i == kx => ("●", th.style(Role::Marker).add_modifier(Modifier::BOLD)),
            _ => ("─", th.style(Role::Track)),
        };
        buf[(t.x + i, t.y)].set_symbol(sym).set_style(style);
    }
    // A value typed beyond the slider's range (ξ* up to 10⁶): an arrow at the end says so.
    if control
        .value(k)
        .is_some_and(|v| v > control.spec().slider.1)
    {
        buf[(t.right() - 1, t.y)]
            .set_symbol("▶")
            .set_style(th.style(Role::Marker).add_modifier(Modifier::BOLD));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exponent is never cut: the mantissa gives up decimals instead.
    #[test]
    fn exponent_form_fits_the_value_cells() {
        for (x, decimals, shown) in [
            (1e-2, 2, "1.00e-2"),
            (1e-10, 2, "1.0e-10"),
            (1e-305, 2, "1e-305"),
            (5e-324, 2, "5e-324"),
            (2.5e-7, 1, "2.5e-7"),
            (4.9e-300, 1, "5e-300"),
            (1e6, 1, "1.0e6"),
        ] {
            assert_eq!(exponent_form(x, decimals), shown, "{x:e}");
        }
    }

    /// A value next to 1 is written by its distance from 1 where its digits would read 1.
    #[test]
    fn a_value_other_than_one_never_reads_one() {
        let fixed = |v: f64| format!("{v:.4}");
        for (v, text, unicode, shown) in [
            (0.999999999, exponent_form(0.999999999, 2), true, "1−1e-9"),
            (0.999999999, exponent_form(0.999999999, 2), false, "1-1e-9"),
            (0.99999, fixed(0.99999), true, "1−1e-5"),
            (1.0 + 1e-7, real::readout(1.0 + 1e-7, "∞"), true, "1+1e-7"),
            (
                1.0 - f64::EPSILON / 2.0,
                fixed(1.0 - f64::EPSILON / 2.0),
                true,
                "1−1e-16",
            ),
            (1.0, real::readout(1.0, "∞"), true, "1.000"),
            (1.0, fixed(1.0), true, "1.0000"),
            (0.9994, exponent_form(0.9994, 2), true, "9.99e-1"),
        ] {
            let got = real::apart_from_one(v, text, unicode, VALUE_CELLS);
            assert_eq!(got, shown, "{v:e}");
            assert!(got.chars().count() <= VALUE_CELLS, "{got}");
        }
    }
}
