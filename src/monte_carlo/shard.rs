//! Shards: independent parts of one run, and their exact merge.
//!
//! A run of N particles is cut into `blocks` fixed blocks (block b holds the particles
//! ⌊bN/n_b⌋ .. ⌊(b+1)N/n_b⌋ − 1); shard i/n runs the blocks b ≡ i (mod n). Each particle's
//! stream depends only on (seed, particle index) and each block's sums only on its particles,
//! so the union of the shards' blocks is bit-for-bit the unsharded run's, and
//! [`crate::shard::Tally::merge`] of all n shards reproduces its output exactly.

use super::{BlockTally, Config};
use crate::shard::Blocks;
pub use crate::shard::{MergeError, Shard};
use hcs_model::params::ParamError;

impl Blocks for Config {
    type Block = BlockTally;
    const UNIT: &'static str = "block";

    fn total(&self) -> usize {
        self.blocks()
    }

    fn units(&self) -> usize {
        self.blocks()
    }

    fn index(block: &BlockTally) -> usize {
        block.index
    }

    fn validated(&self) -> Result<Self, ParamError> {
        self.spec().validate()
    }

    /// The settings as the flags name them ([`Config::spec`]: s_relax, not the grid index).
    fn settings(&self) -> serde_json::Value {
        serde_json::to_value(self.spec()).unwrap_or_default()
    }

    /// Its lengths, its particle count and the counts and sums that follow from it
    /// ([`BlockTally::misfit`]).
    fn misfit(&self, b: &BlockTally) -> Option<String> {
        b.misfit(
            &self.block_name(b.index),
            &self.layout(),
            self.hist_bins(),
            self.block_particles(b.index).count() as u64,
        )
    }
}
