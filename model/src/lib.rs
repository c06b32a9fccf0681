//! `hcs-model`: the physics and numerics of a heavy impurity in a granular fluid in its
//! homogeneous cooling state (A. Santos and J. W. Dufty, "Nonequilibrium phase transition for a
//! heavy particle in a granular fluid"). Equation numbers in the docs are the paper's unless
//! marked DLMF.
//!
//! This crate is the single source of truth for every chart, command, benchmark and test of
//! `hcs`. It has no terminal code.
//!
//! - [`params`]: validated ξ*, h and the physical inputs that map onto them (2.3, 2.6).
//! - [`quadrature`]: the shared Gauss–Legendre rule.
//! - [`maxent`]: the maximum-entropy theory: φ_s, free energies, response functions (Sec. II).
//! - [`relaxation`]: φ(s) from any φ0, Δφ(s) and the Lyapunov decay ΔΦ(s) (2.7, 2.24, 2.24b).
//! - [`ode`]: the scalar Dormand–Prince 5(4) integrator with exact output times.
//! - [`diffusion`]: ω_D, D*, D*(s) and the mean square displacement (Sec. IV).
//! - [`kinetic`]: friction and noise of the maximum-entropy fluid (App. B).
//! - [`deterministic`]: the deterministic limit φ̄_0s(ξ*) of the kinetic theory (3.10).
//! - [`critical`]: the critical domain: η̄_s(δ), Δη_s(δ), P*_s(x) and φ̄_s ≈ √h η̄_s (Sec. V.C).
//! - [`erf`]: erf and erfc to about one ulp (fdlibm's rational approximations).
//! - [`fokker_planck`]: the Fokker–Planck equation (3.4): stationary state, spectrum, evolution.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod critical;
pub mod deterministic;
pub mod diffusion;
pub mod erf;
pub mod fokker_planck;
pub mod kinetic;
pub mod maxent;
pub mod ode;
pub mod params;
pub mod quadrature;
pub mod relaxation;

pub use params::{Collision, Inputs, ParamError, Params, Resolved};
