//! The start lattice: the sites of an fcc lattice of M³ cubic cells (4 sites each) filling the
//! periodic cube, on which each replica starts before it melts in the warm-up.
//!
//! The fluid's spheres must start at least σ apart and every impurity at least σ̄ = (σ + σ0)/2
//! from every fluid sphere; impurities pass through each other, so they may sit at any sites.
//! With nearest neighbours a/√2 ≥ σ̄ any choice of sites will do. A larger impurity instead
//! clears the sites within σ̄ of its own, b of them ([`Lattice::cleared`]), and the lattice has
//! to leave N sites clear of K impurities wherever they sit: 4M³ ≥ N + K(1 + b). The lattice is
//! a coarse one that does ([`Lattice::fitting`]); a random choice of sites is then repaired by
//! moving each fluid sphere within σ̄ of an impurity to a random clear site ([`Lattice::place`]).
//! When no site is cleared this is the plain random choice.

use crate::monte_carlo::bath::Stream;

/// Offsets of the 4 sites of an fcc cell, in units of the cell side a.
const BASIS: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.5, 0.0, 0.5],
    [0.0, 0.5, 0.5],
];

/// Relative margin on every distance: sites must be this much farther apart than contact, so
/// that round-off in the positions cannot make them overlap.
const MARGIN: f64 = 1e-9;

/// An fcc lattice of `m`³ cells filling the periodic cube of side `side`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Lattice {
    m: usize,
    side: f64,
}

impl Lattice {
    /// A lattice of at least N + K sites (fluid `fluid`, impurities `impurities`) whose nearest
    /// neighbours are at least σ = 1 apart and which leaves `fluid` sites clear of `impurities`
    /// sites at any places (4M³ ≥ N + K(1 + b), b = [`Self::cleared`]), for impurities at
    /// contact distance `reach` = σ̄ from the fluid; `None` when none is found with sites σ
    /// apart. It is the coarsest when no site is cleared. Otherwise the search moves on from a
    /// lattice that is too coarse to the one at which the fraction f = Kb/4M³ of the sites that
    /// the impurities may clear would leave room, 4M³(1 − f) = N + K (to twice as many cells per
    /// side while f ≥ 1): a few steps, each O(R²) for a reach of R half cells.
    pub(crate) fn fitting(fluid: usize, impurities: usize, side: f64, reach: f64) -> Option<Self> {
        let total = fluid + impurities;
        let mut m = ((total as f64 / 4.0).cbrt().floor() as usize).max(1);
        while 4 * m * m * m < total {
            m += 1;
        }
        loop {
            let lattice = Self { m, side };
            if lattice.spacing() < 1.0 + MARGIN {
                return None;
            }
            let cleared = impurities as f64 * lattice.cleared(reach) as f64;
            let sites = lattice.sites() as f64;
            if sites >= total as f64 + cleared {
                return Some(lattice);
            }
            let f = cleared / sites;
            let next = if f < 1.0 {
                (total as f64 / (4.0 * (1.0 - f))).cbrt().ceil()
            } else {
                2.0 * m as f64
            };
            m = (next.min(1e7) as usize).max(m + 1);
        }
    }

    /// Sites 4M³.
    fn sites(&self) -> usize {
        4 * self.m * self.m * self.m
    }

    /// The nearest-neighbour distance a/√2.
    fn spacing(&self) -> f64 {
        self.side / self.m as f64 / std::f64::consts::SQRT_2
    }

    /// The squared reach in units of (a/2)², with the margin: a site at offset h (in half cells)
    /// from an impurity's is cleared when |h|² is below it.
    fn reach2(&self, reach: f64) -> f64 {
        let half = self.side / self.m as f64 / 2.0;
        (reach * (1.0 + MARGIN) / half).powi(2)
    }

    /// b: the sites other than its own within `reach` of a site (fcc offsets h in half cells,
    /// h_x + h_y + h_z even, with |h|² below [`Self::reach2`]). O(R²) for a reach of R half cells.
    fn cleared(&self, reach: f64) -> u64 {
        let r2 = self.reach2(reach);
        let r = r2.sqrt().ceil() as i64;
        let mut count = 0;
        for i in -r..=r {
            for j in -r..=r {
                let rest = r2 - (i * i + j * j) as f64;
                if rest <= 0.0 {
                    continue;
                }
                // The largest k ≥ 0 with k² < rest.
                let mut k = rest.sqrt().floor() as i64;
                while k > 0 && (k * k) as f64 >= rest {
                    k -= 1;
                }
                while (((k + 1) * (k + 1)) as f64) < rest {
                    k += 1;
                }
                // Of −k..=k, those with the parity that makes i + j + k even.
                count += if (i + j).rem_euclid(2) == 0 {
                    2 * (k / 2) + 1
                } else {
                    2 * ((k + 1) / 2)
                } as u64;
            }
        }
        count - 1
    }

    /// The offsets (in half cells) of the sites [`Self::cleared`] counts.
    fn cleared_offsets(&self, reach: f64) -> Vec<[i64; 3]> {
        let r2 = self.reach2(reach);
        let r = r2.sqrt().ceil() as i64;
        let mut out = vec![];
        for i in -r..=r {
            for j in -r..=r {
                for k in -r..=r {
                    let h2 = (i * i + j * j + k * k) as f64;
                    if (i + j + k).rem_euclid(2) == 0 && h2 < r2 && h2 > 0.0 {
                        out.push([i, j, k]);
                    }
                }
            }
        }
        out
    }

    /// Site `s`'s position in [0, L)³: cell s/4 (x-major), basis site s mod 4, all shifted by a/4
    /// off the cube's faces.
    fn position(&self, s: usize) -> [f64; 3] {
        let (m, a) = (self.m, self.side / self.m as f64);
        let (cell, b) = (s / 4, s % 4);
        let c = [cell / (m * m), cell / m % m, cell % m];
        [0, 1, 2].map(|d| ((c[d] as f64 + 0.25 + BASIS[b][d]) * a) % self.side)
    }

    /// The site at offset `h` (half cells) from site `s`, on the periodic lattice.
    fn neighbour(&self, s: usize, h: [i64; 3]) -> usize {
        let m = self.m as i64;
        let (cell, b) = (s / 4, s % 4);
        let c = [cell as i64 / (m * m), cell as i64 / m % m, cell as i64 % m];
        // Half-cell coordinates of the site, moved by h on the periodic lattice of 2M.
        let x = [0, 1, 2].map(|d| (2 * c[d] + (2.0 * BASIS[b][d]) as i64 + h[d]).rem_euclid(2 * m));
        let cell = ((x[0] / 2) * m + x[1] / 2) * m + x[2] / 2;
        let basis = match (x[0] % 2, x[1] % 2) {
            (0, 0) => 0,
            (1, 1) => 1,
            (1, 0) => 2,
            _ => 3,
        };
        cell as usize * 4 + basis
    }

    /// Positions of `fluid` fluid spheres then `impurities` impurities at random sites: a
    /// partial Fisher–Yates shuffle picks N + K distinct sites (the fluid's first), then each
    /// fluid sphere within `reach` of an impurity takes a random clear site of those not picked
    /// (the shuffle continued). The lattice must be [`Self::fitting`] for these counts.
    pub(crate) fn place(
        &self,
        fluid: usize,
        impurities: usize,
        reach: f64,
        rng: &mut Stream,
    ) -> Vec<[f64; 3]> {
        let total = fluid + impurities;
        let len = self.sites();
        let mut pick: Vec<usize> = (0..len).collect();
        let draw = |pick: &mut Vec<usize>, i: usize, rng: &mut Stream| {
            let j = i + (rng.uniform() * (len - i) as f64) as usize;
            pick.swap(i, j.min(len - 1));
        };
        for i in 0..total {
            draw(&mut pick, i, rng);
        }
        let offsets = self.cleared_offsets(reach);
        if !offsets.is_empty() {
            let mut cleared = vec![false; len];
            for &s in &pick[fluid..total] {
                for &h in &offsets {
                    cleared[self.neighbour(s, h)] = true;
                }
            }
            let mut next = total;
            for i in 0..fluid {
                while cleared[pick[i]] {
                    assert!(
                        next < len,
                        "the lattice fits these counts (Lattice::fitting)"
                    );
                    draw(&mut pick, next, rng);
                    pick.swap(i, next);
                    next += 1;
                }
            }
        }
        pick[..total].iter().map(|&s| self.position(s)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cleared_count_is_the_sites_within_reach() {
        // Spacing 1 (a = √2): the fcc shells at √1, √2, √3, √4, √5 of 12, 6, 24, 12, 24 sites.
        let lattice = Lattice {
            m: 10,
            side: 10.0 * std::f64::consts::SQRT_2,
        };
        for (reach, shells) in [
            (0.999, 0),
            (1.0, 12),
            (1.5, 18),
            (1.8, 42),
            (2.0, 54),
            (2.01, 54),
            (2.3, 54 + 24),
        ] {
            assert_eq!(lattice.cleared(reach), shells, "reach {reach}");
            assert_eq!(
                lattice.cleared_offsets(reach).len() as u64,
                shells,
                "reach {reach}"
            );
        }
    }

    #[test]
    fn neighbours_are_at_their_offsets() {
        let lattice = Lattice { m: 5, side: 7.0 };
        let half = 7.0 / 5.0 / 2.0;
        for s in [0, 1, 2, 3, 77, 499] {
            for h in lattice.cleared_offsets(2.5) {
                let (p, q) = (
                    lattice.position(s),
                    lattice.position(lattice.neighbour(s, h)),
                );
                for d in 0..3 {
                    let mut x = q[d] - p[d] - h[d] as f64 * half;
                    x -= (x / 7.0).round() * 7.0;
                    assert!(x.abs() < 1e-12, "site {s} offset {h:?}");
                }
            }
        }
    }
}
