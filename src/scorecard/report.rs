//! The bench's output: a table and one error-against-time plot per computation, or JSON.

use super::Measurement;
use super::plot::{self, MethodPoint};
use crate::chart::Panel;
use serde::Serialize;

/// The machine the numbers were measured on, for the report's header.
#[derive(Debug, Serialize)]
struct Machine {
    cpu: String,
    cores: usize,
}

fn machine() -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    Machine {
        cpu,
        cores: std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
    }
}

/// Columns and rows of each plot in the text report.
const PLOT_SIZE: (u16, u16) = (76, 16);

/// The error-against-time panel of one computation's measurements, method i lettered A + i
/// as in the table.
fn panel(group: &[Measurement]) -> Panel {
    let points: Vec<MethodPoint> = group
        .iter()
        .enumerate()
        .map(|(i, r)| MethodPoint {
            mark: letter(i),
            ns: r.median_ns,
            err: r.max_rel_err,
        })
        .collect();
    plot::panel(group[0].computation, &points, group[0].target)
}

/// The table's and the plot's letter of method `i`.
fn letter(i: usize) -> char {
    (b'A' + i as u8) as char
}

/// Groups the measurements by computation, in order.
fn groups(rows: &[Measurement]) -> Vec<&[Measurement]> {
    rows.chunk_by(|a, b| a.computation == b.computation)
        .collect()
}

/// The fastest method of a group that meets its target.
fn fastest_within_target(group: &[Measurement]) -> Option<&'static str> {
    group
        .iter()
        .filter(|m| m.meets_target())
        .min_by(|a, b| a.median_ns.total_cmp(&b.median_ns))
        .map(|m| m.method)
}

fn format_err(e: Option<f64>) -> String {
    match e {
        Some(0.0) => "exact".into(),
        Some(e) => format!("{e:.1e}"),
        None => "NaN/inf".into(),
    }
}

fn format_ns(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e6 {
        format!("{:.1} µs", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}

/// The table and the plots. `ascii` keeps them 7-bit.
pub fn render_text(rows: &[Measurement], ascii: bool) -> String {
    let m = machine();
    let mut out = format!(
        "hcs bench — speed against error ({}, {} cores; medians, this run)\n\
         method letters: the plot's markers; [used]: what hcs uses; <- fastest within target\n\
         plots: max relative error against time per call, log-log; on the floor {}: exact; !: failed\n\n",
        m.cpu,
        m.cores,
        crate::chart::text::decade_label(plot::ERROR_FLOOR.log10().round() as i32, !ascii)
    );
    for group in groups(rows) {
        let first = &group[0];
        let fastest = fastest_within_target(group);
        out += &format!(
            "{} (target {:.0e}, {} cases)\n",
            first.computation, first.target, first.cases
        );
        for (i, r) in group.iter().enumerate() {
            let mark = letter(i);
            let ok = if r.meets_target() { "ok" } else { "--" };
            let used = if r.used { "[used]" } else { "" };
            let best = if fastest == Some(r.method) {
                "<- fastest within target"
            } else {
                ""
            };
            out += &format!(
                "  {mark} {:<20} {:>9} {ok} {:>10}  {used:<6} {:<42} {best}\n",
                r.method,
                format_err(r.max_rel_err),
                format_ns(r.median_ns),
                r.note
            );
        }
        for line in plot::text(&panel(group), PLOT_SIZE.0, PLOT_SIZE.1, ascii) {
            out += "    ";
            out += &line;
            out += "\n";
        }
        out += "\n";
    }
    if ascii {
        out = crate::chart::text::label(&out.replace('µ', "u"), false);
    }
    out
}

/// The plots, a panel per computation.
pub fn panels(rows: &[Measurement]) -> Vec<Panel> {
    groups(rows).into_iter().map(panel).collect()
}

/// The plots as one SVG document, a panel per computation (the letters are the table's of
/// the text report).
pub fn render_svg(rows: &[Measurement]) -> String {
    let m = machine();
    let panels = panels(rows);
    let caption = format!(
        "Median time per call against max relative error over the reference cases ({}, {} \
         cores); method letters as in the table of `hcs bench`; !: failed; dashed: the \
         accuracy target.",
        m.cpu, m.cores
    );
    let rows_of_panels = panels.len().div_ceil(2).max(1) as u32;
    crate::chart::svg::render(&crate::chart::svg::Sheet {
        title: "hcs bench: speed against error",
        caption: &caption,
        framed: true,
        panels: &panels,
        width: 900,
        height: 120 + 300 * rows_of_panels,
    })
}

/// The measurements as JSON, with the machine and the build ([`crate::provenance`]).
pub fn render_json(rows: &[Measurement]) -> String {
    #[derive(Serialize)]
    struct Doc<'a> {
        machine: Machine,
        measurements: &'a [Measurement],
    }
    let doc = Doc {
        machine: machine(),
        measurements: rows,
    };
    crate::provenance::json(&doc, crate::provenance::Layout::Pretty)
}

#[cfg(test)]
mod tests {
    use super::super::computations;
    use crate::chart::text::label;

    /// Every name and note of the bench has a 7-bit form (`--ascii`) with no `?` for a symbol.
    #[test]
    fn every_bench_text_has_an_ascii_form() {
        for c in computations() {
            let mut texts = vec![c.name.to_string()];
            for m in &c.methods {
                texts.extend([m.name.to_string(), m.note.to_string()]);
            }
            for t in texts {
                let a = label(&t.replace('µ', "u"), false);
                assert!(a.is_ascii() && !a.contains('?'), "{t:?} -> {a:?}");
            }
        }
    }
}
