//! SVG output: every figure and every scene is XML with one path per curve, its axis labels,
//! legend entries and caption as text, and path vertices that map back to the exported data
//! within a pixel; every tick label prints the value at its position; and the sampled curves
//! are within half a pixel of smooth ones at the default size.

mod common;

use common::hcs;
use hcs::commands::figure::{Format, SVG_SIZE, series, svg};
use serde_json::Value;

/// The text of an element and its descendants, without the zero-width spaces that end
/// raised or lowered runs.
fn text_of(n: roxmltree::Node) -> String {
    n.descendants()
        .filter(roxmltree::Node::is_text)
        .filter_map(|d| d.text())
        .collect::<String>()
        .replace('\u{200B}', "")
}

/// A label's numbers as the SVG sets them, word by word: `-1` as `−1`, `1e-3` as `10^(−3)`,
/// `2.5e6` as `2.5×10^(6)` (a word that parses as a number, less trailing `)` and `,`).
fn numbers_set(label: &str) -> String {
    let word = |w: &str| {
        let core = w.trim_end_matches([')', ',']);
        let tail = &w[core.len()..];
        let (sign, bare) = match core.strip_prefix('-') {
            Some(b) if b.starts_with(|c: char| c.is_ascii_digit() || c == '∞' || c == '.') => {
                ("\u{2212}", b)
            }
            _ => ("", core),
        };
        match bare.split_once('e') {
            Some((m, e)) if bare.parse::<f64>().is_ok() && !m.is_empty() => {
                let e = e.trim_start_matches('+').replace('-', "\u{2212}");
                let m = if m == "1" {
                    String::new()
                } else {
                    format!("{m}×")
                };
                format!("{sign}{m}10^({e}){tail}")
            }
            _ => format!("{sign}{bare}{tail}"),
        }
    };
    // A sign inside parentheses too: e^(-2s/τ*).
    let mut signed = String::new();
    let mut rest = label;
    while let Some(k) = rest.find("(-") {
        let after = &rest[k + 2..];
        let sign = after.starts_with(|c: char| c.is_ascii_digit() || c == '∞' || c == '.');
        signed.push_str(&rest[..k]);
        signed.push_str(if sign { "(\u{2212}" } else { "(-" });
        rest = after;
    }
    signed.push_str(rest);
    signed.split(' ').map(word).collect::<Vec<_>>().join(" ")
}

/// A label as the SVG's text reads: its numbers set ([`numbers_set`]), sub- and superscript
/// marks dropped (`φ_s` → `φs`, `e^(-2s/τ*)` → `e−2s/τ*`).
fn as_read(label: &str) -> String {
    let label = numbers_set(label);
    let mut out = String::new();
    let mut chars = label.chars().peekable();
    let mut open = 0;
    while let Some(c) = chars.next() {
        match c {
            '^' | '_' if chars.peek().is_some() => {
                if c == '^' && chars.peek() == Some(&'(') {
                    chars.next();
                    open += 1;
                }
            }
            ')' if open > 0 => open -= 1,
            c => out.push(c),
        }
    }
    out
}

/// The vertices of each subpath of a path's `d` (only M and L are written).
fn vertices(d: &str) -> Vec<Vec<(f64, f64)>> {
    let mut subpaths: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut rest = d;
    while let Some(cmd) = rest.chars().next() {
        rest = &rest[1..];
        let end = rest.find(['M', 'L']).unwrap_or(rest.len());
        let (x, y) = rest[..end].split_once(' ').unwrap();
        let p = (x.parse().unwrap(), y.parse().unwrap());
        if cmd == 'M' {
            subpaths.push(vec![p]);
        } else {
            subpaths.last_mut().unwrap().push(p);
        }
        rest = &rest[end..];
    }
    subpaths
}

fn attr(n: roxmltree::Node, name: &str) -> f64 {
    n.attribute(name).unwrap().parse().unwrap()
}

/// One axis of exported data onto the plot's pixels, as the SVG says it draws.
fn map(axis: &Value, from: f64, to: f64) -> impl Fn(f64) -> f64 {
    let log = axis["scale"] == "log";
    let b = [
        axis["bounds"][0].as_f64().unwrap(),
        axis["bounds"][1].as_f64().unwrap(),
    ];
    let t = move |v: f64| if log { v.log10() } else { v };
    let (lo, hi) = if log {
        (b[0].log10().round(), b[1].log10().round())
    } else {
        (b[0], b[1])
    };
    move |v| from + (t(v) - lo) / (hi - lo) * (to - from)
}

/// The plot rectangle (x, y, width, height) of a panel's group.
fn plot_rect(g: roxmltree::Node) -> [f64; 4] {
    let rect = g
        .descendants()
        .find(|n| n.attribute("class") == Some("plot"))
        .unwrap();
    ["x", "y", "width", "height"].map(|a| attr(rect, a))
}

/// A panel's x and y axes onto its plot rectangle's pixels.
fn maps(panel: &Value, [x, y, w, h]: [f64; 4]) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
    (map(&panel["x"], x, x + w), map(&panel["y"], y + h, y))
}

/// Checks `svg` against the exported `data` (a figure's or a scene's JSON); returns the worst
/// half-pixel sampling estimate over smooth curves (see [`sagitta`]).
fn check(name: &str, svg: &str, data: &Value) -> f64 {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{name}: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let texts: Vec<String> = root
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(text_of)
        .collect();
    let class = |n: &roxmltree::Node, c: &str| n.attribute("class") == Some(c);
    let panels = data["panels"].as_array().unwrap();
    let mut worst = 0.0f64;
    for (i, panel) in panels.iter().enumerate() {
        let g = root
            .descendants()
            .find(|n| class(n, "panel") && n.attribute("data-panel") == Some(&i.to_string()))
            .unwrap_or_else(|| panic!("{name}: no panel {i}"));
        for axis in ["x", "y"] {
            let label = as_read(panel[axis]["label"].as_str().unwrap());
            assert!(
                g.descendants()
                    .any(|n| class(&n, "axis-label") && text_of(n) == label),
                "{name} panel {i}: no axis label {label:?}"
            );
        }
        let [x, y, w, h] = plot_rect(g);
        let rect_w = w;
        let (mx, my) = maps(panel, [x, y, w, h]);
        let curves = panel["curves"].as_array().unwrap();
        let paths: Vec<_> = g.descendants().filter(|n| class(n, "curve")).collect();
        assert_eq!(
            paths.len(),
            curves.len(),
            "{name} panel {i}: one path per curve"
        );
        let legend: Vec<String> = g
            .descendants()
            .filter(|n| class(n, "legend-entry"))
            .map(text_of)
            .collect();
        for (j, (curve, path)) in curves.iter().zip(&paths).enumerate() {
            assert_eq!(path.attribute("data-curve"), Some(j.to_string().as_str()));
            let label = curve["label"].as_str().unwrap();
            if !label.is_empty() {
                assert!(
                    legend.contains(&as_read(label)),
                    "{name} panel {i}: no legend entry {label:?} in {legend:?}"
                );
            }
            // The exported points that have a pixel, split where the data break.
            let mut want: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for p in curve["points"].as_array().unwrap() {
                let px = p[0].as_f64().map_or(f64::NAN, &mx);
                let py = p[1].as_f64().map_or(f64::NAN, &my);
                if px.is_finite() && py.is_finite() {
                    want.last_mut().unwrap().push((px, py));
                } else if !want.last().unwrap().is_empty() {
                    want.push(Vec::new());
                }
            }
            want.retain(|s| !s.is_empty());
            let got = vertices(path.attribute("d").unwrap());
            assert_eq!(
                got.len(),
                want.len(),
                "{name} panel {i} curve {j}: subpaths"
            );
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(g.len(), w.len(), "{name} panel {i} curve {j}");
                for (a, b) in g.iter().zip(w) {
                    assert!(
                        (a.0 - b.0).abs() <= 1.0 && (a.1 - b.1).abs() <= 1.0,
                        "{name} panel {i} curve {j}: {a:?} vs {b:?}"
                    );
                }
                // Only curves drawn as smooth (solid or dashed lines of 50+ samples, not
                // error bars or histograms) and only the part inside the plot.
                if w.len() >= 50 && !label.starts_with("Monte Carlo") {
                    worst = worst.max(sagitta(w, [x, y, rect_w, h]));
                }
            }
        }
    }
    if let Some(caption) = data["caption"].as_str() {
        let all = texts.join(" ");
        let first = caption
            .split_whitespace()
            .take(4)
            .collect::<Vec<_>>()
            .join(" ");
        assert!(all.contains(&as_read(&first)), "{name}: caption {first:?}");
    }
    worst
}

/// The value a tick label prints: a decade `10` with a raised exponent (a `<tspan>`), or a
/// decimal or `1.25e4` with − for minus.
fn tick_value(n: roxmltree::Node) -> f64 {
    let text = text_of(n).replace('\u{2212}', "-");
    if n.children().any(|c| c.has_tag_name("tspan")) {
        let exponent: i32 = text.strip_prefix("10").unwrap().parse().unwrap();
        format!("1e{exponent}").parse().unwrap()
    } else {
        text.parse()
            .unwrap_or_else(|_| panic!("tick label {text:?} is not a number"))
    }
}

/// Every tick label of every panel prints its tick's value: the value it reads as, mapped
/// through the panel's axis as exported, lands on the label's own position (x of a label
/// below the plot, y of one left of it less the 0.35 em the renderer lowers it by) to the
/// 0.01 px the SVG writes coordinates to; and on a linear axis the labels are equally spaced
/// in value. Returns the number of labels checked.
fn check_ticks(name: &str, svg: &str, data: &Value) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let class = |n: &roxmltree::Node, c: &str| n.attribute("class") == Some(c);
    let mut checked = 0;
    for (i, panel) in data["panels"].as_array().unwrap().iter().enumerate() {
        let g = doc
            .descendants()
            .find(|n| class(n, "panel") && n.attribute("data-panel") == Some(&i.to_string()))
            .unwrap();
        let (mx, my) = maps(panel, plot_rect(g));
        for (axis, anchor) in [("x", "middle"), ("y", "end")] {
            let labels: Vec<(f64, f64)> = g
                .descendants()
                .filter(|n| class(n, "tick") && n.attribute("text-anchor") == Some(anchor))
                .map(|n| {
                    let at = if axis == "x" {
                        attr(n, "x")
                    } else {
                        attr(n, "y") - 0.35 * attr(n, "font-size")
                    };
                    (tick_value(n), at)
                })
                .collect();
            assert!(!labels.is_empty(), "{name} panel {i}: no {axis} labels");
            for &(v, at) in &labels {
                let want = if axis == "x" { mx(v) } else { my(v) };
                assert!(
                    (want - at).abs() <= 0.01,
                    "{name} panel {i}: {axis} label {v} drawn at {at} px, its value is at {want}"
                );
            }
            if panel[axis]["scale"] == "linear" && labels.len() >= 2 {
                let step = labels[1].0 - labels[0].0;
                for pair in labels.windows(2) {
                    assert!(
                        ((pair[1].0 - pair[0].0) - step).abs() <= 1e-9 * step.abs(),
                        "{name} panel {i}: {axis} labels {labels:?} unevenly spaced"
                    );
                }
            }
            checked += labels.len();
        }
    }
    checked
}

/// An estimate of how far the polyline through `pts` lies from the smooth curve it samples,
/// in px: for a curve smooth on the scale of the sampling, the chord between samples i−1 and
/// i+1 misses sample i by four times what the chord between neighbours misses the curve, so
/// the distance of each sample from its neighbours' chord, over 4, is that error. Only samples
/// inside the plot count (`rect`: x, y, and extents).
fn sagitta(pts: &[(f64, f64)], rect: [f64; 4]) -> f64 {
    let [x0, y0, w, h] = rect;
    let mut worst = 0.0f64;
    for t in pts.windows(3) {
        let (a, b, c) = (t[0], t[1], t[2]);
        let inside = |p: (f64, f64)| p.0 >= x0 && p.0 <= x0 + w && p.1 >= y0 && p.1 <= y0 + h;
        if !(inside(a) && inside(b) && inside(c)) {
            continue;
        }
        let (dx, dy) = (c.0 - a.0, c.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt();
        if len == 0.0 {
            continue;
        }
        let dist = ((b.0 - a.0) * dy - (b.1 - a.1) * dx).abs() / len;
        worst = worst.max(dist / 4.0);
    }
    worst
}

#[test]
fn every_figure_is_an_svg_of_its_data() {
    let mut report = Vec::new();
    let mut ticks = 0;
    for n in 1..=12u8 {
        let f = hcs::figures::paper(n).unwrap();
        let data: Value = serde_json::from_str(&series(&f, Format::Json)).unwrap();
        let drawn = svg(&f, SVG_SIZE, true);
        let worst = check(&format!("Fig. {n}"), &drawn, &data);
        ticks += check_ticks(&format!("Fig. {n}"), &drawn, &data);
        // Fewer and more ticks: a small figure and a large one.
        for (width, height) in [(360, 270), (1600, 1200)] {
            let size = hcs::term::Size { width, height };
            ticks += check_ticks(
                &format!("Fig. {n} at {width}x{height}"),
                &svg(&f, size, true),
                &data,
            );
        }
        report.push((n, worst));
        assert!(
            worst < 0.5,
            "Fig. {n}: sampled {worst} px off a smooth curve"
        );
    }
    eprintln!("worst sampling estimate at 720x540 by figure (px): {report:?}");
    eprintln!("{ticks} tick labels checked");
}

/// The distance in px from `p` to the segment a–b.
fn to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 == 0.0 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    ((p.0 - a.0 - t * dx).powi(2) + (p.1 - a.1 - t * dy).powi(2)).sqrt()
}

/// The drawn polyline of every figure is within half a pixel of the exact curve at the
/// default size: each figure is built again with its curves sampled at 2·SAMPLES − 1 points,
/// whose odd points are the model's values midway (in the plotted coordinate) between the
/// drawn vertices; each is mapped to its pixel and its distance to the drawn segment between
/// its neighbours measured, inside the plot (the parts clipped away are not drawn).
#[test]
fn every_figure_polyline_is_within_half_a_pixel_of_its_curve() {
    use hcs::figures::{SAMPLES, paper, sampled};
    let mut report = Vec::new();
    for n in 1..=12u8 {
        let f = paper(n).unwrap();
        let fine = sampled(n, 2 * SAMPLES - 1).unwrap();
        let doc_text = svg(&f, SVG_SIZE, true);
        let doc = roxmltree::Document::parse(&doc_text).unwrap();
        let data: Value = serde_json::from_str(&series(&f, Format::Json)).unwrap();
        let mut worst = (0.0f64, String::new());
        let mut measured = 0;
        for (i, (panel, fine_panel)) in f.panels.iter().zip(&fine.panels).enumerate() {
            let g = doc
                .descendants()
                .find(|d| {
                    d.attribute("class") == Some("panel")
                        && d.attribute("data-panel") == Some(&i.to_string())
                })
                .unwrap();
            let rect = plot_rect(g);
            let (mx, my) = maps(&data["panels"][i], rect);
            let px = |p: [f64; 2]| (mx(p[0]), my(p[1]));
            let inside = |q: (f64, f64)| {
                q.0 >= rect[0]
                    && q.0 <= rect[0] + rect[2]
                    && q.1 >= rect[1]
                    && q.1 <= rect[1] + rect[3]
            };
            for (c, fc) in panel.curves.iter().zip(&fine_panel.curves) {
                if fc.points.len() != 2 * c.points.len() - 1 {
                    // A curve not on the grid (Fig. 2's straight lines ξ* = const).
                    assert!(c.points.len() < 50, "Fig. {n} {}: not resampled", c.label);
                    continue;
                }
                for (k, w) in c.points.windows(2).enumerate() {
                    assert_eq!(w[0][0], fc.points[2 * k][0], "Fig. {n} {}", c.label);
                    let (a, b, m) = (px(w[0]), px(w[1]), px(fc.points[2 * k + 1]));
                    let finite = |q: (f64, f64)| q.0.is_finite() && q.1.is_finite();
                    if !(finite(a) && finite(b) && finite(m) && inside(a) && inside(b)) {
                        continue;
                    }
                    measured += 1;
                    let d = to_segment(m, a, b);
                    if d > worst.0 {
                        worst = (
                            d,
                            format!("panel {i} {:?} at x = {}", c.label, fc.points[2 * k + 1][0]),
                        );
                    }
                }
            }
        }
        assert!(measured > 300, "Fig. {n}: {measured} midpoints");
        assert!(worst.0 <= 0.5, "Fig. {n}: {worst:?} px off its curve");
        report.push((n, worst.0));
    }
    eprintln!("worst distance from the exact curve at 720x540 by figure (px): {report:?}");
}

#[test]
fn every_scene_is_an_svg_of_its_data() {
    for name in hcs::dashboard::export::scene_names() {
        // The md scene runs its own parameters, and refuses the flags (tests/dashboard_cli.rs).
        let params: &[&str] = if name == "md" {
            &[]
        } else {
            &["--xi", "1.1", "--h", "1e-2"]
        };
        let run = |format: &str| {
            let out = hcs(&[&["export", "--scene", &name, "--format", format], params].concat());
            assert!(out.status.success(), "{name} {format}");
            String::from_utf8(out.stdout).unwrap()
        };
        let data: Value = serde_json::from_str(&run("json")).unwrap();
        let drawn = run("svg");
        let worst = check(&name, &drawn, &data);
        let ticks = check_ticks(&name, &drawn, &data);
        eprintln!("{name}: worst sampling estimate {worst:.3} px, {ticks} tick labels checked");
        // The scenes' curves that are not the figures' (the max-entropy scene's, the Fokker–Planck
        // solutions on their cells, the theory curves of the simulation) have no finer
        // sampling to compare with: the estimate from their own curvature.
        assert!(worst < 0.5, "{name}: sampled {worst} px off a smooth curve");
    }
}

/// A scene's caption gives a computed δ as a readout, not to all its digits.
#[test]
fn a_scene_caption_rounds_what_it_computes() {
    let out = hcs(&[
        "export",
        "--scene",
        "distribution",
        "--xi",
        "1e6",
        "--h",
        "0.99",
        "--format",
        "svg",
    ]);
    let svg = String::from_utf8(out.stdout).unwrap();
    assert!(
        svg.contains("h = 0.99, φ0 = 1, δ = 1.005e6."),
        "{}",
        &svg[..svg.len().min(2000)]
    );
}

/// `--bare`: the panels alone, their curves as framed, without the heading and the caption
/// (the document's <title> keeps the heading); refused for text, csv and json.
#[test]
fn a_bare_svg_is_the_panels_alone() {
    for args in [
        &["figure", "3", "--format", "svg"][..],
        &["export", "--scene", "kinetic", "--format", "svg"],
    ] {
        let framed = String::from_utf8(hcs(args).stdout).unwrap();
        let out = hcs(&[args, &["--bare"]].concat());
        assert!(out.status.success(), "{args:?}");
        let bare = String::from_utf8(out.stdout).unwrap();
        let doc = roxmltree::Document::parse(&bare).unwrap();
        let class = |c: &str| {
            doc.descendants()
                .filter(|n| n.attribute("class") == Some(c))
                .count()
        };
        assert_eq!((class("title"), class("caption")), (0, 0), "{args:?}");
        assert!(class("curve") > 0 && class("panel-title") > 0, "{args:?}");
        let count = |svg: &str| svg.matches("class=\"curve\"").count();
        assert_eq!(count(&bare), count(&framed), "{args:?}");
        let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
        assert!(!text_of(title).is_empty(), "{args:?}");
    }
    for args in [
        &["figure", "3", "--bare"][..],
        &["figure", "3", "--format", "csv", "--bare"],
        &["export", "--scene", "kinetic", "--format", "json", "--bare"],
    ] {
        let stderr = common::usage_error(args);
        assert!(stderr.contains("--bare"), "{args:?}: {stderr}");
    }
}

#[test]
fn svg_is_refused_nowhere_and_sized_as_asked() {
    let out = hcs(&["figure", "1", "--format", "svg", "--size", "400x300"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(doc.root_element().attribute("width"), Some("400"));
    let refused = hcs(&[
        "export", "--scene", "kinetic", "--format", "json", "--size", "9x9",
    ]);
    assert_eq!(refused.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&refused.stderr).lines().count(), 1);
    // Decade labels with a raised exponent and a true minus.
    assert!(text.contains("10<tspan dy=\"-0.45em\" font-size=\"75%\">\u{2212}"));
}

/// `hcs bench --svg`: the bench's plots through the same renderer, each method's letter a
/// text mark at its (time, error), the target a dashed path, tick labels at their values.
#[test]
fn the_bench_plots_are_an_svg_of_their_panels() {
    use hcs::scorecard::{Measurement, panels, render_svg};
    let row = |computation, method, err: Option<f64>, ns| Measurement {
        computation,
        method,
        note: "",
        used: false,
        target: 1e-13,
        max_rel_err: err,
        median_ns: ns,
        cases: 1,
    };
    let rows = [
        row("phi_s", "a", Some(1e-15), 80.0),
        row("phi_s", "b", None, 3e4),
        row("chi", "a", Some(0.0), 120.0),
        row("chi", "b", Some(2e-3), 95.0),
    ];
    let drawn = render_svg(&rows);
    let data = serde_json::json!({ "panels": panels(&rows) });
    check("bench", &drawn, &data);
    assert!(check_ticks("bench", &drawn, &data) > 0);
    let doc = roxmltree::Document::parse(&drawn).unwrap();
    let marks: Vec<String> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("mark"))
        .map(|n| {
            n.first_child()
                .and_then(|c| c.text())
                .unwrap_or("")
                .to_string()
        })
        .collect();
    assert_eq!(marks, ["A", "!", "A", "B"]);
}
