//! The paper's figures: each series against the model functions, the curves against the
//! paper's statements, an insta snapshot of each at 100×30, the CSV and JSON against each other
//! and the model, `s` never overwriting, and the exit codes of `hcs figure` and `hcs export`.

use hcs::commands::figure::{Format, picture, series};
use hcs::dashboard::scenes::Scene;
use hcs::dashboard::{App, MarkerKind, Size, save};
use hcs::figures::{self, Curve, Figure, Live, Panel, table};
use hcs::theme::Theme;
use hcs_model::params::{Collision, Params};
use hcs_model::{critical, deterministic, kinetic, maxent};
use serde_json::Value;
use std::process::Command;

fn fig(n: u8) -> Figure {
    figures::paper(n).unwrap()
}

fn st(xi: f64, h: f64) -> maxent::Stationary {
    maxent::stationary(Params::new(xi, h).unwrap())
}

fn param(c: &Curve, name: &str) -> f64 {
    c.params.iter().find(|(k, _)| k == name).unwrap().1
}

/// Every 20th point of `c` (and the last) has y = f(x) exactly: the figure plots the model's
/// own function, nothing re-derived. A value that is not finite (a break in the curve) is
/// the model's too: ±∞ where it is ±∞, NaN where it is NaN.
fn check(c: &Curve, f: impl Fn(f64) -> f64) {
    let n = c.points.len();
    assert_eq!(n, figures::SAMPLES, "{}", c.label);
    for p in c.points.iter().step_by(20).chain(c.points.last()) {
        let want = f(p[0]);
        assert!(
            p[1].to_bits() == want.to_bits() || (p[1].is_nan() && want.is_nan()),
            "{} at x = {}: {} vs the model's {}",
            c.label,
            p[0],
            p[1],
            want
        );
    }
}

#[test]
fn maxent_series_are_the_model_functions() {
    for c in &fig(1).panels[0].curves {
        let xi = param(c, "xi");
        check(c, |h| st(xi, h).phi);
    }
    for c in &fig(7).panels[0].curves {
        let xi = param(c, "xi");
        check(c, |h| st(xi, h).inv_tau());
    }
    let f2 = fig(2);
    for c in &f2.panels[0].curves[..3] {
        let h = param(c, "h");
        check(c, |phi| maxent::xi0(h, phi));
    }
    let f3 = fig(3);
    let col = Collision::default();
    for (i, c) in f3.panels[0].curves.iter().enumerate() {
        let a = param(c, "alpha");
        let xi_of = |h| col.xi_from_alpha(a, h).unwrap();
        check(c, |h| st(xi_of(h), h).phi);
        check(&f3.panels[1].curves[i], |h| {
            st(xi_of(h), h).energy_ratio(col.mass_ratio_from_h(h).unwrap(), col.alpha0)
        });
    }
    for c in &fig(4).panels[0].curves {
        let h = param(c, "h");
        check(c, |xi| st(xi, h).entropy());
    }
    let f5 = fig(5);
    for i in 0..3 {
        let h = param(&f5.panels[0].curves[i], "h");
        check(&f5.panels[0].curves[i], |xi| {
            1.0 / st(xi, h).susceptibility()
        });
        check(&f5.panels[1].curves[i], |xi| {
            st(xi, h).expansion_coefficient().unwrap_or(f64::NAN)
        });
        check(&f5.panels[2].curves[i], |xi| st(xi, h).heat_capacity());
    }
    for c in &fig(6).panels[0].curves {
        let xi = param(c, "xi");
        check(c, |phi| maxent::free_energy(xi, 0.0, phi));
    }
}

#[test]
fn kinetic_series_are_the_model_functions() {
    let f8 = fig(8);
    let cs = &f8.panels[0].curves;
    check(&cs[0], kinetic::gamma);
    check(&cs[1], kinetic::n1);
    check(&cs[2], kinetic::n2);
    check(&fig(9).panels[0].curves[0], deterministic::phi_0s);
    check(&fig(10).panels[0].curves[0], kinetic::b);
    let f11 = fig(11);
    check(&f11.panels[0].curves[0], critical::eta_s);
    check(&f11.panels[0].curves[1], critical::width);
    check(&f11.panels[0].curves[2], |d| {
        maxent::asymptotes::crossover(1.0 + d, 1.0)
    });
    for c in &fig(12).panels[0].curves {
        let d = param(c, "delta");
        check(c, |x| critical::p_star(d, x));
    }
}

#[test]
fn strokes_are_the_captions() {
    use hcs::chart::Stroke as S;
    let strokes = |n: u8, panel: usize| -> Vec<S> {
        fig(n).panels[panel]
            .curves
            .iter()
            .map(|c| c.stroke)
            .collect()
    };
    // h = 1e-2 dotted, 1e-3 dashed, 0 solid.
    for (n, p) in [(2, 0), (4, 0), (5, 0), (5, 1), (5, 2)] {
        assert_eq!(
            strokes(n, p)[..3],
            [S::Dotted, S::Dashed, S::Solid],
            "Fig. {n}"
        );
    }
    assert_eq!(
        strokes(3, 0)[0],
        S::Dotted,
        "α = 1 is equipartition, dotted"
    );
    assert_eq!(strokes(8, 0), [S::Solid, S::Dashed, S::Dotted]);
    assert_eq!(strokes(9, 0), [S::Solid, S::Dashed]);
    assert_eq!(strokes(11, 0), [S::Solid, S::Dotted, S::Dashed]);
    assert_eq!(
        strokes(12, 0),
        [S::Dotted, S::DashDotDot, S::DashDot, S::Dashed, S::Solid]
    );
}

#[test]
fn log_axes_where_the_paper_has_them() {
    use hcs::chart::Scale;
    for n in [1, 3, 7] {
        for p in &fig(n).panels {
            assert_eq!((p.x.scale, p.y.scale), (Scale::Log, Scale::Log), "Fig. {n}");
        }
    }
    for n in [2, 4, 5, 6, 8, 9, 10, 11, 12] {
        for p in &fig(n).panels {
            assert_eq!(p.x.scale, Scale::Linear, "Fig. {n}");
        }
    }
}

/// No curve of a figure runs along the top or bottom of its frame from end to end, where the
/// frame hides it (Fig. 3's equipartition line ε0/ε = 1 at α = 1 did).
#[test]
fn no_curve_lies_along_its_frame() {
    for n in 1..=12 {
        for p in &fig(n).panels {
            for c in &p.curves {
                let ys: Vec<f64> = c
                    .points
                    .iter()
                    .map(|q| q[1])
                    .filter(|y| y.is_finite())
                    .collect();
                for bound in p.y.bounds {
                    assert!(
                        ys.is_empty() || ys.iter().any(|&y| y != bound),
                        "Fig. {n}, {}: {} along the frame at {bound}",
                        p.title,
                        c.label
                    );
                }
            }
        }
    }
}

#[test]
fn fig2_intercepts_give_phi_s() {
    let f = fig(2);
    let marks = &f.panels[0].marks;
    // 3 fields × 3 lines, less h = 0, ξ* = 0.9 (ξ0* ≥ 1 at h = 0: no intercept).
    assert_eq!(marks.len(), 8);
    for m in marks {
        let xi = m.y;
        let h = [1e-2, 1e-3, 0.0]
            .into_iter()
            .find(|&h| st(xi, h).phi == m.x)
            .unwrap_or_else(|| panic!("{} is φ_s at one of the fields", m.label));
        // The circle lies on the curve ξ0*(φ; h) and on the line ξ*.
        assert!((maxent::xi0(h, m.x) - xi).abs() < 1e-12, "{}", m.label);
    }
}

#[test]
fn fig6_minimum_at_zero_below_one_and_at_xi2_minus_1_above() {
    let f = fig(6);
    let step = (figures::maxent_figs::FIG6_PHI[1] - figures::maxent_figs::FIG6_PHI[0])
        / (figures::SAMPLES - 1) as f64;
    for c in &f.panels[0].curves {
        let xi = param(c, "xi");
        let min = c
            .points
            .iter()
            .min_by(|a, b| a[1].total_cmp(&b[1]))
            .unwrap();
        let want = (xi * xi - 1.0).max(0.0);
        assert!(
            (min[0] - want).abs() <= step / 2.0,
            "ξ* = {xi}: minimum at {} instead of {want}",
            min[0]
        );
        if xi > 1.0 {
            assert!(min[1] < 0.0, "Φ is negative at its ordered minimum");
        }
    }
}

#[test]
fn fig9_phi_0s_vanishes_below_one() {
    let f = fig(9);
    for p in &f.panels[0].curves[0].points {
        assert_eq!(p[1] == 0.0, p[0] <= 1.0, "φ_0s({}) = {}", p[0], p[1]);
    }
}

#[test]
fn fig11_reaches_the_critical_values_and_heads_to_the_limits() {
    let f = fig(11);
    let c = &f.panels[0].curves;
    let (eta, width) = (&c[0].points, &c[1].points);
    let mid = figures::SAMPLES / 2;
    assert_eq!(eta[mid][0], 0.0);
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(rel(eta[mid][1], critical::LAMBDA1.sqrt()) < 1e-12);
    assert!(rel(width[mid][1], critical::LAMBDA2.sqrt()) < 1e-11);
    // (n7), (n7.2): the scaled curves approach their limits monotonically towards the ends.
    let n1 = kinetic::N1_0;
    let left = |p: &[[f64; 2]], k: usize, limit: f64| (p[k][1] * p[k][0].abs() / limit - 1.0).abs();
    assert!(left(eta, 0, n1) < left(eta, 100, n1));
    let l2 = (2.0f64 / 3.0).sqrt() * n1;
    assert!(left(width, 0, l2) < left(width, 100, l2));
    let gp = kinetic::GAMMA_PRIME_0;
    let right = |k: usize| (eta[k][1] / (eta[k][0] / gp) - 1.0).abs();
    assert!(right(figures::SAMPLES - 1) < right(300));
    let b0 = kinetic::B_0.sqrt();
    assert!(rel(width[figures::SAMPLES - 1][1], b0) < rel(width[300][1], b0));
    // The relative width falls from (2/3)^½ towards 0.
    let ratio = |k: usize| width[k][1] / eta[k][1];
    assert!(ratio(0) > ratio(mid) && ratio(mid) > ratio(figures::SAMPLES - 1));
    assert!(ratio(0) < (2.0f64 / 3.0).sqrt());
}

/// ∫ f over [a, b] by composite Simpson on `n` (even) intervals in u = √(x − a), which makes
/// the x^½ behaviour at x = 0 smooth.
fn simpson_sqrt(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let ub = (b - a).sqrt();
    let g = |u: f64| 2.0 * u * f(a + u * u);
    let hstep = ub / n as f64;
    let mut s = g(0.0) + g(ub);
    for i in 1..n {
        s += g(i as f64 * hstep) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * hstep / 3.0
}

#[test]
fn fig12_curves_are_normalised_with_mean_one() {
    let f = fig(12);
    let x_max = figures::kinetic_figs::X_RANGE[1];
    for c in &f.panels[0].curves {
        let d = param(c, "delta");
        // The plotted part by the trapezoid rule on the curve's own points, the tail beyond
        // the axis from the model.
        let trap = |g: &dyn Fn(&[f64; 2]) -> f64| {
            c.points
                .windows(2)
                .map(|w| 0.5 * (w[1][0] - w[0][0]) * (g(&w[0]) + g(&w[1])))
                .sum::<f64>()
        };
        let tail = |k: i32| {
            simpson_sqrt(
                |x| x.powi(k) * critical::p_star(d, x),
                x_max,
                x_max + 60.0,
                4000,
            )
        };
        let mass = trap(&|p| p[1]) + tail(0);
        let mean = trap(&|p| p[0] * p[1]) + tail(1);
        // The trapezoid rule's error at the x^½ edge is O(Δx^{3/2}) ≈ 6e-4 here.
        assert!((mass - 1.0).abs() < 1e-3, "δ = {d}: mass {mass}");
        assert!((mean - 1.0).abs() < 1e-3, "δ = {d}: mean {mean}");
    }
}

#[test]
fn every_figure_at_100x30() {
    let size = Size {
        width: 100,
        height: 30,
    };
    for n in 1..=figures::COUNT {
        let text = picture(&fig(n), size, MarkerKind::Braille, false);
        assert_eq!(text.lines().count(), 30);
        // Cells, not chars: η̄ is η and a combining macron in one cell.
        let cells = |l: &str| {
            l.chars()
                .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
                .count()
        };
        assert!(text.lines().all(|l| cells(l) <= 100), "Fig. {n}");
        insta::assert_snapshot!(format!("fig{n}_100x30"), text);
    }
}

#[test]
fn ascii_figures_are_seven_bit() {
    let size = Size {
        width: 80,
        height: 24,
    };
    for n in 1..=figures::COUNT {
        let text = picture(&fig(n), size, MarkerKind::Ascii, false);
        assert!(text.is_ascii(), "Fig. {n}");
        assert!(
            !text.contains('?'),
            "Fig. {n} has an untransliterated symbol"
        );
    }
}

/// A CSV line split into fields (RFC 4180 quoting).
fn fields(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                out.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(String::new()),
            (c, _) => out.last_mut().unwrap().push(c),
        }
    }
    out
}

fn csv_num(s: &str) -> f64 {
    match s {
        "" => f64::NAN,
        "inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        s => s.parse().unwrap(),
    }
}

/// A number of the exported JSON: a JSON number, `"inf"` or `"-inf"`, or `null` (undefined).
fn json_num(v: &Value) -> f64 {
    match v {
        Value::Null => f64::NAN,
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        v => v
            .as_f64()
            .unwrap_or_else(|| panic!("not a number of the export: {v}")),
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// The CSV rows and the JSON panels hold the same points, labels and strokes, and both hold
/// exactly the `panels` data.
fn csv_matches_json(csv: &str, json: &Value, panels: &[Panel]) {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(table::HEADER));
    let rows: Vec<Vec<String>> = lines.map(fields).collect();
    let jp = json["panels"].as_array().unwrap();
    assert_eq!(jp.len(), panels.len());
    let mut curve_rows = rows.iter().filter(|r| r[2] == "curve");
    for (pi, (p, jp)) in panels.iter().zip(jp).enumerate() {
        let jc = jp["curves"].as_array().unwrap();
        assert_eq!(jc.len(), p.curves.len());
        for (ci, (c, jc)) in p.curves.iter().zip(jc).enumerate() {
            assert_eq!(jc["label"], c.label.as_str());
            assert_eq!(jc["stroke"], figures::stroke_label(c.stroke));
            let jpts = jc["points"].as_array().unwrap();
            assert_eq!(jpts.len(), c.points.len());
            for (pt, jpt) in c.points.iter().zip(jpts) {
                let row = curve_rows.next().expect("a CSV row per point");
                assert_eq!(
                    (row[1].as_str(), row[3].as_str()),
                    (&*pi.to_string(), &*ci.to_string())
                );
                assert_eq!(row[4], c.label);
                assert_eq!(row[6], table::params_text(&c.params));
                let (cx, cy) = (csv_num(&row[7]), csv_num(&row[8]));
                let (jx, jy) = (json_num(&jpt[0]), json_num(&jpt[1]));
                assert!(same(cx, pt[0]) && same(jx, pt[0]), "x {cx} {jx} {}", pt[0]);
                assert!(same(cy, pt[1]) && same(jy, pt[1]), "y {cy} {jy} {}", pt[1]);
            }
        }
        let marks: Vec<_> = rows
            .iter()
            .filter(|r| r[2] == "mark" && r[1] == pi.to_string())
            .collect();
        assert_eq!(marks.len(), p.marks.len());
        for (m, r) in p.marks.iter().zip(marks) {
            assert!(same(csv_num(&r[7]), m.x) && same(csv_num(&r[8]), m.y));
        }
    }
    assert!(curve_rows.next().is_none());
}

#[test]
fn csv_and_json_parse_and_match_each_other_and_the_model() {
    for n in 1..=figures::COUNT {
        let f = fig(n);
        let json: Value = serde_json::from_str(&series(&f, Format::Json)).unwrap();
        assert_eq!(json["number"], n);
        assert_eq!(json["caption"], f.caption.as_str());
        csv_matches_json(&series(&f, Format::Csv), &json, &f.panels);
    }
    // δ = −∞ is a string in JSON (JSON has no infinities), "-inf" in CSV.
    let f = fig(12);
    let json: Value = serde_json::from_str(&series(&f, Format::Json)).unwrap();
    assert_eq!(json["panels"][0]["curves"][0]["params"]["delta"], "-inf");
    assert!(series(&f, Format::Csv).contains(",delta=-inf,"));
}

/// Fig. 2's ξ0*(φ̄) at φ̄ = 0 is −∞ for h > 0 (2.6): the export writes it as the program writes
/// every infinity, `"-inf"` in JSON and `-inf` in CSV, not as the `null` of an undefined value,
/// and the drawing breaks the curve there (no point drawn at an infinite pixel).
#[test]
fn fig2_writes_the_infinite_xi0_at_zero_as_minus_inf() {
    let f = fig(2);
    let json: Value = serde_json::from_str(&series(&f, Format::Json)).unwrap();
    let curves = json["panels"][0]["curves"].as_array().unwrap();
    let mut infinite = 0;
    for (c, jc) in f.panels[0].curves.iter().zip(curves) {
        let first = &jc["points"][0];
        assert_eq!(first[0], 0.0, "{}", c.label);
        let h = c.params.iter().find(|(k, _)| k == "h").map(|p| p.1);
        if let Some(h) = h.filter(|&h| h > 0.0) {
            assert_eq!(maxent::xi0(h, 0.0), f64::NEG_INFINITY);
            assert_eq!(first[1], "-inf", "{}", c.label);
            infinite += 1;
        }
        let points = jc["points"].as_array().unwrap();
        assert!(points.iter().all(|p| !p[1].is_null()), "{}", c.label);
    }
    assert_eq!(infinite, 2, "the h = 10⁻² and 10⁻³ curves");
    let csv = series(&f, Format::Csv);
    let zero_rows: Vec<&str> = csv
        .lines()
        .filter(|l| l.contains(",curve,") && l.contains("ξ0*, h = 0.01"))
        .take(1)
        .collect();
    assert!(zero_rows[0].ends_with(",0.0,-inf"), "{zero_rows:?}");
    let svg = series(&f, Format::Svg);
    let paths: Vec<&str> = svg
        .split(" d=\"")
        .skip(1)
        .map(|rest| &rest[..rest.find('"').unwrap()])
        .collect();
    assert!(paths.len() >= curves.len());
    assert!(
        paths
            .iter()
            .all(|d| !d.is_empty() && !d.contains("inf") && !d.contains("NaN")),
        "{paths:?}"
    );
}

fn app_at(xi: f64, h: f64) -> App {
    use hcs::dashboard::app::Control;
    use hcs::dashboard::update::{preset_knobs, set};
    let c = Collision::default();
    let mut k = preset_knobs(0, &c, 1.0);
    set(&mut k, &c, Control::Xi, xi).unwrap();
    set(&mut k, &c, Control::H, h).unwrap();
    App::new(k, c, vec![Theme::builtin_default()], 0, MarkerKind::Braille)
}

#[test]
fn figure_scenes_follow_the_sliders() {
    let mut app = app_at(1.2, 1e-2);
    app.open_scene(Scene::Critical, None);
    let d = save::scene_data(&app);
    assert_eq!(d.scene, "critical");
    let delta = (1.2 - 1.0) / 0.1;
    assert!((d.delta - delta).abs() < 1e-12);
    let now = d.panels[0].now.as_ref().unwrap();
    assert_eq!((now.x, now.y), (d.delta, critical::eta_s(d.delta)));
    app.open_scene(Scene::Distribution, None);
    let d = save::scene_data(&app);
    let last = d.panels[0].curves.last().unwrap();
    assert_eq!(
        param(last, "delta"),
        d.delta,
        "P*_s at the current δ is added"
    );
    app.open_scene(Scene::Figure, Some(6));
    let d = save::scene_data(&app);
    assert_eq!(d.scene, "fig6");
    let now = d.panels[0].now.as_ref().unwrap();
    assert_eq!(
        now.x,
        st(1.2, 1e-2).phi,
        "the minimum of Φ at the current ξ*, h"
    );
    let live = figures::live(
        6,
        &Live {
            xi: 1.2,
            h: 1e-2,
            phi0: 1.0,
        },
    )
    .unwrap();
    assert_eq!(d.panels, live.panels);
}

/// A fresh empty directory under the system temp dir.
fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("hcs-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn saving_never_overwrites() {
    let dir = temp_dir("save");
    let mut app = app_at(0.9, 1e-2);
    app.open_scene(Scene::Kinetic, None);
    let taken = dir.join("hcs-kinetic-001.json");
    std::fs::write(&taken, "mine").unwrap();
    let [j, v, t] = save::save(&app, "frame", &dir).unwrap();
    assert_eq!(j, dir.join("hcs-kinetic-002.json"));
    assert_eq!(v, dir.join("hcs-kinetic-002.svg"));
    assert_eq!(t, dir.join("hcs-kinetic-002.txt"));
    assert!(std::fs::read_to_string(&v).unwrap().contains("<svg "));
    assert_eq!(std::fs::read_to_string(&taken).unwrap(), "mine");
    assert_eq!(std::fs::read_to_string(&t).unwrap(), "frame");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    assert_eq!(v["scene"], "kinetic");
    assert_eq!(v["panels"].as_array().unwrap().len(), 2);
    // Only the .txt of 003 exists: 003 is skipped whole, and no lone 003.json is left.
    std::fs::write(dir.join("hcs-kinetic-003.txt"), "theirs").unwrap();
    let [j, ..] = save::save(&app, "frame", &dir).unwrap();
    assert_eq!(j, dir.join("hcs-kinetic-004.json"));
    assert!(!dir.join("hcs-kinetic-003.json").exists());
    assert_eq!(
        std::fs::read_to_string(dir.join("hcs-kinetic-003.txt")).unwrap(),
        "theirs"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `s` on a full disk (a 16 KiB tmpfs, where this process may mount one): the save fails and
/// leaves no file, partial or empty, behind; the files already there are untouched.
#[test]
fn saving_on_a_full_disk_leaves_nothing() {
    let dir = temp_dir("full");
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=16k", "tmpfs"])
        .arg(&dir)
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here (not root?)");
        return;
    }
    std::fs::write(dir.join("hcs-kinetic-001.json"), "mine").unwrap();
    let mut app = app_at(0.9, 1e-2);
    app.open_scene(Scene::Kinetic, None);
    let big = "x".repeat(1 << 20);
    let saved = save::save(&app, &big, &dir);
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    let mine = std::fs::read_to_string(dir.join("hcs-kinetic-001.json"));
    let _ = Command::new("umount").arg(&dir).status();
    assert!(saved.is_err(), "{saved:?}");
    assert_eq!(left, ["hcs-kinetic-001.json"]);
    assert_eq!(mine.unwrap(), "mine");
}

fn hcs(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hcs"))
        .args(args)
        .output()
        .expect("the hcs binary runs")
}

#[test]
fn bad_input_exits_2_with_a_message() {
    for args in [
        &["figure", "0"][..],
        &["figure", "13"],
        &["figure", "-1"],
        &["figure", "x"],
        &["figure", "1", "--format", "xml"],
        &["export", "--scene", "nope", "--format", "json"],
        &["export", "--scene", "fig13", "--format", "csv"],
        &[
            "export", "--scene", "kinetic", "--format", "csv", "--xi", "-1",
        ],
        &[
            "export", "--scene", "kinetic", "--format", "csv", "--h", "1",
        ],
        &["export", "--scene", "kinetic"],
    ] {
        let out = hcs(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert!(!out.stderr.is_empty(), "{args:?}");
    }
}

/// `--size` follows one rule for `hcs figure` and `hcs export`: a picture (text, SVG) has one,
/// each side 1 to 1000 (cells or px); csv and json have none, and a size given with them is
/// refused rather than ignored.
#[test]
fn size_is_for_pictures_and_capped_at_1000() {
    let no_size =
        "--size sets the size of a picture (text, or --format svg); csv and json have no size";
    for args in [
        &["figure", "5", "--format", "csv", "--size", "10x10"][..],
        &["figure", "5", "--format", "json", "--size", "100x100"],
        &[
            "export", "--scene", "kinetic", "--format", "csv", "--size", "100x100",
        ],
        &[
            "export", "--scene", "kinetic", "--format", "json", "--size", "100x100",
        ],
    ] {
        let out = hcs(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert_eq!(stderr.trim_end(), format!("error: {no_size}"), "{args:?}");
    }
    let cap = "\"1001\" must be a whole number in [1, 1000] (cells for text, px for SVG)";
    for args in [
        &["figure", "5", "--format", "svg", "--size", "1001x900"][..],
        &["figure", "5", "--size", "80x1001"],
        &[
            "export", "--scene", "kinetic", "--format", "svg", "--size", "1001x900",
        ],
    ] {
        let out = hcs(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            stderr.contains("'--size <WxH>'") && stderr.contains(cap),
            "{args:?}: {stderr}"
        );
    }
    let svg = hcs(&["figure", "5", "--format", "svg", "--size", "1000x1000"]);
    assert!(svg.status.success());
    assert!(String::from_utf8_lossy(&svg.stdout).contains("width=\"1000\""));
}

/// The figure's number is read as any count is and refused with its range, 1 to 12, whatever
/// is wrong with it (a fraction, a word, out of range), for `hcs figure N` and `hcs snapshot
/// --figure N` alike; an exact integer in exponent form is a number like any other.
#[test]
fn figure_numbers_are_counts_refused_with_their_range() {
    let range = "must be a whole number in [1, 12] (the number of one of the paper's figures)";
    for n in ["1.5", "13", "0", "-1", "x", "", "1_0", " 5"] {
        for args in [&["figure", n][..], &["snapshot", "--figure", n]] {
            let out = hcs(args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            assert!(out.stdout.is_empty(), "{args:?}");
            assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
            assert!(
                stderr.contains(&format!("invalid value '{n}'")) && stderr.contains(range),
                "{args:?}: {stderr}"
            );
        }
    }
    let csv = |n: &str| hcs(&["figure", n, "--format", "csv"]).stdout;
    assert_eq!(csv("1.2e1"), csv("12"));
}

#[test]
fn export_writes_every_scene() {
    let names = hcs::dashboard::export::scene_names();
    assert_eq!(names.len(), 8 + 12);
    for name in &names {
        // The md scene runs its own parameters, and refuses the flags (tests/dashboard_cli.rs).
        let params: &[&str] = if name == "md" {
            &[]
        } else {
            &["--xi", "1.1", "--h", "1e-3"]
        };
        let out = hcs(&[&["export", "--scene", name, "--format", "json"], params].concat());
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["scene"], name.as_str());
        let (xi, h) = (v["xi"].as_f64().unwrap(), v["h"].as_f64().unwrap());
        if name == "md" {
            // Its own run, not the flags: h = m/(m + m0) (2.3 with its elastic impurity, α0 = 1)
            // and φ0 = m/m0.
            let s = hcs::dashboard::scenes::md::spec();
            let want = 1.0 / (1.0 + s.mass_ratio);
            assert!((h / want - 1.0).abs() < 1e-15 && xi != 1.1, "{xi} {h}");
            assert_eq!(v["phi0"].as_f64(), Some(1.0 / s.mass_ratio));
            // `xi` is (2.6)'s, the theory curves'; the Monte Carlo's is the measured one.
            let measured = v["xi_measured"].as_f64().expect("xi_measured");
            let curves = v["panels"].as_array().unwrap().iter();
            let curves: Vec<&Value> = curves
                .flat_map(|p| p["curves"].as_array().unwrap())
                .collect();
            let at = |prefix: &str| {
                let c = curves
                    .iter()
                    .find(|c| c["label"].as_str().unwrap().starts_with(prefix));
                c.unwrap_or_else(|| panic!("no {prefix} in {curves:?}"))["params"]["xi"].as_f64()
            };
            assert_eq!(at("Monte Carlo, ξ* = "), Some(measured));
            assert_eq!(at("max-entropy"), Some(xi));
            assert!((measured / xi - 1.0).abs() > 1e-3, "{measured} {xi}");
        } else {
            assert_eq!((xi, h), (1.1, 1e-3), "{name}");
        }
        assert!(!v["panels"].as_array().unwrap().is_empty(), "{name}");
    }
    let out = hcs(&["export", "--scene", "max-entropy", "--format", "csv"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with(table::HEADER));
}

#[test]
fn new_scenes_in_the_dashboard() {
    for (i, scene) in Scene::ALL.iter().enumerate() {
        let mut app = app_at(1.1, 1e-3);
        // The live molecular dynamics runs until its cap: the headless frame's fixed length.
        if *scene == Scene::MolecularDynamics {
            app.scenes[i].headless();
        }
        app.open_scene(*scene, Some(2));
        app.poll_background(true);
        // Every scene at the projector sizes too: nothing cut at 80×24 and 100×30.
        let sizes: &[(u16, u16)] = if i == 0 {
            &[(80, 24), (100, 30)]
        } else {
            &[(80, 24), (100, 30), (120, 40)]
        };
        for &(w, h) in sizes {
            let text = hcs::snapshot::plain(&hcs::dashboard::render::frame(&app, w, h));
            insta::assert_snapshot!(format!("scene_{}_{}_{w}x{h}", i + 1, scene.title()), text);
        }
    }
}

/// A key press through the input path; the effect it asks for (a save) is carried out as the
/// event loop would, and returned.
fn press(
    app: &mut App,
    code: ratatui::crossterm::event::KeyCode,
) -> Option<hcs::dashboard::update::Effect> {
    use ratatui::crossterm::event::{Event, KeyEvent, KeyModifiers};
    let mods = match code {
        ratatui::crossterm::event::KeyCode::Char(c) if c.is_ascii_uppercase() => {
            KeyModifiers::SHIFT
        }
        _ => KeyModifiers::NONE,
    };
    let effect = hcs::dashboard::input::handle(app, &Event::Key(KeyEvent::new(code, mods))).effect;
    if effect == Some(hcs::dashboard::update::Effect::Save) {
        save::save_scene(app);
    }
    effect
}

#[test]
fn gallery_opens_figures_and_the_tour_steps_through_them() {
    use hcs::dashboard::gallery::Mode;
    use ratatui::crossterm::event::KeyCode as K;
    let mut app = app_at(0.9, 1e-2);
    press(&mut app, K::Char('g'));
    assert_eq!(
        app.gallery.map(|g| (g.mode, g.selected)),
        Some((Mode::Browse, 1))
    );
    let text = hcs::snapshot::plain(&hcs::dashboard::render::frame(&app, 120, 40));
    assert!(text.contains("Fig.  1  Order parameter"), "{text}");
    insta::assert_snapshot!("gallery_120x40", text);
    press(&mut app, K::Up);
    assert_eq!(app.gallery.unwrap().selected, 12, "wraps");
    press(&mut app, K::Down);
    press(&mut app, K::Down);
    press(&mut app, K::Enter);
    assert!(app.gallery.is_none());
    assert_eq!((app.scene, app.figure), (Scene::Figure, 2));
    assert_eq!(save::scene_data(&app).scene, "fig2");
    // The sliders move the figure: h adds its ξ0* curve and the intercept.
    press(&mut app, K::Tab);
    press(&mut app, K::Left);
    let d = save::scene_data(&app);
    assert!(
        d.panels[0]
            .curves
            .iter()
            .any(|c| c.label.starts_with("now h"))
    );
    assert!(d.panels[0].now.is_some());
    // Keys of the dashboard do nothing while the gallery is open; Esc closes it.
    press(&mut app, K::Char('g'));
    let knobs = app.knobs;
    press(&mut app, K::Char('r'));
    assert_eq!(app.knobs, knobs);
    let effect = press(&mut app, K::Esc);
    assert!(app.gallery.is_none() && effect.is_none());
    press(&mut app, K::Char('T'));
    assert_eq!(app.gallery.map(|g| g.mode), Some(Mode::Tour));
    press(&mut app, K::Right);
    assert_eq!(app.figure, 3);
    let text = hcs::snapshot::plain(&hcs::dashboard::render::frame(&app, 120, 40));
    assert!(
        text.contains("Fig. 3 of 12") && text.contains("equipartition"),
        "{text}"
    );
    insta::assert_snapshot!("tour_fig3_120x40", text);
    press(&mut app, K::Left);
    press(&mut app, K::Left);
    assert_eq!(app.figure, 1);
    press(&mut app, K::Esc);
    assert!(app.gallery.is_none());
    assert_eq!(
        app.scene,
        Scene::Figure,
        "the tour leaves its figure on screen"
    );
}

/// `q` quits from the gallery and from the tour, as on the dashboard and in the demo; Esc only
/// leaves them.
#[test]
fn q_quits_from_the_gallery_and_the_tour() {
    use hcs::dashboard::update::Effect;
    use ratatui::crossterm::event::KeyCode as K;
    for open in ['g', 'T'] {
        let mut app = app_at(0.9, 1e-2);
        press(&mut app, K::Char(open));
        assert!(app.gallery.is_some(), "{open}");
        assert_eq!(
            press(&mut app, K::Char('q')),
            Some(Effect::Quit),
            "{open} then q"
        );
        let mut app = app_at(0.9, 1e-2);
        press(&mut app, K::Char(open));
        assert_eq!(press(&mut app, K::Esc), None, "{open} then Esc");
        assert!(app.gallery.is_none(), "{open} then Esc leaves");
    }
}

/// A figure with more panels than a small window holds pages with `c` in the tour, and the
/// footer says so: nothing of it is out of reach at 80×24.
#[test]
fn the_tour_pages_a_figure_that_does_not_fit() {
    use hcs::dashboard::gallery::{Mode, open_at};
    use ratatui::crossterm::event::KeyCode as K;
    let mut app = app_at(0.9, 1e-2);
    open_at(&mut app, Mode::Tour, 5);
    let view = |app: &App| hcs::snapshot::plain(&hcs::dashboard::render::frame(app, 80, 24));
    let first = view(&app);
    assert!(first.contains("Fig. 5 of 12"), "{first}");
    assert!(first.contains("c charts 1/"), "{first}");
    press(&mut app, K::Char('c'));
    let second = view(&app);
    assert!(second.contains("c charts 2/"), "{second}");
    assert_ne!(first, second, "c shows the other charts");
    press(&mut app, K::Right);
    assert_eq!(
        app.chart_page(),
        0,
        "the next figure starts on its first page"
    );
}

#[test]
fn s_saves_into_the_working_directory() {
    // The key, with the save directory (the working directory) pointed at a temp dir: the
    // status line names the new files, and a second save takes the next number.
    let dir = temp_dir("key");
    let mut app = app_at(1.1, 1e-2);
    app.save_dir = dir.clone();
    app.open_scene(Scene::Critical, None);
    press(&mut app, ratatui::crossterm::event::KeyCode::Char('s'));
    press(&mut app, ratatui::crossterm::event::KeyCode::Char('s'));
    let (msg, _) = app.message.clone().unwrap();
    // One name for the three (at 80 columns "saved ./a.json, ./a.svg and …" hid the third).
    assert!(msg.ends_with("hcs-critical-002.{json,svg,txt}"), "{msg}");
    for f in [
        "001.json", "001.svg", "001.txt", "002.json", "002.svg", "002.txt",
    ] {
        assert!(dir.join(format!("hcs-critical-{f}")).exists(), "{f}");
    }
    let txt = std::fs::read_to_string(dir.join("hcs-critical-001.txt")).unwrap();
    assert!(txt.contains("η̄_s and Δη_s versus δ"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn only_the_distribution_scene_runs_the_fokker_planck_solver() {
    use hcs::dashboard::update::{Action, update};
    let mut app = app_at(0.9, 1e-2);
    for s in 0..Scene::ALL.len() {
        if Scene::ALL[s] != Scene::Distribution {
            update(&mut app, Action::Scene(s));
            update(
                &mut app,
                Action::Step {
                    dir: 1,
                    coarse: false,
                },
            );
        }
    }
    let fp = |app: &App| {
        app.scenes[Scene::Distribution.index()]
            .computes()
            .into_iter()
            .find(|(n, _)| *n == "fokker-planck")
            .unwrap()
            .1
    };
    assert_eq!(fp(&app), 0);
    app.open_scene(Scene::Distribution, None);
    assert_eq!(fp(&app), 1);
    app.refresh();
    assert_eq!(fp(&app), 1, "unchanged knobs: no new computation");
    assert!(app.poll_background(true));
    assert!(!app.poll_background(false), "nothing more to take in");
}

/// A text figure too small for all its panels says how many it shows, on its title row, and a
/// caption too long for its three rows ends in an ellipsis: nothing is left out silently.
#[test]
fn a_text_figure_cut_to_its_size_says_so() {
    let first = |size: &str| {
        let out = hcs(&["figure", "5", "--size", size]);
        assert!(out.status.success(), "{size}");
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let small = first("80x24");
    assert!(
        small
            .lines()
            .next()
            .unwrap_or("")
            .contains("(2 of 3 panels; a larger --size for all)"),
        "{small}"
    );
    let tiny = first("59x19");
    assert!(
        tiny.lines()
            .next()
            .unwrap_or("")
            .contains("(1 of 3 panels;"),
        "{tiny}"
    );
    let caption = tiny.lines().rfind(|l| !l.trim().is_empty()).unwrap_or("");
    assert!(caption.trim_end().ends_with('…'), "{tiny}");
    let large = first("120x40");
    assert!(!large.contains("panels;"), "{large}");
    assert!(large.contains("h = 0 (solid line)."), "{large}");
}
