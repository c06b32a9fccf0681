//! Series for the shape of the critical distribution where the Bessel forms fail: the Taylor
//! series in a = 2z about the critical point (−2 ≤ a ≤ 1), and the asymptotic expansions in 1/a²
//! deep in the normal phase (a ≤ −10) and the ordered phase (a ≥ 12).
//!
//! **Taylor series.** With μ_p = ∫₀^∞ u^p e^(−u²/2) du = 2^((p−1)/2) Γ((p+1)/2), so that
//! μ_(p+2) = (p+1) μ_p, expanding e^(au) in M_ν(a) = e^(−a²/2) ∫₀^∞ u^ν e^(au − u²/2) du gives
//! T_ν(a) = e^(a²/2) M_ν(a) = Σ_k μ_(ν+k) a^k/k!, an entire function (equivalently the Maclaurin
//! series of D_(−ν−1)(−a), DLMF 12.4.1). Then m = T_(3/2)/T_(1/2) and s = T_(−1/2)/(2T_(1/2)).
//! For −2 ≤ a ≤ 1 at most 60 terms reach 1e-18 relative, and the alternating sum for a < 0
//! loses at most a factor T_ν(2)/T_ν(−2) ≈ 40.
//!
//! **Normal phase, a = −b → −∞.** Expanding e^(−u²/2) in
//! e^(b²/2) M_ν(−b) = ∫₀^∞ u^ν e^(−bu) e^(−u²/2) du (Watson's lemma) gives
//! e^(b²/2) M_ν(−b) ~ Γ(ν+1) b^(−ν−1) Σ_k (−1/2)^k (ν+1)_(2k)/k! b^(−2k), and by series
//! division in y = 1/b² (exact rationals, `assets/reference/critical.py --coefficients`):
//!
//! - b m = (3/2)(1 − 5/2 y + 15 y² − 1035/8 y³ + 5625/4 y⁴ − …)    ([`MEAN_NEG`]),
//! - b² V = 3/2 − 45/4 y + 225/2 y² − 21735/16 y³ + 151875/8 y⁴ − … ([`VAR_NEG`]),
//! - b^(3/2) e^(b²/2) M_(1/2)(−b)/Γ(3/2) = 1 − 15/8 y + 945/128 y² − 45045/1024 y³ + … ([`NORM_NEG`]).
//!
//! So η̄_s = √B m → n1*(0)/|δ| and Δη_s = √(BV) → √(2/3) n1*(0)/|δ| (n7, n7.2). The series are
//! divergent (the coefficients grow like (2k)!/k!) with the optimal truncation error ~e^(−b²/2);
//! 36 terms give relative error < 1e-17 for b ≥ 10. V comes from its own series: the
//! difference 3/2 − m s loses a factor b² there.
//!
//! **Ordered phase, a → +∞.** Expanding (a+t)^ν about t = 0 in M_ν(a) = ∫_(−a)^∞ (a+t)^ν
//! e^(−t²/2) dt gives M_ν(a) ~ (2π)^(1/2) a^ν Σ_k C(ν, 2k) (2k−1)!! a^(−2k), exact up to terms
//! O(e^(−a²/2)); in y = 1/a²:
//!
//! - a s = 1/2 + 1/4 y + 1/2 y² + 31/16 y³ + 91/8 y⁴ + … ([`EXCESS_POS`]),
//! - V = 1 − 1/2 y − 3/4 y² − 5/2 y³ − 217/16 y⁴ − … ([`VAR_POS`]),
//! - M_(1/2)(a)/(2πa)^(1/2) = 1 − 1/8 y − 15/128 y² − 315/1024 y³ − … ([`NORM_POS`]).
//!
//! So η̄_s = √B (a + s) → δ/γ*′(0) and Δη_s → √B(0) (n7, n7.2). 24 terms give relative error
//! < 1e-17 for a ≥ 12.

use super::{Normalised, Shape};
use crate::kinetic::{B_0, GAMMA_PRIME_0};

/// The Taylor series is used for −2 ≤ a ≤ 1: further out on the ordered side it needs many
/// terms, and on the normal side the alternating sum loses more than 6 bits.
pub(super) const TAYLOR_NEG: f64 = 2.0;
/// See [`TAYLOR_NEG`].
pub(super) const TAYLOR_POS: f64 = 1.0;
/// b = −a at or above which the normal-phase expansion is used.
pub(super) const NORMAL_MIN: f64 = 10.0;
/// a at or above which the ordered-phase expansion is used.
pub(super) const ORDERED_MIN: f64 = 12.0;

/// The shape from a series, where one applies (−2 ≤ a ≤ 1, a ≤ −10 or a ≥ 12).
pub(super) fn normalised(a: f64) -> Option<Normalised> {
    if (-TAYLOR_NEG..=TAYLOR_POS).contains(&a) {
        Some(taylor(a))
    } else if a <= -NORMAL_MIN {
        Some(normal_phase(-a))
    } else if a >= ORDERED_MIN {
        Some(ordered_phase(a))
    } else {
        None
    }
}

/// μ_(−1/2) = 2^(−3/4) Γ(1/4), μ_(1/2) = 2^(−1/4) Γ(3/4), μ_(3/2) = 2^(1/4) Γ(5/4) (mpmath).
const MU: [f64; 3] = [
    2.155_800_549_540_928,
    1.030_448_512_294_995_6,
    1.077_900_274_770_464,
];

/// The Taylor series T_(−1/2), T_(1/2), T_(3/2) at −2 ≤ a ≤ 1.
fn taylor(a: f64) -> Normalised {
    // c_j = μ_(j − 1/2), c_(j+2) = (j + 1/2) c_j; term_k = a^k/k!.
    let mut c = MU;
    let mut term = 1.0;
    let (mut t_m, mut t_h, mut t_p) = (0.0, 0.0, 0.0);
    for k in 0..60 {
        let (dm, dh, dp) = (c[0] * term, c[1] * term, c[2] * term);
        t_m += dm;
        t_h += dh;
        t_p += dp;
        if dm.abs().max(dh.abs()).max(dp.abs()) <= 1e-18 * t_h.abs() {
            break;
        }
        let next = (f64::from(k) + 1.5) * c[1];
        c = [c[1], c[2], next];
        term *= a / f64::from(k + 1);
    }
    let mean = t_p / t_h;
    let excess = 0.5 * t_m / t_h;
    let ln_t = t_h.ln();
    Normalised {
        shape: Shape {
            a,
            mean,
            excess,
            sd: (1.5 - mean * excess).sqrt(),
        },
        ln_norm: if a > 0.0 { ln_t - 0.5 * a * a } else { ln_t },
    }
}

/// Σ c_k y^k by Horner's rule.
fn horner(c: &[f64], y: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * y + ck)
}

/// ln Γ(3/2) (mpmath).
const LN_GAMMA_3_2: f64 = -0.120_782_237_635_245_22;
/// ln (2π)^(1/2) (mpmath).
const LN_SQRT_2PI: f64 = 0.918_938_533_204_672_8;

/// The normal-phase expansion at a = −b, b ≥ 10.
fn normal_phase(b: f64) -> Normalised {
    let y = (1.0 / b) / b;
    let mean = 1.5 * horner(&MEAN_NEG, y) / b;
    Normalised {
        shape: Shape {
            a: -b,
            mean,
            excess: b + mean,
            sd: horner(&VAR_NEG, y).sqrt() / b,
        },
        ln_norm: LN_GAMMA_3_2 - 1.5 * b.ln() + horner(&NORM_NEG, y).ln(),
    }
}

/// The ordered-phase expansion at a ≥ 12.
fn ordered_phase(a: f64) -> Normalised {
    let y = (1.0 / a) / a;
    let excess = horner(&EXCESS_POS, y) / a;
    Normalised {
        shape: Shape {
            a,
            mean: a + excess,
            excess,
            sd: horner(&VAR_POS, y).sqrt(),
        },
        ln_norm: LN_SQRT_2PI + 0.5 * a.ln() + horner(&NORM_POS, y).ln(),
    }
}

/// φ̄_s = √h η̄_s((ξ*−1)/√h) (n8) from the expansions written in d = ξ* − 1 and h, when
/// |a| = |d|/(γ′√(Bh)) is in their range; `None` otherwise.
///
/// Ordered phase: φ̄_s = d/γ′ + (hBγ′/d) Σ σ_k y^k; normal phase:
/// φ̄_s = (3/2)Bγ′ h/|d| Σ ρ_k y^k; y = γ′² B h/d² = 1/a².
pub(super) fn phi_far(d: f64, h: f64) -> Option<f64> {
    let a = d / (GAMMA_PRIME_0 * (B_0 * h).sqrt());
    let y = GAMMA_PRIME_0 * GAMMA_PRIME_0 * B_0 * (h / d) / d;
    if a >= ORDERED_MIN {
        Some(d / GAMMA_PRIME_0 + h * B_0 * GAMMA_PRIME_0 / d * horner(&EXCESS_POS, y))
    } else if a <= -NORMAL_MIN {
        Some(1.5 * B_0 * GAMMA_PRIME_0 * h / -d * horner(&MEAN_NEG, y))
    } else {
        None
    }
}

/// ρ_k: b⟨u⟩ = (3/2) Σ ρ_k b^(−2k).
const MEAN_NEG: [f64; 36] = [
    1.0,
    -2.5,
    15.0,
    -129.375,
    1406.25,
    -18182.8125,
    270928.125,
    -4559609.1796875,
    85468953.515625,
    -1765791417.4804688,
    39875473467.77344,
    -977509500111.6943,
    25860960862402.586,
    -734637364275450.2,
    2.2308360339885124e+16,
    -7.212856489221678e+17,
    2.4743024068454515e+19,
    -8.976774602491663e+20,
    3.4344735098134424e+22,
    -1.3820988486110894e+24,
    5.836140856170379e+25,
    -2.580347746967199e+27,
    1.1921570189241875e+29,
    -5.745106963885737e+30,
    2.88297472222083e+32,
    -1.504130085079555e+34,
    8.147135098457843e+35,
    -4.575270072650246e+37,
    2.6605902046251103e+39,
    -1.6002275266269439e+41,
    9.943827065045746e+42,
    -6.377472199468391e+44,
    4.2174385395359866e+46,
    -2.8731656190367985e+48,
    2.0147133483729497e+50,
    -1.4529684056755345e+52,
];
/// v_k: b² Var u = Σ v_k b^(−2k).
const VAR_NEG: [f64; 36] = [
    1.5,
    -11.25,
    112.5,
    -1358.4375,
    18984.375,
    -300016.40625,
    5283098.4375,
    -102591206.54296875,
    2179458314.6484375,
    -50325055398.19336,
    1256077414234.8633,
    -33724077753853.453,
    969786032340097.0,
    -2.9752813253155736e+16,
    9.704136747850029e+17,
    -3.35397826748808e+19,
    1.2247796913884983e+21,
    -4.7128066663081235e+22,
    1.9061327979464605e+24,
    -8.085278264374871e+25,
    3.5892266265447833e+27,
    -1.6643242967938435e+29,
    8.047059877738266e+30,
    -4.050300409539445e+32,
    2.11898642083231e+34,
    -1.1506595150858596e+36,
    6.476972403273986e+37,
    -3.7745978099364525e+39,
    2.2748046249544692e+41,
    -1.4162013610648452e+43,
    9.098601764516858e+44,
    -6.026711228497629e+46,
    4.112002576047587e+48,
    -2.8875314471319824e+50,
    2.0852283155660031e+52,
    -1.5474113520444444e+54,
];
/// p_k: b^(3/2) e^(b²/2) M_(1/2)(−b) / Γ(3/2) = Σ p_k b^(−2k).
const NORM_NEG: [f64; 36] = [
    1.0,
    -1.875,
    7.3828125,
    -43.9892578125,
    350.5393981933594,
    -3496.6304969787598,
    41886.71949505806,
    -585666.0957969725,
    9361506.500004733,
    -168377096.076474,
    3365437207.828524,
    -74001374967.59312,
    1775262151566.3225,
    -46139746112343.94,
    1291500929126770.0,
    -3.8734265366060376e+16,
    1.2391938802657597e+18,
    -4.2123480209328e+19,
    1.5161527633676875e+21,
    -5.760383031873944e+22,
    2.3037931888100855e+24,
    -9.67456008753283e+25,
    4.2562567476003804e+27,
    -1.957646785594675e+29,
    9.39568496315361e+30,
    -4.697372697328647e+32,
    2.4424079673850636e+34,
    -1.3187872279449998e+36,
    7.384619732193809e+37,
    -4.2827611420977455e+39,
    2.5694782368777265e+41,
    -1.592972898870768e+43,
    1.0194404297734295e+45,
    -6.72792068482669e+46,
    4.574738715656972e+48,
    -3.202153717434321e+50,
];
/// σ_k: a (⟨u⟩ − a) = Σ σ_k a^(−2k).
const EXCESS_POS: [f64; 24] = [
    0.5,
    0.25,
    0.5,
    1.9375,
    11.375,
    89.78125,
    890.1875,
    10622.23046875,
    148132.2734375,
    2363437.779296875,
    42451699.66015625,
    847634668.4584961,
    18623397905.881836,
    446480052588.6155,
    11598058254582.021,
    324498716396016.1,
    9728609555815860.0,
    3.111392046406718e+17,
    1.0573482599153848e+19,
    3.8047840457129125e+20,
    1.4452532687586711e+22,
    5.778989681001136e+23,
    2.426409900150332e+25,
    1.0673151512193311e+27,
];
/// w_k: Var u = Σ w_k a^(−2k).
const VAR_POS: [f64; 24] = [
    1.0,
    -0.5,
    -0.75,
    -2.5,
    -13.5625,
    -102.375,
    -987.59375,
    -11572.4375,
    -159333.45703125,
    -2518248.6484375,
    -44905317.806640625,
    -891485692.8632812,
    -19495597374.54541,
    -465584947647.0459,
    -12054961419892.617,
    -336343689382878.6,
    -1.00594602082765e+16,
    -3.210441153419233e+17,
    -1.0889872162423513e+19,
    -3.912188561686924e+20,
    -1.483865777828036e+22,
    -5.925538401910552e+23,
    -2.4849655628304883e+25,
    -1.0918844550676493e+27,
];
/// P_k: M_(1/2)(a) / (2πa)^(1/2) = Σ P_k a^(−2k).
const NORM_POS: [f64; 24] = [
    1.0,
    -0.125,
    -0.1171875,
    -0.3076171875,
    -1.374664306640625,
    -8.763484954833984,
    -72.8464686870575,
    -747.9771338403225,
    -9151.032746827696,
    -130020.92361117684,
    -2104713.700955925,
    -38243604.634415045,
    -770847655.9124283,
    -17069828380.445408,
    -411962018860.21375,
    -10762507742723.084,
    -302611448172346.7,
    -9111719707836468.0,
    -2.925241681203333e+17,
    -9.974689232682154e+18,
    -3.6002393949212154e+20,
    -1.3713054695298129e+22,
    -5.496909140643653e+23,
    -2.3131830150002067e+25,
];
