//! `hcs kinetic`: the kinetic theory (Sec. V, App. B) as JSON — the friction and noise functions
//! at a list of φ, or the stationary state at (ξ*, h): the deterministic limit φ̄_0s (3.10) and,
//! with `--h`, the Fokker–Planck stationary mean, width and relaxation rate (3.4), which need
//! h ∈ [[`fokker_planck::H_MIN`], 1).

use crate::args::check;
use crate::error::Error;
use clap::Args;
use hcs_model::fokker_planck::{self, FokkerPlanck};
use hcs_model::params::XI_DOMAIN;
use hcs_model::{deterministic, kinetic};
use serde::Serialize;

/// The largest `--phi`: γ*, γ*′, n1*, n2* and B are all finite up to here (B, which grows like
/// φ², is the first to exceed the largest double, from φ ≈ 8.2e153).
const PHI_MAX: f64 = 1e153;

/// The range of `--phi`: [0, [`PHI_MAX`]].
const PHI: &str =
    "a list of numbers in [0, 1e153] (B(φ) exceeds the largest double from φ ≈ 8.2e153)";

/// Arguments of `hcs kinetic`: either `--phi LIST`, or `--xi X [--h H]`.
#[derive(Debug, Clone, Args)]
pub struct KineticArgs {
    /// Values φ ∈ [0, 1e153] at which to evaluate γ*, γ*′, n1*, n2* and B (b6a–b6c, 3.15),
    /// comma-separated.
    #[arg(
        long,
        value_name = "P1,P2,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        conflicts_with = "xi",
        value_parser = crate::args::number_in(PHI)
    )]
    pub(crate) phi: Vec<f64>,
    #[command(flatten)]
    pub(crate) budget: crate::budget::Budget,
    /// Control parameter ξ* ∈ [0, 1e6]: report φ̄_0s(ξ*) (3.10).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = crate::args::number_in(XI_DOMAIN.allowed))]
    pub(crate) xi: Option<f64>,
    /// Field h ∈ [1e-7, 1) with --xi: add the Fokker–Planck stationary state there.
    #[arg(long, value_name = "H", allow_negative_numbers = true, value_parser = crate::args::number_in(fokker_planck::H_RANGE.allowed))]
    pub(crate) h: Option<f64>,
}

/// The stationary state of the kinetic theory at (ξ*, h): φ̄_0s, and with h the
/// Fokker–Planck stationary mean, width (infinite where ∫φ²P_s diverges, h ≥ 0.6) and relaxation
/// rate (the smallest nonzero eigenvalue, converged in the grid).
#[derive(Debug, Serialize)]
pub(crate) struct KineticState {
    pub(crate) xi: f64,
    pub(crate) phi_0s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) h: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) fp_phi_mean: Option<f64>,
    #[serde(
        skip_serializing_if = "Option::is_none",
        serialize_with = "crate::real::json_opt"
    )]
    pub(crate) fp_phi_width: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) fp_relaxation_rate: Option<f64>,
    /// Where the Fokker–Planck numbers hold (with them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) fp_validity: Option<Validity>,
}

/// The validity of the Fokker–Planck equation (3.4) at the requested h: a truncation after
/// the first order in h, within [`fokker_planck::MEAN_ACCURACY`] of the Monte Carlo up to
/// [`fokker_planck::H_VALID`].
#[derive(Debug, Serialize)]
pub(crate) struct Validity {
    /// What (3.4) is.
    pub(crate) approximation: &'static str,
    /// [`fokker_planck::H_VALID`].
    pub(crate) h_max: f64,
    /// The relative accuracy of the stationary mean up to `h_max`,
    /// [`fokker_planck::MEAN_ACCURACY`].
    pub(crate) mean_accuracy: f64,
    /// h ≤ `h_max`.
    pub(crate) within: bool,
}

/// What (3.4) is, in the output.
const APPROXIMATION: &str =
    "Kramers-Moyal expansion in h truncated at first order (3.4): O(h) relative error";

impl Validity {
    /// The validity at `h`.
    pub(crate) fn at(h: f64) -> Self {
        Self {
            approximation: APPROXIMATION,
            h_max: fokker_planck::H_VALID,
            mean_accuracy: fokker_planck::MEAN_ACCURACY,
            within: h <= fokker_planck::H_VALID,
        }
    }
}

impl KineticState {
    /// The warning for stderr when the Fokker–Planck numbers are given past
    /// [`fokker_planck::H_VALID`].
    pub(crate) fn warning(&self) -> Option<String> {
        let v = self.fp_validity.as_ref().filter(|v| !v.within)?;
        Some(format!(
            "h = {} is above {}: the Fokker-Planck equation (3.4) is first order in h, and its \
             stationary mean is within {} % of the Monte Carlo only up to h = {} (`hcs mc` \
             simulates without the truncation)",
            crate::real::text(self.h.unwrap_or(f64::NAN)),
            v.h_max,
            v.mean_accuracy * 100.0,
            v.h_max
        ))
    }
}

/// What `hcs kinetic` prints.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub(crate) enum KineticOutput {
    Functions(Vec<kinetic::KineticPoint>),
    State(KineticState),
}

/// Evaluates `hcs kinetic`.
///
/// # Errors
/// A usage [`Error`] naming the first bad value.
pub(crate) fn evaluate(args: &KineticArgs) -> Result<KineticOutput, Error> {
    if args.xi.is_none() && args.phi.is_empty() {
        return Err(Error::usage(
            "give --phi P1,P2,... (the functions at φ) or --xi X [--h H] (the stationary state)",
        ));
    }
    if let Some(xi) = args.xi {
        let xi = XI_DOMAIN.check("xi", xi)?;
        let h = args.h;
        let mut state = KineticState {
            xi,
            phi_0s: deterministic::phi_0s(xi),
            h,
            fp_phi_mean: None,
            fp_phi_width: None,
            fp_relaxation_rate: None,
            fp_validity: None,
        };
        // Every h given is the Fokker–Planck solver's, which refuses one outside its H_RANGE
        // (h = 0 included: the deterministic limit φ̄_0s is the answer without --h).
        if let Some(h) = h {
            let fp = FokkerPlanck::new(xi, h, fokker_planck::DEFAULT_CELLS)?;
            let stationary = fp.stationary();
            state.fp_phi_mean = Some(stationary.mean);
            state.fp_phi_width = Some(stationary.width);
            state.fp_relaxation_rate = Some(fokker_planck::relaxation_rate(xi, h)?);
            state.fp_validity = Some(Validity::at(h));
        }
        return Ok(KineticOutput::State(state));
    }
    if args.h.is_some() {
        return Err(Error::usage(
            "--h goes with --xi (the stationary state at ξ*, h)",
        ));
    }
    args.budget
        .check(
            "--phi",
            crate::budget::json_rows(args.phi.len() as f64, 7.0, 48.0),
        )
        .map_err(Error::usage)?;
    let points = args
        .phi
        .iter()
        .map(|&phi| {
            check("phi", PHI, phi, |p| (0.0..=PHI_MAX).contains(&p)).map(kinetic::KineticPoint::at)
        })
        .collect::<Result<_, _>>()?;
    Ok(KineticOutput::Functions(points))
}
