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
    /// Nodes 1..2·size: the earliest (time, particle) below; leaves at size.. (+∞ for the
    /// padding). Each node carries its winner's time, so that a walk to the root reads one
    /// sibling per level.
    node: Vec<(f64, u32)>,
}

impl Calendar {
    /// A calendar of `n` ≥ 1 particles, all at +∞.
    pub fn new(n: usize) -> Self {
        let size = n.max(2).next_power_of_two();
        let mut node = vec![(f64::INFINITY, 0u32); 2 * size];
        for (i, leaf) in node[size..].iter_mut().enumerate() {
            leaf.1 = i as u32;
        }
        // All times equal: every node's winner is its leftmost leaf.
        for k in (1..size).rev() {
            node[k] = node[2 * k];
        }
        Self { size, node }
    }

    /// Sets particle `i`'s event time to `t` and updates the path to the root.
    #[inline]
    pub fn set(&mut self, i: usize, t: f64) {
        let mut k = i + self.size;
        let mut carried = (t, i as u32);
        self.node[k] = carried;
        while k > 1 {
            let sibling = self.node[k ^ 1];
            // On a tie the left child wins, as the sibling order says.
            if sibling.0 < carried.0 || (sibling.0 == carried.0 && k & 1 == 1) {
                carried = sibling;
            }
            k /= 2;
            // A node whose winner was and stays another particle is unchanged, and so is
            // everything above it.
            let old = self.node[k];
            if old.1 == carried.1 && carried.1 as usize != i {
                break;
            }
            self.node[k] = carried;
        }
    }

    /// The particle with the earliest event, and its time.
    #[inline(always)]
    pub fn next(&self) -> (usize, f64) {
        let (t, i) = self.node[1];
        (i as usize, t)
    }

    /// Particle `i`'s scheduled time.
    pub fn time(&self, i: usize) -> f64 {
        self.node[i + self.size].0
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
