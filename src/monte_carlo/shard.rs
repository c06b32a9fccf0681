//! Shards: independent parts of one run, and their exact merge.
//!
//! A run of N particles is cut into `blocks` fixed blocks (block b holds the particles
//! ⌊bN/n_b⌋ .. ⌊(b+1)N/n_b⌋ − 1); shard i/n runs the blocks b ≡ i (mod n). Each particle's
//! stream depends only on (seed, particle index) and each block's sums only on its particles,
//! so the union of the shards' blocks is bit-for-bit the unsharded run's, and
//! [`Tally::merge`] of all n shards reproduces its output exactly.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::Tally;

/// Shard `index` of `count` (written "i/n", 0 ≤ i < n).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// The whole run, "0/1".
    pub const ALL: Self = Self { index: 0, count: 1 };

    /// Shard i of n, when 0 ≤ i < n.
    pub fn new(index: usize, count: usize) -> Option<Self> {
        (index < count).then_some(Self { index, count })
    }

    /// The shard's index i.
    pub fn index(self) -> usize {
        self.index
    }

    /// The number of shards n.
    pub fn count(self) -> usize {
        self.count
    }

    /// The blocks this shard runs, in increasing order.
    pub fn blocks(self, blocks: usize) -> impl Iterator<Item = usize> {
        (self.index..blocks).step_by(self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// Parses "i/n" with 0 ≤ i < n.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "shard must be i/n with 0 <= i < n, got {}",
                crate::term::quote(s)
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Self::new(i, n).ok_or_else(bad)
    }
}

/// Why tallies cannot be merged. Parts are named by their position in the list given to
/// [`Tally::merge`] (from 0), so a caller can name their files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MergeError {
    /// Nothing to merge.
    Empty,
    /// Part `part` comes from a different run than part 0 (parameters, sizes or seed differ).
    Mismatch { part: usize },
    /// Block `block` appears in parts `parts.0` and `parts.1`.
    Duplicate { block: usize, parts: (usize, usize) },
    /// Block `block` of part `part` does not fit its run (index, particle count or lengths).
    Malformed { part: usize, block: usize },
}

impl MergeError {
    /// The message, with each part named by `name(part)` (a file name, say).
    pub fn describe(&self, name: impl Fn(usize) -> String) -> String {
        match *self {
            Self::Empty => "nothing to merge".into(),
            Self::Mismatch { part } => format!(
                "{} and {} come from different runs (config differs)",
                name(0),
                name(part)
            ),
            Self::Duplicate { block, parts } => format!(
                "block {block} appears in both {} and {}",
                name(parts.0),
                name(parts.1)
            ),
            Self::Malformed { part, block } => {
                format!(
                    "{}: block {block} does not match its run's config",
                    name(part)
                )
            }
        }
    }
}

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(|i| format!("part {i}")))
    }
}

impl std::error::Error for MergeError {}

impl Tally {
    /// Combines parts of one run (same config) exactly: the union of their blocks in block
    /// order. With every block present the result equals the unsharded run bit for bit.
    ///
    /// # Errors
    /// [`MergeError`] when there is nothing to merge, the configs differ, a block repeats, or a
    /// block does not fit the config, naming the parts by position.
    pub fn merge(parts: Vec<Tally>) -> Result<Tally, MergeError> {
        let config = parts.first().ok_or(MergeError::Empty)?.config;
        if let Some(part) = parts.iter().position(|p| p.config != config) {
            return Err(MergeError::Mismatch { part });
        }
        for (part, p) in parts.iter().enumerate() {
            p.check()
                .map_err(|block| MergeError::Malformed { part, block })?;
        }
        let mut blocks: Vec<(usize, _)> = parts
            .into_iter()
            .enumerate()
            .flat_map(|(i, p)| p.blocks.into_iter().map(move |b| (i, b)))
            .collect();
        blocks.sort_by_key(|(_, b)| b.index);
        for pair in blocks.windows(2) {
            if pair[0].1.index == pair[1].1.index {
                return Err(MergeError::Duplicate {
                    block: pair[0].1.index,
                    parts: (pair[0].0, pair[1].0),
                });
            }
        }
        Ok(Tally {
            config,
            blocks: blocks.into_iter().map(|(_, b)| b).collect(),
        })
    }

    /// Checks that every block fits the config (after reading a part from a file).
    ///
    /// # Errors
    /// The index of the first block that does not.
    pub fn check(&self) -> Result<(), usize> {
        let c = &self.config;
        for b in &self.blocks {
            let ok = b.index < c.blocks()
                && b.particles == c.block_particles(b.index).count() as u64
                && b.has_shape(&c.layout(), c.hist_bins());
            if !ok {
                return Err(b.index);
            }
        }
        Ok(())
    }
}
