//! Merging the JSON parts of a sharded run (`hcs mc merge`, `hcs md merge`): reading the files
//! within the memory budget, checking that each is what a run writes and that they come from
//! one build, naming the build of the result, and the warning for a partial merge.

use std::path::PathBuf;

use serde::Deserialize;
use serde::de::DeserializeOwned;

use crate::budget::Budget;
use crate::files::{ReadError, read_regular};
use crate::provenance::Provenance;
use crate::shard::{Blocks, Shard, Tally};

/// The arguments of `merge FILES…`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// The shards' JSON files.
    #[arg(required = true)]
    pub(crate) files: Vec<PathBuf>,
    /// Merge parts made by different builds of hcs (their "hcs" objects differ): the output
    /// then lists the builds under "mixed_builds".
    #[arg(long)]
    pub(crate) allow_mixed_builds: bool,
    #[command(flatten)]
    pub(crate) budget: Budget,
}

/// The JSON output of a shard (of a run with config `C` and estimates `S`), as a merge reads
/// it back.
#[derive(Deserialize)]
#[serde(bound(
    deserialize = "S: Deserialize<'de>, C: Deserialize<'de>, C::Block: Deserialize<'de>"
))]
pub(crate) struct Part<S, C: Blocks> {
    /// The estimates it printed: read so that a part lacking them is refused, never used (a
    /// merge computes its own from the blocks).
    #[serde(flatten)]
    _estimates: S,
    config: C,
    shard: Option<String>,
    complete: bool,
    tally: Tally<C>,
    /// The build that made it; `None` when the file has no `"hcs"` object.
    #[serde(default)]
    hcs: Option<Provenance>,
}

impl<S, C: Blocks> Part<S, C> {
    /// The build that made it (its `"hcs"` object), if it has one.
    pub(crate) fn build(&self) -> Option<&Provenance> {
        self.hcs.as_ref()
    }

    /// Its `"shard"`, if it is one.
    pub(crate) fn shard(&self) -> Option<Shard> {
        self.shard.as_deref().and_then(|s| s.parse().ok())
    }

    /// Its sums.
    pub(crate) fn tally(&self) -> &Tally<C> {
        &self.tally
    }

    /// Its sums, taken out.
    pub(crate) fn into_tally(self) -> Tally<C> {
        self.tally
    }

    /// Checks that it is what a run writes: a valid config ([`Blocks::validated`] gives it
    /// back), the same as its tally's, its tally passing [`Tally::check`] as its shard, and
    /// `"complete"` saying whether it holds every block.
    fn check(&self) -> Result<(), String> {
        let config = self.tally.config();
        match config.validated() {
            Err(e) => return Err(format!("invalid config: {e}")),
            Ok(v) if v != *config => {
                return Err(format!(
                    "invalid config: {}, where its settings give the second",
                    crate::shard::config_differences(config, &v).join(", ")
                ));
            }
            Ok(_) => {}
        }
        if self.config != *config {
            return Err(format!(
                "its config and its tally's differ: {}",
                crate::shard::config_differences(&self.config, config).join(", ")
            ));
        }
        self.tally.check(self.shard.as_deref())?;
        if self.complete != self.tally.is_complete() {
            return Err(format!(
                "it says \"complete\": {}, but it holds {} of its run's {} blocks",
                self.complete,
                self.tally.blocks().len(),
                config.total()
            ));
        }
        Ok(())
    }
}

/// Any hcs shard: an object with a tally and a build, read without holding either.
#[derive(Deserialize)]
struct AnyShard {
    #[serde(rename = "tally")]
    _tally: serde::de::IgnoredAny,
    #[serde(rename = "hcs")]
    _hcs: serde::de::IgnoredAny,
}

/// A shard's config alone (the rest skipped): a part whose config is not a `C` is another
/// command's.
#[derive(Deserialize)]
struct ConfigOf<C> {
    #[serde(rename = "config")]
    _config: C,
}

/// Reads and parses `files` as outputs of `command` (such as "hcs mc"), one after the other:
/// each must be a regular file, given once, the texts together within `budget`, all from one
/// build unless `allow_mixed`, each what a run writes ([`Part::check`]: its tally passes
/// [`Tally::check`], so that every array has the length its config implies);
/// `accept(part, name)` then checks each part as it comes (its estimates, the budget of what
/// is merged so far).
///
/// # Errors
/// One line naming the file (prefixed `files: `).
pub(crate) fn read<S: DeserializeOwned, C: Blocks + DeserializeOwned>(
    files: &[PathBuf],
    allow_mixed: bool,
    budget: &Budget,
    command: &str,
    mut accept: impl FnMut(&Part<S, C>, &str) -> Result<(), String>,
) -> Result<Vec<Part<S, C>>, String>
where
    C::Block: DeserializeOwned,
{
    let mut parts: Vec<Part<S, C>> = Vec::with_capacity(files.len());
    let mut seen: Vec<(PathBuf, &PathBuf)> = Vec::with_capacity(files.len());
    let mut read = 0.0;
    let (limit, _) = budget.limit(0);
    for path in files {
        let name = path.display().to_string();
        let cap = (limit - read).max(0.0).min(u64::MAX as f64) as u64;
        let text = read_regular(path, cap).map_err(|e| match e {
            ReadError::NotFound => format!("files: {name}: no such file"),
            ReadError::Refused(why) if why.starts_with("larger than") => format!(
                "files: {name}: {why}, with the other files above the limit of {} \
                 (--max-memory)",
                crate::budget::show(limit)
            ),
            ReadError::Refused(why) => format!("files: {name}: {why}"),
        })?;
        if let Ok(real) = std::fs::canonicalize(path) {
            if let Some((_, first)) = seen.iter().find(|(r, _)| *r == real) {
                return Err(if *first == path {
                    format!("files: {name} is given twice")
                } else {
                    format!("files: {} and {name} are the same file", first.display())
                });
            }
            seen.push((real, path));
        }
        read += text.len() as f64;
        let part: Part<S, C> = serde_json::from_str(&text).map_err(|e| {
            // A shard of the other simulation (`hcs md` given to `hcs mc merge`, or back) has
            // its own tally, which the error alone ("missing field `xi`") would not say.
            let shard_of_another = serde_json::from_str::<AnyShard>(&text).is_ok()
                && serde_json::from_str::<ConfigOf<C>>(&text).is_err();
            let hint = if shard_of_another {
                " (a shard of another command? each merges its own: `hcs mc merge` the parts \
                 of `hcs mc`, `hcs md merge` those of `hcs md`)"
            } else {
                ""
            };
            format!("files: {name}: not an `{command}` output{hint}: {e}")
        })?;
        drop(text);
        part.check()
            .map_err(|why| format!("files: {name}: {why}"))?;
        if !allow_mixed
            && let Some(first) = parts.first()
            && first.build() != part.build()
        {
            return Err(format!(
                "files: {} was made by {} and {name} by {}: merge parts of one build, or pass \
                 --allow-mixed-builds",
                files[0].display(),
                made_by(first.build()),
                made_by(part.build())
            ));
        }
        accept(&part, &name)?;
        parts.push(part);
    }
    Ok(parts)
}

/// The build a merge names: the parts' one build, or, for parts of several builds (or parts
/// without a build), this build and the list of the parts' builds, each once, in file order.
pub(crate) fn stamp<S, C: Blocks>(parts: &[Part<S, C>]) -> (Provenance, Option<Vec<Provenance>>) {
    match parts.first().and_then(Part::build) {
        Some(one) if parts.iter().all(|p| p.build() == Some(one)) => (one.clone(), None),
        _ => {
            let mut distinct: Vec<Provenance> = Vec::new();
            for b in parts.iter().filter_map(Part::build) {
                if !distinct.contains(b) {
                    distinct.push(b.clone());
                }
            }
            (Provenance::this_build(), Some(distinct))
        }
    }
}

/// How a merge error names a part's build.
fn made_by(build: Option<&Provenance>) -> String {
    build.map_or_else(
        || "a build that did not record itself (no \"hcs\" object)".to_owned(),
        |b| format!("hcs {b}"),
    )
}

/// For a merge that lacks some of the `total` units (blocks, or replicas) named `unit`: which
/// shards i/n are missing (when every part is a shard of the same n), else which units, with
/// `present(u)` telling whether unit u is there and `held` the number present; `None` for a
/// complete merge.
pub(crate) fn partial_warning(
    unit: &str,
    total: usize,
    held: usize,
    present: impl Fn(usize) -> bool,
    shards: &[Option<Shard>],
) -> Option<String> {
    if held == total {
        return None;
    }
    let count = shards.first().copied().flatten().map(Shard::count);
    let same_count = count.filter(|&n| shards.iter().all(|s| s.map(Shard::count) == Some(n)));
    let missing_shards: Vec<String> = same_count
        .map(|n| {
            (0..n)
                .filter(|&i| !shards.iter().any(|s| s.map(Shard::index) == Some(i)))
                .map(|i| format!("{i}/{n}"))
                .collect()
        })
        .unwrap_or_default();
    let what = if missing_shards.is_empty() {
        let missing: Vec<String> = (0..total)
            .filter(|&b| !present(b))
            .map(|b| b.to_string())
            .collect();
        format!("{unit} {} are missing", listed(&missing))
    } else if let [one] = missing_shards.as_slice() {
        format!("shard {one} is missing")
    } else {
        format!("shards {} are missing", listed(&missing_shards))
    };
    Some(format!(
        "partial merge: {what}; the output holds {held} of {total} {unit} (\"complete\": false)"
    ))
}

/// Up to ten items, comma-separated, then "… (N in all)".
pub(crate) fn listed(items: &[String]) -> String {
    const SHOWN: usize = 10;
    if items.len() <= SHOWN {
        items.join(", ")
    } else {
        format!("{}, … ({} in all)", items[..SHOWN].join(", "), items.len())
    }
}
