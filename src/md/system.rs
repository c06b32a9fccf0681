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
    /// Cells per side (≥ 3, with L/M ≥ the largest contact distance).
    pub(crate) cells: usize,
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
    cells: Cells<A>,
    /// Per axis, for a cell coordinate x + d (x ∈ 0..M, d ∈ −1..=1) at index x + d + 1: the
    /// coordinate on the periodic grid times the axis's stride in the flat cell index, and the
    /// shift of a position seen across the box's face (±L or 0).
    wrap: [Vec<(usize, f64)>; 3],
    calendar: Calendar<A>,
    now: f64,
    /// Σ_fluid v², kept up to date at every collision.
    fluid_v2: f64,
    v_rms: f64,
    counts: Counts,
}

impl System {
    /// Bytes a box of `n` particles on an `m`³ grid holds at most: the particles' records, the
    /// cell grid, the calendar, and what a renumbering holds besides (copies of the records,
    /// the order, the ranks and the scheduled times).
    pub(crate) fn bytes(n: usize, m: usize) -> f64 {
        let records = size_of::<Particle>();
        let renumbering = records + size_of::<usize>() + size_of::<u32>() + size_of::<f64>();
        (n * (records + renumbering)) as f64 + Cells::bytes(m) + Calendar::bytes(n)
    }
}

impl<A: Arrays> System<A> {
    /// A box with these positions (inside [0, L)³, not overlapping) and velocities.
    ///
    /// # Panics
    /// If the lengths differ from N + K or the cell grid is below 3 per side.
    pub(crate) fn new(physics: Physics, pos: Vec<[f64; 3]>, vel: Vec<[f64; 3]>) -> Self {
        let n = physics.fluid + physics.impurities;
        assert!(pos.len() == n && vel.len() == n && physics.cells >= 3);
        let cells = Cells::new(physics.cells, physics.side);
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
            wrap: [physics.cells * physics.cells, physics.cells, 1].map(|stride| {
                let m = physics.cells as i64;
                (-1..=m)
                    .map(|x| {
                        let (x, shift) = if x < 0 {
                            (x + m, physics.side)
                        } else if x >= m {
                            (x - m, -physics.side)
                        } else {
                            (x, 0.0)
                        };
                        (x as usize * stride, shift)
                    })
                    .collect()
            }),
            cells,
            calendar: Calendar::new(n),
            now: 0.0,
            fluid_v2: 0.0,
            v_rms: 0.0,
            counts: Counts::default(),
        };
        for (i, &r) in pos.iter().enumerate() {
            sys.cells.insert(&mut *sys.part, i, sys.cells.locate(r));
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
        let key = |i: &usize| (*i >= n, self.cells.index(self.part.cell(*i)));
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
        for i in 0..total {
            let c = self.part.cell(i);
            self.cells.insert(&mut *self.part, i, c);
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
    /// the 9 cells that became adjacent, and its next face on that axis is one cell side on.
    #[inline(never)]
    fn cross(&mut self, i: usize, axis: usize) {
        let m = self.cells.m as u32;
        let up = self.part[i].body.v[axis] > 0.0;
        let mut c = self.part.cell(i);
        self.cells.remove(&mut *self.part, i);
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
        self.cells.insert(&mut *self.part, i, c);
        self.part[i].plan.face[axis] += self.cells.width / self.part[i].body.v[axis].abs();
        let layer = [self.row(axis, c[axis])[if up { 2 } else { 0 }]];
        match axis {
            0 => self.scan(i, layer, self.row(1, c[1]), self.row(2, c[2])),
            1 => self.scan(i, self.row(0, c[0]), layer, self.row(2, c[2])),
            _ => self.scan(i, self.row(0, c[0]), self.row(1, c[1]), layer),
        }
        self.schedule(i);
    }

    /// Predicts particle `i`'s events from scratch: all 27 cells around it and its next faces.
    fn predict(&mut self, i: usize) {
        self.part[i].plan.memo = [Candidate::NEVER; 2];
        self.faces(i);
        let c = self.part.cell(i);
        self.scan(i, self.row(0, c[0]), self.row(1, c[1]), self.row(2, c[2]));
        self.schedule(i);
    }

    /// Computes the times particle `i` reaches the next face of its cell on each axis.
    #[inline(always)]
    fn faces(&mut self, i: usize) {
        let c = self.part.cell(i);
        let w = self.cells.width;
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

    /// The cells at offsets −1, 0 and 1 from coordinate `x` on `axis`: their part of the flat
    /// cell index and the shift of a position seen from them (see `wrap`).
    #[inline(always)]
    fn row(&self, axis: usize, x: u32) -> [(usize, f64); 3] {
        let x = x as usize;
        let w = &self.wrap[axis][x..x + 3];
        [w[0], w[1], w[2]]
    }

    /// Lowers particle `i`'s two remembered collisions to the two earliest of them and those with
    /// the particles of the cells given per axis by [`Self::row`] entries (the block of cells they span). The counts
    /// are constants (3 or 1), so the loops unroll. Particle `i` itself needs no test: its
    /// separation from itself is exactly 0, and [`contact_time`] of a pair with r·v = 0 is +∞.
    #[inline(always)]
    fn scan<const X: usize, const Y: usize, const Z: usize>(
        &mut self,
        i: usize,
        ax: [(usize, f64); X],
        ay: [(usize, f64); Y],
        az: [(usize, f64); Z],
    ) {
        let n = self.physics.fluid;
        let d2 = self.contact2(i);
        let ri = self.position_at(i, self.now);
        let vi = self.part[i].body.v;
        let [mut first, mut second] = self.part[i].plan.memo;
        for &(cx, sx) in &ax {
            for &(cy, sy) in &ay {
                for &(cz, sz) in &az {
                    let mut j = self.cells.first(cx + cy + cz);
                    if j == NONE {
                        continue;
                    }
                    let r0 = [ri[0] + sx, ri[1] + sy, ri[2] + sz];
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
                }
            }
        }
        self.part[i].plan.memo = [first, second];
    }

    /// Schedules particle `i`'s event ([`Plan::event`]).
    #[inline(always)]
    fn schedule(&mut self, i: usize) {
        let t = self.part[i].plan.event().1;
        self.calendar.set(i, t);
    }
}
