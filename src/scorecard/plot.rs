//! The bench's plot of error against time, one per computation, as a chart [`Panel`]: log
//! time per call against log max relative error, each method a mark drawn as its letter (the
//! table above names it; `!`: the method failed, drawn at the top of the axis), exact results
//! at [`ERROR_FLOOR`], errors above 10³ at the top, the accuracy target a dashed line. It is drawn by the chart module like
//! every figure: as text ([`text`]) or in an SVG sheet ([`crate::chart::svg`]).

use crate::chart::text::{Look, Plotted};
use crate::chart::{AxisSpec, Curve, Mark, Panel, Role, Scale, Stroke, decade, log_bounds_of};
use crate::term::MarkerKind;
use crate::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

/// Error plotted for an exact result (0 has no logarithm): the floor of the y axis.
pub(crate) const ERROR_FLOOR: f64 = 1e-17;

/// The highest top of the y axis: larger errors (10¹³⁴ for bisection on the textbook form)
/// are drawn at the top, their values in the table, so that the decades that matter keep
/// their room.
const ERROR_CEILING: f64 = 1e3;

/// Decades of time shown at most.
const TIME_DECADES: f64 = 12.0;

/// One plotted method: its letter, time per call in ns, max relative error (`None`: failed,
/// drawn at the top of the axis as `!`).
pub(crate) struct MethodPoint {
    pub(crate) mark: char,
    pub(crate) ns: f64,
    pub(crate) err: Option<f64>,
}

/// The plot of one computation: `points` against its accuracy `target`.
pub(crate) fn panel(title: &str, points: &[MethodPoint], target: f64) -> Panel {
    let worst = points
        .iter()
        .filter_map(|p| p.err)
        .fold(target.max(1e-1), f64::max)
        .min(ERROR_CEILING);
    let top = decade(worst.log10().ceil() as i32);
    let x = log_bounds_of(points.iter().map(|p| p.ns.max(0.1)), TIME_DECADES);
    let marks = points
        .iter()
        .map(|p| {
            let (y, symbol) = match p.err {
                Some(e) => (e.clamp(ERROR_FLOOR, top), p.mark),
                None => (top, '!'),
            };
            Mark {
                label: format!("{} {}", p.mark, if p.err.is_some() { "" } else { "failed" })
                    .trim_end()
                    .to_string(),
                x: p.ns.max(0.1).clamp(x[0], x[1]),
                y,
                symbol: Some(symbol),
            }
        })
        .collect();
    Panel {
        equal_scale: false,
        title: title.into(),
        short_title: None,
        x: AxisSpec {
            label: "time per call (ns)".into(),
            scale: Scale::Log,
            bounds: x,
        },
        y: AxisSpec {
            label: "max relative error".into(),
            scale: Scale::Log,
            bounds: [ERROR_FLOOR, top],
        },
        curves: vec![Curve {
            label: format!("target {target:.0e}"),
            params: vec![("target".into(), target)],
            stroke: Stroke::Dashed,
            points: vec![[x[0], target], [x[1], target]],
            role: Role::Reference,
        }],
        marks,
        marks_label: None,
        now: None,
        note: None,
    }
}

/// The panel drawn as `width` × `height` cells of text, without colour (7-bit if `ascii`).
pub fn text(panel: &Panel, width: u16, height: u16, ascii: bool) -> Vec<String> {
    let theme = Theme::builtin_default().without_color();
    let look = Look {
        theme: &theme,
        marker: if ascii {
            MarkerKind::Ascii
        } else {
            MarkerKind::Braille
        },
    };
    let area = Rect::new(0, 0, width, height);
    let mut buf = Buffer::empty(area);
    Plotted::new(panel).render(area, &mut buf, &look);
    if ascii {
        crate::chart::ascii::transliterate(&mut buf, area);
    }
    crate::snapshot::plain(&buf)
        .lines()
        .map(str::to_string)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_land_where_their_values_are() {
        let points = [
            MethodPoint {
                mark: 'A',
                ns: 50.0,
                err: Some(1e-15),
            },
            MethodPoint {
                mark: 'B',
                ns: 5e4,
                err: Some(1.0),
            },
            MethodPoint {
                mark: 'C',
                ns: 200.0,
                err: None,
            },
            MethodPoint {
                mark: 'D',
                ns: 1e3,
                err: Some(0.0),
            },
            MethodPoint {
                mark: 'E',
                ns: 1e3,
                err: Some(1e134),
            },
        ];
        let p = panel("t", &points, 1e-13);
        assert_eq!(p.x.bounds, [1e1, 1e5]);
        assert_eq!(p.y.bounds, [ERROR_FLOOR, 1e3]);
        let y: Vec<f64> = p.marks.iter().map(|m| m.y).collect();
        assert_eq!(y, [1e-15, 1.0, 1e3, ERROR_FLOOR, 1e3]);
        assert_eq!(p.marks[2].symbol, Some('!'));
        let lines = text(&p, 70, 16, true);
        let row_of = |c: char| {
            lines
                .iter()
                .position(|l| l.chars().skip(8).any(|x| x == c))
                .unwrap()
        };
        assert!(row_of('!') < row_of('A') && row_of('B') < row_of('A'));
        assert!(row_of('A') < row_of('D'));
        assert!(
            lines.iter().all(|l| l.is_ascii()),
            "--ascii output is 7-bit"
        );
        assert!(
            lines.iter().any(|l| l.contains("target 1e-13")),
            "{}",
            lines.join("\n")
        );
    }
}
