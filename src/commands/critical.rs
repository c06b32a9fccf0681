//! `hcs critical`: the critical domain of the kinetic theory (Sec. V.C) as JSON — the scaled
//! order parameter η̄_s(δ) (n1–n4), the width Δη_s(δ) (n6) and, with `--x`, the normalised
//! stationary distribution P*_s(x) (eq. "new", n13), at a list of δ = (ξ*−1)/√h.
//!
//! δ may be ±∞ (written `inf`, `-inf`), the limits (n7, n7.2, n13); an infinite number in the
//! output (δ itself, η̄_s(+∞), P*_s(1) at δ = +∞, a Dirac peak) follows [`crate::real`].

use crate::args::check;
use crate::budget::json_rows;
use crate::error::Error;
use crate::real::Real;
use crate::real::message;
use clap::Args;
use hcs_model::critical;
use serde::Serialize;

/// The largest finite δ: η̄_s ≈ δ/γ*′(0) = δ/0.3 (n7) and P*_s(1) ≈ 0.89 δ stay finite up to
/// here; +∞ itself is the limit (n7, n13), written "inf".
const DELTA_MAX: f64 = 1e307;

/// The range of `--delta`: at most [`DELTA_MAX`], or ±∞.
const DELTA: &str = "a list of numbers ≤ 1e307 or ±inf (η̄_s ≈ δ/γ*′(0) = δ/0.3 exceeds the \
                     largest double from δ ≈ 5.4e307)";

/// The range of `--x`.
const X: &str = "a list of finite numbers ≥ 0";

/// Arguments of `hcs critical`.
#[derive(Debug, Clone, Args)]
pub struct CriticalArgs {
    /// Scaled control parameters δ = (ξ*−1)/√h ≤ 1e307, comma-separated; inf and -inf allowed.
    #[arg(
        long,
        value_name = "D1,D2,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        required = true,
        value_parser = crate::args::number_in(DELTA)
    )]
    pub(crate) delta: Vec<f64>,
    /// Points x ≥ 0 (x = φ/φ̄_s) at which to give P*_s(x), comma-separated.
    #[arg(
        long,
        value_name = "X1,X2,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        value_parser = crate::args::number_in(X)
    )]
    pub(crate) x: Vec<f64>,
    #[command(flatten)]
    pub(crate) budget: crate::budget::Budget,
}

/// P*_s at one x.
#[derive(Debug, Serialize)]
pub(crate) struct PStar {
    pub(crate) x: f64,
    pub(crate) p: Real,
}

/// One δ of `hcs critical`.
#[derive(Debug, Serialize)]
pub(crate) struct CriticalPoint {
    pub(crate) delta: Real,
    pub(crate) eta_s: Real,
    pub(crate) width: Real,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) pstar: Option<Vec<PStar>>,
}

/// Evaluates `hcs critical`.
///
/// # Errors
/// A usage [`Error`] naming `--delta` (NaN, or finite above 1e307) or `--x` (negative, NaN or
/// infinite).
pub(crate) fn evaluate(args: &CriticalArgs) -> Result<Vec<CriticalPoint>, Error> {
    if let Some(&bad) = args
        .delta
        .iter()
        .find(|&&d| d.is_nan() || (d.is_finite() && d > DELTA_MAX))
    {
        return Err(Error::usage(format!(
            "--delta must be {DELTA}, got {}",
            message(bad)
        )));
    }
    for &x in &args.x {
        check("x", X, x, |x| x >= 0.0)?;
    }
    let (nd, nx) = (args.delta.len() as f64, args.x.len() as f64);
    args.budget
        .check(
            "--delta × --x",
            json_rows(nd, 4.0, 40.0) + json_rows(nd * nx, 2.0, 40.0),
        )
        .map_err(Error::usage)?;
    Ok(args
        .delta
        .iter()
        .map(|&delta| CriticalPoint {
            delta: Real(delta),
            eta_s: Real(critical::eta_s(delta)),
            width: Real(critical::width(delta)),
            pstar: (!args.x.is_empty()).then(|| {
                args.x
                    .iter()
                    .map(|&x| PStar {
                        x,
                        p: Real(critical::p_star(delta, x)),
                    })
                    .collect()
            }),
        })
        .collect())
}
