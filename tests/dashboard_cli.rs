//! `hcs snapshot` and plain `hcs` with stdout not a terminal, through the real binary: the
//! frame, colour on request only, themes and config from $XDG_CONFIG_HOME, bad input.

use std::path::PathBuf;
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hcs-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("hcs").join("themes")).unwrap();
    d
}

fn hcs(xdg: &PathBuf, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hcs"))
        .args(args)
        .env("XDG_CONFIG_HOME", xdg)
        .env("LANG", "C.UTF-8")
        .env("TERM", "xterm-256color")
        .env_remove("NO_COLOR")
        .env_remove("LC_ALL")
        .env_remove("LC_CTYPE")
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn snapshot_is_the_frame_and_plain_hcs_prints_it_when_piped() {
    let x = scratch("frame");
    let snap = hcs(
        &x,
        &["snapshot", "--xi", "1.1", "--h", "1e-3", "--size", "100x30"],
    );
    assert!(snap.status.success());
    let text = stdout(&snap);
    assert_eq!(text.lines().count(), 30);
    // A line's width in cells: its characters less the combining marks (the bar of φ̄).
    let cells = |l: &str| {
        l.chars()
            .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
            .count()
    };
    assert!(text.lines().all(|l| cells(l) <= 100));
    assert!(text.contains("Parameters") && text.contains("1.00e-3") && text.contains("1.100"));
    assert!(!text.contains('\x1b'), "plain unless colour is asked for");
    let piped = hcs(&x, &["--xi", "1.1", "--h", "1e-3"]);
    assert!(piped.status.success());
    let default = hcs(
        &x,
        &["snapshot", "--xi", "1.1", "--h", "1e-3", "--size", "120x40"],
    );
    assert_eq!(stdout(&piped), stdout(&default));
    assert!(
        !x.join("hcs").join("config.toml").exists(),
        "a snapshot saves nothing"
    );
}

/// The h and ξ* value fields keep their exponents at any size (the mantissa gives up digits),
/// and a value next to 1 does not read 1 (there, nor in the order parameter's title).
#[test]
fn slider_values_keep_their_exponent() {
    let x = scratch("exponent");
    for (args, shown) in [
        (&["--xi", "0.5", "--h", "1e-10"][..], "h     1.0e-10"),
        (&["--xi", "0.5", "--h", "1e-305"], "h      1e-305"),
        (&["--xi", "1e-300", "--h", "0.01"], "1e-300"),
        (&["--xi", "0.5", "--h", "0.999999999"], "h      1−1e-9"),
        (&["--xi", "0.9999999", "--h", "0.01"], "ξ*     1−1e-7"),
        (&["--xi", "1", "--h", "0.01"], "ξ*      1.000"),
    ] {
        for size in ["60x20", "120x40", "300x100"] {
            let o = hcs(
                &x,
                &[&["snapshot", "--color", "never", "--size", size][..], args].concat(),
            );
            assert!(o.status.success(), "{args:?}");
            assert!(
                stdout(&o).contains(shown),
                "{args:?} at {size}: {}",
                stdout(&o)
            );
        }
    }
    let o = hcs(
        &x,
        &[
            "snapshot",
            "--color",
            "never",
            "--size",
            "120x40",
            "--xi",
            "0.9999999",
        ],
    );
    assert!(stdout(&o).contains("ξ* = 1−1.0e-7"), "{}", stdout(&o));
}

/// The Monte Carlo scene's snapshot and export bound the work they wait for: at parameters
/// where the runs would take hours they finish in seconds and the titles say "MC capped".
#[test]
fn monte_carlo_snapshot_and_export_finish_in_seconds() {
    let x = scratch("capped");
    for args in [
        &[
            "snapshot", "--scene", "7", "--color", "never", "--xi", "0.5", "--h", "1e-10",
        ][..],
        &[
            "snapshot", "--scene", "7", "--color", "never", "--xi", "1", "--h", "0.999999",
        ],
        &[
            "snapshot", "--scene", "7", "--color", "never", "--xi", "1e6", "--h", "0.3",
        ],
        &[
            "export",
            "--scene",
            "simulation",
            "--xi",
            "1.5",
            "--h",
            "1e-10",
            "--format",
            "json",
        ],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_hcs"))
            .args(args)
            .env("XDG_CONFIG_HOME", &x)
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let start = std::time::Instant::now();
        while child.try_wait().unwrap().is_none() {
            if start.elapsed() > std::time::Duration::from_secs(30) {
                child.kill().unwrap();
                panic!("{args:?} ran past 30 s");
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{args:?}");
        assert!(
            stdout(&out).contains("MC capped"),
            "{args:?}: {}",
            stdout(&out)
        );
    }
}

#[test]
fn colour_only_when_asked_and_never_with_ascii_bytes() {
    let x = scratch("colour");
    let always = stdout(&hcs(
        &x,
        &[
            "snapshot", "--h", "0.01", "--xi", "0.9", "--color", "always",
        ],
    ));
    assert!(always.contains("\x1b["), "ANSI with --color always");
    // NO_COLOR yields to --color always: colours (38;5;…) and the focus in reverse video (7).
    let forced = Command::new(env!("CARGO_BIN_EXE_hcs"))
        .args([
            "snapshot", "--h", "0.01", "--xi", "0.9", "--color", "always",
        ])
        .env("XDG_CONFIG_HOME", &x)
        .env("TERM", "xterm-256color")
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let forced = stdout(&forced);
    assert!(
        forced.contains("\x1b[38;5;") && forced.contains("\x1b[7m"),
        "NO_COLOR with --color always"
    );
    let never = stdout(&hcs(
        &x,
        &["snapshot", "--h", "0.01", "--xi", "0.9", "--color", "never"],
    ));
    assert!(!never.contains('\x1b'));
    let ascii = stdout(&hcs(
        &x,
        &[
            "snapshot", "--h", "0.01", "--xi", "0.9", "--marker", "ascii",
        ],
    ));
    assert!(ascii.is_ascii());
    let dumb = Command::new(env!("CARGO_BIN_EXE_hcs"))
        .args(["snapshot", "--h", "0.01", "--xi", "0.9"])
        .env("XDG_CONFIG_HOME", &x)
        .env("TERM", "dumb")
        .env("LANG", "en_US.UTF-8")
        .output()
        .unwrap();
    assert!(stdout(&dumb).is_ascii(), "TERM=dumb chooses ASCII");
}

#[test]
fn broken_user_theme_names_file_and_line_then_falls_back() {
    let x = scratch("theme");
    let file = x.join("hcs").join("themes").join("mine.toml");
    std::fs::write(&file, "name = \"mine\"\n[colors]\ncurve = \"nope\"\n").unwrap();
    let o = hcs(
        &x,
        &["snapshot", "--theme", "mine", "--h", "0.01", "--xi", "0.9"],
    );
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{}:3", file.display())), "{err}");
    assert_eq!(
        err.lines().count(),
        1,
        "one warning, which says what is used: {err}"
    );
    assert!(err.ends_with("; using the default theme\n"), "{err}");
    assert!(stdout(&o).contains("theme default"));
    // Not asked for, it is skipped, again with one warning.
    let o = hcs(&x, &["snapshot", "--theme", "light"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.lines().count() == 1 && err.ends_with("; skipped\n"),
        "{err}"
    );
    // A valid partial theme is listed and used.
    std::fs::write(&file, "[colors]\ncurve = \"#ff8800\"\n").unwrap();
    let o = hcs(
        &x,
        &["snapshot", "--theme", "mine", "--h", "0.01", "--xi", "0.9"],
    );
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout(&o).contains("theme mine"));
}

#[test]
fn saved_settings_are_the_starting_point_and_flags_override_them() {
    let x = scratch("saved");
    let cfg = x.join("hcs").join("config.toml");
    std::fs::write(&cfg, "xi = 1.1\nh = 0.001\ntheme = \"light\"\n").unwrap();
    let o = stdout(&hcs(&x, &["snapshot"]));
    assert!(
        o.contains("1.100") && o.contains("1.00e-3") && o.contains("theme light"),
        "{o}"
    );
    let o = stdout(&hcs(&x, &["snapshot", "--xi", "0.5"]));
    assert!(o.contains("0.5000") && o.contains("1.00e-3"), "{o}");
    // A bad file: reported, left in place by a snapshot, defaults used.
    std::fs::write(&cfg, "xi = \"oops\"\n").unwrap();
    let o = hcs(&x, &["snapshot"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 1"));
    assert!(cfg.exists());
    // --config PATH is read instead.
    let other = x.join("other.toml");
    std::fs::write(&other, "xi = 0.25\nh = 0.1\n").unwrap();
    let o = stdout(&hcs(&x, &["snapshot", "--config", other.to_str().unwrap()]));
    assert!(o.contains("0.2500") && o.contains("1.00e-1"), "{o}");
}

#[test]
fn snapshot_draws_the_scene_asked_for() {
    let x = scratch("scene");
    let snap = |args: &[&str]| {
        let o = hcs(&x, &[&["snapshot", "--size", "100x30"][..], args].concat());
        assert!(o.status.success(), "{args:?}");
        stdout(&o)
    };
    assert!(snap(&[]).contains("1/9"));
    assert!(snap(&["--scene", "4"]).contains("4/9 critical"));
    let fig = snap(&["--figure", "9"]);
    assert!(
        fig.contains("6/9 figure") && fig.contains("φ̄_0s versus ξ*"),
        "{fig}"
    );
    assert_eq!(fig, snap(&["--scene", "6", "--figure", "9"]));
    // The molecular dynamics runs a fixed number of collisions for a headless frame: the same
    // frame every time.
    // It runs 30 units of s (the scene's HEADLESS_S) in collisions at the predicted rates
    // (Enskog's contact value, a Maxwellian ⟨|v|⟩), which are within a few per cent of the
    // measured ones: the s it shows is within 5 % of 30.
    let md = snap(&["--scene", "9"]);
    let s: f64 = md
        .split("s = ")
        .nth(1)
        .and_then(|rest| rest.split(|c: char| c != '.' && !c.is_ascii_digit()).next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no s in {md}"));
    assert!(md.contains("9/9 md") && (s - 30.0).abs() < 1.5, "{md}");
    // Drawn once the Monte Carlo at the measured ξ* has answered.
    let mc = md
        .lines()
        .find(|l| l.contains("ξ* MC"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(mc.contains(" (MD)"), "{mc}");
    assert_eq!(md, snap(&["--scene", "9"]));
}

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    let x = scratch("bad");
    for args in [
        &["snapshot", "--size", "10"][..],
        &["snapshot", "--xi", "-1", "--h", "0.1"],
        &["snapshot", "--marker", "sparkles"],
        &["snapshot", "--scene", "10"],
        &["snapshot", "--figure", "13"],
        &["snapshot", "--scene", "2", "--figure", "3"],
        &["--h", "1.5"],
    ] {
        let o = hcs(&x, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(o.stdout.is_empty(), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&o.stderr).lines().count(),
            1,
            "{args:?}"
        );
    }
}

/// Asserts the bad-input contract for `args` (exit code 2, nothing on stdout, one line on
/// stderr) and returns that line.
fn refused(xdg: &PathBuf, args: &[&str]) -> String {
    let o = hcs(xdg, args);
    let err = String::from_utf8_lossy(&o.stderr).trim_end().to_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(o.stdout.is_empty(), "{args:?}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    err
}

/// A `--theme` that names no theme is bad input (exit code 2, one line naming the flag and the
/// names there are), for `hcs snapshot` and plain `hcs` alike; the same name saved
/// in the settings is only a warning, and the default theme is drawn.
#[test]
fn unknown_theme_flag_is_refused_but_a_saved_one_warns() {
    let x = scratch("unknown-theme");
    let themes = x.join("hcs").join("themes");
    let none = refused(&x, &["--theme", "nope"]);
    assert!(
        none.contains(&format!("user themes: none in {}", themes.display())),
        "{none}"
    );
    std::fs::write(themes.join("talk.toml"), "base = \"light\"\n").unwrap();
    for args in [&["snapshot", "--theme", "nope"][..], &["--theme", "nope"]] {
        let err = refused(&x, args);
        assert!(
            err.contains("--theme")
                && err.contains("nope")
                && err.contains("auto; builtins: default, light")
                && err.contains(&format!("user themes: talk in {}", themes.display())),
            "{args:?}: {err}"
        );
    }
    let cfg = x.join("hcs").join("config.toml");
    std::fs::write(&cfg, "theme = \"nope\"\n").unwrap();
    let o = hcs(&x, &["snapshot"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).starts_with("warning: theme nope: no such theme"));
    assert!(stdout(&o).contains("theme default"));
}

/// The molecular dynamics scene runs its own parameters: a parameter flag with it would be
/// ignored, so it is refused by name, for `hcs snapshot --scene 9` and `hcs export --scene md`.
#[test]
fn parameter_flags_are_refused_for_the_md_scene() {
    let x = scratch("md-params");
    for (args, flags) in [
        (
            &["snapshot", "--scene", "9", "--xi", "2", "--h", "0.1"][..],
            "--xi, --h:",
        ),
        (
            &["snapshot", "--scene", "9", "--mass-ratio", "3"],
            "--mass-ratio:",
        ),
        (
            &[
                "export", "--scene", "md", "--xi", "1", "--h", "0.1", "--format", "json",
            ],
            "--xi, --h:",
        ),
        (
            &[
                "export", "--scene", "md", "--alpha", "0.9", "--alpha0", "1", "--format", "csv",
            ],
            "--alpha, --alpha0:",
        ),
        (
            &[
                "export",
                "--scene",
                "md",
                "--sigma-ratio",
                "2",
                "--g",
                "1",
                "--g0",
                "1",
                "--format",
                "csv",
            ],
            "--sigma-ratio, --g, --g0:",
        ),
    ] {
        let err = refused(&x, args);
        assert!(
            err.starts_with(&format!("error: {flags}")) && err.contains("md scene runs its own"),
            "{args:?}: {err}"
        );
    }
}

/// At the edge of the doubles (h = 1e-305, where φ_s and τ* reach 1e±152, and the smallest
/// normal double) every scene draws its frame and exits 0: the charts used to loop over 2³¹
/// decades of an axis at ±∞ (a hang that ignored q). A subnormal h is refused by name.
#[test]
fn every_scene_draws_at_the_edge_of_the_doubles() {
    let x = scratch("edges");
    for h in ["1e-305", "2.2250738585072014e-308"] {
        for xi in ["0.5", "1", "1.1"] {
            for scene in 1..=8 {
                let scene = scene.to_string();
                let args = [
                    "snapshot", "--xi", xi, "--h", h, "--scene", &scene, "--size", "120x40",
                ];
                let o = hcs(&x, &args);
                assert_eq!(
                    o.status.code(),
                    Some(0),
                    "{args:?}: {}",
                    String::from_utf8_lossy(&o.stderr)
                );
                assert_eq!(stdout(&o).lines().count(), 40, "{args:?}");
            }
        }
    }
    for h in ["1e-308", "5e-324"] {
        let o = hcs(&x, &["snapshot", "--xi", "0.5", "--h", h]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{h}: {err}");
        assert!(
            o.stdout.is_empty() && err.starts_with("error: --h must be 0 or"),
            "{h}: {err}"
        );
    }
}

/// A user file that shadows a builtin theme (`themes/light.toml`) and is broken leaves the
/// builtin in its place: a teacher asking for the light theme gets it, told once of the file.
#[test]
fn a_broken_user_file_of_a_builtin_name_leaves_the_builtin() {
    let x = scratch("shadow");
    let file = x.join("hcs").join("themes").join("light.toml");
    std::fs::write(&file, "[colors]\ncurve = \"nope\"\n").unwrap();
    let o = hcs(&x, &["snapshot", "--theme", "light"]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(&format!("{}:2", file.display()))
            && err.ends_with("; using the builtin light\n"),
        "{err}"
    );
    assert!(stdout(&o).contains("theme light"), "{}", stdout(&o));
}

/// A scene's panel that has nothing to draw says why in its note, in the JSON export too: the
/// Fokker–Planck relaxation below the solver's h.
#[test]
fn an_export_says_why_a_panel_is_empty() {
    let x = scratch("note");
    let o = hcs(
        &x,
        &[
            "export",
            "--scene",
            "distribution",
            "--xi",
            "1.2",
            "--h",
            "3e-8",
            "--format",
            "json",
        ],
    );
    assert!(o.status.success());
    let data: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let panels = data["panels"].as_array().unwrap();
    let empty = panels
        .iter()
        .find(|p| p["curves"].as_array().is_some_and(Vec::is_empty))
        .expect("the Fokker–Planck panel is empty at h = 3e-8");
    let note = empty["note"].as_str().unwrap_or_default();
    assert!(
        note.contains("[1e-7, 1)") && note.contains("3e-8"),
        "{empty}"
    );
}
