//! `hcs md`: the molecular dynamics from the command line, and `hcs md merge` for sharded runs.
//!
//! `hcs md --alpha A --mass-ratio M [--alpha0 A0] [--sigma-ratio R] [--n N] [--impurities K]
//! [--density X] [--collisions C | --s-max S] [--replicas R] [--seed K] [--shard i/n] …`
//! prints one JSON object: the [`Summary`] fields (`phi_mean`, `phi_mean_err`, `xi_measured`,
//! `xi_theory`, `h`, `a2`, `a2_err`, `homogeneous`, `energy_fraction`, `collisions`, …), then
//! `config`, `shard`, `complete`, `tally` (every block's sums, which `merge` needs) and `hcs`
//! (the build, [`crate::provenance`]). `hcs md merge FILES…` prints the same object for the
//! union of the parts, each of which must be what a run writes, whole replicas
//! ([`crate::merge::read`]); with all parts present it is identical to the unsharded run's
//! output.
//! Bad input: exit code 2, one line on stderr naming the flag, nothing on stdout; that includes
//! a run estimated above `--max-events` or `--max-memory`, or too short for a sample of the
//! state in every block. A run that stopped being homogeneous, or whose impurities hold more
//! than 5 % of the fluid's energy, says so on stderr too. A progress line is drawn on stderr
//! only when stderr is a terminal.

use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Subcommand};
use serde::Serialize;

use super::{Cancelled, Config, Control, Spec, Summary, Tally, run as simulate};
use crate::args::{count_of, number_in};
use crate::budget::{Budget, JSON_F64};
use crate::error::Error;
use crate::merge::Part;
use crate::provenance::{Layout, Provenance};
use crate::shard::Shard;
use hcs_model::params::{POSITIVE, RESTITUTION_DOMAIN};

/// Arguments of `hcs md`.
#[derive(Debug, Clone, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct MdArgs {
    /// `merge FILES…`: combine shards instead of running.
    #[command(subcommand)]
    pub(crate) command: Option<MdCommand>,
    /// Fluid–fluid restitution α ∈ [0, 1].
    #[arg(long, required = true, allow_negative_numbers = true, value_parser = number_in(RESTITUTION_DOMAIN.allowed))]
    pub(crate) alpha: Option<f64>,
    /// Impurity mass over fluid mass m0/m ∈ [1e-3, 1e6].
    #[arg(long, required = true, allow_negative_numbers = true, value_parser = number_in(super::range::MASS_RATIO.allowed))]
    pub(crate) mass_ratio: Option<f64>,
    /// Impurity–fluid restitution α0 ∈ [0, 1].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = number_in(RESTITUTION_DOMAIN.allowed))]
    pub(crate) alpha0: f64,
    /// Diameter ratio σ0/σ ∈ [0.01, 100].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = number_in(super::range::SIGMA_RATIO.allowed))]
    pub(crate) sigma_ratio: f64,
    /// Fluid particles N ∈ [64, 100000000].
    #[arg(long, default_value_t = 4000, value_parser = count_of::<u64>(super::range::FLUID))]
    pub n: u64,
    /// Impurities K ∈ [1, N/2] [default: the most, up to N/100 and at least 1, that hold at
    /// most 1 % of the fluid's energy by the theory and exclude at most 1 % of the volume the
    /// fluid excludes (K ((σ+σ0)/2)³ ≤ 0.01 N σ³)].
    #[arg(long, value_parser = count_of::<u64>(super::range::IMPURITIES))]
    pub(crate) impurities: Option<u64>,
    /// Fluid number density n σ³ ∈ (0, √2).
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true, value_parser = number_in(super::range::DENSITY))]
    pub(crate) density: f64,
    /// Collisions per replica, warm-up included: at least 1000 a block, and N/2 a block after
    /// the warm-up (one sample of the state) [default: 2e6].
    #[arg(long, conflicts_with = "s_max", value_parser = count_of::<u64>(super::range::COLLISIONS))]
    pub collisions: Option<u64>,
    /// Length per replica in the paper's s (2.5), warm-up included, turned into collisions with
    /// the Enskog collision rates.
    #[arg(long, allow_negative_numbers = true, value_parser = number_in(POSITIVE))]
    pub(crate) s_max: Option<f64>,
    /// Fraction of the collisions run before tallying, in [0, 0.9].
    #[arg(long, default_value_t = 0.2, allow_negative_numbers = true, value_parser = number_in(super::range::WARMUP.allowed))]
    pub(crate) warmup: f64,
    /// Blocks per replica for the error bars, in [2, 10000].
    #[arg(long, default_value_t = 8, value_parser = count_of::<usize>(super::range::BLOCKS))]
    pub(crate) blocks: usize,
    /// Independent replicas, run in parallel one a thread (and the unit of sharding: threads
    /// beyond a shard's replicas would sit idle), in [1, 10000].
    #[arg(long, default_value_t = 1, value_parser = count_of::<usize>(super::range::REPLICAS))]
    pub(crate) replicas: usize,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1, value_parser = count_of::<u64>(crate::args::SEED))]
    pub(crate) seed: u64,
    /// Run only the replicas r ≡ i (mod n), 0 ≤ i < n ≤ replicas; combine with `hcs md merge`.
    #[arg(long, default_value = "0/1")]
    pub(crate) shard: String,
    /// Histogram bins of P(φ), in [1, 100000].
    #[arg(long, default_value_t = 50, value_parser = count_of::<usize>(super::range::HIST_BINS))]
    pub(crate) hist_bins: usize,
    /// Upper end of the histogram, in [1e-100, 1e100] [default: from the theory's ξ* and h].
    #[arg(long, allow_negative_numbers = true, value_parser = number_in(crate::monte_carlo::range::HIST_MAX.allowed))]
    pub(crate) hist_max: Option<f64>,
    /// Refuse a run (or shard) estimated at more events than this in all (collisions and the
    /// cells' face crossings, which dominate at low density), > 0 (5e11: about 35 core-hours at
    /// 4·10⁶ events a second; inf for no limit).
    #[arg(long, default_value_t = MAX_EVENTS, allow_negative_numbers = true, value_parser = number_in(crate::args::MAX_EVENTS))]
    pub(crate) max_events: f64,
    #[command(flatten)]
    pub(crate) budget: Budget,
}

/// The default of `--max-events`: 5·10¹¹ events ([`Config::events_per_collision`] per
/// collision).
const MAX_EVENTS: f64 = 5e11;

/// Events (collisions and face crossings) one core runs in a second, about (N = 4000 at
/// n σ³ = 0.05, docs/performance/md.md; fewer in boxes beyond the caches): the estimate of a
/// run's CPU time.
const EVENTS_PER_CORE_SECOND: f64 = 4e6;

/// The default collisions per replica.
const COLLISIONS: u64 = 2_000_000;

/// Subcommands of `hcs md`.
#[derive(Debug, Clone, Subcommand)]
pub(crate) enum MdCommand {
    /// Combine the JSON outputs of shards of one run exactly.
    Merge(crate::merge::MergeArgs),
}

/// The JSON object printed by `hcs md` and `hcs md merge`, followed by its `"hcs"` object
/// ([`render`]); a merge reads it back as a [`crate::merge::Part`].
#[derive(Debug, Serialize)]
struct Output<T> {
    #[serde(flatten)]
    summary: Summary,
    config: Config,
    shard: Option<String>,
    complete: bool,
    tally: T,
    #[serde(skip_serializing_if = "Option::is_none")]
    mixed_builds: Option<Vec<Provenance>>,
}

/// Bytes held and printed for `blocks` blocks of `config` with `boxes` boxes simulated at once
/// (0 for a merge): each box ([`Config::box_bytes`]), the blocks' sums and their JSON (twice,
/// as the buffer grows), the jackknife's leave-one-out estimates.
fn footprint(config: &Config, blocks: usize, boxes: usize) -> f64 {
    let bins = config.hist_bins() as f64;
    let per_block = bins + 24.0;
    let nb = blocks as f64;
    boxes as f64 * config.box_bytes()
        + 8.0 * 3.0 * nb * per_block
        + 2.0 * (nb * per_block * JSON_F64 + 4.0 * bins * JSON_F64 + 4096.0)
}

/// Runs `hcs md` (or `hcs md merge`) and returns the JSON for stdout.
///
/// # Errors
/// Code 2 and a message naming the flag (or file) for bad input; 128 + the signal's
/// number if a signal cancelled the run (130 for Ctrl-C, 143 for SIGTERM).
pub fn run(args: &MdArgs) -> Result<String, Error> {
    match &args.command {
        Some(MdCommand::Merge(m)) => merge(&m.files, m.allow_mixed_builds, &m.budget),
        None => run_simulation(args),
    }
}

fn run_simulation(args: &MdArgs) -> Result<String, Error> {
    let asked = crate::threads::asked()?;
    let missing = |name: &str| Error::usage(format!("--{name} is missing"));
    let mut spec = Spec::new(
        args.alpha.ok_or_else(|| missing("alpha"))?,
        args.mass_ratio.ok_or_else(|| missing("mass-ratio"))?,
    );
    spec.alpha0 = args.alpha0;
    spec.sigma_ratio = args.sigma_ratio;
    spec.fluid = args.n;
    spec.impurities = args.impurities.unwrap_or(1);
    spec.density = args.density;
    spec.warmup = args.warmup;
    spec.blocks = args.blocks;
    spec.replicas = args.replicas;
    spec.seed = args.seed;
    spec.hist_bins = args.hist_bins;
    spec.hist_max = args.hist_max;
    spec.collisions = args.collisions.unwrap_or(COLLISIONS);
    if args.impurities.is_none() {
        // The default from the run with one impurity, if more of them leave it valid: every
        // refusal then is the one-impurity run's, or names no impurities.
        let most = spec.validate()?.default_impurities();
        let more = Spec {
            impurities: most,
            ..spec
        };
        if more.validate().is_ok() {
            spec = more;
        }
    }
    if let Some(s_max) = args.s_max {
        crate::args::check("s-max", POSITIVE, s_max, |s| s > 0.0)?;
        // Validate the rest first: the rates need a valid config.
        let config = spec.validate()?;
        let per_s = config.collision_rate() / config.nu_c();
        let collisions = (s_max * per_s).ceil();
        let least = least_collisions(&config);
        if collisions > 1e18 || collisions < least as f64 {
            let bound = if collisions > 1e18 {
                "beyond any run".to_string()
            } else {
                too_few(least)
            };
            return Err(Error::usage(format!(
                "--s-max: {} is about {collisions:.1e} collisions, {bound}",
                crate::real::message(s_max)
            )));
        }
        spec.collisions = collisions as u64;
    }
    let config = spec.validate()?;
    let shard: Shard = args
        .shard
        .parse()
        .map_err(|e| Error::usage(format!("--shard: {e}")))?;
    if shard.count() > config.replicas() {
        return Err(Error::usage(format!(
            "--shard: n = {} is more than the replicas ({})",
            shard.count(),
            config.replicas()
        )));
    }
    let replicas = shard.blocks(config.replicas()).count();
    let threads = crate::threads::start(asked, replicas)?;
    let boxes = threads.count();
    args.budget
        .check_threads(
            &format!(
                "--n with {boxes} {} at once, and --replicas × --blocks × --hist-bins,",
                if boxes == 1 { "box" } else { "boxes" }
            ),
            footprint(&config, replicas * config.blocks(), boxes),
            boxes,
        )
        .map_err(Error::usage)?;
    let least = least_collisions(&config);
    if config.collisions() < least {
        return Err(Error::usage(format!(
            "--collisions: {} is {}",
            config.collisions(),
            too_few(least)
        )));
    }
    crate::args::max_events(args.max_events)?;
    let collisions = config.collisions() as f64 * replicas as f64;
    let per_collision = config.events_per_collision();
    let events = collisions * per_collision;
    if events > args.max_events {
        return Err(Error::usage(format!(
            "--max-events: this run is about {events:.1e} events ({collisions:.1e} collisions \
             and {} cell crossings per collision), above --max-events {:e}; lower \
             --collisions, --s-max or --replicas, raise --density, split it with --shard, or \
             raise --max-events",
            crate::real::readout(per_collision - 1.0, "∞"),
            args.max_events
        )));
    }
    crate::progress::warn_if_long(
        &format!("{events:.1e} events ({collisions:.1e} collisions)"),
        events / EVENTS_PER_CORE_SECOND,
    );
    let share = config.energy_fraction_theory();
    if args.impurities.is_none() && share > super::DEFAULT_SHARE {
        crate::term::warning(&format!(
            "one impurity holds about {} % of the fluid's energy by the theory, more than the \
             {} % the default keeps to: a larger --n lowers it",
            percent(share),
            100.0 * super::DEFAULT_SHARE
        ));
    }
    let weight = config.impurity_weight();
    if weight > super::DEFAULT_SHARE {
        crate::term::warning(&format!(
            "an impurity's mass is {} times the whole fluid's (m0/(N m), more than {} %): the \
             fluid recoils from it (the total momentum is zero), so φ̄ is a finite system's (off \
             by about m0/(N m) relative) and the fluid's mean flow enters a2 and ξ*; a larger \
             --n lowers it",
            crate::real::readout(weight, "∞"),
            100.0 * super::DEFAULT_SHARE
        ));
    }
    threads.warn_idle(replicas, "replicas", "--replicas", shard.count());
    let control = Control::new();
    let total = collisions as u64;
    let tally = with_progress(&control, total, || {
        threads.install(|| simulate(&config, shard, &control))
    })?;
    let shard = (shard != Shard::ALL).then(|| shard.to_string());
    Ok(render(&tally, shard, &Provenance::this_build(), None))
}

/// A share as a percentage for a message: one decimal, in exponent form from 10⁴ % on.
fn percent(share: f64) -> String {
    let p = 100.0 * share;
    if p < 1e4 {
        format!("{p:.1}")
    } else {
        format!("{p:.1e}")
    }
}

/// The fewest collisions per replica of `config`: 1000 a block, and enough for one sample of
/// the state a block after the warm-up (samples are about N/2 collisions apart).
fn least_collisions(config: &Config) -> u64 {
    let blocks = config.blocks() as f64;
    let sampled = 0.5 * config.fluid() as f64 * blocks / (1.0 - config.spec().warmup);
    (1000.0 * blocks).max(sampled.ceil()) as u64
}

/// The end of the message for a run shorter than `least` collisions.
fn too_few(least: u64) -> String {
    format!(
        "fewer than the {least} that give each of --blocks 1000 collisions and one sample of the \
         state (every --n/2 collisions) after --warmup"
    )
}

/// Merges the parts in `files` (see [`crate::merge`]); a partial merge prints `"complete":
/// false` and warns which shards are missing.
fn merge(files: &[PathBuf], allow_mixed: bool, budget: &Budget) -> Result<String, Error> {
    let mut blocks = 0;
    let parts = crate::merge::read(
        files,
        allow_mixed,
        budget,
        "hcs md",
        |out: &Part<Summary, Config>, _name| {
            let config = out.tally().config();
            blocks += out.tally().blocks().len();
            budget.check(
                "files: the merged --replicas × --blocks × --hist-bins",
                footprint(config, blocks, 0),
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
    let out = render(&tally, None, &hcs, mixed);
    let per = tally.config().blocks();
    let held: std::collections::BTreeSet<usize> =
        tally.blocks().iter().map(|b| b.index / per).collect();
    let warning = crate::merge::partial_warning(
        "replicas",
        tally.config().replicas(),
        held.len(),
        |r| held.contains(&r),
        &shards,
    );
    if let Some(warning) = warning {
        crate::term::warning(&warning);
    }
    Ok(out)
}

/// The output object for `tally`, its `"hcs"` object `hcs`.
fn render(
    tally: &Tally,
    shard: Option<String>,
    hcs: &Provenance,
    mixed_builds: Option<Vec<Provenance>>,
) -> String {
    let complete = tally.is_complete();
    let summary = tally.summary();
    for warning in [
        summary.not_homogeneous(),
        summary.not_stationary(),
        summary.impurities_not_small(),
    ]
    .into_iter()
    .flatten()
    {
        crate::term::warning(&warning);
    }
    let out = Output {
        summary,
        config: *tally.config(),
        shard: shard.or_else(|| complete.then(|| Shard::ALL.to_string())),
        complete,
        tally,
        mixed_builds,
    };
    crate::provenance::json_with(&out, hcs, Layout::Compact)
}

/// Runs `work` with a progress line on stderr when stderr is a terminal: collisions done, the
/// rate and the time left; Ctrl-C or SIGTERM cancels the run.
fn with_progress<T>(
    control: &Control,
    total: u64,
    work: impl FnOnce() -> Result<T, Cancelled>,
) -> Result<T, Error> {
    let status = |elapsed: Duration| {
        let n = control.collisions() as f64;
        let total = total as f64;
        crate::progress::line(
            elapsed,
            n,
            total,
            &format!("{n:.3e}/{total:.3e} collisions"),
            n,
        )
    };
    crate::progress::cancellable("molecular dynamics", control, status, work)
}
