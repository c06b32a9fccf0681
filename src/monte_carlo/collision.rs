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
//! # Candidates as scalars
//! The acceptance test needs only |c1| and |g|. Within a window c0(s + τ) = |c0(s + τ)| n̂ keeps
//! the direction n̂ = ĉ0(s), and both laws of the mixture are isotropic, so a mark is drawn as
//! its component along n̂, c∥ = c1·n̂, and the square c⊥² of its component across
//! ([`bath::Partner`](super::bath::Partner)): then |g|² = (|c0| − c∥)² + c⊥² (no cancellation)
//! and |c1|² = c∥² + c⊥². The direction of the perpendicular part is uniform on the circle ⊥ n̂
//! and independent of (c∥, c⊥), so it is drawn only for an accepted candidate: a null candidate
//! costs 3 or 4 variates, not a velocity vector (measured: −40 % instructions per collision).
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
//! c0′ = c0 − h (g − |g| ω),   ω a uniform unit vector (Stream::direction),
//! ```
//!
//! with c1 = c∥ n̂ + c⊥ ê, ê uniform on the circle ⊥ n̂: ê = (x b̂1 + y b̂2)/√(x² + y²) from a
//! uniform point of the unit disc and the orthonormal basis (n̂, b̂1, b̂2) of [`basis`]. This
//! replaces drawing cos²θ and a normal vector for the azimuth (measured: −15 % instructions).

use super::bath::{MEAN_SPEED, Partner, Stream, dot};

/// An orthonormal basis (b̂1, b̂2) of the plane ⊥ n̂, |n̂| = 1, without a branch on the
/// components' sizes (Duff, Burgess, Christensen, Hery, Kensler, Liani & Villemin, "Building an
/// orthonormal basis, revisited", JCGT 6(1), 2017, listing 3): with s = sign(n_z) and
/// a = −1/(s + n_z),
///
/// ```text
/// b̂1 = (1 + s n_x² a, s n_x n_y a, −s n_x),   b̂2 = (n_x n_y a, s + n_y² a, −n_y).
/// ```
///
/// s + n_z never cancels (|s + n_z| ≥ 1), so the basis is orthonormal to a few ulp for every
/// unit n̂ (tested), including n̂ = ±ẑ.
#[inline(always)]
pub fn basis(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let s = 1.0f64.copysign(n[2]);
    let a = -1.0 / (s + n[2]);
    let b = n[0] * n[1] * a;
    (
        [1.0 + s * n[0] * n[0] * a, s * b, -s * n[0]],
        [b, s + n[1] * n[1] * a, -n[1]],
    )
}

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
            let speed0 = dot(start, start).sqrt();
            let bound = speed0 * self.growth;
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
                let speed = speed0 * scale;
                let c1 = if rng.uniform() * total < bound {
                    rng.bath()
                } else {
                    rng.speed_weighted()
                };
                let along = speed - c1.along;
                let g2 = along * along + c1.across2;
                let test = rng.uniform() * (bound + c1.speed);
                if test * test < g2 {
                    imp.c0 = start.map(|x| x * scale);
                    self.collide(&mut imp.c0, speed, c1, g2, rng);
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

    /// c0 ← c0 − h(g − |g|ω) = c0 − 2h(g·σ̂)σ̂ in law (module docs), for the accepted partner
    /// `c1` seen from the axis ĉ0 (any axis when c0 = 0), `speed` = |c0| and `g2` = |g|².
    #[inline(always)]
    fn collide(&self, c0: &mut [f64; 3], speed: f64, c1: Partner, g2: f64, rng: &mut Stream) {
        let n = if speed > 0.0 {
            c0.map(|x| x / speed)
        } else {
            [0.0, 0.0, 1.0]
        };
        let (b1, b2) = basis(n);
        let (x, y, s) = rng.disc();
        let across = (c1.across2 / s).sqrt();
        let w = rng.direction();
        let g = g2.sqrt();
        for i in 0..3 {
            let c1i = c1.along * n[i] + across * (x * b1[i] + y * b2[i]);
            c0[i] -= self.h * ((c0[i] - c1i) - g * w[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal() {
        let mut rng = Stream::new(5, 6);
        let mut axes: Vec<[f64; 3]> = (0..10_000).map(|_| rng.direction()).collect();
        axes.extend([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]);
        let near = [1e-9, -2e-9, -1.0];
        axes.push(near.map(|x| x / dot(near, near).sqrt()));
        for n in axes {
            let (b1, b2) = basis(n);
            for (what, got, want) in [
                ("b1·b1", dot(b1, b1), 1.0),
                ("b2·b2", dot(b2, b2), 1.0),
                ("b1·b2", dot(b1, b2), 0.0),
                ("b1·n", dot(b1, n), 0.0),
                ("b2·n", dot(b2, n), 0.0),
            ] {
                assert!((got - want).abs() <= 8.0 * f64::EPSILON, "{what} = {got} at {n:?}");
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
