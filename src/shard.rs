//! Shards: independent parts of one run (blocks of a Monte Carlo, replicas of a molecular
//! dynamics), run anywhere and merged exactly, and why a merge can fail.
//!
//! Shard i/n runs the units b ≡ i (mod n) of a run's units 0..count.

use std::fmt;
use std::str::FromStr;

use hcs_model::params::ParamError;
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
    /// Part `part` comes from a different run than part 0: `differences` says where their
    /// configs differ and how ("seed 7 against 8"; by their settings, or by the fields that
    /// follow from them where the settings agree).
    Mismatch {
        part: usize,
        differences: Vec<String>,
    },
    /// The unit of sharding `unit` ("block 4", "replica 1": [`Blocks::unit_name`]) appears in
    /// parts `parts.0` and `parts.1`.
    Duplicate { unit: String, parts: (usize, usize) },
    /// Part `part`'s blocks do not fit its run: `why` ([`Tally::check`]).
    Malformed { part: usize, why: String },
}

impl MergeError {
    /// The message, with each part named by `name(part)` (a file name, say).
    pub(crate) fn describe(&self, name: impl Fn(usize) -> String) -> String {
        match self {
            Self::Empty => "nothing to merge".into(),
            Self::Mismatch { part, differences } => format!(
                "{} and {} come from different runs: {}",
                name(0),
                name(*part),
                if differences.is_empty() {
                    "their configs differ".to_owned()
                } else {
                    differences.join(", ")
                }
            ),
            Self::Duplicate { unit, parts } => format!(
                "{unit} appears in both {} and {}",
                name(parts.0),
                name(parts.1)
            ),
            Self::Malformed { part, why } => format!("{}: {why}", name(*part)),
        }
    }
}

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(|i| format!("part {i}")))
    }
}

impl std::error::Error for MergeError {}

/// A run's configuration as its shards see it: how many blocks the whole run has, how they
/// group into the units a shard runs, and which blocks could come from it.
pub trait Blocks: PartialEq + Serialize {
    /// The sums of one block.
    type Block;
    /// The unit of sharding in the user's words ("block", "replica"): shard i/n runs the units
    /// u ≡ i (mod n), each unit the [`Blocks::total`]/[`Blocks::units`] consecutive blocks
    /// from u·(total/units).
    const UNIT: &'static str;
    /// The number of blocks of the whole run.
    fn total(&self) -> usize;
    /// The number of units of the whole run, a divisor of [`Blocks::total`].
    fn units(&self) -> usize;
    /// A block's index in 0..[`Blocks::total`].
    fn index(block: &Self::Block) -> usize;
    /// The config that validating this one's settings gives: itself for a config a run wrote.
    ///
    /// # Errors
    /// The settings' [`ParamError`].
    fn validated(&self) -> Result<Self, ParamError>
    where
        Self: Sized;
    /// The run's settings as a JSON object, each named as the user set it; two configs differ
    /// exactly where their settings do.
    fn settings(&self) -> serde_json::Value;
    /// What is wrong with `block`, whose index is in range, for this config (an array's
    /// length, a count that its other counts contradict, a negative sum of squares), as a
    /// sentence that names it ([`Blocks::block_name`]); `None` when it fits.
    fn misfit(&self, block: &Self::Block) -> Option<String>;

    /// The blocks in one unit.
    fn per_unit(&self) -> usize {
        self.total() / self.units().max(1)
    }

    /// How a message names block `index`: "block 5", with its unit when a unit holds several
    /// blocks ("block 9 (replica 2)").
    fn block_name(&self, index: usize) -> String {
        match self.per_unit() {
            1 => format!("block {index}"),
            per => format!("block {index} ({} {})", Self::UNIT, index / per),
        }
    }

    /// How a message names the unit that holds block `index`: "block 5", "replica 2".
    fn unit_name(&self, index: usize) -> String {
        format!("{} {}", Self::UNIT, index / self.per_unit().max(1))
    }
}

/// Where the configs `a` and `b` differ, as [`differences`] gives it: in their settings, or,
/// where those agree, in the configs' own fields (those that follow from the settings).
pub(crate) fn config_differences<C: Blocks>(a: &C, b: &C) -> Vec<String> {
    let settings = differences(&a.settings(), &b.settings());
    if !settings.is_empty() {
        return settings;
    }
    let json = |c: &C| serde_json::to_value(c).unwrap_or_default();
    differences(&json(a), &json(b))
}

/// Where the settings `a` and `b` ([`Blocks::settings`]) differ: "name a against b" for each
/// field that differs, by name ("none" for a field one of them lacks); empty when they are
/// equal.
pub(crate) fn differences(a: &serde_json::Value, b: &serde_json::Value) -> Vec<String> {
    use serde_json::Value;
    let (Value::Object(a), Value::Object(b)) = (a, b) else {
        return if a == b {
            Vec::new()
        } else {
            vec![format!("{a} against {b}")]
        };
    };
    let show = |v: Option<&Value>| v.map_or_else(|| "none".to_owned(), Value::to_string);
    let only_b = b.keys().filter(|k| !a.contains_key(*k));
    a.keys()
        .chain(only_b)
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| format!("{k} {} against {}", show(a.get(k)), show(b.get(k))))
        .collect()
}

/// The relative slack of the consistency checks of a block's sums ([`Blocks::misfit`]): sums
/// that agree in exact arithmetic differ by their rounding, many orders of magnitude below it.
pub(crate) const SLACK: f64 = 1e-9;

/// The range that a histogram puts on the sum of the values it counts: `hist[i]` values in
/// \[i w, (i+1) w) and `overflow` beyond the last bin, at w = `width`, sum to at least
/// Σ i w `hist[i]` + overflow · bins · w and, with no overflow, less than Σ (i+1) w `hist[i]`
/// (+∞ with some); widened by [`SLACK`].
pub(crate) fn hist_sum_range(hist: &[u64], overflow: u64, width: f64) -> [f64; 2] {
    let lower: f64 = hist
        .iter()
        .enumerate()
        .map(|(i, &n)| i as f64 * width * n as f64)
        .sum::<f64>()
        + overflow as f64 * hist.len() as f64 * width;
    let upper = if overflow > 0 {
        f64::INFINITY
    } else {
        hist.iter()
            .enumerate()
            .map(|(i, &n)| (i + 1) as f64 * width * n as f64)
            .sum()
    };
    [lower * (1.0 - SLACK), upper * (1.0 + SLACK)]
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

    /// Checks that the blocks are ones a run of this config writes, as a shard `shard` (its
    /// `"shard"` as written; `None` for a partial merge): each index in range and larger than
    /// the one before, each block fitting the config ([`Blocks::misfit`]), every unit present
    /// whole, and with a shard exactly the units that shard runs. A tally that passes has
    /// every array of the length the estimates index, so that neither [`Self::merge`] nor the
    /// estimates fail on it.
    ///
    /// # Errors
    /// One sentence saying what is wrong, naming the block or unit.
    pub fn check(&self, shard: Option<&str>) -> Result<(), String> {
        let (total, per) = (self.config.total(), self.config.per_unit());
        let mut last: Option<usize> = None;
        for b in &self.blocks {
            let i = C::index(b);
            if i >= total {
                return Err(format!(
                    "block {i} is beyond its run's {total} blocks (0 to {})",
                    total - 1
                ));
            }
            match last {
                Some(j) if j == i => {
                    return Err(format!("{} appears twice", self.config.block_name(i)));
                }
                Some(j) if j > i => {
                    return Err(format!("its blocks are not in index order ({i} after {j})"));
                }
                _ => {}
            }
            if let Some(why) = self.config.misfit(b) {
                return Err(why);
            }
            last = Some(i);
        }
        if let Some(unit) = self
            .blocks
            .chunk_by(|a, b| C::index(a) / per == C::index(b) / per)
            .find(|unit| unit.len() != per)
        {
            return Err(format!(
                "it holds {} of the {per} blocks of {}: a part holds whole {}s",
                unit.len(),
                self.config.unit_name(C::index(&unit[0])),
                C::UNIT
            ));
        }
        let Some(text) = shard else { return Ok(()) };
        let shard: Shard = text.parse().map_err(|_| {
            format!(
                "its shard {} is not i/n with 0 <= i < n",
                crate::term::quote(text)
            )
        })?;
        let n = self.config.units();
        if shard.count() > n {
            return Err(format!(
                "its shard {shard} cuts its run's {n} {}s into more shards than there are",
                C::UNIT
            ));
        }
        let runs: Vec<usize> = shard.blocks(n).collect();
        let units = self.units_held();
        if units != runs {
            let list = |u: &[usize]| {
                let shown: Vec<String> = u.iter().map(usize::to_string).collect();
                if shown.is_empty() {
                    "none".to_owned()
                } else {
                    crate::merge::listed(&shown)
                }
            };
            return Err(format!(
                "it says shard {shard}, which runs {}s {}, but it holds {}",
                C::UNIT,
                list(&runs),
                list(&units)
            ));
        }
        Ok(())
    }

    /// The units that some block belongs to, in increasing order (the blocks are in index
    /// order).
    fn units_held(&self) -> Vec<usize> {
        let per = self.config.per_unit();
        let mut units: Vec<usize> = self.blocks.iter().map(|b| C::index(b) / per).collect();
        units.dedup();
        units
    }

    /// Combines parts of one run exactly: the union of their blocks in index order. With every
    /// block present the result equals the unsharded run bit for bit. Every part must have part
    /// 0's config and pass [`Self::check`], and no index may repeat.
    ///
    /// # Errors
    /// [`MergeError`], naming the parts by position.
    pub fn merge(parts: Vec<Self>) -> Result<Self, MergeError> {
        if parts.is_empty() {
            return Err(MergeError::Empty);
        }
        if let Some(part) = parts.iter().position(|p| p.config != parts[0].config) {
            return Err(MergeError::Mismatch {
                part,
                differences: config_differences(&parts[0].config, &parts[part].config),
            });
        }
        for (part, p) in parts.iter().enumerate() {
            p.check(None)
                .map_err(|why| MergeError::Malformed { part, why })?;
        }
        let mut config = None;
        let mut blocks: Vec<(usize, C::Block)> = Vec::new();
        for (i, p) in parts.into_iter().enumerate() {
            config.get_or_insert(p.config);
            blocks.extend(p.blocks.into_iter().map(|b| (i, b)));
        }
        blocks.sort_by_key(|(_, b)| C::index(b));
        let config = config.expect("at least one part");
        for pair in blocks.windows(2) {
            if C::index(&pair[0].1) == C::index(&pair[1].1) {
                return Err(MergeError::Duplicate {
                    unit: config.unit_name(C::index(&pair[0].1)),
                    parts: (pair[0].0, pair[1].0),
                });
            }
        }
        Ok(Self::new(
            config,
            blocks.into_iter().map(|(_, b)| b).collect(),
        ))
    }
}
