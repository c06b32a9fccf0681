//! The command line on a hostile machine, through the real binary: `-h` is help and never the
//! field, a flag before its subcommand is refused by name, errors come out (exit code 2, or 0
//! for warnings) whatever stderr is, a stdout that cannot be written is an error, every float
//! flag refuses a literal that underflows, user text is echoed cut, and messages and help are
//! ASCII where the locale or TERM need it.

mod common;

use clap::CommandFactory;
use common::{assert_usage_error, command, hcs, usage_error};
use std::fs::File;
use std::process::{Command, Stdio};

/// Every command path (`[]` for the top level, `["mc", "merge"]`, …) with its clap command.
fn commands() -> Vec<(Vec<String>, clap::Command)> {
    fn walk(path: Vec<String>, c: &clap::Command, out: &mut Vec<(Vec<String>, clap::Command)>) {
        out.push((path.clone(), c.clone()));
        for sub in c.get_subcommands() {
            let mut p = path.clone();
            p.push(sub.get_name().to_owned());
            walk(p, sub, out);
        }
    }
    let mut out = Vec::new();
    walk(Vec::new(), &hcs::cli::Cli::command(), &mut out);
    out
}

fn with<'a>(path: &'a [String], args: &[&'a str]) -> Vec<&'a str> {
    path.iter()
        .map(String::as_str)
        .chain(args.iter().copied())
        .collect()
}

#[test]
fn every_command_is_walked() {
    let names: Vec<String> = commands().iter().map(|(p, _)| p.join(" ")).collect();
    for want in [
        "", "eval", "kinetic", "critical", "mc", "mc merge", "snapshot", "figure",
    ] {
        assert!(names.iter().any(|n| n == want), "{want:?} in {names:?}");
    }
}

/// `-h` followed by a value is refused at every level (help would go into the data file with
/// exit code 0); `-h` alone and `--help` are help.
#[test]
fn dash_h_with_a_value_is_refused_and_alone_is_help() {
    for (path, _) in commands() {
        for form in [
            &["-h", "0.01"][..],
            &["-h", "-0.01"],
            &["-h", "1e-3"],
            &["--xi", "1", "-h", "0.01"],
            &["-h=0.01"],
            &["-h0.01"],
        ] {
            let stderr = usage_error(&with(&path, form));
            assert!(
                stderr.contains("the field is --h; -h is help"),
                "{path:?} {form:?}: {stderr}"
            );
        }
        for help in [&["-h"][..], &["--help"], &["-h", "--xi", "1"]] {
            let out = hcs(&with(&path, help));
            assert!(out.status.success(), "{path:?} {help:?}");
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(text.contains("Usage:"), "{path:?} {help:?}: {text}");
            assert!(out.stderr.is_empty(), "{path:?} {help:?}");
        }
    }
}

/// clap's `help` subcommand, at every level that has one (`hcs help`, `hcs mc help`, …), takes
/// `-h` and `--help` as every other command does: its own help, what `help help` prints, on
/// stdout with exit 0 and nothing on stderr, wherever among its words the flag comes; words
/// before it that name no command are still refused.
#[test]
fn help_takes_help_as_every_command_does() {
    let mut levels = 0;
    for (path, c) in commands().into_iter().filter(|(_, c)| c.has_subcommands()) {
        levels += 1;
        let own = hcs(&with(&path, &["help", "help"]));
        assert!(own.status.success(), "{path:?}");
        let text = String::from_utf8_lossy(&own.stdout).into_owned();
        let name: Vec<&str> = std::iter::once("hcs")
            .chain(path.iter().map(String::as_str))
            .collect();
        let usage = format!("Usage: {} help [COMMAND]...", name.join(" "));
        assert!(text.contains(&usage), "{path:?}: {text}");
        let first = c.get_subcommands().next().expect("a subcommand").get_name();
        for form in [
            &["--help"][..],
            &["-h"],
            &[first, "--help"],
            &["-h", first],
            &["help", "-h"],
        ] {
            let args: Vec<&str> = with(&path, &["help"])
                .into_iter()
                .chain(form.iter().copied())
                .collect();
            let out = hcs(&args);
            assert!(
                out.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert_eq!(String::from_utf8_lossy(&out.stdout), text, "{args:?}");
            assert!(out.stderr.is_empty(), "{args:?}");
        }
        let stderr = usage_error(&with(&path, &["help", "nosuch", "--help"]));
        assert!(stderr.contains("nosuch"), "{path:?}: {stderr}");
    }
    assert_eq!(levels, 3, "hcs, hcs mc and hcs md have subcommands");
}

/// A top-level flag (the dashboard's) given before a subcommand is refused, naming the flag;
/// it is never parsed and then ignored.
#[test]
fn every_top_level_flag_before_every_subcommand_is_refused_by_name() {
    let all = commands();
    let root = &all[0].1;
    for arg in root.get_arguments() {
        let Some(long) = arg.get_long() else { continue };
        if matches!(long, "help" | "version") {
            continue;
        }
        let flag = format!("--{long}");
        let value = arg
            .get_possible_values()
            .first()
            .map_or("0.5".to_owned(), |v| v.get_name().to_owned());
        let given: Vec<&str> = if arg.get_action().takes_values() {
            vec![&flag, &value]
        } else {
            vec![&flag]
        };
        // clap's own `help` too, which it adds when it builds the command.
        let names = root.get_subcommands().map(clap::Command::get_name);
        for sub in names.chain(["help"]) {
            let args: Vec<&str> = given.iter().copied().chain([sub]).collect();
            assert_usage_error(&args, &flag);
        }
    }
    let stderr = usage_error(&["--xi", "1.1", "--h", "1e-3", "snapshot"]);
    assert!(
        stderr.contains("--xi: give it after the subcommand: hcs snapshot --xi 1.1 --h 1e-3"),
        "{stderr}"
    );
    let stderr = usage_error(&["--xi", "1.1", "eval", "--h", "1e-3"]);
    assert!(stderr.contains("hcs eval --xi 1.1 --h 1e-3"), "{stderr}");
    assert_usage_error(&["--h=5", "snapshot"], "--h");
    assert_usage_error(&["--theme", "light", "eval"], "--theme");
    // Not a suggestion that is itself refused: merge takes no --xi.
    let stderr = usage_error(&["--xi", "1", "mc", "merge", "a.json"]);
    assert!(
        stderr.contains("--xi: not a flag of `hcs mc merge`"),
        "{stderr}"
    );
}

/// Every floating-point flag of every command refuses a nonzero literal that underflows to 0,
/// naming itself, and accepts an exact 0 in any spelling.
#[test]
fn every_float_flag_refuses_a_literal_that_underflows() {
    let mut seen = 0;
    for (path, c) in commands() {
        for arg in c.get_arguments() {
            let Some(long) = arg.get_long() else { continue };
            if arg.get_value_parser().type_id() != std::any::TypeId::of::<f64>() {
                continue;
            }
            seen += 1;
            let flag = format!("--{long}");
            for tiny in ["1e-400", "-2e-324", "0.00001e-320"] {
                let stderr = usage_error(&with(&path, &[&flag, tiny]));
                assert!(
                    stderr.contains(&format!("invalid value '{tiny}' for '{flag}"))
                        && stderr.contains("it would read as 0"),
                    "{path:?} {flag} {tiny}: {stderr}"
                );
            }
        }
    }
    assert!(seen >= 20, "{seen} float flags");
    for zero in ["0", "0e-400", "-0.0", "0.000e5"] {
        let out = hcs(&["eval", "--xi", "1", "--h", zero]);
        assert!(out.status.success(), "--h {zero}");
    }
    assert!(
        hcs(&["eval", "--xi", "1", "--h", "0.1", "--phi0", "5e-324"])
            .status
            .success()
    );
}

/// Every count flag of every command (and every other whole-number argument) is read by one
/// parser: a malformed number is refused as it is for a float flag, naming the flag — no `_`
/// separators, no spaces, no sign — while exact exponent notation is a count like any other.
#[test]
fn every_count_flag_refuses_what_no_number_parser_takes() {
    use std::any::TypeId;
    let mut seen = 0;
    for (path, c) in commands() {
        for arg in c.get_arguments() {
            let Some(long) = arg.get_long() else { continue };
            let t = arg.get_value_parser().type_id();
            if t != TypeId::of::<u64>() && t != TypeId::of::<usize>() && t != TypeId::of::<u8>() {
                continue;
            }
            seen += 1;
            let flag = format!("--{long}");
            for bad in ["1_000", " 100", "100 ", "+5", "1.5"] {
                let stderr = usage_error(&with(&path, &[&format!("{flag}={bad}")]));
                assert!(
                    stderr.contains(&format!("invalid value '{bad}' for '{flag}")),
                    "{path:?} {flag} {bad:?}: {stderr}"
                );
            }
        }
    }
    assert!(seen >= 14, "{seen} count flags");
}

/// Every number and count flag of every command says its range when its text is not a number
/// ("x"; for a count also "1e30", beyond any), as it does for a number out of the range (each
/// command's tests compare the two: tests/md.rs, tests/monte_carlo.rs, …).
#[test]
fn every_number_and_count_flag_says_its_range_for_a_bad_text() {
    use std::any::TypeId;
    let mut seen = 0;
    let mut silent = Vec::new();
    for (path, c) in commands() {
        for arg in c.get_arguments() {
            let Some(long) = arg.get_long() else { continue };
            let t = arg.get_value_parser().type_id();
            let count =
                t == TypeId::of::<u64>() || t == TypeId::of::<usize>() || t == TypeId::of::<u8>();
            if !count && t != TypeId::of::<f64>() {
                continue;
            }
            seen += 1;
            let flag = format!("--{long}");
            for bad in ["x", "1e30"].into_iter().take(if count { 2 } else { 1 }) {
                let stderr = usage_error(&with(&path, &[&format!("{flag}={bad}")]));
                // A size has its own form, which says its least value.
                let range = if long == "max-memory" {
                    "expected at least 1 B"
                } else {
                    "must be "
                };
                if !(stderr.contains(&format!("invalid value '{bad}' for '{flag}"))
                    && stderr.contains(range))
                {
                    silent.push(format!("{path:?} {flag} {bad:?}: {stderr}"));
                }
            }
        }
    }
    assert!(silent.is_empty(), "no range:\n{}", silent.join("\n"));
    assert!(seen >= 34, "{seen} number and count flags");
}

/// A value that starts with '-' reaches its flag's own check, which names the flag and says
/// what is wrong, instead of "unexpected argument '-1'".
#[test]
fn negative_values_reach_their_flag() {
    for (args, says) in [
        (&["snapshot", "--size", "-1x40"][..], "'--size <WxH>'"),
        (&["figure", "1", "--size", "-1x40"], "'--size <WxH>'"),
        (
            &["mc", "--xi", "1", "--h", "0.5", "--shard", "-1/2"],
            "--shard",
        ),
        (&["export", "--scene", "-x", "--format", "csv"], "--scene"),
        (&["eval", "--xi", "-1e-3", "--h", "0.1"], "--xi must be"),
    ] {
        let stderr = usage_error(args);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(
            !stderr.contains("unexpected argument"),
            "{args:?}: {stderr}"
        );
    }
    // A next flag is not taken for the missing value.
    assert!(usage_error(&["eval", "--xi", "-h"]).contains("a value is required for '--xi <X>'"));
}

/// Error paths of several kinds: the model's range check, a clap error, the `-h` refusal, a
/// misplaced flag, a command's own check.
const ERRORS: [&[&str]; 5] = [
    &["eval", "--xi", "nan", "--h", "0.1"],
    &["eval", "--bogus"],
    &["eval", "--xi", "1", "-h", "0.01"],
    &["--xi", "1", "snapshot"],
    &["mc", "--xi", "1", "--h", "0.5", "--shard", "3/2"],
];

/// Bad input exits with code 2 whatever stderr is: /dev/full, a closed pipe, a closed
/// descriptor. (`eprintln!` panics with code 101 on the first two.)
#[test]
fn errors_exit_2_whatever_stderr_is() {
    for args in ERRORS {
        let full = command(args)
            .stdout(Stdio::null())
            .stderr(Stdio::from(File::create("/dev/full").unwrap()))
            .status()
            .unwrap();
        assert_eq!(full.code(), Some(2), "{args:?} 2>/dev/full");
        for _ in 0..3 {
            let mut child = command(args)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            drop(child.stderr.take());
            assert_eq!(
                child.wait().unwrap().code(),
                Some(2),
                "{args:?} 2>&1 | true"
            );
        }
        let closed = sh(&format!("exec {} 2>&-", words(args)));
        assert_eq!(closed.status.code(), Some(2), "{args:?} 2>&-");
    }
}

/// A warning (here: a saved theme that is not available) still exits 0 with the output when
/// stderr cannot be written.
#[test]
fn warnings_exit_0_whatever_stderr_is() {
    let xdg = std::env::temp_dir().join(format!("hcs-safety-{}", std::process::id()));
    std::fs::create_dir_all(xdg.join("hcs")).unwrap();
    std::fs::write(xdg.join("hcs").join("config.toml"), "theme = \"nosuch\"\n").unwrap();
    let args = ["snapshot", "--xi", "1", "--h", "0.1"];
    let normal = command(&args)
        .env("XDG_CONFIG_HOME", &xdg)
        .output()
        .unwrap();
    assert!(normal.status.success());
    assert!(String::from_utf8_lossy(&normal.stderr).starts_with("warning: "));
    let full = command(&args)
        .env("XDG_CONFIG_HOME", &xdg)
        .stderr(Stdio::from(File::create("/dev/full").unwrap()))
        .output()
        .unwrap();
    assert!(full.status.success(), "2>/dev/full");
    assert_eq!(full.stdout, normal.stdout);
    let mut child = command(&args)
        .env("XDG_CONFIG_HOME", &xdg)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    assert!(child.wait().unwrap().success(), "2>&1 | true");
    let _ = std::fs::remove_dir_all(&xdg);
}

/// A stdout that cannot be written is an error (exit code 1 and a message): closed (`>&-`),
/// read-only (EBADF), a full disk. A closed pipe (`| head`) and /dev/null are not.
#[test]
fn an_unwritable_stdout_is_an_error_and_a_closed_pipe_is_not() {
    let eval = "eval --xi 1 --h 0.1";
    for redirect in [">&-", "</dev/null 1<&0", ">/dev/full"] {
        let out = sh(&format!("exec {} {eval} {redirect}", bin()));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{redirect}: {stderr}");
        assert!(stderr.starts_with("error: "), "{redirect}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{redirect}: {stderr}");
    }
    let help = sh(&format!("exec {} eval --help >&-", bin()));
    assert_eq!(help.status.code(), Some(1), "--help >&-");
    let null = sh(&format!("exec {} {eval} >/dev/null", bin()));
    assert!(
        null.status.success() && null.stderr.is_empty(),
        ">/dev/null"
    );
    let mut child = command(&["eval", "--xi", "1", "--h", "0.1", "--s", "0,1,2,3,4,5"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "| head: {:?}", out.status);
    assert!(out.stderr.is_empty());
    // A reader that stops part-way through a long output (`| head -c1`: the write then fails
    // with EPIPE): exit 0 and nothing on stderr, as the README says.
    let dir = std::env::temp_dir().join(format!("hcs-epipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (status, err) = (dir.join("status"), dir.join("stderr"));
    let head = sh(&format!(
        "{{ {} figure 5 --format csv 2>{}; echo $? >{}; }} | head -c1",
        bin(),
        err.display(),
        status.display()
    ));
    assert_eq!(head.stdout.len(), 1);
    assert_eq!(std::fs::read_to_string(&status).unwrap().trim(), "0");
    assert_eq!(std::fs::read_to_string(&err).unwrap(), "");
    let _ = std::fs::remove_dir_all(&dir);
}

/// User text in messages is cut: clap's own echo of a value, and the commands' messages.
#[test]
fn user_text_is_echoed_cut() {
    let long = "x".repeat(100_000);
    let bogus = format!("--bogus{long}");
    for args in [
        &["eval", "--xi", &long, "--h", "0.1"][..],
        &["eval", &bogus],
        &["snapshot", "--size", &long],
        &["mc", "--xi", "1", "--h", "0.5", "--shard", &long],
        &["export", "--scene", &long, "--format", "csv"],
        &["eval", "-h", &long],
    ] {
        let stderr = usage_error(args);
        assert!(
            stderr.len() < 400,
            "{} bytes: {}",
            stderr.len(),
            &stderr[..400]
        );
        assert!(stderr.contains("xxxxxxxx…"), "{args:?}: {stderr}");
    }
}

/// In a non-UTF-8 locale or on TERM=dumb, messages and help are ASCII; in a UTF-8 locale they
/// keep their symbols.
#[test]
fn messages_and_help_are_ascii_where_the_terminal_needs_it() {
    let kappa = ["eval", "--alpha", "0.9", "--h", "0.01", "--g0", "5e-324"];
    for (lang, term) in [("C", "xterm"), ("POSIX", "xterm"), ("C.UTF-8", "dumb")] {
        let env = |args: &[&str]| {
            command(args)
                .env("LANG", lang)
                .env("TERM", term)
                .output()
                .unwrap()
        };
        let out = env(&kappa);
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(stderr.is_ascii(), "LANG={lang} TERM={term}: {stderr}");
        assert!(
            stderr.contains("kappa = (g/g0)(sigma/sigmabar)^2"),
            "{stderr}"
        );
        for (path, _) in commands() {
            let help = env(&with(&path, &["--help"]));
            assert!(help.status.success());
            assert!(
                help.stdout.is_ascii(),
                "LANG={lang} TERM={term} hcs {path:?} --help: {}",
                String::from_utf8_lossy(&help.stdout)
            );
        }
    }
    let utf8 = usage_error(&kappa);
    assert!(utf8.contains("κ = (g/g0)(σ/σ̄)²"), "{utf8}");
}

/// On a terminal, help is coloured unless TERM=dumb or NO_COLOR (through `script`, which gives
/// the command a pseudo-terminal; skipped with a reason where it is absent).
#[test]
fn no_colour_escapes_for_term_dumb_or_no_color() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: `script` (util-linux) is not installed");
        return;
    }
    let on_tty = |env: &str| {
        let out = sh(&format!(
            "{env} script -qec '{} eval --help' /dev/null",
            bin()
        ));
        assert!(out.status.success(), "{env}");
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(
        on_tty("TERM=xterm-256color LANG=C.UTF-8").contains("\x1b["),
        "coloured on xterm"
    );
    for env in [
        "TERM=dumb LANG=C.UTF-8",
        "TERM=xterm NO_COLOR=1 LANG=C.UTF-8",
    ] {
        let text = on_tty(env);
        assert!(
            text.contains("Usage:") && !text.contains("\x1b["),
            "{env}: {text:?}"
        );
    }
    let snapshot = |env: &str| {
        let xdg = std::env::temp_dir().join(format!("hcs-safety-tty-{}", std::process::id()));
        let out = sh(&format!(
            "XDG_CONFIG_HOME={} {env} script -qec '{} snapshot --xi 1 --h 0.1 --size 80x24' \
             /dev/null",
            xdg.display(),
            bin()
        ));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(
        snapshot("TERM=xterm-256color").contains("\x1b[3"),
        "snapshot on xterm"
    );
    assert!(
        !snapshot("TERM=dumb").contains("\x1b[3"),
        "snapshot on TERM=dumb"
    );
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_hcs")
}

fn words(args: &[&str]) -> String {
    std::iter::once(bin())
        .chain(args.iter().copied())
        .collect::<Vec<_>>()
        .join(" ")
}

/// `sh -c script` in a UTF-8 locale.
fn sh(script: &str) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .env("LANG", "C.UTF-8")
        .env_remove("LC_ALL")
        .env_remove("LC_CTYPE")
        .env_remove("NO_COLOR")
        .output()
        .unwrap()
}

#[test]
fn demo_refuses_bad_flags_and_a_missing_terminal() {
    assert_usage_error(&["demo", "--interval", "0"], "--interval");
    assert_usage_error(&["demo", "--interval", "nan"], "--interval");
    assert_usage_error(&["demo", "--h", "1.5"], "--h");
    // A text that is no number says the range, as a number out of it does.
    common::assert_one_range(&["demo"], "--h", &["x"], Some("1.5"));
    let range = |stderr: String| stderr.split_once("must be ").map(|(_, r)| r.to_owned());
    let bad = range(usage_error(&["demo", "--interval", "x"]));
    assert_eq!(bad, range(usage_error(&["demo", "--interval", "0"])));
    assert_eq!(bad.as_deref(), Some("in [1, 3600] seconds"));
    // stdout is a pipe here: the demo needs a terminal and says so.
    let stderr = usage_error(&["demo"]);
    assert!(stderr.contains("needs a terminal"), "{stderr}");
}

/// A run estimated above ten core-minutes says so on a stderr that is not a terminal (a batch
/// job's log) before it starts; the run is killed once it has.
#[test]
fn a_long_run_says_so_when_no_progress_line_shows_it() {
    use std::io::{BufRead, BufReader};
    for args in [
        &["mc", "--xi", "1e6", "--h", "0.05", "--particles", "4000"][..],
        &[
            "md",
            "--alpha",
            "0.9",
            "--mass-ratio",
            "5",
            "--collisions",
            "1e10",
        ],
    ] {
        let mut child = command(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        BufReader::new(child.stderr.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(
            first.starts_with("warning: this run is estimated at") && first.contains("core-hours"),
            "{args:?}: {first}"
        );
    }
}

/// `hcs mc` with its stderr on a fresh pseudo-terminal, whose size was never set (0 columns,
/// as `script` gives without `stty cols`): the progress bar is drawn at 80 columns, and
/// SIGTERM cancels the run with exit status 143 (128 + 15), not Ctrl-C's 130, erasing the bar
/// and naming the signal; nothing reaches stdout.
#[cfg(unix)]
#[test]
fn sigterm_cancels_a_run_on_a_terminal_with_143() {
    use std::io::Read;
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};
    let (master, end) = common::pty(None);
    let slave = common::open_pty_end(&end);
    let out = std::env::temp_dir().join(format!("hcs-sigterm-{}.json", std::process::id()));
    let mut child = {
        let mut command = Command::new(bin());
        command
            .args(["mc", "--xi", "1", "--h", "0.001", "--particles", "100000"])
            .env("RAYON_NUM_THREADS", "1")
            .stdin(Stdio::null())
            .stdout(File::create(&out).unwrap())
            .stderr(Stdio::from(slave));
        command.spawn().expect("hcs runs")
        // The command, holding the pty's other end, is dropped here: the reader ends with it.
    };
    let seen = Arc::new(Mutex::new(Vec::new()));
    let reader = {
        let seen = Arc::clone(&seen);
        let mut master = master;
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            // EIO once the child, the last holder of the pty's other end, has gone.
            while let Ok(n) = master.read(&mut buf) {
                if n == 0 {
                    break;
                }
                seen.lock().unwrap().extend_from_slice(&buf[..n]);
            }
        })
    };
    let text = || String::from_utf8_lossy(&seen.lock().unwrap()).into_owned();
    let start = Instant::now();
    while !text().contains("/100000 particles") {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no bar in 30 s: {:?}",
            text()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let status = child.wait().unwrap();
    reader.join().unwrap();
    let screen = text();
    assert_eq!(status.code(), Some(143), "{screen:?}");
    let last = screen.rsplit("\x1b[2K").next().unwrap_or_default();
    assert!(
        last.contains("error: the Monte Carlo run was cancelled (SIGTERM)"),
        "the bar was not erased before the error: {screen:?}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "");
    std::fs::remove_file(&out).unwrap();
}

/// Under a limit of 2 tasks (a pids cgroup of its own: the main thread and one more), `hcs mc`
/// and `hcs md` run to the end with one warning line instead of rayon's panic (exit code 101).
/// It needs a pids cgroup it may create (root, with cgroup v1's pids hierarchy or cgroup v2's
/// pids controller); elsewhere it says so and passes.
#[cfg(target_os = "linux")]
#[test]
fn a_limit_on_threads_gives_fewer_threads_not_a_panic() {
    let v1 = std::path::Path::new("/sys/fs/cgroup/pids");
    let v2 = std::path::Path::new("/sys/fs/cgroup");
    let v2_pids = std::fs::read_to_string(v2.join("cgroup.subtree_control"))
        .is_ok_and(|c| c.split_whitespace().any(|w| w == "pids"));
    let parent = if v1.join("cgroup.procs").exists() {
        v1
    } else if v2_pids {
        v2
    } else {
        eprintln!("skipped: no pids cgroup hierarchy to make a limit in");
        return;
    };
    let group = parent.join(format!("hcs-test-{}", std::process::id()));
    if std::fs::create_dir(&group).is_err() || std::fs::write(group.join("pids.max"), "2").is_err()
    {
        eprintln!("skipped: cannot make a pids cgroup in {}", parent.display());
        let _ = std::fs::remove_dir(&group);
        return;
    }
    let runs = [
        "mc --xi 1 --h 0.5 --particles 200 --blocks 8 --s-max 2",
        "md --alpha 0.9 --mass-ratio 10 --n 100 --collisions 1e5 --replicas 4",
    ];
    let outputs: Vec<_> = runs
        .iter()
        .map(|args| {
            let script = format!(
                "echo $$ > '{}'; exec '{}' {args} > /dev/null",
                group.join("cgroup.procs").display(),
                bin()
            );
            Command::new("sh")
                .args(["-c", &script])
                .env("RAYON_NUM_THREADS", "4")
                .output()
                .expect("sh runs")
        })
        .collect();
    std::fs::remove_dir(&group).expect("the cgroup is empty once its processes have ended");
    for (args, out) in runs.iter().zip(outputs) {
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args}: {stderr}");
        let warned = stderr
            .lines()
            .filter(|l| l.starts_with("warning: could not start 4 threads ("))
            .count();
        assert_eq!(warned, 1, "{args}: {stderr}");
    }
}

/// Every command that takes `--max-memory` says the same of it in its `--help`, with the
/// default the program computes (the help is made from the budget's constants, not from the
/// flag's doc comment).
#[test]
fn every_max_memory_help_is_the_one_made_from_the_budget() {
    let mut helps = Vec::new();
    for (path, c) in commands() {
        if !c
            .get_arguments()
            .any(|a| a.get_long() == Some("max-memory"))
        {
            continue;
        }
        let out = hcs(&with(&path, &["--help"]));
        let text = String::from_utf8(out.stdout).unwrap();
        let (_, after) = text
            .split_once("--max-memory <BYTES>\n")
            .unwrap_or_else(|| panic!("no --max-memory in `hcs {}` --help", path.join(" ")));
        let paragraph: Vec<&str> = after
            .lines()
            .take_while(|l| !l.trim().is_empty())
            .map(str::trim)
            .collect();
        helps.push((path.join(" "), paragraph.join(" ")));
    }
    assert!(helps.len() >= 3, "{helps:?}");
    let (first, text) = &helps[0];
    assert!(
        text.contains("[default: ") && text.contains("% of the smallest of ulimit -v"),
        "hcs {first}: {text}"
    );
    for (path, other) in &helps {
        assert_eq!(other, text, "hcs {path} and hcs {first} differ");
    }
}
