//! `hcs`, the HCS Explorer: the command line, the headless commands and the dashboard.
#![forbid(unsafe_code)]

pub(crate) mod args;
pub(crate) mod background;
pub(crate) mod budget;
pub mod chart;
pub mod cli;
pub mod commands;
pub(crate) mod config;
pub mod control;
pub mod dashboard;
pub mod error;
pub mod figures;
pub(crate) mod files;
pub(crate) mod jackknife;
pub mod md;
pub(crate) mod merge;
pub mod monte_carlo;
pub(crate) mod progress;
pub mod provenance;
pub(crate) mod real;
pub mod scorecard;
pub mod shard;
pub mod snapshot;
pub mod term;
pub mod theme;
pub(crate) mod threads;

/// Runs the command line and returns the process exit code.
pub fn run() -> std::process::ExitCode {
    cli::main()
}
