//! Merging the JSON parts of a sharded run (`hcs mc merge`, `hcs md merge`): reading the files
//! within the memory budget, checking that they come from one build, naming the build of the
//! result, and the warning for a partial merge.

use std::path::PathBuf;

use serde::de::DeserializeOwned;

use crate::budget::Budget;
use crate::files::{ReadError, read_regular};
use crate::provenance::Provenance;
use crate::shard::Shard;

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

/// The JSON output of a shard, as read back.
pub(crate) trait Part: DeserializeOwned {
    /// The build that made it (its `"hcs"` object), if it has one.
    fn build(&self) -> Option<&Provenance>;
    /// Its `"shard"`, if it is one.
    fn shard(&self) -> Option<Shard>;
}

/// Reads and parses `files` as outputs of `command` (such as "hcs mc"), one after the other:
/// each must be a regular file, the texts together within `budget`, all from one build unless
/// `allow_mixed`; `accept(part, name)` checks each part as it comes (its config, the budget of
/// what is merged so far).
///
/// # Errors
/// One line naming the file (prefixed `files: `).
pub(crate) fn read<P: Part>(
    files: &[PathBuf],
    allow_mixed: bool,
    budget: &Budget,
    command: &str,
    mut accept: impl FnMut(&P, &str) -> Result<(), String>,
) -> Result<Vec<P>, String> {
    let mut parts: Vec<P> = Vec::with_capacity(files.len());
    let mut read = 0.0;
    for path in files {
        let name = path.display().to_string();
        let cap = (budget.max_memory - read).max(0.0).min(u64::MAX as f64) as u64;
        let text = read_regular(path, cap).map_err(|e| match e {
            ReadError::NotFound => format!("files: {name}: no such file"),
            ReadError::Refused(why) if why.starts_with("larger than") => format!(
                "files: {name}: {why}, with the other files above the limit of {} \
                 (--max-memory)",
                crate::budget::show(budget.max_memory)
            ),
            ReadError::Refused(why) => format!("files: {name}: {why}"),
        })?;
        read += text.len() as f64;
        let part: P = serde_json::from_str(&text)
            .map_err(|e| format!("files: {name}: not an `{command}` output: {e}"))?;
        drop(text);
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
pub(crate) fn stamp<P: Part>(parts: &[P]) -> (Provenance, Option<Vec<Provenance>>) {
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
fn listed(items: &[String]) -> String {
    const SHOWN: usize = 10;
    if items.len() <= SHOWN {
        items.join(", ")
    } else {
        format!("{}, … ({} in all)", items[..SHOWN].join(", "), items.len())
    }
}
