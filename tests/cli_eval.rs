//! The `hcs eval` contract (README, "hcs eval"): the keys, round-trip numbers, nulls for
//! infinities, and bad input → exit code 2, one line on stderr, nothing on stdout.

mod common;

use common::{assert_usage_error, hcs, usage_error};
use serde_json::Value;

fn eval_json(args: &[&str]) -> Value {
    let out = hcs(&[&["eval"], args].concat());
    assert!(
        out.status.success(),
        "hcs eval {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

const KEYS: [&str; 14] = [
    "xi",
    "h",
    "phase",
    "delta",
    "critical_domain",
    "phi_s",
    "free_energy",
    "entropy",
    "susceptibility",
    "expansion_coefficient",
    "heat_capacity",
    "tau",
    "omega_d",
    "diffusion",
];

#[test]
fn prints_every_key_with_round_trip_numbers() {
    let v = eval_json(&["--xi", "1.1", "--h", "1e-3"]);
    for key in KEYS {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["phase"], "ordered");
    // The number printed is the model's double, bit for bit.
    let st = hcs_model::maxent::stationary(hcs_model::Params::new(1.1, 1e-3).unwrap());
    assert_eq!(v["phi_s"].as_f64().unwrap().to_bits(), st.phi.to_bits());
    assert_eq!(v["mass_ratio"].as_f64().unwrap(), 999.0);
    assert!(v.get("alpha").is_none(), "alpha is not known from --xi");
}

/// The phase is the paper's, by ξ* alone; the critical domain is |δ| ≤ 1 at h ≤ 10⁻², and the
/// decimal points on its boundary (the paper's ξ* = 0.9, 1.1 at h = 10⁻², Fig. 1) are inside
/// whichever way δ rounds.
#[test]
fn phase_by_xi_and_the_critical_domain_by_delta_at_small_h() {
    let cases = [
        // (ξ*, h, phase, critical domain)
        ("0.1", "0.9", "normal", false),
        ("0.9", "1e-2", "normal", true),
        ("1", "1e-2", "critical", true),
        ("1.1", "1e-2", "ordered", true),
        ("0.9", "1e-3", "normal", false),
        ("1", "1e-3", "critical", true),
        ("1.1", "1e-3", "ordered", false),
        ("1.02", "1e-3", "ordered", true),
        ("1", "0", "critical", true),
        ("0.99", "0", "normal", false),
        ("1.05", "0.02", "ordered", false),
    ];
    for (xi, h, phase, domain) in cases {
        let v = eval_json(&["--xi", xi, "--h", h]);
        assert_eq!(v["phase"], phase, "phase at ξ* = {xi}, h = {h}");
        assert_eq!(
            v["critical_domain"], domain,
            "critical domain at ξ* = {xi}, h = {h}"
        );
    }
    let v = eval_json(&["--xi", "0.9", "--h", "1e-2"]);
    assert!((v["delta"].as_f64().unwrap() + 1.0).abs() < 1e-15);
    assert_eq!(eval_json(&["--xi", "1.2", "--h", "0"])["delta"], "inf");
    assert_eq!(eval_json(&["--xi", "0.8", "--h", "0"])["delta"], "-inf");
    // At the critical point δ = 0/0 has no value: undefined, not infinite.
    assert!(eval_json(&["--xi", "1", "--h", "0"])["delta"].is_null());
}

#[test]
fn physical_inputs_are_reported_and_derive_xi_and_h() {
    let v = eval_json(&["--alpha", "0.99", "--mass-ratio", "9"]);
    assert_eq!(v["alpha"], 0.99);
    assert_eq!(v["h"], 0.1);
    let xi = (1.0 - 0.99) * (1.0 + 0.99) / (4.0 * std::f64::consts::SQRT_2 * 0.1);
    assert!((v["xi"].as_f64().unwrap() - xi).abs() <= 2.0 * f64::EPSILON * xi);
    let energy = v["mass_ratio"].as_f64().unwrap() * v["phi_s"].as_f64().unwrap();
    assert_eq!(v["energy_ratio"].as_f64().unwrap(), energy);
}

/// At the critical point χ, τ* and D* diverge ("inf"), while α_h, which jumps from 0 to 2
/// there, has no value (null): the two stay apart ([`hcs::real`]).
#[test]
fn infinite_and_undefined_at_the_critical_point() {
    let v = eval_json(&["--xi", "1", "--h", "0"]);
    for key in ["susceptibility", "tau", "diffusion"] {
        assert_eq!(v[key], "inf", "{key}");
    }
    assert!(v["expansion_coefficient"].is_null());
    assert_eq!(v["phi_s"], 0.0);
    assert_eq!(v["mass_ratio"], "inf", "m0/m is infinite at h = 0");
    assert_eq!(
        v["energy_ratio"], "inf",
        "ε0/ε diverges as h → 0 for ξ* ≥ 1"
    );
    // D* is infinite in the whole ordered phase at h = 0.
    assert_eq!(eval_json(&["--xi", "1.5", "--h", "0"])["diffusion"], "inf");
}

/// At h = 0 in the normal phase ε0/ε is the limit h → 0 of (m0/m) φ_s (2.3, 2.9), which the
/// values at small h approach: (1+α0)/[2(1−ξ*)].
#[test]
fn the_energy_ratio_at_h_zero_is_the_limit() {
    for alpha0 in ["1", "0.5"] {
        let at = |h: &str| eval_json(&["--xi", "0.6", "--h", h, "--alpha0", alpha0]);
        let limit = at("0")["energy_ratio"].as_f64().unwrap();
        let a0: f64 = alpha0.parse().unwrap();
        assert_eq!(limit, 0.5 * (1.0 + a0) / (1.0 - 0.6));
        assert_eq!(at("0")["mass_ratio"], "inf");
        // φ_s = h/(1−ξ*) + O(h²) (2.9), so the ratio approaches the limit linearly in h.
        let near = at("1e-6")["energy_ratio"].as_f64().unwrap();
        assert!(
            (near - limit).abs() < 1e-4 * limit,
            "{near} against {limit}"
        );
    }
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_parameter() {
    for (args, flag) in [
        (&["--xi", "nan", "--h", "0.1"][..], "--xi"),
        (&["--xi", "inf", "--h", "0.1"], "--xi"),
        (&["--xi", "-1", "--h", "0.1"], "--xi"),
        (&["--xi", "2e6", "--h", "0.1"], "--xi"),
        (&["--xi", "1", "--h", "1"], "--h"),
        (&["--xi", "1", "--h", "-0.5"], "--h"),
        (&["--xi", "abc", "--h", "0.1"], "--xi"),
        (&["--h", "0.1"], "--xi"),
        (&["--xi", "1"], "--h"),
        (&["--xi", "1", "--alpha", "0.9", "--h", "0.1"], "--xi"),
        (&["--xi", "1", "--h", "0.1", "--mass-ratio", "3"], "--h"),
        (&["--alpha", "1.5", "--h", "0.1"], "--alpha"),
        (&["--alpha", "0.5", "--h", "0"], "--alpha"),
        (&["--alpha", "0.1", "--h", "1e-9"], "--alpha"),
        (&["--xi", "1", "--mass-ratio", "0"], "--mass-ratio"),
        (&["--xi", "1", "--h", "0.1", "--alpha0", "2"], "--alpha0"),
        (&["--xi", "1", "--h", "0.1", "--g0", "0"], "--g0"),
        (&["--xi", "1", "--h", "0.1", "--phi0", "-1"], "--phi0"),
        (&["--xi", "1", "--h", "0.1", "--s", "1,-2"], "--s"),
        (&["--xi", "1", "--h", "0.1", "--s", "1,nan"], "--s"),
        (&["--xi", "1", "--h", "0.1", "--bogus"], "--bogus"),
    ] {
        assert_usage_error(&[&["eval"], args].concat(), flag);
    }
}

/// The message names the parameter the user gave, with the range that applies, and shows the
/// number in its short form.
#[test]
fn bad_input_messages_name_what_the_user_gave() {
    for (args, says) in [
        // h derived from the mass ratio rounds to 1: the user gave --mass-ratio, not --h.
        (
            &["--xi", "1", "--mass-ratio", "5e-324"][..],
            "--mass-ratio must be a finite number > 1.1102230246251565e-16",
        ),
        // ξ*(α) overflows at h ≠ 0: not "infinite at h = 0"; a huge κ is blamed on the
        // constant that makes it, a tiny h on --alpha (ξ* is derived from it).
        (
            &["--alpha", "0.9", "--h", "0.01", "--g", "1e308"],
            "--g: ξ* = κ(1−α²)/(4√2 h) overflows (κ = (g/g0)(σ/σ̄)² = 1e308 from g = 1e308, \
             g0 = 1, σ0/σ = 1; h = 0.01)",
        ),
        (
            &["--alpha", "0.9", "--h", "5e-324"],
            "--alpha: ξ* = κ(1−α²)/(4√2 h) overflows (κ = (g/g0)(σ/σ̄)² = 1; h = 5e-324)",
        ),
        // κ itself outside the doubles: the flag that puts it there, and κ's range.
        (
            &["--alpha", "0.9", "--h", "0.01", "--g0", "5e-324"],
            "--g0: κ = (g/g0)(σ/σ̄)² overflows to inf",
        ),
        (
            &["--xi", "1", "--h", "0.01", "--g", "1e200", "--g0", "1e-200"],
            "--g: κ = (g/g0)(σ/σ̄)² overflows to inf",
        ),
        (
            &["--xi", "1", "--h", "0.01", "--sigma-ratio", "1e200"],
            "--sigma-ratio: κ = (g/g0)(σ/σ̄)² underflows to 0",
        ),
        (
            &["--xi", "1", "--h", "0.01", "--g", "1e-300", "--g0", "1e10"],
            "it must be a finite number in [2.2250738585072014e-308, 1.7976931348623157e308]",
        ),
        // h above (1+α0)/2 would make m0/m negative.
        (
            &["--alpha", "0.9", "--h", "0.6", "--alpha0", "0"],
            "--h must be in [0, (1+α0)/2) = [0, 0.5) with --alpha0 0, got 0.6",
        ),
        (
            &["--xi", "1", "--h", "0.75", "--alpha0", "0.5"],
            "[0, 0.75)",
        ),
        // A nonzero literal that underflows to 0 is refused, for every float flag.
        (
            &["--xi", "1", "--h", "1e-400"],
            "invalid value '1e-400' for '--h <H>': nonzero, but below the smallest double",
        ),
        (&["--xi", "-1e-330", "--h", "0.1"], "'--xi <X>'"),
        // A memory limit below one byte is refused with the range, as 0 is, not taken as "0 B".
        (
            &["--xi", "1", "--h", "0.1", "--s", "1", "--max-memory", "0.5"],
            "invalid value '0.5' for '--max-memory <BYTES>': expected at least 1 B",
        ),
        (
            &["--xi", "1", "--h", "0.1", "--s", "1", "--max-memory", "0"],
            "invalid value '0' for '--max-memory <BYTES>': expected at least 1 B",
        ),
        // A text that is no number: the flag and its range, as for a number out of it.
        (
            &["--xi", "", "--h", "0.1"],
            "invalid value '' for '--xi <X>': not a number (such as 0.5, -1e-3, inf); \
             it must be a finite number in [0, 1e6]",
        ),
        (
            &["--xi", "1", "--h", "x"],
            "'--h <H>': not a number (such as 0.5, -1e-3, inf); it must be a finite number in [0, 1)",
        ),
        (
            &["--xi", "1", "--h", "0.1", "--g0", "one"],
            "'--g0 <G0>': not a number (such as 0.5, -1e-3, inf); it must be a finite number > 0",
        ),
        (
            &["--xi", "1", "--h", "0.1", "--s", "1,1e-999"],
            "'--s <S1,S2,...>'",
        ),
        (
            &["--xi", "1", "--h", "0.1", "--phi0", "0.0001e-330"],
            "'--phi0 <P>'",
        ),
        (&["--alpha", "0.9", "--h", "0"], "is infinite at h = 0"),
        // Negative numbers in every form reach the range check.
        (
            &["--xi", "-5e-324", "--h", "0.01"],
            "--xi must be a finite number in [0, 1e6], got -5e-324",
        ),
        (&["--xi", "-inf", "--h", "0.01"], "got -inf"),
        (&["--xi", "1", "--h", "0.01", "--s", "-1,2"], "--s must be"),
        // A missing value is still reported as missing, not the next flag taken for it.
        (
            &["--xi", "--h", "0.01"],
            "a value is required for '--xi <X>'",
        ),
        // Huge and tiny numbers in exponent form, not 309 digits.
        (
            &["--xi", "1e308", "--h", "0.01"],
            "--xi must be a finite number in [0, 1e6], got 1e308",
        ),
        (
            &["--xi", "1", "--h", "1.7976931348623157e308"],
            "got 1.7976931348623157e308",
        ),
    ] {
        let stderr = usage_error(&[&["eval"], args].concat());
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

/// No number is null on accepted input: MSD at huge s is computed without s², and where a
/// value truly exceeds the largest double the input is refused by name.
#[test]
fn no_number_overflows_on_accepted_input() {
    let v = eval_json(&["--xi", "0.5", "--h", "0.3", "--s", "1e154,1.5e154,1e300"]);
    let d = v["diffusion"].as_f64().unwrap();
    for p in v["trajectory"].as_array().unwrap() {
        let (s, msd) = (p["s"].as_f64().unwrap(), p["msd"].as_f64().unwrap());
        assert!(
            (msd / (6.0 * d * s) - 1.0).abs() < 1e-15,
            "MSD({s:e}) = {msd}"
        );
    }
    let v = eval_json(&["--xi", "1e6", "--h", "1e-290"]);
    for key in ["diffusion", "mass_ratio", "energy_ratio"] {
        assert!(v[key].is_f64(), "{key} = {}", v[key]);
    }
    for (args, flag) in [
        // A subnormal h, where m0/m = 1/h overflows too, is refused before.
        (&["--xi", "1.5", "--h", "1e-309"][..], "--h must be 0 or"),
        (&["--xi", "1", "--h", "5e-324"], "--h must be 0 or"),
        (&["--xi", "1e6", "--h", "1e-300"], "--h: ε0/ε"),
        (
            &["--xi", "1e6", "--mass-ratio", "1e300"],
            "--mass-ratio: ε0/ε",
        ),
        (&["--xi", "1", "--h", "0", "--s", "1e200"], "--s: MSD(s)"),
    ] {
        let stderr = usage_error(&[&["eval"], args].concat());
        assert!(stderr.contains(flag), "{args:?}: {stderr}");
    }
}

#[test]
fn trajectory_is_in_the_order_given_and_is_the_models() {
    let v = eval_json(&[
        "--xi",
        "0.9",
        "--h",
        "1e-2",
        "--phi0",
        "2",
        "--s",
        "10,0,1e3,10",
    ]);
    let traj = v["trajectory"].as_array().unwrap();
    let times: Vec<f64> = traj.iter().map(|p| p["s"].as_f64().unwrap()).collect();
    assert_eq!(times, [10.0, 0.0, 1e3, 10.0]);
    let st = hcs_model::maxent::stationary(hcs_model::Params::new(0.9, 1e-2).unwrap());
    let model = hcs_model::relaxation::trajectory(&st, 2.0, &times);
    let omega = hcs_model::diffusion::omega_d(&st);
    for (p, m) in traj.iter().zip(&model) {
        for (key, want) in [
            ("phi", m.phi),
            ("delta_phi", m.delta_phi),
            ("delta_free_energy", m.delta_free_energy),
            ("msd", hcs_model::diffusion::msd(omega, m.s)),
            ("diffusion_s", hcs_model::diffusion::diffusion_s(omega, m.s)),
        ] {
            assert_eq!(
                p[key].as_f64().unwrap().to_bits(),
                want.to_bits(),
                "{key} at s={}",
                m.s
            );
        }
    }
    assert_eq!(traj[1]["phi"], 2.0, "s = 0 is the start");
    assert!(
        eval_json(&["--xi", "0.9", "--h", "1e-2"])
            .get("trajectory")
            .is_none()
    );
}

/// Every number of the object and its trajectory, recursively: none may be null (a NaN or an
/// infinity that is not one of the documented infinite quantities).
fn assert_no_null(v: &Value, keys: &[&str], what: &str) {
    for key in keys {
        assert!(!v[key].is_null(), "{what}: {key} is null in {v}");
    }
}

const POINT_KEYS: [&str; 6] = [
    "s",
    "phi",
    "delta_phi",
    "delta_free_energy",
    "msd",
    "diffusion_s",
];

/// The escape from far below φ_s at the smallest h the command accepts at ξ* = 10⁶ (h = 10⁻²⁹⁰;
/// below, ε0/ε overflows and `--h` is refused; the model's own test goes to h = 10⁻³⁰⁰, where
/// φ0/c overflowed and every point was φ_s, ΔΦ = 0), and from a subnormal φ0 (NaN → null): the
/// trajectory starts at φ0 exactly and leaves it.
#[test]
fn the_trajectory_starts_at_phi0_at_the_edges_of_the_domain() {
    for phi0 in ["1e4", "1e6", "4e11"] {
        let args = [
            "--xi", "1e6", "--h", "1e-290", "--phi0", phi0, "--s", "0,1e-6",
        ];
        let traj = eval_json(&args)["trajectory"].clone();
        let want: f64 = phi0.parse().unwrap();
        assert_eq!(traj[0]["phi"].as_f64(), Some(want), "{args:?}");
        assert!(traj[0]["delta_free_energy"].as_f64().unwrap() > 0.0);
        assert!(traj[1]["phi"].as_f64().unwrap() > want, "{args:?}: {traj}");
    }
    let v = eval_json(&[
        "--xi", "1.5", "--h", "0.01", "--phi0", "5e-324", "--s", "0,1",
    ]);
    assert_no_null(&v, &KEYS, "φ0 = 5e-324");
    for p in v["trajectory"].as_array().unwrap() {
        assert_no_null(p, &POINT_KEYS, "φ0 = 5e-324");
    }
    assert_eq!(v["trajectory"][0]["phi"].as_f64(), Some(5e-324));
}

#[test]
fn every_number_flag_says_its_range_for_a_bad_text_as_for_a_value_out_of_it() {
    let base = ["eval", "--xi", "1", "--h", "0.1"];
    for (flag, out) in [
        ("--phi0", "-1"),
        ("--s", "-1"),
        ("--sigma-ratio", "0"),
        ("--g", "0"),
        ("--g0", "0"),
        ("--alpha0", "2"),
    ] {
        common::assert_one_range(&base, flag, &["x"], Some(out));
    }
    common::assert_one_range(&["eval", "--h", "0.1"], "--xi", &["x"], Some("-1"));
    common::assert_one_range(&["eval", "--xi", "1"], "--h", &["x"], Some("1"));
    common::assert_one_range(&["eval", "--h", "0.1"], "--alpha", &["x"], Some("2"));
    common::assert_one_range(&["eval", "--xi", "1"], "--mass-ratio", &["x"], Some("0"));
    // In a list, each value.
    common::assert_one_range(&base, "--s", &["1,x"], Some("1,-1"));
}
