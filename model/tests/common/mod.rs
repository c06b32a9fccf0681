//! Helpers shared by the model's integration tests: the reference tables under
//! `assets/reference/` (made by the scripts there with mpmath at ≥ 50 digits) and error measures.
#![allow(dead_code)]

use serde_json::Value;

/// The table `assets/reference/<name>.json`.
pub fn table(name: &str) -> Value {
    let path = format!(
        "{}/../assets/reference/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The rows of a table.
pub fn cases(name: &str) -> Vec<Value> {
    table(name)["cases"]
        .as_array()
        .expect("a `cases` array")
        .clone()
}

/// A number stored as a decimal string (or a JSON number): "inf" and "-inf" allowed.
pub fn num(v: &Value) -> f64 {
    match v {
        Value::String(s) => s.parse().unwrap_or_else(|_| panic!("not a number: {s}")),
        Value::Number(n) => n.as_f64().expect("an f64"),
        other => panic!("not a number: {other}"),
    }
}

/// |got − want| / |want|, with 0 when both are equal (zeros and infinities included).
pub fn rel_err(got: f64, want: f64) -> f64 {
    if got == want {
        0.0
    } else {
        ((got - want) / want).abs()
    }
}
