//! The user's files through the real binary (`hcs snapshot`, which reads the settings and the
//! themes as the dashboard does): a `--config` that is a script, a directory, a FIFO, a device,
//! too large, a symlink, or holds a newer version's key; user themes by file stem, path-like
//! names, a FIFO theme. Nothing hangs, nothing is moved or changed, bad input is exit 2 with
//! one line naming the flag.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hcs-files-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("hcs").join("themes")).unwrap();
    d
}

/// `hcs snapshot --size 80x24 ARGS` with XDG_CONFIG_HOME = `xdg`, killed (and failed) after
/// 20 s: a read that blocks is a failure, not a hung test.
fn snapshot(xdg: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hcs"))
        .args(["snapshot", "--size", "80x24"])
        .args(args)
        .env("XDG_CONFIG_HOME", xdg)
        .env("LANG", "C.UTF-8")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(20) {
            child.kill().unwrap();
            panic!("hcs {args:?} hangs");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).trim_end().to_owned()
}

/// Exit 2, nothing on stdout, one line on stderr naming `flag` and `why`.
fn refused(o: &Output, flag: &str, why: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(o.stdout.is_empty());
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains(flag) && e.contains(why), "{e}");
}

fn mkfifo(path: &Path) -> bool {
    let made = Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success());
    if !made {
        eprintln!("skipped the FIFO case: mkfifo failed");
    }
    made
}

#[test]
fn a_config_that_is_not_a_settings_file_is_refused_and_left_alone() {
    let x = scratch("refused");
    let script = x.join("script.sh");
    let text = "#!/bin/sh\necho hi\n";
    std::fs::write(&script, text).unwrap();
    let s = script.display().to_string();
    refused(
        &snapshot(&x, &["--config", &s]),
        "--config",
        "not an hcs settings file",
    );
    assert_eq!(std::fs::read_to_string(&script).unwrap(), text);
    let dir = x.join("somedir");
    std::fs::create_dir(&dir).unwrap();
    refused(
        &snapshot(&x, &["--config", &dir.display().to_string()]),
        "--config",
        "a directory",
    );
    let big = x.join("big.toml");
    std::fs::write(&big, format!("# {}\n", "x".repeat(2 << 20))).unwrap();
    refused(
        &snapshot(&x, &["--config", &big.display().to_string()]),
        "--config",
        "larger than",
    );
    let fifo = x.join("fifo.toml");
    if mkfifo(&fifo) {
        refused(
            &snapshot(&x, &["--config", &fifo.display().to_string()]),
            "--config",
            "a FIFO",
        );
    }
    refused(
        &snapshot(&x, &["--config", "/dev/zero"]),
        "--config",
        "a device",
    );
    let mut left: Vec<_> = std::fs::read_dir(&x)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    let mut want = vec!["big.toml", "hcs", "script.sh", "somedir"];
    if fifo.exists() {
        want.insert(1, "fifo.toml");
    }
    assert_eq!(left, want, "nothing moved aside");
}

#[test]
fn dev_null_a_symlink_and_a_newer_key() {
    let x = scratch("read");
    let null = snapshot(&x, &["--config", "/dev/null"]);
    assert!(
        null.status.success() && stderr(&null).is_empty(),
        "{}",
        stderr(&null)
    );
    let real = x.join("dotfiles.toml");
    std::fs::write(&real, "xi = 1.25\nh = 0.002\nsparkle = 3\n").unwrap();
    let link = x.join("hcs").join("config.toml");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let o = snapshot(&x, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let frame = String::from_utf8(o.stdout.clone()).unwrap();
    assert!(
        frame.contains("1.250") && frame.contains("2.00e-3"),
        "{frame}"
    );
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("warning: ") && e.contains("unknown keys \"sparkle\""),
        "{e}"
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

#[test]
fn a_fifo_where_the_default_config_lives_does_not_hang() {
    let x = scratch("fifo-default");
    if !mkfifo(&x.join("hcs").join("config.toml")) {
        return;
    }
    let o = snapshot(&x, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("a FIFO"), "{}", stderr(&o));
}

#[test]
fn user_themes_go_by_file_stem_and_path_like_names_are_refused() {
    let x = scratch("themes");
    let themes = x.join("hcs").join("themes");
    std::fs::write(
        themes.join("mine.toml"),
        "name = \"Something Else\"\n[colors]\ncurve = \"red\"\n",
    )
    .unwrap();
    let o = snapshot(&x, &["--theme", "mine"]);
    assert!(
        o.status.success() && stderr(&o).is_empty(),
        "{}",
        stderr(&o)
    );
    std::fs::write(x.join("outside.toml"), "[colors]\n").unwrap();
    for bad in ["../../outside", "a/b", ".hidden", "a\\b"] {
        refused(
            &snapshot(&x, &["--theme", bad]),
            "--theme",
            "not a theme name",
        );
    }
    if mkfifo(&themes.join("fifo.toml")) {
        let o = snapshot(&x, &["--theme", "mine"]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains("a FIFO"), "{}", stderr(&o));
    }
}
