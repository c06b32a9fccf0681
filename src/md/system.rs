//! The state of one simulated box and its event loop.
//!
//! Particles 0..N are the fluid (mass 1, diameter 1), N..N+K the impurities (mass m0/m,
//! diameter σ0/σ); impurities meet only fluid particles. Each particle's state is a few
//! records, each read whole (one cache line or less): its body (position at its own
//! last-update time — positions are advanced lazily, only when a particle takes part in an
//! event —, velocity, collision count), its plan (the collisions it knows of and the times it
//! reaches the next cell face on each axis: its one scheduled event is the earliest of them),
//! and its calendar entry. Body and plan share one 128-byte block, two adjacent lines, which an
//! event on the particle reads both of (and the processor's adjacent-line prefetch fetches as a
//! pair); they hold its place in the cell lists too ([`Members`]).
//!
//! Besides the scheduled event each particle remembers the two earliest collisions its neighbour
//! scans found since its last full prediction (of its 27 cells):
//! - after crossing a face only the 9 newly adjacent cells are scanned: the remembered times
//!   are still lower bounds for the collisions with the old neighbours;
//! - when the earliest comes due and its partner has collided since (a stale event: the partner
//!   has predicted afresh, and holds their pair itself), the second takes its place and no scan
//!   is needed. The pairs beyond the second are then unknown, bounded below by its time; if the
//!   second goes stale too, the particle is predicted afresh.
//!
//! So every pair's next collision is at or after the scheduled time of one of the two: the
//! event loop cannot miss it.
//!
//! Impurities much wider than a fluid particle (cells σ̄ wide at least 1.5 times the fluid's)
//! are kept in a grid of their own, M³ cells of side ≥ σ̄, each cut into k³ of the fluid's cells
//! (side ≥ σ, near [`super::CELL_OCCUPANCY`] particles), so that the fluid's neighbour scans
//! stay as short as without them: a fluid particle scans its 27 fluid cells and the 27
//! impurities' cells around its own, and the 9 of those newly adjacent when it enters another
//! impurities' cell; an impurity scans the fluid's (3k)³ cells of its 27 and, at a crossing, the
//! k·(3k)² of the 9 newly adjacent ([`super::Config::nest`]). With one grid for both, cells
//! σ̄ wide hold (σ̄/σ)³ times as many fluid particles.
//!
//! No allocation happens per event. The start predicts every particle (27 cells each); a
//! rescaling of the velocities keeps every plan ([`System::rebuild`]). Both are O(N).

use super::calendar::Calendar;
use super::cells::{Cells, Members, NONE};
use super::events::{collide, contact_time, dot, sub};
use super::pages::{Arrays, Heap};
use bytemuck::{Pod, Zeroable};

/// A particle's dynamical state: its position `r` at its own time `t`, its velocity, its
/// collision count, and the next particle of its cell's list (64 bytes, one cache line: a
/// neighbour scan reads one line a neighbour).
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
#[repr(C, align(64))]
struct Body {
    r: [f64; 3],
    t: f64,
    v: [f64; 3],
    count: u32,
    /// The next particle in its cell's list, or [`NONE`].
    next: u32,
}

/// A particle's plan: the two earliest collisions its scans found (module docs), the time it
/// reaches the next face of its cell on each axis (+∞ at zero speed) and that cell, in one
/// cache line (62 bytes aligned to 64). Its scheduled event is the earliest of the first
/// collision and the three faces ([`Plan::event`]).
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
#[repr(C, align(64))]
struct Plan {
    memo: [Candidate; 2],
    face: [f64; 3],
    /// Its cell (below [`super::cells::MOST_PER_SIDE`] on each axis).
    cell: [u16; 3],
    /// The rest of the line: padding made explicit, as [`super::pages`] requires.
    pad: u16,
}

/// A particle's body and plan, in two adjacent cache lines of one 128-byte block.
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
#[repr(C, align(128))]
struct Particle {
    body: Body,
    plan: Plan,
}

/// The cell lists' links in the particles' records: the cell in the plan (read at every event
/// of the particle), the link in the body (read with the position when a scan walks a list).
impl Members for [Particle] {
    #[inline(always)]
    fn cell(&self, i: usize) -> [u32; 3] {
        self[i].plan.cell.map(u32::from)
    }

    #[inline(always)]
    fn next(&self, i: usize) -> u32 {
        self[i].body.next
    }

    #[inline(always)]
    fn place(&mut self, i: usize, cell: [u32; 3], next: u32) {
        // Below MOST_PER_SIDE = 2¹⁶ (Cells::new): exact in 16 bits.
        self[i].plan.cell = cell.map(|x| x as u16);
        self[i].body.next = next;
    }

    #[inline(always)]
    fn set_next(&mut self, i: usize, next: u32) {
        self[i].body.next = next;
    }
}

/// What a particle's scheduled event is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    /// This collision, valid while its partner's count is the one remembered.
    Collision(Candidate),
    /// Crossing the cell face on this axis.
    Crossing { axis: usize },
}

impl Plan {
    /// The earliest face crossing: its axis and time.
    #[inline(always)]
    fn crossing(&self) -> (usize, f64) {
        let f = self.face;
        let (a, t) = if f[1] < f[0] { (1, f[1]) } else { (0, f[0]) };
        if f[2] < t { (2, f[2]) } else { (a, t) }
    }

    /// The scheduled event and its time: the first collision if it comes before the crossing.
    #[inline(always)]
    fn event(&self) -> (Event, f64) {
        let (axis, t) = self.crossing();
        let first = self.memo[0];
        if first.time < t {
            (Event::Collision(first), first.time)
        } else {
            (Event::Crossing { axis }, t)
        }
    }
}

/// A collision found by a scan: its time, the partner and the partner's count then. Partner
/// [`NONE`] at a time t means no known collision: none before t, and none at all if t = +∞.
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
#[repr(C)]
struct Candidate {
    time: f64,
    partner: u32,
    count: u32,
}

impl Candidate {
    /// No collision at all.
    const NEVER: Self = Self {
        time: f64::INFINITY,
        partner: NONE,
        count: 0,
    };
}

/// The physical constants of a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Physics {
    /// Fluid particles N.
    pub(crate) fluid: usize,
    /// Impurities K.
    pub(crate) impurities: usize,
    /// Fluid–fluid restitution α.
    pub(crate) alpha: f64,
    /// Impurity–fluid restitution α0.
    pub(crate) alpha0: f64,
    /// Impurity mass m0/m.
    pub(crate) mass0: f64,
    /// Impurity diameter σ0/σ.
    pub(crate) sigma0: f64,
    /// Box side L/σ.
    pub(crate) side: f64,
    /// The fluid's cells per side, kM (L/(kM) ≥ σ).
    pub(crate) cells: usize,
    /// The fluid's cells per side of an impurity's cell, k: at 1 the impurities are in the
    /// fluid's grid (M ≥ 3, L/M ≥ σ̄); at k ≥ 2 in a grid of their own of M³ cells, each k³ of
    /// the fluid's.
    pub(crate) nest: usize,
}

/// Counters of what happened, for the observables (sums since the last [`System::take_counts`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Counts {
    /// Fluid–fluid collisions.
    pub(crate) fluid: u64,
    /// Impurity–fluid collisions.
    pub(crate) impurity: u64,
    /// Σ ΔE/E_f over fluid–fluid collisions (E_f the fluid's kinetic energy just before): the
    /// integral of −d ln T dt from fluid–fluid collisions (≤ 0).
    pub(crate) fluid_loss: f64,
    /// The same for the fluid's energy change in impurity–fluid collisions.
    pub(crate) impurity_exchange: f64,
    /// Cell crossings.
    pub(crate) crossings: u64,
    /// Stale events (a partner had collided since the prediction).
    pub(crate) stale: u64,
    /// ∫ v_rms dt, v_rms = (Σ_fluid v²/N)^½: time in units of σ/v_rms, which does not change
    /// when the velocities are rescaled.
    pub(crate) tau: f64,
}

/// One box of hard spheres.
#[derive(Debug, Clone)]
pub struct System<A: Arrays = Heap> {
    physics: Physics,
    half: f64,
    /// Contact distances squared, by species (fluid 0, impurity 1) of each of the pair: σ²,
    /// σ̄², and −∞ for two impurities, which never meet ([`contact_time`] of −∞ is +∞).
    d2: [[f64; 2]; 2],
    /// Each particle's body and plan.
    part: A::Of<Particle>,
    /// The fluid's cells (and the impurities', at k = 1).
    cells: Cells<A>,
    /// The impurities' own cells at k ≥ 2 (none at k = 1).
    impurity_cells: Cells<A>,
    /// The fluid's grid seen across the box's faces ([`wrap_table`]).
    wrap: [Vec<(usize, f64)>; 3],
    /// The same for the impurities' own cells (empty at k = 1).
    impurity_wrap: [Vec<(usize, f64)>; 3],
    calendar: Calendar<A>,
    now: f64,
    /// Σ_fluid v², kept up to date at every collision.
    fluid_v2: f64,
    v_rms: f64,
    counts: Counts,
}

impl System {
    /// Bytes a box of `n` particles on a fluid grid of `m`³ cells and an impurities' grid of
    /// `m0`³ holds at most: the particles' records, the cell grids, the calendar, and what a
    /// renumbering holds besides (copies of the records, the order, the ranks and the scheduled
    /// times).
    pub(crate) fn bytes(n: usize, m: usize, m0: usize) -> f64 {
        let records = size_of::<Particle>();
        let renumbering = records + size_of::<usize>() + size_of::<u32>() + size_of::<f64>();
        (n * (records + renumbering)) as f64
            + Cells::bytes(m)
            + Cells::bytes(m0)
            + Calendar::bytes(n)
    }
}

impl<A: Arrays> System<A> {
    /// A box with these positions (inside [0, L)³, not overlapping) and velocities.
    ///
    /// # Panics
    /// If the lengths differ from N + K or the cell grid is below 3 per side.
    pub(crate) fn new(physics: Physics, pos: Vec<[f64; 3]>, vel: Vec<[f64; 3]>) -> Self {
        let n = physics.fluid + physics.impurities;
        let m0 = physics.cells / physics.nest;
        assert!(pos.len() == n && vel.len() == n && m0 >= 3 && m0 * physics.nest == physics.cells);
        let cells = Cells::new(physics.cells, physics.side);
        let apart = if physics.nest > 1 { m0 } else { 0 };
        let sigma_bar = 0.5 * (1.0 + physics.sigma0);
        let mut sys = Self {
            physics,
            half: 0.5 * physics.side,
            d2: [
                [1.0, sigma_bar * sigma_bar],
                [sigma_bar * sigma_bar, f64::NEG_INFINITY],
            ],
            part: A::from_fn(n, |i| Particle {
                body: Body {
                    r: pos[i],
                    t: 0.0,
                    v: vel[i],
                    count: 0,
                    next: NONE,
                },
                plan: Plan {
                    memo: [Candidate::NEVER; 2],
                    face: [f64::INFINITY; 3],
                    cell: [0; 3],
                    pad: 0,
                },
            }),
            wrap: wrap_table(physics.cells, physics.side),
            impurity_wrap: wrap_table(apart, physics.side),
            cells,
            impurity_cells: Cells::new(apart, physics.side),
            calendar: Calendar::new(n),
            now: 0.0,
            fluid_v2: 0.0,
            v_rms: 0.0,
            counts: Counts::default(),
        };
        for (i, &r) in pos.iter().enumerate() {
            let c = sys.grid(i).locate(r);
            sys.insert(i, c);
        }
        sys.predict_all();
        sys.rebuild(1.0);
        sys
    }

    /// The constants of the box.
    pub(crate) fn physics(&self) -> &Physics {
        &self.physics
    }

    /// The counters since the last call, reset.
    pub(crate) fn take_counts(&mut self) -> Counts {
        std::mem::take(&mut self.counts)
    }

    /// The counters so far (not reset).
    pub(crate) fn counts(&self) -> &Counts {
        &self.counts
    }

    /// Σ_fluid v² as kept by the collisions (round-off aside, the sum over the velocities).
    pub(crate) fn fluid_v2(&self) -> f64 {
        self.fluid_v2
    }

    /// Particle `i`'s velocity.
    #[inline]
    pub(crate) fn velocity(&self, i: usize) -> [f64; 3] {
        self.part[i].body.v
    }

    /// Particle `i`'s position at the current time (not wrapped into the box: within one cell
    /// side of it).
    #[inline]
    pub(crate) fn position(&self, i: usize) -> [f64; 3] {
        self.position_at(i, self.now)
    }

    #[inline(always)]
    fn position_at(&self, i: usize, t: f64) -> [f64; 3] {
        let b = &self.part[i].body;
        let dt = t - b.t;
        let (r, v) = (b.r, b.v);
        [r[0] + v[0] * dt, r[1] + v[1] * dt, r[2] + v[2] * dt]
    }

    /// Σ m v² over all particles (twice the kinetic energy).
    pub fn energy2(&self) -> f64 {
        self.part
            .iter()
            .enumerate()
            .map(|(i, p)| self.mass(i) * dot(p.body.v, p.body.v))
            .sum()
    }

    /// The total momentum Σ m v.
    pub(crate) fn momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (i, b) in self.part.iter().map(|p| &p.body).enumerate() {
            let (m, v) = (self.mass(i), b.v);
            for a in 0..3 {
                p[a] += m * v[a];
            }
        }
        p
    }

    #[inline(always)]
    fn mass(&self, i: usize) -> f64 {
        if i < self.physics.fluid {
            1.0
        } else {
            self.physics.mass0
        }
    }

    /// The contact distance squared of particle `i`, against a fluid particle and against an
    /// impurity (fluid–fluid σ², impurity–fluid σ̄², two impurities −∞: they never meet).
    #[inline(always)]
    fn contact2(&self, i: usize) -> [f64; 2] {
        self.d2[usize::from(i >= self.physics.fluid)]
    }

    /// Whether particle `i` is an impurity in a grid of its own (k ≥ 2).
    #[inline(always)]
    fn apart(&self, i: usize) -> bool {
        self.physics.nest > 1 && i >= self.physics.fluid
    }

    /// The grid particle `i` is kept in.
    #[inline(always)]
    fn grid(&self, i: usize) -> &Cells<A> {
        if self.apart(i) {
            &self.impurity_cells
        } else {
            &self.cells
        }
    }

    /// Puts particle `i` into cell `c` of its grid.
    #[inline(always)]
    fn insert(&mut self, i: usize, c: [u32; 3]) {
        if self.apart(i) {
            self.impurity_cells.insert(&mut *self.part, i, c);
        } else {
            self.cells.insert(&mut *self.part, i, c);
        }
    }

    /// The minimum-image separation r_i − r_j at the current time.
    #[inline(always)]
    fn separation(&self, i: usize, j: usize) -> [f64; 3] {
        self.wrap(sub(
            self.position_at(i, self.now),
            self.position_at(j, self.now),
        ))
    }

    /// The periodic image of a difference of positions within half a box of 0.
    #[inline(always)]
    fn wrap(&self, mut r: [f64; 3]) -> [f64; 3] {
        for x in &mut r {
            if *x > self.half {
                *x -= self.physics.side;
            } else if *x < -self.half {
                *x += self.physics.side;
            }
        }
        r
    }

    #[cfg(test)]
    /// A pair that will collide, if nothing happens first, before both of its particles' next
    /// scheduled events (by more than 1e-9 (1 + the time), where a time predicted at another
    /// event differs by round-off, ~1e-16): a collision the event loop would miss. O(N²): for
    /// tests.
    pub(crate) fn missed_pair(&self) -> Option<(usize, usize)> {
        let n = self.part.len();
        for i in 0..n {
            for j in i + 1..n {
                let d2 = self.contact2(i)[usize::from(j >= self.physics.fluid)];
                let v = sub(self.part[i].body.v, self.part[j].body.v);
                let t = self.now + contact_time(self.separation(i, j), v, d2);
                let due = self.calendar.time(i).min(self.calendar.time(j));
                if t < due - 1e-9 * (1.0 + due.abs()) {
                    return Some((i, j));
                }
            }
        }
        None
    }

    #[cfg(test)]
    /// The smallest distance between any two particles that may touch, over their contact
    /// distance, minus 1: ≥ 0 when nothing overlaps (−1e-12 is round-off). O(N²): for tests.
    pub(crate) fn worst_overlap(&self) -> f64 {
        let n = self.part.len();
        let mut worst = f64::INFINITY;
        for i in 0..n {
            for j in i + 1..n {
                let d2 = self.contact2(i)[usize::from(j >= self.physics.fluid)];
                if d2 > 0.0 {
                    let r = self.separation(i, j);
                    worst = worst.min((dot(r, r) / d2).sqrt() - 1.0);
                }
            }
        }
        worst
    }

    /// Predicts every particle afresh (27 cells each) and starts the calendar's buckets anew.
    pub(crate) fn predict_all(&mut self) {
        for i in 0..self.part.len() {
            self.predict(i);
        }
        self.calendar.retune(self.now);
    }

    /// Renumbers the fluid particles, and the impurities among themselves, in the order of their
    /// cells, so that particles close in space are close in memory (a neighbour scan then
    /// reads few distinct cache lines; without it the cost per collision grows with N as the
    /// state outgrows the caches). The physics is unchanged: particles of one species are
    /// interchangeable, and every plan and scheduled time is kept (partners renamed), so nothing
    /// is predicted again. O(N log N).
    pub(crate) fn reorder(&mut self) {
        let n = self.physics.fluid;
        let total = self.part.len();
        let mut order: Vec<usize> = (0..total).collect();
        let key = |i: &usize| (*i >= n, self.grid(*i).index(self.part.cell(*i)));
        order.sort_by_key(key);
        let mut rank = vec![NONE; total];
        for (new, &old) in order.iter().enumerate() {
            rank[old] = new as u32;
        }
        self.part = A::from_fn(total, |k| {
            let mut p = self.part[order[k]];
            for c in &mut p.plan.memo {
                if c.partner != NONE {
                    c.partner = rank[c.partner as usize];
                }
            }
            p
        });
        // Each record keeps its cell; the lists are made anew in the new order.
        self.cells = Cells::new(self.physics.cells, self.physics.side);
        self.impurity_cells = Cells::new(self.impurity_cells.m, self.physics.side);
        for i in 0..total {
            let c = self.part.cell(i);
            self.insert(i, c);
        }
        self.calendar.renumber(&order, self.now);
    }

    /// Brings every particle to the current time, resets the clock to 0 and multiplies every
    /// velocity by λ = `scale` after removing the centre-of-mass velocity V. Every plan is kept:
    /// a pair's relative motion r_ij + v_ij t is unchanged by V and run λ times faster, so each
    /// remembered collision (and each lower bound) t comes at (t − now)/λ on the new clock; the
    /// face times, which depend on V, are computed afresh.
    pub(crate) fn rebuild(&mut self, scale: f64) {
        let n = self.part.len();
        let now = self.now;
        for i in 0..n {
            self.part[i].body.r = self.position_at(i, now);
            self.part[i].body.t = 0.0;
        }
        self.now = 0.0;
        let total: f64 = (0..n).map(|i| self.mass(i)).sum();
        let p = self.momentum();
        for b in self.part.iter_mut().map(|p| &mut p.body) {
            let v = &mut b.v;
            for a in 0..3 {
                v[a] = (v[a] - p[a] / total) * scale;
            }
        }
        self.fluid_v2 = self.part[..self.physics.fluid]
            .iter()
            .map(|p| dot(p.body.v, p.body.v))
            .sum();
        self.v_rms = (self.fluid_v2 / self.physics.fluid as f64).sqrt();
        for i in 0..n {
            for c in &mut self.part[i].plan.memo {
                c.time = (c.time - now) / scale;
            }
            self.faces(i);
        }
        let times: Vec<f64> = self.part.iter().map(|p| p.plan.event().1).collect();
        self.calendar.reset(&times, 0.0);
    }

    /// The time of the next event.
    #[inline(always)]
    pub(crate) fn next_time(&self) -> f64 {
        self.calendar.next().1
    }

    /// The current time (since the last [`Self::rebuild`]).
    pub(crate) fn now(&self) -> f64 {
        self.now
    }

    /// The fluid's v_rms = (Σ_fluid v²/N)^½.
    pub(crate) fn v_rms(&self) -> f64 {
        self.v_rms
    }

    /// Moves the clock to `t` (no later than the next event), with no event.
    pub(crate) fn advance_to(&mut self, t: f64) {
        self.counts.tau += self.v_rms * (t - self.now);
        self.now = t;
    }

    /// Processes the next event; true if it was a collision.
    #[inline]
    pub fn step(&mut self) -> bool {
        let (i, t) = self.calendar.next();
        self.advance_to(t);
        match self.part[i].plan.event().0 {
            Event::Crossing { axis } => {
                self.counts.crossings += 1;
                self.cross(i, axis);
                false
            }
            Event::Collision(first) => {
                let j = first.partner as usize;
                if self.part[j].body.count == first.count {
                    self.collide(i, j);
                    true
                } else {
                    self.counts.stale += 1;
                    self.sync(i);
                    let [_, second] = self.part[i].plan.memo;
                    let known = second.partner != NONE
                        && self.part[second.partner as usize].body.count == second.count;
                    if known || second == Candidate::NEVER {
                        // The second is the earliest left; beyond it nothing is known.
                        let unknown = Candidate {
                            partner: NONE,
                            ..second
                        };
                        self.part[i].plan.memo = [second, unknown];
                        self.schedule(i);
                    } else {
                        self.predict(i);
                    }
                    false
                }
            }
        }
    }

    /// Brings particle `i`'s stored position to the current time.
    #[inline(always)]
    fn sync(&mut self, i: usize) {
        self.part[i].body.r = self.position_at(i, self.now);
        self.part[i].body.t = self.now;
    }

    // Out of line, as `cross`: inlined into `step` they take more instructions a collision
    // (docs/performance/md.md).
    #[inline(never)]
    fn collide(&mut self, i: usize, j: usize) {
        self.sync(i);
        self.sync(j);
        let n = self.physics.fluid;
        let r = self.separation(i, j);
        let v = sub(self.part[i].body.v, self.part[j].body.v);
        let (alpha, mi, mj) = match (i < n, j < n) {
            (true, true) => (self.physics.alpha, 1.0, 1.0),
            (true, false) => (self.physics.alpha0, 1.0, self.physics.mass0),
            _ => (self.physics.alpha0, self.physics.mass0, 1.0),
        };
        let (di, dj, de) = collide(r, v, alpha, mi, mj);
        let energy = 0.5 * self.fluid_v2;
        let before = self.fluid_part(i) + self.fluid_part(j);
        for a in 0..3 {
            self.part[i].body.v[a] += di[a];
            self.part[j].body.v[a] += dj[a];
        }
        let after = self.fluid_part(i) + self.fluid_part(j);
        self.fluid_v2 += after - before;
        self.v_rms = (self.fluid_v2 / n as f64).sqrt();
        if i < n && j < n {
            self.counts.fluid += 1;
            self.counts.fluid_loss += de / energy;
        } else {
            self.counts.impurity += 1;
            self.counts.impurity_exchange += 0.5 * (after - before) / energy;
        }
        self.part[i].body.count = self.part[i].body.count.wrapping_add(1);
        self.part[j].body.count = self.part[j].body.count.wrapping_add(1);
        self.predict(i);
        self.predict(j);
    }

    /// v² of particle `i` if it is a fluid particle, else 0.
    #[inline(always)]
    fn fluid_part(&self, i: usize) -> f64 {
        if i < self.physics.fluid {
            dot(self.part[i].body.v, self.part[i].body.v)
        } else {
            0.0
        }
    }

    /// Particle `i` crosses the face of its cell on `axis` (in the direction of its velocity):
    /// it moves to the next cell (its stored position shifted by L at the box's faces), scans
    /// the 9 cells that became adjacent, and its next face on that axis is one cell side on. A
    /// fluid particle that enters another impurities' cell (k ≥ 2) scans the 9 impurities'
    /// cells that became adjacent too.
    #[inline(never)]
    fn cross(&mut self, i: usize, axis: usize) {
        if self.apart(i) {
            return self.cross_apart(i, axis);
        }
        let up = self.part[i].body.v[axis] > 0.0;
        let c = self.move_on(i, axis, up);
        self.part[i].plan.face[axis] += self.cells.width / self.part[i].body.v[axis].abs();
        self.part[i].plan.memo = self.found_beyond(i, &self.cells, &self.wrap, c, axis, up);
        let k = self.physics.nest as u32;
        if k > 1 && c[axis] % k == if up { 0 } else { k - 1 } {
            let (grid, wrap, c) = (&self.impurity_cells, &self.impurity_wrap, c.map(|x| x / k));
            self.part[i].plan.memo = self.found_beyond(i, grid, wrap, c, axis, up);
        }
        self.schedule(i);
    }

    /// An impurity in its own grid crosses the face of its cell on `axis`: as [`Self::cross`],
    /// the cells that became adjacent being the fluid's k × 3k × 3k of the impurities' 9.
    #[inline(never)]
    fn cross_apart(&mut self, i: usize, axis: usize) {
        let up = self.part[i].body.v[axis] > 0.0;
        let c = self.move_on(i, axis, up);
        self.part[i].plan.face[axis] += self.impurity_cells.width / self.part[i].body.v[axis].abs();
        let k = self.physics.nest as i64;
        let mut from = c.map(|x| (i64::from(x) - 1) * k);
        let mut len = [3 * k as usize; 3];
        from[axis] = (i64::from(c[axis]) + if up { 1 } else { -1 }) * k;
        len[axis] = k as usize;
        self.part[i].plan.memo = self.found_in_block(i, from, len);
        self.schedule(i);
    }

    /// Moves particle `i` to the next cell of its grid on `axis`, up or down (its stored
    /// position shifted by L at the box's faces); returns the new cell.
    #[inline(always)]
    fn move_on(&mut self, i: usize, axis: usize, up: bool) -> [u32; 3] {
        let apart = self.apart(i);
        let grid = if apart {
            &mut self.impurity_cells
        } else {
            &mut self.cells
        };
        let m = grid.m as u32;
        let mut c = self.part.cell(i);
        grid.remove(&mut *self.part, i);
        if up {
            c[axis] += 1;
            if c[axis] == m {
                c[axis] = 0;
                self.part[i].body.r[axis] -= self.physics.side;
            }
        } else if c[axis] == 0 {
            c[axis] = m - 1;
            self.part[i].body.r[axis] += self.physics.side;
        } else {
            c[axis] -= 1;
        }
        grid.insert(&mut *self.part, i, c);
        c
    }

    /// Predicts particle `i`'s events from scratch: all 27 cells around it (for a fluid particle
    /// at k ≥ 2 also the 27 impurities' cells around it; for an impurity in its own grid the
    /// fluid's (3k)³ cells of its 27) and its next faces.
    fn predict(&mut self, i: usize) {
        self.part[i].plan.memo = [Candidate::NEVER; 2];
        self.faces(i);
        let c = self.part.cell(i);
        let k = self.physics.nest as u32;
        if self.apart(i) {
            let k = i64::from(k);
            let from = c.map(|x| (i64::from(x) - 1) * k);
            self.part[i].plan.memo = self.found_in_block(i, from, [3 * k as usize; 3]);
        } else {
            let w = &self.wrap;
            let (x, y, z) = (row(w, 0, c[0]), row(w, 1, c[1]), row(w, 2, c[2]));
            self.part[i].plan.memo = self.found(i, &self.cells, x, y, z);
            if k > 1 {
                let (w, c) = (&self.impurity_wrap, c.map(|x| x / k));
                let (x, y, z) = (row(w, 0, c[0]), row(w, 1, c[1]), row(w, 2, c[2]));
                self.part[i].plan.memo = self.found(i, &self.impurity_cells, x, y, z);
            }
        }
        self.schedule(i);
    }

    /// Computes the times particle `i` reaches the next face of its cell on each axis.
    #[inline(always)]
    fn faces(&mut self, i: usize) {
        let c = self.part.cell(i);
        let w = self.grid(i).width;
        let (r, v) = (self.position_at(i, self.now), self.part[i].body.v);
        for a in 0..3 {
            // The face ahead; at zero speed none (the division's ±∞ or NaN are not used).
            let face = f64::from(c[a] + u32::from(v[a] > 0.0)) * w;
            self.part[i].plan.face[a] = if v[a] == 0.0 {
                f64::INFINITY
            } else {
                self.now + ((face - r[a]) / v[a]).max(0.0)
            };
        }
    }

    /// [`Self::found`] for the 9 cells of `grid` (with its `wrap` table) that became adjacent
    /// when particle `i` entered cell `c` on `axis`, going up or down: the layer beyond `c`.
    #[inline(always)]
    fn found_beyond(
        &self,
        i: usize,
        grid: &Cells<A>,
        wrap: &[Vec<(usize, f64)>; 3],
        c: [u32; 3],
        axis: usize,
        up: bool,
    ) -> [Candidate; 2] {
        let layer = [row(wrap, axis, c[axis])[if up { 2 } else { 0 }]];
        match axis {
            0 => self.found(i, grid, layer, row(wrap, 1, c[1]), row(wrap, 2, c[2])),
            1 => self.found(i, grid, row(wrap, 0, c[0]), layer, row(wrap, 2, c[2])),
            _ => self.found(i, grid, row(wrap, 0, c[0]), row(wrap, 1, c[1]), layer),
        }
    }

    /// Particle `i`'s two remembered collisions lowered to the two earliest of them and those
    /// with the particles of the cells of `grid` given per axis by [`row`] entries (the block
    /// of cells they span). The counts are constants (3 or 1), so the loops unroll.
    /// Particle `i` itself needs no test: its separation from itself is exactly 0, and
    /// [`contact_time`] of a pair with r·v = 0 is +∞.
    #[inline(always)]
    fn found<const X: usize, const Y: usize, const Z: usize>(
        &self,
        i: usize,
        grid: &Cells<A>,
        ax: [(usize, f64); X],
        ay: [(usize, f64); Y],
        az: [(usize, f64); Z],
    ) -> [Candidate; 2] {
        let ri = self.position_at(i, self.now);
        let mut best = self.part[i].plan.memo;
        for &(cx, sx) in &ax {
            for &(cy, sy) in &ay {
                for &(cz, sz) in &az {
                    let j = grid.first(cx + cy + cz);
                    if j != NONE {
                        self.lower(i, j, [ri[0] + sx, ri[1] + sy, ri[2] + sz], &mut best);
                    }
                }
            }
        }
        best
    }

    /// [`Self::found`] for the fluid's cells `from + 0..len` on each axis (coordinates within one
    /// grid of 0..kM, seen across the box's faces beyond it): the block an impurity in its own
    /// grid scans.
    fn found_in_block(&self, i: usize, from: [i64; 3], len: [usize; 3]) -> [Candidate; 2] {
        let (m, side) = (self.physics.cells as i64, self.physics.side);
        let wrap = |x| periodic(x, m, side);
        let ri = self.position_at(i, self.now);
        let mut best = self.part[i].plan.memo;
        for x in from[0]..from[0] + len[0] as i64 {
            let (x, sx) = wrap(x);
            for y in from[1]..from[1] + len[1] as i64 {
                let (y, sy) = wrap(y);
                for z in from[2]..from[2] + len[2] as i64 {
                    let (z, sz) = wrap(z);
                    let j = self.cells.first(((x * m + y) * m + z) as usize);
                    if j != NONE {
                        self.lower(i, j, [ri[0] + sx, ri[1] + sy, ri[2] + sz], &mut best);
                    }
                }
            }
        }
        best
    }

    /// Lowers `best`, particle `i`'s two earliest collisions, by those with the particles of
    /// the cell list from `j` on, seen from `i` at `r0` (its position shifted by the cell's
    /// image).
    #[inline(always)]
    fn lower(&self, i: usize, mut j: u32, r0: [f64; 3], best: &mut [Candidate; 2]) {
        let n = self.physics.fluid;
        let d2 = self.contact2(i);
        let vi = self.part[i].body.v;
        let [mut first, mut second] = *best;
        while j != NONE {
            let ju = j as usize;
            let b = &self.part[ju].body;
            let dt = self.now - b.t;
            let r = [
                r0[0] - (b.r[0] + b.v[0] * dt),
                r0[1] - (b.r[1] + b.v[1] * dt),
                r0[2] - (b.r[2] + b.v[2] * dt),
            ];
            let t = self.now + contact_time(r, sub(vi, b.v), d2[usize::from(ju >= n)]);
            if t < second.time {
                let found = Candidate {
                    time: t,
                    partner: j,
                    count: b.count,
                };
                if t < first.time {
                    (first, second) = (found, first);
                } else {
                    second = found;
                }
            }
            j = b.next;
        }
        *best = [first, second];
    }

    /// Schedules particle `i`'s event ([`Plan::event`]).
    #[inline(always)]
    fn schedule(&mut self, i: usize) {
        let t = self.part[i].plan.event().1;
        self.calendar.set(i, t);
    }
}

/// The cells at offsets −1, 0 and 1 from coordinate `x` on `axis`, from their grid's
/// [`wrap_table`]: their parts of the flat cell index and the shifts of a position seen from
/// them.
#[inline(always)]
fn row(wrap: &[Vec<(usize, f64)>; 3], axis: usize, x: u32) -> [(usize, f64); 3] {
    let x = x as usize;
    let w = &wrap[axis][x..x + 3];
    [w[0], w[1], w[2]]
}

/// Per axis of a grid of `m` cells a side (strides m², m, 1 in the flat index), for a
/// coordinate x + d (x ∈ 0..m, d ∈ −1..=1) at index x + d + 1: the coordinate on the periodic
/// grid times the stride, and the shift of a position seen across the box's face (±L or 0).
/// Empty at m = 0 (no grid).
fn wrap_table(m: usize, side: f64) -> [Vec<(usize, f64)>; 3] {
    if m == 0 {
        return Default::default();
    }
    [m * m, m, 1].map(|stride| {
        let m = m as i64;
        (-1..=m)
            .map(|x| {
                let (x, shift) = periodic(x, m, side);
                (x as usize * stride, shift)
            })
            .collect()
    })
}

/// Cell coordinate `x` ∈ −m..2m on the periodic grid of `m` cells a side, and the shift of a
/// position seen across the box's face from there (+L below 0, −L at m and above, else 0).
#[inline(always)]
fn periodic(x: i64, m: i64, side: f64) -> (i64, f64) {
    if x < 0 {
        (x + m, side)
    } else if x >= m {
        (x - m, -side)
    } else {
        (x, 0.0)
    }
}
