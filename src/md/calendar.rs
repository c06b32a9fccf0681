//! The event calendar: each particle's next event time in a complete binary tournament tree.
//!
//! Every particle holds exactly one scheduled event (its earliest predicted one), so the
//! calendar is a tree over particle indices: leaves hold the times, each inner node the index
//! of the earlier of its two children, the root the next event. Rescheduling a particle is one
//! walk from its leaf to the root (⌈log₂ N⌉ comparisons, no allocation); the tree lives in two
//! flat arrays. This is the complete binary tree of DynamO's and Smallenburg's EDMD single-event
//! variant (Eur. Phys. J. E 45, 22 (2022)); invalidation is lazy: an event whose partner has
//! collided since it was predicted is recognised when it reaches the root (the partner's
//! collision count differs) and the particle is then predicted afresh ([`super::System`]).

/// A tournament tree over `n` particles' event times.
#[derive(Debug, Clone)]
pub struct Calendar {
    /// Leaf count, a power of two ≥ n.
    size: usize,
    /// Event times of the leaves (+∞ for the padding).
    time: Vec<f64>,
    /// Inner nodes 1..size: the winning leaf below (node 0 unused).
    winner: Vec<u32>,
}

impl Calendar {
    /// A calendar of `n` ≥ 1 particles, all at +∞.
    pub fn new(n: usize) -> Self {
        let size = n.max(2).next_power_of_two();
        // All times equal: every node's winner is its leftmost leaf.
        let mut winner = vec![0u32; size];
        for node in (1..size).rev() {
            let left = 2 * node;
            winner[node] = if left >= size {
                (left - size) as u32
            } else {
                winner[left]
            };
        }
        Self {
            size,
            time: vec![f64::INFINITY; size],
            winner,
        }
    }

    /// The leaf winning at child `c` of an inner node (a leaf itself below the last level).
    #[inline(always)]
    fn at(&self, c: usize) -> u32 {
        if c >= self.size {
            (c - self.size) as u32
        } else {
            self.winner[c]
        }
    }

    /// Sets particle `i`'s event time to `t` and updates the path to the root.
    #[inline]
    pub fn set(&mut self, i: usize, t: f64) {
        self.time[i] = t;
        let mut node = (i + self.size) / 2;
        while node >= 1 {
            let a = self.at(2 * node);
            let b = self.at(2 * node + 1);
            self.winner[node] = if self.time[b as usize] < self.time[a as usize] {
                b
            } else {
                a
            };
            node /= 2;
        }
    }

    /// The particle with the earliest event, and its time.
    #[inline(always)]
    pub fn next(&self) -> (usize, f64) {
        let i = self.winner[1] as usize;
        (i, self.time[i])
    }

    /// Particle `i`'s scheduled time.
    pub fn time(&self, i: usize) -> f64 {
        self.time[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_is_always_the_earliest() {
        let mut c = Calendar::new(13);
        let mut times = [f64::INFINITY; 13];
        let mut x = 0.123_f64;
        for step in 0..500 {
            x = (x * 997.0 + 0.31).fract();
            let i = step * 7 % 13;
            c.set(i, x);
            times[i] = x;
            let (j, t) = c.next();
            let min = times.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(t, min);
            assert_eq!(times[j], min);
        }
    }
}
