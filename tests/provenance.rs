//! Every output names the build that made it: `hcs --version` gives the version and the git
//! commit, every JSON document carries `"hcs": {"version", "commit", "target"}`, and `hcs mc merge`
//! refuses parts of different builds unless told otherwise.

mod common;

use serde_json::Value;

/// The `"hcs"` object this binary writes.
fn this_build() -> Value {
    let out = common::hcs(&["eval", "--xi", "1.1", "--h", "1e-3"]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("json");
    v["hcs"].clone()
}

/// A Monte Carlo run of a fraction of a second, in 4 blocks (so 2 shards).
const SMALL: [&str; 15] = [
    "mc",
    "--xi",
    "0.5",
    "--h",
    "0.3",
    "--particles",
    "400",
    "--s-max",
    "2",
    "--points",
    "20",
    "--blocks",
    "4",
    "--hist-bins",
    "10",
];

fn json_of(args: &[&str]) -> Value {
    let out = common::hcs(args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

/// A fresh empty directory under the system temp dir.
fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("hcs-prov-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn version_names_the_commit() {
    let out = common::hcs(&["--version"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with(&format!("hcs {} ", env!("CARGO_PKG_VERSION"))),
        "{text}"
    );
    // In a git checkout (as the tests run) the commit is known: 7 or more hex digits.
    let in_git = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(".git")
        .exists();
    let commit = text
        .split("(commit ")
        .nth(1)
        .and_then(|r| r.split(')').next())
        .and_then(|r| r.split_once(", "))
        .unwrap_or_else(|| panic!("no commit and target in {text}"));
    let (commit, target) = commit;
    let hex = commit.trim_end_matches("-dirty");
    if in_git {
        assert!(
            hex.len() >= 7 && hex.chars().all(|c| c.is_ascii_hexdigit()),
            "{text}"
        );
    }
    // The JSON names the same build.
    let hcs = this_build();
    assert_eq!(hcs["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(hcs["commit"], commit);
    // The target is the triple the tests were built for: arch-vendor-os[-env].
    assert_eq!(hcs["target"], target);
    assert!(target.split('-').count() >= 3, "{text}");
    assert_eq!(hcs.as_object().unwrap().len(), 3);
}

/// Each JSON-writing command: the object (or each object of a list) has `"hcs"`, the build's.
#[test]
fn every_json_document_carries_the_build() {
    let hcs = this_build();
    let object = |args: &[&str]| {
        let v = json_of(args);
        assert_eq!(v["hcs"], hcs, "{args:?}");
        v
    };
    let list = |args: &[&str]| {
        let v = json_of(args);
        let items = v.as_array().unwrap_or_else(|| panic!("{args:?}: a list"));
        assert!(!items.is_empty());
        for item in items {
            assert_eq!(item["hcs"], hcs, "{args:?}");
        }
    };
    let v = object(&["eval", "--xi", "1.1", "--h", "1e-3"]);
    assert!(v["phi_s"].is_number(), "existing keys stay");
    object(&["kinetic", "--xi", "1.1", "--h", "1e-3"]);
    list(&["kinetic", "--phi", "0.5,1"]);
    list(&["critical", "--delta", "-1,1"]);
    object(&["figure", "3", "--format", "json"]);
    object(&["export", "--scene", "kinetic", "--format", "json"]);
    let v = object(&SMALL);
    assert!(v["phi_mean"].is_number(), "existing keys stay");
    let dir = temp_dir("mc");
    let files: Vec<String> = (0..2)
        .map(|i| {
            let shard = format!("{i}/2");
            let args: Vec<&str> = SMALL.iter().copied().chain(["--shard", &shard]).collect();
            let out = common::hcs(&args);
            let path = dir.join(format!("part-{i}.json"));
            std::fs::write(&path, &out.stdout).unwrap();
            path.display().to_string()
        })
        .collect();
    let merged = object(&["mc", "merge", &files[0], &files[1]]);
    assert_eq!(
        merged, v,
        "a complete merge prints the unsharded run's object"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `hcs bench --json`'s document (its writer, without the ~30 s of timing).
#[test]
fn bench_json_carries_the_build() {
    let v: Value = serde_json::from_str(&hcs::scorecard::render_json(&[])).unwrap();
    assert_eq!(v["hcs"], this_build());
    assert!(v["measurements"].is_array() && v["machine"].is_object());
}

#[test]
fn the_dashboards_saved_json_carries_the_build() {
    use hcs::dashboard::{App, MarkerKind, save};
    use hcs::theme::Theme;
    use hcs_model::params::Collision;
    let c = Collision::default();
    let k = hcs::dashboard::update::preset_knobs(0, &c, 1.0);
    let app = App::new(k, c, vec![Theme::builtin_default()], 0, MarkerKind::Braille);
    let dir = temp_dir("save");
    let [j, ..] = save::save(&app, "frame", &dir).unwrap();
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    assert_eq!(v["hcs"]["version"], hcs::provenance::VERSION);
    assert_eq!(v["hcs"]["commit"], hcs::provenance::COMMIT);
    assert!(v["panels"].is_array(), "existing keys stay");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Parts of different builds (here: one part's commit edited, one part with no `"hcs"`) are
/// refused with exit code 2, naming both files; `--allow-mixed-builds` merges them and lists
/// the builds.
#[test]
fn merge_refuses_parts_of_different_builds() {
    let dir = temp_dir("mixed");
    let part = |i: usize| {
        let shard = format!("{i}/2");
        let args: Vec<&str> = SMALL.iter().copied().chain(["--shard", &shard]).collect();
        json_of(&args)
    };
    let (a, mut b) = (part(0), part(1));
    let first = dir.join("shard-a.json");
    std::fs::write(&first, a.to_string()).unwrap();
    b["hcs"]["commit"] = Value::from("0123456789ab");
    let second = dir.join("shard-b.json");
    std::fs::write(&second, b.to_string()).unwrap();
    let (f, s) = (first.display().to_string(), second.display().to_string());

    let stderr = common::usage_error(&["mc", "merge", &f, &s]);
    assert!(
        stderr.contains("shard-a.json") && stderr.contains("shard-b.json"),
        "{stderr}"
    );
    assert!(
        stderr.contains("0123456789ab") && stderr.contains("--allow-mixed-builds"),
        "{stderr}"
    );

    let merged = json_of(&["mc", "merge", "--allow-mixed-builds", &f, &s]);
    assert_eq!(merged["hcs"], this_build());
    let builds = merged["mixed_builds"].as_array().expect("mixed_builds");
    assert_eq!(builds.len(), 2);
    assert_eq!(builds[1]["commit"], "0123456789ab");

    // The same commit built for another target (a static musl build for older nodes).
    let mut c = b.clone();
    c["hcs"] = a["hcs"].clone();
    c["hcs"]["target"] = Value::from("x86_64-unknown-linux-musl-or-other");
    std::fs::write(&second, c.to_string()).unwrap();
    let stderr = common::usage_error(&["mc", "merge", &f, &s]);
    assert!(
        stderr.contains("x86_64-unknown-linux-musl-or-other") && stderr.contains("shard-b.json"),
        "{stderr}"
    );

    // A part without the object (made before outputs named their build).
    b.as_object_mut().unwrap().remove("hcs");
    std::fs::write(&second, b.to_string()).unwrap();
    let stderr = common::usage_error(&["mc", "merge", &f, &s]);
    assert!(
        stderr.contains("shard-a.json") && stderr.contains("shard-b.json"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
