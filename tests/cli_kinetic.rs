//! The `hcs kinetic` contract: `--phi LIST` → an array of {phi, gamma, gamma_prime, n1, n2, b};
//! `--xi X [--h H]` → {xi, phi_0s, …}; bad input → exit code 2, one line on stderr, no stdout.

mod common;

use common::{assert_usage_error, hcs, usage_error};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let out = hcs(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn functions_at_a_list_of_phi_are_the_model_values() {
    let v = json(&["kinetic", "--phi", "0,1e-300,0.25,1,40"]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    for row in rows {
        let phi = row["phi"].as_f64().unwrap();
        let want = hcs_model::kinetic::KineticPoint::at(phi);
        for (key, value) in [
            ("gamma", want.gamma),
            ("gamma_prime", want.gamma_prime),
            ("n1", want.n1),
            ("n2", want.n2),
            ("b", want.b),
        ] {
            assert_eq!(
                row[key].as_f64().unwrap().to_bits(),
                value.to_bits(),
                "{key} at {phi}"
            );
        }
    }
    assert_eq!(rows[0]["gamma"], 1.0);
}

/// At the top of the accepted range every function is a number.
#[test]
fn functions_are_finite_up_to_phi_max() {
    let v = json(&["kinetic", "--phi", "1e153"]);
    for key in ["gamma", "gamma_prime", "n1", "n2", "b"] {
        assert!(v[0][key].is_f64(), "{key} = {}", v[0][key]);
    }
}

#[test]
fn the_deterministic_limit_at_xi() {
    let v = json(&["kinetic", "--xi", "1.5"]);
    assert_eq!(
        v["phi_0s"].as_f64().unwrap(),
        hcs_model::deterministic::phi_0s(1.5)
    );
    assert_eq!(json(&["kinetic", "--xi", "0.9"])["phi_0s"], 0.0);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for (args, flag) in [
        (&["kinetic", "--phi", "-1"][..], "--phi"),
        (&["kinetic", "--phi", "1,nan"], "--phi"),
        (&["kinetic", "--phi", "inf"], "--phi"),
        (&["kinetic", "--xi", "-0.5"], "--xi"),
        (&["kinetic", "--xi", "1", "--h", "1.5"], "--h"),
        (&["kinetic", "--h", "0.1"], "--phi"),
        (&["kinetic", "--phi", "1", "--xi", "1"], "--xi"),
        (&["kinetic"], "--phi"),
        // B(φ) exceeds the largest double from φ ≈ 8.2e153, n1* from 3.6e205.
        (
            &["kinetic", "--phi", "1e154"],
            "--phi must be a list of numbers in [0, 1e153]",
        ),
        (&["kinetic", "--phi", "1,1e250"], "--phi"),
    ] {
        assert_usage_error(args, flag);
    }
}

/// With no arguments the message gives both ways to call it, --phi or --xi.
#[test]
fn no_arguments_names_both_alternatives() {
    let stderr = usage_error(&["kinetic"]);
    assert!(
        stderr.contains("--phi") && stderr.contains("--xi"),
        "{stderr}"
    );
}

/// With h > 0 the Fokker–Planck stationary state joins: its mean near φ̄_0s in the ordered phase
/// at small h (P_s is Gaussian about φ̄_0s with width √(B h), 3.14), and a null width where
/// ∫φ²P_s diverges (h ≥ 0.6).
#[test]
fn the_fokker_planck_state_at_finite_h() {
    let v = json(&["kinetic", "--xi", "1.5", "--h", "1e-4"]);
    let (mean, phi_0s) = (
        v["fp_phi_mean"].as_f64().unwrap(),
        v["phi_0s"].as_f64().unwrap(),
    );
    let width = v["fp_phi_width"].as_f64().unwrap();
    let b = hcs_model::kinetic::b(phi_0s);
    assert!((mean - phi_0s).abs() < 3.0 * 1e-4 * b, "{mean} vs {phi_0s}");
    assert!(
        (width / (b * 1e-4).sqrt() - 1.0).abs() < 0.05,
        "width {width}"
    );
    assert!(v["fp_relaxation_rate"].as_f64().unwrap() > 0.0);
    // ∫φ²P_s diverges: the width is infinite.
    assert_eq!(
        json(&["kinetic", "--xi", "0.5", "--h", "0.7"])["fp_phi_width"],
        "inf"
    );
}

/// Below h = 1e-7 the Fokker–Planck outputs are refused, never a panic (h = 1e-305 panicked in
/// the span search) nor a wrong number (λ1 ∝ h below ~1e-28, at h = 1e-40 2.4e-8 for 0.4278).
#[test]
fn the_fokker_planck_state_below_its_domain_is_a_usage_error() {
    for (xi, h) in [
        ("0", "1e-305"),
        ("0.5", "5e-324"),
        ("0.99", "1e-307"),
        ("1.5", "1e-40"),
        ("1.5", "1e-8"),
        // h = 0 too: the Fokker–Planck equation has no noise there, and its keys were left
        // out silently; the deterministic limit is `--xi` alone.
        ("1.5", "0"),
        ("0.5", "-0.0"),
    ] {
        let stderr = usage_error(&["kinetic", "--xi", xi, "--h", h]);
        assert!(stderr.contains("--h must be in [1e-7, 1)"), "{h}: {stderr}");
    }
    let v = json(&["kinetic", "--xi", "1.5", "--h", "1e-7"]);
    let rate = v["fp_relaxation_rate"].as_f64().unwrap();
    assert!((rate / 0.427765 - 1.0).abs() < 1e-5, "{rate}");
}

/// With the Fokker–Planck numbers comes their validity: (3.4) is first order in h, measured
/// within `MEAN_ACCURACY` of the Monte Carlo up to `H_VALID`. Below the bound the output says
/// so and stderr is empty; above it, the same JSON with `within: false` and one warning line.
#[test]
fn the_fokker_planck_validity_and_its_warning() {
    use hcs_model::fokker_planck::{H_VALID, MEAN_ACCURACY};
    let at = |h: f64| {
        let h = h.to_string();
        let out = hcs(&["kinetic", "--xi", "1.5", "--h", &h]);
        assert!(out.status.success(), "h = {h}");
        let v: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
        (v, String::from_utf8(out.stderr).unwrap())
    };
    for (h, within) in [
        (H_VALID / 2.0, true),
        (H_VALID, true),
        (5.0 * H_VALID, false),
    ] {
        let (v, stderr) = at(h);
        let validity = &v["fp_validity"];
        assert_eq!(validity["within"], within, "h = {h}");
        assert_eq!(validity["h_max"].as_f64(), Some(H_VALID));
        assert_eq!(validity["mean_accuracy"].as_f64(), Some(MEAN_ACCURACY));
        assert!(
            validity["approximation"]
                .as_str()
                .is_some_and(|a| a.contains("first order") && a.contains("(3.4)")),
            "{validity}"
        );
        assert!(v["fp_phi_mean"].is_f64());
        if within {
            assert_eq!(stderr, "", "h = {h}");
        } else {
            assert_eq!(stderr.lines().count(), 1, "{stderr}");
            assert!(
                stderr.starts_with("warning:") && stderr.contains(&H_VALID.to_string()),
                "{stderr}"
            );
        }
    }
    // Without h there is no Fokker–Planck number, so no validity.
    let v = json(&["kinetic", "--xi", "1.5"]);
    assert!(v.get("fp_validity").is_none(), "{v}");
}

#[test]
fn every_number_flag_says_its_range_for_a_bad_text_as_for_a_value_out_of_it() {
    common::assert_one_range(&["kinetic"], "--phi", &["x", "1,x"], Some("1,-1"));
    common::assert_one_range(&["kinetic"], "--xi", &["x"], Some("-1"));
    let h = common::assert_one_range(&["kinetic", "--xi", "1"], "--h", &["x"], Some("1"));
    assert!(
        h.contains("[1e-7, 1)"),
        "the solver's range, as the help says: {h}"
    );
}
