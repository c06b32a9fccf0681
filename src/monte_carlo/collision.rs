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
//! needs no exponential: with an Exp(1) budget E the candidate is at ψ = E/M.
//!
//! A window ends at its candidate, a collision or a null event, or at its part's end, and the
//! next starts there from the velocity of that moment with its own majorant and a fresh Exp(1)
//! budget. This is exact: a candidate's time is a stopping time of the process, and the
//! majorant may depend on everything up to it (thinning with an intensity adapted to the
//! past, Ogata 1981); at a null event the velocity is the flown one and the window simply
//! restarts (its bound, from the grown velocity, is at least as tight). Every candidate thus
//! does the same work, which is what lets two impurities run in lockstep (Cost, below). The
//! part's clock left, `left`, is kept on the part's own clock ψ_p, which runs `gain` = the
//! growth since the part's start times as fast as the window's (ψ_p(τ_c + u) = ψ_p(τ_c) + λ_c
//! ψ_new(u) at a candidate τ_c): a candidate at ψ is inside the part if gain·ψ < left, and then
//! left −= gain·ψ and gain *= λ, with no division. At a part's end E − M·(left/gain) is again
//! Exp(1) (memorylessness) and is carried into the next part. No time step, no bias.
//!
//! A stretch Δs between two grid times runs in n = ⌈aΔs⌉ equal parts, each of clock
//! (e^{aΔs/n} − 1)/a (`f64::exp_m1`, once per run): λ ≤ e in any window, and the clock is
//! finite for any ξ* and Δs (one part of (e^{aΔs} − 1)/a would overflow past aΔs ≈ 709). Parts
//! end at most a + 1/Δs times per unit s, little beside the collisions, of order 1/h.
//!
//! A window lasts at most one mean free time, so λ stays near 1 and the growing bound costs
//! few null candidates: the acceptance at λ = 1 is ⟨|g|⟩/√S, 0.92 for |c0| → 0 (where |g| = ρ),
//! 0.92 at |c0| = 1, 0.96 at |c0| = 3 and → 1 as |c0| → ∞. The triangle bound |g| ≤ |c0| + ρ,
//! with marks from f and the speed-weighted ρ f, accepts only ⟨|g|⟩/(|c0| + ⟨c⟩), 0.68 at
//! |c0| = 1.
//!
//! Any orthogonal involution that maps c0 to −c0 pairs the same way, with the same m(ρ). The
//! mirror needs nothing of the window, where a reflection in the plane normal to ĉ0 would need
//! c1·ĉ0 and a division by |c_w|² per window.
//!
//! The bound grows with the speed rather than being fixed over a short window: a fixed bound
//! needs e^{aτ} − 1 at every candidate and ends windows without a collision, the more the
//! rarer collisions are; capping the growth instead trades window ends for null candidates.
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
//! normals, a cross product and a division). ω is drawn at every candidate and the jump scaled
//! by 1 or 0 (a null event's c0 is unchanged to the bit), so the verdict is a factor, not a
//! branch.
//!
//! # Cost
//! The impurities run in pairs, and a pair's arithmetic runs in the two lanes of SSE2
//! registers (`wide::f64x2`, the portable x86-64 baseline): one instruction stream, every
//! candidate the same work in both lanes, the two streams taking turns variate by variate.
//! That halves the square roots and divisions (a `sqrtpd` of two lanes costs what a `sqrtsd`
//! of one does), halves the registers the state needs, and lets the core overlap the two
//! impurities' dependency chains, which two impurities' events interleaved one by one, each a
//! long scalar chain, do not. A finished impurity's lane goes to the next of its group, so a
//! lone impurity (its ghost lane computed and dropped) runs only at the end of a group.
//!
//! The speed of this loop depends on its code layout: measure any change to it
//! (`cargo bench --bench monte_carlo` and callgrind; docs/performance/monte-carlo.md).

use wide::f64x2;

use super::bath::{MEAN_SPEED, Stream, direction, partner};

/// The constants of the dynamics at (ξ*, h).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dynamics {
    h: f64,
    /// a = ξ*/2: the growth rate of c0 between collisions.
    a: f64,
    /// 8h⟨c⟩/3: the inverse of the collision rate per unit s and per unit |g| (module docs).
    inv_rate_per_speed: f64,
}

/// The majorants of a pair's windows (module docs), from their start velocities c_w: with
/// S = |c_w|² + 1, the marks' bound is λ m(ρ), m(ρ) = (|c_w|² + S + ρ²)/(2√S), and the
/// candidate rate per unit of the window's clock ψ is M = (3/(8h⟨c⟩))√S.
#[derive(Debug, Clone, Copy)]
struct Majorant {
    /// 1/√S.
    inv_root: f64x2,
    /// 2S: the ρ²-weighted law is chosen when 2S·U < 1; 2S − 1 = |c_w|² + S.
    two_s: f64x2,
    /// 1/(2S − 1): the threshold's uniform from the shared one.
    inv_rest: f64x2,
    /// 1/M.
    inv_rate: f64x2,
}

/// A candidate's variates: the uniform U of the mixture's choice and the threshold, and its
/// partner's three normals and exponential ([`partner`]).
#[derive(Debug, Clone, Copy)]
struct Mark {
    u: f64x2,
    normals: [f64x2; 3],
    e: f64x2,
}

/// A candidate's verdict: `hit` is 1 for a collision and 0 for a null event; g = c0 − partner
/// and `len` = |g| (for a null event, of either partner).
#[derive(Debug, Clone, Copy)]
struct Verdict {
    hit: f64x2,
    g: [f64x2; 3],
    len: f64x2,
}

/// Counts of one stretch of the dynamics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Counts {
    /// Collisions.
    pub(crate) collisions: u64,
    /// Candidates of the majorant (collisions and null events).
    pub(crate) candidates: u64,
}

/// An impurity at the start of its run: its scaled velocity, its random stream and the Exp(1)
/// budget to its first candidate.
pub(crate) struct Impurity {
    /// Scaled velocity c0 = v0/v_f.
    pub(crate) c0: [f64; 3],
    rng: Stream,
    budget: f64,
}

impl Impurity {
    /// An impurity at the origin with velocity `c0`, drawing from `rng` from now on (the first
    /// candidate's budget first).
    pub(crate) fn new(c0: [f64; 3], mut rng: Stream) -> Self {
        let budget = rng.exp1();
        Self { c0, rng, budget }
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

impl Schedule {
    /// 1 if the displacement is tracked in stretch `stretch` (numbered from 1), else 0.
    #[inline(always)]
    fn track(&self, stretch: usize) -> f64 {
        if stretch > self.track_after { 1.0 } else { 0.0 }
    }
}

/// An impurity's way through its stretches.
#[derive(Debug, Clone, Copy)]
struct Course {
    /// The impurity's index in the group.
    index: usize,
    /// The stretch in progress, from 1, and its part in progress, from 1.
    stretch: usize,
    part: u64,
    counts: Counts,
}

impl Course {
    /// Impurity `index` at the start of its first stretch.
    fn new(index: usize) -> Self {
        Self {
            index,
            stretch: 1,
            part: 1,
            counts: Counts::default(),
        }
    }
}

/// Two impurities side by side, or one and its ghost (a copy that draws nothing and follows
/// it): the state that arithmetic touches in the two lanes of SSE2 registers, lane k
/// impurity k's, and beside it their streams and courses.
struct Pair {
    /// The velocity at the window's start.
    c0: [f64x2; 3],
    /// The displacement ∫c0 ds over the stretches run with tracking.
    r: [f64x2; 3],
    /// The Exp(1) budget to the next candidate.
    budget: f64x2,
    /// The part's clock left, on the part's own clock.
    left: f64x2,
    /// The growth λ since the part's start: the part's clock runs `gain` times as fast as
    /// the window's.
    gain: f64x2,
    majorant: Majorant,
    rng: [Stream; 2],
    course: [Course; 2],
}

/// Lane k of a vector.
#[inline(always)]
fn lane(v: [f64x2; 3], k: usize) -> [f64; 3] {
    v.map(|c| c.to_array()[k])
}

/// 1 where `mask` is set, else 0.
#[inline(always)]
fn ones(mask: f64x2) -> f64x2 {
    mask & f64x2::ONE
}

/// The mask of the lanes in the bit set `bits` (bit k for lane k).
#[inline(always)]
fn mask(bits: u32) -> f64x2 {
    let on = |k: u32| f64::from_bits(if bits >> k & 1 == 1 { u64::MAX } else { 0 });
    f64x2::new([on(0), on(1)])
}

/// |v|².
#[inline(always)]
fn norm2(v: [f64x2; 3]) -> f64x2 {
    v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
}

/// The variates of a candidate.
#[derive(Debug, Clone, Copy)]
enum Variate {
    Uniform,
    Normal,
    Exp,
}

impl Variate {
    #[inline(always)]
    fn draw(self, rng: &mut Stream) -> f64 {
        match self {
            Variate::Uniform => rng.uniform(),
            Variate::Normal => rng.normal(),
            Variate::Exp => rng.exp1(),
        }
    }
}

/// One variate per impurity, N = 2, or one for lane 0 and its ghost, N = 1. (An enum rather
/// than a function argument: LLVM does not inline the functions' call shims into a loop as
/// large as `Dynamics::run`'s.)
#[inline(always)]
fn draw<const N: usize>(rng: &mut [Stream; 2], variate: Variate) -> f64x2 {
    if N == 2 {
        let a = variate.draw(&mut rng[0]);
        f64x2::new([a, variate.draw(&mut rng[1])])
    } else {
        f64x2::splat(variate.draw(&mut rng[0]))
    }
}

impl Pair {
    /// Impurity `first` at the start of its course, and its ghost.
    fn new(dynamics: &Dynamics, plan: &Schedule, first: (usize, Impurity)) -> Self {
        let (index, imp) = first;
        let c0 = imp.c0.map(f64x2::splat);
        Self {
            c0,
            r: [f64x2::ZERO; 3],
            budget: f64x2::splat(imp.budget),
            left: f64x2::splat(plan.clock),
            gain: f64x2::ONE,
            majorant: dynamics.majorant(c0),
            rng: [imp.rng.clone(), imp.rng],
            course: [Course::new(index); 2],
        }
    }

    /// Impurity `imp` at the start of its course, in lane k.
    fn enter(&mut self, dynamics: &Dynamics, plan: &Schedule, k: usize, imp: (usize, Impurity)) {
        let (index, imp) = imp;
        let set = |v: &mut f64x2, x: f64| {
            let mut both = v.to_array();
            both[k] = x;
            *v = f64x2::new(both);
        };
        for i in 0..3 {
            set(&mut self.c0[i], imp.c0[i]);
            set(&mut self.r[i], 0.0);
        }
        set(&mut self.budget, imp.budget);
        set(&mut self.left, plan.clock);
        set(&mut self.gain, 1.0);
        // The other lane's window is the same: its majorant comes out the same to the bit.
        self.majorant = dynamics.majorant(self.c0);
        self.rng[k] = imp.rng;
        self.course[k] = Course::new(index);
    }

    /// Lane k alone, in lane 0 and its ghost.
    fn alone(&mut self, k: usize) {
        let keep = |v: f64x2| f64x2::splat(v.to_array()[k]);
        self.c0 = self.c0.map(keep);
        self.r = self.r.map(keep);
        self.budget = keep(self.budget);
        self.left = keep(self.left);
        self.gain = keep(self.gain);
        self.majorant = Majorant {
            inv_root: keep(self.majorant.inv_root),
            two_s: keep(self.majorant.two_s),
            inv_rest: keep(self.majorant.inv_rest),
            inv_rate: keep(self.majorant.inv_rate),
        };
        self.rng.swap(0, k);
        self.course.swap(0, k);
    }

    /// The window's clock at the next candidate, and the lanes (bit k for lane k) whose next
    /// candidate is inside their part.
    #[inline(always)]
    fn next(&self) -> (f64x2, u32) {
        let next = self.budget * self.majorant.inv_rate;
        (next, (next * self.gain).simd_lt(self.left).to_bitmask())
    }
}

impl Dynamics {
    /// The dynamics at ξ* = `xi` ≥ 0 and h = `h` ∈ (0, 1) (validated by the caller).
    pub(crate) fn new(xi: f64, h: f64) -> Self {
        let a = 0.5 * xi;
        Self {
            h,
            a,
            inv_rate_per_speed: 8.0 * h * MEAN_SPEED / 3.0,
        }
    }

    /// The majorants of windows that start at velocities `start` (module docs).
    #[inline(always)]
    fn majorant(&self, start: [f64x2; 3]) -> Majorant {
        let s = norm2(start) + f64x2::ONE;
        let inv_root = f64x2::ONE / s.sqrt();
        let two_s = f64x2::splat(2.0) * s;
        Majorant {
            inv_root,
            two_s,
            inv_rest: f64x2::ONE / (two_s - f64x2::ONE),
            inv_rate: inv_root * f64x2::splat(self.inv_rate_per_speed),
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
    /// ≥ 0 of s, exactly (module docs), tracking the displacement r = ∫c0 ds in the stretches
    /// k > `track_after` (numbered from 1). After its stretch k, impurity i is shown to
    /// `observe(i, k, c0, r, counts of the stretch)`; a `false` return stops that impurity's
    /// run.
    ///
    /// The impurities are independent and each draws from its own stream in the order it would
    /// alone, so what each does is the same to the bit however they are grouped. They run in
    /// pairs, side by side in the lanes of SSE2 registers (module docs, Cost).
    pub fn run(
        &self,
        imps: Vec<Impurity>,
        ds: f64,
        stretches: usize,
        track_after: usize,
        mut observe: impl FnMut(usize, usize, [f64; 3], [f64; 3], Counts) -> bool,
    ) {
        if stretches == 0 {
            return;
        }
        let plan = self.schedule(ds, stretches, track_after);
        let mut queue = imps.into_iter().enumerate();
        let Some(first) = queue.next() else {
            return;
        };
        let mut pair = Pair::new(self, &plan, first);
        let mut on = [true, false];
        let mut refill = |pair: &mut Pair, on: &mut [bool; 2]| {
            for (k, on) in on.iter_mut().enumerate() {
                if !*on && let Some(imp) = queue.next() {
                    pair.enter(self, &plan, k, imp);
                    *on = true;
                }
            }
        };
        refill(&mut pair, &mut on);
        while on == [true; 2] {
            while on == [true; 2] {
                let (next, inside) = pair.next();
                if inside == 0b11 {
                    self.candidates::<2>(&mut pair, next, &plan);
                } else {
                    // A part's end draws nothing: the other's candidate waits a turn.
                    for (k, on) in on.iter_mut().enumerate() {
                        if inside >> k & 1 == 0 {
                            *on = self.part_end(&mut pair, k, 1 << k, &plan, &mut observe);
                        }
                    }
                }
            }
            // A finished impurity's lane goes to the next in the queue.
            refill(&mut pair, &mut on);
        }
        match on {
            [true, false] => pair.alone(0),
            [false, true] => pair.alone(1),
            _ => return,
        }
        loop {
            let (next, inside) = pair.next();
            if inside & 1 == 1 {
                self.candidates::<1>(&mut pair, next, &plan);
            } else if !self.part_end(&mut pair, 0, 0b11, &plan, &mut observe) {
                return;
            }
        }
    }

    /// The end of impurity k's part, when its next candidate is beyond it, in the lanes `bits`
    /// (k's, and its ghost's when alone): the flight to the end (the other lane flies by 0, to
    /// the bit unchanged); at a stretch's end, shows the impurity to `observe` and starts the
    /// next stretch. Returns false when the course is over.
    #[inline(always)]
    fn part_end(
        &self,
        p: &mut Pair,
        k: usize,
        bits: u32,
        plan: &Schedule,
        observe: &mut impl FnMut(usize, usize, [f64; 3], [f64; 3], Counts) -> bool,
    ) -> bool {
        let lanes_k = mask(bits);
        // The window's clock to the part's end; the budget left over carries into the next
        // part (memorylessness, module docs).
        let rest = lanes_k & (p.left / p.gain);
        p.budget = (p.budget - rest / p.majorant.inv_rate).max(f64x2::ZERO);
        let course = &mut p.course[k];
        let track = plan.track(course.stretch);
        let (c0, _) = self.flown(p.c0, rest);
        p.r = std::array::from_fn(|i| p.r[i] + p.c0[i] * (rest * f64x2::splat(track)));
        p.c0 = c0;
        if course.part < plan.parts {
            course.part += 1;
        } else {
            let counts = std::mem::take(&mut course.counts);
            if !observe(
                course.index,
                course.stretch,
                lane(p.c0, k),
                lane(p.r, k),
                counts,
            ) || course.stretch == plan.stretches
            {
                return false;
            }
            course.stretch += 1;
            course.part = 1;
        }
        p.left = lanes_k.select(f64x2::splat(plan.clock), p.left);
        p.gain = lanes_k.select(f64x2::ONE, p.gain);
        // The other lane's window is the same: its majorant comes out the same to the bit.
        p.majorant = self.majorant(p.c0);
        true
    }

    /// One candidate of each of the pair's impurities (N = 2), or of lane 0 and its ghost
    /// (N = 1), at the windows' clocks `next` inside their parts, both lanes at once and no
    /// branch on the verdicts: the flight to the candidate, its mark and verdict, the jump
    /// (scaled by 0 for a null event), and a new window from the velocity after it (module
    /// docs). Each stream draws in the order it would alone, the two taking turns variate by
    /// variate.
    #[inline(always)]
    fn candidates<const N: usize>(&self, p: &mut Pair, next: f64x2, plan: &Schedule) {
        let start = p.c0;
        let (c0, growth) = self.flown(start, next);
        p.budget = draw::<N>(&mut p.rng, Variate::Exp);
        let mark = Mark {
            u: draw::<N>(&mut p.rng, Variate::Uniform),
            normals: [
                draw::<N>(&mut p.rng, Variate::Normal),
                draw::<N>(&mut p.rng, Variate::Normal),
                draw::<N>(&mut p.rng, Variate::Normal),
            ],
            e: draw::<N>(&mut p.rng, Variate::Exp),
        };
        let Verdict { hit, g, len } = self.trial(&p.majorant, c0, growth, mark);
        let turn = {
            let v = [
                p.rng[0].direction_variates(),
                if N == 2 {
                    p.rng[1].direction_variates()
                } else {
                    [0.0; 4]
                },
            ];
            direction(std::array::from_fn(|i| f64x2::new([v[0][i], v[N - 1][i]])))
        };
        p.c0 = self.collide(c0, hit, g, len, turn);
        let track = p.course.map(|c| plan.track(c.stretch));
        let track = f64x2::new([track[0], track[N - 1]]);
        let dt = next * track;
        p.r = std::array::from_fn(|i| p.r[i] + start[i] * dt);
        // The rest of the part, on the new window's clock.
        p.left -= next * p.gain;
        p.gain *= growth;
        p.majorant = self.majorant(p.c0);
        let hits = hit.simd_gt(f64x2::ZERO).to_bitmask();
        for (k, course) in p.course.iter_mut().take(N).enumerate() {
            course.counts.candidates += 1;
            course.counts.collisions += u64::from(hits >> k & 1);
        }
    }

    /// The verdicts on candidates with marks `mark` at the velocities `c0` = λ c_w, `growth`
    /// = λ ≥ 1, of windows with majorants `majorant` (module docs).
    #[inline(always)]
    fn trial(&self, majorant: &Majorant, c0: [f64x2; 3], growth: f64x2, mark: Mark) -> Verdict {
        let Majorant {
            inv_root,
            two_s,
            inv_rest,
            ..
        } = *majorant;
        let Mark { u, normals, e } = mark;
        // One uniform for the mixture's choice and the threshold (module docs).
        let u = u * two_s;
        let weighted = ones(u.simd_lt(f64x2::ONE));
        let v = (u - (f64x2::ONE - weighted)) * (inv_rest + weighted * (f64x2::ONE - inv_rest));
        let (c1, rho2) = partner(normals, e, weighted);
        // g = c0 − c1 and g′ = c0 + c1, the mirrored partner −c1's.
        let len = norm2(std::array::from_fn(|i| c0[i] - c1[i])).sqrt();
        let len_mirrored = norm2(std::array::from_fn(|i| c0[i] + c1[i])).sqrt();
        let threshold = v * (two_s - f64x2::ONE + rho2) * (inv_root * growth);
        // Which partner is a fair coin given the pair: a flag, not a branch. The partner is
        // ±c1 exactly, and one of the two terms of the length is exactly 0.
        let r = ones(threshold.simd_ge(len));
        let sign = f64x2::ONE - f64x2::splat(2.0) * r;
        Verdict {
            hit: ones(threshold.simd_lt(len + len_mirrored)),
            g: std::array::from_fn(|i| c0[i] - sign * c1[i]),
            len: (f64x2::ONE - r) * len + r * len_mirrored,
        }
    }

    /// c0 − h(g − |g|ω) for a collision (`hit` = 1), equal in law to c0 − 2h(g·σ̂)σ̂ with σ̂
    /// from the density (g·σ̂)₊/(π|g|) when ω is a uniform unit vector (module docs); c0
    /// exactly for a null event (`hit` = 0). `len` = |g|.
    #[inline(always)]
    fn collide(
        &self,
        c0: [f64x2; 3],
        hit: f64x2,
        g: [f64x2; 3],
        len: f64x2,
        w: [f64x2; 3],
    ) -> [f64x2; 3] {
        let jump = f64x2::splat(self.h) * hit;
        std::array::from_fn(|i| c0[i] - jump * (g[i] - len * w[i]))
    }

    /// The velocity at the clock `psi` of the window that starts at `start`, (1 + aψ) c_w, and
    /// its growth λ = 1 + aψ (module docs).
    #[inline(always)]
    fn flown(&self, start: [f64x2; 3], psi: f64x2) -> ([f64x2; 3], f64x2) {
        let growth = f64x2::ONE + f64x2::splat(self.a) * psi;
        (start.map(|c| c * growth), growth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monte_carlo::bath::dot;

    /// Both lanes x.
    fn splat3(v: [f64; 3]) -> [f64x2; 3] {
        v.map(f64x2::splat)
    }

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
            let c = dynamics.collide(
                splat3(c0),
                f64x2::ONE,
                splat3(g),
                f64x2::splat(g2.sqrt()),
                splat3(rng.direction()),
            );
            let c = lane(c, 0);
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
            let (m, nf) = (sum / f64::from(n), f64::from(n));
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
            let majorant = dynamics.majorant(splat3(start));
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
                let mark = Mark {
                    u: f64x2::splat(rng.uniform()),
                    normals: [(); 3].map(|_| f64x2::splat(rng.normal())),
                    e: f64x2::splat(rng.exp1()),
                };
                let verdict = dynamics.trial(&majorant, splat3(c0), f64x2::splat(growth), mark);
                let (hit, g, len) = (
                    verdict.hit.to_array()[0],
                    lane(verdict.g, 0),
                    verdict.len.to_array()[0],
                );
                if hit == 1.0 {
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
