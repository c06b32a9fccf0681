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
//! A window starts at a collision or at the start of a part (below), with the velocity c_w, and
//! lasts until the next of either. Inside it c0(s_w + τ) = λ c_w with λ = e^{aτ} ≥ 1, a = ξ*/2
//! ≥ 0: the direction ĉ0 is fixed and the speed grows. Write ρ = |c1| and pair the partner c1
//! with its mirror image −c1, whose relative velocity is g′ = c0 + c1. By the parallelogram
//! law |g|² + |g′|² = 2(|c0|² + ρ²), so at every τ of the window
//!
//! ```text
//! (|g| + |g′|)/2 ≤ ((|g|² + |g′|²)/2)^½ = (λ²|c_w|² + ρ²)^½ ≤ λ (|c_w|² + ρ²)^½ ≤ λ m(ρ),
//! m(ρ) := (|c_w|² + ρ² + S)/(2√S)
//! ```
//!
//! (the mean of two numbers is at most their quadratic mean; λ ≥ 1; then √x ≤ (x + S)/(2√S),
//! the arithmetic–geometric mean inequality, for any S > 0; S = |c_w|² + 1 = |c_w|² + ⟨ρ²⟩
//! minimises the total below). The majorant has at s_w + τ the marks' density
//! λ (3/(8h⟨c⟩)) f(c1) m(ρ), of total λM with M = (3/(8h⟨c⟩)) √S; the marks c1 come from the
//! mixture of f (weight 1 − 1/(2S)) and the ρ²-weighted Maxwellian ρ² f (weight 1/(2S);
//! ⟨ρ²⟩ = 1), both even in c1. A candidate with threshold T = 2λ m(ρ) U, U uniform on [0, 1),
//! is a collision with partner c1 if T < |g|, with partner −c1 if |g| ≤ T < |g| + |g′|
//! (≤ 2λm by the chain above), and null otherwise. With q(c1) = f(c1) m(ρ)/√S the marks'
//! law, a partner x arises from the mark x (the first branch) or from the mark −x (the second,
//! since g′ of the mark −x is g(x)), so its density is q(x)|g(x)|/(2λm) + q(−x)|g(x)|/(2λm) =
//! f(x)|g(x)|/(λ√S), as f and ρ are even. At the candidate rate λM this is
//! (3/(8h⟨c⟩)) f(x)|g(x)|, the true collision rate of partner x: by the thinning theorem the
//! accepted candidates are exactly the hard-sphere collisions. σ̂ is then drawn from its
//! conditional density, so the joint density f(c1)Θ(g·σ̂)(g·σ̂) is sampled exactly.
//!
//! # The window's clock
//! The candidates' rate λM = e^{aτ} M grows with the bound. On the window's clock
//!
//! ```text
//! ψ = ∫₀^τ e^{au} du = (e^{aτ} − 1)/a   (ψ = τ at a = 0),   dψ = λ dτ,
//! ```
//!
//! they are a homogeneous Poisson process of rate M (a time change), and all of the window is
//! linear in ψ: λ = 1 + aψ, c0 = (1 + aψ) c_w, and the displacement ∫c0 ds = ψ c_w. So the loop
//! needs no exponential: with one Exp(1) budget E the next candidate is at ψ + E/M. A window
//! ends at a collision or at its part's end. After a collision at ψ (bound λ) the clock left in
//! the part, `left`, is (left − ψ)/λ on the new window's clock, as ψ_old(τ_c + u) =
//! ψ_old(τ_c) + λ ψ_new(u) for the collision's time τ_c. At a part's end E − M·(clock left) is
//! again Exp(1) (memorylessness) and is carried into the next window. No time step, no bias.
//!
//! A stretch Δs between two grid times runs in n = ⌈aΔs⌉ equal parts, each of clock
//! (e^{aΔs/n} − 1)/a (`f64::exp_m1`, once per run): λ ≤ e in any window, and the clock is
//! finite for any ξ* and Δs (one part of (e^{aΔs} − 1)/a would overflow past aΔs ≈ 709). Parts
//! end at most a + 1/Δs times per unit s, little beside the collisions, of order 1/h.
//!
//! A window lasts about one mean free time, so λ stays near 1 and the growing bound costs few
//! null candidates: the acceptance at λ = 1 is ⟨|g|⟩/√S, 0.92 for |c0| → 0 (where |g| = ρ),
//! 0.92 at |c0| = 1, 0.96 at |c0| = 3 and → 1 as |c0| → ∞, and the runs of the Cost section
//! draw 1.055 candidates per collision at ξ* = 1.5, 1.094 at ξ* = 1 and 1.067 at ξ* = 0. The
//! triangle bound |g| ≤ |c0| + ρ, with marks from f and the speed-weighted ρ f, accepts
//! ⟨|g|⟩/(|c0| + ⟨c⟩): 0.68 at |c0| = 1 (1.1–1.4 candidates per collision in the runs
//! measured before the pairing).
//!
//! Any orthogonal involution that maps c0 to −c0 pairs the same way, with the same m(ρ). The
//! mirror needs nothing of the window: the reflection in the plane normal to ĉ0, used before,
//! needed c1·ĉ0 and a division by |c_w|² per window (503 → 487 instructions and 0.41 → 0.37
//! mispredicted branches per collision at ξ* = 1.5 when it was dropped).
//!
//! The growing bound replaced a fixed one, B = |c_w|(1 + 1/22) over windows of at most
//! ln(1 + 1/22)/a, which needed e^{aτ} − 1 at every candidate (a hand-written degree-7
//! polynomial, libm's exp_m1 having taken a fifth of the run time) and ended windows without a
//! collision, the more the rarer collisions are: in the runs of the Cost section 493 → 451
//! instructions and 0.38 → 0.34 mispredicted branches per collision at ξ* = 1.5, 512 → 476 at
//! ξ* = 1, and 1306 → 478 at ξ* = 1.5, h = 0.5 (1.5 → 0.8 mispredicted branches); 17–23 % more
//! collisions per CPU-second in `benches/monte_carlo.rs` (medians of 5 alternated runs). Capping the growth instead (ending a
//! window at λ = 1 + 1/8, 1 + 1/4, 1 + 1/2 or 2) trades window ends for null candidates: more
//! instructions per collision at every cap measured.
//!
//! The mixture's choice U < 1/(2S) and the threshold share one uniform: given the choice,
//! 2S·U (chosen) or (2S·U − 1)/(2S − 1) (not chosen) is again uniform on [0, 1) (to rounding,
//! without a branch: the choice is a coin flip a predictor cannot learn). The shared
//! uniform loses log₂(2S) bits in the branch of probability 1/(2S), so the expected error of
//! the threshold's resolution is 2 × 2⁻⁵³ per candidate, as with two fresh uniforms.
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
//! Measured with callgrind on `hcs mc --xi 1.5 --h 0.01 --start sharp --phi0 2 --particles 200`
//! (one thread; the whole run over its collisions): 1.055 candidates, 451 instructions and 0.34
//! mispredicted branches per collision; 476 and 0.47 at `--xi 1 --phi0 0.1`, 467 and 0.43 at
//! `--xi 0 --h 0.5 --s-max 2000 --phi0 0.1`.
//! Of the instructions (counted at 503, before the mirror), 37 % make the random numbers (6.5
//! variates and a direction a collision: xoroshiro128++ and rand_distr's ziggurats), 27 % are
//! register copies and spills (two impurities' states in the sixteen registers of SSE2, the
//! portable x86-64 baseline: no AVX's three-operand forms, no FMA), the rest is the arithmetic
//! above. Tried and dropped (most with the fixed bound of the previous section), measured the
//! same way and by alternated runs of `benches/monte_carlo.rs`:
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
//!   with the growing bound, on an AMD EPYC (Zen 2) VM, the whole build for x86-64-v3 was
//!   +4 to +6 % at ξ* = 1.5 and 1 and −8 % at ξ* = 0 (medians of 8 alternated runs);
//! - the verdict without square roots, T < |g| + |g′| as T² − 2Q < 0 or
//!   (T² − 2Q)² < 4|g|²|g′|² = 4(Q² − 4(c0·c1)²), Q = |c0|² + ρ², with the partner c1 = k(x, y, z)
//!   and k = (ρ²/r²)^½ taken only for a collision (two square roots and a division fewer per
//!   candidate): 486 instead of 451 instructions and 0.72 instead of 0.34 mispredicted branches
//!   (the two cases of the test became two branches), 9–11 % slower;
//! - the variates drawn ahead, 32 candidates' and 32 directions' at a time: 590 instructions,
//!   0.93 mispredicted branches, 15–25 % slower;
//! - two disc points per attempt, the first inside chosen without a branch: 0.25 fewer
//!   mispredicted branches, 50 more instructions, no faster;
//! - a shorter chain from collision to verdict (the budget scaled before the majorant's
//!   reciprocal, g = (c_w − c1) + c_w(λ − 1), c0′ = (c0 − hg) + |g|(hω)): 15 more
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
//!   square roots, on the chain to the verdict): 1–5 % slower in 40 alternated runs.

use super::bath::{MEAN_SPEED, Stream, dot, flag};

/// The constants of the dynamics at (ξ*, h).
#[derive(Debug, Clone, Copy)]
pub struct Dynamics {
    h: f64,
    /// a = ξ*/2: the growth rate of c0 between collisions.
    a: f64,
    /// 8h⟨c⟩/3: the inverse of the collision rate per unit s and per unit |g| (module docs).
    inv_rate_per_speed: f64,
}

/// The majorant of one window (module docs), from the window's start velocity c_w: with
/// S = |c_w|² + 1, the marks' bound is λ m(ρ), m(ρ) = (|c_w|² + S + ρ²)/(2√S), and the
/// candidate rate per unit of the window's clock ψ is M = (3/(8h⟨c⟩))√S.
#[derive(Debug, Clone, Copy)]
struct Majorant {
    /// 1/√S.
    inv_root: f64,
    /// 2S: the ρ²-weighted law is chosen when 2S·U < 1; 2S − 1 = |c_w|² + S.
    two_s: f64,
    /// 1/(2S − 1): the threshold's uniform from the shared one.
    inv_rest: f64,
    /// 1/M.
    inv_rate: f64,
}

impl Majorant {
    /// One candidate's mark and verdict at the velocity `c0` = λ c_w, `growth` = λ ≥ 1:
    /// `Some((g, |g|))` with g = c0 − partner for a collision, `None` for a null event.
    #[inline(always)]
    fn trial(&self, c0: [f64; 3], growth: f64, rng: &mut Stream) -> Option<([f64; 3], f64)> {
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
        let threshold = v * (self.two_s - 1.0 + rho2) * (self.inv_root * growth);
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
    /// Collisions.
    pub collisions: u64,
    /// Candidates of the majorant (collisions and null events).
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

/// The stretches of a run: each of length Δs of s, run in `parts` equal parts of clock
/// length `clock` (module docs).
#[derive(Debug, Clone, Copy)]
struct Schedule {
    stretches: usize,
    track_after: usize,
    parts: u64,
    clock: f64,
}

/// An impurity's way through its stretches: which one it is in, and the counts so far.
struct Course {
    /// The impurity's index in the group.
    index: usize,
    /// The stretch in progress, from 1, and its part in progress, from 1.
    stretch: usize,
    part: u64,
    leg: Leg,
    counts: Counts,
}

/// A part of a stretch in progress: its current window and what is left of it, both on the
/// window's clock ψ (module docs).
#[derive(Debug, Clone, Copy)]
struct Leg {
    /// The part's clock left, from the window's start.
    left: f64,
    /// The window's majorant (the window starts at the impurity's c0).
    majorant: Majorant,
    /// The clock at the window's last candidate (0 before the first).
    psi: f64,
}

impl Dynamics {
    /// The dynamics at ξ* = `xi` ≥ 0 and h = `h` ∈ (0, 1) (validated by the caller).
    pub fn new(xi: f64, h: f64) -> Self {
        let a = 0.5 * xi;
        Self {
            h,
            a,
            inv_rate_per_speed: 8.0 * h * MEAN_SPEED / 3.0,
        }
    }

    /// The majorant of a window that starts at velocity `start` (module docs).
    #[inline(always)]
    fn majorant(&self, start: [f64; 3]) -> Majorant {
        let s = dot(start, start) + 1.0;
        let inv_root = 1.0 / s.sqrt();
        Majorant {
            inv_root,
            two_s: 2.0 * s,
            inv_rest: 1.0 / (2.0 * s - 1.0),
            inv_rate: inv_root * self.inv_rate_per_speed,
        }
    }

    /// The schedule of `stretches` stretches of length `ds` of s: n = ⌈a·Δs⌉ parts each, so
    /// that a part's clock (e^{aΔs/n} − 1)/a ≤ (e − 1)/a is finite for any ξ* and Δs.
    fn schedule(&self, ds: f64, stretches: usize, track_after: usize) -> Schedule {
        let parts = (self.a * ds).ceil().max(1.0);
        let part = ds / parts;
        Schedule {
            stretches,
            track_after,
            // Saturates only where the run could never end anyway.
            parts: parts as u64,
            clock: if self.a > 0.0 {
                (self.a * part).exp_m1() / self.a
            } else {
                part
            },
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
    /// time spill more registers and gained nothing, and were 9 % slower on an AMD EPYC, Zen 2).
    /// Each impurity of a pair goes through all its stretches before the pair waits for the
    /// slower one, so they rarely run alone.
    pub fn run(
        &self,
        imps: Vec<Impurity>,
        ds: f64,
        stretches: usize,
        track_after: usize,
        mut observe: impl FnMut(usize, usize, &Impurity, Counts) -> bool,
    ) {
        let plan = self.schedule(ds, stretches, track_after);
        let course = |i: usize, imp: &Impurity| Course {
            index: i,
            stretch: 1,
            part: 1,
            leg: self.leg(plan.clock, imp.c0),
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
                    on_a = self.event(&mut ca, &mut a, &plan, &mut observe);
                    on_b = self.event(&mut cb, &mut b, &plan, &mut observe);
                }
                while on_b {
                    on_b = self.event(&mut cb, &mut b, &plan, &mut observe);
                }
            }
            while on_a {
                on_a = self.event(&mut ca, &mut a, &plan, &mut observe);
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
        plan: &Schedule,
        observe: &mut impl FnMut(usize, usize, &Impurity, Counts) -> bool,
    ) -> bool {
        let track = course.stretch > plan.track_after;
        if self.step(&mut course.leg, imp, &mut course.counts, track) {
            return true;
        }
        if course.part < plan.parts {
            course.part += 1;
        } else {
            let counts = std::mem::take(&mut course.counts);
            if !observe(course.index, course.stretch, imp, counts)
                || course.stretch == plan.stretches
            {
                return false;
            }
            course.stretch += 1;
            course.part = 1;
        }
        course.leg = self.leg(plan.clock, imp.c0);
        true
    }

    /// A part with clock `left` ≥ 0 whose first window starts at velocity `start`.
    #[inline(always)]
    fn leg(&self, left: f64, start: [f64; 3]) -> Leg {
        Leg {
            left,
            majorant: self.majorant(start),
            psi: 0.0,
        }
    }

    /// One event of a part: a candidate of the majorant, or the part's end. Returns false at
    /// the part's end.
    ///
    /// Within a window the velocity is c0 = λ c_w with λ = 1 + aψ on the window's clock ψ, so
    /// a null candidate changes no state but the Exp(1) budget (the flight is applied once, at
    /// the window's end or at the collision).
    #[inline(always)]
    fn step(&self, leg: &mut Leg, imp: &mut Impurity, counts: &mut Counts, track: bool) -> bool {
        // The window starts at the impurity's velocity, which changes only when it ends.
        let start = imp.c0;
        let next = leg.psi + imp.budget * leg.majorant.inv_rate;
        if next >= leg.left {
            // No candidate left in the part: carry the budget over and fly to its end.
            imp.budget = (imp.budget - (leg.left - leg.psi) / leg.majorant.inv_rate).max(0.0);
            self.fly(imp, start, leg.left, track);
            return false;
        }
        leg.psi = next;
        imp.budget = imp.rng.exp1();
        counts.candidates += 1;
        let (c0, growth) = self.flown(start, next);
        if let Some((g, len)) = leg.majorant.trial(c0, growth, &mut imp.rng) {
            self.fly(imp, start, next, track);
            self.collide(&mut imp.c0, g, len, &mut imp.rng);
            counts.collisions += 1;
            // The rest restarts from the new velocity with a new majorant and clock.
            *leg = self.leg((leg.left - next) / growth, imp.c0);
        }
        true
    }

    /// The flight of the window that starts at `start` to its clock `psi`: c0 = (1 + aψ) c_w,
    /// and (with `track`) r += ψ c_w, the displacement ∫c0 ds (module docs).
    #[inline(always)]
    fn fly(&self, imp: &mut Impurity, start: [f64; 3], psi: f64, track: bool) {
        if track {
            for (r, c) in imp.r.iter_mut().zip(start) {
                *r += c * psi;
            }
        }
        imp.c0 = self.flown(start, psi).0;
    }

    /// The velocity at the clock `psi` of the window that starts at `start`, (1 + aψ) c_w, and
    /// its growth λ = 1 + aψ (module docs).
    #[inline(always)]
    fn flown(&self, start: [f64; 3], psi: f64) -> ([f64; 3], f64) {
        let growth = 1.0 + self.a * psi;
        (start.map(|c| c * growth), growth)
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
    /// at c0 = λ c_w, a window's start velocity c_w grown by λ, the fraction of accepted
    /// candidates is ⟨|g|⟩_f/(λ√S), S = |c_w|² + 1, and the accepted relative velocities have
    /// the |g|-weighted means of |g|², g·ĉ0 and (g·ĉ0)² (the mirrored branch must give g, not
    /// −g, to pass), checked against plain draws c1 ~ f weighted by |g|; all within 5 standard
    /// errors. ⟨|g|⟩_f is the closed form (c + σ²/c) erf(c/(σ√2)) + σ(2/π)^½ e^{−c²/(2σ²)},
    /// σ² = 1/3, c = |c0|.
    #[test]
    fn thinning_samples_the_hard_sphere_law() {
        use crate::monte_carlo::bath::SIGMA;
        let dynamics = Dynamics::new(0.0, 0.1);
        for (case, (start, growth)) in [
            ([0.0, 0.0, 0.0], 1.0),
            ([0.2, -0.1, 0.2], 1.0),
            ([0.6, 0.0, -0.8], std::f64::consts::E),
            ([1.5, 2.0, 1.8], 1.05),
        ]
        .into_iter()
        .enumerate()
        {
            let mut rng = Stream::new(11, case as u64);
            let majorant = dynamics.majorant(start);
            let c0 = start.map(|x| x * growth);
            let c = dot(c0, c0).sqrt();
            let axis = if c > 0.0 {
                c0.map(|x| x / c)
            } else {
                [0.0, 0.0, 1.0]
            };
            let n = 300_000;
            let mut accepted = Vec::new();
            for _ in 0..n {
                if let Some((g, len)) = majorant.trial(c0, growth, &mut rng) {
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
            let p = mean_g / (growth * (dot(start, start) + 1.0).sqrt());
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
}
