//! The critical shape by quadrature of the moments in (n1): M_ν(a) = ∫₀^∞ u^ν e^(−(u−a)²/2) du.
//!
//! In v = √u (du = 2v dv) the integrands 2v^(2ν+1) e^(−(v²−a)²/2) are entire functions of v,
//! so Gauss–Legendre converges geometrically; the √u branch point at u = 0 is gone. The range
//! is cut where the exponent has fallen by 50 below its maximum (a relative weight 2e-22):
//! u ∈ [max(0, a − 10), a + 10] for a > 0, and u(b + u/2) ≤ 50 for a = −b ≤ 0, where the weight
//! is written e^(a²/2) e^(−(u−a)²/2) = e^(−u(b + u/2)) so that it neither under- nor
//! overflows. For a > 0 the offset t = u − a = (v − √a)(v + √a) is formed from v − √a without
//! cancellation, so the Gaussian is exact to rounding even at a = 2e4.
//!
//! Every output is a ratio of sums of positive terms: m = ΣuW/ΣW, s = ½Σ(W/u)/ΣW, and the
//! variance is the centred second moment Σ(u − m)²W/ΣW (for a > 0 in t: Σ(t − s)²W/ΣW), so
//! there is no cancellation anywhere; the error of m enters V only at second order.
//! Domain: finite a with |a| ≤ 1e100.

use super::{Normalised, Shape};
use crate::quadrature::GaussLegendre;
use std::sync::OnceLock;

/// The drop of the exponent at the ends of the range.
const EXPONENT_DROP: f64 = 50.0;
/// Gauss–Legendre nodes per panel.
const NODES: usize = 32;
/// Panels over the range in v.
const PANELS: usize = 3;

fn rule() -> &'static GaussLegendre {
    static RULE: OnceLock<GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| GaussLegendre::new(NODES))
}

/// One quadrature node: u, t = u − a (a > 0) and the weights W = 2v·√u·e^E dv-weight and
/// W/u.
struct Node {
    u: f64,
    t: f64,
    w: f64,
    w_over_u: f64,
}

/// The shape and its normalisation at finite a by quadrature.
pub(super) fn normalised(a: f64) -> Normalised {
    let half_width = (2.0 * EXPONENT_DROP).sqrt();
    let root_a = a.max(0.0).sqrt();
    // The range in v and v_lo − √a.
    let (v_lo, v_hi, lo_minus_root) = if a > 0.0 {
        let u_lo = (a - half_width).max(0.0);
        let v_lo = u_lo.sqrt();
        (v_lo, (a + half_width).sqrt(), (u_lo - a) / (v_lo + root_a))
    } else {
        let b = -a;
        let u_hi = 2.0 * EXPONENT_DROP / (b + b.hypot((2.0 * EXPONENT_DROP).sqrt()));
        (0.0, u_hi.sqrt(), 0.0)
    };
    let panel = (v_hi - v_lo) / PANELS as f64;
    let rule = rule();
    let nodes = (0..PANELS).flat_map(|p| {
        rule.nodes()
            .iter()
            .zip(rule.weights())
            .map(move |(&xi, &wi)| {
                let offset = panel * (p as f64 + 0.5 * (1.0 + xi));
                let v = v_lo + offset;
                let u = v * v;
                let (t, exponent) = if a > 0.0 {
                    let t = (lo_minus_root + offset) * (v + root_a);
                    (t, -0.5 * t * t)
                } else {
                    (u - a, -u * (0.5 * u - a))
                };
                let dv = 0.5 * panel * wi;
                let w_over_u = 2.0 * dv * exponent.exp();
                Node {
                    u,
                    t,
                    w: w_over_u * u,
                    w_over_u,
                }
            })
    });
    let (mut sum_w, mut sum_wu, mut sum_w_over_u) = (0.0, 0.0, 0.0);
    let collected: Vec<Node> = nodes.collect();
    for n in &collected {
        sum_w += n.w;
        sum_wu += n.w * n.u;
        sum_w_over_u += n.w_over_u;
    }
    let excess = 0.5 * sum_w_over_u / sum_w;
    let (mean, var) = if a > 0.0 {
        let var = collected
            .iter()
            .map(|n| n.w * (n.t - excess).powi(2))
            .sum::<f64>()
            / sum_w;
        (a + excess, var)
    } else {
        let mean = sum_wu / sum_w;
        let var = collected
            .iter()
            .map(|n| n.w * (n.u - mean).powi(2))
            .sum::<f64>()
            / sum_w;
        (mean, var)
    };
    Normalised {
        shape: Shape {
            a,
            mean,
            excess,
            var,
        },
        ln_norm: sum_w.ln(),
    }
}
