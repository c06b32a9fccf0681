//! Command-line arguments shared by several commands, and how their errors read.

use crate::error::Error;
use crate::real::message;
use clap::Args;
use hcs_model::params::{
    H_DOMAIN, Inputs, POSITIVE, ParamError, RESTITUTION_DOMAIN, Resolved, XI_DOMAIN,
};

/// The model parameters, in any of the ways the paper allows: ξ* or α; h or m0/m.
#[derive(Debug, Clone, Default, Args)]
pub(crate) struct ParamArgs {
    /// Control parameter ξ* ∈ [0, 1e6]: fluid cooling rate over impurity collision rate.
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = number_in(XI_DOMAIN.allowed))]
    pub(crate) xi: Option<f64>,
    /// Field h ∈ [0, 1): (1+α0)/2 · m/(m+m0).
    #[arg(long, value_name = "H", allow_negative_numbers = true, value_parser = number_in(H_DOMAIN.allowed))]
    pub(crate) h: Option<f64>,
    /// Fluid restitution α ∈ [0, 1], in place of --xi: ξ* = κ(1−α²)/(4√2 h).
    #[arg(long, value_name = "A", allow_negative_numbers = true, value_parser = number_in(RESTITUTION_DOMAIN.allowed))]
    pub(crate) alpha: Option<f64>,
    /// Mass ratio m0/m > 0, in place of --h.
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = number_in(POSITIVE))]
    pub(crate) mass_ratio: Option<f64>,
    /// Impurity restitution α0 ∈ [0, 1] (default 1).
    #[arg(long, value_name = "A0", allow_negative_numbers = true, value_parser = number_in(RESTITUTION_DOMAIN.allowed))]
    pub(crate) alpha0: Option<f64>,
    /// Diameter ratio σ0/σ > 0 (default 1).
    #[arg(long, value_name = "R", allow_negative_numbers = true, value_parser = number_in(POSITIVE))]
    pub(crate) sigma_ratio: Option<f64>,
    /// Fluid–fluid contact value g > 0 (default 1).
    #[arg(long, value_name = "G", allow_negative_numbers = true, value_parser = number_in(POSITIVE))]
    pub(crate) g: Option<f64>,
    /// Fluid–impurity contact value g0 > 0 (default 1).
    #[arg(long, value_name = "G0", allow_negative_numbers = true, value_parser = number_in(POSITIVE))]
    pub(crate) g0: Option<f64>,
}

impl ParamArgs {
    /// The model's view of these arguments.
    pub(crate) fn inputs(&self) -> Inputs {
        Inputs {
            xi: self.xi,
            h: self.h,
            alpha: self.alpha,
            mass_ratio: self.mass_ratio,
            alpha0: self.alpha0,
            sigma_ratio: self.sigma_ratio,
            g: self.g,
            g0: self.g0,
        }
    }

    /// Validates and resolves the parameters.
    ///
    /// # Errors
    /// A usage [`Error`] naming the flag and its allowed range.
    pub(crate) fn resolve(&self) -> Result<Resolved, Error> {
        Ok(self.inputs().resolve()?)
    }
}

/// The parser of every floating-point flag: Rust's `f64` syntax (`0.5`, `-1e-3`, `inf`, `nan`),
/// and a nonzero literal that reads as 0 (below half the smallest subnormal, 5e-324, such as
/// `1e-400`) is refused instead of silently becoming 0, a different regime for h or ξ*.
///
/// # Errors
/// The reason, for clap to print after `invalid value '…' for '--flag <X>'`.
pub(crate) fn number(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .parse()
        .map_err(|_| "not a number (such as 0.5, -1e-3, inf)".to_string())?;
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    if x == 0.0 && mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
        return Err(format!(
            "nonzero, but below the smallest double ({}) in magnitude: it would read as 0",
            message(f64::from_bits(1))
        ));
    }
    Ok(x)
}

/// The parser of a floating-point flag whose range is `allowed` (in the words of a
/// [`ParamError`], "a finite number in [0, 1e6]"): [`number`], with a text that is not a number
/// refused with that range too. The range itself is checked where the value is used (a
/// [`ParamError`]), so that a number out of it reads the same from any interface.
pub(crate) fn number_in(
    allowed: &'static str,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |text| number(text).map_err(|why| format!("{why}; it must be {allowed}"))
}

/// The parser of a count whose range is `allowed` (in the words of a [`ParamError`], "an
/// integer in [2, 10000]"): [`count`], with a text that is not such a count refused with that
/// range too. As for [`number_in`], the range itself is checked where the value is used.
pub(crate) fn count_of<T: TryFrom<u64> + 'static>(
    allowed: &'static str,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
    move |text| count(text).map_err(|why| format!("{why}; it must be {allowed}"))
}

/// The range of a seed: any `u64`.
pub(crate) const SEED: &str = "an integer in [0, 18446744073709551615]";

/// The range of `--max-events` (of `hcs md` and `hcs mc`).
pub(crate) const MAX_EVENTS: &str = "> 0 (inf for no limit)";

/// Checks `--max-events`, whose range is [`MAX_EVENTS`] (+∞ included).
///
/// # Errors
/// A usage [`Error`] "--max-events must be > 0 (inf for no limit), got {value}".
pub(crate) fn max_events(value: f64) -> Result<f64, Error> {
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::usage(format!(
            "--max-events must be {MAX_EVENTS}, got {}",
            message(value)
        )))
    }
}

/// The parser of a count that must lie in `[lo, hi]`: [`count`], with any failure (not a whole
/// number, out of range) read as "must be a whole number in [lo, hi] (`what`)" (clap quotes
/// the text before it).
///
/// # Errors
/// The reason, for clap to print after `invalid value '…' for '…'`.
pub(crate) fn count_in<T: TryFrom<u64>>(
    text: &str,
    lo: u64,
    hi: u64,
    what: &str,
) -> Result<T, String> {
    count::<u64>(text)
        .ok()
        .filter(|n| (lo..=hi).contains(n))
        .and_then(|n| T::try_from(n).ok())
        .ok_or_else(|| format!("must be a whole number in [{lo}, {hi}] ({what})"))
}

/// The parser of every count: a non-negative integer, written plainly (`20000000`) or in
/// exponent notation when the value is exactly an integer (`2e7`, `1.5e3`; not `1.5`, `1e-3`
/// or `2.5e0`). As for every other number ([`number`], Rust's own parsers), nothing else is
/// taken: no sign, no `_` separators, no spaces. The decimal is read exactly (no float
/// rounding), and a value beyond the flag's type is refused.
///
/// # Errors
/// The reason, for clap to print after `invalid value '…' for '--flag <N>'`.
pub(crate) fn count<T: TryFrom<u64>>(text: &str) -> Result<T, String> {
    let bad = || format!("not a whole number (such as 4000, 2e7 or 1.5e3), got {text:?}");
    let (mantissa, exponent) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (
            m,
            e.strip_prefix('+')
                .unwrap_or(e)
                .parse::<i64>()
                .map_err(|_| bad())?,
        ),
        None => (text, 0),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if whole.is_empty() && fraction.is_empty()
        || !whole
            .bytes()
            .chain(fraction.bytes())
            .all(|b| b.is_ascii_digit())
    {
        return Err(bad());
    }
    // digits · 10^(exponent − fraction length), exactly.
    let digits = format!("{whole}{fraction}");
    let digits = digits.trim_start_matches('0');
    let shift = exponent - fraction.len() as i64;
    let (digits, zeros) = if shift >= 0 {
        (digits, shift as u64)
    } else {
        let cut = (-shift) as usize;
        let dropped = digits.len().min(cut);
        let (keep, tail) = digits.split_at(digits.len() - dropped);
        if tail.bytes().any(|b| b != b'0') {
            return Err(format!(
                "{text:?} is not a whole number: a count must be an exact integer"
            ));
        }
        (keep, 0)
    };
    let too_big = || format!("{text:?} is too large for this count");
    let mut value: u64 = 0;
    for b in digits.bytes() {
        value = value
            .checked_mul(10)
            .and_then(|v| v.checked_add(u64::from(b - b'0')))
            .ok_or_else(too_big)?;
    }
    if value != 0 {
        for _ in 0..zeros {
            value = value.checked_mul(10).ok_or_else(too_big)?;
        }
    }
    T::try_from(value).map_err(|_| too_big())
}

/// The flag of a parameter the model names ([`ParamError::param`]: the field of
/// [`Inputs`], `mass_ratio`): `--mass-ratio`.
pub(crate) fn flag(name: &str) -> String {
    format!("--{}", name.replace('_', "-"))
}

/// The flags of the parameters `inputs` holds ([`flag`] of each field given), in the order of
/// [`ParamArgs`].
pub(crate) fn given(inputs: &Inputs) -> Vec<String> {
    let Inputs {
        xi,
        h,
        alpha,
        mass_ratio,
        alpha0,
        sigma_ratio,
        g,
        g0,
    } = inputs;
    [
        ("xi", xi),
        ("h", h),
        ("alpha", alpha),
        ("mass_ratio", mass_ratio),
        ("alpha0", alpha0),
        ("sigma_ratio", sigma_ratio),
        ("g", g),
        ("g0", g0),
    ]
    .into_iter()
    .filter(|(_, v)| v.is_some())
    .map(|(name, _)| flag(name))
    .collect()
}

/// A [`ParamError`] in the words of the command line: each parameter named by its [`flag`].
pub(crate) fn describe(e: &ParamError) -> String {
    match e {
        ParamError::OutOfRange {
            name,
            allowed,
            value,
        } => format!("{} must be {allowed}, got {}", flag(name), message(*value)),
        ParamError::CountOutOfRange {
            name,
            allowed,
            value,
        } => format!("{} must be {allowed}, got {value}", flag(name)),
        ParamError::Overdetermined { a, b } => format!(
            "{} and {} both determine the same quantity: give only one",
            flag(a),
            flag(b)
        ),
        ParamError::Missing { a, b } => format!("give {} or {}", flag(a), flag(b)),
        ParamError::OutOfRangeWith {
            name,
            allowed,
            value,
            by,
            by_value,
            why,
        } => format!(
            "{} must be {allowed} with {} {}, got {}: {why}",
            flag(name),
            flag(by),
            message(*by_value),
            message(*value)
        ),
        ParamError::Derived { from, reason, .. } => format!("{}: {reason}", flag(from)),
    }
}

/// Checks a named value against a range, for the command-specific numbers (times, φ0, …).
///
/// # Errors
/// A usage [`Error`] "--{name} must be {allowed}, got {value}" (the value in the form of
/// [`message`]).
pub(crate) fn check(
    name: &str,
    allowed: &str,
    value: f64,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, Error> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(Error::usage(format!(
            "--{name} must be {allowed}, got {}",
            message(value)
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_accept_exact_integers_in_any_notation() {
        assert_eq!(count::<u64>("2e7"), Ok(20_000_000));
        assert_eq!(count::<u64>("1.5e3"), Ok(1500));
        assert_eq!(count::<u64>("4000"), Ok(4000));
        assert_eq!(count::<u64>("1E+2"), Ok(100));
        assert_eq!(count::<u64>("0e5"), Ok(0));
        assert_eq!(count::<u64>("18446744073709551615"), Ok(u64::MAX));
        assert_eq!(count::<u64>("2.50e1"), Ok(25));
        for bad in [
            "1.5", "1e-3", "2.5e0", "-1", "", "e5", "1e", "1e30", "nan", "inf", "0x10", "1_000",
            " 100", "100 ", "+5", "1e 3",
        ] {
            assert!(count::<u64>(bad).is_err(), "{bad}");
        }
        assert!(count::<u8>("1e3").is_err());
        assert_eq!(count::<usize>("3.2e1"), Ok(32));
    }

    #[test]
    fn a_count_of_a_range_says_the_range_when_refused() {
        let blocks = count_of::<usize>("an integer in [2, 10000]");
        assert_eq!(blocks("32"), Ok(32));
        // Only the type's limit is checked here; the range is checked where it is used.
        assert_eq!(blocks("0"), Ok(0));
        for bad in ["1e30", "x", "1.5", " 3"] {
            let why = blocks(bad).unwrap_err();
            assert!(
                why.ends_with("; it must be an integer in [2, 10000]"),
                "{why}"
            );
            assert!(why.starts_with(&count::<usize>(bad).unwrap_err()), "{why}");
        }
    }

    #[test]
    fn the_seed_range_is_that_of_a_u64() {
        assert_eq!(SEED, format!("an integer in [0, {}]", u64::MAX));
        assert_eq!(count_of::<u64>(SEED)("18446744073709551615"), Ok(u64::MAX));
    }

    #[test]
    fn max_events_takes_any_positive_number_and_infinity() {
        assert_eq!(max_events(1.0).ok(), Some(1.0));
        assert_eq!(max_events(f64::INFINITY).ok(), Some(f64::INFINITY));
        for bad in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
            assert!(max_events(bad).is_err(), "{bad}");
        }
    }
}
