//! The Fokker–Planck equation (3.4) of the kinetic theory at finite h: stationary state,
//! relaxation rate and time evolution, by finite volumes on a log-spaced grid.
//!
//! # The equation
//!
//! (3.4) (= b9) reads ∂_s P = ∂_φ{φ[γ*(φ) − ξ*] − (1 − (2/3)∂_φ φ) h n1*(φ) + (4/5)∂_φ φ² h n2*(φ)} P,
//! the operators acting on everything to their right. Expanding the braces,
//! −(1 − (2/3)∂_φ φ)(h n1* P) = −h n1* P + ∂_φ[(2/3) h φ n1* P], so (3.4) is the conservation law
//!
//!   ∂_s P = ∂_φ[A P + ∂_φ(D P)],
//!   A(φ) = φ(γ*(φ) − ξ*) − h n1*(φ),  D(φ) = h[(2/3) φ n1*(φ) + (4/5) φ² n2*(φ)],
//!
//! with zero flux F = −(A P + (D P)′) at φ = 0 and φ = ∞ (checked against the paper: with
//! γ* = 1 and n1*, n2* at φ = 0 it reduces to (b25), whose stationary solution is (3.11); near
//! the critical point, in η = φ/√h, to (3.16)). Its stationary state has F = 0:
//! D P_s = C e^{−U}, U′ = A/D, so P_s ~ φ^{1/2} as φ → 0 (D ~ (2/3)h n1*(0) φ).
//!
//! # Numerics
//!
//! In x = ln φ everything is smooth and bounded: dU/dx = φA/D → −3/2 as φ → 0 and → 3(1 − h)/(4h)
//! as φ → ∞ (P_s has the power-law tail φ^{−3(1−h)/(4h)−5/2}). See [`grid`] for the cells, the
//! Scharfetter–Gummel flux (exact discrete stationary state, zero-flux boundaries), [`spectrum`]
//! for the relaxation rate, [`evolution`] for backward Euler and the Lyapunov functional.
//!
//! - Span: from the minimum of U outward until the stationary density (and, on the right,
//!   φ and φ² times it) has fallen by e^{−36} ([`grid`]): e.g. [1e−11, 42]·h/(1 − ξ*) in the
//!   normal phase (0.5, 1e−3), [3e−11, 21]·√h at the critical point (1, 1e−4), and
//!   [φ_0s − 7Δ, φ_0s + 12Δ], Δ = √(B(φ_0s) h), in the ordered phase (1.5, 1e−3).
//! - Stationary mean and width: sums over the sampled P_s (the midpoint rule in x, which
//!   converges faster than any power of 1/N for this smooth, decaying integrand); U between
//!   centres by 4-point Gauss–Legendre (order Δx⁸).
//! - Relaxation rate: λ1 of the discrete operator, second order in Δx (measured order 2.00);
//!   [`relaxation_rate`] extrapolates three grids (Romberg) to within 1e−9 of the continuum λ1.
//!
//! Written by hand (no crate does Scharfetter–Gummel finite volumes with a relatively accurate
//! tridiagonal eigenvalue): the whole solver is a few hundred lines.

pub mod evolution;
pub mod grid;
pub mod spectrum;

pub use evolution::{Initial, STEP, Snapshot};
pub use grid::Grid;

use crate::kinetic::KineticPoint;
use crate::params::{Domain, ParamError, Params};
use serde::Serialize;

/// Default number of cells: the stationary mean and width to ≤ 1e−13 relative (measured against
/// the mpmath table, every regime); the discrete λ1 is then within 4.3e−3 of its continuum value
/// (measured against the mpmath table; second order: use [`relaxation_rate`] for the converged
/// rate).
pub const DEFAULT_CELLS: usize = 400;
/// Fewest cells accepted.
pub const MIN_CELLS: usize = 8;

/// The coefficients of ∂_s P = ∂_φ[A P + ∂_φ(D P)] in the reduced form the solver uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// u = φ A(φ)/D(φ) = dU/dx, x = ln φ.
    pub drift: f64,
    /// κ = D(φ)/φ > 0.
    pub diffusion: f64,
}

/// A drift and a diffusion coefficient for the solver: any one-dimensional Fokker–Planck
/// equation ∂_s P = ∂_φ[A P + ∂_φ(D P)] on φ > 0 with D > 0, D/φ finite at 0, and a confining
/// drift (φA/D < 0 at small φ, > 0 at large φ).
pub trait Coefficients {
    /// (φA/D, D/φ) at φ > 0.
    fn reduced(&self, phi: f64) -> Reduced;
    /// Where the stationary state is expected (a starting point for the search of the minimum
    /// of U; any positive value works).
    fn scale(&self) -> f64 {
        1.0
    }
}

/// The coefficients of (3.4) for the maximum-entropy fluid (γ*, n1*, n2* of b6a–b6c):
/// u = [φ(γ* − ξ*) − h n1*]/(h[(2/3)n1* + (4/5)φ n2*]), κ = h[(2/3)n1* + (4/5)φ n2*], with
/// γ* − ξ* formed as (γ* − 1) + (1 − ξ*) (no cancellation near the critical point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxEntropy {
    xi: f64,
    h: f64,
}

impl Coefficients for MaxEntropy {
    fn reduced(&self, phi: f64) -> Reduced {
        let k = KineticPoint::at(phi);
        let excess = crate::kinetic::gamma_minus_one(phi) + (1.0 - self.xi);
        let noise = 2.0 / 3.0 * k.n1 + 0.8 * phi * k.n2;
        Reduced {
            drift: (phi * excess - self.h * k.n1) / (self.h * noise),
            diffusion: self.h * noise,
        }
    }

    fn scale(&self) -> f64 {
        let root = self.h.sqrt();
        if self.xi < 1.0 - root {
            self.h / (1.0 - self.xi)
        } else if self.xi > 1.0 + root {
            crate::deterministic::phi_0s(self.xi)
        } else {
            root
        }
    }
}

/// The discretised Fokker–Planck operator for one (ξ*, h) (or one set of [`Coefficients`]).
///
/// Construction evaluates the coefficients at ~5N points (most of the cost, for
/// [`MaxEntropy`]); every query after that is O(N).
#[derive(Debug, Clone)]
pub struct FokkerPlanck {
    discrete: grid::Discrete,
    /// ∫ φ² P_s dφ = ∞ (the max-entropy coefficients at h ≥ 0.6).
    infinite_variance: bool,
}

/// For h ≥ this the stationary state of (3.4) has an infinite variance: its tail
/// φ^{−3(1−h)/(4h)−5/2} makes ∫ φ² P_s dφ diverge once 3(1−h)/(4h) ≤ ½.
pub const H_INFINITE_VARIANCE: f64 = 0.6;

/// The stationary solution on the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stationary {
    /// The cell centres φ_j.
    pub phi: Vec<f64>,
    /// P_s(φ_j), normalised on the grid (Σ_j P_s(φ_j) φ_j Δx = 1).
    pub density: Vec<f64>,
    /// φ̄_s = ∫ φ P_s dφ.
    pub mean: f64,
    /// (∫ (φ − φ̄_s)² P_s dφ)^{1/2}; +∞ for (3.4) at h ≥ [`H_INFINITE_VARIANCE`].
    pub width: f64,
}

/// The largest h at which (3.4) is taken to describe the impurity: the equation is the
/// Kramers–Moyal expansion of the Boltzmann–Lorentz collision operator truncated after the
/// first order in h, so its stationary state carries an O(h) relative error, which grows
/// with h. Chosen by measurement: up to here the stationary mean φ̄_s of (3.4) is within
/// [`MEAN_ACCURACY`] of `hcs mc` (the same Maxwellian bath, no truncation) at ξ* = 0.9, 1 and
/// 1.5, with Monte Carlo error bars that resolve the difference (the runs and their numbers:
/// docs/validity.md).
pub const H_VALID: f64 = 0.01;

/// The relative accuracy of the stationary mean of (3.4) up to [`H_VALID`], against the
/// Monte Carlo.
pub const MEAN_ACCURACY: f64 = 0.01;

/// The smallest h the solver accepts. Below it the ordered phase's peak, of relative width
/// √(B(φ_0s) h)/φ_0s ~ 2√h, spans too few ulps of x = ln φ: rounding in the cell centres and in
/// γ* − ξ* then dominates. Measured against the small-h limits (λ1 → φ_0s γ*′(φ_0s),
/// width² → B(φ_0s) h, each with its O(h) term fitted at h = 1e−5, 1e−6), ξ* from 1.2 to 10⁶:
/// at h = 1e−7 λ1 within 3.5e−10 and the width within 4e−11; at h = 1e−8 λ1 is off by 1.3e−9
/// for ξ* ≥ 1e5 (above [`RATE_ACCURACY`]), at 1e−12 by 1e−7, and below ~1e−28 λ1 collapses ∝ h
/// and the width freezes at ~1e−14 φ_0s; below ~1e−304 the grid leaves [1e−304, 1e304].
pub const H_MIN: f64 = 1e-7;

/// The h the solver accepts: [[`H_MIN`], 1). Below it (h = 0 included) [`FokkerPlanck::new`]
/// says why in its error; elsewhere outside it, it names this range.
pub const H_RANGE: Domain = Domain {
    min: H_MIN,
    max: 1.0,
    max_open: true,
    allowed: "a finite number in [1e-7, 1) for the Fokker-Planck solver",
};

fn params(xi: f64, h: f64, cells: usize) -> Result<MaxEntropy, ParamError> {
    // The solver's range before the model's, which would name its own for a subnormal h.
    if (0.0..H_MIN).contains(&h) {
        return Err(ParamError::OutOfRange {
            name: "h",
            allowed: if h == 0.0 {
                "in [1e-7, 1) for the Fokker-Planck equation (at h = 0 it has no noise)"
            } else {
                "in [1e-7, 1) for the Fokker-Planck solver (below, its log grid cannot resolve \
                 the ordered peak of width ~√h: λ1 and the width lose accuracy)"
            },
            value: h,
        });
    }
    let p = Params::new(xi, H_RANGE.check("h", h)?)?;
    if cells < MIN_CELLS {
        return Err(ParamError::OutOfRange {
            name: "cells",
            allowed: "at least 8",
            value: cells as f64,
        });
    }
    Ok(MaxEntropy {
        xi: p.xi(),
        h: p.h(),
    })
}

impl FokkerPlanck {
    /// (3.4) for the maximum-entropy fluid at (ξ*, h), on `cells` cells spanning the
    /// stationary state (module docs).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] for ξ* outside [0, 1e6], h outside [[`H_MIN`], 1) = [1e−7, 1),
    /// or fewer than [`MIN_CELLS`] cells.
    pub fn new(xi: f64, h: f64, cells: usize) -> Result<Self, ParamError> {
        Self::covering(xi, h, cells, f64::NAN, f64::NAN)
    }

    /// As [`Self::new`], on a grid that also covers [φ_lo, φ_hi] (e.g. an initial state's
    /// [`Initial::support`]), clamped to φ ∈ [1e−300, 1e300]; a non-finite or non-positive
    /// bound is ignored.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn covering(
        xi: f64,
        h: f64,
        cells: usize,
        phi_lo: f64,
        phi_hi: f64,
    ) -> Result<Self, ParamError> {
        let c = params(xi, h, cells)?;
        let mut fp = Self::from_coefficients(&c, cells, Some((phi_lo, phi_hi)))
            .expect("(3.4) is confining for 0 < h < 1: φA/D → −3/2 at 0, → 3(1−h)/(4h) at ∞");
        fp.infinite_variance = c.h >= H_INFINITE_VARIANCE;
        Ok(fp)
    }

    /// The solver for any [`Coefficients`] on `cells` cells (at least 2), spanning their
    /// stationary state and, if given, `cover` = (φ_lo, φ_hi). `None` if the drift is not
    /// confining (no sign change of φA/D for φ in [1e−304, 1e304]).
    pub fn from_coefficients<C: Coefficients + ?Sized>(
        c: &C,
        cells: usize,
        cover: Option<(f64, f64)>,
    ) -> Option<Self> {
        let (mut lo, mut hi) = grid::span(c)?;
        if let Some((a, b)) = cover {
            let clamp = |p: f64| p.clamp(1e-300, 1e300).ln();
            if a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 {
                lo = lo.min(clamp(a.min(b)));
                hi = hi.max(clamp(a.max(b)));
            }
        }
        Some(Self {
            discrete: grid::Discrete::new(c, lo, hi, cells.max(2)),
            infinite_variance: false,
        })
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.discrete.grid
    }

    /// The stationary cell masses π_j = Δx φ_j P_s(φ_j) (Σ = 1; entries may underflow to 0
    /// far from the stationary state, see [`Self::log_stationary_masses`]).
    pub fn stationary_masses(&self) -> Vec<f64> {
        self.discrete.log_pi.iter().map(|l| l.exp()).collect()
    }

    /// ln π_j (finite even where π_j underflows).
    pub fn log_stationary_masses(&self) -> &[f64] {
        &self.discrete.log_pi
    }

    /// The transition rates of the discrete operator: (r⁺_j, r⁻_{j+1}), j = 0 … N − 2, from cell
    /// j up to j + 1 and from j + 1 down to j ([`grid`]). The semi-discrete equation is
    /// dm_j/ds = r⁺_{j−1} m_{j−1} + r⁻_{j+1} m_{j+1} − (r⁺_j + r⁻_j) m_j.
    pub fn rates(&self) -> (&[f64], &[f64]) {
        (&self.discrete.up, &self.discrete.down)
    }

    /// The stationary mean Σ_j φ_j π_j (no allocation).
    pub fn stationary_mean(&self) -> f64 {
        let phi = self.grid().phi();
        phi.iter()
            .zip(&self.discrete.log_pi)
            .map(|(p, l)| p * l.exp())
            .sum()
    }

    /// (mean, width) of the stationary masses, the width by a second pass about the mean.
    fn moments(&self) -> (f64, f64) {
        let mean = self.stationary_mean();
        let var: f64 = self
            .grid()
            .phi()
            .iter()
            .zip(&self.discrete.log_pi)
            .map(|(p, l)| (p - mean) * (p - mean) * l.exp())
            .sum();
        if self.infinite_variance {
            (mean, f64::INFINITY)
        } else {
            (mean, var.sqrt())
        }
    }

    /// The stationary solution: P_s sampled at the cell centres, its mean φ̄_s and its width.
    ///
    /// Accuracy at [`DEFAULT_CELLS`]: mean and width to ≤ 1e−13 relative against the mpmath
    /// table (assets/reference/fokker_planck.json) in the normal, critical and ordered regimes.
    pub fn stationary(&self) -> Stationary {
        let dx = self.grid().dx();
        let phi = self.grid().phi().to_vec();
        let density = phi
            .iter()
            .zip(&self.discrete.log_pi)
            .map(|(p, l)| l.exp() / (p * dx))
            .collect();
        let (mean, width) = self.moments();
        Stationary {
            phi,
            density,
            mean,
            width,
        }
    }

    /// The k-th smallest nonzero eigenvalue λ_k (k = 1, 2, …) of the discrete operator −L
    /// ([`spectrum`]), to a few ulp of the discrete value; `None` if k = 0 or k ≥ N.
    pub fn eigenvalue(&self, k: usize) -> Option<f64> {
        spectrum::eigenvalue(&self.discrete.up, &self.discrete.down, k)
    }

    /// The relaxation rate: the smallest nonzero eigenvalue λ1 of the discrete operator, the
    /// slowest rate at which P(φ, s) approaches P_s (F\[y\] decays at least like e^{−2λ1 s}).
    /// Second order in the grid (measured order 2.00 ± 0.01): at [`DEFAULT_CELLS`] within
    /// 4.3e−3 relative of the continuum value, at 1600 cells 2.7e−4 (measured against the
    /// mpmath table assets/reference/fokker_planck_rate.json); [`relaxation_rate`] gives the
    /// extrapolated, converged value.
    pub fn relaxation_rate(&self) -> f64 {
        self.eigenvalue(1).expect("the grid has at least two cells")
    }
}

/// Cells of the coarsest of the three grids of [`relaxation_rate`].
pub const RATE_CELLS: usize = 400;

/// The stated relative accuracy of [`relaxation_rate`] (its bench and test target).
pub const RATE_ACCURACY: f64 = 1e-9;

/// λ1 of the operator for any [`Coefficients`], converged in the grid: Romberg extrapolation
/// of the discrete λ1 on N = [`RATE_CELLS`], 2N and 4N cells. The discrete error is an even
/// series c₂Δx² + c₄Δx⁴ + … (measured: successive error ratios 4.000 and, after one Richardson
/// step, 16), so the two steps (4λ(2N) − λ(N))/3, (4λ(4N) − λ(2N))/3, combined as
/// (16 R(2N, 4N) − R(N, 2N))/15 = (64λ(4N) − 20λ(2N) + λ(N))/45, leave O(Δx⁶). `None` if the
/// drift is not confining (as [`FokkerPlanck::from_coefficients`]).
pub fn converged_rate<C: Coefficients + ?Sized>(c: &C) -> Option<f64> {
    let lambda =
        |cells| FokkerPlanck::from_coefficients(c, cells, None).map(|fp| fp.relaxation_rate());
    let (coarse, mid, fine) = (
        lambda(RATE_CELLS)?,
        lambda(2 * RATE_CELLS)?,
        lambda(4 * RATE_CELLS)?,
    );
    Some((64.0 * fine - 20.0 * mid + coarse) / 45.0)
}

/// The relaxation rate of (3.4) for the maximum-entropy fluid, converged in the grid
/// ([`converged_rate`]: Romberg from 400, 800 and 1600 cells).
///
/// Accuracy: within [`RATE_ACCURACY`] = 1e−9 relative. Measured against the mpmath table
/// assets/reference/fokker_planck_rate.json (9 cases: normal, critical and ordered phases, h
/// from 1e−4 to 0.5): at most 4.7e−10, at (ξ*, h) = (0, 0.5); at most 7e−11 for h ≤ 1e−2. Against
/// the same Romberg step from 800, 1600 and 3200 cells at h = 0.7, 0.9 and 0.99: at most
/// 4.2e−10. One Richardson step from 800 and 1600 cells is not enough: off by up to 1.4e−7 at
/// h = 0.5, where the span is ~90 in ln φ and Δx⁴ is not negligible. Most of the cost is the
/// ~14000 evaluations of the kinetic functions and the bisections (`hcs bench` times it).
///
/// # Errors
/// As [`FokkerPlanck::new`].
pub fn relaxation_rate(xi: f64, h: f64) -> Result<f64, ParamError> {
    let c = params(xi, h, RATE_CELLS)?;
    Ok(converged_rate(&c)
        .expect("(3.4) is confining for 0 < h < 1: φA/D → −3/2 at 0, → 3(1−h)/(4h) at ∞"))
}

/// The stationary mean φ̄_s(ξ*, h) of (3.4) for the maximum-entropy fluid, at
/// [`DEFAULT_CELLS`]: relative error ≤ 1e−13 (measured) against the mpmath table.
///
/// # Errors
/// As [`FokkerPlanck::new`].
pub fn stationary_mean(xi: f64, h: f64) -> Result<f64, ParamError> {
    Ok(FokkerPlanck::new(xi, h, DEFAULT_CELLS)?.stationary_mean())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_solvers_range_says_its_interval() {
        assert_eq!(H_RANGE.interval(), "[1e-7, 1)");
        assert!(H_RANGE.allowed.contains(&H_RANGE.interval()));
        assert!(H_RANGE.contains(H_MIN) && !H_RANGE.contains(1.0));
    }
}
