//! The command line: parses the arguments, dispatches to a command, and turns the outcome into
//! an exit code. Bad input: one line on stderr, nothing on stdout, exit code 2.

use crate::args::{ParamArgs, UsageError};
use crate::commands;
use clap::{Parser, Subcommand};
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
    /// Print the frame the dashboard would draw (plain text unless colour is asked for).
    Snapshot(crate::dashboard::SnapshotArgs),
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: print them as clap would, on stdout.
            return match e.print() {
                Ok(()) => ExitCode::SUCCESS,
                Err(_) => ExitCode::FAILURE,
            };
        }
        Err(e) => {
            // Bad usage: clap's first line only (it names the flag and the problem).
            let rendered = e.render().to_string();
            let line = rendered.lines().next().unwrap_or("error: bad usage");
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    let outcome = match &cli.command {
        Some(Command::Eval(args)) => commands::eval::evaluate(args).map(|e| json(&e)),
        Some(Command::Snapshot(a)) => {
            crate::dashboard::start::snapshot(&a.params.inputs(), &a.dash, a.size).map(trim_newline)
        }
        None if std::io::IsTerminal::is_terminal(&std::io::stdout()) => {
            match crate::dashboard::start::interactive(&cli.params.inputs(), &cli.dash) {
                Ok(()) => return ExitCode::SUCCESS,
                Err(e) => Err(e),
            }
        }
        None => crate::dashboard::start::snapshot(&cli.params.inputs(), &cli.dash, None)
            .map(trim_newline),
    };
    match outcome {
        Ok(text) => print(&text),
        Err(UsageError(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

/// A snapshot without its final newline (`print` adds one).
fn trim_newline(mut s: String) -> String {
    if s.ends_with('\n') {
        s.pop();
    }
    s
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
