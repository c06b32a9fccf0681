//! Real numbers in every output of the program — the JSON of each command, the CSV and text
//! tables of the exported data — written one way:
//!
//! | value | JSON | CSV, text |
//! |---|---|---|
//! | finite x | the shortest decimal that reads back as x | the same |
//! | +∞, −∞ (a divergence or a limit: χ and τ* at the critical point, δ at h = 0) | `"inf"`, `"-inf"` | `inf`, `-inf` |
//! | undefined (a break in a curve, α_h at the critical point) | `null` | empty |
//!
//! JSON has no infinities and serde_json writes every non-finite double as `null`, which would
//! make an infinite value and an undefined one look the same; a field that may be infinite is
//! therefore serialized through [`Real`] or [`json`].

use serde::{Serialize, Serializer};

/// A double serialized by the convention above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real(pub f64);

impl Serialize for Real {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_none()
        } else {
            s.serialize_str(if x > 0.0 { "inf" } else { "-inf" })
        }
    }
}

/// A double as the CSV and text tables write it.
pub fn text(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

/// `#[serde(serialize_with = "crate::real::json")]` for a field that may be infinite.
pub fn json<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    Real(*x).serialize(s)
}

/// The same for an optional field (`None`: `null`; usually skipped with
/// `skip_serializing_if = "Option::is_none"`).
pub fn json_opt<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    x.map(Real).serialize(s)
}

/// The same for (x, y) points.
pub fn json_points<S: Serializer>(points: &[[f64; 2]], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(points.iter().map(|&[x, y]| [Real(x), Real(y)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn written(x: f64) -> String {
        serde_json::to_string(&Real(x)).unwrap()
    }

    #[test]
    fn infinite_and_undefined_stay_apart() {
        assert_eq!(written(f64::INFINITY), "\"inf\"");
        assert_eq!(written(f64::NEG_INFINITY), "\"-inf\"");
        assert_eq!(written(f64::NAN), "null");
        assert_eq!(written(0.1), "0.1");
        assert_eq!(text(f64::INFINITY), "inf");
        assert_eq!(text(f64::NAN), "");
        assert_eq!(text(-0.0), "-0.0");
    }

    #[test]
    fn finite_values_round_trip() {
        for x in [0.1, 1.0 / 3.0, 1e-300, f64::MAX, -2.5e-8] {
            assert_eq!(written(x).parse::<f64>().unwrap(), x);
            assert_eq!(text(x).parse::<f64>().unwrap(), x);
        }
    }
}
