//! The command line: parses the arguments, dispatches to a command, and turns the outcome into
//! an exit code. Bad input: one line on stderr, nothing on stdout, exit code 2. A stdout that
//! cannot be written (closed, read-only, full): a message and exit code 1; a closed pipe is
//! success. Messages reach stderr through [`crate::term`], so an unwritable stderr changes
//! nothing but the lost message.

use crate::args::ParamArgs;
use crate::commands;
use crate::dashboard::scenes::Scene;
use crate::error::Error;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::process::ExitCode;

/// hcs — the HCS Explorer: a heavy impurity in a cooling granular fluid (Santos & Dufty).
///
/// With no command, opens the interactive dashboard (or prints a snapshot of it when stdout is
/// not a terminal).
#[derive(Debug, Parser)]
#[command(name = "hcs", version = crate::provenance::LONG_VERSION, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub(crate) params: ParamArgs,
    #[command(flatten)]
    pub(crate) dash: crate::dashboard::DashArgs,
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
    /// Event-driven molecular dynamics of the inelastic hard-sphere fluid with impurities (or
    /// `hcs md merge` of shards).
    Md(crate::md::cli::MdArgs),
    /// Speed against error for every computation and method, against the shipped references.
    Bench(BenchArgs),
    /// The dashboard running itself, for a lecture: ξ* swept through the transition with
    /// captions, then the tour of the paper's figures (Space pauses, q quits).
    Demo(crate::dashboard::DemoArgs),
    /// Print the frame the dashboard would draw (plain text unless colour is asked for).
    Snapshot(crate::dashboard::SnapshotArgs),
    /// Draw the paper's Fig. N (1-12) as text or SVG, or write its plotted series as CSV or
    /// JSON.
    Figure(commands::figure::FigureArgs),
    /// Write the data of a dashboard scene (or figure) at the given parameters as CSV or JSON,
    /// or draw it as SVG.
    Export(crate::dashboard::export::ExportArgs),
    /// Print the shell completion script for SHELL on stdout (README, "Install on a cluster").
    Completions(CompletionsArgs),
    /// Print the man page (roff) on stdout: `hcs man > ~/.local/share/man/man1/hcs.1`.
    Man,
}

/// Arguments of `hcs completions`.
#[derive(Debug, clap::Args)]
pub struct CompletionsArgs {
    /// The shell the script is for.
    #[arg(value_enum)]
    pub(crate) shell: clap_complete::Shell,
}

/// Arguments of `hcs bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// A shorter run (≤ 5 s) with the same cases and fewer timing passes.
    #[arg(long)]
    pub(crate) quick: bool,
    /// JSON on stdout instead of the table and plots.
    #[arg(long, conflicts_with = "svg")]
    pub(crate) json: bool,
    /// The plots as one SVG document on stdout instead (a panel per computation).
    #[arg(long)]
    pub(crate) svg: bool,
    /// 7-bit output.
    #[arg(long)]
    pub(crate) ascii: bool,
}

/// Entry point of the binary.
pub(crate) fn main() -> ExitCode {
    crate::term::decide_colour_here();
    let color = if crate::term::color_from_env() {
        clap::ColorChoice::Auto
    } else {
        clap::ColorChoice::Never
    };
    let command = command().color(color);
    let args = match prepare(&command, std::env::args_os().collect()) {
        Ok(args) => args,
        Err(e) => return fail(&e),
    };
    let parsed = command
        .try_get_matches_from(args)
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version, on stdout, coloured as clap would colour them.
            let styled = e.render();
            let tty = std::io::stdout().is_terminal();
            let text = if tty && color == clap::ColorChoice::Auto {
                styled.ansi().to_string()
            } else {
                styled.to_string()
            };
            return print(&trim_newline(crate::term::for_terminal(&text).into_owned()));
        }
        Err(e) => return fail(&Error::usage(clap_line(&e))),
    };
    if let Err(e) = output() {
        return fail(&e);
    }
    let outcome = match &cli.command {
        Some(Command::Eval(args)) => commands::eval::evaluate(args).map(|e| json(&e)),
        Some(Command::Kinetic(args)) => commands::kinetic::evaluate(args).map(|k| match k {
            commands::kinetic::KineticOutput::Functions(points) => {
                crate::provenance::json_each(&points)
            }
            commands::kinetic::KineticOutput::State(state) => {
                if let Some(w) = state.warning() {
                    crate::term::warning(&format!("hcs kinetic: {w}"));
                }
                json(&state)
            }
        }),
        Some(Command::Critical(args)) => {
            commands::critical::evaluate(args).map(|c| crate::provenance::json_each(&c))
        }
        Some(Command::Mc(crate::monte_carlo::cli::McArgs {
            command: Some(crate::monte_carlo::cli::McCommand::Sweep(sweep)),
            ..
        })) => return mc_sweep(sweep),
        Some(Command::Mc(args)) => crate::monte_carlo::cli::run(args),
        Some(Command::Md(args)) => crate::md::cli::run(args),
        Some(Command::Bench(args)) => Ok(bench(args)),
        Some(Command::Demo(a)) => match crate::dashboard::start::demo(a) {
            Ok(status) => return ExitCode::from(status),
            Err(e) => Err(e),
        },
        Some(Command::Snapshot(a)) => snapshot_scene(a)
            .and_then(|scene| {
                crate::dashboard::start::snapshot(&a.params.inputs(), &a.dash, a.size, scene)
            })
            .map(trim_newline),
        Some(Command::Figure(args)) => commands::figure::run(args).map(trim_newline),
        Some(Command::Export(args)) => crate::dashboard::export::run(args).map(trim_newline),
        Some(Command::Completions(args)) => Ok(completions(args.shell)),
        Some(Command::Man) => Ok(man()),
        None if std::io::stdout().is_terminal() => {
            match crate::dashboard::start::interactive(&cli.params.inputs(), &cli.dash) {
                Ok(status) => return ExitCode::from(status),
                Err(e) => Err(e),
            }
        }
        None => crate::dashboard::start::snapshot(&cli.params.inputs(), &cli.dash, None, None)
            .map(trim_newline),
    };
    match outcome {
        Ok(text) => print(&text),
        Err(e) => fail(&e),
    }
}

/// A clap usage error as one line without its `error: ` prefix: clap's first paragraph (it names
/// the flag and the problem; the usage summary and the hint that follow are left out), with
/// every quoted value cut as [`crate::term::quote`] cuts it.
fn clap_line(e: &clap::Error) -> String {
    let rendered = e.render().to_string();
    let first = rendered.split("\n\n").next().unwrap_or("bad usage");
    let line: Vec<&str> = first
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let line = line.join(" ");
    let line = line.strip_prefix("error: ").unwrap_or(&line);
    // clap quotes with '…': the odd pieces between quotes are the quoted text.
    line.split('\'')
        .enumerate()
        .map(|(i, piece)| {
            if i % 2 == 1 && piece.chars().count() > crate::term::QUOTE_MAX {
                // quote's own double quotes are not wanted inside clap's single ones.
                crate::term::quote(piece).trim_matches('"').to_owned()
            } else {
                piece.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("'")
}

/// The arguments as clap is to read them, or the one-line refusal of a form clap would misread.
///
/// Walking the arguments with the command tree (each subcommand's own options):
/// - `-h` followed by a value (`-h 0.01`, `-h=0.01`, `-h0.01`) is refused: in this program h is
///   the field `--h`, and clap would print help, into a data file, with exit code 0. `-h` alone
///   and `--help` are help.
/// - `--name VALUE` where `--name` takes a value and VALUE starts with one `-` (`--xi -1e-3`,
///   `--size -1x40`, `--shard -1/2`) is written `--name=VALUE`, so the value reaches the flag's
///   own check, whatever its form. A next argument that is a flag (`--h`, `-h`, `-V`) is left
///   alone, so a missing value is still reported as missing.
/// - A flag of the top level given before a subcommand (`hcs --xi 1.1 snapshot`) is refused by
///   name: the top-level flags are the dashboard's, and the subcommand would not see them.
/// - `-h` or `--help` among the words of clap's `help` subcommand (`hcs help --help`, `hcs mc
///   help merge -h`) asks, as after any other command, for the help of the command it follows:
///   `help`'s own, as `hcs help help` prints it (clap would read the flag as the name of a
///   command and refuse it). Words before it that name no command are left to clap's refusal.
fn prepare(command: &clap::Command, args: Vec<OsString>) -> Result<Vec<OsString>, Error> {
    let mut out: Vec<OsString> = Vec::with_capacity(args.len());
    let mut current = command;
    let mut depth = 0;
    // Top-level flags seen before the first subcommand.
    let mut top_flags: Vec<String> = Vec::new();
    // Where the word `help` of clap's help subcommand is in `out`, once it is given.
    let mut help_at: Option<usize> = None;
    let mut args = args.into_iter();
    if let Some(program) = args.next() {
        out.push(program);
    }
    let mut rest = args.peekable();
    while let Some(arg) = rest.next() {
        let Some(text) = arg.to_str().map(str::to_owned) else {
            out.push(arg);
            continue;
        };
        if text == "--" {
            out.push(arg);
            out.extend(rest);
            break;
        }
        let next_value = rest
            .peek()
            .and_then(|n| n.to_str())
            .filter(|n| is_value(n) && current.find_subcommand(n).is_none());
        if text.starts_with("-h") && (text.len() > 2 || next_value.is_some()) {
            let given = if text.len() > 2 {
                text.clone()
            } else {
                format!("-h {}", next_value.unwrap_or_default())
            };
            return Err(Error::usage(format!(
                "{}: the field is --h; -h is help (alone, or --help)",
                crate::term::quote(&given)
            )));
        }
        if let Some(at) = help_at {
            if matches!(text.as_str(), "-h" | "--help") && names_commands(current, &out[at + 1..]) {
                out.truncate(at + 1);
                out.push("help".into());
                return Ok(out);
            }
            out.push(arg);
            continue;
        }
        if let Some(flag) = text.strip_prefix("--") {
            let (long, inline) = flag
                .split_once('=')
                .map_or((flag, false), |(l, _)| (l, true));
            let takes_value = !inline
                && current
                    .get_arguments()
                    .find(|a| a.get_long() == Some(long))
                    .is_some_and(|a| a.get_action().takes_values());
            if depth == 0
                && !matches!(long, "help" | "version")
                && current.get_arguments().any(|a| a.get_long() == Some(long))
            {
                top_flags.push(format!("--{long}"));
            }
            if takes_value {
                let joins = rest
                    .peek()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with('-') && !is_flag(n));
                out.push(arg);
                if joins {
                    let value = rest.next().unwrap_or_default();
                    let last = out.last_mut().expect("the flag was just pushed");
                    last.push("=");
                    last.push(value);
                } else if let Some(value) = rest.next_if(|n| !n.to_str().is_some_and(is_flag)) {
                    // The value, taken here so that it is never read as a subcommand.
                    out.push(value);
                }
                continue;
            }
        } else if text == "help" && is_help_subcommand(current) {
            if depth == 0
                && let Some(flag) = top_flags.first()
            {
                return Err(Error::usage(format!(
                    "{flag}: a flag of the dashboard (plain `hcs`), not of `hcs help`"
                )));
            }
            help_at = Some(out.len());
        } else if !text.starts_with('-')
            && let Some(sub) = current.find_subcommand(&text)
        {
            if depth == 0
                && let Some(flag) = top_flags.first()
            {
                return Err(Error::usage(misplaced(flag, sub, &out[1..], rest.clone())));
            }
            current = sub;
            depth += 1;
        }
        out.push(arg);
    }
    Ok(out)
}

/// The refusal of a top-level `flag` given before the subcommand `sub`.
fn misplaced(
    flag: &str,
    sub: &clap::Command,
    before: &[OsString],
    after: impl Iterator<Item = OsString>,
) -> String {
    let name = sub.get_name();
    let long = flag.trim_start_matches('-');
    let words: Vec<String> = before
        .iter()
        .cloned()
        .chain(after)
        .map(|w| w.to_string_lossy().into_owned())
        .collect();
    // `hcs --xi 1 mc merge …`: the words name a subcommand of `sub`, which takes no such flag.
    if let Some(inner) = sub
        .get_subcommands()
        .find(|c| words.iter().any(|w| w == c.get_name()))
        && !inner.get_arguments().any(|a| a.get_long() == Some(long))
    {
        return format!("{flag}: not a flag of `hcs {name} {}`", inner.get_name());
    }
    if sub.get_arguments().any(|a| a.get_long() == Some(long)) {
        let fixed = format!("hcs {name} {}", words.join(" "));
        format!(
            "{flag}: give it after the subcommand: {}",
            crate::term::quote(&fixed).trim_matches('"')
        )
    } else {
        format!("{flag}: a flag of the dashboard (plain `hcs`), not of `hcs {name}`")
    }
}

/// True when `help` given to `command` is the help subcommand clap adds to a command with
/// subcommands (when it builds the command: before, `command.find_subcommand("help")` does not
/// see it; after, it is the one without a help flag).
fn is_help_subcommand(command: &clap::Command) -> bool {
    command.has_subcommands()
        && !command.is_disable_help_subcommand_set()
        && command
            .find_subcommand("help")
            .is_none_or(clap::Command::is_disable_help_flag_set)
}

/// True when `words`, the arguments of `parent`'s help subcommand, name a command as that
/// subcommand reads them: each a subcommand of the one before (the first of `parent`), the last
/// possibly `help` itself; none names `parent`.
fn names_commands(parent: &clap::Command, words: &[OsString]) -> bool {
    let mut current = parent;
    for (i, word) in words.iter().enumerate() {
        let Some(word) = word.to_str() else {
            return false;
        };
        if let Some(sub) = current.find_subcommand(word) {
            current = sub;
        } else if !(word == "help" && i + 1 == words.len() && is_help_subcommand(current)) {
            return false;
        }
    }
    true
}

/// A flag clap knows in any command: `--name`, `-h`, `-V` (a value that starts with `-` is
/// anything else, such as `-1e-3` or `-1x40`).
fn is_flag(arg: &str) -> bool {
    arg.starts_with("--") || matches!(arg, "-h" | "-V")
}

/// An argument that is a value, not a flag: it does not start with `-`, or it is a number or a
/// comma-separated list of numbers (`-0.01`, `-1,2`).
fn is_value(arg: &str) -> bool {
    !arg.starts_with('-') || arg.split(',').all(|x| x.parse::<f64>().is_ok())
}

/// The scene `hcs snapshot` draws: `--scene N` (1-8), and `--figure N` for the figure scene
/// (alone it implies `--scene 6`); `None` for the dashboard's first scene.
fn snapshot_scene(
    a: &crate::dashboard::SnapshotArgs,
) -> Result<Option<(Scene, Option<u8>)>, Error> {
    match (a.scene, a.figure) {
        (None, None) => Ok(None),
        (None, figure) => Ok(Some((Scene::Figure, figure))),
        (Some(n), None) => Ok(Some((Scene::ALL[usize::from(n) - 1], None))),
        (Some(6), figure) => Ok(Some((Scene::Figure, figure))),
        (Some(n), Some(_)) => Err(Error::usage(format!(
            "--figure: applies to --scene 6 (the figure scene), not --scene {n}"
        ))),
    }
}

/// What every command's exit status means: (status, meaning).
const EXIT_STATUS: &[(&str, &str)] = &[
    (
        "0",
        "success (also when a reader of stdout, such as head, stops early)",
    ),
    (
        "1",
        "the input was good but the work could not be done or written: stdout closed or full, \
         or the terminal failed while in use",
    ),
    (
        "2",
        "bad input: one line on stderr naming the flag (or file) and its range, nothing on \
         stdout (a run estimated above --max-events or --max-memory, and a command that needs \
         a terminal run without one, included); nothing was computed",
    ),
    (
        "128 + N",
        "ended by signal N: 130 for Ctrl-C (SIGINT), 143 for SIGTERM, 129 for a lost terminal \
         (SIGHUP)",
    ),
];

/// The environment `hcs` reads: (variable, what it does).
const ENVIRONMENT: &[(&str, &str)] = &[
    (
        "NO_COLOR",
        "set and non-empty: no colours, unless --color always",
    ),
    (
        "TERM",
        "dumb: ASCII drawing and no colours (unless --color always); linux: ASCII drawing",
    ),
    (
        "LC_ALL, LC_CTYPE, LANG",
        "the first one set and non-empty: a locale that is not UTF-8 draws in ASCII",
    ),
    (
        "COLORFGBG",
        "the background colour (fg;bg), for --theme auto when the terminal does not answer",
    ),
    (
        "XDG_CONFIG_HOME",
        "an absolute path: the settings and user themes are in $XDG_CONFIG_HOME/hcs",
    ),
    (
        "RAYON_NUM_THREADS",
        "the threads of hcs mc and hcs md: a whole number from 1 to 65535, or unset or 0 for one \
         a core the process may use (anything else is refused, exit code 2); at most one a \
         block of the shard (hcs mc) or a replica (hcs md), which each run on one thread: the \
         rest would sit idle, and a run that asks for more says so",
    ),
];

/// The program's commands as clap parses them: [`definitions`], with [`after_help`] at the end
/// of every command's `--help`.
fn command() -> clap::Command {
    fn ending(c: clap::Command) -> clap::Command {
        c.after_long_help(after_help()).mut_subcommands(ending)
    }
    ending(definitions())
}

/// [`Cli`] with the helps that are made from the program's constants
/// ([`crate::budget::help`]), for parsing, the man page and the completions alike.
fn definitions() -> clap::Command {
    fn helps(c: clap::Command) -> clap::Command {
        let c = if c
            .get_arguments()
            .any(|a| a.get_id() == crate::budget::FLAG_ID)
        {
            c.mut_arg(crate::budget::FLAG_ID, |a| a.help(crate::budget::help()))
        } else {
            c
        };
        c.mut_subcommands(helps)
    }
    helps(Cli::command())
}

/// The end of every command's `--help`: [`EXIT_STATUS`] and [`ENVIRONMENT`], as the man page
/// has them.
fn after_help() -> String {
    let list = |rows: &[(&str, &str)]| {
        rows.iter()
            .map(|(name, what)| format!("  {name}\n          {what}"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    format!(
        "Exit status:\n{}\n\nEnvironment:\n{}",
        list(EXIT_STATUS),
        list(ENVIRONMENT)
    )
}

/// [`EXIT_STATUS`] and [`ENVIRONMENT`] as the man page's sections.
fn man_sections() -> String {
    let section = |title: &str, rows: &[(&str, &str)]| {
        let items: String = rows
            .iter()
            .map(|(name, what)| format!(".TP\n\\fB{}\\fR\n{}\n", roff(name), roff(what)))
            .collect();
        format!(".SH {title}\n{items}")
    };
    section("EXIT STATUS", EXIT_STATUS) + &section("ENVIRONMENT", ENVIRONMENT)
}

/// Text as roff reads it literally: backslashes and hyphens escaped, a leading `.` or `'`
/// guarded.
fn roff(text: &str) -> String {
    let escaped = text.replace('\\', "\\e").replace('-', "\\-");
    if escaped.starts_with(['.', '\'']) {
        format!("\\&{escaped}")
    } else {
        escaped
    }
}

/// The completion script for `shell`, from the clap definitions.
fn completions(shell: clap_complete::Shell) -> String {
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut definitions(), "hcs", &mut script);
    trim_newline(String::from_utf8_lossy(&script).into_owned())
}

/// The man page (roff), from the clap definitions: hcs(1) with a section COMMANDS that gives
/// every command (`hcs md merge` too) its synopsis, description and options, so that the one
/// page `hcs man` prints documents the whole program (clap_mangen's own page would list
/// `hcs-eval(1)` and the like, pages that nothing installs).
fn man() -> String {
    let mut cli = definitions();
    cli.build();
    let top = clap_mangen::Man::new(cli.clone());
    let mut page = Vec::new();
    let written: std::io::Result<()> = (|| {
        top.render_title(&mut page)?;
        // No hyphenation: the page is full of paths and flags that a hyphen would change.
        page.extend_from_slice(b".nh\n");
        top.render_name_section(&mut page)?;
        top.render_synopsis_section(&mut page)?;
        top.render_description_section(&mut page)?;
        top.render_options_section(&mut page)?;
        page.extend_from_slice(b".SH COMMANDS\n");
        for command in commands(&cli) {
            let man = clap_mangen::Man::new(command.clone());
            let mut part = Vec::new();
            man.render_synopsis_section(&mut part)?;
            man.render_description_section(&mut part)?;
            man.render_options_section(&mut part)?;
            let name = command.get_bin_name().unwrap_or(command.get_name());
            page.extend_from_slice(&subsection(name, &String::from_utf8_lossy(&part)).into_bytes());
        }
        page.extend_from_slice(man_sections().as_bytes());
        top.render_version_section(&mut page)
    })();
    written.expect("writing into memory cannot fail");
    trim_newline(String::from_utf8_lossy(&page).into_owned())
}

/// Every command below `cli`, depth first in the order of `hcs --help`, without clap's `help`.
fn commands(cli: &clap::Command) -> Vec<&clap::Command> {
    cli.get_subcommands()
        .filter(|c| c.get_name() != "help" && !c.is_hide_set())
        .flat_map(|c| std::iter::once(c).chain(commands(c)))
        .collect()
}

/// A command's sections of its own page (`.SH SYNOPSIS`, `.SH DESCRIPTION`, `.SH OPTIONS`, …)
/// as one subsection `.SS name` of hcs(1): the synopsis first, then paragraphs.
fn subsection(name: &str, sections: &str) -> String {
    let mut out = format!(".SS \"{name}\"\n");
    for line in sections.lines() {
        match line.strip_prefix(".SH ") {
            Some("SYNOPSIS") => {}
            Some(_) => out.push_str(".PP\n"),
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// A snapshot without its final newline (`print` adds one).
fn trim_newline(mut s: String) -> String {
    if s.ends_with('\n') {
        s.pop();
    }
    s
}

/// Runs the bench: the timing budget is shared out among the methods (30 s in all by default,
/// 4 s with --quick, errors included). On a terminal, stderr shows which method is being
/// measured, of how many, and about how long is left ([`crate::progress`]); Ctrl-C or SIGTERM
/// stops it with exit code 130 or 143 ([`crate::error::signal_status`]).
fn bench(args: &BenchArgs) -> String {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let computations = crate::scorecard::computations();
    let names: Vec<(&str, &str)> = computations
        .iter()
        .flat_map(|c| c.methods.iter().map(|m| (c.name, m.name)))
        .collect();
    let methods = names.len();
    let total = if args.quick { 3.0 } else { 24.0 };
    let budget = std::time::Duration::from_secs_f64(total / methods as f64);
    let current = AtomicUsize::new(0);
    let ascii = args.ascii || crate::term::ascii_from_env();
    let status = |elapsed: std::time::Duration| {
        let i = current.load(Ordering::Relaxed);
        let (computation, method) = names[i.min(methods.saturating_sub(1))];
        let left = crate::progress::eta(elapsed, i as f64, methods as f64)
            .map_or_else(String::new, |d| {
                format!(", about {} left", crate::progress::human(d))
            });
        let line = format!("bench {}/{methods}: {computation} by {method}{left}", i + 1);
        if ascii {
            crate::term::to_ascii(&line).into_owned()
        } else {
            line
        }
    };
    let interrupted = |signal: i32| {
        crate::term::error(&format!(
            "hcs bench: interrupted ({})",
            crate::error::signal_name(signal)
        ));
        std::process::exit(i32::from(crate::error::signal_status(signal)));
    };
    let rows = crate::progress::while_working(status, interrupted, || {
        crate::scorecard::measure(&computations, budget, &|i| {
            current.store(i, Ordering::Relaxed);
        })
    });
    if args.json {
        crate::scorecard::render_json(&rows)
    } else if args.svg {
        crate::scorecard::render_svg(&rows)
    } else {
        crate::scorecard::render_text(&rows, args.ascii)
    }
}

/// Serializes a command's result, with the build ([`crate::provenance`]). Non-finite numbers
/// never reach here: the commands map them to `None` (JSON null) themselves.
fn json(value: &impl serde::Serialize) -> String {
    crate::provenance::json(value, crate::provenance::Layout::Pretty)
}

/// `hcs mc sweep`: each point's line is written as soon as it is done (NDJSON), so that a
/// partial sweep is still usable, and the sweep ends at the first line its reader no longer
/// takes (`| head -1`: no point is run for nobody); errors as [`print()`]'s, or the sweep's own.
fn mc_sweep(args: &crate::monte_carlo::cli::SweepArgs) -> ExitCode {
    let mut out = None;
    let outcome = crate::monte_carlo::cli::sweep(args, |line| {
        let file = match &mut out {
            Some(file) => file,
            None => out.insert(output()?),
        };
        write_line(file, &line)
    });
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(&e),
    }
}

/// Prints `e`'s message on stderr and returns its exit code.
fn fail(e: &Error) -> ExitCode {
    crate::term::error(&e.message);
    ExitCode::from(e.code)
}

/// Writes `text` and a newline to `out`; a closed pipe is not an error, but the end of the
/// output (`Break`: nothing more will be read).
fn write_line(out: &mut std::fs::File, text: &str) -> Result<ControlFlow<()>, Error> {
    match out
        .write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
    {
        Ok(()) => Ok(ControlFlow::Continue(())),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(ControlFlow::Break(())),
        Err(e) => Err(Error::failure(format!("writing the output: {e}"))),
    }
}

/// Writes the result to stdout; a closed pipe (`hcs eval … | head`) is not an error, a stdout
/// that cannot be written (closed, read-only, a full disk) is: exit code 1 and a message.
fn print(text: &str) -> ExitCode {
    let written = output().and_then(|mut out| write_line(&mut out, text));
    match written {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => fail(&e),
    }
}

/// Stdout as a file of its own (a duplicate of descriptor 1), so that every write error is seen:
/// Rust's `std::io::stdout()` reports a write to a closed or read-only descriptor (EBADF) as
/// success.
///
/// # Errors
/// "stdout is closed" when descriptor 1 is not open, or is the `/dev/null` opened read-write that
/// the Rust runtime puts in place of a closed descriptor at start-up (`hcs … >&-`; Linux, where
/// /proc shows it).
fn output() -> Result<std::fs::File, Error> {
    use std::os::fd::AsFd;
    let closed =
        || Error::failure("stdout is closed; nothing can be written (was it closed with >&-?)");
    let fd = std::io::stdout()
        .as_fd()
        .try_clone_to_owned()
        .map_err(|_| closed())?;
    let stand_in = std::fs::read_link("/proc/self/fd/1")
        .is_ok_and(|p| p == std::path::Path::new("/dev/null"))
        && std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|info| {
            // flags are octal; O_ACCMODE = 3, O_RDWR = 2.
            info.lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
                .is_some_and(|f| f & 3 == 2)
        });
    if stand_in {
        return Err(closed());
    }
    Ok(std::fs::File::from(fd))
}
