//! `hcs mc sweep`: one JSON object a line per point (NDJSON), sharded over the points.

mod common;

use hcs::error::Error;
use hcs::monte_carlo::cli::{McCommand, SweepArgs, sweep};
use serde_json::Value;
use std::ops::ControlFlow;

fn sweep_args(args: &[&str]) -> SweepArgs {
    let all: Vec<&str> = ["sweep"].into_iter().chain(args.iter().copied()).collect();
    match common::mc_args(&all).expect("parses").command {
        Some(McCommand::Sweep(s)) => s,
        other => panic!("not a sweep: {other:?}"),
    }
}

/// The lines of `hcs mc sweep ARGS`.
fn lines(args: &[&str]) -> Result<Vec<String>, Error> {
    let mut out = Vec::new();
    sweep(&sweep_args(args), |line| {
        out.push(line);
        Ok(ControlFlow::Continue(()))
    })?;
    Ok(out)
}

/// Small, quick runs: 3 points in the normal phase at h = 0.3.
const SMALL: [&str; 12] = [
    "--xi",
    "0:0.5:3",
    "--h",
    "0.3",
    "--particles",
    "40",
    "--blocks",
    "4",
    "--s-max",
    "4",
    "--points",
    "40",
];

/// [`SMALL`] with the range `xi`.
fn with_xi(xi: &str) -> Vec<&str> {
    let mut args = SMALL.to_vec();
    args[1] = xi;
    args
}

#[test]
fn one_object_a_line_per_point() {
    let out = lines(&SMALL).expect("runs");
    assert_eq!(out.len(), 3);
    for (p, line) in out.iter().enumerate() {
        assert!(!line.contains('\n'), "one line per point");
        let v: Value = serde_json::from_str(line).expect("each line is JSON");
        assert_eq!(v["sweep"]["point"], p);
        assert_eq!(v["sweep"]["points"], 3);
        assert_eq!(v["sweep"]["xi"], "0:0.5:3");
        assert_eq!(v["config"]["xi"], [0.0, 0.25, 0.5][p]);
        assert_eq!(v["config"]["h"], 0.3);
        for key in [
            "phi_mean",
            "phi_mean_err",
            "stationary",
            "drift",
            "hcs",
            "tally",
        ] {
            assert!(!v[key].is_null(), "point {p}: missing {key}");
        }
        assert!(v.get("relaxation_rate").is_some(), "point {p}");
        let theory = &v["theory"];
        assert!(theory["lambda1"].as_f64().is_some_and(|x| x > 0.0));
        assert!(theory["inv_tau"].as_f64().is_some_and(|x| x > 0.0));
        assert_eq!(
            theory["msd"].as_array().map(Vec::len),
            v["lag"].as_array().map(Vec::len)
        );
    }
}

/// COUNT is read as every count flag is (the one parser of counts): `3e0` is 3 points, the
/// same sweep as `3`.
#[test]
fn count_takes_exact_exponent_notation() {
    assert_eq!(
        lines(&with_xi("0:0.5:3e0")).expect("runs").len(),
        lines(&SMALL).expect("runs").len()
    );
}

/// The shards' lines, together, are the whole sweep's, bit for bit.
#[test]
fn shards_split_the_points() {
    let whole = lines(&SMALL).expect("runs");
    let mut parts = Vec::new();
    for shard in ["0/2", "1/2"] {
        let args: Vec<&str> = SMALL.iter().copied().chain(["--shard", shard]).collect();
        parts.push(lines(&args).expect("runs"));
    }
    assert_eq!(parts[0].len(), 2);
    assert_eq!(parts[1].len(), 1);
    let point = |line: &String| {
        let v: Value = serde_json::from_str(line).expect("JSON");
        v["sweep"]["point"].as_u64().expect("an index")
    };
    let mut merged: Vec<String> = parts.concat();
    merged.sort_by_key(point);
    assert_eq!(merged, whole);
    // More shards than points: the extra shards run nothing, and say so (a job array sized
    // for a longer sweep).
    let args: Vec<&str> = SMALL.iter().copied().chain(["--shard", "5/8"]).collect();
    assert!(lines(&args).expect("runs").is_empty());
    let cli: Vec<&str> = ["mc", "sweep"].into_iter().chain(args).collect();
    let out = common::hcs(&cli);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && out.stdout.is_empty(), "{stderr}");
    assert!(
        stderr.starts_with("warning: --shard 5/8: none of the 3 points")
            && stderr.lines().count() == 1,
        "{stderr}"
    );
}

/// Bad input: code 2, one line naming the flag, and no point run.
#[test]
fn bad_ranges_are_refused_before_any_point_runs() {
    for (range, words) in [
        ("0.5:1.5", "START:STOP:COUNT"),
        ("0.5:1.5:0", "COUNT"),
        ("0.5:1.5:10001", "COUNT"),
        ("x:1.5:3", "START"),
        ("0.5:inf:3", "STOP"),
        ("1:2:1", "COUNT = 1"),
        ("-1:1:3", "xi"),
        // COUNT is a count like any other: exact exponent notation only, no `_`.
        ("0.5:1.5:2.5", "COUNT must be a whole number in [1, 10000]"),
        ("0.5:1.5:1_0", "COUNT must be a whole number in [1, 10000]"),
        ("0.5:1.5:1e-1", "COUNT must be a whole number in [1, 10000]"),
    ] {
        let err = lines(&with_xi(range)).expect_err(range);
        assert_eq!(err.code, 2, "{range}");
        assert!(
            err.message.contains("--xi") && err.message.contains(words),
            "{range}: {}",
            err.message
        );
        assert!(!err.message.contains('\n'));
    }
    // An end of the range outside ξ*'s domain stops the sweep before the first point runs.
    let err = lines(&with_xi("0:2e6:3")).expect_err("ξ* = 2e6 is out of range");
    assert!(err.message.contains("STOP must be"), "{}", err.message);
}

/// Each "not stationary" warning of a sweep names its point: a window too short to relax
/// leaves the points ξ* = 0.5 and 1 drifting (with the default seed), and their warnings say so.
#[test]
fn a_sweep_warning_names_its_point() {
    let out = common::hcs(&[
        "mc",
        "sweep",
        "--xi",
        "0.5:1.5:3",
        "--h",
        "0.05",
        "--particles",
        "200",
        "--blocks",
        "4",
        "--s-max",
        "5",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let named: Vec<&str> = stderr
        .lines()
        .map(|w| {
            assert!(w.starts_with("warning: not stationary: "), "{w}");
            w.rsplit_once(" (at the point ξ* = ")
                .and_then(|(_, xi)| xi.strip_suffix(')'))
                .unwrap_or_else(|| panic!("names no point: {w}"))
        })
        .collect();
    assert_eq!(named, ["0.5", "1"], "{stderr}");
}

#[test]
fn every_number_and_count_flag_says_its_range_for_a_bad_text_as_for_a_value_out_of_it() {
    let base = ["mc", "sweep", "--xi", "0:1:3", "--h", "0.1"];
    common::assert_ranges(&base, &common::MC_RUN_FLAGS);
    common::assert_one_range(&["mc", "sweep", "--xi", "0:1:3"], "--h", &["x"], Some("0"));
}

#[test]
fn a_range_with_spaces_is_refused_as_any_number_with_spaces() {
    for range in [
        "0.5:1.5: 3",
        " 0.5:1.5:3",
        "0.5 :1.5:3",
        "0.5:1.5:3 ",
        "0.5:\t1.5:3",
    ] {
        let stderr = common::usage_error(&["mc", "sweep", "--xi", range, "--h", "0.1"]);
        assert!(
            stderr.contains("--xi: expected START:STOP:COUNT such as 0.5:1.5:11, without spaces"),
            "{range:?}: {stderr}"
        );
    }
}

/// START and STOP are values of ξ*: one that is no number, or is outside ξ*'s domain, is refused
/// with that domain, before any point is checked.
#[test]
fn a_range_end_outside_the_domain_of_xi_says_the_domain() {
    for (range, end) in [
        ("a:1:3", "START"),
        ("0:nan:3", "STOP"),
        ("2e6:1:3", "START"),
        ("0:-1:2", "STOP"),
    ] {
        let stderr = common::usage_error(&["mc", "sweep", "--xi", range, "--h", "0.1"]);
        assert!(
            stderr.contains(&format!("--xi: {end} must be a finite number in [0, 1e6]")),
            "{range}: {stderr}"
        );
    }
}

/// A sweep ends at the first line its output no longer takes (`| head -1`): no point after it
/// is run.
#[test]
fn a_sweep_ends_when_its_reader_is_gone() {
    let mut emitted = 0;
    sweep(&sweep_args(&SMALL), |_| {
        emitted += 1;
        Ok(ControlFlow::Break(()))
    })
    .expect("a closed output is not an error");
    assert_eq!(emitted, 1);
}
