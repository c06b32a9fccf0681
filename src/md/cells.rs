//! Cell lists: the periodic cube cut into M³ cubic cells of side w = L/M, at least the contact
//! distance of the particles the grid holds with the particles that scan it, so that a particle
//! can touch only particles in the 27 cells around its position ([`super::System`] keeps the
//! fluid, and impurities much wider than it, in two such grids).
//! Each cell holds a singly linked list of its particles: the grid holds each cell's first
//! particle, and each particle's record holds its cell and the next particle of its cell
//! ([`Members`]; in [`super::System`] the particle's body, so that walking a list reads the line a
//! neighbour scan reads anyway). Insertion is O(1) and writes nothing of another particle's;
//! removal walks the cell's list to the particle, O(occupancy) — cells hold a fraction of a
//! particle on average ([`super::CELL_OCCUPANCY`]), so the particle is nearly always the first or
//! the second. No allocation after construction. A particle's cell is its state, changed only at
//! its cell-crossing events (the time it reaches the face it moves towards), never recomputed
//! from its position, so round-off in a position cannot lose a particle from the lists.

use super::pages::{Arrays, Heap};

/// The "no particle" link.
pub(crate) const NONE: u32 = u32::MAX;

/// Cells per side at most (a coordinate is kept in 16 bits).
pub(crate) const MOST_PER_SIDE: usize = 1 << 16;

/// Where the particles keep their cell and their link in its list.
pub(crate) trait Members {
    /// Particle `i`'s cell.
    fn cell(&self, i: usize) -> [u32; 3];
    /// The particle after `i` in its cell's list, or [`NONE`].
    fn next(&self, i: usize) -> u32;
    /// Sets particle `i`'s cell and the particle after it.
    fn place(&mut self, i: usize, cell: [u32; 3], next: u32);
    /// Sets the particle after `i`.
    fn set_next(&mut self, i: usize, next: u32);
}

/// The cell grid: its size and the first particle of each cell.
#[derive(Debug, Clone)]
pub(crate) struct Cells<A: Arrays = Heap> {
    /// Cells per side M ≥ 3.
    pub(crate) m: usize,
    /// Cell side w = L/M.
    pub(crate) width: f64,
    head: A::Of<u32>,
}

impl Cells {
    /// Bytes the grid of `m`³ cells holds.
    pub(crate) fn bytes(m: usize) -> f64 {
        (m.pow(3) * size_of::<u32>()) as f64
    }
}

impl<A: Arrays> Cells<A> {
    /// M cells per side of a box of side `side`, all empty.
    ///
    /// # Panics
    /// If M is above [`MOST_PER_SIDE`].
    pub(crate) fn new(m: usize, side: f64) -> Self {
        assert!(m <= MOST_PER_SIDE);
        Self {
            m,
            width: side / m as f64,
            head: A::filled(NONE, m * m * m),
        }
    }

    /// The flat index of cell (x, y, z).
    #[inline(always)]
    pub(crate) fn index(&self, c: [u32; 3]) -> usize {
        (c[0] as usize * self.m + c[1] as usize) * self.m + c[2] as usize
    }

    /// The cell of a position inside [0, L)³.
    pub(crate) fn locate(&self, r: [f64; 3]) -> [u32; 3] {
        r.map(|x| ((x / self.width) as usize).min(self.m - 1) as u32)
    }

    /// Puts particle `i` of `members` into cell `c`.
    #[inline(always)]
    pub(crate) fn insert<M: Members + ?Sized>(&mut self, members: &mut M, i: usize, c: [u32; 3]) {
        let k = self.index(c);
        members.place(i, c, self.head[k]);
        self.head[k] = i as u32;
    }

    /// Takes particle `i` of `members` out of its cell.
    #[inline(always)]
    pub(crate) fn remove<M: Members + ?Sized>(&mut self, members: &mut M, i: usize) {
        let k = self.index(members.cell(i));
        let next = members.next(i);
        let mut j = self.head[k];
        if j == i as u32 {
            self.head[k] = next;
            return;
        }
        loop {
            let after = members.next(j as usize);
            if after == i as u32 {
                members.set_next(j as usize, next);
                return;
            }
            j = after;
        }
    }

    /// The first particle of cell `k` (flat index), or [`NONE`].
    #[inline(always)]
    pub(crate) fn first(&self, k: usize) -> u32 {
        self.head[k]
    }

    #[cfg(test)]
    /// The coordinate c + d on the periodic grid, d ∈ {−1, 0, 1}.
    #[inline(always)]
    pub(crate) fn shift(&self, c: u32, d: i32) -> u32 {
        let m = self.m as i32;
        let x = c as i32 + d;
        (if x < 0 {
            x + m
        } else if x >= m {
            x - m
        } else {
            x
        }) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Members kept apart: each particle's cell and link.
    impl Members for Vec<([u32; 3], u32)> {
        fn cell(&self, i: usize) -> [u32; 3] {
            self[i].0
        }
        fn next(&self, i: usize) -> u32 {
            self[i].1
        }
        fn place(&mut self, i: usize, cell: [u32; 3], next: u32) {
            self[i] = (cell, next);
        }
        fn set_next(&mut self, i: usize, next: u32) {
            self[i].1 = next;
        }
    }

    #[test]
    fn lists_follow_insertions_and_removals() {
        let mut c = Cells::<Heap>::new(3, 3.0);
        let mut members = vec![([0; 3], NONE); 4];
        for i in 0..4 {
            c.insert(&mut members, i, [1, 1, 1]);
        }
        c.remove(&mut members, 2);
        c.remove(&mut members, 3);
        c.insert(&mut members, 3, [0, 2, 1]);
        let list = |k: usize| {
            let mut out = vec![];
            let mut p = c.first(k);
            while p != NONE {
                out.push(p);
                p = members.next(p as usize);
            }
            out
        };
        assert_eq!(list(c.index([1, 1, 1])), vec![1, 0]);
        assert_eq!(list(c.index([0, 2, 1])), vec![3]);
        assert_eq!(members.cell(3), [0, 2, 1]);
        assert_eq!(c.shift(0, -1), 2);
        assert_eq!(c.shift(2, 1), 0);
    }
}
