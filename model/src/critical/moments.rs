//! The critical shape by quadrature of the moments in (n1): M_ν(a) = ∫₀^∞ u^ν e^(−(u−a)²/2) du.
//!
//! The range is cut where the exponent has fallen by 50 below its maximum (a relative weight
//! 2e-22): u ∈ [max(0, a − 10), a + 10] for a > 0, and u(b + u/2) ≤ 50 for a = −b ≤ 0, where
//! the weight is written e^(a²/2) e^(−(u−a)²/2) = e^(−u(b + u/2)) so that it neither under- nor
//! overflows. Two substitutions make the integrands smooth:
//!
//! - a < 20: u = ℓw², w ∈ [w_lo, 1], ℓ = the upper end of the range. The integrands
//!   2ℓ^(ν+1) w^(2ν+1) e^(…) are entire functions of w (the √u branch point at u = 0 is gone),
//!   and the powers of ℓ are kept out of the sums, so that nothing under- or overflows even at
//!   b = 1e308;
//! - a ≥ 20: t = u − a ∈ [−10, 10] with the factor (a + t)^ν, whose branch point t = −a lies at
//!   least one range-width away; the Gaussian e^(−t²/2) is then exact to rounding at any a.
//!
//! Three panels of 32 Gauss–Legendre nodes ([`crate::quadrature::GaussLegendre`]) reach 1e-15
//! (measured against the mpmath table). Every output is a ratio of sums of positive terms:
//! m = Σ uW/Σ W, s = ½ Σ (W/u)/Σ W, and the variance is the centred second moment
//! Σ (u − m)² W/Σ W (in t for a ≥ 20), so there is no cancellation anywhere; the error of m
//! enters the variance only at second order. Domain: every finite a.

use super::{Normalised, Shape};
use crate::quadrature::GaussLegendre;
use std::sync::OnceLock;

/// The drop of the exponent at the ends of the range.
const EXPONENT_DROP: f64 = 50.0;
/// Gauss–Legendre nodes per panel.
const NODES: usize = 32;
/// Panels over the range.
const PANELS: usize = 3;
/// a at or above which the quadrature runs in t = u − a.
pub(super) const OFFSET_MIN: f64 = 20.0;

fn rule() -> &'static GaussLegendre {
    static RULE: OnceLock<GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| GaussLegendre::new(NODES))
}

/// The points of the composite rule on [lo, hi] with their weights.
fn points(lo: f64, hi: f64) -> impl Iterator<Item = (f64, f64)> {
    let panel = (hi - lo) / PANELS as f64;
    let rule = rule();
    (0..PANELS).flat_map(move |p| {
        let mid = lo + panel * (p as f64 + 0.5);
        rule.nodes()
            .iter()
            .zip(rule.weights())
            .map(move |(&xi, &wi)| (mid + 0.5 * panel * xi, 0.5 * panel * wi))
    })
}

/// The shape and its normalisation at finite a by quadrature.
pub(super) fn normalised(a: f64) -> Normalised {
    if a >= OFFSET_MIN {
        offset_form(a)
    } else {
        scaled_form(a)
    }
}

/// a ≥ 20, in t = u − a: W = (a + t)^(1/2) e^(−t²/2) dt.
fn offset_form(a: f64) -> Normalised {
    let half_width = (2.0 * EXPONENT_DROP).sqrt();
    // (t, W, W/u) at the nodes.
    let nodes = || {
        points(-half_width, half_width).map(move |(t, dt)| {
            let u = a + t;
            let w = dt * u.sqrt() * (-0.5 * t * t).exp();
            (t, w, w / u)
        })
    };
    let (mut sum_w, mut sum_w_over_u) = (0.0, 0.0);
    for (_, w, w_over_u) in nodes() {
        sum_w += w;
        sum_w_over_u += w_over_u;
    }
    let excess = 0.5 * sum_w_over_u / sum_w;
    let centred: f64 = nodes().map(|(t, w, _)| w * (t - excess).powi(2)).sum();
    Normalised {
        shape: Shape {
            a,
            mean: a + excess,
            excess,
            sd: (centred / sum_w).sqrt(),
        },
        ln_norm: sum_w.ln(),
    }
}

/// a < 20, in u = ℓw²: W = 2ℓ^(3/2) w² e^(E(ℓw²)) dw, with the factor ℓ^(3/2) kept apart.
fn scaled_form(a: f64) -> Normalised {
    let half_width = (2.0 * EXPONENT_DROP).sqrt();
    let (u_lo, ell) = if a > 0.0 {
        ((a - half_width).max(0.0), a + half_width)
    } else {
        let b = -a;
        (0.0, 2.0 * EXPONENT_DROP / (b + b.hypot(half_width)))
    };
    // E(u): −(u − a)²/2, or for a ≤ 0 the scaled −u(u/2 − a).
    let exponent = move |u: f64| {
        if a > 0.0 {
            -0.5 * (u - a) * (u - a)
        } else {
            -u * (0.5 * u - a)
        }
    };
    // (ũ = u/ℓ = w², W̃ = W/ℓ^(3/2), W̃/ũ) at the nodes.
    let nodes = || {
        points((u_lo / ell).sqrt(), 1.0).map(move |(w, dw)| {
            let scaled_u = w * w;
            let w_over_u = 2.0 * dw * exponent(ell * scaled_u).exp();
            (scaled_u, w_over_u * scaled_u, w_over_u)
        })
    };
    let (mut sum_w, mut sum_wu, mut sum_w_over_u) = (0.0, 0.0, 0.0);
    for (scaled_u, w, w_over_u) in nodes() {
        sum_w += w;
        sum_wu += w * scaled_u;
        sum_w_over_u += w_over_u;
    }
    let scaled_mean = sum_wu / sum_w;
    let centred: f64 = nodes()
        .map(|(su, w, _)| w * (su - scaled_mean).powi(2))
        .sum();
    Normalised {
        shape: Shape {
            a,
            mean: ell * scaled_mean,
            excess: 0.5 * sum_w_over_u / (ell * sum_w),
            sd: ell * (centred / sum_w).sqrt(),
        },
        ln_norm: 1.5 * ell.ln() + sum_w.ln(),
    }
}
