//! The critical domain of the kinetic theory (Sec. V.C): the scaled order parameter η̄_s(δ)
//! (n1–n4), its width Δη_s(δ) (n6), the normalised shape P*_s(x) (eq. "new", n13) and the
//! equation of state φ̄_s ≈ √h η̄_s((ξ* − 1)/√h) (n8).
//!
//! With γ′ = γ*′(0) = 3/10, n1 = n1*(0) = 1 and B = B(0) = 2n1/(3γ′) = 20/9, the stationary
//! density of the scaled Fokker–Planck equation (3.16) is (1.23)
//! 𝒫_s(η) ∝ η^(1/2) exp[−(η − δ/γ′)²/(2B)]. In u = η/√B it is the weight
//! w_a(u) = u^(1/2) e^(−(u − a)²/2) on u > 0 with a = 2z = δ/(γ′√B) (= √5 δ), so that
//!
//! - η̄_s = √B ⟨u⟩ (n1), with ⟨u⟩ = M_(3/2)(a)/M_(1/2)(a), M_ν(a) = ∫₀^∞ u^ν e^(−(u−a)²/2) du
//!   = Γ(ν+1) e^(−a²/4) D_(−ν−1)(−a) (DLMF 12.5.1);
//! - Δη_s² = B Var u; the identity M_(ν+1) = a M_ν + ν M_(ν−1) (integration by parts) gives
//!   ⟨u²⟩ = a⟨u⟩ + 3/2, which is (n6): Δη_s² = (n1 + δ η̄_s)/γ′ − η̄_s²;
//! - P*_s(x) = ⟨u⟩^(3/2) x^(1/2) e^(−(x⟨u⟩ − a)²/2) / M_(1/2)(a).
//!
//! Everything follows from four numbers of a (the private `Shape`): the mean m = ⟨u⟩, the excess
//! s = m − a = ⟨1/u⟩/2 (integration by parts once more), the variance V = Var u = 3/2 − m s and
//! ln M_(1/2)(a) (plus a²/2 when a < 0, so that it neither under- nor overflows). Each is computed
//! without cancellation: where m s → 3/2 (a → −∞) V comes from its own expansion or a centred
//! quadrature, never from the difference.
//!
//! Two independent methods ([`Method`]) compute the shape:
//!
//! - [`Method::Bessel`]: the paper's Bessel forms (n2–n4), reduced by the recurrences
//!   DLMF 10.29.1 to the orders ±1/4, ±3/4 with exponentially scaled I_ν (1 < a < 12), the
//!   continued fraction of the same three-term recurrence for −10 < a < −2 (where the K
//!   combination cancels; K gives only the normalisation there), the Taylor series in a for
//!   −2 ≤ a ≤ 1 (where I_(−ν)(z²), K_ν(z²) blow up and Ψ1 cancels) and the asymptotic
//!   expansions in 1/a² for a ≥ 12 and a ≤ −10 (where I_ν(z²) overflows and the K combination
//!   and (n6) cancel); see `critical/bessel.rs` and `critical/series.rs`;
//! - [`Method::Moments`]: Gauss–Legendre quadrature of the moments of w_a in v = √u, with the
//!   variance as a centred second moment (see `critical/moments.rs`).
//!
//! The default functions ([`eta_s`], [`width`], [`p_star`]) take in each region the faster
//! method that meets the targets (timed by the ignored test `timing` in
//! `model/tests/critical.rs`; the times are in docs/performance/model.md): the series, the
//! continued fraction and, for 1 < a < 12, the quadrature rather than the I form's four Bessel
//! calls.
//!
//! Accuracy (relative, against the mpmath table `assets/reference/critical.json`: 866 δ in
//! [−1e4, 1e4], every 1/40 over |δ| ≤ 10 and every branch switch, and 224 P*_s points): default
//! η̄_s ≤ 1.2e-14, Δη_s ≤ 5.2e-14, P*_s ≤ 9.6e-14; Bessel 1.2e-14, 5.2e-14, 1.4e-13; Moments
//! 1.5e-15, 1.3e-15, 7.9e-13 (P*_s at x = 50, δ = −1, where the exponent −(x⟨u⟩ − a)²/2 ≈ −360 amplifies the
//! rounding of ⟨u⟩). The two methods agree to 8.1e-15, 3.2e-14 and 3.6e-13 on 2001 δ over
//! [−1e4, 1e4]. The targets are 1e-12, 1e-11 and 1e-10.

mod bessel;
mod moments;
mod series;

use crate::kinetic::{B_0, GAMMA_PRIME_0, N1_0};

/// Γ(5/4)/Γ(3/4) = 0.73966877979715972307770531… (mpmath, 40 digits).
const GAMMA_RATIO: f64 = 0.739_668_779_797_159_7;

/// λ1 = 2B(0)[Γ(5/4)/Γ(3/4)]² ≈ 2.4315995724738629 (below n7.2): η̄_s(0) = √λ1 (n7).
pub const LAMBDA1: f64 = 2.0 * B_0 * GAMMA_RATIO * GAMMA_RATIO;

/// λ2 = 3B(0)/2 − λ1 ≈ 0.90173376085947040 (below n7.2): Δη_s(0) = √λ2 (n7.2).
pub const LAMBDA2: f64 = 1.5 * B_0 - LAMBDA1;

/// How the shape of the critical distribution is computed; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The Bessel forms (n2–n4) with exponentially scaled I_ν, K_ν (complex-bessel) and the
    /// continued fraction of their recurrence, the Taylor series in a near δ = 0 and the
    /// asymptotic expansions in 1/a² for δ ≤ −4.47 and δ ≥ 5.37.
    Bessel,
    /// Gauss–Legendre quadrature of the moments in (n1) (96 nodes, in w ∝ √u for a < 20 and
    /// in t = u − a beyond), for every finite δ.
    Moments,
}

/// The moments of the weight w_a(u) = u^(1/2) e^(−(u−a)²/2) on u > 0 that fix the critical
/// distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Shape {
    /// a = δ/(γ′√B).
    a: f64,
    /// m = ⟨u⟩ = M_(3/2)/M_(1/2).
    mean: f64,
    /// s = m − a = ⟨1/u⟩/2 > 0.
    excess: f64,
    /// √V, the standard deviation of u (V = Var u = 3/2 − m s), kept as a root so that it does
    /// not underflow for |a| > 1e154.
    sd: f64,
}

/// A [`Shape`] with the normalisation that P*_s needs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Normalised {
    shape: Shape,
    /// ln M_(1/2)(a) for a > 0, ln M_(1/2)(a) + a²/2 for a ≤ 0.
    ln_norm: f64,
}

/// √B(0).
fn sqrt_b() -> f64 {
    B_0.sqrt()
}

/// a = 2z = δ/(γ*′(0)√B(0)) (below n1).
fn scaled_a(delta: f64) -> f64 {
    delta / (GAMMA_PRIME_0 * sqrt_b())
}

/// The shape and its normalisation at finite a by `method`; `None` is the default choice per
/// region: the series where they apply, else the continued fraction (a < 0) or the quadrature
/// (a > 0; four Bessel calls cost more, see the module docs).
fn normalised_with(method: Option<Method>, a: f64) -> Normalised {
    match method {
        Some(Method::Moments) => moments::normalised(a),
        Some(Method::Bessel) => series::normalised(a).unwrap_or_else(|| bessel::normalised(a)),
        None => series::normalised(a).unwrap_or_else(|| {
            if a > 0.0 {
                moments::normalised(a)
            } else {
                bessel::normalised(a)
            }
        }),
    }
}

/// The shape at finite a by `method`, as [`normalised_with`] but without the normalisation
/// where it costs extra (the K form for a < 0).
fn shape_with(method: Option<Method>, a: f64) -> Shape {
    if method == Some(Method::Moments) {
        return moments::normalised(a).shape;
    }
    match series::normalised(a) {
        Some(n) => n.shape,
        None if a < 0.0 => bessel::normal_shape(a),
        None if method.is_none() => moments::normalised(a).shape,
        None => bessel::normalised(a).shape,
    }
}

/// Where δ lies: at finite a = δ/(γ′√B), or in one of the limits δ → ±∞ (reached also by
/// finite |δ| > 8e307, where a overflows); NaN is nowhere.
enum Place {
    Finite(f64),
    NormalLimit,
    OrderedLimit,
    Nowhere,
}

fn place(delta: f64) -> Place {
    let a = scaled_a(delta);
    if a.is_nan() {
        Place::Nowhere
    } else if a == f64::NEG_INFINITY {
        Place::NormalLimit
    } else if a == f64::INFINITY {
        Place::OrderedLimit
    } else {
        Place::Finite(a)
    }
}

/// η̄_s(δ) by `method` (`None`: the default choice per region).
fn eta(method: Option<Method>, delta: f64) -> f64 {
    match place(delta) {
        Place::Nowhere => f64::NAN,
        Place::Finite(a) => sqrt_b() * shape_with(method, a).mean,
        // n1*(0)/|δ| (n7), exact to rounding for |δ| > 8e307; 0 at δ = −∞.
        Place::NormalLimit => N1_0 / delta.abs(),
        Place::OrderedLimit => f64::INFINITY,
    }
}

/// Δη_s(δ) by `method` (`None`: the default choice per region).
fn spread(method: Option<Method>, delta: f64) -> f64 {
    match place(delta) {
        Place::Nowhere => f64::NAN,
        Place::Finite(a) => sqrt_b() * shape_with(method, a).sd,
        // √(2/3) n1*(0)/|δ| (n7.2); 0 at δ = −∞.
        Place::NormalLimit => (2.0_f64 / 3.0).sqrt() * N1_0 / delta.abs(),
        Place::OrderedLimit => sqrt_b(),
    }
}

/// P*_s(x) by `method` (`None`: the default choice per region).
fn shape_density(method: Option<Method>, delta: f64, x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    match place(delta) {
        Place::Nowhere => f64::NAN,
        _ if x <= 0.0 || x == f64::INFINITY => 0.0,
        Place::Finite(a) => normalised_with(method, a).p_star(x),
        Place::NormalLimit => {
            // 3 (3x/(2π))^(1/2) e^(−3x/2) (n13), in logs so that large x underflows cleanly.
            const LN_3_SQRT_3_OVER_2PI: f64 = 0.728_979_899_797_491_9;
            (LN_3_SQRT_3_OVER_2PI + 0.5 * x.ln() - 1.5 * x).exp()
        }
        // The Dirac mass at x = 1, pointwise.
        Place::OrderedLimit if x == 1.0 => f64::INFINITY,
        Place::OrderedLimit => 0.0,
    }
}

/// The scaled order parameter in the critical domain (n1–n4),
/// η̄_s(δ) = √B(0) ∫₀^∞ u^(3/2) e^(−(u−2z)²/2) du / ∫₀^∞ u^(1/2) e^(−(u−2z)²/2) du,
/// z = δ/(2γ*′(0)√B(0)).
///
/// Domain: every δ, with η̄_s(−∞) = 0 and η̄_s(+∞) = +∞ (n7: η̄_s ≈ n1*(0)/|δ| as δ → −∞,
/// √λ1 at 0, δ/γ*′(0) as δ → +∞); NaN for NaN. Accuracy: relative error ≤ 1e-12 (measured
/// ≤ 1.2e-14 against the mpmath table over δ ∈ [−1e4, 1e4], every 1/40 over |δ| ≤ 10).
pub fn eta_s(delta: f64) -> f64 {
    eta(None, delta)
}

/// η̄_s(δ) by a chosen `method` (see [`eta_s`]); both methods meet the same accuracy target.
pub fn eta_s_with(method: Method, delta: f64) -> f64 {
    eta(Some(method), delta)
}

/// The width of the critical distribution (n6),
/// Δη_s(δ) = [(n1*(0) + δ η̄_s)/γ*′(0) − η̄_s²]^(1/2) = √B(0) (Var u)^(1/2).
///
/// Computed without the cancellation of (n6) as δ → −∞ (where Δη_s ≈ √(2/3) n1*(0)/|δ|).
/// Domain: every δ; 0 at δ = −∞ and √B(0) at +∞ (n7.2); NaN for NaN. Accuracy: relative error
/// ≤ 1e-11 (measured ≤ 5.2e-14 against the mpmath table over δ ∈ [−1e4, 1e4], every 1/40 over
/// |δ| ≤ 10).
pub fn width(delta: f64) -> f64 {
    spread(None, delta)
}

/// Δη_s(δ) by a chosen `method` (see [`width`]).
pub fn width_with(method: Method, delta: f64) -> f64 {
    spread(Some(method), delta)
}

/// The shape of the stationary distribution in the critical domain, normalised to mean 1
/// (eq. "new"): P*_s(x) = η̄_s 𝒫_s(x η̄_s)
/// ∝ x^(1/2) exp[−(x η̄_s/√B(0) − 2z)²/2], with ∫₀^∞ P*_s dx = 1 and ∫₀^∞ x P*_s dx = 1.
///
/// Domain: every δ and x (0 for x ≤ 0 and x = +∞; NaN for NaN). Limits (n13): at δ = −∞ the
/// Maxwell–Boltzmann form 3(3x/(2π))^(1/2) e^(−3x/2); at δ = +∞ the distribution is the Dirac
/// mass at x = 1 (the pointwise limit: +∞ at x = 1, 0 elsewhere); for large finite δ it
/// approaches (2/π)^(1/2) z e^(−2z²(x−1)²).
///
/// Accuracy: relative error ≤ 1e-10 where P*_s ≥ 2.2e-308 (f64::MIN_POSITIVE); below that the
/// value is the subnormal rounding of the exponential, and 0 where it underflows. Measured
/// ≤ 9.6e-14 against the mpmath table (the largest errors are in the far tails, where the
/// exponent is large and its rounding is amplified by its size).
pub fn p_star(delta: f64, x: f64) -> f64 {
    shape_density(None, delta, x)
}

/// P*_s(x) by a chosen `method` (see [`p_star`]).
pub fn p_star_with(method: Method, delta: f64, x: f64) -> f64 {
    shape_density(Some(method), delta, x)
}

/// The order parameter in the critical domain of the kinetic theory (n8):
/// φ̄_s(ξ*, h) = √h η̄_s((ξ* − 1)/√h), for h > 0 small and ξ* near 1.
///
/// Where |δ| is large the expansions are written in ξ* − 1 and h directly, so that tiny h
/// neither overflows δ nor loses the limits (n9): φ̄_s → h n1*(0)/(1 − ξ*) for ξ* < 1 and
/// (ξ* − 1)/γ*′(0) for ξ* > 1. At h = 0 the value is that limit (0 for ξ* ≤ 1). NaN for h < 0
/// or NaN input. Accuracy: relative error ≤ 1e-12 (that of [`eta_s`]).
pub fn phi_s_critical(xi: f64, h: f64) -> f64 {
    if xi.is_nan() || h.is_nan() || h < 0.0 {
        return f64::NAN;
    }
    let dxi = xi - 1.0;
    if h == 0.0 {
        return (dxi / GAMMA_PRIME_0).max(0.0);
    }
    // |a| ≥ 10 (this includes every δ = (ξ* − 1)/√h that overflows) by the expansions in
    // ξ* − 1 and h, else √h η̄_s(δ).
    series::phi_far(dxi, h).unwrap_or_else(|| h.sqrt() * eta_s(dxi / h.sqrt()))
}

impl Normalised {
    /// P*_s(x) for x > 0 finite.
    fn p_star(&self, x: f64) -> f64 {
        let Shape {
            a, mean: m, excess, ..
        } = self.shape;
        // −(x m − a)²/2, written for each sign of a without the large cancelling terms.
        let exponent = if a > 0.0 {
            let t = x * excess + (x - 1.0) * a;
            -0.5 * t * t
        } else {
            let xm = x * m;
            -xm * (0.5 * xm - a)
        };
        (1.5 * m.ln() + 0.5 * x.ln() + exponent - self.ln_norm).exp()
    }
}
