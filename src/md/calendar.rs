//! The event calendar: each particle's next event time, in a bucketed calendar queue.
//!
//! Every particle holds exactly one scheduled event (its earliest predicted one). Time is cut
//! into buckets of width Δ, a ring of B of them from the current one on, and an overflow list for
//! the events beyond; each bucket is a doubly linked list of particles (flat arrays, no
//! allocation). Rescheduling a particle is O(1) whatever N: unlink it, compute its bucket
//! ⌊(t − t₀)/Δ⌋, link it in. Δ is set so that a bucket holds about [`EVENTS_PER_BUCKET`] events,
//! and the front, the earliest event of the current bucket, is found by scanning that short
//! list; when the current bucket runs dry the next is taken, and at each turn of the ring the
//! overflow list is filed afresh. This is the calendar queue (Brown, Commun. ACM 31, 1220
//! (1988)) as event-driven MD uses it: Paul's (J. Comput. Phys. 221, 615 (2007)), DynamO's
//! bounded priority queue, the event lists of Smallenburg's EDMD (Eur. Phys. J. E 45, 22
//! (2022)). The bucket number is monotone in t under rounding, so every event of the current
//! bucket is earlier than every event of the later ones: the front is the earliest event.
//!
//! Invalidation is lazy: a collision whose partner has collided since it was predicted is
//! recognised when it reaches the front (the partner's collision count differs) and the
//! particle is then predicted afresh ([`super::System`]).

use super::cells::NONE;
use super::pages::{Arrays, Heap};
use bytemuck::{Pod, Zeroable};

/// The events a bucket holds on average, which sets Δ at each [`Calendar::retune`] (chosen by
/// instruction counts: docs/performance/md.md).
pub(crate) const EVENTS_PER_BUCKET: f64 = 2.0;

/// The ring spans this many times the median time to the next event.
pub(crate) const HORIZON: f64 = 8.0;

/// A particle's scheduled time (+∞: none), its bucket's slot (`ring` for the overflow list,
/// [`NONE`] for none) and its neighbours in the slot's list, in one place (24 bytes).
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
#[repr(C)]
struct Entry {
    time: f64,
    slot: u32,
    next: u32,
    prev: u32,
    /// The rest of the 24 bytes: padding made explicit, as [`super::pages`] requires.
    pad: u32,
}

/// A bucketed calendar over `n` particles' event times.
#[derive(Debug, Clone)]
pub(crate) struct Calendar<A: Arrays = Heap> {
    /// Each particle's entry.
    entry: A::Of<Entry>,
    /// The first particle of each slot of the ring, and of the overflow list (the last one).
    head: A::Of<u32>,
    /// Ring slots B, a power of two.
    ring: u64,
    /// Particles with a finite scheduled time.
    live: usize,
    /// Bucket 0 starts at `origin`; each is 1/`rate` long.
    origin: f64,
    rate: f64,
    /// The current bucket's number (counted from `origin`).
    current: u64,
    /// The earliest event (particle, time), kept up to date by every change.
    front: (u32, f64),
}

impl Calendar {
    /// Bytes the calendar of `n` particles holds at most: the entries, and the heads of a ring
    /// of at most 4N slots ([`Self::retune`]'s ring spans 2N buckets, rounded up to a power of
    /// two).
    pub(crate) fn bytes(n: usize) -> f64 {
        (n * (size_of::<Entry>() + 4 * size_of::<u32>())) as f64
    }
}

impl<A: Arrays> Calendar<A> {
    /// A calendar of `n` ≥ 1 particles, none scheduled.
    pub(crate) fn new(n: usize) -> Self {
        let ring = 64;
        Self {
            entry: A::filled(
                Entry {
                    time: f64::INFINITY,
                    slot: NONE,
                    next: NONE,
                    prev: NONE,
                    pad: 0,
                },
                n,
            ),
            head: A::filled(NONE, ring as usize + 1),
            ring,
            live: 0,
            origin: 0.0,
            rate: 1.0,
            current: 0,
            front: (0, f64::INFINITY),
        }
    }

    /// Sets particle `i`'s event time to `t` (+∞: no event).
    #[inline]
    pub fn set(&mut self, i: usize, t: f64) {
        let old = self.entry[i].time;
        if old == f64::INFINITY || t == f64::INFINITY {
            self.live =
                self.live + usize::from(t < f64::INFINITY) - usize::from(old < f64::INFINITY);
        }
        self.unlink(i);
        self.entry[i].time = t;
        let s = self.file(i);
        let was_front = self.front.0 as usize == i || self.front.1 == f64::INFINITY;
        if s == (self.current & (self.ring - 1)) as u32 && t < self.front.1 {
            self.front = (i as u32, t);
        } else if was_front {
            self.find_front();
        }
    }

    /// The particle with the earliest event, and its time (+∞ when none is scheduled).
    #[inline(always)]
    pub(crate) fn next(&self) -> (usize, f64) {
        (self.front.0 as usize, self.front.1)
    }

    #[cfg(test)]
    /// Particle `i`'s scheduled time.
    pub(crate) fn time(&self, i: usize) -> f64 {
        self.entry[i].time
    }

    /// Starts the buckets afresh at time `now`, with Δ from the scheduled times: the density of
    /// event times just after `now` is about N/(2·median), so Δ = [`EVENTS_PER_BUCKET`] · 2 ·
    /// median / N, and the ring spans [`HORIZON`] medians. O(N + B).
    pub(crate) fn retune(&mut self, now: f64) {
        let mut ahead: Vec<f64> = self
            .entry
            .iter()
            .filter(|e| e.time.is_finite())
            .map(|e| (e.time - now).max(0.0))
            .collect();
        let n = self.entry.len() as f64;
        if !ahead.is_empty() {
            let mid = ahead.len() / 2;
            let median = *ahead.select_nth_unstable_by(mid, f64::total_cmp).1;
            if median > 0.0 {
                let width = EVENTS_PER_BUCKET * 2.0 * median / n;
                self.rate = width.recip();
                self.ring = ((HORIZON * median * self.rate).ceil() as u64)
                    .clamp(64, 1 << 24)
                    .next_power_of_two();
            }
        }
        if self.head.len() == self.ring as usize + 1 {
            self.head.fill(NONE);
        } else {
            self.head = A::filled(NONE, self.ring as usize + 1);
        }
        for e in self.entry.iter_mut() {
            e.slot = NONE;
        }
        self.origin = now;
        self.current = 0;
        for i in 0..self.entry.len() {
            self.file(i);
        }
        self.find_front();
    }

    /// Renumbers the particles: particle `order[k]` becomes particle k, with its time; then
    /// [`Self::retune`] at `now`. O(N + B).
    pub(crate) fn renumber(&mut self, order: &[usize], now: f64) {
        let times: Vec<f64> = order.iter().map(|&i| self.entry[i].time).collect();
        self.reset(&times, now);
    }

    /// Sets every particle's time, particle k's to `times[k]`; then [`Self::retune`] at `now`.
    /// O(N + B).
    pub(crate) fn reset(&mut self, times: &[f64], now: f64) {
        for (e, &t) in self.entry.iter_mut().zip(times) {
            e.time = t;
        }
        self.live = times.iter().filter(|t| t.is_finite()).count();
        self.retune(now);
    }

    /// Takes particle `i` out of its list.
    #[inline(always)]
    fn unlink(&mut self, i: usize) {
        let Entry {
            slot, next, prev, ..
        } = self.entry[i];
        if slot == NONE {
            return;
        }
        if prev == NONE {
            self.head[slot as usize] = next;
        } else {
            self.entry[prev as usize].next = next;
        }
        if next != NONE {
            self.entry[next as usize].prev = prev;
        }
        self.entry[i].slot = NONE;
    }

    /// Links particle `i` into the list of its time's bucket; returns the slot.
    #[inline(always)]
    fn file(&mut self, i: usize) -> u32 {
        let t = self.entry[i].time;
        if t == f64::INFINITY {
            return NONE;
        }
        // Truncation towards 0 saturates (at i64::MAX above): monotone, and every time before
        // the next bucket lands in the current one. (The conversion to i64 is one instruction
        // and a fix-up; to u64 it is several.)
        let ahead = ((t - self.origin) * self.rate) as i64 - self.current as i64;
        let s = if ahead <= 0 {
            self.current & (self.ring - 1)
        } else if (ahead as u64) < self.ring {
            (self.current + ahead as u64) & (self.ring - 1)
        } else {
            self.ring
        } as u32;
        let h = self.head[s as usize];
        self.entry[i] = Entry {
            time: t,
            slot: s,
            next: h,
            prev: NONE,
            pad: 0,
        };
        if h != NONE {
            self.entry[h as usize].prev = i as u32;
        }
        self.head[s as usize] = i as u32;
        s
    }

    /// The earliest event of the current bucket, moving on to the next buckets while it is
    /// empty (at each turn of the ring the overflow list is filed afresh first).
    fn find_front(&mut self) {
        self.front = (0, f64::INFINITY);
        if self.live == 0 {
            return;
        }
        loop {
            let mut j = self.head[(self.current & (self.ring - 1)) as usize];
            if j != NONE {
                let e = self.entry[j as usize];
                self.front = (j, e.time);
                j = e.next;
                while j != NONE {
                    let e = self.entry[j as usize];
                    if e.time < self.front.1 {
                        self.front = (j, e.time);
                    }
                    j = e.next;
                }
                return;
            }
            self.current += 1;
            if self.current & (self.ring - 1) == 0 {
                let mut j = std::mem::replace(&mut self.head[self.ring as usize], NONE);
                while j != NONE {
                    let after = self.entry[j as usize].next;
                    self.file(j as usize);
                    j = after;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_is_always_the_earliest() {
        let n = 13;
        let mut c = Calendar::<Heap>::new(n);
        let mut times = vec![f64::INFINITY; n];
        let mut x = 0.123_f64;
        let mut now = 0.0;
        for step in 0..20_000 {
            x = (x * 997.0 + 0.31).fract();
            // Mostly near-future times, some far beyond the ring, some never.
            let i = step * 7 % n;
            let t = match step % 11 {
                0 => f64::INFINITY,
                1 => now + 1e3 * x,
                _ => now + x,
            };
            c.set(i, t);
            times[i] = t;
            if step % 500 == 250 {
                c.retune(now);
            }
            let (j, t) = c.next();
            let min = times.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(t, min, "step {step}");
            if min.is_finite() {
                assert_eq!(times[j], min);
                assert_eq!(c.time(j), min);
                // Time moves on to the front event, as in the event loop.
                now = min;
            }
        }
    }
}
