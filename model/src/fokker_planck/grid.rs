//! The log-spaced grid, the potential U = ∫ A/D and the Scharfetter–Gummel transition rates.
//!
//! Cells are equal intervals of width Δx in x = ln φ (log-spaced in φ) with centres
//! x_j = x_lo + (j + ½)Δx, j = 0 … N − 1; φ_j = e^{x_j}. The unknowns are the cell masses
//! m_j ≈ ∫_cell P dφ = Δx φ_j P(φ_j) (the midpoint rule in x).
//!
//! Flux. With g = D e^{U} P the flux of (3.4) is F = −(A P + (D P)′) = −e^{−U} g′ (φ-derivative),
//! i.e. F = −e^{−(U + x)} dg/dx. Assuming F constant between two centres and U + x linear in x
//! there (Scharfetter–Gummel in the variable x),
//!   F_{j+½} = r⁺_j m_j − r⁻_{j+1} m_{j+1},
//!   r⁺_j = κ_j B(Δa_j)/(Δx² φ_j),  r⁻_{j+1} = κ_{j+1} B(−Δa_j)/(Δx² φ_{j+1}),
//! with κ = D/φ, Δa_j = (U_{j+1} − U_j) + Δx and the Bernoulli function B(z) = z/(e^z − 1).
//! The two boundary fluxes are zero. Detailed balance π_j r⁺_j = π_{j+1} r⁻_{j+1} holds
//! identically for π_j ∝ Δx e^{−U_j}/κ_j = Δx φ_j P_s(φ_j), so the sampled exact stationary
//! state is annihilated by the discrete operator up to rounding, whatever the resolution:
//! the discrete stationary state is exactly stationary. Every rate is a ratio of local quantities: no e^{±U} is ever formed.

use super::{Coefficients, Reduced};
use crate::quadrature::GaussLegendre;

/// −ln of the relative density at which the automatic span stops (e^{−36} ≈ 2.3e−16).
pub(super) const TAIL: f64 = 36.0;
/// Gauss–Legendre nodes per interval for U_{j+1} − U_j. With the default resolution
/// (≥ ~20 intervals per width of the peak) the local error is below 1e−13 of the variation of U.
const GL_NODES: usize = 4;
/// The grid never leaves x ∈ [−X_LIMIT, X_LIMIT] (φ between 1e−304 and 1e304).
const X_LIMIT: f64 = 700.0;
/// How far (in ln φ) beyond the minimum of U the span may go for the variance's tail alone.
const VARIANCE_REACH: f64 = 60.0;
/// Most panels of the span search on either side.
const MAX_PANELS: usize = 4000;

/// The Bernoulli function B(z) = z/(e^z − 1), B(0) = 1, positive for every z; exact limits
/// B(z) → 0 (z → +∞) and B(z) ≈ −z (z → −∞). Relative error a few ulp (the series
/// 1 − z/2 + z²/12 − z⁴/720 below |z| = 1e−3, truncation < 1e−19; `exp_m1` above).
pub(super) fn bernoulli(z: f64) -> f64 {
    if z.abs() < 1e-3 {
        let z2 = z * z;
        1.0 - 0.5 * z + z2 / 12.0 * (1.0 - z2 / 60.0)
    } else {
        z / z.exp_m1()
    }
}

/// The log-spaced cells: N equal cells of width `dx` in x = ln φ starting at `x_lo`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    x_lo: f64,
    dx: f64,
    phi: Vec<f64>,
}

impl Grid {
    fn new(x_lo: f64, x_hi: f64, cells: usize) -> Self {
        let dx = (x_hi - x_lo) / cells as f64;
        let phi = (0..cells)
            .map(|j| (x_lo + (j as f64 + 0.5) * dx).exp())
            .collect();
        Self { x_lo, dx, phi }
    }

    /// The number of cells N.
    pub fn cells(&self) -> usize {
        self.phi.len()
    }

    /// The cell centres φ_j = e^{x_lo + (j + ½)Δx}, increasing.
    pub fn phi(&self) -> &[f64] {
        &self.phi
    }

    /// The cell width in ln φ, Δx.
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// φ at face j = 0 … N (face j is the left edge of cell j).
    pub fn face(&self, j: usize) -> f64 {
        (self.x_lo + j as f64 * self.dx).exp()
    }

    /// The cell containing φ, clamped to the first or last cell outside the grid (and for
    /// φ ≤ 0 or NaN, the first).
    pub fn cell_of(&self, phi: f64) -> usize {
        let k = ((phi.ln() - self.x_lo) / self.dx).floor();
        if k.is_nan() || k < 0.0 {
            0
        } else {
            (k as usize).min(self.cells() - 1)
        }
    }
}

/// (u, κ) at x = ln φ.
fn at<C: Coefficients + ?Sized>(c: &C, x: f64) -> Reduced {
    c.reduced(x.exp())
}

/// The root of u = φA/D in x (the minimum of U, the maximum of D P_s), by bracketing from
/// ln of the coefficients' scale and bisection to full precision. `None` if u has no sign
/// change in [−X_LIMIT, X_LIMIT] (not a confining drift).
fn minimum<C: Coefficients + ?Sized>(c: &C) -> Option<f64> {
    let guess = c.scale().ln().clamp(-X_LIMIT, X_LIMIT);
    let (mut lo, mut hi) = (guess, guess);
    let mut step = 1.0;
    while at(c, lo).drift >= 0.0 {
        if lo <= -X_LIMIT {
            return None;
        }
        lo = (lo - step).max(-X_LIMIT);
        step *= 2.0;
    }
    step = 1.0;
    // (A NaN drift counts as "not yet positive".)
    while at(c, hi).drift.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        if hi >= X_LIMIT {
            return None;
        }
        hi = (hi + step).min(X_LIMIT);
        step *= 2.0;
    }
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return Some(mid);
        }
        if at(c, mid).drift < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// The x-span that holds the stationary state: from the minimum of U, march outward over
/// panels (width w/4, w = 1/√u′ the peak's width in x, growing by 1.15 per panel up to ½),
/// integrating U with Gauss–Legendre, until −ln of the x-density e^{−U}/κ has risen by
/// [`TAIL`]. On the right the integrands of the moments decay slower (P_s of (3.4) has the
/// power-law tail φ^{−3(1−h)/(4h)−5/2}): the march goes on until −ln of φ e^{−U}/κ (the mean's
/// integrand) has risen by [`TAIL`], and of φ² e^{−U}/κ (the variance's) too unless that takes
/// more than [`VARIANCE_REACH`] beyond the minimum (the variance diverges for h ≥ 0.6).
pub(super) fn span<C: Coefficients + ?Sized>(c: &C) -> Option<(f64, f64)> {
    let xm = minimum(c)?;
    let rule = GaussLegendre::new(GL_NODES);
    let eps = 1e-6;
    let slope = (at(c, xm + eps).drift - at(c, xm - eps).drift) / (2.0 * eps);
    let w = if slope > 0.0 {
        slope.sqrt().recip().min(1.0)
    } else {
        1.0
    };
    let lk0 = at(c, xm).diffusion.ln();
    let mut ends = [xm, xm];
    for (end, sign) in ends.iter_mut().zip([-1.0, 1.0]) {
        let (mut x, mut u, mut step) = (xm, 0.0, 0.25 * w);
        for _ in 0..MAX_PANELS {
            let next = (x + sign * step).clamp(-X_LIMIT, X_LIMIT);
            u += rule.integrate(x, next, |t| at(c, t).drift);
            x = next;
            let rise = u + at(c, x).diffusion.ln() - lk0;
            let done = if sign > 0.0 {
                let d = x - xm;
                rise - d > TAIL && (rise - 2.0 * d > TAIL || d > VARIANCE_REACH)
            } else {
                rise > TAIL
            };
            if done || x.abs() >= X_LIMIT {
                break;
            }
            step = (step * 1.15).min(0.5);
        }
        *end = x;
    }
    Some((ends[0], ends[1]))
}

/// Everything the solver needs from the coefficients, on one grid.
#[derive(Debug, Clone)]
pub(super) struct Discrete {
    pub grid: Grid,
    /// r⁺_j, j = 0 … N − 2: the rate from cell j to j + 1.
    pub up: Vec<f64>,
    /// r⁻_{j+1}, j = 0 … N − 2: the rate from cell j + 1 to j.
    pub down: Vec<f64>,
    /// ln π_j of the normalised stationary masses (Σ π_j = 1).
    pub log_pi: Vec<f64>,
}

impl Discrete {
    /// The grid of `cells` cells on [x_lo, x_hi] and the rates there.
    pub fn new<C: Coefficients + ?Sized>(c: &C, x_lo: f64, x_hi: f64, cells: usize) -> Self {
        let grid = Grid::new(x_lo, x_hi, cells);
        let dx = grid.dx;
        let rule = GaussLegendre::new(GL_NODES);
        let kappa: Vec<f64> = grid.phi.iter().map(|&p| c.reduced(p).diffusion).collect();
        let mut up = Vec::with_capacity(cells - 1);
        let mut down = Vec::with_capacity(cells - 1);
        let mut log_pi = Vec::with_capacity(cells);
        let mut u = 0.0;
        log_pi.push(-kappa[0].ln());
        for j in 0..cells - 1 {
            let xj = x_lo + (j as f64 + 0.5) * dx;
            let du = rule.integrate(xj, xj + dx, |t| at(c, t).drift);
            let da = du + dx;
            let scale = 1.0 / (dx * dx);
            up.push(kappa[j] * bernoulli(da) * scale / grid.phi[j]);
            down.push(kappa[j + 1] * bernoulli(-da) * scale / grid.phi[j + 1]);
            u += du;
            log_pi.push(-u - kappa[j + 1].ln());
        }
        // Normalise: ln Σ e^{ln π} by log-sum-exp.
        let top = log_pi.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let sum: f64 = log_pi.iter().map(|&l| (l - top).exp()).sum();
        let norm = top + sum.ln();
        log_pi.iter_mut().for_each(|l| *l -= norm);
        Self {
            grid,
            up,
            down,
            log_pi,
        }
    }
}
