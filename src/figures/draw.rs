//! A whole [`Figure`] as text for `hcs figure`: its title, its panels through
//! [`crate::chart::text`], and its caption.

use super::{Figure, Panel};
use crate::chart::ascii;
use crate::chart::text::{Look, label, panels};
use crate::theme::Role;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// Rows of the caption under a figure drawn by [`figure`].
const CAPTION_ROWS: u16 = 3;

/// The whole figure over `area`: "Fig. N. title" on the first row, its panels, and the
/// caption (wrapped, at most three rows) at the foot. ASCII mode is applied to the whole area.
pub fn figure(f: &Figure, area: Rect, buf: &mut Buffer, ctx: &Look) {
    let u = ctx.unicode();
    buf.set_style(area, ctx.theme.style(Role::Text));
    let head = format!("Fig. {}. {}", f.number, label(&f.title, u));
    buf.set_stringn(
        area.x,
        area.y,
        head,
        usize::from(area.width),
        ctx.theme.style(Role::Title).add_modifier(Modifier::BOLD),
    );
    let caption_rows = if area.height > 12 { CAPTION_ROWS } else { 0 };
    let body = Rect {
        y: area.y + 1,
        height: area.height.saturating_sub(1 + caption_rows),
        ..area
    };
    let list: Vec<&Panel> = f.panels.iter().collect();
    panels(&list, body, buf, ctx, 0);
    if caption_rows > 0 {
        let foot = Rect {
            y: body.bottom(),
            height: caption_rows,
            ..area
        };
        Paragraph::new(Line::from(label(&f.caption, u)))
            .style(ctx.theme.style(Role::Muted))
            .wrap(Wrap { trim: true })
            .render(foot, buf);
    }
    if !u {
        ascii::transliterate(buf, area);
    }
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
}
