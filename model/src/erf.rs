//! The error function erf(x) = (2/√π) ∫₀ˣ e^{−t²} dt (DLMF 7.2.1) and its complement
//! erfc(x) = 1 − erf(x) (DLMF 7.2.2), to about one ulp for every real x.
//!
//! Written by hand because the crate the model already depends on is not accurate enough:
//! statrs 0.19.1's `erf` is only ~1e-10 relative for x ≥ 0.5 (it keeps 10-digit constants; fixed
//! upstream but not released; measured in `model/tests/erf.rs`), and the friction and noise
//! functions of [`crate::kinetic`] need 1e-13.
//!
//! Method: the piecewise rational approximations of Sun Microsystems' fdlibm `s_erf.c`
//! (K. C. Ng, 1993; as distributed in FreeBSD msun), whose published coefficients are used here
//! bit for bit (given as IEEE-754 bit patterns). With a = |x|:
//!
//! 1. a < 0.84375: erf(x) = x + x·R(x²), R = P/Q a rational minimax fit of (erf(x) − x)/x
//!    (error ≤ 2^−57.9); x + x·R is one fused multiply-add, which brings the worst case from
//!    one ulp (fdlibm's separate multiply and add) to about half an ulp. erfc = 1 − erf for x < 1/4, else ½ − ((x − ½) + x·R), so that no
//!    digits are lost where erfc is still ≥ 0.23.
//! 2. 0.84375 ≤ a < 1.25: with s = a − 1, erf(a) = c + P₁(s)/Q₁(s) where c is erf(1) rounded to
//!    24 bits, so c, 1 − c and 1 + c are exact (fit error ≤ 2^−59.06).
//! 3. 1.25 ≤ a < 28: erfc(a) = exp(−a² − 0.5625 + R(1/a²)/S(1/a²))/a (DLMF 7.12.1's form
//!    e^{−a²}/(a√π)·(1 + …), with the series replaced by a rational fit of
//!    log(a·erfc(a)) + a² + 0.5625, one on [1.25, 1/0.35), error ≤ 2^−62.57, and one on
//!    [1/0.35, 28), error ≤ 2^−61.52). The exponential is split as
//!    exp(−z² − 0.5625)·exp((z − a)(z + a) + R/S), with z = a cut to 21 significant bits so
//!    that z² and −z² − 0.5625 are exact: the large argument carries no rounding error.
//!    erf = 1 − erfc for a < 6; erf rounds to ±1 beyond 6.
//! 4. a ≥ 28: erfc(x) underflows to 0 (its value is below 1e−342); erfc(−x) = 2 − erfc(x).
//!
//! Accuracy, measured against 30-digit mpmath values (assets/reference/erf.json, 656 points:
//! tiny, subnormal, both sides of every branch point, the underflow edge, negative x, a grid and
//! a random sample; `cargo test -p hcs-model --test erf`): erf ≤ 1.2e−16 relative everywhere
//! (about half an ulp), erfc ≤ 3.1e−16 relative wherever it is a normal number (x < 26.5;
//! beyond, where erfc is subnormal, within 2·2^−1074 absolute).

/// Reads an IEEE-754 binary64 bit pattern (the way the fdlibm coefficients are published).
const fn b(bits: u64) -> f64 {
    f64::from_bits(bits)
}

/// erf(1) rounded to 24 bits (0.845062911510467529296875).
const ERX: f64 = b(0x3FEB_0AC1_6000_0000);
/// 2/√π − 1, the linear term of erf below 2^−28.
const EFX: f64 = b(0x3FC0_6EBA_8214_DB69);

/// Numerator of R on [0, 0.84375), in powers of x² (pp0 … pp4).
const PP: [f64; 5] = [
    b(0x3FC0_6EBA_8214_DB68),
    b(0xBFD4_CD7D_691C_B913),
    b(0xBF9D_2A51_DBD7_194F),
    b(0xBF77_A291_2366_68E4),
    b(0xBEF8_EAD6_1200_16AC),
];
/// Denominator of R on [0, 0.84375) without its leading 1 (qq1 … qq5).
const QQ: [f64; 5] = [
    b(0x3FD9_7779_CDDA_DC09),
    b(0x3FB0_A54C_5536_CEBA),
    b(0x3F74_D022_C4D3_6B0F),
    b(0x3F21_5DC9_221C_1A10),
    b(0xBED0_9C43_42A2_6120),
];
/// Numerator on [0.84375, 1.25), in powers of s = |x| − 1 (pa0 … pa6).
const PA: [f64; 7] = [
    b(0xBF63_59B8_BEF7_7538),
    b(0x3FDA_8D00_AD92_B34D),
    b(0xBFD7_D240_FBB8_C3F1),
    b(0x3FD4_5FCA_8051_20E4),
    b(0xBFBC_6398_3D3E_28EC),
    b(0x3FA2_2A36_5997_95EB),
    b(0xBF61_BF38_0A96_073F),
];
/// Denominator on [0.84375, 1.25) without its leading 1 (qa1 … qa6).
const QA: [f64; 6] = [
    b(0x3FBB_3E66_18EE_E323),
    b(0x3FE1_4AF0_92EB_6F33),
    b(0x3FB2_635C_D99F_E9A7),
    b(0x3FC0_2660_E763_351F),
    b(0x3F8B_EDC2_6B51_DD1C),
    b(0x3F88_8B54_5735_151D),
];
/// Numerator of the erfc fit on [1.25, 1/0.35), in powers of 1/x² (ra0 … ra7).
const RA: [f64; 8] = [
    b(0xBF84_3412_600D_6435),
    b(0xBFE6_3416_E4BA_7360),
    b(0xC025_1E04_41B0_E726),
    b(0xC04F_300A_E4CB_A38D),
    b(0xC064_4CB1_8428_2266),
    b(0xC067_135C_EBCC_ABB2),
    b(0xC054_5265_57E4_D2F2),
    b(0xC023_A0EF_C69A_C25C),
];
/// Denominator of the erfc fit on [1.25, 1/0.35) without its leading 1 (sa1 … sa8).
const SA: [f64; 8] = [
    b(0x4033_A6B9_BD70_7687),
    b(0x4061_350C_526A_E721),
    b(0x407B_290D_D58A_1A71),
    b(0x4084_2B19_21EC_2868),
    b(0x407A_D021_5770_0314),
    b(0x405B_28A3_EE48_AE2C),
    b(0x401A_47EF_8E48_4A93),
    b(0xBFAE_EFF2_EE74_9A62),
];
/// Numerator of the erfc fit on [1/0.35, 28), in powers of 1/x² (rb0 … rb6).
const RB: [f64; 7] = [
    b(0xBF84_3412_39E8_6F4A),
    b(0xBFE9_93BA_70C2_85DE),
    b(0xC031_C209_555F_995A),
    b(0xC064_145D_43C5_ED98),
    b(0xC083_EC88_1375_F228),
    b(0xC090_0461_6A2E_5992),
    b(0xC07E_384E_9BDC_383F),
];
/// Denominator of the erfc fit on [1/0.35, 28) without its leading 1 (sb1 … sb7).
const SB: [f64; 7] = [
    b(0x403E_568B_261D_5190),
    b(0x4074_5CAE_221B_9F0A),
    b(0x4098_02EB_189D_5118),
    b(0x40A8_FFB7_688C_246A),
    b(0x40A3_F219_CEDF_3BE6),
    b(0x407D_A874_E79F_E763),
    b(0xC036_70E2_4271_2D62),
];

/// Below this |x|, erf(x) = x(1 + EFX) to within half an ulp (the x³ term is < 2^−56 x).
const TINY: f64 = 3.725_290_298_461_914e-9; // 2^−28
/// Below this |x|, x·EFX would lose bits to gradual underflow: scale by 8 first.
const SUBNORMAL_GUARD: f64 = 1.0e-300;
/// The end of the first rational fit.
const SMALL_END: f64 = 0.843_75;
/// The end of the fit around x = 1.
const NEAR_ONE_END: f64 = 1.25;
/// The switch between the two erfc fits.
const TAIL_SPLIT: f64 = 1.0 / 0.35;
/// Beyond this, erf(x) rounds to 1 (erfc(6) ≈ 2.2e−17 < ulp(1)/2).
const ERF_ONE: f64 = 6.0;
/// Beyond this, erfc(x) underflows to 0 (erfc(27.3) ≈ 5e−326).
const ERFC_ZERO: f64 = 28.0;

/// c₀ + z(c₁ + z(c₂ + …)).
fn horner(c: &[f64], z: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * z + ck)
}

/// 1 + z(c₁ + z(c₂ + …)) for a denominator stored without its leading 1.
fn monic(c: &[f64], z: f64) -> f64 {
    horner(c, z) * z + 1.0
}

/// R(x²) = (erf(x) − x)/x for |x| < 0.84375.
fn small_ratio(x: f64) -> f64 {
    let z = x * x;
    horner(&PP, z) / monic(&QQ, z)
}

/// erf(a) − ERX for a ∈ [0.84375, 1.25).
fn near_one(a: f64) -> f64 {
    let s = a - 1.0;
    horner(&PA, s) / monic(&QA, s)
}

/// erfc(a) for a ∈ [1.25, 28).
fn tail(a: f64) -> f64 {
    let w = 1.0 / (a * a);
    let fit = if a < TAIL_SPLIT {
        horner(&RA, w) / monic(&SA, w)
    } else {
        horner(&RB, w) / monic(&SB, w)
    };
    // z = a with the low 32 bits cleared: 21 significant bits, so z·z is exact.
    let z = f64::from_bits(a.to_bits() & 0xFFFF_FFFF_0000_0000);
    (-z * z - 0.5625).exp() * ((z - a) * (z + a) + fit).exp() / a
}

/// The error function erf(x) (DLMF 7.2.1), for every real x.
///
/// erf(±∞) = ±1, erf(−0) = −0, NaN propagates. Accuracy: ≤ 1.2e−16 relative for all x,
/// measured against mpmath (see the module documentation for the method).
pub fn erf(x: f64) -> f64 {
    let a = x.abs();
    let value = if a < TINY {
        if a < SUBNORMAL_GUARD {
            // 8a + 8a·EFX is computed far from the subnormal range, then scaled back once.
            0.125 * (8.0 * EFX).mul_add(a, 8.0 * a)
        } else {
            // One rounding of a + EFX·a (fused).
            EFX.mul_add(a, a)
        }
    } else if a < SMALL_END {
        a.mul_add(small_ratio(a), a)
    } else if a < NEAR_ONE_END {
        ERX + near_one(a)
    } else if a < ERF_ONE {
        1.0 - tail(a)
    } else if a.is_nan() {
        return x;
    } else {
        1.0
    };
    value.copysign(x)
}

/// The complementary error function erfc(x) = 1 − erf(x) (DLMF 7.2.2), for every real x.
///
/// erfc(−∞) = 2, erfc(+∞) = 0, NaN propagates. Accuracy: ≤ 3.1e−16 relative wherever
/// erfc(x) is a normal number (x < 26.5); beyond, within 2 units of 2^−1074, and 0 once the
/// true value is below half of 2^−1074.
pub fn erfc(x: f64) -> f64 {
    let a = x.abs();
    if a < SMALL_END {
        if a < TINY * TINY {
            return 1.0 - x;
        }
        let r = small_ratio(a);
        if x < 0.25 {
            1.0 - x.mul_add(r, x)
        } else {
            0.5 - x.mul_add(r, x - 0.5)
        }
    } else if a < NEAR_ONE_END {
        let d = near_one(a);
        if x > 0.0 {
            (1.0 - ERX) - d
        } else {
            1.0 + (ERX + d)
        }
    } else if a < ERFC_ZERO {
        if x > 0.0 {
            tail(a)
        } else if a < ERF_ONE {
            2.0 - tail(a)
        } else {
            2.0
        }
    } else if x > 0.0 {
        0.0
    } else if x.is_nan() {
        x
    } else {
        2.0
    }
}
