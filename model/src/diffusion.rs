//! Diffusion of the impurity (paper Sec. IV): the velocity-correlation frequency ω_D, the
//! diffusion coefficient D*, the time-dependent D*(s) and the mean square displacement.
//!
//! Lengths are in units of the effective mean free path ℓ = ⟨v0²⟩_s^½/ν_c and s is time
//! counted in impurity–fluid collisions (2.5).

use crate::maxent::Stationary;

/// ω_D = ½[(1+φ_s)^½ − ξ0*] = ½ h(1+φ_s)^{3/2}/φ_s (4.5, 4.8).
///
/// With (2.8a) this is half the gap (1+φ_s)^½ − ξ*, which [`Stationary`] already holds without
/// cancellation. At h = 0 it is ½(1 − ξ*) for ξ* < 1 and 0 at and above the critical point (4.9).
/// Accuracy: that of the gap, a few ulp.
pub fn omega_d(st: &Stationary) -> f64 {
    0.5 * st.gap
}

/// The diffusion coefficient D* = 1/(3ω_D) (4.7); `None` when ω_D = 0 (h = 0, ξ* ≥ 1: the
/// motion is ballistic, 4.10).
pub fn diffusion(omega: f64) -> Option<f64> {
    (omega > 0.0).then(|| 1.0 / (3.0 * omega))
}

/// D*(s) = (1 − e^{−ω_D s})/(3ω_D) (4.6), written (s/3)·E1(ω_D s) with
/// E1(x) = (1 − e^{−x})/x = −expm1(−x)/x, so that it is exact for ω_D s ≪ 1 and equals s/3 at
/// ω_D = 0 (4.10). Domain: ω_D ≥ 0, s ≥ 0. Accuracy: a few ulp.
pub fn diffusion_s(omega: f64, s: f64) -> f64 {
    let x = omega * s;
    if x == 0.0 {
        s / 3.0
    } else {
        s / 3.0 * (-(-x).exp_m1() / x)
    }
}

/// The mean square displacement MSD(s) = 6∫₀^s D*(s′) ds′ = (2/ω_D²)(ω_D s − 1 + e^{−ω_D s})
/// (4.11): ballistic s² for ω_D s ≪ 1 and diffusive 6D*s for ω_D s ≫ 1 (4.12). Below
/// x = ω_D s = 1 it is written 2s·(s·E2(x)) with E2(x) = (x − 1 + e^{−x})/x² by its Taylor
/// series Σ_{k≥0} (−x)^k/(k+2)! (alternating, terms falling at least as 1/(k+3)); above,
/// (2s/ω_D)(1 + expm1(−x)/x), where the sum loses at most a factor e of relative accuracy and
/// no s² is formed, so MSD is finite wherever its value is (it is ≤ s², finite for
/// s ≤ 1.3e154 at any ω_D). Domain: ω_D ≥ 0, s ≥ 0. Accuracy: ≤ 4 ulp.
pub fn msd(omega: f64, s: f64) -> f64 {
    let x = omega * s;
    if x < 1.0 {
        2.0 * s * (s * ballistic_fraction(x))
    } else {
        2.0 * s / omega * (1.0 + (-x).exp_m1() / x)
    }
}

/// E2(x) = (x − 1 + e^{−x})/x² for 0 ≤ x < 1 by its Taylor series (see [`msd`]).
fn ballistic_fraction(x: f64) -> f64 {
    let mut term: f64 = 0.5;
    let mut sum: f64 = 0.0;
    let mut k = 0.0;
    while term.abs() > 1e-17 * sum.abs() || sum == 0.0 {
        sum += term;
        k += 1.0;
        term *= -x / (k + 2.0);
        if term == 0.0 {
            break;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn msd_is_ballistic_then_diffusive() {
        let omega = 1e-3;
        // MSD = s²(1 − x/3 + x²/12 − …), x = ω_D s = 1e-9.
        let early = msd(omega, 1e-6);
        let want = 1e-12 * (1.0 - 1e-9 / 3.0);
        assert!((early - want).abs() <= 4.0 * f64::EPSILON * want);
        let late = msd(omega, 1e12);
        let diffusive = 6.0 * diffusion(omega).unwrap() * 1e12;
        assert!(((late - diffusive) / diffusive).abs() < 1e-8 * 2.0);
        assert_eq!(msd(0.0, 3.0), 9.0);
        assert_eq!(diffusion_s(0.0, 3.0), 1.0);
    }

    #[test]
    fn msd_is_continuous_at_its_switch() {
        let omega = 0.25;
        let below = msd(omega, 4.0f64.next_down());
        let above = msd(omega, 4.0);
        assert!((above - below).abs() <= 4.0 * f64::EPSILON * above);
    }

    /// No s² is formed in the diffusive branch: MSD ≈ 6D*s is finite far beyond s = 1.3e154.
    #[test]
    fn msd_is_finite_wherever_its_value_is() {
        let omega = 0.2;
        for s in [1e154, 1.5e154, 1e300, 5e306] {
            let m = msd(omega, s);
            let diffusive = 6.0 * diffusion(omega).unwrap() * s;
            assert!(
                ((m - diffusive) / diffusive).abs() <= 4.0 * f64::EPSILON,
                "s = {s:e}"
            );
        }
    }
}
