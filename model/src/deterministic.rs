//! The deterministic limit h → 0 of the kinetic theory (Sec. V.A): the stationary order
//! parameter φ̄_0s(ξ*) of (3.10), Fig. 9.
//!
//! φ̄_0s [γ*(φ̄_0s) − ξ*] = 0 (3.10) has the stable solution φ̄_0s = 0 for ξ* ≤ 1 and, since
//! γ*(0) = 1 and γ* increases without bound (b6.2, b6.1bis), the unique root of γ*(φ) = ξ*
//! for ξ* > 1.

use crate::kinetic::{GAMMA_PRIME_0, gamma, gamma_minus_one, gamma_prime};

/// 3√π/8: γ*(φ) ≃ (3√π/8)(x + 1/x) for large x = (3φ/2)^{1/2}.
const GAMMA_ASYMPTOTE: f64 = 0.664_670_194_089_568_5;
/// Newton stops once its step is below this fraction of φ: the rounding noise of
/// γ* − 1 − (ξ* − 1), a few ε(γ* − 1), moves the root by at most a few ε φ.
const STEP_TOL: f64 = 8.0 * f64::EPSILON;
/// More iterations than the slowest case needs (measured maximum: 5, see [`phi_0s`]).
const MAX_ITER: u32 = 60;

/// The stationary order parameter of the deterministic limit, φ̄_0s(ξ*) (3.10, Fig. 9):
/// 0 for ξ* ≤ 1, else the root φ of γ*(φ) = ξ* with γ* from (b6a).
///
/// Method: safeguarded Newton on f(φ) = [γ*(φ) − 1] − (ξ* − 1), with γ* − 1 from
/// [`gamma_minus_one`] and ξ* − 1 exact for ξ* ≤ 2 (Sterbenz), so that no cancellation occurs
/// at ξ* → 1⁺. γ* is increasing and concave (γ*′ = (3/10)M(½, 7/2, −3φ/2) decreases), so
/// γ* − 1 ≤ (3/10)φ and φ_lo = (ξ* − 1)/(3/10) is a lower bound of the root; from any start
/// Newton lands left of the root after at most one step and then converges monotonically. The
/// start is the larger of φ_lo and the inverse of the large-φ form γ* ≃ (3√π/8)(x + 1/x),
/// x = (3φ/2)^{1/2}; steps are kept inside the bracket [φ_lo, φ_hi] (bisection if Newton leaves
/// it) and stop once below 8ε φ.
///
/// Iterations (measured over 601 ξ* with ξ* − 1 log-spaced in [1e−15, 1e150], unit test
/// below): at most 5; 1 for 537 of them (there the start, (ξ* − 1)/(3/10) near 1 or the
/// asymptotic inverse for large ξ*, is already right to rounding), 2–5 in between. Accuracy: ≤ 1e−12 relative (target; measured against
/// assets/reference/deterministic.json, ξ* from 1 + 2^−52 to 1e6 and beyond).
///
/// Domain: every ξ*. NaN gives NaN; ξ* ≤ 1 (also −∞) gives 0; for ξ* above
/// γ*(f64::MAX) ≈ 1.09e154 the root exceeds `f64::MAX` and the result is +∞.
pub fn phi_0s(xi: f64) -> f64 {
    solve(xi).0
}

/// φ̄_0s(ξ*) and the number of Newton iterations spent on it.
fn solve(xi: f64) -> (f64, u32) {
    if xi.is_nan() {
        return (f64::NAN, 0);
    }
    if xi <= 1.0 {
        return (0.0, 0);
    }
    if xi > 1e150 && xi >= gamma(f64::MAX) {
        return (f64::INFINITY, 0);
    }
    let d = xi - 1.0;
    let f = |phi: f64| gamma_minus_one(phi) - d;
    let mut lo = d / GAMMA_PRIME_0;
    let mut hi = f64::INFINITY;
    let mut phi = lo.max(asymptotic_root(xi));
    for iter in 1..=MAX_ITER {
        let fx = f(phi);
        if fx == 0.0 {
            return (phi, iter);
        }
        if fx < 0.0 {
            lo = lo.max(phi);
        } else {
            hi = hi.min(phi);
        }
        let newton = phi - fx / gamma_prime(phi);
        let next = if newton > lo && newton < hi {
            newton
        } else if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            // Newton fell left of the lower bound: start again from it.
            lo
        };
        if (next - phi).abs() <= STEP_TOL * next || next == phi {
            return (next, iter);
        }
        phi = next;
    }
    (phi, MAX_ITER)
}

/// The root of (3√π/8)(x + 1/x) = ξ* as φ = 2x²/3 (0 where it has none, ξ* < 3√π/4).
fn asymptotic_root(xi: f64) -> f64 {
    let s = xi / GAMMA_ASYMPTOTE;
    if s <= 2.0 {
        return 0.0;
    }
    // The larger root of x² − s x + 1 = 0, in a form that does not overflow for huge s.
    let x = 0.5 * s * (1.0 + ((1.0 - 2.0 / s) * (1.0 + 2.0 / s)).sqrt());
    x * x / 1.5
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton's iteration count stays small over 150 decades of ξ* − 1, and the root is a
    /// root: γ*(φ) − 1 agrees with ξ* − 1 to a few ulps.
    #[test]
    fn few_iterations_and_small_residual() {
        let mut counts = [0u32; MAX_ITER as usize + 1];
        for k in 0..=600 {
            let xi = 1.0 + 10f64.powf(-15.0 + 0.275 * f64::from(k));
            let (phi, iters) = solve(xi);
            counts[iters as usize] += 1;
            let (g1, d) = (gamma_minus_one(phi), xi - 1.0);
            assert!(
                ((g1 - d) / d).abs() < 1e-14,
                "xi = {xi:e}: residual {:e}",
                (g1 - d) / d
            );
        }
        eprintln!(
            "Newton iterations: {:?} (count of xi* per iteration count 0, 1, ...)",
            &counts[..8]
        );
        let worst = counts.iter().rposition(|&c| c > 0).unwrap_or(0);
        assert!(worst <= 5, "up to {worst} iterations");
    }

    #[test]
    fn the_asymptotic_guess_inverts_the_asymptote() {
        for xi in [2.0, 10.0, 1e6, 1e150] {
            let x = (1.5 * asymptotic_root(xi)).sqrt();
            let back = GAMMA_ASYMPTOTE * (x + 1.0 / x);
            assert!(((back - xi) / xi).abs() < 1e-14, "{xi}: {back}");
        }
        assert_eq!(asymptotic_root(1.2), 0.0);
    }
}
