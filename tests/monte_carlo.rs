//! Validation of the Monte Carlo (src/monte_carlo): exact results, the h → 0 kinetic limits
//! (assets/reference/monte_carlo.json, mpmath), reproducibility, sharding and the CLI contract.
//!
//! Statistical tests are seeded; each tolerance is 4 standard errors of the run's own
//! (jackknife) error bar, and each also checks that the error bar is small enough for the test
//! to mean something. The small-h sweeps are `#[ignore]`: run them with
//! `cargo test --release --test monte_carlo -- --ignored`.

mod common;

use hcs::monte_carlo::cli::{McArgs, run as mc};
use hcs::monte_carlo::{Config, Control, Shard, Spec, Start, Summary, Tally, run, run_tally_block};
use serde::Deserialize;
use serde_json::Value;

/// A row of assets/reference/monte_carlo.json: a quantity and its value as a decimal string.
/// (Rows also name the ξ* or the histogram bin k they belong to; the tests here look them up
/// by quantity.)
#[derive(Deserialize)]
struct Reference {
    quantity: String,
    value: String,
}

/// A reference value from assets/reference/monte_carlo.json.
fn reference(quantity: &str) -> f64 {
    #[derive(Deserialize)]
    struct Table {
        cases: Vec<Reference>,
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/reference/monte_carlo.json"
    );
    let table: Table =
        serde_json::from_str(&std::fs::read_to_string(path).expect(path)).expect(path);
    let row = table
        .cases
        .into_iter()
        .find(|c| c.quantity == quantity)
        .unwrap_or_else(|| panic!("no {quantity} in the table"));
    row.value.parse().expect("a number")
}

/// A run from a Maxwellian start at ⟨c0²⟩ = φ0 (ξ* ≤ 1) or a sharp start |c0|² = φ0 (ξ* > 1,
/// where a Maxwellian's slow particles take long to escape φ ≈ 0).
fn config(xi: f64, h: f64, phi0: f64, particles: u64, s_max: f64, s_relax: f64) -> Config {
    let mut spec = Spec::new(xi, h);
    spec.phi0 = phi0;
    spec.start = if xi > 1.0 {
        Start::Sharp
    } else {
        Start::Maxwellian
    };
    spec.particles = particles;
    spec.s_max = Some(s_max);
    spec.s_relax = Some(s_relax);
    spec.points = 100;
    spec.blocks = 20;
    spec.seed = 20_261_212;
    spec.validate().expect("a valid spec")
}

fn summary(c: &Config) -> Summary {
    run(c, Shard::ALL, &Control::new())
        .expect("not cancelled")
        .summary()
        .expect("two blocks or more")
}

/// |got − want| ≤ 4 err, and err is at most `rel` of |want| (so the test has teeth).
fn within(what: &str, got: f64, err: f64, want: f64, rel: f64) {
    eprintln!(
        "{what}: {got} ± {err} vs {want} ({:+.2} standard errors)",
        (got - want) / err
    );
    assert!(
        err > 0.0 && err <= rel * want.abs(),
        "{what}: error bar {err} too large for {want}"
    );
    assert!(
        (got - want).abs() <= 4.0 * err,
        "{what}: {got} ± {err} vs {want} ({:.1} standard errors)",
        (got - want) / err
    );
}

/// ξ* = 0: φ̄_s = h/(1−h) at any h (equipartition / Martin–Piasecki), the stationary
/// distribution is the Maxwellian (Δφ_s = √(2/3) φ̄_s), and the collision rate per unit s is
/// 3(1+φ̄_s)^½/(8h) = 3/(8h(1−h)^½) (the normalisation of s).
#[test]
fn elastic_bath_equipartition() {
    for h in [0.2, 0.5, 0.8] {
        let phi = h / (1.0 - h);
        let s = summary(&config(0.0, h, 1.0, 1000, 24.0, 8.0));
        within(
            &format!("phi_s at h = {h}"),
            s.phi_mean,
            s.phi_mean_err,
            phi,
            0.02,
        );
        within(
            &format!("width at h = {h}"),
            s.phi_width,
            s.phi_width_err,
            (2.0f64 / 3.0).sqrt() * phi,
            0.03,
        );
        within(
            &format!("rate at h = {h}"),
            s.collision_rate,
            s.collision_rate_err,
            3.0 / (8.0 * h * (1.0 - h).sqrt()),
            0.02,
        );
    }
}

/// The relaxation from φ0 = 3 at ξ* = 0, h = 0.5 ends at h/(1−h) = 1; φ̄(0) is the initial
/// Maxwellian's φ0.
#[test]
fn relaxation_starts_at_phi0_and_ends_at_equipartition() {
    let s = summary(&config(0.0, 0.5, 3.0, 1000, 24.0, 8.0));
    within("phi(0)", s.phi[0], s.phi_err[0], 3.0, 0.05);
    let last = s.phi.len() - 1;
    within("phi(s_max)", s.phi[last], s.phi_err[last], 1.0, 0.05);
    assert!(
        s.phi[5] < s.phi[0] && s.phi[5] > s.phi[last],
        "monotone relaxation"
    );
}

/// Ordered phase, ξ* = 1.5, h = 0.02: ω_D ≈ h ξ*³/(2(ξ*²−1)) ≈ 0.03, so for τ ≤ 0.3 the MSD is
/// ballistic, MSD*(τ) = τ² (4.12) to within ω_D τ/3 ≤ 0.003, below the error bar.
#[test]
fn msd_is_ballistic_at_short_times() {
    let c = config(1.5, 0.02, reference("phi_0s"), 2000, 9.0, 8.0);
    let s = summary(&c);
    for j in 1..=3 {
        let tau = s.lag[j];
        let ratio = s.msd[j] / (tau * tau);
        within(
            &format!("MSD/tau^2 at {tau}"),
            ratio,
            s.msd_err[j] / (tau * tau),
            1.0,
            0.02,
        );
    }
    // The sharp start: every |c0|² = φ0 at s = 0.
    let phi0 = reference("phi_0s");
    assert!((s.phi[0] - phi0).abs() <= 1e-14 * phi0 && s.phi_err[0] <= 1e-14 * phi0);
    // The velocity stays correlated over the window: no D* is reported.
    assert_eq!(s.d_star, None);
}

/// Extreme starts stay finite and end near the stationary state: a subnormal φ0 (where the
/// majorant's reflection 2/|c0|² would overflow) and the largest φ0, from both kinds of start. The
/// end point is loose (a few particles, ±50 %): the test is about no NaN, no hang.
#[test]
fn extreme_starts_stay_finite() {
    for phi0 in [5e-324, 1e-310, hcs::monte_carlo::PHI0_MAX] {
        for start in [Start::Sharp, Start::Maxwellian] {
            let mut spec = Spec::new(0.0, 0.5);
            (spec.phi0, spec.start, spec.particles, spec.blocks) = (phi0, start, 40, 4);
            spec.s_max = Some(20.0);
            let s = summary(&spec.validate().expect("a valid spec"));
            let all = s.phi.iter().chain(&s.phi_err).chain(&s.msd).chain(&s.vacf);
            assert!(
                all.clone().all(|x| x.is_finite()),
                "φ0 = {phi0:e} {start:?}"
            );
            // The elastic bath's equipartition, h/(1 − h) = 1.
            assert!(
                (s.phi_mean - 1.0).abs() < 0.5,
                "φ0 = {phi0:e}: {}",
                s.phi_mean
            );
        }
    }
}

/// The maximum-entropy theory misses the ordered phase: at ξ* = 1.5 and small h the Monte
/// Carlo sits near the kinetic φ_0s ≈ 1.985, far from ξ*² − 1 = 1.25.
#[test]
fn ordered_phase_is_kinetic_not_maximum_entropy() {
    let s = summary(&config(1.5, 0.02, reference("phi_0s"), 4000, 16.0, 8.0));
    eprintln!(
        "xi = 1.5, h = 0.02: phi_s = {} ± {}",
        s.phi_mean, s.phi_mean_err
    );
    assert!(s.phi_mean_err < 0.01, "error bar {}", s.phi_mean_err);
    let kinetic = reference("phi_0s");
    // The table (mpmath, radial quadrature of (a27)) and the model's deterministic limit agree.
    let model = hcs_model::deterministic::phi_0s(1.5);
    assert!(
        (model - kinetic).abs() <= 1e-13 * kinetic,
        "{model} vs {kinetic}"
    );
    let maxent = 1.5f64 * 1.5 - 1.0;
    assert!(
        (s.phi_mean - maxent).abs() > 50.0 * s.phi_mean_err,
        "{}",
        s.phi_mean
    );
    assert!(
        (s.phi_mean - kinetic).abs() < 0.1 * (kinetic - maxent),
        "{}",
        s.phi_mean
    );
}

/// The same seed gives the same bits on 1 and 2 threads.
#[test]
fn reproducible_whatever_the_thread_count() {
    let c = config(1.2, 0.1, 1.0, 200, 4.0, 2.0);
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool")
            .install(|| run(&c, Shard::ALL, &Control::new()).expect("not cancelled"))
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    assert_eq!(one.summary(), two.summary());
    // Block by block (the dashboard's way), folded with merge: the same tally.
    let mut acc = run_tally_block(&c, 0, &Control::new()).expect("not cancelled");
    for b in 1..c.blocks() {
        let part = run_tally_block(&c, b, &Control::new()).expect("not cancelled");
        acc = Tally::merge(vec![acc, part]).expect("same run");
    }
    assert_eq!(acc, one);
}

/// A cancelled run stops with `Cancelled`.
#[test]
fn cancel_stops_the_run() {
    let control = Control::new();
    control.cancel();
    let c = config(1.2, 0.1, 1.0, 200, 4.0, 2.0);
    assert!(run(&c, Shard::ALL, &control).is_err());
    assert_eq!(control.particles_done(), 0);
}

fn parse(args: &[&str]) -> Result<McArgs, clap::Error> {
    common::mc_args(args)
}

/// The message of `hcs mc ARGS`, which must be refused with exit code 2 and one line.
fn refusal(args: &[&str]) -> String {
    let err = mc(&parse(args).expect("parses")).unwrap_err();
    assert_eq!(err.code, 2, "{args:?}");
    assert!(
        !err.message.is_empty() && !err.message.contains('\n'),
        "{args:?}: {}",
        err.message
    );
    err.message
}

const SMALL: [&str; 10] = [
    "--xi",
    "1.2",
    "--h",
    "0.1",
    "--particles",
    "120",
    "--s-max",
    "3",
    "--blocks",
    "6",
];

/// `hcs mc` prints the contract's fields; the shards merged equal the unsharded output exactly.
#[test]
fn cli_output_and_exact_merge() {
    let whole = mc(&parse(&SMALL).expect("parses")).expect("runs");
    let v: Value = serde_json::from_str(&whole).expect("json");
    for key in [
        "phi_mean",
        "phi_mean_err",
        "particles",
        "collisions",
        "phi",
        "s",
        "msd",
        "lag",
    ] {
        assert!(!v[key].is_null(), "missing {key}");
    }
    assert_eq!(v["particles"], 120);
    let dir = std::env::temp_dir().join(format!("hcs-mc-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut files = Vec::new();
    for i in 0..3 {
        let shard = format!("{i}/3");
        let args: Vec<&str> = SMALL.iter().copied().chain(["--shard", &shard]).collect();
        let part = mc(&parse(&args).expect("parses")).expect("runs");
        let path = dir.join(format!("part-{i}.json"));
        std::fs::write(&path, part).expect("write");
        files.push(path.display().to_string());
    }
    let mut merge_args = vec!["merge"];
    merge_args.extend(files.iter().map(String::as_str));
    let merged = mc(&parse(&merge_args).expect("parses")).expect("merges");
    assert_eq!(merged, whole);
    // A part given twice is refused.
    let twice = ["merge", files[0].as_str(), files[0].as_str()];
    assert_eq!(mc(&parse(&twice).expect("parses")).unwrap_err().code, 2);
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// Bad input: exit code 2 and a message that names the parameter.
#[test]
fn cli_bad_input() {
    for (args, name) in [
        (vec!["--xi", "1", "--h", "0"], "h"),
        (vec!["--xi", "-1", "--h", "0.1"], "xi"),
        (vec!["--xi", "1", "--h", "1"], "h"),
        (vec!["--xi", "1", "--h", "0.1", "--phi0", "0"], "phi0"),
        (vec!["--xi", "1", "--h", "0.1", "--phi0", "1e101"], "phi0"),
        (
            vec!["--xi", "1", "--h", "0.1", "--particles", "3"],
            "particles",
        ),
        (vec!["--xi", "1", "--h", "0.1", "--s-max", "nan"], "s-max"),
        (vec!["--xi", "1", "--h", "0.1", "--shard", "3/2"], "shard"),
        (vec!["--xi", "1", "--h", "0.1", "--shard", "0/20"], "shard"),
        // Work estimates above --max-events (1e12 by default): tiny h, a huge N, a long run;
        // each would run for years.
        (vec!["--xi", "1.5", "--h", "1e-300"], "max-events"),
        (
            vec![
                "--xi",
                "1.5",
                "--h",
                "0.1",
                "--particles",
                "18446744073709551615",
            ],
            "max-events",
        ),
        (
            vec!["--xi", "1.5", "--h", "0.1", "--s-max", "1e308"],
            "max-events",
        ),
        (
            vec!["--xi", "1.5", "--h", "0.01", "--max-events", "1e3"],
            "max-events",
        ),
        (
            vec!["--xi", "1", "--h", "0.1", "--max-events", "0"],
            "max-events",
        ),
        (
            vec!["--xi", "1", "--h", "0.1", "--max-events", "nan"],
            "max-events",
        ),
    ] {
        let message = refusal(&args);
        assert!(
            message.starts_with(&format!("--{name}")),
            "{args:?}: {message}"
        );
    }
    // Missing or unparsable values are clap's usage errors, also exit code 2.
    for args in [vec!["--xi", "1"], vec!["--xi", "x", "--h", "0.1"]] {
        assert_eq!(
            parse(&args).expect_err("refused").exit_code(),
            2,
            "{args:?}"
        );
    }
    let missing = mc(&parse(&["merge", "/nonexistent/part.json"]).expect("parses")).unwrap_err();
    assert_eq!(missing.code, 2);
    assert!(missing.message.starts_with("files"));
}

/// The Monte Carlo's messages give its own range of h, (0, 1), and counts as the user wrote them.
#[test]
fn cli_bad_input_messages() {
    for (args, says) in [
        (
            vec!["--xi", "1.5", "--h", "1"],
            "--h must be a finite number in (0, 1) for the Monte Carlo, got 1",
        ),
        (
            vec!["--xi", "1.5", "--h", "-1"],
            "(0, 1) for the Monte Carlo",
        ),
        (
            vec!["--xi", "1.5", "--h", "NaN"],
            "(0, 1) for the Monte Carlo",
        ),
        (
            vec![
                "--xi",
                "1.5",
                "--h",
                "0.1",
                "--points",
                "18446744073709551615",
            ],
            "--points must be an integer in [2, 100000], got 18446744073709551615",
        ),
        (
            vec![
                "--xi",
                "1.5",
                "--h",
                "0.1",
                "--hist-bins",
                "18446744073709551615",
            ],
            "--hist-bins must be an integer in [1, 100000], got 18446744073709551615",
        ),
        (
            vec![
                "--xi",
                "1.5",
                "--h",
                "0.1",
                "--particles",
                "18446744073709551615",
                "--blocks",
                "0",
            ],
            "--blocks must be an integer in [2, 10000], got 0",
        ),
        // Outputs that would be null (a zero window, zero-width bins) or lose the histogram's
        // mass (densities underflowing to 0) are refused.
        (
            vec!["--xi", "1.5", "--h", "0.1", "--s-max", "5e-324"],
            "--s-max must be a finite number ≥ 1e-6, got 5e-324",
        ),
        (
            vec!["--xi", "1.5", "--h", "0.1", "--hist-max", "5e-324"],
            "--hist-max must be a finite number in [1e-100, 1e100], got 5e-324",
        ),
        (
            vec!["--xi", "1.5", "--h", "0.1", "--hist-max", "1e308"],
            "--hist-max must be a finite number in [1e-100, 1e100], got 1e308",
        ),
    ] {
        let message = refusal(&args);
        assert!(message.contains(says), "{args:?}: {message}");
    }
}

/// At the ends of the accepted ranges of --s-max and --hist-max every number is finite and the
/// histogram keeps all the mass: Σ density · width + overflow = 1.
#[test]
fn extreme_run_length_and_histogram_stay_finite() {
    for extra in [
        ["--s-max", "1e-6"],
        ["--hist-max", "1e-100"],
        ["--hist-max", "1e100"],
    ] {
        let small = [
            "--xi",
            "1.2",
            "--h",
            "0.1",
            "--particles",
            "120",
            "--blocks",
            "6",
        ];
        let args: Vec<&str> = small.into_iter().chain(extra).collect();
        let v: Value =
            serde_json::from_str(&mc(&parse(&args).expect("parses")).expect("runs")).expect("json");
        assert!(v["collision_rate"].is_f64(), "{extra:?}");
        let density = v["hist_density"].as_array().expect("histogram");
        assert!(density.iter().all(Value::is_f64), "{extra:?}");
        let width = v["hist_bin_width"].as_f64().unwrap();
        let mass = density.iter().map(|d| d.as_f64().unwrap()).sum::<f64>() * width
            + v["hist_overflow"].as_f64().unwrap();
        assert!((mass - 1.0).abs() < 1e-12, "{extra:?}: mass {mass}");
    }
}

/// The `n` shards of the `SMALL` run written to part-i.json in a fresh temporary directory
/// (named by `tag`): the directory and the files' paths.
fn shard_files(tag: &str, n: usize) -> (std::path::PathBuf, Vec<String>) {
    let dir = std::env::temp_dir().join(format!("hcs-mc-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let files = (0..n)
        .map(|i| {
            let shard = format!("{i}/{n}");
            let args: Vec<&str> = SMALL.iter().copied().chain(["--shard", &shard]).collect();
            let path = dir.join(format!("part-{i}.json"));
            std::fs::write(&path, mc(&parse(&args).expect("parses")).expect("runs"))
                .expect("write");
            path.display().to_string()
        })
        .collect();
    (dir, files)
}

/// A merge that lacks shards still prints the object (`"complete": false`, exit code 0) but
/// warns on stderr which shards are missing; a complete merge is silent.
#[test]
fn partial_merge_warns_naming_the_missing_shards() {
    let (dir, files) = shard_files("partial", 3);
    let merge = |parts: &[&String]| {
        let out = common::hcs(
            &[
                &["mc", "merge"][..],
                &parts.iter().map(|f| f.as_str()).collect::<Vec<_>>(),
            ]
            .concat(),
        );
        assert_eq!(out.status.code(), Some(0));
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        (
            v["complete"].clone(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (complete, stderr) = merge(&[&files[0]]);
    assert_eq!(complete, false);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("warning: partial merge: shards 1/3, 2/3 are missing"),
        "{stderr}"
    );
    assert!(stderr.contains("2 of 6 blocks"), "{stderr}");
    let (_, stderr) = merge(&[&files[0], &files[1]]);
    assert!(
        stderr.starts_with("warning: partial merge: shard 2/3 is missing;"),
        "{stderr}"
    );
    let (complete, stderr) = merge(&[&files[2], &files[0], &files[1]]);
    assert_eq!(complete, true);
    assert!(stderr.is_empty(), "{stderr}");
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// Merge refuses a part whose sums give non-finite estimates (edited by hand: a block's φ sum
/// of 1e308 squared overflows), naming the file, rather than printing null.
#[test]
fn merge_refuses_a_part_with_non_finite_estimates() {
    let (dir, files) = shard_files("edited", 2);
    let text = std::fs::read_to_string(&files[1]).expect("read");
    let mut v: Value = serde_json::from_str(&text).expect("json");
    v["tally"]["blocks"][0]["phi"][3] = Value::from(1e308);
    std::fs::write(&files[1], v.to_string()).expect("write");
    let stderr = common::usage_error(&["mc", "merge", &files[0], &files[1]]);
    assert!(
        stderr.contains("part-1.json") && stderr.contains("non-finite"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// Merge refuses a part that is not what a run writes, by the bad-input contract, naming the
/// file and what is wrong, before any estimate is computed from it (a block's array shortened
/// once panicked in the estimates): each array of a block shortened, emptied and lengthened, a
/// count that the others contradict, sums in range that the others rule out (a Σφ² below
/// (Σφ)²/n, a histogram whose bins cannot hold its Σφ, a velocity correlation beyond
/// Cauchy–Schwarz, φ's autocorrelation at 0 other than Σφ² or above it at a lag), a string
/// where a number goes, blocks out of order, repeated or of another shard, and a config or
/// "complete" that its tally belies.
#[test]
fn merge_refuses_a_malformed_part_naming_the_file_and_the_fault() {
    let (dir, files) = shard_files("malformed", 2);
    let mut edits = common::Edits::of(&files[1]);
    for field in ["phi", "vacf", "phi_acf", "msd", "hist"] {
        let pointer = format!("/tally/blocks/0/{field}");
        let values = edits.at(&pointer).as_array().expect("an array").clone();
        let n = values.len();
        let says =
            |len: usize| format!("block 1's {field} has {len} values, its config asks for {n}");
        edits.edit(
            &pointer,
            Value::from(values[..n - 1].to_vec()),
            &says(n - 1),
        );
        edits.edit(&pointer, Value::from(Vec::<Value>::new()), &says(0));
        let mut longer = values.clone();
        longer.push(values[0].clone());
        edits.edit(&pointer, Value::from(longer), &says(n + 1));
    }
    let particles = edits
        .at("/tally/blocks/0/particles")
        .as_u64()
        .expect("a count");
    edits.block(
        "particles",
        Value::from(particles + 1),
        &format!(
            "block 1 sums {} particles, its config puts {particles} in it",
            particles + 1
        ),
    );
    let overflow = edits
        .at("/tally/blocks/0/hist_overflow")
        .as_u64()
        .expect("a count");
    edits.block(
        "hist_overflow",
        Value::from(overflow + 1),
        "block 1's hist and hist_overflow count",
    );
    edits.block(
        "collisions",
        Value::from(0),
        "block 1 has more stationary_collisions",
    );
    edits.block("candidates", Value::from(0), "block 1 has more collisions");
    edits.block(
        "phi/0",
        Value::from(-1.0),
        "block 1's phi[0] is -1, below 0",
    );
    edits.block(
        "particles",
        Value::from("7"),
        "not an `hcs mc` output: invalid type: string",
    );
    edits.block(
        "phi/3",
        Value::from("x"),
        "not an `hcs mc` output: invalid type: string",
    );
    edits.block(
        "phi_sq",
        Value::Null,
        "not an `hcs mc` output: invalid type: null",
    );
    // In range, but fewer than its φ's allow (Cauchy–Schwarz).
    edits.block(
        "phi_sq",
        Value::from(0.0),
        "block 1's phi_sq is 0, below the (Σφ)²/n",
    );
    // Sums each in range and the counts right, but mutually absurd.
    let relax = edits.count("/tally/config/relax") as usize;
    let bins = edits
        .at("/tally/blocks/0/hist")
        .as_array()
        .expect("an array")
        .len();
    let hist: Vec<u64> = (0..bins)
        .map(|i| edits.count(&format!("/tally/blocks/0/hist/{i}")))
        .collect();
    // Every sample moved to the last bin: the same count, but far more than the block's Σφ.
    let mut top = vec![0; hist.len()];
    top[hist.len() - 1] = hist.iter().sum::<u64>();
    edits.block(
        "hist",
        Value::from(top),
        &format!("block 1's phi[{relax}..] sums to"),
    );
    let (at_relax, next) = (
        edits.number(&format!("/tally/blocks/0/phi/{relax}")),
        edits.number(&format!("/tally/blocks/0/phi/{}", relax + 1)),
    );
    assert!(at_relax > 0.0 && next > 0.0);
    edits.block(
        "vacf/1",
        Value::from(at_relax + next),
        "block 1's vacf[1] is",
    );
    edits.block(
        "vacf/1",
        Value::from(-(at_relax + next)),
        "block 1's vacf[1] is -",
    );
    let phi_sq = edits.number("/tally/blocks/0/phi_sq");
    edits.block(
        "phi_acf/0",
        Value::from(2.0 * phi_sq),
        "block 1's phi_acf[0] is",
    );
    assert!(
        edits
            .at("/tally/blocks/0/phi_acf")
            .as_array()
            .expect("an array")
            .len()
            > 1
    );
    edits.block(
        "phi_acf/1",
        Value::from(2.0 * edits.number("/tally/blocks/0/phi_acf/0")),
        "block 1's phi_acf[1] is",
    );
    edits.block(
        "index",
        Value::from(99),
        "block 99 is beyond its run's 6 blocks",
    );
    edits.block(
        "index",
        Value::from(0),
        "it says shard 1/2, which runs blocks 1, 3, 5, but it holds 0, 3, 5",
    );
    let blocks = edits
        .at("/tally/blocks")
        .as_array()
        .expect("blocks")
        .clone();
    let reversed: Vec<Value> = blocks.iter().rev().cloned().collect();
    edits.edit(
        "/tally/blocks",
        Value::from(reversed),
        "its blocks are not in index order (3 after 5)",
    );
    let repeated: Vec<Value> = [&blocks[..1], &blocks[..]].concat();
    edits.edit(
        "/tally/blocks",
        Value::from(repeated),
        "block 1 appears twice",
    );
    edits.edit(
        "/tally/blocks",
        Value::from(blocks[1..].to_vec()),
        "it says shard 1/2, which runs blocks 1, 3, 5, but it holds 3, 5",
    );
    edits.edit("/shard", Value::from("1/x"), "its shard \"1/x\" is not i/n");
    edits.edit(
        "/shard",
        Value::from("0/2"),
        "it says shard 0/2, which runs blocks 0, 2, 4, but it holds 1, 3, 5",
    );
    edits.edit(
        "/config/seed",
        Value::from(8),
        "its config and its tally's differ: seed 8 against 1",
    );
    edits.edit(
        "/tally/config/seed",
        Value::from(8),
        "its config and its tally's differ: seed 1 against 8",
    );
    edits.edit(
        "/config/h",
        Value::from(2.0),
        "its config and its tally's differ: h 2.0 against 0.1",
    );
    edits.edit(
        "/tally/config/xi",
        Value::from(-1.0),
        "invalid config: xi must be",
    );
    edits.edit(
        "/complete",
        Value::from(true),
        "it says \"complete\": true, but it holds 3 of its run's 6 blocks",
    );
    edits.assert_refused("mc", &files[0], &dir);
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// Merge refuses parts of different runs.
#[test]
fn merge_refuses_other_runs() {
    let a = run(
        &config(1.2, 0.1, 1.0, 40, 1.0, 0.5),
        Shard::new(0, 2).unwrap(),
        &Control::new(),
    );
    let b = run(
        &config(1.3, 0.1, 1.0, 40, 1.0, 0.5),
        Shard::new(1, 2).unwrap(),
        &Control::new(),
    );
    assert!(Tally::merge(vec![a.unwrap(), b.unwrap()]).is_err());
}

/// Stationary φ̄_s at h and h/2, extrapolated linearly to h → 0: 2φ(h/2) − φ(h), with its error.
fn extrapolated(
    xi: f64,
    h: f64,
    scale: impl Fn(f64) -> f64,
    particles: u64,
    s_max: f64,
    phi0: f64,
) -> (f64, f64) {
    let at = |h: f64| {
        let s = summary(&config(xi, h, phi0, particles, s_max, 0.4 * s_max));
        eprintln!(
            "xi = {xi}, h = {h}: phi_s = {} ± {}",
            s.phi_mean, s.phi_mean_err
        );
        (s.phi_mean / scale(h), s.phi_mean_err / scale(h))
    };
    let (y1, e1) = at(h);
    let (y2, e2) = at(0.5 * h);
    (2.0 * y2 - y1, (4.0 * e2 * e2 + e1 * e1).sqrt())
}

/// Normal phase ξ* = 0.5: φ̄_s/h → n1*(0)/(1−ξ*) = 2 (3.12).
#[test]
#[ignore]
fn small_h_normal_phase() {
    let (y, e) = extrapolated(0.5, 0.02, |h| h, 20_000, 30.0, 0.02);
    eprintln!("normal: phi_s/h -> {y} ± {e}");
    within(
        "normal phase phi_s/h",
        y,
        e,
        reference("phi_s_over_h"),
        0.02,
    );
}

/// Critical point ξ* = 1: φ̄_s/√h → √λ1 (n7); the correction is O(√h), so the extrapolation is
/// linear in √h: with h and h/4.
#[test]
#[ignore]
fn small_h_critical_point() {
    let at = |h: f64| {
        let s = summary(&config(
            1.0,
            h,
            1.5 * h.sqrt(),
            4000,
            12.0 / h.sqrt(),
            4.0 / h.sqrt(),
        ));
        eprintln!(
            "critical h = {h}: phi_s = {} ± {}",
            s.phi_mean, s.phi_mean_err
        );
        (s.phi_mean / h.sqrt(), s.phi_mean_err / h.sqrt())
    };
    let (y1, e1) = at(0.01);
    let (y2, e2) = at(0.0025);
    let (y, e) = (2.0 * y2 - y1, (4.0 * e2 * e2 + e1 * e1).sqrt());
    eprintln!("critical: phi_s/sqrt(h) -> {y} ± {e}");
    within(
        "critical phi_s/sqrt(h)",
        y,
        e,
        reference("phi_s_over_sqrt_h"),
        0.03,
    );
}

/// Ordered phase ξ* = 1.5: φ̄_s → φ_0s ≈ 1.985 (3.10), not the maximum-entropy 1.25.
#[test]
#[ignore]
fn small_h_ordered_phase() {
    let (y, e) = extrapolated(1.5, 0.02, |_| 1.0, 10_000, 24.0, reference("phi_0s"));
    eprintln!("ordered: phi_s -> {y} ± {e}");
    within("ordered phase phi_s", y, e, reference("phi_0s"), 0.01);
}

/// Merge errors name the files and what is wrong: a file given twice, a block in two parts,
/// and parts of different runs, with the settings that differ.
#[test]
fn merge_errors_name_the_files() {
    let (dir, files) = shard_files("names", 2);
    let other = dir.join("other.json");
    let args: Vec<&str> = SMALL
        .iter()
        .copied()
        .chain(["--seed", "99", "--shard", "1/2"])
        .collect();
    std::fs::write(&other, mc(&parse(&args).expect("parses")).expect("runs")).expect("write");
    common::assert_merge_names(
        "mc",
        [&files[1], &files[0], &other.display().to_string()],
        &dir,
        "block 0",
        "seed 1 against 99",
    );
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// `hcs` under `ulimit -v` (KiB), with RAYON_NUM_THREADS=2 so the per-thread buffers are known.
fn under_ulimit(kib: u64, args: &[&str]) -> std::process::Output {
    let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
    let script = format!(
        "ulimit -v {kib}; exec '{}' {} > /dev/null",
        env!("CARGO_BIN_EXE_hcs"),
        quoted.join(" ")
    );
    std::process::Command::new("sh")
        .args(["-c", &script])
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .expect("sh runs")
}

/// What the program itself needs besides the data its sizes make, in bytes: the allowance on
/// top of --max-memory for the ulimit tests. 40 MB for code, libraries and stacks, and 64 MiB
/// of address space that glibc reserves for each worker thread's malloc arena (2 threads
/// here); `ulimit -v` counts reserved address space, not memory used.
const OWN: u64 = 40_000_000 + 2 * (64 << 20);

/// Runs `args` at --max-memory 100M under `ulimit -v` of 100 MB + [`OWN`] and asserts it ends
/// normally.
fn runs_under_matching_ulimit(mut args: Vec<String>) {
    args.extend(["--max-memory".into(), "100M".into()]);
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = under_ulimit((100_000_000 + OWN) / 1024, &a);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{a:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The largest `--{flag}` (by bisection on [lo, hi]) for which `args(n)` is accepted at
/// `--max-memory 100M`; the refusal above it is the one-line usage error naming
/// --max-memory.
fn largest_accepted(lo: usize, hi: usize, args: impl Fn(usize) -> Vec<String>) -> usize {
    let refused = |n: usize| {
        let a = args(n);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hcs"))
            .args(&a)
            .args(["--max-memory", "100M"])
            .env("RAYON_NUM_THREADS", "2")
            .stdout(std::process::Stdio::null())
            .output()
            .expect("runs");
        match out.status.code() {
            Some(2) if String::from_utf8_lossy(&out.stderr).contains("--max-memory") => true,
            Some(0) => false,
            c => panic!("{a:?}: {c:?} {}", String::from_utf8_lossy(&out.stderr)),
        }
    };
    let (mut lo, mut hi) = (lo, hi);
    assert!(!refused(lo) && refused(hi));
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if refused(mid) { hi = mid } else { lo = mid }
    }
    lo
}

/// A run of ~10⁴ × 10⁵ × 10⁵ tallies (a size a user may ask for) is refused by its sizes; the largest run accepted
/// at --max-memory 100M runs to the end under a matching `ulimit -v`.
#[test]
fn mc_memory_is_bounded_before_the_run() {
    let stderr = common::usage_error(&[
        "mc",
        "--xi",
        "1.5",
        "--h",
        "0.5",
        "--particles",
        "10000",
        "--blocks",
        "10000",
        "--points",
        "100000",
        "--hist-bins",
        "100000",
        "--s-max",
        "1e-6",
    ]);
    assert!(
        stderr.contains("--blocks × (--points + --hist-bins)")
            && stderr.contains("GB; the limit is 2.0 GB (--max-memory)"),
        "{stderr}"
    );
    let args = |blocks: usize| -> Vec<String> {
        let b = blocks.to_string();
        [
            "mc",
            "--xi",
            "1.5",
            "--h",
            "0.5",
            "--particles",
            &b,
            "--blocks",
            &b,
            "--points",
            "4000",
            "--hist-bins",
            "20000",
            "--s-max",
            "1e-6",
        ]
        .map(String::from)
        .to_vec()
    };
    let blocks = largest_accepted(2, 400, args);
    runs_under_matching_ulimit(args(blocks));
}

/// `hcs critical` holds |δ| × |x| points: 6000 × 3000 is refused by its sizes, and the largest
/// list accepted at --max-memory 100M runs under a matching `ulimit -v`.
#[test]
fn critical_memory_is_bounded_before_the_run() {
    let list = |n: usize, step: f64| -> String {
        (0..n)
            .map(|i| (i as f64 * step).to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let stderr = common::usage_error(&[
        "critical",
        "--delta",
        &list(6000, 0.001),
        "--x",
        &list(3000, 0.001),
    ]);
    assert!(
        stderr.starts_with("error: --delta × --x needs ~3.9 GB"),
        "{stderr}"
    );
    let x = list(1000, 0.003);
    let args = |n: usize| -> Vec<String> {
        vec![
            "critical".into(),
            "--delta".into(),
            list(n, 0.01),
            "--x".into(),
            x.clone(),
        ]
    };
    let n = largest_accepted(1, 2000, args);
    runs_under_matching_ulimit(args(n));
}

/// `mc merge` reads only regular files, within the budget: /dev/zero, a FIFO, a directory and
/// a file larger than --max-memory are refused by name, at once.
#[test]
fn merge_reads_only_regular_files_within_the_budget() {
    let (dir, files) = shard_files("special", 2);
    let stderr = common::usage_error(&["mc", "merge", &files[0], "/dev/zero"]);
    assert!(
        stderr.contains("/dev/zero: a device, not a regular file"),
        "{stderr}"
    );
    let d = dir.display().to_string();
    let stderr = common::usage_error(&["mc", "merge", &d]);
    assert!(stderr.contains("a directory"), "{stderr}");
    let fifo = dir.join("fifo.json");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let stderr = common::usage_error(&["mc", "merge", &fifo.display().to_string()]);
        assert!(stderr.contains("a FIFO"), "{stderr}");
    } else {
        eprintln!("skipped the FIFO: mkfifo failed");
    }
    let stderr = common::usage_error(&["mc", "merge", &files[0], &files[1], "--max-memory", "10k"]);
    assert!(
        stderr.contains("part-0.json: larger than 10 kB"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// A shard gives no stationarity verdict (`"stationary": null`) and no warning: its few blocks'
/// jackknife error is too uncertain for the test (here 2 blocks of shard 3/4 drifted by 4.7 of
/// their own standard errors, a false alarm in a Slurm array's logs); the merge, over all
/// blocks, judges, and equals the unsharded run byte for byte.
#[test]
fn a_shard_leaves_the_stationarity_verdict_to_the_merge() {
    let run = [
        "--xi",
        "1.2",
        "--h",
        "0.05",
        "--particles",
        "1000",
        "--blocks",
        "8",
    ];
    let args = |extra: &[&str]| -> Vec<String> {
        ["mc"]
            .iter()
            .chain(&run)
            .chain(&["--seed", "5"])
            .chain(extra)
            .map(ToString::to_string)
            .collect()
    };
    let hcs = |args: &[String]| {
        let out = common::hcs(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(out.status.code(), Some(0));
        (
            out.stdout,
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let dir = std::env::temp_dir().join(format!("hcs-mc-verdict-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut files = Vec::new();
    for i in 0..4 {
        let (part, stderr) = hcs(&args(&["--shard", &format!("{i}/4")]));
        assert!(stderr.is_empty(), "shard {i}/4: {stderr}");
        let v: Value = serde_json::from_slice(&part).expect("json");
        assert_eq!(v["stationary"], Value::Null, "shard {i}/4");
        assert!(
            v["drift"].is_f64() && v["drift_err"].is_f64(),
            "shard {i}/4"
        );
        let path = dir.join(format!("part-{i}.json"));
        std::fs::write(&path, part).expect("write");
        files.push(path.display().to_string());
    }
    let (whole, stderr) = hcs(&args(&[]));
    assert!(stderr.is_empty(), "{stderr}");
    let v: Value = serde_json::from_slice(&whole).expect("json");
    assert_eq!(v["stationary"], true);
    let merge: Vec<String> = ["mc".to_string(), "merge".to_string()]
        .into_iter()
        .chain(files)
        .collect();
    let (merged, stderr) = hcs(&merge);
    assert!(stderr.is_empty(), "{stderr}");
    assert_eq!(merged, whole);
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

#[test]
fn every_number_and_count_flag_says_its_range_for_a_bad_text_as_for_a_value_out_of_it() {
    common::assert_ranges(&["mc", "--xi", "1", "--h", "0.1"], &common::MC_RUN_FLAGS);
    common::assert_one_range(&["mc", "--h", "0.1"], "--xi", &["x"], Some("-1"));
    common::assert_one_range(&["mc", "--xi", "1"], "--h", &["x"], Some("0"));
}

/// Under `ulimit -v 500000` (500000 kB, below the 2 GB default of --max-memory) a run estimated
/// at 703 MB is refused by its estimate, naming the limit that set the budget, instead of ending
/// in the allocator's abort (exit status 134); a run within the budget runs.
#[test]
fn the_default_budget_follows_ulimit_v() {
    let run = |sizes: &str| {
        let args: Vec<String> = format!("mc --xi 1 --h 0.5 --particles 1000 {sizes}")
            .split(' ')
            .map(str::to_owned)
            .collect();
        under_ulimit(
            500_000,
            &args.iter().map(String::as_str).collect::<Vec<_>>(),
        )
    };
    let out = run("--blocks 200 --points 20000");
    let stderr = String::from_utf8_lossy(&out.stderr);
    if stderr.contains("ulimit") && !stderr.contains("ulimit -v 500000 kB") {
        eprintln!("skipped: sh cannot set ulimit -v here: {stderr}");
        return;
    }
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.starts_with(
            "error: --max-memory: --blocks × (--points + --hist-bins), with --points × 2 \
             threads, needs ~703 MB; the budget is 300 MB (from ulimit -v 500000 kB"
        ),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let out = run("--blocks 4");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
