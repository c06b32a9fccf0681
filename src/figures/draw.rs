//! Drawing a [`Figure`] through the dashboard's [`Plot`]: each panel a chart (log axes in
//! log10 coordinates, as `Plot` wants them), the paper's marks as circles over it, the current
//! point as the chart's marker; and the whole figure with its title and caption for
//! `hcs figure`.

use super::{Figure, Panel};
use crate::dashboard::render::plot::{Axis, Plot, Scale, Series};
use crate::dashboard::render::{Ctx, ascii};
use crate::dashboard::scenes::{MIN_CHART, grid};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// Theme colours given to a panel's curves in order (cycled).
const PALETTE: [&str; 6] = ["curve", "curve2", "marker", "title", "focus", "lock"];

/// `s` for the screen: as is in Unicode, else in 7-bit words (ξ* → xi*, η̄ → eta_bar, …).
pub fn label(s: &str, unicode: bool) -> String {
    if unicode {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len());
    for c in s.replace("η̄", "eta_bar").chars() {
        let sub = match c {
            'ξ' => "xi",
            'φ' => "phi",
            'Φ' => "Phi",
            'η' => "eta",
            'γ' => "gamma",
            'Σ' => "Sigma",
            'χ' => "chi",
            'α' => "alpha",
            'ε' => "eps",
            'τ' => "tau",
            'δ' => "delta",
            'Δ' => "Delta",
            'λ' => "lambda",
            'σ' => "sigma",
            '∂' => "d",
            '∝' => "~",
            '…' => "...",
            '⁶' => "6",
            '⁰' => "0",
            '⁴' => "4",
            'ψ' => "psi",
            '×' => "x",
            '∞' => "inf",
            '½' => "1/2",
            '²' => "^2",
            '³' => "^3",
            '⁻' => "^-",
            '¹' => "1",
            '′' => "'",
            '−' | '–' | '—' => "-",
            '·' => ".",
            '≈' => "~",
            '≡' => "=",
            '≤' => "<=",
            '→' => "->",
            '\u{302}' => "",
            c if c.is_ascii() => {
                out.push(c);
                continue;
            }
            _ => "?",
        };
        out.push_str(sub);
    }
    out
}

/// A value in the plotted coordinate of `scale` (log10 on a log axis; NaN where ≤ 0).
fn plotted(v: f64, scale: Scale) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log if v > 0.0 => v.log10(),
        Scale::Log => f64::NAN,
    }
}

/// A value back from the plotted coordinate of `scale`.
fn data_value(v: f64, scale: Scale) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log => 10f64.powf(v),
    }
}

/// The data of a chart drawn by the dashboard (the explorer's), back in data coordinates: the
/// inverse of [`Plotted::plot`]. The curves carry no parameters of their own (they are the
/// scene's).
pub fn panel_of(plot: &Plot) -> Panel {
    let axis = |a: &Axis| super::AxisSpec {
        label: a.title.clone(),
        scale: a.scale,
        bounds: a.bounds.map(|v| data_value(v, a.scale)),
    };
    let (sx, sy) = (plot.x.scale, plot.y.scale);
    Panel {
        title: plot.title.clone(),
        x: axis(&plot.x),
        y: axis(&plot.y),
        curves: plot
            .series
            .iter()
            .map(|s| super::Curve {
                label: s.name.clone(),
                params: Vec::new(),
                stroke: s.stroke,
                points: s
                    .points
                    .iter()
                    .map(|p| [data_value(p.0, sx), data_value(p.1, sy)])
                    .collect(),
            })
            .collect(),
        marks: Vec::new(),
        now: plot.marker.map(|(x, y)| super::Mark {
            label: "now".into(),
            x: data_value(x, sx),
            y: data_value(y, sy),
        }),
    }
}

/// A panel's curves in plotted coordinates, which the [`Plot`] borrows.
pub struct Plotted<'p> {
    panel: &'p Panel,
    curves: Vec<Vec<(f64, f64)>>,
}

impl<'p> Plotted<'p> {
    /// Transforms the panel's points to plotted coordinates.
    pub fn new(panel: &'p Panel) -> Self {
        let (sx, sy) = (panel.x.scale, panel.y.scale);
        let curves = panel
            .curves
            .iter()
            .map(|c| {
                c.points
                    .iter()
                    .map(|p| (plotted(p[0], sx), plotted(p[1], sy)))
                    .collect()
            })
            .collect();
        Self { panel, curves }
    }

    /// The chart of the panel.
    pub fn plot(&self, ctx: &Ctx) -> Plot<'_> {
        let u = ctx.unicode();
        let p = self.panel;
        let axis = |a: &super::AxisSpec| {
            let b = a.bounds.map(|v| plotted(v, a.scale));
            Axis {
                title: label(&a.label, u),
                // Decades are whole: log10 of the double nearest 10^k may be off by an ulp.
                bounds: if a.scale == Scale::Log {
                    b.map(f64::round)
                } else {
                    b
                },
                scale: a.scale,
            }
        };
        let series = p
            .curves
            .iter()
            .zip(&self.curves)
            .enumerate()
            .map(|(i, (c, pts))| Series {
                name: label(&c.label, u),
                points: pts,
                stroke: c.stroke,
                color: ctx.theme.color(PALETTE[i % PALETTE.len()]),
            })
            .collect();
        let title = label(&p.title, u);
        Plot {
            short_title: title.clone(),
            title,
            x: axis(&p.x),
            y: axis(&p.y),
            series,
            marker: p
                .now
                .as_ref()
                .map(|m| (plotted(m.x, p.x.scale), plotted(m.y, p.y.scale))),
            note: None,
        }
    }

    /// Draws the chart into `area`, then the panel's marks as circles.
    pub fn render(&self, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
        let plot = self.plot(ctx);
        plot.render(area, buf, ctx);
        let p = self.panel;
        let ring = if ctx.unicode() { "○" } else { "o" };
        let style = ctx.theme.style("marker").add_modifier(Modifier::BOLD);
        for m in &p.marks {
            let (x, y) = (plotted(m.x, p.x.scale), plotted(m.y, p.y.scale));
            // Over the curves, never over the legend's text.
            if let Some(cell) = plot.cell_at(area, ctx.unicode(), x, y)
                && buf[cell]
                    .symbol()
                    .chars()
                    .all(|c| c == ' ' || ('\u{2800}'..='\u{28ff}').contains(&c))
            {
                buf[cell].set_symbol(ring).set_style(style);
            }
        }
    }
}

/// Splits `area` into cells for `n` charts: of the column counts whose rows stay at least
/// [`MIN_CHART`], the one whose charts are largest in both directions (a cell is about twice
/// as tall as it is wide, so a chart's visual size is min(width, 2 × height)). `None` when not
/// all `n` fit; the caller then pages with the dashboard's [`grid`].
pub fn layout(area: Rect, n: usize) -> Option<Vec<Rect>> {
    let n16 = u16::try_from(n).ok().filter(|&n| n > 0)?;
    let (cols, rows) = (1..=n16)
        .map(|c| (c, n16.div_ceil(c)))
        .filter(|&(c, r)| area.width / c >= MIN_CHART.0 && area.height / r >= MIN_CHART.1)
        .max_by_key(|&(c, r)| (area.width / c).min(2 * (area.height / r)))?;
    let (w, h) = (area.width / cols, area.height / rows);
    Some(
        (0..n16)
            .map(|i| {
                let (c, r) = (i % cols, i / cols);
                Rect {
                    x: area.x + c * w,
                    y: area.y + r * h,
                    width: if c + 1 == cols { area.width - c * w } else { w },
                    height: if r + 1 == rows {
                        area.height - r * h
                    } else {
                        h
                    },
                }
            })
            .collect(),
    )
}

/// Draws `panels` over `area`: all of them by [`layout`] when they fit, else the dashboard's
/// [`grid`] from chart page `page`.
pub fn panels(panels: &[&Panel], area: Rect, buf: &mut Buffer, ctx: &Ctx, page: usize) {
    if panels.is_empty() {
        return;
    }
    let cells: Vec<(usize, Rect)> = match layout(area, panels.len()) {
        Some(rects) => rects.into_iter().enumerate().collect(),
        None => grid(area, panels.len(), page),
    };
    for (i, rect) in cells {
        Plotted::new(panels[i]).render(rect, buf, ctx);
    }
}

/// Rows of the caption under a figure drawn by [`figure`].
const CAPTION_ROWS: u16 = 3;

/// The whole figure over `area`: "Fig. N. title" on the first row, its panels, and the
/// caption (wrapped, at most three rows) at the foot. ASCII mode is applied to the whole area.
pub fn figure(f: &Figure, area: Rect, buf: &mut Buffer, ctx: &Ctx) {
    let u = ctx.unicode();
    buf.set_style(area, ctx.theme.style("text"));
    let head = format!("Fig. {}. {}", f.number, label(&f.title, u));
    buf.set_stringn(
        area.x,
        area.y,
        head,
        usize::from(area.width),
        ctx.theme.style("title").add_modifier(Modifier::BOLD),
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
            .style(ctx.theme.style("muted"))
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
