//! One impurity in the cooling bath: free flights with dc0/ds = (ξ*/2) c0 and hard-sphere
//! collisions drawn exactly in time by thinning (Lewis–Shedler) a majorant Poisson process.
//!
//! # The true process
//! An impurity with scaled velocity c0 collides, per unit s and per d³c1 dΩ, at the rate
//!
//! ```text
//! r(c1, σ̂) = K f(c1) Θ(g·σ̂)(g·σ̂),   g = c0 − c1,   K = 3/(8π h ⟨c⟩)
//! ```
//!
//! (module docs of `monte_carlo` for K). The angular integral ∫dΩ Θ(g·σ̂)(g·σ̂) = π|g| leaves the
//! total rate λ(c0) = (3/(8h⟨c⟩)) ⟨|c0 − c1|⟩_{c1}, and, given c1, σ̂ has the density
//! (g·σ̂)₊/(π|g|) on the hemisphere ĝ·σ̂ > 0: cos θ = ĝ·σ̂ has density 2 cos θ on [0, 1]
//! (so cos²θ is uniform) and the azimuth about ĝ is uniform.
//!
//! # The majorant and why it is a bound
//! Over a window [s, s + T] without collision, c0(s + τ) = c0(s) e^{aτ}, a = ξ*/2 ≥ 0, so
//! |c0(s + τ)| ≤ B := |c0(s)| e^{aT}. For every c1 and every τ in the window the triangle
//! inequality gives
//!
//! ```text
//! |g| = |c0(s + τ) − c1| ≤ |c0(s + τ)| + |c1| ≤ B + |c1|,
//! ```
//!
//! hence r̄(c1) := (3/(8h⟨c⟩)) f(c1)(B + |c1|) ≥ ∫dΩ r(c1, σ̂) everywhere in the window. Its total
//! M = (3/(8h⟨c⟩))(B + ⟨c⟩) is finite and constant, so candidates are a homogeneous Poisson
//! process of rate M, with marks c1 from r̄/M: the mixture of f (weight B/(B + ⟨c⟩)) and the
//! speed-weighted Maxwellian |c1| f/⟨c⟩ (weight ⟨c⟩/(B + ⟨c⟩)). A candidate at s + τ is
//! accepted with probability |g(s + τ)|/(B + |c1|) ≤ 1; by the thinning theorem the accepted
//! candidates are exactly the hard-sphere collisions, with c1 distributed as f(c1)|g| and σ̂ then
//! drawn from its conditional density: the joint density f(c1)Θ(g·σ̂)(g·σ̂) is sampled exactly.
//! A window ends at a collision (c0 jumps, B is recomputed), at a grid time, or after
//! T = ln(1 + 1/32)/a, so B exceeds |c0| by at most a factor 1 + 1/32. The acceptance rate is
//! ⟨|g|⟩/(B + ⟨c⟩): near 1 when |c0| ≪ ⟨c⟩ or |c0| ≫ ⟨c⟩, lowest for |c0| ~ ⟨c⟩ (measured:
//! 1.11 candidates per collision at ξ* = 0, h = 0.01; 1.43 at ξ* = 1.5, h = 0.01).
//!
//! Candidate times use one Exp(1) budget E: the next candidate is E/M after the present time;
//! when that passes the window's end, E − M·(time left) is again Exp(1) (memorylessness) and is
//! carried into the next window. No time step, no bias.
//!
//! # The collision
//! c0′ = c0 − 2h (g·σ̂) σ̂ (the bath particle is not updated: the Lorentz limit). For σ̂ with the
//! density (g·σ̂)₊/(π|g|), the reflected relative velocity g − 2(g·σ̂)σ̂ = |g| ω is uniform on
//! the sphere of radius |g| (hard spheres scatter isotropically): ĝ·ω = 1 − 2cos²θ = −cos 2θ,
//! so ω makes the angle χ = 2θ with −ĝ, and θ's density 2 cos θ sin θ = sin 2θ on [0, π/2]
//! becomes χ's density sin χ/2 on [0, π], the uniform sphere's; ω's azimuth is σ̂'s, uniform.
//! Hence, exactly,
//!
//! ```text
//! c0′ = c0 − h (g − |g| ω),   ω a uniform unit vector (Stream::direction).
//! ```
//!
//! This replaces drawing cos²θ and a normal vector for the azimuth about ĝ (one uniform, three
//! normals, a cross product and a division). Measured (callgrind, `benches/monte_carlo.rs`):
//! 516 instead of 613 instructions per collision, 1.76 instead of 1.52 mispredicted branches
//! (the disc's rejection), 4–16 % more collisions per CPU-second (medians of alternated runs
//! on a shared VM). ω from three normals, normalised, has no rejection but costs 558
//! instructions: slower.

use super::bath::{MEAN_SPEED, Stream, dot};

/// The growth of the majorant's speed bound over one window: B = |c0| (1 + 1/32).
const WINDOW_GROWTH: f64 = 1.0 + 1.0 / 32.0;

/// e^x − 1 for 0 ≤ x ≤ ln(1 + 1/32) (a free flight never exceeds a window, so aτ is in this
/// range): x·p(x) with p the degree-8 Taylor polynomial of (e^x − 1)/x, evaluated by Estrin's
/// scheme (a short dependency chain: this sits on the critical path of every candidate).
///
/// Truncation error ≤ x¹⁰/10! ≤ 2.2e-22, i.e. < 1e-20 relative to e^x − 1 ≥ x; with the
/// rounding the result is within 2 ulp of e^x − 1 (tested against `f64::exp_m1` over the
/// range). Written by hand because libm's exp and expm1 took a fifth of the run time (perf) and no
/// crate offers a range-restricted exponential.
#[inline(always)]
pub fn expm1_small(x: f64) -> f64 {
    // c_k = 1/(k+1)!
    const C: [f64; 9] = [
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
    ];
    let x2 = x * x;
    let x4 = x2 * x2;
    let q0 = (C[0] + C[1] * x) + (C[2] + C[3] * x) * x2;
    let q1 = (C[4] + C[5] * x) + (C[6] + C[7] * x) * x2;
    x * (q0 + x4 * (q1 + C[8] * x4))
}

/// The constants of the dynamics at (ξ*, h).
#[derive(Debug, Clone, Copy)]
pub struct Dynamics {
    h: f64,
    /// a = ξ*/2: the growth rate of c0 between collisions.
    a: f64,
    /// Longest window over which |c0| grows by at most [`WINDOW_GROWTH`]: ln(1 + 1/32)/a (∞ at a = 0).
    window: f64,
    /// The speed bound's growth factor over one window: 1 + 1/32 (1 at ξ* = 0).
    growth: f64,
    /// 3/(8h⟨c⟩): the collision rate per unit s and per unit |g| (module docs).
    rate_per_speed: f64,
}

/// Counts of one stretch of the dynamics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Accepted candidates: hard-sphere collisions.
    pub collisions: u64,
    /// All candidates of the majorant process (collisions + null events).
    pub candidates: u64,
}

/// The state of one impurity: its scaled velocity and the Exp(1) budget to the next candidate.
#[derive(Debug, Clone, Copy)]
pub struct Impurity {
    /// Scaled velocity c0 = v0/v_f.
    pub c0: [f64; 3],
    budget: f64,
}

impl Impurity {
    /// An impurity with velocity `c0`; the first candidate's budget is drawn from `rng`.
    pub fn new(c0: [f64; 3], rng: &mut Stream) -> Self {
        Self {
            c0,
            budget: rng.exp1(),
        }
    }
}

impl Dynamics {
    /// The dynamics at ξ* = `xi` ≥ 0 and h = `h` ∈ (0, 1) (validated by the caller).
    pub fn new(xi: f64, h: f64) -> Self {
        let a = 0.5 * xi;
        let (window, growth) = if a > 0.0 {
            // Shortened by 4 ulp so that e^{aT} < 1 + 1/32 also after rounding.
            (
                WINDOW_GROWTH.ln() / a * (1.0 - 4.0 * f64::EPSILON),
                WINDOW_GROWTH,
            )
        } else {
            (f64::INFINITY, 1.0)
        };
        Self {
            h,
            a,
            window,
            growth,
            rate_per_speed: 3.0 / (8.0 * h * MEAN_SPEED),
        }
    }

    /// e^{at} − 1 and ∫₀^t e^{au} du = (e^{at} − 1)/a for 0 ≤ t ≤ the window (1 − 1 = 0 and t
    /// at a = 0).
    #[inline(always)]
    fn growth_over(&self, t: f64) -> (f64, f64) {
        if self.a == 0.0 {
            (0.0, t)
        } else {
            let e = expm1_small(self.a * t);
            (e, e / self.a)
        }
    }

    /// Runs the impurity for a time `duration` ≥ 0 of s exactly (module docs); with `TRACK`
    /// adds its displacement ∫c0 ds to `r`. Returns the candidates and collisions.
    ///
    /// Within a window the velocity is c0(t) = c_w e^{at} from the window's start c_w, so a
    /// null candidate changes no state but the Exp(1) budget (the flight is applied once, at
    /// the window's end or at the collision).
    pub fn advance<const TRACK: bool>(
        &self,
        imp: &mut Impurity,
        rng: &mut Stream,
        duration: f64,
        r: &mut [f64; 3],
    ) -> Counts {
        let mut counts = Counts::default();
        let mut left = duration;
        while left > 0.0 {
            let t_full = left.min(self.window);
            let start = imp.c0;
            let bound = dot(start, start).sqrt() * self.growth;
            let total = bound + MEAN_SPEED;
            let m = self.rate_per_speed * total;
            let inv_m = 1.0 / m;
            // Time of the last candidate in this window (0 before the first).
            let mut t = 0.0;
            let collided = loop {
                let next = t + imp.budget * inv_m;
                if next >= t_full {
                    imp.budget = (imp.budget - m * (t_full - t)).max(0.0);
                    t = t_full;
                    break false;
                }
                t = next;
                imp.budget = rng.exp1();
                counts.candidates += 1;
                let scale = 1.0 + self.growth_over(t).0;
                let c0 = [start[0] * scale, start[1] * scale, start[2] * scale];
                let weighted = rng.uniform() * total >= bound;
                let (c1, speed1) = rng.partner(weighted);
                let g = [c0[0] - c1[0], c0[1] - c1[1], c0[2] - c1[2]];
                let g2 = dot(g, g);
                let test = rng.uniform() * (bound + speed1);
                if test * test < g2 {
                    imp.c0 = c0;
                    self.collide(&mut imp.c0, g, g2, rng);
                    counts.collisions += 1;
                    break true;
                }
            };
            let (e, reach) = self.growth_over(t);
            if TRACK {
                for i in 0..3 {
                    r[i] += start[i] * reach;
                }
            }
            left = if collided {
                // The rest restarts from the new velocity with a new bound.
                left - t
            } else {
                imp.c0 = [
                    start[0] + start[0] * e,
                    start[1] + start[1] * e,
                    start[2] + start[2] * e,
                ];
                if t_full == left { 0.0 } else { left - t_full }
            };
        }
        counts
    }

    /// c0 ← c0 − h(g − |g|ω), equal in law to c0 − 2h(g·σ̂)σ̂ with σ̂ from the density
    /// (g·σ̂)₊/(π|g|) (module docs); `g2` = |g|².
    #[inline(always)]
    fn collide(&self, c0: &mut [f64; 3], g: [f64; 3], g2: f64, rng: &mut Stream) {
        let w = rng.direction();
        let len = g2.sqrt();
        for i in 0..3 {
            c0[i] -= self.h * (g[i] - len * w[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jump Δ = c0′ − c0 has the moments of the σ̂ law, Δ = −2h(g·σ̂)σ̂ with cos²θ = ĝ·σ̂²
    /// uniform and the azimuth uniform: ⟨Δ⟩ = −h g and ⟨ΔΔᵀ⟩ = 4h²|g|²(⟨u²⟩ĝĝᵀ +
    /// ⟨u(1−u)⟩(I − ĝĝᵀ)/2) = h²|g|²(ĝĝᵀ + I/3), within 5 standard errors.
    #[test]
    fn collision_has_the_moments_of_the_hard_sphere_law() {
        let (h, c0, g) = (0.3, [0.3, -0.2, 0.5], [0.7, 0.1, -0.4]);
        let dynamics = Dynamics::new(0.0, h);
        let mut rng = Stream::new(9, 9);
        let g2 = dot(g, g);
        let n = 200_000;
        let (mut s1, mut s2) = ([0.0; 3], [[0.0; 3]; 3]);
        let (mut q1, mut q2) = ([0.0; 3], [[0.0; 3]; 3]);
        for _ in 0..n {
            let mut c = c0;
            dynamics.collide(&mut c, g, g2, &mut rng);
            let d: [f64; 3] = std::array::from_fn(|i| (c[i] - c0[i]) / (h * g2.sqrt()));
            for i in 0..3 {
                s1[i] += d[i];
                q1[i] += d[i] * d[i];
                for j in 0..3 {
                    s2[i][j] += d[i] * d[j];
                    q2[i][j] += (d[i] * d[j]).powi(2);
                }
            }
        }
        let unit = g.map(|x| x / g2.sqrt());
        let check = |what: String, sum: f64, sq: f64, want: f64| {
            let (m, nf) = (sum / n as f64, n as f64);
            let se = ((sq / nf - m * m) / nf).sqrt();
            assert!((m - want).abs() < 5.0 * se, "{what}: {m} ± {se} vs {want}");
        };
        for i in 0..3 {
            check(format!("⟨Δ{i}⟩"), s1[i], q1[i], -unit[i]);
            for j in 0..3 {
                let want = unit[i] * unit[j] + if i == j { 1.0 / 3.0 } else { 0.0 };
                check(format!("⟨Δ{i}Δ{j}⟩"), s2[i][j], q2[i][j], want);
            }
        }
    }

    #[test]
    fn expm1_small_is_accurate_on_its_range() {
        let top = WINDOW_GROWTH.ln();
        let mut worst: f64 = 0.0;
        for i in 0..=10_000 {
            let x = top * f64::from(i) / 10_000.0 * (1.0 - 1e-16);
            let (got, want) = (expm1_small(x), x.exp_m1());
            if want != 0.0 {
                worst = worst.max(((got - want) / want).abs());
            }
            assert_eq!(expm1_small(0.0), 0.0);
        }
        assert!(
            worst <= 2.0 * f64::EPSILON,
            "worst relative error {worst:e}"
        );
    }
}
