//! The Bessel forms (n2–n4) of the critical shape, used for 1 < a < 12 and −10 < a < −2
//! (a = 2z, x = z² = a²/4).
//!
//! The recurrences I_(ν−1) − I_(ν+1) = (2ν/x) I_ν and K_(ν+1) − K_(ν−1) = (2ν/x) K_ν
//! (DLMF 10.29.1) remove the orders ±5/4 and ±7/4 from Ψ1 (n3). With
//! C1 = I_(1/4) + I_(−1/4) and C3 = I_(3/4) + I_(−3/4) (so Ψ2 = C1 + C3) for z > 0, and
//! Ψ2 = K_(1/4) − K_(3/4) for z < 0, they give
//!
//! - z > 0: Ψ1 = 8z² Ψ2 + 2C1, hence ⟨u⟩ = Ψ1/(4zΨ2) = a + s with s = C1/(a(C1 + C3));
//! - z < 0: Ψ1 = 8z² Ψ2 + 2K_(1/4), hence s = K_(1/4)/(b(K_(3/4) − K_(1/4))), b = −a;
//!
//! in which the cancellation of (n3) near z = 0 has been done exactly. I_(−ν) comes from
//! I_(−ν) = I_ν + (2/π) sin(νπ) K_ν (DLMF 10.27.2), all terms positive. The normalisations are
//! M_(1/2)(a) = (π/√2) z^(3/2) e^(−z²) Ψ2 (z > 0) and
//! e^(a²/2) M_(1/2)(a) = |z|^(3/2) e^(z²) (K_(3/4) − K_(1/4)) (z < 0), from DLMF 12.7.10 and
//! 12.5.1 (checked in mpmath to 40 digits). Only exponentially scaled functions appear
//! (e^(−x) I_ν, e^x K_ν), so nothing overflows.
//!
//! For z < 0 the difference K_(3/4) − K_(1/4) = K_(3/4)/(4x) (1 + O(1/x)) loses a factor 4x,
//! m = s − b a further b²/(2m s) and V = 3/2 − m s another b²: with complex-bessel's K (errors
//! up to 4e-14 near x = 1.7) this form was measured 1.6e-12 off in η̄_s and 3e-11 in Δη_s at
//! δ ≈ −1.2 and −4.2, above the targets. So for z < 0 the K form gives only the normalisation
//! (P*_s needs 1e-10), and m and V come from the continued fraction of the same three-term
//! recurrence ([`normal_fraction`]).
//!
//! The functions come from the complex-bessel crate (Amos' algorithm 644), measured against
//! mpmath at the orders 1/4, 3/4 for x ∈ [1e-6, 1e4] by the test `complex_bessel_accuracy` in
//! `model/tests/critical.rs`: relative error ≤ 4e-14 for e^(−x) I_ν (worst near x = 17) and
//! ≤ 4e-14 for e^x K_ν (worst near x = 1.7).

use super::{Normalised, Shape};
use complex_bessel::{besseli_scaled, besselk_scaled};
use num_complex::Complex;

/// ln(π/√2) (mpmath).
const LN_PI_OVER_SQRT2: f64 = 0.798_156_295_569_427_5;

/// e^(−x) I_ν(x) for x > 0 (complex-bessel). The orders and arguments used here are inside the
/// crate's domain, so its error branch (NaN here) is never taken.
fn i_scaled(nu: f64, x: f64) -> f64 {
    besseli_scaled(nu, Complex::new(x, 0.0)).map_or(f64::NAN, |c| c.re)
}

/// e^x K_ν(x) for x > 0 (complex-bessel); see [`i_scaled`].
fn k_scaled(nu: f64, x: f64) -> f64 {
    besselk_scaled(nu, Complex::new(x, 0.0)).map_or(f64::NAN, |c| c.re)
}

/// The shape at a < 0 from [`normal_fraction`], without the normalisation (which needs two K
/// calls). Used for −10 < a < −2; accurate for a ≤ −2 (the fraction converges slowly as
/// a → 0).
pub(super) fn normal_shape(a: f64) -> Shape {
    let b = -a;
    let (mean, var) = normal_fraction(b);
    Shape {
        a,
        mean,
        excess: b + mean,
        sd: var.sqrt(),
    }
}

/// The shape with its normalisation at a ≠ 0: the I form for a > 0 (used for 1 < a < 12), the
/// continued fraction and the K form for a < 0 (used for −10 < a < −2).
pub(super) fn normalised(a: f64) -> Normalised {
    if a > 0.0 {
        ordered_side(a)
    } else {
        let z = 0.5 * a;
        let x = z * z;
        let diff = k_scaled(0.75, x) - k_scaled(0.25, x);
        Normalised {
            shape: normal_shape(a),
            ln_norm: 1.5 * (-z).ln() + diff.ln(),
        }
    }
}

/// √2/π = (2/π) sin(π/4) = (2/π) sin(3π/4) (mpmath).
const SQRT2_OVER_PI: f64 = 0.450_158_158_078_553_03;

/// The I form at a > 0, with I_(−ν) = I_ν + (2/π) sin(νπ) K_ν (DLMF 10.27.2), so that four
/// calls give C1 and C3 (a sum of positive terms: no cancellation).
fn ordered_side(a: f64) -> Normalised {
    let z = 0.5 * a;
    let x = z * z;
    // e^(−x) I_(−ν) = e^(−x) I_ν + (√2/π) e^(−2x) (e^x K_ν) for ν = 1/4, 3/4.
    let decay = SQRT2_OVER_PI * (-2.0 * x).exp();
    let c1 = 2.0 * i_scaled(0.25, x) + decay * k_scaled(0.25, x);
    let c3 = 2.0 * i_scaled(0.75, x) + decay * k_scaled(0.75, x);
    let excess = c1 / (a * (c1 + c3));
    let mean = a + excess;
    Normalised {
        shape: Shape {
            a,
            mean,
            excess,
            sd: (1.5 - mean * excess).sqrt(),
        },
        ln_norm: LN_PI_OVER_SQRT2 + 1.5 * z.ln() + (c1 + c3).ln(),
    }
}

/// (m, V) at a = −b, b > 0, from the continued fraction of the recurrence
/// M_(ν+1) = a M_ν + ν M_(ν−1) (integration by parts; it is DLMF 10.29.1 for the Bessel forms
/// and DLMF 12.8.1 for D_(−ν−1)(−a)): r_ν = M_ν/M_(ν−1) = ν/(b + r_(ν+1)), m = r_(3/2).
///
/// All terms are positive, so the fraction is evaluated backward without cancellation; the tail
/// starts from the fixed point r = ν/(b + r). V = dm/da = −dm/db is carried along as a forward
/// derivative, r′_ν = −ν(1 + r′_(ν+1))/(b + r_(ν+1))², with little cancellation (|r′| < 1),
/// where 3/2 − m s would lose a factor b². Measured against mpmath: relative error < 1e-15 in
/// m and < 1e-14 in V for b ≥ 2 with ⌈250/b⌉ terms.
fn normal_fraction(b: f64) -> (f64, f64) {
    let terms = (250.0 / b).ceil().min(400.0) as usize;
    let nu_tail = 2.5 + terms as f64;
    let q = b.hypot(2.0 * nu_tail.sqrt());
    let (mut r, mut dr) = (0.5 * (q - b), 0.5 * (b / q - 1.0));
    for k in (0..=terms).rev() {
        let nu = 1.5 + k as f64;
        let den = b + r;
        let next = nu / den;
        dr = -next * (1.0 + dr) / den;
        r = next;
    }
    (r, -dr)
}
