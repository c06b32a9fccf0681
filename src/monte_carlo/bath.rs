//! The bath and the random numbers: a Maxwellian fluid with ⟨c²⟩ = 1 in the scaled velocity
//! c = v/v_f(t), v_f = ⟨v²⟩^½ (the maximum-entropy fluid of (a28)), and one independent random
//! stream per impurity.
//!
//! The Maxwellian f(c) = (3/2π)^{3/2} e^{−3c²/2} (a28) has per-component variance 1/3 and mean
//! speed ⟨c⟩ = (8/3π)^½ = 0.921317731923561… (the mpmath table `monte_carlo.json` checks it).

use rand_core::{Rng, SeedableRng};
use rand_distr::{Distribution, Exp1, StandardNormal};
use rand_xoshiro::Xoroshiro128PlusPlus;

/// Per-component standard deviation of the bath, 1/√3 (⟨c²⟩ = 1).
pub const SIGMA: f64 = 0.577_350_269_189_625_8;

/// Mean speed of the bath, ⟨c⟩ = (8/3π)^½ (correctly rounded).
pub const MEAN_SPEED: f64 = 0.921_317_731_923_561_3;

/// The SplitMix64 finalizer (Stafford's mix 13): a bijection of u64 with full avalanche.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The random stream of one impurity: xoroshiro128++ (Blackman & Vigna 2021) seeded from (seed,
/// particle index) only.
///
/// The 64-bit key is mix(mix(seed) ⊕ index); for a fixed seed it is injective in the index (mix
/// is a bijection), and `seed_from_u64` expands it to the 128-bit state with SplitMix64. A
/// particle's trajectory therefore depends on nothing but (seed, index): not on the thread that
/// runs it, the shard, or the order of the other particles. The streams start at effectively
/// random points of one cycle of length 2¹²⁸ − 1: N streams of L draws overlap with
/// probability ≲ N²L/2¹²⁸ (10⁻²² for 10⁶ particles of 10⁹ draws). xoroshiro128++ passes
/// BigCrush and PractRand; with two impurities interleaved ([`super::collision`]) its two
/// words of state per stream spill fewer registers than xoshiro256++'s four (measured:
/// 568 → 544 instructions per collision, 5–15 % more collisions per CPU-second).
pub struct Stream(Xoroshiro128PlusPlus);

impl Stream {
    /// The stream of particle `index` for the run seeded by `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        Self(Xoroshiro128PlusPlus::seed_from_u64(mix(mix(seed) ^ index)))
    }

    /// A uniform variate on [0, 1) with 53 random bits (the top bits of one output).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform variate on [−1, 1) with 52 random bits: the float in [2, 4) with those bits
    /// as its fraction, minus 3 (one operation fewer than 2u − 1, and exact).
    #[inline]
    fn symmetric(&mut self) -> f64 {
        f64::from_bits((self.0.next_u64() >> 12) | 0x4000_0000_0000_0000) - 3.0
    }

    /// A standard normal variate (ziggurat, rand_distr).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.0)
    }

    /// A standard exponential variate, density e^{−x} on x > 0 (ziggurat, rand_distr).
    #[inline]
    pub fn exp1(&mut self) -> f64 {
        Exp1.sample(&mut self.0)
    }

    /// A Maxwellian vector with ⟨|c|²⟩ = `phi` ≥ 0 (per-component variance φ/3).
    pub fn maxwellian(&mut self, phi: f64) -> [f64; 3] {
        let s = (phi / 3.0).sqrt();
        [s * self.normal(), s * self.normal(), s * self.normal()]
    }

    /// A uniform point (x, y) of the open unit disc and s = x² + y² ∈ (0, 1), by rejection
    /// from the square [−1, 1)² (Marsaglia 1972; accepts π/4 of the pairs, 2.55 uniforms on
    /// average). s is uniform on (0, 1) and independent of the angle, which is uniform.
    #[inline(always)]
    fn disc(&mut self) -> (f64, f64, f64) {
        loop {
            let (x, y) = (self.symmetric(), self.symmetric());
            let s = x * x + y * y;
            if s < 1.0 && s > 0.0 {
                return (x, y, s);
            }
        }
    }

    /// A uniform random unit vector: (2x√(1−s), 2y√(1−s), 1 − 2s) from a `disc`
    /// point (Marsaglia 1972: 1 − 2s is uniform on (−1, 1), Archimedes' theorem, and the
    /// azimuth is uniform and independent). Its length is 1 within a few ulp.
    #[inline(always)]
    pub fn direction(&mut self) -> [f64; 3] {
        let (x, y, s) = self.disc();
        let k = 2.0 * (1.0 - s).sqrt();
        [k * x, k * y, 1.0 - 2.0 * s]
    }

    /// A bath velocity c and ρ² = |c|²: from f (⟨c²⟩ = 1) when `weighted` is false, from the
    /// ρ²-weighted Maxwellian ρ² f(c) (⟨ρ²⟩_f = 1) when it is true (the majorant's two laws,
    /// [`super::collision`]).
    ///
    /// With (x, y, z) three standard normals, r² = x² + y² + z² and E a standard exponential,
    /// the law f is that of σ(x, y, z) (σ = 1/√3). The weighted law has the speed density
    /// ∝ ρ⁴ e^{−3ρ²/2}, that of σχ₅ with χ₅² = r² + 2E (a χ₃² plus an independent χ₂² = 2E),
    /// and a uniform direction, independent of r. So both are, exactly,
    ///
    /// ```text
    /// c = σ (1 + [weighted] 2E/r²)^½ (x, y, z),
    /// ```
    ///
    /// E is drawn for both laws and the choice is a factor ([`flag`]), not a branch: the
    /// mixture picks the laws at random, and a mispredicted branch costs more than the unused
    /// variate (measured with callgrind and `benches/monte_carlo.rs`: on the speed-weighted law
    /// of an earlier majorant, 1.76 → 1.19 mispredicted branches per collision and 5–14 % more
    /// collisions per CPU-second; on this law, drawing E only when weighted saved 20
    /// instructions but cost 0.2–0.5 mispredicted branches, and was no faster).
    #[inline(always)]
    pub fn partner(&mut self, weighted: bool) -> ([f64; 3], f64) {
        loop {
            let (x, y, z, e) = (self.normal(), self.normal(), self.normal(), self.exp1());
            let r2 = x * x + y * y + z * z;
            if r2 > 0.0 {
                let stretch = 1.0 + flag(weighted) * (2.0 * e / r2);
                let k = SIGMA * stretch.sqrt();
                return ([k * x, k * y, k * z], SIGMA * SIGMA * stretch * r2);
            }
        }
    }
}

/// 1.0 if `cond`, else 0.0: a coin flip's outcome as a factor, so that `x * flag(c)` is x or
/// exactly 0 without a branch. A mispredicted branch costs ~20 cycles; LLVM turns both
/// `std::hint::select_unpredictable` and bit-mask selects on f64 back into branches here
/// (callgrind: 0.7 mispredicted branches per collision at their call sites).
#[inline(always)]
pub fn flag(cond: bool) -> f64 {
    f64::from(u8::from(cond))
}

/// a · b.
#[inline]
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_are_the_maxwellian_s() {
        let third = (1.0f64 / 3.0).sqrt();
        assert!((SIGMA - third).abs() <= f64::EPSILON * third);
        let want = (8.0 / (3.0 * std::f64::consts::PI)).sqrt();
        assert!((MEAN_SPEED - want).abs() <= f64::EPSILON * want);
    }

    #[test]
    fn streams_differ_by_index_and_seed() {
        let a = Stream::new(7, 0).uniform();
        assert_ne!(a, Stream::new(7, 1).uniform());
        assert_ne!(a, Stream::new(8, 0).uniform());
        assert_eq!(a, Stream::new(7, 0).uniform());
    }

    /// ⟨|c|⟩ and ⟨|c|²⟩ of both laws, within 5 standard errors: ⟨c⟩ and 1 for f, and
    /// ⟨c³⟩ = (4/3)⟨c⟩ and ⟨c⁴⟩ = 5/3 for the ρ²-weighted law (Maxwellian moments, ⟨c²⟩ = 1);
    /// ⟨c_x²⟩ = ⟨|c|²⟩/3 (isotropy).
    #[test]
    fn partner_moments() {
        type Draw = ([f64; 3], f64);
        let mut rng = Stream::new(1, 2);
        for (weighted, m1, m2) in [
            (false, MEAN_SPEED, 1.0),
            (true, 4.0 / 3.0 * MEAN_SPEED, 5.0 / 3.0),
        ] {
            let draws: Vec<Draw> = (0..200_000).map(|_| rng.partner(weighted)).collect();
            for (c, rho2) in &draws {
                assert!((dot(*c, *c) - rho2).abs() <= 1e-12 * rho2);
            }
            let check = |what: &str, f: &dyn Fn(&Draw) -> f64, want: f64| {
                let (m, se) = mean_err(draws.iter().map(f));
                assert!(
                    (m - want).abs() < 5.0 * se,
                    "{what} (weighted {weighted}): {m} ± {se} vs {want}"
                );
            };
            check("|c|", &|d| d.1.sqrt(), m1);
            check("|c|²", &|d| d.1, m2);
            check("c_x²", &|d| d.0[0] * d.0[0], m2 / 3.0);
        }
    }

    /// Mean and standard error of the values.
    fn mean_err(xs: impl Iterator<Item = f64>) -> (f64, f64) {
        let (mut n, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for v in xs {
            n += 1.0;
            s1 += v;
            s2 += v * v;
        }
        let m = s1 / n;
        (m, ((s2 / n - m * m) / n).sqrt())
    }

    /// Unit length, ⟨ω⟩ = 0 and ⟨ω ωᵀ⟩ = I/3 within 5 standard errors.
    #[test]
    fn directions_are_isotropic() {
        let mut rng = Stream::new(3, 4);
        let ws: Vec<[f64; 3]> = (0..100_000).map(|_| rng.direction()).collect();
        for w in &ws {
            assert!((dot(*w, *w) - 1.0).abs() <= 8.0 * f64::EPSILON);
        }
        for i in 0..3 {
            let (m, se) = mean_err(ws.iter().map(|w| w[i]));
            assert!(m.abs() < 5.0 * se, "⟨w{i}⟩ = {m} ± {se}");
            for j in 0..3 {
                let (m, se) = mean_err(ws.iter().map(|w| w[i] * w[j]));
                let want = if i == j { 1.0 / 3.0 } else { 0.0 };
                assert!((m - want).abs() < 5.0 * se, "⟨w{i} w{j}⟩ = {m} ± {se}");
            }
        }
    }
}
