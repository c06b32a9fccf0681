//! The plotted series as CSV or JSON: every curve with its label, parameters and stroke, the
//! marks and the current point.
//!
//! CSV (RFC 4180, one header row): `source,panel,kind,index,label,stroke,params,x,y`, one row
//! per point; `kind` is `curve`, `mark` or `now`; `params` is `name=value` pairs joined by `;`.
//! Numbers follow [`crate::real`] in both: shortest round-trip, ±∞ as `inf`/`-inf` (CSV) and
//! `"inf"`/`"-inf"` (JSON), an undefined value as an empty CSV field or JSON `null`; a curve
//! breaks at either. JSON is the [`Figure`](super::Figure) or scene data itself.

use super::{Panel, stroke_label};
use serde::Serialize;

use crate::real::text as number;

/// A CSV field, quoted when it holds a comma, quote or line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Parameters as `name=value;…`.
pub fn params_text(params: &[(String, f64)]) -> String {
    params
        .iter()
        .map(|(k, v)| format!("{k}={}", number(*v)))
        .collect::<Vec<_>>()
        .join(";")
}

/// The CSV header.
pub const HEADER: &str = "source,panel,kind,index,label,stroke,params,x,y";

/// The panels' series as CSV; `source` names the figure (`fig1`) or scene.
pub(crate) fn csv(source: &str, panels: &[Panel]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    let mut row = |panel: usize,
                   kind: &str,
                   index: usize,
                   label: &str,
                   stroke: &str,
                   params: &str,
                   x: f64,
                   y: f64| {
        let cells = [
            field(source),
            panel.to_string(),
            kind.to_string(),
            index.to_string(),
            field(label),
            stroke.to_string(),
            field(params),
            number(x),
            number(y),
        ];
        out.push_str(&cells.join(","));
        out.push('\n');
    };
    for (pi, p) in panels.iter().enumerate() {
        for (ci, c) in p.curves.iter().enumerate() {
            let params = params_text(&c.params);
            for pt in &c.points {
                row(
                    pi,
                    "curve",
                    ci,
                    &c.label,
                    stroke_label(c.stroke),
                    &params,
                    pt[0],
                    pt[1],
                );
            }
        }
        for (mi, m) in p.marks.iter().enumerate() {
            row(pi, "mark", mi, &m.label, "", "", m.x, m.y);
        }
        if let Some(m) = &p.now {
            row(pi, "now", 0, &m.label, "", "", m.x, m.y);
        }
    }
    out
}

/// `value` as pretty JSON, with the build ([`crate::provenance`]).
pub(crate) fn json(value: &impl Serialize) -> String {
    crate::provenance::json(value, crate::provenance::Layout::Pretty)
}
