//! Helpers shared by the command-line contract tests: run the real binary, and check the
//! bad-input contract (exit code 2, one line on stderr naming the parameter, nothing on stdout).
#![allow(dead_code)]

use std::process::{Command, Output};

/// `hcs` with `args`, in a UTF-8 locale on a colour terminal type (messages in ASCII and no
/// colour are what other environments get; see tests/cli_safety.rs).
pub fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hcs"));
    c.args(args)
        .env("LANG", "C.UTF-8")
        .env("TERM", "xterm-256color")
        .env_remove("LC_ALL")
        .env_remove("LC_CTYPE")
        .env_remove("NO_COLOR");
    c
}

/// Runs `hcs` with `args` ([`command`]).
pub fn hcs(args: &[&str]) -> Output {
    command(args).output().expect("the hcs binary runs")
}

/// Asserts the bad-input contract for `args`, with a message that names `flag`.
pub fn assert_usage_error(args: &[&str], flag: &str) {
    let stderr = usage_error(args);
    assert!(
        stderr.contains(flag),
        "{args:?}: {stderr} does not name {flag}"
    );
}

/// Asserts the bad-input contract for `args` (exit code 2, nothing on stdout, one line on
/// stderr) and returns that line.
pub fn usage_error(args: &[&str]) -> String {
    let out = hcs(args);
    let stderr = String::from_utf8_lossy(&out.stderr).trim_end().to_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    stderr
}

/// `hcs mc ARGS` parsed as the binary parses it.
pub fn mc_args(args: &[&str]) -> Result<hcs::monte_carlo::cli::McArgs, clap::Error> {
    use clap::Parser;
    #[derive(Parser)]
    struct Cli {
        #[command(subcommand)]
        command: McCommand,
    }
    #[derive(clap::Subcommand)]
    enum McCommand {
        Mc(hcs::monte_carlo::cli::McArgs),
    }
    let McCommand::Mc(a) = Cli::try_parse_from(["hcs", "mc"].iter().chain(args))?.command;
    Ok(a)
}

/// The dashboard at (ξ*, h) showing `scene`.
pub fn dashboard_at(scene: hcs::dashboard::scenes::Scene, xi: f64, h: f64) -> hcs::dashboard::App {
    use hcs::dashboard::app::Control as Knob;
    use hcs::dashboard::update::{preset_knobs, set};
    let c = hcs_model::params::Collision::default();
    let mut k = preset_knobs(0, &c, 1.0);
    set(&mut k, &c, Knob::Xi, xi).unwrap();
    set(&mut k, &c, Knob::H, h).unwrap();
    let themes = vec![hcs::theme::Theme::builtin_default()];
    let mut app = hcs::dashboard::App::new(k, c, themes, 0, hcs::dashboard::MarkerKind::Braille);
    app.open_scene(scene, None);
    app
}
