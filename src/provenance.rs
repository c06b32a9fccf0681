//! Which build made an output: the package version, the git commit and the target triple
//! (build.rs), for `hcs --version` and for the `"hcs"` object of every JSON document the
//! program writes.
//!
//! Every JSON document is written through [`json`] (or [`json_with`]), which adds one key to
//! the document's top-level object, after its own keys:
//!
//! ```json
//! "hcs": {"version": "0.1.0", "commit": "1a2b3c4d5e6f", "target": "x86_64-unknown-linux-gnu"}
//! ```
//!
//! A document that is a list of objects (`hcs critical`, `hcs kinetic --phi …`) is written
//! through [`json_each`], which adds the key to each object, so that the list stays a list and
//! every existing key keeps its place.
//!
//! The commit is 12 hex digits, with `-dirty` when the build's tree had changes to tracked
//! files, or `unknown` for a build without git (a tarball); see build.rs. The target tells
//! apart builds of one commit for different platforms (a static musl build for older nodes and
//! the glibc one), whose maths libraries may differ in the last bit of a result, so that their
//! shards are not merged as one build's.

use serde::{Deserialize, Serialize};

/// The package version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The git commit of the build (see the module docs).
pub const COMMIT: &str = env!("HCS_COMMIT");

/// The target triple of the build (see the module docs).
pub const TARGET: &str = env!("HCS_TARGET");

/// What `hcs --version` prints after the program's name:
/// `0.1.0 (commit 1a2b3c4d5e6f, x86_64-unknown-linux-gnu)`.
pub(crate) const LONG_VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("HCS_COMMIT"),
    ", ",
    env!("HCS_TARGET"),
    ")"
);

/// A build: the `"hcs"` object of a JSON document.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct Provenance {
    pub(crate) version: String,
    pub(crate) commit: String,
    /// Absent from the outputs of builds before it was recorded: `unknown`.
    #[serde(default = "unknown")]
    pub(crate) target: String,
}

fn unknown() -> String {
    "unknown".to_owned()
}

impl Provenance {
    /// This binary's build.
    pub(crate) fn this_build() -> Self {
        Self {
            version: VERSION.to_owned(),
            commit: COMMIT.to_owned(),
            target: TARGET.to_owned(),
        }
    }
}

impl std::fmt::Display for Provenance {
    /// `0.1.0 (commit 1a2b3c4d5e6f, x86_64-unknown-linux-gnu)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} (commit {}, {})",
            self.version, self.commit, self.target
        )
    }
}

/// A document with its provenance: the document's own keys, then `"hcs"`.
#[derive(Serialize)]
struct Stamped<'a, T> {
    #[serde(flatten)]
    doc: &'a T,
    hcs: &'a Provenance,
}

/// How a document is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Indented, one key a line (the commands' output).
    Pretty,
    /// One line (the Monte Carlo's output, whose tallies are long).
    Compact,
}

/// `doc` (a struct or map) as JSON with this build's `"hcs"` object.
pub(crate) fn json(doc: &impl Serialize, layout: Layout) -> String {
    json_with(doc, &Provenance::this_build(), layout)
}

/// `doc` (a struct or map) as JSON with the `"hcs"` object `hcs`: for a document that carries
/// the build of its parts (`hcs mc merge`).
pub(crate) fn json_with(doc: &impl Serialize, hcs: &Provenance, layout: Layout) -> String {
    let stamped = Stamped { doc, hcs };
    match layout {
        Layout::Pretty => serde_json::to_string_pretty(&stamped),
        Layout::Compact => serde_json::to_string(&stamped),
    }
    .expect("documents are plain data with string keys")
}

/// `items` (structs or maps) as a pretty JSON list, each with this build's `"hcs"` object.
pub(crate) fn json_each<T: Serialize>(items: &[T]) -> String {
    let hcs = Provenance::this_build();
    let stamped: Vec<Stamped<'_, T>> = items.iter().map(|doc| Stamped { doc, hcs: &hcs }).collect();
    serde_json::to_string_pretty(&stamped).expect("documents are plain data with string keys")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Doc {
        a: f64,
        b: &'static str,
    }

    #[test]
    fn the_object_comes_after_the_documents_own_keys() {
        let text = json(&Doc { a: 1.5, b: "x" }, Layout::Compact);
        let expected = format!(
            r#"{{"a":1.5,"b":"x","hcs":{{"version":"{VERSION}","commit":"{COMMIT}","target":"{TARGET}"}}}}"#
        );
        assert_eq!(text, expected);
    }

    #[test]
    fn a_list_stays_a_list_of_stamped_objects() {
        let docs = [Doc { a: 1.0, b: "x" }, Doc { a: 2.0, b: "y" }];
        let v: serde_json::Value = serde_json::from_str(&json_each(&docs)).unwrap();
        assert_eq!(v.as_array().unwrap().len(), 2);
        assert_eq!(v[1]["a"], 2.0);
        assert_eq!(v[1]["hcs"]["commit"], COMMIT);
    }
}
