//! A log–log scatter plot of error against time for the bench, drawn as text: one letter per
//! method, the accuracy target as a dashed line, decade labels on both axes.
//!
//! Written by hand rather than with ratatui's `Chart`: the plot goes to stdout (a pipe, a file,
//! a handout), its markers must be letters that a legend names, and it must be 7-bit when asked.

/// Error plotted for an exact result (0 has no logarithm): the floor of the y axis.
const ERROR_FLOOR: f64 = 1e-17;

/// Width of the y-axis labels.
const LABEL: usize = 7;

/// One plotted method: its letter, time per call in ns, max relative error (`None`: failed,
/// drawn at the top of the axis as `!`).
pub struct Point {
    pub mark: char,
    pub ns: f64,
    pub err: Option<f64>,
}

/// A linear map from a log10 value in [lo, hi] to a cell index in [0, cells).
struct Axis {
    lo: f64,
    hi: f64,
    cells: usize,
}

impl Axis {
    fn cell(&self, log: f64) -> usize {
        let f = ((log - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0);
        (f * (self.cells - 1) as f64).round() as usize
    }
}

/// A label step in decades giving at most `max` labels over `span` decades.
fn decade_step(span: f64, max: f64) -> i64 {
    [1, 2, 3, 5, 10, 20, 50, 100, 200]
        .into_iter()
        .find(|&s| span / s as f64 <= max)
        .unwrap_or(500)
}

fn time_label(decade: i64, ascii: bool) -> String {
    let micro = if ascii { "us" } else { "µs" };
    match decade {
        i64::MIN..=-1 => "0.1ns".into(),
        0..=2 => format!("{}ns", 10i64.pow(decade as u32)),
        3..=5 => format!("{}{micro}", 10i64.pow(decade as u32 - 3)),
        6..=8 => format!("{}ms", 10i64.pow(decade as u32 - 6)),
        _ => format!("{}s", 10i64.pow(decade as u32 - 9)),
    }
}

/// The plot as lines of text, `width` × `height` cells of plot area plus axes.
pub fn scatter(
    points: &[Point],
    target: f64,
    width: usize,
    height: usize,
    ascii: bool,
) -> Vec<String> {
    let worst = points
        .iter()
        .filter_map(|p| p.err)
        .fold(target.max(1e-1), f64::max);
    // Rows top to bottom: the y axis runs from `top` down to the floor.
    let y = Axis {
        lo: worst.log10().ceil(),
        hi: ERROR_FLOOR.log10(),
        cells: height,
    };
    let log_ns = |p: &Point| p.ns.max(0.1).log10();
    let x_lo = points
        .iter()
        .map(log_ns)
        .fold(f64::INFINITY, f64::min)
        .floor();
    let x_hi = points
        .iter()
        .map(log_ns)
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil()
        .max(x_lo + 1.0);
    let x = Axis {
        lo: x_lo,
        hi: x_hi,
        cells: width,
    };

    let mut grid = vec![vec![' '; width]; height];
    let target_row = y.cell(target.log10());
    for cell in grid[target_row].iter_mut().step_by(2) {
        *cell = if ascii { '-' } else { '┄' };
    }
    for p in points {
        let (row, mark) = match p.err {
            Some(e) => (y.cell(e.max(ERROR_FLOOR).log10()), p.mark),
            None => (0, '!'),
        };
        grid[row][x.cell(log_ns(p))] = mark;
    }
    let mut labels = vec![String::new(); height];
    let step = decade_step(y.lo - y.hi, 4.0);
    let mut decade = (y.hi as i64).div_euclid(step) * step;
    while decade as f64 <= y.lo {
        if decade as f64 >= y.hi {
            labels[y.cell(decade as f64)] = format!("1e{decade}");
        }
        decade += step;
    }
    labels[target_row] = format!("{target:.0e}");

    let (vertical, corner, horizontal) = if ascii {
        ('|', '+', "-")
    } else {
        ('│', '└', "─")
    };
    let mut lines = vec![format!(
        "{:>LABEL$} max relative error (1e-17: exact; !: failed)",
        ""
    )];
    for (label, cells) in labels.iter().zip(&grid) {
        lines.push(format!(
            "{label:>LABEL$} {vertical}{}",
            cells.iter().collect::<String>()
        ));
    }
    lines.push(format!(
        "{:>LABEL$} {corner}{}",
        "",
        horizontal.repeat(width)
    ));
    let mut ticks = vec![' '; LABEL + 2 + width + 6];
    for d in (x_lo as i64)..=(x_hi as i64) {
        let text: Vec<char> = time_label(d, ascii).chars().collect();
        // Each label starts at its decade; the last one ends at the edge of the plot.
        let start = (LABEL + 2 + x.cell(d as f64)).min(ticks.len() - text.len());
        ticks[start..start + text.len()].copy_from_slice(&text);
    }
    lines.push(ticks.into_iter().collect::<String>().trim_end().to_string());
    lines.push(format!("{:>w$}time per call (log)", "", w = LABEL + 2));
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_land_where_their_values_are() {
        let points = [
            Point {
                mark: 'A',
                ns: 50.0,
                err: Some(1e-15),
            },
            Point {
                mark: 'B',
                ns: 5e4,
                err: Some(1.0),
            },
            Point {
                mark: 'C',
                ns: 200.0,
                err: None,
            },
        ];
        let lines = scatter(&points, 1e-13, 40, 12, true);
        let row_of = |c: char| lines.iter().position(|l| l.contains(c)).unwrap();
        assert!(row_of('!') < row_of('B') && row_of('B') < row_of('A'));
        let target = lines
            .iter()
            .position(|l| l.trim_start().starts_with("1e-13"))
            .unwrap();
        assert!(row_of('B') < target && target < row_of('A'));
        assert!(
            lines.iter().all(|l| l.is_ascii()),
            "--ascii output is 7-bit"
        );
        assert!(lines[lines.len() - 2].contains("100us"));
    }
}
