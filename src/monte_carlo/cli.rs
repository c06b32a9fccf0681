//! `hcs mc`: the Monte Carlo from the command line, and `hcs mc merge` for sharded runs.
//!
//! `hcs mc --xi X --h H [--phi0 P] [--start maxwellian|sharp] [--particles N] [--s-max S]
//! [--seed K] [--shard i/n] …`
//! prints one JSON object: the [`Summary`] fields (`phi_mean`, `phi_mean_err`, `particles`,
//! `collisions`, the series `s`/`phi`/`phi_err`, `lag`/`vacf`/`msd` with errors, the
//! histogram, `stationary` with `drift`, `relaxation_rate`), then `config`, `shard`,
//! `complete`, `theory` ([`super::Theory`]), `tally` (every block's sums, which `merge` needs)
//! and `hcs` (the build, [`crate::provenance`]); a run that is not stationary says so on
//! stderr too. `hcs mc sweep --xi START:STOP:COUNT --h H [flags]` prints that object for each
//! point on one line (NDJSON), as each finishes, with `sweep` (see [`sweep`]). `hcs mc merge FILES…` prints the same
//! object for the union of the parts, which must come from one build (`--allow-mixed-builds`
//! to merge anyway) and each be what a run writes ([`crate::merge::read`]); with all parts
//! present it is identical to the unsharded run's output; with parts missing it still
//! prints the object (`"complete": false`) and warns on stderr which shards are missing. Bad input: exit code 2, one
//! line on stderr naming the parameter, nothing on stdout; that includes a run estimated above
//! `--max-events`. A progress bar is drawn on stderr only when stderr is a terminal.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Subcommand};
use serde::Serialize;

use super::{Cancelled, Config, Control, Shard, Spec, Start, Summary, Tally, run as simulate};
use crate::args::{count_of, number_in};
use crate::budget::{Budget, JSON_F64};
use crate::error::Error;
use crate::merge::Part;
use crate::provenance::{Layout, Provenance};
use crate::threads::Threads;
use hcs_model::params::XI_DOMAIN;

/// Arguments of `hcs mc`.
#[derive(Debug, Clone, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct McArgs {
    /// `merge FILES…`: combine shards instead of running.
    #[command(subcommand)]
    pub command: Option<McCommand>,
    /// Control parameter ξ* ∈ [0, 1e6].
    #[arg(long, required = true, allow_negative_numbers = true, value_parser = number_in(XI_DOMAIN.allowed))]
    pub(crate) xi: Option<f64>,
    /// Field h ∈ (0, 1).
    #[arg(long, required = true, allow_negative_numbers = true, value_parser = number_in(super::range::H))]
    pub(crate) h: Option<f64>,
    /// Run only shard i of n (0 ≤ i < n ≤ blocks/2); combine with `hcs mc merge`.
    #[arg(long, default_value = "0/1")]
    pub(crate) shard: String,
    #[command(flatten)]
    pub run: RunFlags,
}

/// The flags of a run, shared by `hcs mc` and `hcs mc sweep`.
#[derive(Debug, Clone, Args)]
pub struct RunFlags {
    /// Initial ⟨c0²⟩ of the start, in (0, 1e100].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = number_in(super::range::PHI0))]
    pub(crate) phi0: f64,
    /// Initial distribution: maxwellian (⟨c0²⟩ = phi0) or sharp (|c0|² = phi0).
    #[arg(long, default_value = "maxwellian", value_parser = start_parser())]
    pub(crate) start: Start,
    /// Number of impurities.
    #[arg(long, default_value_t = 10_000, value_parser = count_of::<u64>(super::range::PARTICLES))]
    pub particles: u64,
    /// Length of the run in the paper's s, ≥ 1e-6 [default: s-relax + max(10/λ, 25), λ the
    /// slowest relaxation rate of the theories, min(Fokker–Planck λ1, 1/τ*)].
    #[arg(long, allow_negative_numbers = true, value_parser = number_in(super::range::S_MAX))]
    pub(crate) s_max: Option<f64>,
    /// Start of the stationary window [default: 10/λ, at most s-max/2].
    #[arg(long, allow_negative_numbers = true, value_parser = number_in(super::range::S_RELAX))]
    pub(crate) s_relax: Option<f64>,
    /// Grid intervals on [0, s-max].
    #[arg(long, default_value_t = 200, value_parser = count_of::<usize>(super::range::POINTS))]
    pub(crate) points: usize,
    /// Blocks of particles for the error bars (and the unit of sharding and of parallel work:
    /// a shard runs its blocks one a thread, so threads beyond its blocks would sit idle).
    #[arg(long, default_value_t = 32, value_parser = count_of::<usize>(super::range::BLOCKS))]
    pub(crate) blocks: usize,
    /// Seed of the random streams.
    #[arg(long, default_value_t = 1, value_parser = count_of::<u64>(crate::args::SEED))]
    pub(crate) seed: u64,
    /// Histogram bins of P(φ).
    #[arg(long, default_value_t = 200, value_parser = count_of::<usize>(super::range::HIST_BINS))]
    pub(crate) hist_bins: usize,
    /// Upper end of the histogram, in [1e-100, 1e100] [default: from ξ* and h].
    #[arg(long, allow_negative_numbers = true, value_parser = number_in(super::range::HIST_MAX.allowed))]
    pub(crate) hist_max: Option<f64>,
    /// Refuse a run (or shard) estimated above this many events, > 0 (1e12: about 14 core-hours;
    /// inf for no limit).
    #[arg(long, default_value_t = MAX_EVENTS, allow_negative_numbers = true, value_parser = number_in(crate::args::MAX_EVENTS))]
    pub(crate) max_events: f64,
    #[command(flatten)]
    pub(crate) budget: Budget,
}

/// Events one core runs in a second, about (the README's speed table: ≥ 2×10⁷ collisions a
/// second): the estimate of a run's CPU time.
const EVENTS_PER_CORE_SECOND: f64 = 2e7;

/// The default of `--max-events`: 10¹² events, about 14 core-hours at 2×10⁷ a second. A run
/// costs ∝ particles · s_max · (1/h + ξ*) ([`Spec::events`]); without a limit a typo such as
/// `--h 1e-10` would run silently for years when stderr is not a terminal.
const MAX_EVENTS: f64 = 1e12;

/// Subcommands of `hcs mc`.
#[derive(Debug, Clone, Subcommand)]
pub enum McCommand {
    /// Run a sweep over ξ* at one h, one JSON object a line per point (NDJSON).
    Sweep(SweepArgs),
    /// Combine the JSON outputs of shards of one run exactly.
    Merge(crate::merge::MergeArgs),
}

/// Arguments of `hcs mc sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// The ξ* of the points, START:STOP:COUNT: COUNT ∈ [1, 10000] evenly spaced values from
    /// START to STOP (both in [0, 1e6]; with COUNT = 1, START = STOP).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) xi: String,
    /// Field h ∈ (0, 1).
    #[arg(long, allow_negative_numbers = true, value_parser = number_in(super::range::H))]
    pub(crate) h: f64,
    /// Run only the points p ≡ i (mod n), 0 ≤ i < n (a Slurm array task per point: n = COUNT);
    /// concatenate the shards' lines to get the sweep.
    #[arg(long, default_value = "0/1")]
    pub(crate) shard: String,
    #[command(flatten)]
    pub(crate) run: RunFlags,
}

/// The most points of a sweep.
const SWEEP_POINTS: usize = 10_000;

/// `--start`: the names are those of the JSON's `config.start` (serde's, one source), listed
/// for the help and the completions.
fn start_parser() -> impl clap::builder::TypedValueParser<Value = Start> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(["maxwellian", "sharp"]).map(|name| {
        serde_json::from_value(serde_json::Value::String(name))
            .expect("every listed name is a start")
    })
}

/// The JSON object printed by `hcs mc` and `hcs mc merge` (`T`: the tally), followed by its
/// `"hcs"` object ([`render`]); a merge reads it back as a [`crate::merge::Part`].
#[derive(Debug, Serialize)]
struct Output<T> {
    #[serde(flatten)]
    summary: Summary,
    config: Config,
    /// "i/n" for a shard; "0/1" for a complete run (also after a complete merge).
    shard: Option<String>,
    complete: bool,
    tally: T,
    /// A merge of parts from different builds (`--allow-mixed-builds`): each build once, in
    /// the order of the files.
    #[serde(skip_serializing_if = "Option::is_none")]
    mixed_builds: Option<Vec<Provenance>>,
    /// A point of `hcs mc sweep`.
    #[serde(skip_serializing_if = "Option::is_none")]
    sweep: Option<SweepPoint>,
    /// What the theories predict for the run.
    theory: Option<super::Theory>,
}

/// Where a line of `hcs mc sweep` sits in its sweep.
#[derive(Debug, Clone, Serialize)]
struct SweepPoint {
    /// Its index p, from 0.
    point: usize,
    /// The number of points, COUNT.
    points: usize,
    /// The range, START:STOP:COUNT as given.
    xi: String,
}

/// Bytes held and printed by a run (or merge) of `blocks` blocks of `config`, with `threads`
/// threads simulating (0 for a merge): the blocks' sums; the jackknife's leave-one-out
/// estimates (one row per block); the summary; the JSON text, built in memory before it is
/// printed (its buffer may reach twice its length while it grows); and each simulating
/// thread's grid samples of a group of particles (48 bytes each, see `run_block`).
fn footprint(config: &Config, blocks: usize, threads: usize) -> f64 {
    let points = config.points() as f64 + 1.0;
    let lags = config.layout().lags() as f64 + 1.0;
    let bins = config.hist_bins() as f64;
    let acf = config.layout().acf().0 as f64;
    let nb = blocks as f64;
    let per_block = points + 2.0 * lags + acf + bins + 8.0;
    let summary = 3.0 * points + 4.0 * lags + 3.0 * acf + 2.0 * bins + 16.0;
    // A count is at most particles · lags; its digits and a comma.
    let count_max = config.particles() as f64 * lags;
    let count_json = count_max.log10().floor().max(0.0) + 2.0;
    let json = nb * ((points + 2.0 * lags + acf + 8.0) * JSON_F64 + bins * count_json + 200.0)
        + summary * JSON_F64
        + 4096.0;
    let group = ((1u64 << 20) / config.points().max(1) as u64).clamp(2, 64) as f64;
    let samples = threads.min(blocks) as f64 * group * config.points() as f64 * 48.0;
    8.0 * (2.0 * nb * per_block + summary) + 2.0 * json + samples
}

/// Runs `hcs mc` (or `hcs mc merge`) and returns the JSON for stdout.
///
/// # Errors
/// [`Error`] with code 2 and a message naming the parameter (or file) for bad input; 128 + the
/// signal's number if a signal cancelled the run (130 for Ctrl-C, 143 for SIGTERM).
pub fn run(args: &McArgs) -> Result<String, Error> {
    match &args.command {
        Some(McCommand::Merge(m)) => merge(&m.files, m.allow_mixed_builds, &m.budget),
        Some(McCommand::Sweep(sweep_args)) => {
            let mut lines = Vec::new();
            sweep(sweep_args, |line| {
                lines.push(line);
                Ok(ControlFlow::Continue(()))
            })?;
            Ok(lines.join("\n"))
        }
        None => run_simulation(args),
    }
}

/// The ξ* of `--xi START:STOP:COUNT`.
fn sweep_points(range: &str) -> Result<Vec<f64>, Error> {
    let shown = crate::term::quote(range);
    let bad_range = |why: &str| Error::usage(format!("--xi: {why}, got {shown}"));
    let form = "expected START:STOP:COUNT such as 0.5:1.5:11";
    if range.chars().any(char::is_whitespace) {
        // As in every other number ([`crate::args::number`], [`crate::args::count`]).
        return Err(bad_range(&format!("{form}, without spaces")));
    }
    let parts: Vec<&str> = range.split(':').collect();
    let [start, stop, count] = parts[..] else {
        return Err(bad_range(form));
    };
    let number = |text: &str, name: &str| {
        crate::args::number(text)
            .ok()
            .filter(|&x| XI_DOMAIN.contains(x))
            .ok_or_else(|| bad_range(&format!("{name} must be {}", XI_DOMAIN.allowed)))
    };
    let (start, stop) = (number(start, "START")?, number(stop, "STOP")?);
    let count: usize =
        crate::args::count_in(count, 1, SWEEP_POINTS as u64, "the points of the sweep")
            .map_err(|why| bad_range(&format!("COUNT {why}")))?;
    if count == 1 && start != stop {
        return Err(bad_range("with COUNT = 1, START and STOP must be equal"));
    }
    Ok(crate::figures::linspace(start, stop, count))
}

/// Runs `hcs mc sweep`: validates every point first (bad input: nothing is run; a shard with no
/// point is warned of), then runs the points of its shard in turn and gives `emit` each point's
/// line, the `hcs mc` object with `"sweep"` (the point's index, the number of points and the
/// range), until `emit` says `Break` (the output's reader is gone). A point's "not stationary"
/// warning ends naming its ξ*, as its errors do.
///
/// # Errors
/// As [`run`]: code 2 for bad input (naming the flag, and the point's ξ*), 128 + the
/// signal's number when one cancelled it;
/// `emit`'s own error.
pub fn sweep(
    args: &SweepArgs,
    mut emit: impl FnMut(String) -> Result<ControlFlow<()>, Error>,
) -> Result<(), Error> {
    let xis = sweep_points(&args.xi)?;
    let shard: Shard = args
        .shard
        .parse()
        .map_err(|e| Error::usage(format!("--shard: {e}")))?;
    let mine: Vec<usize> = shard.blocks(xis.len()).collect();
    if mine.is_empty() {
        // Not an error: one job array may serve sweeps of different lengths.
        crate::term::warning(&format!(
            "--shard {shard}: none of the {} points falls to this shard (shards {} to {} of {} \
             have none); it prints nothing",
            xis.len(),
            xis.len(),
            shard.count() - 1,
            shard.count()
        ));
    }
    let asked = crate::threads::asked()?;
    let xis = &xis;
    let at = |p: usize| move |e: Error| e.map(|m| format!("{m}{}", at_point(xis[p])));
    let configs = mine
        .iter()
        .map(|&p| validated(xis[p], args.h, &args.run, Shard::ALL).map_err(at(p)))
        .collect::<Result<Vec<_>, _>>()?;
    // Every point runs all its blocks; they have the same number.
    let blocks = args.run.blocks;
    let threads = crate::threads::start(asked, blocks)?;
    let events = mine
        .iter()
        .zip(&configs)
        .map(|(&p, config)| checked(config, &args.run, Shard::ALL, &threads).map_err(at(p)))
        .sum::<Result<f64, _>>()?;
    if !mine.is_empty() {
        threads.warn_idle(blocks, "blocks", "--blocks", 1);
    }
    warn_if_long(events);
    let provenance = Provenance::this_build();
    for (&p, config) in mine.iter().zip(&configs) {
        let tally = run_checked(config, Shard::ALL, &threads)?;
        let point = SweepPoint {
            point: p,
            points: xis.len(),
            xi: args.xi.clone(),
        };
        if emit(render(&tally, None, &provenance, None, Some(point))?)?.is_break() {
            break;
        }
    }
    Ok(())
}

/// What a sweep's error or warning adds to say which point it is about.
fn at_point(xi: f64) -> String {
    format!(" (at the point ξ* = {xi})")
}

fn run_simulation(args: &McArgs) -> Result<String, Error> {
    let missing = |name: &str| Error::usage(format!("--{name} is missing"));
    let xi = args.xi.ok_or_else(|| missing("xi"))?;
    let h = args.h.ok_or_else(|| missing("h"))?;
    let shard: Shard = args
        .shard
        .parse()
        .map_err(|e| Error::usage(format!("--shard: {e}")))?;
    let asked = crate::threads::asked()?;
    let config = validated(xi, h, &args.run, shard)?;
    let blocks = shard.blocks(config.blocks()).count();
    let threads = crate::threads::start(asked, blocks)?;
    let events = checked(&config, &args.run, shard, &threads)?;
    threads.warn_idle(blocks, "blocks", "--blocks", shard.count());
    warn_if_long(events);
    let tally = run_checked(&config, shard, &threads)?;
    let shard = (shard != Shard::ALL).then(|| shard.to_string());
    render(&tally, shard, &Provenance::this_build(), None, None)
}

/// The run at (ξ*, h) with `flags`, validated, and its `shard` checked against the blocks.
fn validated(xi: f64, h: f64, flags: &RunFlags, shard: Shard) -> Result<Config, Error> {
    let spec = spec(xi, h, flags);
    let config = spec.validate().map_err(Error::from)?;
    if 2 * shard.count() > config.blocks() {
        return Err(Error::usage(format!(
            "--shard: n = {} needs at least 2 blocks per shard (blocks = {})",
            shard.count(),
            config.blocks()
        )));
    }
    Ok(config)
}

/// The [`Spec`] of the run at (ξ*, h) with `flags`.
fn spec(xi: f64, h: f64, flags: &RunFlags) -> Spec {
    Spec {
        xi,
        h,
        phi0: flags.phi0,
        start: flags.start,
        particles: flags.particles,
        s_max: flags.s_max,
        s_relax: flags.s_relax,
        points: flags.points,
        blocks: flags.blocks,
        seed: flags.seed,
        hist_bins: flags.hist_bins,
        hist_max: flags.hist_max,
    }
}

/// The [`validated`] run `config` of `shard` checked against the memory budget (with the
/// buffers of `threads`) and `--max-events`; its estimated events.
fn checked(
    config: &Config,
    flags: &RunFlags,
    shard: Shard,
    threads: &Threads,
) -> Result<f64, Error> {
    let spec = config.spec();
    let total = config.shard_particles(shard);
    let blocks = shard.blocks(config.blocks()).count();
    let threads = threads.count();
    flags
        .budget
        .check_threads(
            &format!("--blocks × (--points + --hist-bins), with --points × {threads} threads,"),
            footprint(config, blocks, threads),
            threads,
        )
        .map_err(Error::usage)?;
    crate::args::max_events(flags.max_events)?;
    let events = spec.events() * total as f64 / spec.particles as f64;
    if events > flags.max_events {
        return Err(Error::usage(format!(
            "--max-events: this run is estimated at {events:.1e} events (about {}), above \
             --max-events {:e}; lower --particles or --s-max, raise --h, split it with --shard, \
             or raise --max-events",
            crate::progress::core_time(events / EVENTS_PER_CORE_SECOND),
            flags.max_events
        )));
    }
    Ok(events)
}

/// [`crate::progress::warn_if_long`] for a run (or sweep) of `events` in all.
fn warn_if_long(events: f64) {
    crate::progress::warn_if_long(
        &format!("{events:.1e} events"),
        events / EVENTS_PER_CORE_SECOND,
    );
}

/// Runs the blocks of `shard` with the progress bar; Ctrl-C or SIGTERM cancels it (code 130 or
/// 143, [`Error::cancelled`]).
fn run_checked(config: &Config, shard: Shard, threads: &Threads) -> Result<Tally, Error> {
    let control = Control::new();
    let total = config.shard_particles(shard);
    with_progress(&control, total, || {
        threads.install(|| simulate(config, shard, &control))
    })
}

/// Merges the parts in `files`. When blocks are missing the merge still succeeds (a deliberate
/// partial merge is allowed, with `"complete": false`), and a warning on stderr names the
/// missing shards.
///
/// The parts must come from one build (equal `"hcs"` objects), which the output then names, so
/// that a complete merge prints what the unsharded run prints. With `allow_mixed` parts of
/// different builds merge; the output names this build and lists the parts' builds.
///
/// Each file must be a regular file; the files' text in all, and after each file the
/// [`footprint`] of the blocks read so far, must be within the budget.
fn merge(files: &[PathBuf], allow_mixed: bool, budget: &Budget) -> Result<String, Error> {
    let mut blocks = 0;
    let parts = crate::merge::read(
        files,
        allow_mixed,
        budget,
        "hcs mc",
        |out: &Part<Summary, Config>, name| {
            let tally = out.tally();
            if tally.summary().is_some_and(|s| !s.is_finite()) {
                return Err(format!(
                    "files: {name}: its sums give non-finite estimates, which no run writes \
                     (an edited or corrupt part?)"
                ));
            }
            blocks += tally.blocks().len();
            budget.check(
                "files: the merged blocks × (--points + --hist-bins)",
                footprint(tally.config(), blocks, 0),
            )
        },
    )
    .map_err(Error::usage)?;
    let (hcs, mixed) = crate::merge::stamp(&parts);
    let shards: Vec<Option<Shard>> = parts.iter().map(Part::shard).collect();
    let tally = Tally::merge(parts.into_iter().map(Part::into_tally).collect()).map_err(|e| {
        Error::usage(format!(
            "files: {}",
            e.describe(|i| files[i].display().to_string())
        ))
    })?;
    if tally.blocks().len() < 2 {
        return Err(Error::usage("files: the parts hold fewer than 2 blocks"));
    }
    let out = render(&tally, None, &hcs, mixed, None)?;
    let warning = crate::merge::partial_warning(
        "blocks",
        tally.config().blocks(),
        tally.blocks().len(),
        // The merged blocks are in index order.
        |b| tally.blocks().binary_search_by_key(&b, |x| x.index).is_ok(),
        &shards,
    );
    if let Some(warning) = warning {
        crate::term::warning(&warning);
    }
    Ok(out)
}

/// The output object for `tally`, its `"hcs"` object `hcs` (the build that simulated it).
fn render(
    tally: &Tally,
    shard: Option<String>,
    hcs: &Provenance,
    mixed_builds: Option<Vec<Provenance>>,
    sweep: Option<SweepPoint>,
) -> Result<String, Error> {
    let summary = tally
        .summary()
        .ok_or_else(|| Error::usage("blocks: fewer than 2 blocks, no error bars"))?;
    if let Some(warning) = summary.not_stationary() {
        let at = sweep
            .as_ref()
            .map_or(String::new(), |_| at_point(tally.config().spec().xi));
        crate::term::warning(&format!("{warning}{at}"));
    }
    let complete = tally.is_complete();
    let out = Output {
        config: *tally.config(),
        shard: shard.or_else(|| complete.then(|| Shard::ALL.to_string())),
        complete,
        theory: Some(tally.config().theory(&summary)),
        summary,
        tally,
        mixed_builds,
        sweep,
    };
    Ok(crate::provenance::json_with(&out, hcs, Layout::Compact))
}

/// Runs `work` with a progress bar on stderr when stderr is a terminal ([`crate::progress`]):
/// particles done, the collision rate and the time left; Ctrl-C or SIGTERM cancels the run.
fn with_progress<T>(
    control: &Control,
    total: u64,
    work: impl FnOnce() -> Result<T, Cancelled>,
) -> Result<T, Error> {
    let status = |elapsed: Duration| {
        let n = control.particles_done();
        crate::progress::line(
            elapsed,
            n as f64,
            total as f64,
            &format!("{n}/{total} particles"),
            control.collisions() as f64,
        )
    };
    crate::progress::cancellable("Monte Carlo", control, status, work)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::builder::TypedValueParser;

    /// Every name `--start` lists is one serde reads: the parser cannot reach its `expect`.
    #[test]
    fn every_listed_start_parses() {
        let cmd = clap::Command::new("t");
        let parser = start_parser();
        for (name, want) in [("maxwellian", Start::Maxwellian), ("sharp", Start::Sharp)] {
            let got = parser.parse_ref(&cmd, None, std::ffi::OsStr::new(name));
            assert_eq!(got.unwrap(), want);
        }
        let listed: Vec<String> = parser
            .possible_values()
            .unwrap()
            .map(|v| v.get_name().to_string())
            .collect();
        assert_eq!(listed, ["maxwellian", "sharp"]);
    }
}
