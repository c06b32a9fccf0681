//! `hcs eval`: the maximum-entropy theory, the relaxation and the diffusion at one parameter
//! point, as one JSON object. The keys are a stable contract (README, "hcs eval").

use crate::args::{ParamArgs, check};
use crate::error::Error;
use crate::real::message;
use clap::Args;
use hcs_model::params::Resolved;
use hcs_model::{diffusion, maxent, relaxation};
use serde::Serialize;

/// The range of `--phi0`.
const PHI0: &str = "a finite number ≥ 0";

/// The range of `--s`.
const TIMES: &str = "a list of finite numbers ≥ 0";

/// Arguments of `hcs eval`.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    #[command(flatten)]
    pub(crate) params: ParamArgs,
    /// Initial order parameter φ0 ≥ 0 of the relaxation (1: the impurity starts with the
    /// fluid's mean square velocity).
    #[arg(
        long,
        value_name = "P",
        default_value_t = 1.0,
        allow_negative_numbers = true,
        value_parser = crate::args::number_in(PHI0)
    )]
    pub(crate) phi0: f64,
    /// Times s ≥ 0 at which to report the trajectory, comma-separated: the paper's dimensionless
    /// time, ds = ν_c dt (2.5), not a collision count.
    #[arg(
        long,
        value_name = "S1,S2,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        value_parser = crate::args::number_in(TIMES)
    )]
    pub(crate) s: Vec<f64>,
    #[command(flatten)]
    pub(crate) budget: crate::budget::Budget,
}

/// The JSON object printed by `hcs eval`.
#[derive(Debug, Serialize)]
pub(crate) struct Evaluation {
    pub(crate) xi: f64,
    pub(crate) h: f64,
    /// By ξ* alone: normal (ξ* < 1), critical (ξ* = 1), ordered (ξ* > 1) ([`maxent::Phase`]).
    pub(crate) phase: maxent::Phase,
    /// δ = (ξ*−1)/√h, the distance from ξ* = 1 in units of the critical domain's width; ±∞ at
    /// h = 0, undefined at the critical point itself.
    #[serde(serialize_with = "crate::real::json")]
    pub(crate) delta: f64,
    /// |δ| ≤ 1 at h ≤ 10⁻² ([`maxent::in_critical_domain`]).
    pub(crate) critical_domain: bool,
    pub(crate) phi_s: f64,
    pub(crate) free_energy: f64,
    pub(crate) entropy: f64,
    #[serde(serialize_with = "crate::real::json")]
    pub(crate) susceptibility: f64,
    pub(crate) expansion_coefficient: Option<f64>,
    pub(crate) heat_capacity: f64,
    #[serde(serialize_with = "crate::real::json")]
    pub(crate) tau: f64,
    pub(crate) omega_d: f64,
    #[serde(serialize_with = "crate::real::json")]
    pub(crate) diffusion: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) alpha: Option<f64>,
    /// m0/m: `"inf"` at h = 0.
    #[serde(
        skip_serializing_if = "Option::is_none",
        serialize_with = "crate::real::json_opt"
    )]
    pub(crate) mass_ratio: Option<f64>,
    /// ε0/ε: at h = 0 the limit h → 0, `"inf"` for ξ* ≥ 1.
    #[serde(
        skip_serializing_if = "Option::is_none",
        serialize_with = "crate::real::json_opt"
    )]
    pub(crate) energy_ratio: Option<f64>,
    /// With `--s`: the relaxation and the diffusion at each time, in the order given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) trajectory: Option<Vec<TrajectoryPoint>>,
}

/// One time of the trajectory: φ(s), Δφ = φ − φ_s, ΔΦ (2.24b), MSD(s) (4.11), D*(s) (4.6).
#[derive(Debug, Serialize)]
pub(crate) struct TrajectoryPoint {
    pub(crate) s: f64,
    pub(crate) phi: f64,
    pub(crate) delta_phi: f64,
    pub(crate) delta_free_energy: f64,
    pub(crate) msd: f64,
    pub(crate) diffusion_s: f64,
}

/// Evaluates the model at the given arguments.
///
/// # Errors
/// A usage [`Error`] naming the first bad parameter.
pub(crate) fn evaluate(args: &EvalArgs) -> Result<Evaluation, Error> {
    let resolved = args.params.resolve()?;
    check("phi0", PHI0, args.phi0, |p| p >= 0.0)?;
    for &s in &args.s {
        check("s", TIMES, s, |s| s >= 0.0)?;
    }
    args.budget
        .check(
            "--s",
            crate::budget::json_rows(args.s.len() as f64, 6.0, 56.0),
        )
        .map_err(Error::usage)?;
    let st = maxent::stationary(resolved.params);
    let omega = diffusion::omega_d(&st);
    let energy_ratio = resolved
        .mass_ratio
        .map(|m| st.energy_ratio(m, resolved.collision.alpha0));
    overflow_check(args, &resolved, &st, omega, energy_ratio)?;
    for &s in &args.s {
        if !diffusion::msd(omega, s).is_finite() {
            return Err(Error::usage(format!(
                "--s: MSD(s) exceeds the largest double at s = {} (ω_D = {}); s ≤ 1e154 always \
                 keeps it finite (MSD ≤ s²)",
                message(s),
                message(omega)
            )));
        }
    }
    Ok(Evaluation {
        xi: st.xi,
        h: st.h,
        phase: st.phase(),
        delta: maxent::delta(st.xi, st.h),
        critical_domain: st.critical_domain(),
        phi_s: st.phi,
        free_energy: st.free_energy(),
        entropy: st.entropy(),
        susceptibility: st.susceptibility(),
        expansion_coefficient: st.expansion_coefficient(),
        heat_capacity: st.heat_capacity(),
        tau: st.tau(),
        omega_d: omega,
        diffusion: diffusion::diffusion(omega).unwrap_or(f64::INFINITY),
        alpha: resolved.alpha,
        mass_ratio: resolved.mass_ratio,
        energy_ratio,
        trajectory: (!args.s.is_empty()).then(|| {
            relaxation::trajectory(&st, args.phi0, &args.s)
                .into_iter()
                .map(|p| TrajectoryPoint {
                    s: p.s,
                    phi: p.phi,
                    delta_phi: p.delta_phi,
                    delta_free_energy: p.delta_free_energy,
                    msd: diffusion::msd(omega, p.s),
                    diffusion_s: diffusion::diffusion_s(omega, p.s),
                })
                .collect()
        }),
    })
}

/// Refuses a tiny h > 0 (or a huge m0/m) at which a number that is finite in exact arithmetic
/// exceeds the largest double: m0/m = (1+α0)/(2h) − 1, ε0/ε = (m0/m) φ_s or D* = 1/(3ω_D)
/// (ω_D = ½h(1+φ_s)^{3/2}/φ_s ≥ h/2, 4.8). h ≥ 1e-290 keeps all three finite at every ξ*
/// (m0/m < 1e290, φ_s ≤ 1.6·10¹², D* ≤ 2/(3h)); h = 0 is the limit, where they are absent or
/// infinite (null).
///
/// # Errors
/// A usage [`Error`] naming `--mass-ratio` when it was given, else `--h`.
fn overflow_check(
    args: &EvalArgs,
    resolved: &Resolved,
    st: &maxent::Stationary,
    omega: f64,
    energy_ratio: Option<f64>,
) -> Result<(), Error> {
    let h = st.h;
    let half = 0.5 * (1.0 + resolved.collision.alpha0);
    // m0/m is derivable for 0 < h < (1+α0)/2, and `Resolved` leaves it out only where it is
    // not finite.
    let overflow = if h > 0.0 && h < half && resolved.mass_ratio.is_none() {
        Some("m0/m = (1+α0)/(2h) − 1")
    } else if h > 0.0 && energy_ratio.is_some_and(|e| !e.is_finite()) {
        Some("ε0/ε = (m0/m) φ̄_s")
    } else if omega > 0.0 && diffusion::diffusion(omega).is_some_and(|d| !d.is_finite()) {
        Some("D* = 1/(3ω_D)")
    } else {
        None
    };
    let Some(what) = overflow else {
        return Ok(());
    };
    let (flag, safe) = if args.params.mass_ratio.is_some() {
        ("mass-ratio", "m0/m ≤ 1e290")
    } else {
        ("h", "h ≥ 1e-290, or h = 0 for the limit,")
    };
    Err(Error::usage(format!(
        "--{flag}: {what} exceeds the largest double at h = {}, ξ* = {}; {safe} keeps every \
         output finite",
        message(h),
        message(st.xi)
    )))
}
