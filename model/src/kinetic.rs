//! Friction and noise of the impurity in a maximum-entropy (Maxwellian) fluid: the kinetic
//! theory of the paper's Sec. V and App. B.
//!
//! The values at φ = 0 fix the critical domain (Sec. V.C). For the maximum-entropy fluid
//! f*(v) = (3/2π)^{3/2} e^{−3v²/2} (A28), with ⟨v²⟩ = 1, the speed moments are
//! ⟨v⁻¹⟩ = (6/π)^{1/2}, ⟨v⟩ = (8/3π)^{1/2} and ⟨v³⟩ = (4/3)(8/3π)^{1/2}, so that exactly:
//! γ*(0) = 1, γ*′(0) = 3/10, n1*(0) = n2*(0) = 1 and B(0) = 20/9 (constants below).
//!
//! # Kummer-function forms
//!
//! With u = 3φ/2 and x = u^{1/2}, the closed forms (b6a–b6c) are confluent hypergeometric
//! functions M(a, b, z) = ₁F₁(a; b; z) (DLMF 13.2.2), which follows from
//! erf(x) = (2x/√π) e^{−x²} M(1, 3/2, x²) (DLMF 7.11.4) and Kummer's transformation
//! M(a, b, z) = e^{z} M(b − a, b, −z) (DLMF 13.2.39):
//!
//! | function | M form           | positive-series form      |
//! |----------|------------------|---------------------------|
//! | γ*(φ)    | M(−½, 5/2, −u)   | e^{−u} M(3, 5/2, u)       |
//! | γ*′(φ)   | (3/10) M(½, 7/2, −u) | (3/10) e^{−u} M(3, 7/2, u) |
//! | n1*(φ)   | M(−3/2, 3/2, −u) | e^{−u} M(3, 3/2, u)       |
//! | n2*(φ)   | M(−½, 7/2, −u)   | e^{−u} M(4, 7/2, u)       |
//!
//! (γ*′ by DLMF 13.3.15.) The tables in `assets/reference/kinetic.py` check these identities
//! against (b6a–b6c) to 45 digits.
//!
//! # Evaluation
//!
//! - φ ≤ [`PHI_SERIES`]: the positive series. With w_n = (3)_n u^n / ((3/2)_n n!),
//!   n1* = e^{−u} Σ w_n, γ* = e^{−u} Σ w_n (3/2)/(n + 3/2),
//!   γ*′ = e^{−u} Σ w_n (9/8)/((n + 3/2)(n + 5/2)),
//!   n2* = e^{−u} Σ w_n (5/4)(n + 3)/((n + 3/2)(n + 5/2)):
//!   one loop, every term positive, no cancellation (the closed forms instead cancel terms of
//!   order φ^{−5/2} down to O(1) as φ → 0, losing every digit).
//! - φ > [`PHI_SERIES`]: (b6a–b6c) rewritten in x, v = 1/u, E = e^{−u} and
//!   H = (√π/2) erf(x), ordered so that nothing overflows before the true value does:
//!   - γ*  = (3/16)[(2 + v)E + (4x + (4 − v)/x)H],
//!   - γ*′ = (9/32)[(2 − 2v + 3v²/2)H/x + (v − 3v²/2)E]  (the φ-derivative of (b6a)),
//!   - n1* = [(5 + 2u)E + (3/x + 12x)H]/8 + H x u/2,
//!   - n2* = (5/64)[(4 + 4v − 3v²)E + (8x + (12 − 6v + 3v²)/x)H].
//!
//!   For u ≥ 3/4 (φ ≥ [`PHI_SERIES`]) every term is positive except γ*′'s E-term, negative
//!   for u < 3/2 and at most 40% of the H-term (at u = 3/4), so at most one bit is lost.
//!   E is skipped once negligible (u > 700), and erf(x) = 1 in double beyond x = 6, so the
//!   same formulas are the large-φ asymptotics γ* ≃ (3√π/8)(x + 1/x), γ*′ ≃ (9√π/32)/x,
//!   n1* ≃ (√π/4)x³, n2* ≃ (5√π/16)x. (Evaluated as printed, (b6c)'s 9φ³ overflows beyond
//!   φ ≈ 2.7e102 and (b6a)'s 9φ² beyond φ ≈ 4.5e153, giving ∞/∞ = NaN.)
//!
//! Accuracy (measured against assets/reference/kinetic.json, 30-digit mpmath values, φ from 0
//! through subnormals, every branch switch, to 1e300): see each function.

use crate::erf::erf;
use serde::Serialize;

/// γ*′(0) = ⟨v⁻¹⟩⟨v²⟩/(5⟨v⟩) = 3/10 (Sec. V, below 3.4).
pub const GAMMA_PRIME_0: f64 = 0.3;

/// n1*(0) = 3⟨v³⟩/(4⟨v²⟩⟨v⟩) = 1 (Sec. V, below 3.4).
pub const N1_0: f64 = 1.0;

/// n2*(0) = 1 (Sec. V, below 3.4).
pub const N2_0: f64 = 1.0;

/// B(0) = 2n1*(0)/(3γ*′(0)) = 20/9 (3.15, 1.23).
pub const B_0: f64 = 20.0 / 9.0;

/// The switch from the power series to the closed forms, chosen by measurement (the ignored
/// unit test `kinetic::tests::crossover` prints both branches against the mpmath table): the
/// series' worst error over γ*, γ*′, n1*, n2* is 2–3e−16 up to φ = 0.5 and creeps up (terms peak
/// at n ≈ u) to 6–9e−16 by φ = 3–24; the closed forms are 1.2–2e−15 for φ ≤ 0.2, where their
/// terms start to cancel, and ≤ 4e−16 from φ = 0.25 on. Above 0.5 the closed forms are also the
/// cheaper (one erf and one exp against ~20 terms).
pub const PHI_SERIES: f64 = 0.5;

/// Below this φ the four functions come from their own Taylor series, γ* = M(−½, 5/2, −u),
/// γ*′ = (3/10) M(½, 7/2, −u), n1* = M(−3/2, 3/2, −u), n2* = M(−½, 7/2, −u) (u = 3φ/2, DLMF
/// 13.2.2), whose terms fall by a factor ≤ u: 1 plus a small correction of known sign, so the
/// bounds γ*, n1*, n2* ≥ 1 ≥ γ*′/γ*′(0) (b6.2, b6.1bis) hold exactly in floating point. The
/// positive series e^{−u}·S loses them by an ulp at tiny u, where e^{−u} rounds below 1 − u.
pub const PHI_TAYLOR: f64 = 1e-3;

/// The switch of [`gamma_minus_one`] from its own positive series to γ* − 1 (same measurement):
/// the series stays ≤ 4e−16 to φ = 3, while γ* − 1 from the closed form loses the bits of
/// γ*/(γ* − 1), ~1e−15 near φ = 1; at φ = 2, γ* = 1.50 and the subtraction costs under 2 bits.
pub const GAMMA_MINUS_ONE_SERIES: f64 = 2.0;

/// √π/2.
const SQRT_PI_2: f64 = 0.886_226_925_452_758;
/// Above this u the E-terms of the closed forms are below e^{−700} ≈ 1e−304 of the H-terms and
/// are skipped (which also keeps (5 + 2u)·e^{−u} from becoming ∞·0 when u overflows).
const E_NEGLIGIBLE: f64 = 700.0;
/// A series stops once its next term is below this fraction of its sum (the remaining tail
/// is then below 2^{−55} relative).
const SERIES_STOP: f64 = f64::EPSILON / 8.0;

/// γ*, γ*′, n1*, n2* and B at one φ, computed together.
///
/// The five values share one pass: below [`PHI_SERIES`] one series loop and one
/// exponential, above it one [`erf`] and one exponential.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct KineticPoint {
    /// φ = v0*², the impurity's reduced kinetic energy (b6).
    pub phi: f64,
    /// The friction γ*(φ) (b6a).
    pub gamma: f64,
    /// Its derivative dγ*/dφ.
    pub gamma_prime: f64,
    /// The noise n1*(φ) (b6b).
    pub n1: f64,
    /// The noise n2*(φ) (b6c).
    pub n2: f64,
    /// The ordered-phase width B(φ) (3.15).
    pub b: f64,
}

impl KineticPoint {
    /// γ*, γ*′, n1*, n2* and B at φ (see [`gamma`], [`gamma_prime`], [`n1`], [`n2`], [`b`]
    /// for the formulas and accuracies).
    ///
    /// Domain: φ ≥ 0, subnormals and φ up to `f64::MAX` included. n1* overflows to +∞ for
    /// φ ≳ 3.6e205 and B for φ ≳ 8.2e153, where their true values exceed `f64::MAX`. A
    /// negative or NaN φ (not a kinetic energy) gives NaN in every field but `phi`.
    pub fn at(phi: f64) -> Self {
        let [gamma, gamma_prime, n1, n2] = if phi.is_nan() || phi < 0.0 {
            [f64::NAN; 4]
        } else if phi <= PHI_TAYLOR {
            let u = 1.5 * phi;
            [
                kummer_taylor(-0.5, 2.5, u),
                GAMMA_PRIME_0 * kummer_taylor(0.5, 3.5, u),
                kummer_taylor(-1.5, 1.5, u),
                kummer_taylor(-0.5, 3.5, u),
            ]
        } else if phi <= PHI_SERIES {
            series(1.5 * phi)
        } else {
            closed(phi)
        };
        let b = (2.0 / 3.0 * n1 + 0.8 * phi * n2) / gamma_prime;
        Self {
            phi,
            gamma,
            gamma_prime,
            n1,
            n2,
            b,
        }
    }
}

/// M(a, b, −u) = Σ (a)_n (−u)^n / ((b)_n n!) (DLMF 13.2.2) for u ≤ 1.5e−3: the terms fall by
/// a factor ≤ u(|a|+n)/((b+n)(n+1)) < 2e−3, so the sum is 1 + t1 + … correctly rounded to
/// within an ulp, with the sign of t1.
fn kummer_taylor(a: f64, b: f64, u: f64) -> f64 {
    let (mut sum, mut term, mut n) = (1.0, 1.0f64, 0.0);
    while term.abs() > SERIES_STOP * sum {
        term *= (a + n) * (-u) / ((b + n) * (n + 1.0));
        sum += term;
        n += 1.0;
    }
    sum
}

/// [γ*, γ*′, n1*, n2*] at u = 3φ/2 by the positive series (module docs); used for
/// u ≤ 3/4, accurate (2–9e−16) to u ≈ 40.
fn series(u: f64) -> [f64; 4] {
    let (mut s_g, mut s_gp, mut s_n1, mut s_n2) = (0.0, 0.0, 0.0, 0.0);
    let mut w = 1.0;
    let mut n = 0.0;
    loop {
        let d1 = n + 1.5;
        let d12 = d1 * (n + 2.5);
        s_n1 += w;
        s_g += w * (1.5 / d1);
        s_gp += w * (1.125 / d12);
        s_n2 += w * (1.25 * (n + 3.0) / d12);
        w *= u * (n + 3.0) / ((n + 1.0) * d1);
        n += 1.0;
        // Past the peak (n > u) the terms fall faster than geometrically.
        if w <= SERIES_STOP * s_n1 && n > u {
            break;
        }
    }
    let e = (-u).exp();
    [e * s_g, e * s_gp, e * s_n1, e * s_n2]
}

/// [γ*, γ*′, n1*, n2*] at φ > [`PHI_SERIES`] by the rearranged closed forms (module docs).
fn closed(phi: f64) -> [f64; 4] {
    let u = 1.5 * phi;
    // u = ∞ only for φ > f64::MAX/1.5; x stays finite there.
    let x = if u.is_finite() {
        u.sqrt()
    } else {
        1.224_744_871_391_589 * phi.sqrt()
    };
    let v = 1.0 / u;
    let h = SQRT_PI_2 * erf(x);
    let mut g = (4.0 * x + (4.0 - v) / x) * h;
    let mut gp = (2.0 - 2.0 * v + 1.5 * v * v) * h / x;
    let mut n1 = (3.0 / x + 12.0 * x) * h;
    let mut n2 = (8.0 * x + (12.0 - 6.0 * v + 3.0 * v * v) / x) * h;
    if u < E_NEGLIGIBLE {
        let e = (-u).exp();
        g += (2.0 + v) * e;
        gp += (v - 1.5 * v * v) * e;
        n1 += (5.0 + 2.0 * u) * e;
        n2 += (4.0 + 4.0 * v - 3.0 * v * v) * e;
    }
    [
        3.0 / 16.0 * g,
        9.0 / 32.0 * gp,
        0.125 * n1 + 0.5 * h * x * u,
        5.0 / 64.0 * n2,
    ]
}

/// γ*(φ) − 1 at u = 3φ/2 ≤ 3 (φ ≤ [`GAMMA_MINUS_ONE_SERIES`]), as φ e^{−u} Σ_{n≥1} (3/2) c_n u^{n−1}/n! with
/// c_n = (3)_n/(5/2)_n − 1 > 0, from γ* − 1 = e^{−u}[M(3, 5/2, u) − e^u]. The c_n obey
/// c_{n+1} = ((n + 3)c_n + ½)/(n + 5/2), c_0 = 0, so every operation adds positive numbers.
fn gamma_minus_one_series(phi: f64) -> f64 {
    let u = 1.5 * phi;
    let mut c = 0.2; // c_1
    let mut p = 1.5; // (3/2) u^{n−1}/n! at n = 1
    let mut sum = 0.0;
    let mut n = 1.0;
    loop {
        let term = p * c;
        sum += term;
        c = ((n + 3.0) * c + 0.5) / (n + 2.5);
        p *= u / (n + 1.0);
        n += 1.0;
        if p * c <= SERIES_STOP * sum && n > u {
            break;
        }
    }
    phi * ((-u).exp() * sum)
}

/// The friction γ*(φ) of the maximum-entropy fluid (b6a):
/// γ* = (1 + 3φ)e^{−3φ/2}/(8φ) − (2π/3)^{1/2}(1 − 6φ − 9φ²) erf((3φ/2)^{1/2})/(16φ^{3/2}),
/// = M(−½, 5/2, −3φ/2).
///
/// Domain φ ≥ 0 (γ*(0) = 1; NaN for φ < 0). γ* ≥ 1 and increases (b6.2, b6.1bis); for large φ,
/// γ* ≃ (3√π/8)(3φ/2)^{1/2}. Accuracy: target 1e−13 relative; measured ≤ 4.5e−16
/// (`cargo test -p hcs-model --test kinetic`, 244 φ).
pub fn gamma(phi: f64) -> f64 {
    KineticPoint::at(phi).gamma
}

/// γ*(φ) − 1 without cancellation (needed where γ* ≈ 1, e.g. the deterministic limit at
/// ξ* = 1 + 10⁻⁶, 3.10).
///
/// φ ≤ [`GAMMA_MINUS_ONE_SERIES`]: a series of positive terms (see the source); above,
/// γ*(φ) − 1 with γ* > 1.5, which loses under two bits. Domain φ ≥ 0 (0 at φ = 0, ≃ 3φ/10 as φ → 0; NaN for
/// φ < 0). Accuracy: target 1e−13 relative; measured ≤ 7.1e−16 wherever the result is a normal
/// number (within 2^−1074 where it is subnormal).
pub fn gamma_minus_one(phi: f64) -> f64 {
    if phi.is_nan() || phi < 0.0 {
        f64::NAN
    } else if phi <= GAMMA_MINUS_ONE_SERIES {
        gamma_minus_one_series(phi)
    } else {
        gamma(phi) - 1.0
    }
}

/// The derivative γ*′(φ) = dγ*/dφ of (b6a), = (3/10) M(½, 7/2, −3φ/2).
///
/// Domain φ ≥ 0 (γ*′(0) = 3/10; NaN for φ < 0). γ*′ > 0 (b6.1bis) and decreases like
/// (9√π/32)(3φ/2)^{−1/2}. Accuracy: target 1e−12 relative; measured ≤ 3.9e−16.
pub fn gamma_prime(phi: f64) -> f64 {
    KineticPoint::at(phi).gamma_prime
}

/// The noise n1*(φ) of the maximum-entropy fluid (b6b):
/// n1* = (5 + 3φ)e^{−3φ/2}/8 + (2π/3φ)^{1/2}(3 + 18φ + 9φ²) erf((3φ/2)^{1/2})/16,
/// = M(−3/2, 3/2, −3φ/2).
///
/// Domain φ ≥ 0 (n1*(0) = 1; NaN for φ < 0); n1* ≃ (√π/4)(3φ/2)^{3/2} for large φ and
/// overflows to +∞ beyond φ ≈ 3.6e205. Accuracy: target 1e−13 relative; measured ≤ 4.8e−16.
pub fn n1(phi: f64) -> f64 {
    KineticPoint::at(phi).n1
}

/// The noise n2*(φ) of the maximum-entropy fluid (b6c):
/// n2* = 5(−1 + 2φ + 3φ²)e^{−3φ/2}/(48φ²)
///     + 5(2π/3)^{1/2}(1 − 3φ + 9φ² + 9φ³) erf((3φ/2)^{1/2})/(96φ^{5/2}),
/// = M(−½, 7/2, −3φ/2).
///
/// Domain φ ≥ 0 (n2*(0) = 1; NaN for φ < 0); n2* ≃ (5√π/16)(3φ/2)^{1/2} for large φ.
/// Accuracy: target 1e−13 relative; measured ≤ 4.5e−16.
pub fn n2(phi: f64) -> f64 {
    KineticPoint::at(phi).n2
}

/// The ordered-phase variance coefficient (3.15): B(φ) = [(2/3)n1*(φ) + (4/5)φ n2*(φ)]/γ*′(φ).
///
/// Domain φ ≥ 0 (B(0) = 20/9; NaN for φ < 0); B grows like (32/27)(3φ/2)² and overflows to +∞
/// beyond φ ≈ 8.2e153. Accuracy: target 1e−12 relative; measured ≤ 7.3e−16.
pub fn b(phi: f64) -> f64 {
    KineticPoint::at(phi).b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two branches are independent methods: around the switch, φ ∈ [0.25, 4], they must
    /// agree to the accuracy target, at 2000 log-spaced points. (Measured: 1.8e−15, from the
    /// closed form of γ*′ near φ = 0.26, where its E-term cancels; out to φ = 25 the series'
    /// own error, ~u ε, reaches 1.9e−15.)
    #[test]
    fn series_and_closed_forms_agree() {
        let mut max: f64 = 0.0;
        for k in 0..2000 {
            let phi = 0.25 * 16f64.powf(f64::from(k) / 1999.0);
            for (a, c) in series(1.5 * phi).into_iter().zip(closed(phi)) {
                max = max.max(((a - c) / c).abs());
            }
        }
        eprintln!("series vs closed forms on [0.25, 4]: max rel difference {max:.1e}");
        assert!(max <= 1e-13, "{max:e}");
    }

    /// The measurement behind [`PHI_SERIES`]: the worst relative error of each branch over
    /// [γ*, γ*′, n1*, n2*] against the mpmath table, at every table φ in [0.1, 30].
    /// `cargo test -p hcs-model --lib kinetic::tests::crossover -- --ignored --nocapture`
    #[test]
    #[ignore = "a measurement, printed; the asserted accuracy is in tests/kinetic.rs"]
    fn crossover() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/reference/kinetic.json"
        );
        let table: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let worst = |got: [f64; 4], c: &serde_json::Value| {
            ["gamma", "gamma_prime", "n1", "n2"]
                .iter()
                .zip(got)
                .map(|(k, g)| {
                    let want: f64 = c[*k].as_str().unwrap().parse().unwrap();
                    ((g - want) / want).abs()
                })
                .fold(0.0, f64::max)
        };
        for c in table["cases"].as_array().unwrap() {
            let phi = c["phi"].as_f64().unwrap();
            if (0.1..=30.0).contains(&phi) {
                let (s, k) = (worst(series(1.5 * phi), c), worst(closed(phi), c));
                let want: f64 = c["gamma_minus_one"].as_str().unwrap().parse().unwrap();
                let gs = ((gamma_minus_one_series(phi) - want) / want).abs();
                let gk = ((closed(phi)[0] - 1.0 - want) / want).abs();
                eprintln!(
                    "phi {phi:<20} series {s:.1e}  closed {k:.1e}   gamma-1: series {gs:.1e}  \
                     closed {gk:.1e}"
                );
            }
        }
    }
}
