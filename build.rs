//! Records the git commit the binary is built from and the target it is built for, for `hcs
//! --version` and the `"hcs"` object of every JSON document (src/provenance.rs reads them as the
//! environment variables `HCS_COMMIT` and `HCS_TARGET`).
//!
//! The commit is `git rev-parse --short=12 HEAD`, with `-dirty` appended when a tracked file
//! differs from it. It is `unknown` when git is not installed or the package is not the top
//! of a git work tree (a tarball, or `cargo install` from a registry), so those builds still
//! work. A packager may set `HCS_BUILD_COMMIT` to name the commit of a tarball.
//!
//! Cargo reruns this script when HEAD moves (`.git/HEAD`, the ref it points to, packed-refs),
//! when the index changes, and when a source file changes (which may make the tree dirty).

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo::rerun-if-env-changed=HCS_BUILD_COMMIT");
    for path in [
        "build.rs",
        "Cargo.toml",
        "Cargo.lock",
        "src",
        "model",
        "themes",
        "assets",
    ] {
        println!("cargo::rerun-if-changed={path}");
    }
    let commit = match std::env::var("HCS_BUILD_COMMIT") {
        Ok(c) if !c.trim().is_empty() => c.trim().to_owned(),
        _ => from_git().unwrap_or_else(|| "unknown".to_owned()),
    };
    println!("cargo::rustc-env=HCS_COMMIT={commit}");
    // The target triple (its last part the C library: gnu, musl): builds of one commit for
    // different targets may differ in the last bits of what the platform's maths library gives.
    let target = std::env::var("TARGET").unwrap_or_else(|_| "unknown".to_owned());
    println!("cargo::rustc-env=HCS_TARGET={target}");
}

/// The output of `git ARGS` run in the package directory, trimmed; `None` if git is missing or
/// fails.
fn git(args: &[&str]) -> Option<String> {
    let dir = std::env::var_os("CARGO_MANIFEST_DIR")?;
    let out = Command::new("git")
        .args(args)
        .current_dir(dir)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

/// The commit (with `-dirty`), when the package directory is the top of a git work tree: a
/// tarball unpacked inside some other repository must not report that repository's commit.
fn from_git() -> Option<String> {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR")?);
    let top = PathBuf::from(git(&["rev-parse", "--show-toplevel"])?);
    if top.canonicalize().ok()? != manifest.canonicalize().ok()? {
        return None;
    }
    // Where HEAD, the branch it names and the index live (in a linked worktree these are under
    // the main repository's .git, which `--git-path` resolves).
    let mut watched = vec![
        "HEAD".to_owned(),
        "packed-refs".to_owned(),
        "index".to_owned(),
    ];
    if let Some(reference) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watched.push(reference);
    }
    for name in &watched {
        if let Some(path) = git(&["rev-parse", "--git-path", name]) {
            let path = manifest.join(Path::new(&path));
            // A path that does not exist would make Cargo rerun this script on every build.
            if path.exists() {
                println!("cargo::rerun-if-changed={}", path.display());
            }
        }
    }
    let commit = git(&["rev-parse", "--short=12", "HEAD"])?;
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    Some(if dirty {
        format!("{commit}-dirty")
    } else {
        commit
    })
}
