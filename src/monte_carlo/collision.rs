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
//! Over a window [s, s + T] without collision, c0(s + τ) = c0(s) e^{aτ}, a = ξ*/2 ≥ 0: the
//! direction ĉ0 is fixed and |c0(s + τ)| ≤ B := |c0(s)| e^{aT}. Write ρ = |c1| and pair the
//! partner c1 with its mirror image −c1, whose relative velocity is g′ = c0 + c1. By the
//! parallelogram law |g|² + |g′|² = 2(|c0|² + ρ²), so for every τ in the window
//!
//! ```text
//! (|g| + |g′|)/2 ≤ ((|g|² + |g′|²)/2)^½ = (|c0|² + ρ²)^½ ≤ (B² + ρ²)^½ ≤ (B² + ρ² + S)/(2√S) =: m(ρ)
//! ```
//!
//! (the mean of two numbers is at most their quadratic mean; then √x ≤ (x + S)/(2√S), the
//! arithmetic–geometric mean inequality, for any S > 0; S = B² + 1 = B² + ⟨ρ²⟩ minimises the
//! total below). The majorant has the marks' density r̄(c1) = (3/(8h⟨c⟩)) f(c1) m(ρ), of total
//! M = (3/(8h⟨c⟩)) √S: a homogeneous Poisson process of candidates, with marks c1 from the
//! mixture of f (weight 1 − 1/(2S)) and the ρ²-weighted Maxwellian ρ² f (weight 1/(2S);
//! ⟨ρ²⟩ = 1), both even in c1. A candidate at s + τ with threshold T = 2m(ρ) U, U uniform
//! on [0, 1), is a collision with partner c1 if T < |g|, with partner −c1 if
//! |g| ≤ T < |g| + |g′| (≤ 2m by the chain above), and null otherwise. With
//! q(c1) = f(c1) m(ρ)/√S the marks' law, a partner x arises from the mark x (the first branch)
//! or from the mark −x (the second, since g′ of the mark −x is g(x)), so its density is
//! q(x)|g(x)|/(2m) + q(−x)|g(x)|/(2m) = f(x)|g(x)|/√S, as f and ρ are even. At the candidate
//! rate M this is (3/(8h⟨c⟩)) f(x)|g(x)|, the true collision rate of partner x: by the
//! thinning theorem the accepted candidates are exactly the hard-sphere collisions. σ̂ is then
//! drawn from its conditional density, so the joint density f(c1)Θ(g·σ̂)(g·σ̂) is sampled
//! exactly.
//!
//! Any orthogonal involution that maps c0 to −c0 pairs the same way, with the same m(ρ).
//! The mirror needs nothing of the window: the reflection in the plane normal to ĉ0, used
//! before, needed c1·ĉ0 and a division by |c_w|² per window (503 → 487 instructions and
//! 0.41 → 0.37 mispredicted branches per collision, the measurements of the Cost section).
//!
//! The acceptance rate is ⟨|g|⟩/√S: 0.92 for |c0| → 0 (where |g| = ρ), 0.92 at |c0| = 1,
//! 0.96 at |c0| = 3 and → 1 as |c0| → ∞. The triangle bound |g| ≤ B + ρ, with marks from f and
//! the speed-weighted ρ f, accepts ⟨|g|⟩/(B + ⟨c⟩): 0.68 at |c0| = 1 (1.1–1.4 candidates per
//! collision in the runs measured before this majorant; now 1.075 at ξ* = 1.5, 1.066 at
//! ξ* = 0 and 1.090 at ξ* = 1, h = 0.01).
//!
//! The mixture's choice U < 1/(2S) and the threshold share one uniform: given the choice,
//! 2S·U (chosen) or (2S·U − 1)/(2S − 1) (not chosen) is again uniform on [0, 1) (to rounding,
//! without a branch: the choice is a coin flip a predictor cannot learn). The shared
//! uniform loses log₂(2S) bits in the branch of probability 1/(2S), so the expected error of
//! the threshold's resolution is 2 × 2⁻⁵³ per candidate, as with two fresh uniforms.
//!
//! A window ends at a collision (c0 jumps, B is recomputed), at a grid time, or after
//! T = ln(1 + 1/22)/a, so B exceeds |c0| by at most a factor 1 + 1/22. A longer window means
//! fewer window ends, a larger B more candidates; what decides is that the test for a window's
//! end waits for the majorant of the new velocity, so its mispredictions are the costly kind.
//! Going from 1 + 1/32 to 1 + 1/22 (where the degree-7 [`expm1_small`] still truncates
//! below a fifth of an ulp) cut the window ends from 0.061 to 0.016 per collision (0.077 to
//! 0.021 at ξ* = 1: a window outlives its collisions with probability e^{−λT}, which falls
//! much faster than T grows) and the mispredicted branches from 0.80 to 0.70 (0.95 to 0.81), for 0.8 %
//! more candidates: 1.5–4 % more collisions per CPU-second in the top quartile of 30
//! alternated runs at ξ* = 1.5 and 1, against ±1.5 % at ξ* = 0, where windows are unbounded
//! and nothing changed. The grid's 200 times are now most of the ends (0.06 and 0.10 per
//! collision).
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
//! normals, a cross product and a division). Measured when it was introduced (callgrind,
//! `benches/monte_carlo.rs`):
//! 516 instead of 613 instructions per collision, 1.76 instead of 1.52 mispredicted branches
//! (the disc's rejection), 4–16 % more collisions per CPU-second (medians of alternated runs
//! on a shared VM). ω from three normals, normalised, has no rejection but costs 558
//! instructions: slower.
//!
//! # Cost
//! Measured with callgrind on `hcs mc --xi 1.5 --h 0.01 --start sharp --phi0 2` (one thread):
//! 1.075 candidates, 487 instructions and 0.37 mispredicted branches per collision (the
//! ziggurats' tests 0.15, the test for the end of a window or grid step 0.08, the verdict
//! 0.08, which of the two ends 0.02).
//! Of the instructions (counted at 503, before the mirror), 37 % make the random numbers (6.5
//! variates and a direction a collision: xoroshiro128++ and rand_distr's ziggurats), 27 % are
//! register copies and spills (two impurities' states in the sixteen registers of SSE2, the
//! portable x86-64 baseline: no AVX's three-operand forms, no FMA), the rest is the arithmetic
//! above. Tried and dropped, measured the same way and by alternated runs of
//! `benches/monte_carlo.rs`:
//! - ω's z from the verdict's leftover uniform (the threshold is uniform on the chosen
//!   partner's interval): one variate less, but a division on the chain from verdict to new
//!   velocity: 15 % slower;
//! - ω from two normals and a uniform, no rejection: 0.27 fewer mispredicted branches, 40 more
//!   instructions: no faster;
//! - one division for the majorant's three reciprocals: no faster, and it overflows for
//!   |c0|² > 10¹²³;
//! - three impurities interleaved instead of two: no faster;
//! - the new velocity for both partners, blended by the choice's flag (a shorter chain, more
//!   instructions): no faster;
//! - keeping a window's majorant after a collision while it still bounds the new velocity
//!   (no square root or division then): keep-or-renew is a coin flip to the branch predictor,
//!   0.6 more mispredicted branches per collision, 20 % slower;
//! - grid times as observations inside a window rather than window ends: no fewer
//!   instructions;
//! - the χ₅ exponential drawn only when the mixture picks it: 20 fewer instructions, 0.2–0.5
//!   more mispredicted branches, no faster;
//! - this loop compiled also for x86-64-v3 (AVX2's three-operand forms) and picked at run time
//!   (the `pulp` crate): the same results to the bit and 431 instructions instead of 505, but
//!   within −8 % to +4 % of the baseline in the best of 16 alternated runs; x86-64-v4
//!   (AVX-512's 32 registers) no better, and three impurities interleaved there 25 % slower;
//! - the variates drawn ahead, 32 candidates' and 32 directions' at a time: 590 instructions,
//!   0.93 mispredicted branches, 15–25 % slower;
//! - two disc points per attempt, the first inside chosen without a branch: 0.25 fewer
//!   mispredicted branches, 50 more instructions, no faster;
//! - a shorter chain from collision to verdict (the budget scaled before the majorant's
//!   reciprocal, g = (c_w − c1) + c_w(e^{aτ} − 1), c0′ = (c0 − hg) + |g|(hω)): 15 more
//!   instructions, −4 % to +10 % in alternated runs, not clearly faster;
//! - the pair in lockstep in the two lanes of SSE2 (the `wide` crate), both lanes'
//!   xoroshiro128++ and the ziggurats' fast paths vectorized, every event branch-free (each
//!   doing a candidate's, a collision's and a window end's work in both lanes): 469 instead
//!   of 505 instructions and 0.52 instead of 0.80 mispredicted branches per collision (with
//!   the growth 1 + 1/32 then), but 4–9 % fewer collisions per CPU-second in 40 alternated
//!   runs on an idle machine, before the ziggurats' slow paths were even written;
//! - the verdict as a factor, not a branch (a null candidate restarts the window from the
//!   flown velocity, and the collision's jump is scaled by 0 or 1): 0.10 fewer mispredicted
//!   branches (0.31), 38 more instructions per collision, 0–6 % slower;
//! - the threshold's division by 2S − 1 moved to the other side of the verdict (one division
//!   less per window, 11 fewer instructions per collision, but a multiplication after the
//!   square roots, on the chain to the verdict): 1–5 % slower in 40 alternated runs;
//! - windows sized to the impurity, B² = |c_w|²(1 + x) with x = clamp(ε/|c_w|², 1/16, 1)
//!   and aT = x(2 − x)/4 ≤ ln(1 + x)/2, so that a slow impurity's window is long (with a
//!   degree-11 e^x − 1 on [0, 1/4]): the impurities of these runs are not slow (|c0|² ≈ φ ≈
//!   0.2–2), so the window ends stayed and the instructions rose from 505 to 527 (growth
//!   1 + 1/32 then); a degree-8 exponential with the growth 1 + 1/16 was no better than
//!   1 + 1/22.

use super::bath::{MEAN_SPEED, Stream, dot, flag};

/// The growth of the majorant's speed bound over one window: B = |c0| (1 + 1/22).
pub const WINDOW_GROWTH: f64 = 1.0 + 1.0 / 22.0;

/// e^x − 1 for 0 ≤ x ≤ ln(1 + 1/22) (a free flight never exceeds a window, so aτ is in this
/// range): x·p(x) with p the degree-7 Taylor polynomial of (e^x − 1)/x, evaluated by Estrin's
/// scheme (a short dependency chain: this sits on the critical path of every candidate).
///
/// Truncation error ≤ x⁸/9! ≤ 4.2e-17 relative to (e^x − 1)/x ≥ 1, a fifth of an ulp; with
/// the rounding the result is within 2 ulp of e^x − 1 (tested against `f64::exp_m1` over the
/// range). Written by hand because libm's exp and expm1 took a fifth of the run time (perf) and no
/// crate offers a range-restricted exponential.
#[inline(always)]
pub fn expm1_small(x: f64) -> f64 {
    // c_k = 1/(k+1)!
    const C: [f64; 8] = [
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
    ];
    let x2 = x * x;
    let x4 = x2 * x2;
    let q0 = (C[0] + C[1] * x) + (C[2] + C[3] * x) * x2;
    let q1 = (C[4] + C[5] * x) + (C[6] + C[7] * x) * x2;
    x * (q0 + x4 * q1)
}

/// The constants of the dynamics at (ξ*, h).
#[derive(Debug, Clone, Copy)]
pub struct Dynamics {
    h: f64,
    /// a = ξ*/2: the growth rate of c0 between collisions.
    a: f64,
    /// Longest window over which |c0| grows by at most [`WINDOW_GROWTH`]: ln(1 + 1/22)/a (∞ at a = 0).
    window: f64,
    /// The speed bound's growth factor over one window: 1 + 1/22 (1 at ξ* = 0).
    bound_growth: f64,
    /// 8h⟨c⟩/3: the inverse of the collision rate per unit s and per unit |g| (module docs).
    inv_rate_per_speed: f64,
}

/// The majorant of one window (module docs), from the window's start velocity c_w: with
/// B = |c_w|(1 + 1/22) and S = B² + 1, the marks' bound is m(ρ) = (B² + S + ρ²)/(2√S) and the
/// candidate rate M = (3/(8h⟨c⟩))√S.
#[derive(Debug, Clone, Copy)]
struct Majorant {
    /// 1/√S.
    inv_root: f64,
    /// 2S: the ρ²-weighted law is chosen when 2S·U < 1; 2S − 1 = B² + S.
    two_s: f64,
    /// 1/(2S − 1): the threshold's uniform from the shared one.
    inv_rest: f64,
    /// 1/M.
    inv_rate: f64,
}

impl Majorant {
    /// One candidate's mark and verdict at the velocity `c0`: `Some((g, |g|))` with
    /// g = c0 − partner for a collision, `None` for a null event.
    #[inline(always)]
    fn trial(&self, c0: [f64; 3], rng: &mut Stream) -> Option<([f64; 3], f64)> {
        // One uniform for the mixture's choice and the threshold (module docs).
        let u = rng.uniform() * self.two_s;
        let weighted = u < 1.0;
        let w = flag(weighted);
        let v = (u - (1.0 - w)) * (self.inv_rest + w * (1.0 - self.inv_rest));
        let (c1, rho2) = rng.partner(weighted);
        // g = c0 − c1 and g′ = c0 + c1, the mirrored partner −c1's.
        let g = [c0[0] - c1[0], c0[1] - c1[1], c0[2] - c1[2]];
        let g_mirrored = [c0[0] + c1[0], c0[1] + c1[1], c0[2] + c1[2]];
        let (g2, g2_mirrored) = (dot(g, g), dot(g_mirrored, g_mirrored));
        let threshold = v * (self.two_s - 1.0 + rho2) * self.inv_root;
        let (len, len_mirrored) = (g2.sqrt(), g2_mirrored.sqrt());
        if threshold < len + len_mirrored {
            // Which partner is a fair coin given the pair: a flag, not a branch. The partner
            // is ±c1 exactly, and one of the two terms of the length is exactly 0.
            let r = flag(threshold >= len);
            let sign = 1.0 - 2.0 * r;
            let g = [
                c0[0] - sign * c1[0],
                c0[1] - sign * c1[1],
                c0[2] - sign * c1[2],
            ];
            return Some((g, (1.0 - r) * len + r * len_mirrored));
        }
        None
    }
}

/// Counts of one stretch of the dynamics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Accepted candidates: hard-sphere collisions.
    pub collisions: u64,
    /// All candidates of the majorant process (collisions + null events).
    pub candidates: u64,
}

/// The state of one impurity: its scaled velocity, displacement, random stream and the Exp(1)
/// budget to the next candidate.
pub struct Impurity {
    /// Scaled velocity c0 = v0/v_f.
    pub c0: [f64; 3],
    /// Displacement ∫c0 ds over the stretches run with tracking ([`Dynamics::run`]).
    pub r: [f64; 3],
    rng: Stream,
    budget: f64,
}

impl Impurity {
    /// An impurity at the origin with velocity `c0`, drawing from `rng` from now on (the first
    /// candidate's budget first).
    pub fn new(c0: [f64; 3], mut rng: Stream) -> Self {
        let budget = rng.exp1();
        Self {
            c0,
            r: [0.0; 3],
            rng,
            budget,
        }
    }
}

/// An impurity's way through its stretches: which one it is in, and the counts so far.
struct Course {
    /// The impurity's index in the group.
    index: usize,
    /// The stretch in progress, from 1.
    stretch: usize,
    leg: Leg,
    counts: Counts,
}

/// A stretch of the dynamics in progress: the time it has left and its current window.
#[derive(Debug, Clone, Copy)]
struct Leg {
    /// Time left in the stretch, from the window's start.
    left: f64,
    /// The window's majorant and length (the window starts at the impurity's c0).
    majorant: Majorant,
    end: f64,
    /// Time of the window's last candidate (0 before the first).
    t: f64,
}

impl Dynamics {
    /// The dynamics at ξ* = `xi` ≥ 0 and h = `h` ∈ (0, 1) (validated by the caller).
    pub fn new(xi: f64, h: f64) -> Self {
        let a = 0.5 * xi;
        let (window, bound_growth) = if a > 0.0 {
            // Shortened by 4 ulp so that e^{aT} < 1 + 1/22 also after rounding.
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
            bound_growth,
            inv_rate_per_speed: 8.0 * h * MEAN_SPEED / 3.0,
        }
    }

    /// e^{at} − 1 for 0 ≤ t ≤ the window (0 at a = 0).
    #[inline(always)]
    fn growth(&self, t: f64) -> f64 {
        if self.a == 0.0 {
            0.0
        } else {
            expm1_small(self.a * t)
        }
    }

    /// Adds the displacement of a flight of length t from velocity `start` to `r`:
    /// start ∫₀^t e^{au} du = start (e^{at} − 1)/a, from `e` = e^{at} − 1 (start t at a = 0).
    #[inline(always)]
    fn track(&self, r: &mut [f64; 3], start: [f64; 3], e: f64, t: f64) {
        let reach = if self.a == 0.0 { t } else { e / self.a };
        for (ri, si) in r.iter_mut().zip(start) {
            *ri += si * reach;
        }
    }

    /// The majorant of a window that starts at velocity `start` (module docs).
    #[inline(always)]
    fn majorant(&self, start: [f64; 3]) -> Majorant {
        let start2 = dot(start, start);
        let b2 = start2 * self.bound_growth * self.bound_growth;
        let s = b2 + 1.0;
        let inv_root = 1.0 / s.sqrt();
        let inv_rest = 1.0 / (2.0 * s - 1.0);
        Majorant {
            inv_root,
            two_s: 2.0 * s,
            inv_rest,
            inv_rate: inv_root * self.inv_rate_per_speed,
        }
    }

    /// Runs each impurity of `imps` through `stretches` consecutive stretches of length `ds`
    /// ≥ 0 of s, exactly (module docs), tracking the displacement `r` in the stretches
    /// k > `track_after` (numbered from 1). After its stretch k, impurity i is shown to
    /// `observe(i, k, impurity, counts of the stretch)`; a `false` return stops that impurity's
    /// run.
    ///
    /// The impurities are independent and each draws from its own stream in the order it would
    /// alone, so what each does is the same however they are grouped. They run in pairs whose
    /// events are interleaved one by one: a collision starts a long chain of dependent
    /// operations (the new velocity, its majorant, the next candidate's time and verdict), and
    /// the core runs two such chains side by side (`benches/monte_carlo.rs`, best of alternated
    /// runs: 16–27 % more collisions per CPU-second than one impurity at a time; three at a
    /// time spill more registers and gained nothing). Each impurity of a pair goes through all its
    /// stretches before the pair waits for the slower one, so they rarely run alone.
    pub fn run(
        &self,
        imps: Vec<Impurity>,
        ds: f64,
        stretches: usize,
        track_after: usize,
        mut observe: impl FnMut(usize, usize, &Impurity, Counts) -> bool,
    ) {
        let course = |i: usize, imp: &Impurity| Course {
            index: i,
            stretch: 1,
            leg: self.leg(ds, imp.c0),
            counts: Counts::default(),
        };
        // Owned, so the pair's state can live in registers rather than behind a reference.
        let mut imps = imps.into_iter().enumerate();
        while let Some((i, mut a)) = imps.next() {
            let mut ca = course(i, &a);
            let mut on_a = stretches > 0;
            if let Some((j, mut b)) = imps.next() {
                let mut cb = course(j, &b);
                let mut on_b = stretches > 0;
                while on_a && on_b {
                    on_a = self.event(&mut ca, &mut a, ds, stretches, track_after, &mut observe);
                    on_b = self.event(&mut cb, &mut b, ds, stretches, track_after, &mut observe);
                }
                while on_b {
                    on_b = self.event(&mut cb, &mut b, ds, stretches, track_after, &mut observe);
                }
            }
            while on_a {
                on_a = self.event(&mut ca, &mut a, ds, stretches, track_after, &mut observe);
            }
        }
    }

    /// One event of an impurity's course; at a stretch's end, shows it to `observe` and starts
    /// the next stretch. Returns false when the course is over.
    #[inline(always)]
    fn event(
        &self,
        course: &mut Course,
        imp: &mut Impurity,
        ds: f64,
        stretches: usize,
        track_after: usize,
        observe: &mut impl FnMut(usize, usize, &Impurity, Counts) -> bool,
    ) -> bool {
        let track = course.stretch > track_after;
        if self.step(&mut course.leg, imp, &mut course.counts, track) {
            return true;
        }
        let counts = std::mem::take(&mut course.counts);
        if !observe(course.index, course.stretch, imp, counts) || course.stretch == stretches {
            return false;
        }
        course.stretch += 1;
        course.leg = self.leg(ds, imp.c0);
        true
    }

    /// A stretch of `left` ≥ 0 whose first window starts at velocity `start`.
    #[inline(always)]
    fn leg(&self, left: f64, start: [f64; 3]) -> Leg {
        Leg {
            left,
            majorant: self.majorant(start),
            end: left.min(self.window),
            t: 0.0,
        }
    }

    /// One event of a stretch: a candidate of the majorant, or the end of a window. Returns
    /// false when the stretch is done.
    ///
    /// Within a window the velocity is c0(t) = c_w e^{at}, so a null candidate changes no state
    /// but the Exp(1) budget (the flight is applied once, at the window's end or at the
    /// collision).
    #[inline(always)]
    fn step(&self, leg: &mut Leg, imp: &mut Impurity, counts: &mut Counts, track: bool) -> bool {
        // The window starts at the impurity's velocity, which changes only when it ends.
        let start = imp.c0;
        let next = leg.t + imp.budget * leg.majorant.inv_rate;
        if next >= leg.end {
            // No candidate left in the window: carry the budget over and fly to its end.
            imp.budget = (imp.budget - (leg.end - leg.t) / leg.majorant.inv_rate).max(0.0);
            let e = self.growth(leg.end);
            if track {
                self.track(&mut imp.r, start, e, leg.end);
            }
            imp.c0 = [
                start[0] + start[0] * e,
                start[1] + start[1] * e,
                start[2] + start[2] * e,
            ];
            if leg.end == leg.left {
                return false;
            }
            *leg = self.leg(leg.left - leg.end, imp.c0);
            return true;
        }
        leg.t = next;
        imp.budget = imp.rng.exp1();
        counts.candidates += 1;
        let e = self.growth(next);
        let scale = 1.0 + e;
        let c0 = [start[0] * scale, start[1] * scale, start[2] * scale];
        if let Some((g, len)) = leg.majorant.trial(c0, &mut imp.rng) {
            if track {
                self.track(&mut imp.r, start, e, next);
            }
            imp.c0 = c0;
            self.collide(&mut imp.c0, g, len, &mut imp.rng);
            counts.collisions += 1;
            // The rest restarts from the new velocity with a new majorant.
            *leg = self.leg(leg.left - next, imp.c0);
        }
        true
    }

    /// c0 ← c0 − h(g − |g|ω), equal in law to c0 − 2h(g·σ̂)σ̂ with σ̂ from the density
    /// (g·σ̂)₊/(π|g|) (module docs); `len` = |g|.
    #[inline(always)]
    fn collide(&self, c0: &mut [f64; 3], g: [f64; 3], len: f64, rng: &mut Stream) {
        let w = rng.direction();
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
            dynamics.collide(&mut c, g, g2.sqrt(), &mut rng);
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

    /// Mean and standard error of the ratio Σa/Σb of paired samples (delta method).
    fn ratio(pairs: &[(f64, f64)]) -> (f64, f64) {
        let n = pairs.len() as f64;
        let (ma, mb) = pairs
            .iter()
            .fold((0.0, 0.0), |(sa, sb), (a, b)| (sa + a / n, sb + b / n));
        let q = ma / mb;
        let var = pairs.iter().map(|(a, b)| (a - q * b).powi(2)).sum::<f64>() / n;
        (q, (var / n).sqrt() / mb)
    }

    /// The thinning draws partners from the hard-sphere law f(c1)|g| at the hard-sphere rate:
    /// at fixed c0 (ξ* = 0), the fraction of accepted candidates is ⟨|g|⟩_f/√S, and the
    /// accepted relative velocities have the |g|-weighted means of |g|², g·ĉ0 and (g·ĉ0)²
    /// (the reflected branch must give g, not −g, to pass), checked against plain draws
    /// c1 ~ f weighted by |g|; all within 5 standard errors. ⟨|g|⟩_f is the closed form
    /// (c + σ²/c) erf(c/(σ√2)) + σ(2/π)^½ e^{−c²/(2σ²)}, σ² = 1/3.
    #[test]
    fn thinning_samples_the_hard_sphere_law() {
        use crate::monte_carlo::bath::SIGMA;
        let dynamics = Dynamics::new(0.0, 0.1);
        for (case, c0) in [
            [0.0, 0.0, 0.0],
            [0.2, -0.1, 0.2],
            [0.6, 0.0, -0.8],
            [1.5, 2.0, 1.8],
        ]
        .into_iter()
        .enumerate()
        {
            let mut rng = Stream::new(11, case as u64);
            let majorant = dynamics.majorant(c0);
            let c = dot(c0, c0).sqrt();
            let axis = if c > 0.0 {
                c0.map(|x| x / c)
            } else {
                [0.0, 0.0, 1.0]
            };
            let n = 300_000;
            let mut accepted = Vec::new();
            for _ in 0..n {
                if let Some((g, len)) = majorant.trial(c0, &mut rng) {
                    assert!((len - dot(g, g).sqrt()).abs() <= 1e-12 * (1.0 + len));
                    accepted.push(g);
                }
            }
            let mean_g = if c > 0.0 {
                let s2 = SIGMA * SIGMA;
                (c + s2 / c) * hcs_model::erf::erf(c / (SIGMA * 2f64.sqrt()))
                    + SIGMA * (2.0 / std::f64::consts::PI).sqrt() * (-c * c / (2.0 * s2)).exp()
            } else {
                MEAN_SPEED
            };
            let p = mean_g / (c * c + 1.0).sqrt();
            let got = accepted.len() as f64 / f64::from(n);
            let se = (p * (1.0 - p) / f64::from(n)).sqrt();
            assert!(
                (got - p).abs() < 5.0 * se,
                "case {case}: acceptance {got} vs {p}"
            );
            let plain: Vec<[f64; 3]> = (0..n)
                .map(|_| {
                    let c1 = rng.maxwellian(1.0);
                    [c0[0] - c1[0], c0[1] - c1[1], c0[2] - c1[2]]
                })
                .collect();
            let along = |g: &[f64; 3]| dot(*g, axis);
            type Moment<'a> = (&'a str, &'a dyn Fn(&[f64; 3]) -> f64);
            let moments: [Moment; 3] = [
                ("|g|²", &|g| dot(*g, *g)),
                ("g·ĉ0", &along),
                ("(g·ĉ0)²", &|g| along(g).powi(2)),
            ];
            for (what, q) in moments {
                let pairs: Vec<(f64, f64)> = accepted.iter().map(|g| (q(g), 1.0)).collect();
                let (m, se_m) = ratio(&pairs);
                let weighted: Vec<(f64, f64)> = plain
                    .iter()
                    .map(|g| {
                        let len = dot(*g, *g).sqrt();
                        (q(g) * len, len)
                    })
                    .collect();
                let (want, se_w) = ratio(&weighted);
                let se = se_m.hypot(se_w);
                assert!(
                    (m - want).abs() < 5.0 * se,
                    "case {case}, {what}: {m} ± {se_m} vs {want} ± {se_w}"
                );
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
