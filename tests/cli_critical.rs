//! The `hcs critical` contract: an array of {delta, eta_s, width[, pstar: [{x, p}]]} in the order
//! given, ±inf accepted as δ and written "inf"/"-inf" where a number is infinite; bad input →
//! exit code 2, one line on stderr, nothing on stdout.

mod common;

use common::{assert_usage_error, hcs};
use serde_json::Value;

#[test]
fn values_are_the_model_values_in_the_order_given() {
    let out = hcs(&["critical", "--delta", "2,-inf,-1e4,0,inf", "--x", "0,0.5,1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[1]["delta"], "-inf");
    assert_eq!(rows[4]["delta"], "inf");
    assert_eq!(rows[4]["eta_s"], "inf");
    for row in [&rows[0], &rows[2], &rows[3]] {
        let delta = row["delta"].as_f64().unwrap();
        let eta = row["eta_s"].as_f64().unwrap();
        assert_eq!(eta.to_bits(), hcs_model::critical::eta_s(delta).to_bits());
        let width = row["width"].as_f64().unwrap();
        assert_eq!(width.to_bits(), hcs_model::critical::width(delta).to_bits());
        let pstar = row["pstar"].as_array().unwrap();
        assert_eq!(pstar.len(), 3);
        let p = pstar[1]["p"].as_f64().unwrap();
        assert_eq!(
            p.to_bits(),
            hcs_model::critical::p_star(delta, 0.5).to_bits()
        );
    }
    assert!(
        hcs(&["critical", "--delta", "1"])
            .stdout
            .windows(5)
            .all(|w| w != b"pstar")
    );
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for (args, flag) in [
        (&["critical", "--delta", "nan"][..], "--delta"),
        (&["critical", "--delta", "1,x"], "--delta"),
        (&["critical"], "--delta"),
        (&["critical", "--delta", "1", "--x", "-1"], "--x"),
        (&["critical", "--delta", "1", "--x", "inf"], "--x"),
        // A missing δ list is reported as missing, not the next flag taken for it.
        (
            &["critical", "--delta", "--x", "1"],
            "a value is required for '--delta",
        ),
        // η̄_s ≈ δ/0.3 exceeds the largest double from δ ≈ 5.4e307: not written as "inf".
        (
            &["critical", "--delta", "1e308", "--x", "1"],
            "--delta must be a list of numbers ≤ 1e307",
        ),
    ] {
        assert_usage_error(args, flag);
    }
}

#[test]
fn every_number_flag_says_its_range_for_a_bad_text_as_for_a_value_out_of_it() {
    common::assert_one_range(&["critical"], "--delta", &["x", "1,x"], Some("nan"));
    common::assert_one_range(&["critical", "--delta", "1"], "--x", &["x"], Some("-1"));
}
