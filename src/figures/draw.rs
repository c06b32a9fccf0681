//! A whole [`Figure`] as text for `hcs figure`: its title, its panels through
//! [`crate::chart::text`], and its caption.

use super::{Figure, Panel};
use crate::chart::ascii;
use crate::chart::grid::{grid, layout};
use crate::chart::text::{Look, label, panels, shorten};
use crate::term::cells;
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget};

/// Rows of the caption under a figure drawn by [`figure`].
const CAPTION_ROWS: u16 = 3;

/// The whole figure over `area`: "Fig. N. title" on the first row (saying how many of the
/// panels are shown when not all fit), its panels, and the caption (wrapped, at most three
/// rows, ending in an ellipsis where it is cut) at the foot. ASCII mode is applied to the whole
/// area.
pub fn figure(f: &Figure, area: Rect, buf: &mut Buffer, ctx: &Look) {
    let u = ctx.unicode();
    buf.set_style(area, ctx.theme.style(Role::Text));
    let caption_rows = if area.height > 12 { CAPTION_ROWS } else { 0 };
    let body = Rect {
        y: area.y + 1,
        height: area.height.saturating_sub(1 + caption_rows),
        ..area
    };
    let list: Vec<&Panel> = f.panels.iter().collect();
    let shown = match layout(body, list.len()) {
        Some(_) => list.len(),
        None => grid(body, list.len(), 0).len(),
    };
    let head = format!("Fig. {}. {}", f.number, label(&f.title, u));
    let note = if shown < list.len() {
        format!(
            " ({shown} of {} panels; a larger --size for all)",
            list.len()
        )
    } else {
        String::new()
    };
    let width = usize::from(area.width);
    let room = width.saturating_sub(cells(&note));
    buf.set_stringn(
        area.x,
        area.y,
        format!("{}{note}", shorten(&head, room, u)),
        width,
        ctx.theme.style(Role::Title).add_modifier(Modifier::BOLD),
    );
    panels(&list, body, buf, ctx, 0);
    if caption_rows > 0 {
        let foot = Rect {
            y: body.bottom(),
            height: caption_rows,
            ..area
        };
        let lines = wrapped(&label(&f.caption, u), width, usize::from(caption_rows), u);
        Paragraph::new(lines.into_iter().map(Line::from).collect::<Vec<_>>())
            .style(ctx.theme.style(Role::Muted))
            .render(foot, buf);
    }
    if !u {
        ascii::transliterate(buf, area);
    }
}

/// `text` wrapped at spaces into lines of at most `width` cells (a word longer than that on a
/// line of its own), at most `rows` of them; where it takes more, the last row holds what is
/// left [`shorten`]ed, so that it ends in an ellipsis.
pub(crate) fn wrapped(text: &str, width: usize, rows: usize, unicode: bool) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if cells(line) + 1 + cells(word) <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    if lines.len() > rows && rows > 0 {
        let rest = lines.split_off(rows - 1).join(" ");
        lines.push(shorten(&rest, width, unicode));
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_figure_text_has_an_ascii_form() {
        for n in 1..=super::super::COUNT {
            let f = super::super::paper(n).unwrap();
            let mut texts = vec![f.title.clone(), f.caption.clone(), f.explanation.clone()];
            for p in &f.panels {
                texts.extend([p.title.clone(), p.x.label.clone(), p.y.label.clone()]);
                texts.extend(p.curves.iter().map(|c| c.label.clone()));
            }
            for t in texts {
                let a = label(&t, false);
                assert!(a.is_ascii() && !a.contains('?'), "Fig. {n}: {t:?} -> {a:?}");
            }
        }
    }

    /// A line with φ̄ (φ and a combining bar, one cell) that fits the width exactly stays one
    /// line; one cell narrower, its last word goes to the next.
    #[test]
    fn a_barred_phi_takes_one_cell_in_a_wrap() {
        let text = "At ξ* = 1, φ̄_s ≈ (2h)^½ and φ̄_0s = 0";
        let width = text.chars().count() - 2;
        assert_eq!(wrapped(text, width, 2, true), [text]);
        assert_eq!(
            wrapped(text, width - 1, 2, true),
            ["At ξ* = 1, φ̄_s ≈ (2h)^½ and φ̄_0s =", "0"]
        );
    }

    #[test]
    fn a_caption_too_long_for_its_rows_ends_in_an_ellipsis() {
        let text = "Inverse susceptibility, expansion coefficient and heat capacity as functions";
        let whole = wrapped(text, 40, 3, true);
        assert_eq!(whole.join(" "), text, "{whole:?}");
        let cut = wrapped(text, 30, 2, true);
        assert_eq!(cut.len(), 2);
        assert!(cut.iter().all(|l| cells(l) <= 30), "{cut:?}");
        assert!(cut[1].ends_with('…'), "{cut:?}");
        // Every word kept is in its place.
        let kept = cut.join(" ");
        assert!(
            text.starts_with(kept.trim_end_matches('…').trim_end()),
            "{cut:?}"
        );
    }
}
