//! `hcs eval`: the maximum-entropy theory, the relaxation and the diffusion at one parameter
//! point, as one JSON object. The keys are a stable contract (README, "hcs eval").

use crate::args::{ParamArgs, UsageError, check, finite};
use clap::Args;
use hcs_model::{diffusion, maxent, relaxation};
use serde::Serialize;

/// Arguments of `hcs eval`.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Initial order parameter φ0 ≥ 0 of the relaxation (1: the impurity starts with the
    /// fluid's mean square velocity).
    #[arg(
        long,
        value_name = "P",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub phi0: f64,
    /// Times s ≥ 0 (in collisions) at which to report the trajectory, comma-separated.
    #[arg(
        long,
        value_name = "S1,S2,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub s: Vec<f64>,
}

/// The JSON object printed by `hcs eval`.
#[derive(Debug, Serialize)]
pub struct Evaluation {
    pub xi: f64,
    pub h: f64,
    pub phase: maxent::Phase,
    pub phi_s: f64,
    pub free_energy: f64,
    pub entropy: f64,
    pub susceptibility: Option<f64>,
    pub expansion_coefficient: Option<f64>,
    pub heat_capacity: f64,
    pub tau: Option<f64>,
    pub omega_d: f64,
    pub diffusion: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_ratio: Option<f64>,
    /// With `--s`: the relaxation and the diffusion at each time, in the order given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<Vec<TrajectoryPoint>>,
}

/// One time of the trajectory: φ(s), Δφ = φ − φ_s, ΔΦ (2.24b), MSD(s) (4.11), D*(s) (4.6).
#[derive(Debug, Serialize)]
pub struct TrajectoryPoint {
    pub s: f64,
    pub phi: f64,
    pub delta_phi: f64,
    pub delta_free_energy: f64,
    pub msd: f64,
    pub diffusion_s: f64,
}

/// Evaluates the model at the given arguments.
///
/// # Errors
/// A [`UsageError`] naming the first bad parameter.
pub fn evaluate(args: &EvalArgs) -> Result<Evaluation, UsageError> {
    let resolved = args.params.resolve()?;
    check("phi0", "a finite number ≥ 0", args.phi0, |p| p >= 0.0)?;
    for &s in &args.s {
        check("s", "a list of finite numbers ≥ 0", s, |s| s >= 0.0)?;
    }
    let st = maxent::stationary(resolved.params);
    let omega = diffusion::omega_d(&st);
    Ok(Evaluation {
        xi: st.xi,
        h: st.h,
        phase: st.phase(),
        phi_s: st.phi,
        free_energy: st.free_energy(),
        entropy: st.entropy(),
        susceptibility: finite(st.susceptibility()),
        expansion_coefficient: st.expansion_coefficient(),
        heat_capacity: st.heat_capacity(),
        tau: finite(st.tau()),
        omega_d: omega,
        diffusion: diffusion::diffusion(omega),
        alpha: resolved.alpha,
        mass_ratio: resolved.mass_ratio,
        energy_ratio: resolved.mass_ratio.map(|m| st.energy_ratio(m)),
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
