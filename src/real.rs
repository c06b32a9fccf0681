//! Real numbers in every output of the program, each kind of output written one way: the data
//! (the JSON of each command, the CSV and text tables of the exported data) by the convention
//! below, and for people [`label`] (a parameter in a title or a legend), [`readout`] (a value
//! in a readout cell) and [`message`] (a value in an error message, exact).
//!
//! The data:
//!
//! | value | JSON | CSV, text |
//! |---|---|---|
//! | finite x | the shortest decimal that reads back as x | the same |
//! | +∞, −∞ (a divergence or a limit: χ and τ* at the critical point, δ at h = 0, ξ0* at φ = 0 for h > 0) | `"inf"`, `"-inf"` | `inf`, `-inf` |
//! | undefined (α_h at the critical point) | `null` | empty |
//!
//! A curve breaks at a value of either of the last two kinds, and its data keep which.
//!
//! JSON has no infinities and serde_json writes every non-finite double as `null`, which would
//! make an infinite value and an undefined one look the same; a field that may be infinite is
//! therefore serialized through [`Real`] or [`json`].

use serde::{Serialize, Serializer};

/// A double serialized by the convention above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Real(pub f64);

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

/// A double as the CSV and text tables write it: the shortest decimal that reads back as `x`
/// (Rust's `{:?}`: `1.0`, `1e-7`), `inf`, `-inf`, empty for undefined.
pub fn text(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

/// A value in an error message: the shortest decimal that reads back as `x`, in exponent form
/// outside [10⁻⁴, 10¹⁶) (`0.5`, `1e308`, `-5e-324`). The model's own messages use it too, so it
/// lives there.
pub(crate) use hcs_model::params::show as message;

/// A parameter value for a label (a title, a legend, a file name): `0.9`, `1e-3` (at most four
/// decimals, exponent form outside [10⁻², 10⁴)), `-∞`, `undefined` for NaN, and `1 − 1e-6` for
/// a value just below 1 (h near 1), which four decimals would show as `1`.
pub(crate) fn label(x: f64) -> String {
    if x.is_nan() {
        return "undefined".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "∞".into() } else { "-∞".into() };
    }
    if x != 0.0 && (x.abs() < 1e-2 || x.abs() >= 1e4) {
        format!("{x:e}")
    } else if (0.9999..1.0).contains(&x) {
        // 1 − x to three digits (it carries the rounding of x): 1 − 0.999999 = 1.0000000000287557e-6.
        let gap = format!("{:.2e}", 1.0 - x);
        let (mantissa, exponent) = gap.split_once('e').unwrap_or((&gap, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("1 − {mantissa}e{exponent}")
    } else {
        let s = format!("{x:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.into() }
    }
}

/// The cells of a positive [`readout`] (one more for a minus sign, one more for an exponent
/// below −99).
pub(crate) const READOUT_CELLS: usize = 9;

/// A value in a readout cell: 4 significant digits (as rounded: −99.99999 is `-100.0`), exponent
/// form outside [10⁻³, 10⁵), in at most [`READOUT_CELLS`] cells; `infinity` (the glyph: `∞` or
/// `inf`) for ±∞, `-` for undefined.
pub(crate) fn readout(x: f64, infinity: &str) -> String {
    if x.is_infinite() {
        return if x > 0.0 {
            infinity.into()
        } else {
            format!("-{infinity}")
        };
    }
    if x.is_nan() {
        return "-".into();
    }
    // The magnitude after rounding to 4 significant digits, so that a value just below a power
    // of ten that rounds up to it is written as that power is (−99.99999: −100.0, not −100.00).
    let a = format!("{x:.3e}").parse::<f64>().unwrap_or(x).abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.3e}")
    }
}

/// `x` in exponent form with up to `decimals` mantissa decimals, fewer where the exponent needs
/// the room, in at most `cells` cells, so that the exponent is never cut: `1.00e-5`,
/// `1.0e-10`, `1e-305`.
pub(crate) fn exponent_in(x: f64, decimals: usize, cells: usize) -> String {
    (0..=decimals)
        .rev()
        .map(|d| format!("{x:.d$e}"))
        .find(|t| crate::term::cells(t) <= cells)
        .unwrap_or_else(|| format!("{x:.0e}"))
}

/// `text`, a parameter `x` as shown in at most `cells` cells, unless it reads 1 for an `x`
/// other than 1: then `x` by its distance from 1, `1−1e-9`, `1+1e-7` (`1-1e-9` without
/// `unicode`). At 1 each parameter has an edge that its text must not cross: h = 1 is outside
/// h's domain [0, 1), ξ* = 1 is the critical point, α = 1 elastic.
pub(crate) fn apart_from_one(x: f64, text: String, unicode: bool, cells: usize) -> String {
    if x == 1.0 || text.parse::<f64>() != Ok(1.0) {
        return text;
    }
    let side = match (x < 1.0, unicode) {
        (true, true) => "−",
        (true, false) => "-",
        (false, _) => "+",
    };
    format!("1{side}{}", exponent_in((x - 1.0).abs(), 1, cells - 2))
}

/// `#[serde(serialize_with = "crate::real::json")]` for a field that may be infinite.
pub(crate) fn json<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    Real(*x).serialize(s)
}

/// The same for an optional field (`None`: `null`; usually skipped with
/// `skip_serializing_if = "Option::is_none"`).
pub(crate) fn json_opt<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    x.map(Real).serialize(s)
}

/// The same for (x, y) points.
pub(crate) fn json_points<S: Serializer>(points: &[[f64; 2]], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(points.iter().map(|&[x, y]| [Real(x), Real(y)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn written(x: f64) -> String {
        serde_json::to_string(&Real(x)).unwrap()
    }

    /// Labels keep what tells values apart: exponents, and the distance to 1 near h = 1.
    #[test]
    fn labels_keep_what_tells_values_apart() {
        assert_eq!(label(0.9), "0.9");
        assert_eq!(label(1e-3), "1e-3");
        assert_eq!(label(f64::NEG_INFINITY), "-∞");
        assert_eq!(label(0.999999), "1 − 1e-6");
        assert_eq!(label(1.0 - 2.5e-5), "1 − 2.5e-5");
        assert_eq!(label(0.9998), "0.9998");
    }

    #[test]
    fn readouts_fit_nine_cells() {
        let values = [0.0, 1e-3, 0.012345, 1.0, 99999.0, 1e5, 1e-99, f64::MAX];
        for x in values.into_iter().chain([f64::INFINITY]) {
            assert!(
                crate::term::cells(&readout(x, "inf")) <= READOUT_CELLS,
                "{x}"
            );
            assert!(
                crate::term::cells(&readout(-x, "inf")) <= READOUT_CELLS + 1,
                "{x}"
            );
        }
        assert_eq!(readout(-1e-300, "inf"), "-1.000e-300");
        assert_eq!(readout(1.23456, "∞"), "1.235");
        // Rounding up to a power of ten gives that power's digits.
        for (x, shown) in [
            (-99.99999, "-100.0"),
            (0.999999, "1.000"),
            (9.9999, "10.00"),
            (0.00999999, "0.01000"),
            (99999.9, "1.000e5"),
            (0.000999999, "0.001000"),
            (99.94, "99.94"),
        ] {
            assert_eq!(readout(x, "∞"), shown, "{x}");
        }
        assert_eq!(readout(f64::NEG_INFINITY, "∞"), "-∞");
        assert_eq!(readout(f64::NAN, "∞"), "-");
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
