//! How several charts share an area: a grid that pages when they do not all fit, and a layout
//! that shows all of a figure's panels when they do.

use ratatui::layout::Rect;

/// Smallest chart that stays readable, in cells, with room for its full title: a 100×30
/// dashboard shows two charts of 64×14 (not four of 32×14), an 80×24 one of 52×22 at a
/// time, paged with `c`.
pub const MIN_CHART: (u16, u16) = (36, 12);

/// Splits `area` into a grid for `n` charts: as many columns (≤ 2) and rows (≤ 2) as keep each
/// chart at least [`MIN_CHART`]; returns (chart index, rect) for the charts shown, starting at
/// chart `page × shown` (wrapping), so that `c` pages through them in small windows.
pub fn grid(area: Rect, n: usize, page: usize) -> Vec<(usize, Rect)> {
    let cols = if area.width >= 2 * MIN_CHART.0 { 2 } else { 1 };
    let rows = if area.height >= 2 * MIN_CHART.1 { 2 } else { 1 };
    let shown = (cols * rows).min(n).max(1);
    let first = (page % n.div_ceil(shown)) * shown;
    let w = area.width / cols as u16;
    let h = area.height / rows as u16;
    (0..shown)
        .map(|i| {
            let (c, r) = ((i % cols) as u16, (i / cols) as u16);
            let rect = Rect {
                x: area.x + c * w,
                y: area.y + r * h,
                width: if c + 1 == cols as u16 {
                    area.width - c * w
                } else {
                    w
                },
                height: if r + 1 == rows as u16 {
                    area.height - r * h
                } else {
                    h
                },
            };
            ((first + i) % n, rect)
        })
        .collect()
}

/// Splits `area` into cells for `n` charts: of the column counts whose rows stay at least
/// [`MIN_CHART`], the one whose charts are largest in both directions (a cell is about twice
/// as tall as it is wide, so a chart's visual size is min(width, 2 × height)). `None` when not
/// all `n` fit; the caller then pages with [`grid`].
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
