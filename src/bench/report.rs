//! The bench's output: a table and one error-against-time plot per computation, or JSON.

use super::Measurement;
use super::plot::{Point, scatter};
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
         method letters: the plot's markers; [used]: what hcs uses; <- fastest within target\n\n",
        m.cpu, m.cores
    );
    for group in groups(rows) {
        let first = &group[0];
        let fastest = fastest_within_target(group);
        out += &format!(
            "{} (target {:.0e}, {} cases)\n",
            first.computation, first.target, first.cases
        );
        for (i, r) in group.iter().enumerate() {
            let mark = (b'A' + i as u8) as char;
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
        let points: Vec<Point> = group
            .iter()
            .enumerate()
            .map(|(i, r)| Point {
                mark: (b'A' + i as u8) as char,
                ns: r.median_ns,
                err: r.max_rel_err,
            })
            .collect();
        for line in scatter(&points, first.target, 56, 10, ascii) {
            out += "    ";
            out += &line;
            out += "\n";
        }
        out += "\n";
    }
    if ascii {
        out = out
            .replace('µ', "u")
            .replace('≤', "<=")
            .chars()
            .map(|c| if c.is_ascii() { c } else { '?' })
            .collect();
    }
    out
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
