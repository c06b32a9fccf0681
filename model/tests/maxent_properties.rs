//! Identities and properties of the maximum-entropy theory over its whole domain
//! (ξ* ∈ [0, 1e6], h ∈ [0, 1)): finiteness, monotonicity, the asymptotes (2.9, 2.9b) in their
//! limits, equipartition and Martin–Piasecki at α = 1, and the thermodynamic derivatives
//! (2.13–2.15) against finite differences. 10⁴ cases per property.

use hcs_model::{Collision, Inputs, Params, diffusion, maxent};
use proptest::prelude::*;

fn st(xi: f64, h: f64) -> maxent::Stationary {
    maxent::stationary(Params::new(xi, h).unwrap())
}

/// ξ*: uniform on [0, 3] half the time, log-uniform on [1e-6, 1e6] otherwise, and the
/// critical point's neighbourhood.
fn xi_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        0.0..3.0f64,
        (-6.0..6.0f64).prop_map(|e| 10f64.powf(e)),
        (-14.0..-1.0f64, any::<bool>())
            .prop_map(|(e, up)| 1.0 + if up { 1.0 } else { -1.0 } * 10f64.powf(e)),
        Just(1.0),
    ]
}

/// h: log-uniform on [1e-300, 1), its upper end 1 − 10^(−u), and 0.
fn h_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-300.0..-1e-3f64).prop_map(|e| 10f64.powf(e)),
        (1.0..9.0f64).prop_map(|u| 1.0 - 10f64.powf(-u)),
        Just(0.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    #[test]
    fn every_observable_is_finite(xi in xi_strategy(), h in h_strategy()) {
        let s = st(xi, h);
        let omega = diffusion::omega_d(&s);
        for (name, v) in [
            ("phi_s", s.phi), ("free_energy", s.free_energy()), ("entropy", s.entropy()),
            ("heat_capacity", s.heat_capacity()), ("inv_tau", s.inv_tau()), ("omega_d", omega),
            ("msd", diffusion::msd(omega, 1e3)), ("diffusion_s", diffusion::diffusion_s(omega, 1e3)),
        ] {
            prop_assert!(v.is_finite(), "{name} = {v} at xi={xi} h={h}");
        }
        prop_assert!(s.phi >= 0.0 && s.gap >= 0.0);
        if h > 0.0 {
            prop_assert!(s.susceptibility().is_finite() && s.tau().is_finite());
            prop_assert!(s.expansion_coefficient().is_some_and(f64::is_finite));
            prop_assert!(s.phi > 0.0 && s.inv_tau() > 0.0);
        }
        // Φ(ξ*, h) is the minimum of the variational free energy (2.24b), to rounding (relative
        // 1e-12, and absolute at the underflow threshold, where the values are subnormal).
        for phi in [0.0, 0.5 * s.phi, 2.0 * s.phi + 1.0] {
            let slack = 1e-12 * s.free_energy().abs() + f64::MIN_POSITIVE;
            prop_assert!(maxent::free_energy(xi, h, phi) >= s.free_energy() - slack, "phi={phi}");
        }
    }

    #[test]
    fn phi_s_increases_with_h(xi in xi_strategy(), h in h_strategy(), f in 1.0001..10.0f64) {
        let h2 = if h == 0.0 { 1e-300 } else { (h * f).min(1.0 - 1e-12) };
        prop_assume!(h2 > h);
        // Non-decreasing to the 8 ulp to which φ_s is computed (at tiny h in the ordered phase
        // the true change is far below an ulp, and h = 0 and h > 0 use different formulas);
        // strictly increasing once χ Δh exceeds 16 ulp of φ_s.
        let (a, b) = (st(xi, h), st(xi, h2));
        prop_assert!(b.phi >= a.phi * (1.0 - 8.0 * f64::EPSILON), "xi={xi}: h={h} → {h2}");
        if a.susceptibility() * (h2 - h) > 16.0 * f64::EPSILON * a.phi {
            prop_assert!(b.phi > a.phi, "xi={xi}: h={h} → {h2}");
        }
    }

    /// χ = ∂φ_s/∂h (2.14), α_h = ∂φ_s/∂ξ* (2.15), Σ = ∂Φ/∂ξ* (2.13) by central differences with
    /// a step 1e-4 of the scale on which the function varies: truncation ≤ ~1e-8 relative. The rounding part of the
    /// difference is ≤ 8 eps·|f|/step (f is within 8 ulp), which the tolerance adds (in the ordered phase at small h,
    /// φ_s barely depends on h and that term dominates).
    #[test]
    fn derivatives_match_finite_differences(xi in 0.05..3.0f64, h in (-6.0..-0.3f64).prop_map(|e| 10f64.powf(e))) {
        let s = st(xi, h);
        let close = |fd: f64, want: f64, f: f64, step: f64| {
            (fd - want).abs() <= 1e-7 * want.abs() + 8.0 * f64::EPSILON * f.abs() / step
        };
        let dh = 1e-4 * h;
        let chi = (st(xi, h + dh).phi - st(xi, h - dh).phi) / (2.0 * dh);
        prop_assert!(close(chi, s.susceptibility(), s.phi, dh), "chi {chi} vs {}", s.susceptibility());
        // φ_s varies in ξ* on the scale of the distance to the critical point, |1 − ξ*| + √h.
        let dx = 1e-4 * xi.min((1.0 - xi).abs() + h.sqrt());
        let alpha_h = (st(xi + dx, h).phi - st(xi - dx, h).phi) / (2.0 * dx);
        let want = s.expansion_coefficient().unwrap();
        prop_assert!(close(alpha_h, want, s.phi, dx), "alpha_h {alpha_h} vs {want}");
        let sigma = (st(xi + dx, h).free_energy() - st(xi - dx, h).free_energy()) / (2.0 * dx);
        prop_assert!(close(sigma, s.entropy(), s.free_energy(), dx), "Sigma {sigma} vs {}", s.entropy());
    }

    /// α = 1 (elastic fluid, ξ* = 0): φ_s = h/(1−h) to 4 ulp on the h actually resolved; that is
    /// m/m0 for α0 = 1 (equipartition) and Martin–Piasecki m(1+α0)/[2m0 + m(1−α0)] otherwise
    /// (Sec. II.A), up to the 3 ulp of rounding in h = (1+α0)/2/(1+m0/m), which h/(1−h)
    /// amplifies by 1/(1−h).
    #[test]
    fn elastic_fluid_gives_martin_piasecki(alpha0 in 0.0..=1.0f64, m in (-3.0..6.0f64).prop_map(|e| 10f64.powf(e))) {
        let inputs = Inputs { alpha: Some(1.0), mass_ratio: Some(m), alpha0: Some(alpha0), ..Default::default() };
        let r = inputs.resolve().unwrap();
        prop_assert_eq!(r.params.xi(), 0.0);
        let (phi, h) = (maxent::phi_s(r.params), r.params.h());
        prop_assert!((phi / (h / (1.0 - h)) - 1.0).abs() <= 4.0 * f64::EPSILON);
        let martin_piasecki = (1.0 + alpha0) / (2.0 * m + 1.0 - alpha0);
        let tol = (4.0 + 3.0 / (1.0 - h)) * f64::EPSILON;
        prop_assert!((phi / martin_piasecki - 1.0).abs() <= tol, "{phi} vs {martin_piasecki}");
    }
}

/// The asymptotes (2.9) at small h: errors O(h) for the normal and ordered phases (relative),
/// O(√h) at the critical point and for the critical-domain form (2.9b).
#[test]
fn asymptotes_hold_in_their_limits() {
    use maxent::asymptotes::*;
    for h in [1e-6, 1e-9, 1e-12] {
        for xi in [0.0, 0.3, 0.9] {
            let e = st(xi, h).phi / normal(xi, h) - 1.0;
            assert!(
                e.abs() < 10.0 * h / (1.0 - xi).powi(2),
                "normal xi={xi} h={h}: {e}"
            );
        }
        let e = st(1.0, h).phi / critical(h) - 1.0;
        assert!(e.abs() < 2.0 * h.sqrt(), "critical h={h}: {e}");
        for xi in [1.5, 2.0, 10.0] {
            let e = st(xi, h).phi / ordered(xi, h) - 1.0;
            assert!(
                e.abs() < 100.0 * xi.powi(8) * h * h + 4.0 * f64::EPSILON,
                "ordered xi={xi} h={h}: {e}"
            );
        }
        for delta in [-3.0, -1.0, 0.0, 1.0, 3.0] {
            let xi = 1.0 + delta * h.sqrt();
            let e = st(xi, h).phi / crossover(xi, h) - 1.0;
            assert!(
                e.abs() < 5.0 * h.sqrt(),
                "crossover delta={delta} h={h}: {e}"
            );
        }
    }
}

/// The h = 0 values (2.17–2.20) are the limits h → 0⁺ of the general formulas.
#[test]
fn h_zero_is_the_limit_of_small_h() {
    for xi in [0.2, 0.9, 1.1, 2.0] {
        let (zero, small) = (st(xi, 0.0), st(xi, 1e-14));
        for (name, a, b) in [
            ("phi_s", zero.phi, small.phi),
            ("free_energy", zero.free_energy(), small.free_energy()),
            ("entropy", zero.entropy(), small.entropy()),
            (
                "susceptibility",
                zero.susceptibility(),
                small.susceptibility(),
            ),
            ("heat_capacity", zero.heat_capacity(), small.heat_capacity()),
            ("inv_tau", zero.inv_tau(), small.inv_tau()),
        ] {
            assert!(
                (a - b).abs() <= 1e-10 * (a.abs() + b.abs()) + 1e-13,
                "{name} at xi={xi}: {a} vs {b}"
            );
        }
    }
    // α_h jumps from 0 to 2ξ* across ξ* = 1 at h = 0 (2.19).
    assert_eq!(st(0.9, 0.0).expansion_coefficient(), Some(0.0));
    assert!((st(1.1, 0.0).expansion_coefficient().unwrap() - 2.2).abs() < 1e-15);
    assert_eq!(st(1.0, 0.0).expansion_coefficient(), None);
    let k = Collision::default();
    assert_eq!(k.kappa(), 1.0);
}
