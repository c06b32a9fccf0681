//! The command line: parses the arguments, dispatches to a command, and turns the outcome into
//! an exit code. Bad input: one line on stderr, nothing on stdout, exit code 2.

use crate::args::{ParamArgs, UsageError};
use crate::commands;
use crate::dashboard::scenes::Scene;
use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

/// hcs — the HCS Explorer: a heavy impurity in a cooling granular fluid (Santos & Dufty).
///
/// With no command, opens the interactive dashboard (or prints a snapshot of it when stdout is
/// not a terminal).
#[derive(Debug, Parser)]
#[command(name = "hcs", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub dash: crate::dashboard::DashArgs,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The maximum-entropy theory at one point: φ_s, free energies, response functions,
    /// relaxation and diffusion, as JSON.
    Eval(commands::eval::EvalArgs),
    /// The kinetic theory: friction and noise functions at φ, or the stationary state at (ξ*, h).
    Kinetic(commands::kinetic::KineticArgs),
    /// The critical domain: η̄_s(δ), Δη_s(δ) and P*_s(x) at a list of δ = (ξ*−1)/√h.
    Critical(commands::critical::CriticalArgs),
    /// Monte Carlo of the Boltzmann–Lorentz equation (or `hcs mc merge` of shards).
    Mc(crate::monte_carlo::cli::McArgs),
    /// Speed against error for every computation and method, against the shipped references.
    Bench(BenchArgs),
    /// Print the frame the dashboard would draw (plain text unless colour is asked for).
    Snapshot(crate::dashboard::SnapshotArgs),
    /// Draw the paper's Fig. N (1-12) as text, or write its plotted series as CSV or JSON.
    Figure(commands::figure::FigureArgs),
    /// Write the data of a dashboard scene (or figure) at the given parameters as CSV or JSON.
    Export(commands::export::ExportArgs),
}

/// Arguments of `hcs bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// A shorter run (≤ 5 s) with the same cases and fewer timing passes.
    #[arg(long)]
    pub quick: bool,
    /// JSON on stdout instead of the table and plots.
    #[arg(long)]
    pub json: bool,
    /// 7-bit output.
    #[arg(long)]
    pub ascii: bool,
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse_from(join_negative_values(std::env::args_os())) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: print them as clap would, on stdout.
            return match e.print() {
                Ok(()) => ExitCode::SUCCESS,
                Err(_) => ExitCode::FAILURE,
            };
        }
        Err(e) => {
            // Bad usage: clap's first paragraph (it names the flag and the problem) on one line;
            // the usage summary and the hint that follow it are left out.
            let rendered = e.render().to_string();
            let first = rendered.split("\n\n").next().unwrap_or("error: bad usage");
            let line: Vec<&str> = first
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("{}", line.join(" "));
            return ExitCode::from(2);
        }
    };
    let usage = |e: UsageError| (2, e.0);
    let outcome = match &cli.command {
        Some(Command::Eval(args)) => commands::eval::evaluate(args)
            .map(|e| json(&e))
            .map_err(usage),
        Some(Command::Kinetic(args)) => commands::kinetic::evaluate(args)
            .map(|k| json(&k))
            .map_err(usage),
        Some(Command::Critical(args)) => commands::critical::evaluate(args)
            .map(|c| json(&c))
            .map_err(usage),
        Some(Command::Mc(args)) => {
            crate::monte_carlo::cli::run(args).map_err(|e| (e.code, e.message))
        }
        Some(Command::Bench(args)) => Ok(bench(args)),
        Some(Command::Snapshot(a)) => snapshot_scene(a)
            .and_then(|scene| {
                crate::dashboard::start::snapshot(&a.params.inputs(), &a.dash, a.size, scene)
            })
            .map(trim_newline)
            .map_err(usage),
        Some(Command::Figure(args)) => commands::figure::run(args).map(trim_newline).map_err(usage),
        Some(Command::Export(args)) => commands::export::run(args).map(trim_newline).map_err(usage),
        None if std::io::IsTerminal::is_terminal(&std::io::stdout()) => {
            match crate::dashboard::start::interactive(&cli.params.inputs(), &cli.dash) {
                Ok(()) => return ExitCode::SUCCESS,
                Err(e) => Err(e),
            }
        }
        None => crate::dashboard::start::snapshot(&cli.params.inputs(), &cli.dash, None, None)
            .map(trim_newline)
            .map_err(usage),
    };
    match outcome {
        Ok(text) => print(&text),
        Err((code, message)) => {
            eprintln!("error: {message}");
            ExitCode::from(code)
        }
    }
}

/// The arguments with `--name -X` written `--name=-X` where X is a number or a comma-separated
/// list of numbers that starts with '-'.
///
/// clap's `allow_negative_numbers` reads only its simple forms (`-1`, `-2.5e3`) as numbers and
/// takes `-5e-324`, `-1e+3`, `-inf` or `-1,2` for flags; `allow_hyphen_values` would take any
/// next flag (`--xi --h 0.1`) for the value and then blame `0.1`. Joined with `=`, the value
/// goes to its option whatever its form, and a missing value is still reported as missing.
fn join_negative_values(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let numbers = |v: &str| v.starts_with('-') && v.split(',').all(|x| x.parse::<f64>().is_ok());
    let mut joined: Vec<OsString> = Vec::new();
    for arg in args {
        let value = arg.to_str().filter(|v| numbers(v));
        match (joined.last_mut(), value) {
            (Some(last), Some(value))
                if last
                    .to_str()
                    .is_some_and(|l| l.starts_with("--") && l.len() > 2 && !l.contains('=')) =>
            {
                last.push("=");
                last.push(value);
            }
            _ => joined.push(arg),
        }
    }
    joined
}

/// The scene `hcs snapshot` draws: `--scene N` (1-7), and `--figure N` for the figure scene
/// (alone it implies `--scene 6`); `None` for the dashboard's first scene.
fn snapshot_scene(
    a: &crate::dashboard::SnapshotArgs,
) -> Result<Option<(Scene, Option<u8>)>, UsageError> {
    match (a.scene, a.figure) {
        (None, None) => Ok(None),
        (None, figure) => Ok(Some((Scene::Figure, figure))),
        (Some(n), None) => Ok(Some((Scene::ALL[usize::from(n) - 1], None))),
        (Some(6), figure) => Ok(Some((Scene::Figure, figure))),
        (Some(n), Some(_)) => Err(UsageError(format!(
            "--figure: applies to --scene 6 (the figure scene), not --scene {n}"
        ))),
    }
}

/// A snapshot without its final newline (`print` adds one).
fn trim_newline(mut s: String) -> String {
    if s.ends_with('\n') {
        s.pop();
    }
    s
}

/// Runs the bench: the timing budget is shared out among the methods (30 s in all by default,
/// 4 s with --quick, errors included).
fn bench(args: &BenchArgs) -> String {
    let computations = crate::bench::computations();
    let methods: usize = computations.iter().map(|c| c.methods.len()).sum();
    let total = if args.quick { 3.0 } else { 24.0 };
    let rows = crate::bench::measure(
        &computations,
        std::time::Duration::from_secs_f64(total / methods as f64),
    );
    if args.json {
        crate::bench::render_json(&rows)
    } else {
        crate::bench::render_text(&rows, args.ascii)
    }
}

/// Serializes a command's result. Non-finite numbers never reach here: the commands map them
/// to `None` (JSON null) themselves.
fn json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value).expect("command results are plain data")
}

/// Writes the result to stdout; a closed pipe (`hcs eval … | head`) is not an error.
fn print(text: &str) -> ExitCode {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: writing the output: {e}");
            ExitCode::FAILURE
        }
    }
}
