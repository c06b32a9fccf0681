//! Validation of the molecular dynamics (src/md): the CLI contract, exact merges, seeded
//! reproducibility, and the physics (equipartition, the fluid's a2, the impurity against the
//! Monte Carlo).
//!
//! Statistical tests are seeded; each tolerance is 4 standard errors of the run's own
//! (jackknife) error bar, and each also checks that the error bar is small enough for the test to
//! mean something. The heavy runs are `#[ignore]`: `cargo test --release --test md -- --ignored
//! --nocapture` (they print the numbers quoted in the README).

mod common;

use clap::Parser;
use hcs::cli::{Cli, Command};
use hcs::md::cli::{MdArgs, run as md};
use hcs::md::{Config, Control, Spec, Summary, run};
use hcs::shard::Shard;
use serde_json::Value;

fn parse(args: &[&str]) -> MdArgs {
    let cli = Cli::try_parse_from(["hcs", "md"].iter().chain(args)).expect("parses");
    let Some(Command::Md(a)) = cli.command else {
        panic!("not md")
    };
    a
}

/// A small, quick run: N = 200 dilute spheres, 4 impurities, 4·10⁴ collisions.
const SMALL: [&str; 14] = [
    "--alpha",
    "0.9",
    "--mass-ratio",
    "4",
    "--n",
    "200",
    "--impurities",
    "4",
    "--collisions",
    "4e4",
    "--blocks",
    "4",
    "--density",
    "0.1",
];

#[test]
fn bad_input_names_the_flag() {
    let base = ["md", "--alpha", "0.9", "--mass-ratio", "4"];
    for (extra, flag) in [
        (vec!["--alpha", "1.5"], "alpha"),
        (vec!["--alpha0", "-0.1"], "alpha0"),
        (vec!["--mass-ratio", "0"], "mass-ratio"),
        (vec!["--sigma-ratio", "1e3"], "sigma-ratio"),
        (vec!["--density", "1.5"], "density"),
        (vec!["--density", "0"], "density"),
        // 4040 spheres need an fcc lattice of 11³ cells, 5324 sites: at most n σ³ = 1.0625.
        (
            vec!["--density", "1.0626"],
            "--density: 1.0626 is above 1.0625, the densest",
        ),
        (
            vec!["--density", "1", "--sigma-ratio", "5", "--impurities", "10"],
            "--density: 1 is above 0.8",
        ),
        // 2000 impurities of 5σ pass through each other: with the fluid, beyond close packing.
        (
            vec![
                "--impurities",
                "2000",
                "--sigma-ratio",
                "5",
                "--density",
                "0.0303",
            ],
            "--impurities: 2000 impurities of --sigma-ratio 5",
        ),
        // Cells at least σ̄ = 5.5σ wide: a box of 3 of them needs N ≥ 0.9 · 16.5³.
        (
            vec!["--sigma-ratio", "10", "--density", "0.9"],
            "--n: 4000 at --density 0.9 is a box of side 16.4414σ, less than 3 cells of 5.5000σ",
        ),
        (vec!["--n", "10"], "n"),
        (vec!["--impurities", "0"], "impurities"),
        (vec!["--impurities", "2001"], "impurities"),
        (vec!["--collisions", "100"], "collisions"),
        (vec!["--collisions", "1.5e3"], "collisions"),
        (vec!["--collisions", "2.5"], "collisions"),
        (vec!["--s-max", "-1"], "s-max"),
        (vec!["--s-max", "1", "--collisions", "1e5"], "collisions"),
        (vec!["--warmup", "0.95"], "warmup"),
        (vec!["--blocks", "1"], "blocks"),
        (vec!["--replicas", "0"], "replicas"),
        (vec!["--shard", "2/1"], "shard"),
        (vec!["--shard", "0/3"], "shard"),
        (vec!["--max-events", "1e3"], "max-events"),
        // Crossings of the cells, ∝ n^(−2/3) a collision, count as events.
        (
            vec!["--density", "1e-12"],
            "--max-events: this run is about",
        ),
        (vec!["--max-events", "0"], "max-events"),
        (vec!["--max-events", "-1e300"], "got -1e300"),
        (vec!["--s-max", "1e300"], "--s-max: 1e300 is about"),
        (vec!["--s-max", "1e-3"], "--s-max: 0.001 is about"),
        // Blocks of 4·10⁴ collisions, a sample every 10⁵.
        (
            vec!["--n", "2e5", "--collisions", "4e5"],
            "--collisions: 400000 is fewer",
        ),
        (vec!["--n", "2e5", "--s-max", "1"], "--s-max: 1 is about"),
        (vec!["--max-memory", "1k"], "max-memory"),
        (vec!["--n", "1e8", "--max-memory", "1G"], "max-memory"),
    ] {
        let args: Vec<&str> = base.iter().copied().chain(extra).collect();
        common::assert_usage_error(&args, flag);
    }
}

#[test]
fn every_count_flag_takes_exact_exponent_notation() {
    let a = parse(&[
        "--alpha",
        "1",
        "--mass-ratio",
        "2",
        "--collisions",
        "2e7",
        "--n",
        "1.5e3",
    ]);
    assert_eq!((a.collisions, a.n), (Some(20_000_000), 1500));
    let cli = Cli::try_parse_from(["hcs", "mc", "--xi", "1", "--h", "0.1", "--particles", "1e4"])
        .expect("hcs mc --particles 1e4 parses");
    let Some(Command::Mc(mc)) = cli.command else {
        panic!("not mc")
    };
    assert_eq!(mc.run.particles, 10_000);
}

#[test]
fn output_fields_reproducibility_and_exact_merge() {
    let mut args = SMALL.to_vec();
    args.extend(["--replicas", "3", "--seed", "7"]);
    let whole = md(&parse(&args)).expect("runs");
    let v: Value = serde_json::from_str(&whole).expect("json");
    for key in [
        "phi_mean",
        "phi_mean_err",
        "xi_measured",
        "xi_theory",
        "h",
        "a2",
        "a2_err",
        "homogeneous",
        "energy_fraction",
        "collisions",
        "config",
        "tally",
        "hcs",
    ] {
        assert!(!v[key].is_null(), "missing {key}: {whole:.300}");
    }
    assert_eq!(v["complete"], true);
    assert_eq!(v["h"], 0.2);
    // Same seed, same bytes; another seed, other numbers.
    assert_eq!(md(&parse(&args)).expect("runs"), whole);
    let mut other = args.clone();
    *other.last_mut().expect("seed") = "8";
    assert_ne!(md(&parse(&other)).expect("runs"), whole);

    let dir = std::env::temp_dir().join(format!("hcs-md-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut files = Vec::new();
    for i in 0..3 {
        let shard = format!("{i}/3");
        let mut a = args.clone();
        a.extend(["--shard", &shard]);
        let part = md(&parse(&a)).expect("runs");
        let path = dir.join(format!("part-{i}.json"));
        std::fs::write(&path, part).expect("write");
        files.push(path.display().to_string());
    }
    let mut merge = vec!["merge"];
    merge.extend(files.iter().map(String::as_str));
    assert_eq!(md(&parse(&merge)).expect("merges"), whole);
    // A part from a build before the stationarity check (no drift, drift_err, stationary)
    // merges the same: the summary is recomputed from the blocks.
    let mut old: Value =
        serde_json::from_str(&std::fs::read_to_string(&files[0]).expect("read")).expect("json");
    for key in ["drift", "drift_err", "stationary"] {
        old.as_object_mut().expect("object").remove(key).expect(key);
    }
    std::fs::write(&files[0], old.to_string()).expect("write");
    assert_eq!(md(&parse(&merge)).expect("merges"), whole);
    // A part twice is refused; two of three parts merge, incomplete.
    let twice = ["merge", files[0].as_str(), files[0].as_str()];
    assert_eq!(md(&parse(&twice)).unwrap_err().code, 2);
    let partial: Value =
        serde_json::from_str(&md(&parse(&["merge", &files[0], &files[2]])).expect("merges"))
            .expect("json");
    assert_eq!(partial["complete"], false);
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// The 3 shards of the `SMALL` run of 3 replicas (seed 7) written to part-i.json in a fresh
/// temporary directory (named by `tag`): the directory and the files' paths.
fn shard_files(tag: &str) -> (std::path::PathBuf, Vec<String>) {
    let dir = std::env::temp_dir().join(format!("hcs-md-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let files = (0..3)
        .map(|i| {
            let shard = format!("{i}/3");
            let mut args = SMALL.to_vec();
            args.extend(["--replicas", "3", "--seed", "7", "--shard", &shard]);
            let path = dir.join(format!("part-{i}.json"));
            std::fs::write(&path, md(&parse(&args)).expect("runs")).expect("write");
            path.display().to_string()
        })
        .collect();
    (dir, files)
}

/// Merge refuses a part that is not what a run writes, by the bad-input contract, naming the
/// file and what is wrong: the histogram shortened, emptied and lengthened, a count that the
/// others or the config contradict (impurity samples, collisions, samples against τ), sums in
/// range that the others rule out (a histogram whose bins cannot hold Σφ, Σφ² outside
/// [(Σφ)²/n, (Σφ)²], ⟨v⁴⟩/⟨v²⟩² below 1, ⟨|v|⟩/v_rms above 1, an energy fraction other than
/// its Σφ makes, a positive energy loss), a string where a number goes, a replica not whole or
/// another shard's, and a config that its tally belies.
#[test]
fn merge_refuses_a_malformed_part_naming_the_file_and_the_fault() {
    let (dir, files) = shard_files("malformed");
    let mut edits = common::Edits::of(&files[1]);
    let hist = edits
        .at("/tally/blocks/0/hist")
        .as_array()
        .expect("an array")
        .clone();
    let n = hist.len();
    let says = |len: usize| {
        format!("block 4 (replica 1)'s hist has {len} values, its config asks for {n}")
    };
    edits.block("hist", Value::from(hist[..n - 1].to_vec()), &says(n - 1));
    edits.block("hist", Value::from(Vec::<Value>::new()), &says(0));
    edits.block(
        "hist",
        Value::from([&hist[..], &hist[..1]].concat()),
        &says(n + 1),
    );
    let samples = edits
        .at("/tally/blocks/0/samples")
        .as_u64()
        .expect("a count");
    edits.block(
        "samples",
        Value::from(samples + 1),
        &format!(
            "block 4 (replica 1) has {} impurity_samples, its {} samples of 4 impurities make",
            4 * samples,
            samples + 1
        ),
    );
    let overflow = edits
        .at("/tally/blocks/0/hist_overflow")
        .as_u64()
        .expect("a count");
    edits.block(
        "hist_overflow",
        Value::from(overflow + 1),
        "block 4 (replica 1)'s hist and hist_overflow count",
    );
    edits.block(
        "tau",
        Value::from(-1.0),
        "block 4 (replica 1)'s tau is -1, below 0",
    );
    // Sums each in range and the counts right, but mutually absurd.
    let number = |e: &common::Edits, field: &str| e.number(&format!("/tally/blocks/0/{field}"));
    let fluid = edits.count("/tally/blocks/0/fluid_collisions");
    edits.block(
        "fluid_collisions",
        Value::from(fluid + 1),
        "block 4 (replica 1)'s fluid_collisions and impurity_collisions are",
    );
    edits.block(
        "fluid_loss",
        Value::from(1.0),
        "block 4 (replica 1)'s fluid_loss is 1, above 0",
    );
    assert!(samples > 2);
    edits.block(
        "tau",
        Value::from(3.0 * number(&edits, "tau")),
        &format!("block 4 (replica 1) has {samples} samples, where its tau of"),
    );
    let counted = hist
        .iter()
        .map(|c| c.as_u64().expect("a count"))
        .sum::<u64>();
    let mut top = vec![0; n];
    top[n - 1] = counted;
    edits.block("hist", Value::from(top), "block 4 (replica 1)'s phi is");
    let phi = number(&edits, "phi");
    for phi_sq in [0.0, 4.0 * phi * phi] {
        edits.block(
            "phi_sq",
            Value::from(phi_sq),
            "block 4 (replica 1)'s phi_sq is",
        );
    }
    edits.block(
        "fourth",
        Value::from(0.5 * samples as f64),
        "block 4 (replica 1)'s fourth is",
    );
    edits.block(
        "speed",
        Value::from(2.0 * samples as f64),
        "block 4 (replica 1)'s speed is",
    );
    edits.block(
        "energy_fraction",
        Value::from(2.0 * number(&edits, "energy_fraction")),
        "block 4 (replica 1)'s energy_fraction is",
    );
    edits.block(
        "phi",
        Value::from("x"),
        "not an `hcs md` output: invalid type: string",
    );
    edits.block(
        "samples",
        Value::from(1.5),
        "not an `hcs md` output: invalid type: floating point",
    );
    edits.block(
        "index",
        Value::from(99),
        "block 99 is beyond its run's 12 blocks",
    );
    edits.block(
        "index",
        Value::from(0),
        "it holds 1 of the 4 blocks of replica 0: a part holds whole replicas",
    );
    let blocks = edits
        .at("/tally/blocks")
        .as_array()
        .expect("blocks")
        .clone();
    edits.edit(
        "/tally/blocks",
        Value::from(blocks[1..].to_vec()),
        "it holds 3 of the 4 blocks of replica 1",
    );
    edits.edit(
        "/tally/blocks",
        Value::from([&blocks[..1], &blocks[..]].concat()),
        "block 4 (replica 1) appears twice",
    );
    edits.edit(
        "/shard",
        Value::from("2/3"),
        "it says shard 2/3, which runs replicas 2, but it holds 1",
    );
    edits.edit(
        "/config/seed",
        Value::from(8),
        "its config and its tally's differ: seed 8 against 7",
    );
    edits.edit(
        "/tally/config/alpha",
        Value::from(2.0),
        "invalid config: alpha must be",
    );
    edits.assert_refused("md", &files[0], &dir);
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// Merge errors say what is wrong in the user's terms: a file given twice, a replica (the unit
/// of `--shard`) in two parts, and parts of different runs with the settings that differ.
#[test]
fn merge_errors_name_the_files_and_the_replica() {
    let (dir, files) = shard_files("names");
    let other = dir.join("other.json").display().to_string();
    let mut args = SMALL.to_vec();
    args.extend(["--replicas", "3", "--seed", "8", "--shard", "1/3"]);
    std::fs::write(&other, md(&parse(&args)).expect("runs")).expect("write");
    common::assert_merge_names(
        "md",
        [&files[0], &files[1], &other],
        &dir,
        "replica 1",
        "seed 7 against 8",
    );
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// A state that stops being homogeneous says so and gives no φ̄ from its inhomogeneous stretch:
/// a box above the critical size at α = 0.3 shears and clusters (its longest modes grow far
/// beyond 5), and at α = 0 the fluid collapses inelastically (thousands of collisions in no
/// time, no sample taken).
#[test]
fn an_inhomogeneous_state_says_so_and_gives_no_phi() {
    for (alpha, density, n, collisions) in
        [("0.3", "0.3", "1000", "2e5"), ("0", "0.1", "200", "4e4")]
    {
        let args = [
            "--alpha",
            alpha,
            // Light enough (m0/(N m) ≤ 1 %) that the one line on stderr is the finding.
            "--mass-ratio",
            "2",
            "--n",
            n,
            "--impurities",
            "4",
            "--density",
            density,
            "--collisions",
            collisions,
            "--blocks",
            "4",
        ];
        let mut command = vec!["md"];
        command.extend(args);
        let out = common::hcs(&command);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        assert!(stderr.starts_with("warning: not homogeneous"), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        let what = format!("α = {alpha}: {v:.400}");
        assert_eq!(v["homogeneous"], false, "{what}");
        assert!(v["blocks_kept"].as_u64() < v["blocks"].as_u64(), "{what}");
        if v["blocks_kept"].as_u64() < Some(2) {
            assert!(
                v["phi_mean"].is_null() && v["xi_measured"].is_null(),
                "{what}"
            );
        }
    }
}

/// An impurity much wider than the fluid's particles makes a hole in it, but the fluid stays
/// homogeneous: elastic, one impurity 20σ across in 4000 particles at n σ³ = 0.05 (its hole
/// alone would put the density mode near 10, twice the limit, were the impurity not counted as
/// the fluid it keeps out).
#[test]
fn a_wide_impurity_is_not_an_inhomogeneity() {
    let mut spec = Spec::new(1.0, 10.0);
    spec.sigma_ratio = 20.0;
    spec.impurities = 1;
    spec.collisions = 100_000;
    spec.blocks = 2;
    let (_, s) = summary(&spec);
    assert!(s.homogeneous, "density mode {}", s.density_mode_max);
    assert!(s.phi_mean.is_some(), "{s:?}");
}

/// Impurities that hold much of the fluid's energy are not the paper's lone impurity: the run
/// says so on stderr (and gives its numbers on stdout); the small run of the other tests, whose
/// impurities hold about 2 %, says nothing.
#[test]
fn impurities_holding_much_of_the_energy_are_reported() {
    for (impurities, mass_ratio, warned) in [("4", "4", false), ("100", "100", true)] {
        let mut args = vec!["md"];
        for pair in SMALL.chunks(2) {
            let value = match pair[0] {
                "--impurities" => impurities,
                "--mass-ratio" => mass_ratio,
                _ => pair[1],
            };
            args.extend([pair[0], value]);
        }
        let out = common::hcs(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        let fraction = v["energy_fraction"].as_f64().expect("measured");
        assert_eq!(fraction > 0.05, warned, "{fraction}");
        assert_eq!(
            stderr.contains("of the fluid's energy (more than 5 %)"),
            warned,
            "{stderr}"
        );
    }
}

/// A run of `spec` on all cores, summarised.
fn summary(spec: &Spec) -> (Config, Summary) {
    let config = spec.validate().expect("valid");
    let tally = run(&config, Shard::ALL, &Control::new()).expect("runs");
    (config, tally.summary())
}

/// Asserts |x − expected| ≤ 4 err and err ≤ `max_err` (so that the check means something).
fn within(what: &str, x: Option<f64>, err: Option<f64>, expected: f64, max_err: f64) {
    let (x, err) = (x.expect(what), err.expect(what));
    println!("{what}: {x:.5} ± {err:.5} (expected {expected:.5})");
    assert!(err <= max_err, "{what}: error bar {err} above {max_err}");
    assert!(
        (x - expected).abs() <= 4.0 * err,
        "{what}: {x} ± {err}, expected {expected}"
    );
}

/// Elastic: equipartition m0⟨v0²⟩ = m⟨v²⟩ at zero total momentum, i.e. φ̄ = m/m0 but for the
/// recoil of a finite box ([`Config::equipartition`]), and a Maxwellian fluid (a2 = 0).
fn elastic(fluid: u64, collisions: u64, replicas: usize) {
    let mut spec = Spec::new(1.0, 4.0);
    spec.fluid = fluid;
    spec.impurities = fluid / 20;
    spec.density = 0.2;
    spec.collisions = collisions;
    spec.replicas = replicas;
    let (config, s) = summary(&spec);
    assert!(s.homogeneous);
    let phi = config.equipartition();
    within("elastic φ̄", s.phi_mean, s.phi_mean_err, phi, 0.02);
    within("elastic a2", s.a2, s.a2_err, 0.0, 0.01);
    let g = s.g_theory;
    within("elastic g", s.g_measured, s.g_measured_err, g, 0.02);
}

#[test]
fn elastic_equipartition_quick() {
    elastic(300, 60_000, 2);
}

#[test]
#[ignore = "heavy: 4 × 4·10⁶ collisions"]
fn elastic_equipartition() {
    elastic(4000, 4_000_000, 4);
}

#[test]
#[ignore = "heavy: 10⁷ collisions"]
fn elastic_energy_is_conserved_over_1e7_collisions() {
    let config = Spec::new(1.0, 4.0).validate().expect("valid");
    let mut sys = hcs::md::start(&config, 0);
    let e0 = sys.energy2();
    let mut done = 0;
    while done < 10_000_000 {
        done += u64::from(sys.step());
    }
    let drift = sys.energy2() / e0 - 1.0;
    println!("relative energy change over 10⁷ elastic collisions: {drift:e}");
    // Each collision rounds the pair's energy by about one ulp with a random sign: a random walk
    // of 10⁷ steps of ~1e-16 relative to a pair's energy, ~1e-16 · √10⁷ / N ≈ 1e-16 relative to
    // the total. The bound, 1e-12, is 10⁴ times that, and 10⁴ times below what a bug in the
    // collision rule (an error of ~1e-16 per collision, always of one sign) would leave.
    assert!(drift.abs() < 1e-12, "{drift}");
}

/// The fluid's a2 at α against the first Sonine approximation (van Noije & Ernst).
fn sonine(alpha: f64, fluid: u64, collisions: u64, replicas: usize) -> Summary {
    let mut spec = Spec::new(alpha, 4.0);
    spec.fluid = fluid;
    spec.impurities = 1;
    spec.density = 0.02;
    spec.collisions = collisions;
    spec.replicas = replicas;
    let (_, s) = summary(&spec);
    println!(
        "α = {alpha}: a2 = {:?} ± {:?}, Sonine {:.5}, homogeneous {} (modes {:.2}, {:.2}), ξ* \
         measured {:?} theory {:.4}",
        s.a2,
        s.a2_err,
        s.a2_sonine,
        s.homogeneous,
        s.density_mode_max,
        s.shear_mode_max,
        s.xi_measured,
        s.xi_theory
    );
    s
}

/// The accuracy of the first Sonine approximation for a2 of the HCS at α ≥ 0.7 that the tests
/// hold it to: the neglected terms (a3, a2²) are of order 10⁻³ there.
const SONINE_ACCURACY: f64 = 0.004;

#[test]
#[ignore = "heavy: a2 at three α"]
fn a2_follows_the_sonine_approximation() {
    for alpha in [0.9, 0.8, 0.7] {
        let s = sonine(alpha, 1000, 4_000_000, 4);
        assert!(s.homogeneous);
        let (a2, err) = (s.a2.expect("a2"), s.a2_err.expect("err"));
        assert!(err < 0.002);
        assert!(
            (a2 - s.a2_sonine).abs() <= 4.0 * err + SONINE_ACCURACY,
            "α = {alpha}: a2 = {a2} ± {err}, Sonine {}",
            s.a2_sonine
        );
    }
}

#[test]
fn a2_at_alpha_0_8_quick() {
    let s = sonine(0.8, 300, 150_000, 2);
    let (a2, err) = (s.a2.expect("a2"), s.a2_err.expect("err"));
    assert!(err < 0.01, "{err}");
    assert!(
        (a2 - s.a2_sonine).abs() <= 4.0 * err + SONINE_ACCURACY,
        "{a2} ± {err}"
    );
}

/// MD of K impurities in N = `fluid` spheres at n σ³ = 0.02 (4 replicas), with the histogram
/// P(φ) on `bins` bins up to `hist_max`.
fn impurity_run(alpha: f64, mass_ratio: f64, fluid: u64, impurities: u64, collisions: u64) -> Spec {
    let mut spec = Spec::new(alpha, mass_ratio);
    spec.fluid = fluid;
    spec.impurities = impurities;
    spec.density = 0.02;
    spec.collisions = collisions;
    spec.replicas = 4;
    spec
}

/// The MD run of `spec` and the Monte Carlo of the Boltzmann–Lorentz equation at its measured
/// ξ* and h (started at MD's φ̄, so stationary from the start), with the same histogram bins.
/// Prints both and what the Enskog and a2 corrections account for in ξ*.
fn against_monte_carlo(spec: &Spec) -> (Summary, hcs::monte_carlo::Summary) {
    let (config, s) = summary(spec);
    let xi = s.xi_measured.expect("xi");
    let mut mc = hcs::monte_carlo::Spec::new(xi, s.h);
    mc.particles = 20_000;
    mc.s_max = Some(60.0);
    mc.start = hcs::monte_carlo::Start::Sharp;
    mc.phi0 = s.phi_mean.expect("phi");
    mc.hist_bins = config.hist_bins();
    mc.hist_max = Some(s.hist_bin_width * config.hist_bins() as f64);
    let tally = hcs::monte_carlo::run(&mc.validate().expect("valid"), Shard::ALL, &Control::new())
        .expect("runs");
    let m = tally.summary().expect("summary");
    let (phi, err) = (s.phi_mean.expect("phi"), s.phi_mean_err.expect("err"));
    let joint = err.hypot(m.phi_mean_err);
    let a2 = s.a2.expect("a2");
    let g = |x: Option<f64>| x.expect("contact value");
    println!(
        "α = {}, m0/m = {}, N = {}, K = {}: MD φ̄ = {phi:.4} ± {err:.4} (homogeneous {}, energy \
         fraction {:.4}, s = {:.1}); MC φ̄ = {:.4} ± {:.4}; MD − MC = {:.4} ± {joint:.4} ({:.1}σ, \
         {:+.1} %)",
        spec.alpha,
        spec.mass_ratio,
        spec.fluid,
        spec.impurities,
        s.homogeneous,
        s.energy_fraction.unwrap_or(f64::NAN),
        s.s.unwrap_or(f64::NAN),
        m.phi_mean,
        m.phi_mean_err,
        phi - m.phi_mean,
        (phi - m.phi_mean) / joint,
        100.0 * (phi / m.phi_mean - 1.0),
    );
    println!(
        "  ξ* measured {xi:.4} ± {:.4}, (2.6) with Enskog g/g0 {:.4} (ratio {:.4}); a2 = {a2:.4} \
         ± {:.4}: 1 + 3a2/16 = {:.4}; g = {:.4} ± {:.4} (Enskog {:.4}), g0 = {:.4} ± {:.4} \
         (Enskog {:.4}); h = {:.4}",
        s.xi_measured_err.unwrap_or(f64::NAN),
        s.xi_theory,
        xi / s.xi_theory,
        s.a2_err.unwrap_or(f64::NAN),
        1.0 + 3.0 * a2 / 16.0,
        g(s.g_measured),
        g(s.g_measured_err),
        s.g_theory,
        g(s.g0_measured),
        g(s.g0_measured_err),
        s.g0_theory,
        s.h,
    );
    (s, m)
}

/// χ² of MD's P(φ) against the Monte Carlo's over the bins where either is non-zero (joint
/// error of the two), its degrees of freedom, and the L¹ distance ∫|P_MD − P_MC| dφ.
fn histogram_distance(md: &Summary, mc: &hcs::monte_carlo::Summary) -> (f64, usize, f64) {
    let w = md.hist_bin_width;
    let bins = md.hist_density.iter().zip(&md.hist_density_err);
    let (mut chi2, mut dof, mut l1) = (0.0, 0, 0.0);
    for ((p, e), (q, f)) in bins.zip(mc.hist_density.iter().zip(&mc.hist_density_err)) {
        let joint = e.hypot(*f);
        l1 += (p - q).abs() * w;
        if joint > 0.0 {
            chi2 += ((p - q) / joint).powi(2);
            dof += 1;
        }
    }
    (chi2, dof, l1)
}

/// The accuracy the Boltzmann–Lorentz description is held to in the normal phase, where the
/// impurities hold under 1 % of the fluid's energy: none beyond the two runs' statistics.
/// P(φ) agrees when χ² over its bins is within 4 standard deviations of its mean (χ² of d
/// degrees of freedom: mean d, variance 2d).
fn chi2_agrees(chi2: f64, dof: usize) -> bool {
    let d = dof as f64;
    chi2 <= d + 4.0 * (2.0 * d).sqrt()
}

#[test]
#[ignore = "heavy: MD and the Monte Carlo in the normal phase"]
fn impurity_distribution_against_the_monte_carlo() {
    let mut spec = impurity_run(0.9, 10.0, 2000, 10, 4_000_000);
    spec.hist_bins = 25;
    let (md, mc) = against_monte_carlo(&spec);
    assert!(md.homogeneous);
    assert!(md.energy_fraction.expect("energy") < 0.01);
    let (phi, err) = (md.phi_mean.expect("phi"), md.phi_mean_err.expect("err"));
    let joint = err.hypot(mc.phi_mean_err);
    assert!(joint < 0.02 * phi, "{joint}");
    assert!(
        (phi - mc.phi_mean).abs() <= 4.0 * joint,
        "{phi} against {}",
        mc.phi_mean
    );
    let (chi2, dof, l1) = histogram_distance(&md, &mc);
    println!("  P(φ): χ² = {chi2:.1} over {dof} bins, ∫|P_MD − P_MC| dφ = {l1:.4}");
    assert!(dof >= 20, "{dof}");
    assert!(chi2_agrees(chi2, dof), "χ² = {chi2} over {dof} bins");
}

#[test]
#[ignore = "heavy: a finding to report, not a pass/fail check"]
fn impurity_against_the_monte_carlo() {
    // The ordered phase (ξ* ≈ 1.5, φ̄ ≈ 2) with K m0 φ̄ ≪ N m: at α = 0.7, ξ* ≈ 1.5 needs only
    // m0/m = 15.6, and one such impurity among N = 4000 holds about 0.8 % of the fluid's energy.
    against_monte_carlo(&impurity_run(0.7, 15.6, 4000, 1, 10_000_000));
}

/// `hcs md` in the ordered phase (α = 0.7, m0/m = 15.6: φ̄ ≈ 2, T0/T ≈ 27) with N = 1000 and
/// the flags `extra`.
fn ordered(extra: &[&str]) -> std::process::Output {
    let base = [
        "md",
        "--alpha",
        "0.7",
        "--mass-ratio",
        "15.6",
        "--n",
        "1000",
    ];
    let args: Vec<&str> = base.iter().chain(extra).copied().collect();
    common::hcs(&args)
}

/// A run whose impurities had not relaxed by the end of the warm-up says so: in the ordered
/// phase (α = 0.7, m0/m = 15.6, φ̄ ≈ 2) they start at the fluid's temperature, φ = m/m0 = 0.064,
/// and a run of s = 6 with no warm-up averages the climb (its φ̄ drifts between the halves of its
/// blocks by about 6 of its errors); the same run ten times longer, half of it warm-up, does not.
#[test]
fn a_run_that_had_not_relaxed_says_so() {
    for (s_max, warmup, relaxed) in [("6", "0", false), ("60", "0.5", true)] {
        let out = ordered(&[
            "--impurities",
            "10",
            "--blocks",
            "16",
            "--s-max",
            s_max,
            "--warmup",
            warmup,
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        let (drift, err) = (v["drift"].as_f64(), v["drift_err"].as_f64());
        let what = format!("s = {s_max}: drift {drift:?} ± {err:?}");
        assert_eq!(v["stationary"], relaxed, "{what}");
        assert_eq!(
            stderr.contains("warning: not stationary"),
            !relaxed,
            "{what}"
        );
        if !relaxed {
            // The impurities climb: the later half is above the earlier one.
            assert!(drift.expect("drift") > 0.0, "{what}");
        }
    }
}

/// Without --impurities a run takes one impurity at least: where that one holds more than the
/// 1 % of the fluid's energy the default keeps to (the ordered phase in a small box: T0/T ≈ 27,
/// N = 1000), the run says so on stderr and runs.
#[test]
fn a_default_impurity_that_holds_much_of_the_energy_says_so() {
    let out = ordered(&["--collisions", "2e4", "--blocks", "2"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.starts_with("warning: one impurity holds about 2.7 % of the fluid's energy"),
        "{stderr}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["config"]["impurities"], 1);
}

/// An impurity heavier than 1 % of the whole fluid makes the fluid recoil (the total momentum is
/// zero): the run says so, with the ratio m0/(N m).
#[test]
fn an_impurity_that_outweighs_the_fluid_says_so() {
    let out = common::hcs(&[
        "md",
        "--alpha",
        "0.9",
        "--mass-ratio",
        "1e4",
        "--n",
        "500",
        "--impurities",
        "1",
        "--collisions",
        "2e4",
        "--blocks",
        "2",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("warning: an impurity's mass is 20.00 times the whole fluid's"),
        "{stderr}"
    );
}

#[test]
fn every_number_and_count_flag_says_its_range_for_a_bad_text_as_for_a_value_out_of_it() {
    let base = ["md", "--alpha", "0.9", "--mass-ratio", "5"];
    // Each fails before any simulation.
    common::assert_ranges(
        &base,
        &[
            ("--alpha0", false, Some("2")),
            ("--sigma-ratio", false, Some("0")),
            ("--density", false, Some("0")),
            ("--s-max", false, Some("0")),
            ("--warmup", false, Some("1")),
            ("--hist-max", false, Some("0")),
            ("--max-events", false, Some("0")),
            ("--n", true, Some("0")),
            ("--impurities", true, Some("0")),
            ("--collisions", true, Some("0")),
            ("--blocks", true, Some("0")),
            ("--replicas", true, Some("0")),
            ("--hist-bins", true, Some("0")),
            ("--seed", true, None),
        ],
    );
    common::assert_one_range(&["md", "--mass-ratio", "5"], "--alpha", &["x"], Some("2"));
    common::assert_one_range(&["md", "--alpha", "0.9"], "--mass-ratio", &["x"], Some("0"));
}

/// A shard given to the other simulation's merge is refused with a pointer to the right one.
#[test]
fn a_shard_given_to_the_other_merge_says_which_merges_it() {
    let dir = std::env::temp_dir().join(format!("hcs-md-cross-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (md_part, mc_part) = (dir.join("md.json"), dir.join("mc.json"));
    let md_args: Vec<&str> = ["md"]
        .into_iter()
        .chain(SMALL)
        .chain(["--replicas", "2", "--shard", "0/2"])
        .collect();
    let mc_args: Vec<&str> = "mc --xi 1.2 --h 0.3 --particles 40 --blocks 4 --s-max 4 --shard 0/2"
        .split(' ')
        .collect();
    for (args, path) in [(&md_args[..], &md_part), (&mc_args[..], &mc_part)] {
        let out = common::hcs(args);
        assert!(out.status.success(), "{args:?}");
        std::fs::write(path, out.stdout).expect("write");
    }
    for (merge, part, other) in [
        ("mc", &md_part, "`hcs md merge`"),
        ("md", &mc_part, "`hcs mc merge`"),
    ] {
        let stderr = common::usage_error(&[merge, "merge", &part.display().to_string()]);
        assert!(stderr.contains(other), "hcs {merge} merge: {stderr}");
    }
    std::fs::remove_dir_all(&dir).expect("cleanup");
}
