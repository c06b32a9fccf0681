//! Shards: independent parts of one run (blocks of a Monte Carlo, replicas of a molecular
//! dynamics), run anywhere and merged exactly, and why a merge can fail.
//!
//! Shard i/n runs the units b ≡ i (mod n) of a run's units 0..count.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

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
    pub(crate) fn index(self) -> usize {
        self.index
    }

    /// The number of shards n.
    pub(crate) fn count(self) -> usize {
        self.count
    }

    /// The blocks this shard runs, in increasing order.
    pub(crate) fn blocks(self, blocks: usize) -> impl Iterator<Item = usize> {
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

    /// Parses "i/n" with 0 ≤ i < n, each a count ([`crate::args::count`]).
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "shard must be i/n with 0 <= i < n, got {}",
                crate::term::quote(s)
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = crate::args::count(i).map_err(|_| bad())?;
        let n = crate::args::count(n).map_err(|_| bad())?;
        Self::new(i, n).ok_or_else(bad)
    }
}

/// Why tallies cannot be merged. Parts are named by their position in the list given to
/// the merge (from 0), so a caller can name their files.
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
    pub(crate) fn describe(&self, name: impl Fn(usize) -> String) -> String {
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

/// A run's configuration as its shards see it: how many blocks the whole run has, and which
/// blocks could come from it.
pub trait Blocks: PartialEq {
    /// The sums of one block.
    type Block;
    /// The number of blocks of the whole run.
    fn total(&self) -> usize;
    /// A block's index in 0..[`Blocks::total`].
    fn index(block: &Self::Block) -> usize;
    /// Whether `block` fits this config (its index in range, its shape that of the config).
    fn fits(&self, block: &Self::Block) -> bool;
}

/// The sums of some blocks of one run, in index order: what a shard writes and a merge
/// combines. The JSON is `{"config": …, "blocks": […]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(
    serialize = "C: Serialize, C::Block: Serialize",
    deserialize = "C: Deserialize<'de>, C::Block: Deserialize<'de>"
))]
pub struct Tally<C: Blocks> {
    config: C,
    blocks: Vec<C::Block>,
}

impl<C: Blocks> Tally<C> {
    /// The blocks of `config` that a run produced, in index order.
    pub(crate) fn new(config: C, blocks: Vec<C::Block>) -> Self {
        debug_assert!(blocks.windows(2).all(|w| C::index(&w[0]) < C::index(&w[1])));
        Self { config, blocks }
    }

    /// The run's config.
    pub fn config(&self) -> &C {
        &self.config
    }

    /// The blocks present, in increasing index.
    pub fn blocks(&self) -> &[C::Block] {
        &self.blocks
    }

    /// True when every block of the run is present.
    pub fn is_complete(&self) -> bool {
        self.blocks.len() == self.config.total()
    }

    /// Combines parts of one run exactly: the union of their blocks in index order. With every
    /// block present the result equals the unsharded run bit for bit. Every part must have part
    /// 0's config, every block must fit it, and no index may repeat.
    ///
    /// # Errors
    /// [`MergeError`], naming the parts by position.
    pub fn merge(parts: Vec<Self>) -> Result<Self, MergeError> {
        if parts.is_empty() {
            return Err(MergeError::Empty);
        }
        if let Some(part) = parts.iter().position(|p| p.config != parts[0].config) {
            return Err(MergeError::Mismatch { part });
        }
        for (part, p) in parts.iter().enumerate() {
            if let Some(b) = p.blocks.iter().find(|b| !p.config.fits(b)) {
                return Err(MergeError::Malformed {
                    part,
                    block: C::index(b),
                });
            }
        }
        let mut config = None;
        let mut blocks: Vec<(usize, C::Block)> = Vec::new();
        for (i, p) in parts.into_iter().enumerate() {
            config.get_or_insert(p.config);
            blocks.extend(p.blocks.into_iter().map(|b| (i, b)));
        }
        blocks.sort_by_key(|(_, b)| C::index(b));
        for pair in blocks.windows(2) {
            if C::index(&pair[0].1) == C::index(&pair[1].1) {
                return Err(MergeError::Duplicate {
                    block: C::index(&pair[0].1),
                    parts: (pair[0].0, pair[1].0),
                });
            }
        }
        let config = config.expect("at least one part");
        Ok(Self::new(
            config,
            blocks.into_iter().map(|(_, b)| b).collect(),
        ))
    }
}
