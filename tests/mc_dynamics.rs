//! The Monte Carlo's dynamics against the theories: the default schedule relaxes before it
//! averages, and a run that has not relaxed says so.
//!
//! Statistical tests are seeded; each tolerance is 4 standard errors of the run's own
//! (jackknife) error bar plus, against the Fokker–Planck equation, its measured O(h)
//! truncation (stated at each test). Heavy runs are `#[ignore]`: run them with
//! `cargo test --release --test mc_dynamics -- --ignored`.

use hcs::monte_carlo::{Control, Schedule, Shard, Spec, Start, Summary, run};
use hcs_model::params::Params;
use hcs_model::{fokker_planck, maxent};

fn summary(spec: &Spec) -> Summary {
    let config = spec.validate().expect("a valid spec");
    run(&config, Shard::ALL, &Control::new())
        .expect("not cancelled")
        .summary()
        .expect("two blocks or more")
}

/// The default schedule relaxes for 10/λ and then averages for max(10/λ, 25), λ the slower of
/// the Fokker–Planck λ1 and the maximum-entropy 1/τ*; with `--s-max` given, the window starts
/// at most half-way.
#[test]
fn the_default_schedule_follows_the_slowest_rate() {
    for (xi, h) in [(1.0, 0.01), (0.5, 0.05), (0.0, 0.5), (1.5, 0.01)] {
        let params = Params::new(xi, h).unwrap();
        let lambda1 = fokker_planck::relaxation_rate(xi, h).unwrap();
        let inv_tau = maxent::stationary(params).inv_tau();
        let s = Schedule::new(params);
        let rate = lambda1.min(inv_tau);
        // The schedule's λ1 is on the solver's default grid, within 0.5 % of the converged one.
        assert!(
            (s.rate / rate - 1.0).abs() < 5e-3,
            "{xi} {h}: {} vs {rate}",
            s.rate
        );
        assert_eq!(s.s_relax, 10.0 / s.rate);
        assert_eq!(s.s_max, s.s_relax + (10.0 / s.rate).max(25.0));
        let config = Spec::new(xi, h).validate().unwrap();
        let window = config.layout();
        let ds = window.ds;
        assert!((config.spec().s_max.unwrap() - s.s_max).abs() < 1e-12 * s.s_max);
        assert!((window.relax as f64 * ds - s.s_relax).abs() <= 0.5 * ds);
        let short = Spec {
            s_max: Some(s.s_relax),
            ..Spec::new(xi, h)
        };
        let config = short.validate().unwrap();
        assert_eq!(config.layout().relax, config.points() / 2);
    }
    // At the critical point λ1 is the slower (0.109 against 1/τ* = 0.137 at h = 0.01).
    let s = Schedule::new(Params::new(1.0, 0.01).unwrap());
    assert!(s.lambda1.unwrap() < s.inv_tau);
}

/// The default schedule at (ξ*, h), `particles` impurities in 20 blocks.
fn default_spec(xi: f64, h: f64, particles: u64, seed: u64) -> Spec {
    Spec {
        particles,
        blocks: 20,
        seed,
        ..Spec::new(xi, h)
    }
}

/// A run of [`default_spec`].
fn default_run(xi: f64, h: f64, particles: u64, seed: u64) -> Summary {
    summary(&default_spec(xi, h, particles, seed))
}

/// At the critical point ξ* = 1, h = 0.01 (λ1 = 0.109) a run that averages over [5, 20] is
/// still relaxing from φ0 = 1 toward φ̄_s ≈ 0.17: the halves of its window disagree and it
/// says so.
#[test]
fn a_run_that_has_not_relaxed_says_so() {
    let s = summary(&Spec {
        particles: 1000,
        blocks: 20,
        s_max: Some(20.0),
        s_relax: Some(5.0),
        seed: 3,
        ..Spec::new(1.0, 0.01)
    });
    eprintln!("drift {} ± {}", s.drift, s.drift_err);
    assert_eq!(s.stationary, Some(false));
    assert!(s.drift < 0.0, "it relaxes from above: {}", s.drift);
    assert!(s.not_stationary().is_some_and(|w| w.contains("--s-max")));
}

/// The Monte Carlo's φ̄_s sits above the Fokker–Planck one at ξ* = 1, h = 0.01 by the O(h)
/// truncation of (3.4): measured (1.40 ± 0.11) × 10⁻³ (0.8 %; two runs of 10⁵ impurities,
/// `hcs mc --xi 1 --h 0.01 --particles 100000 --blocks 50 --seed 11` and `--seed 12`: 0.16951
/// ± 0.00013 and 0.16936 ± 0.00018 against 0.168054), so the allowance is the measurement plus
/// 3 of its standard errors.
const FP_TRUNCATION_CRITICAL_H001: f64 = 1.7e-3;

/// The default schedule at the critical point (where the fixed window [25, 50] was 9σ off):
/// stationary, and φ̄_s within 4σ + the O(h) allowance of the Fokker–Planck equation.
#[test]
#[ignore]
fn the_default_run_is_stationary_at_the_critical_point() {
    let s = default_run(1.0, 0.01, 10_000, 3);
    let fp = fokker_planck::stationary_mean(1.0, 0.01).expect("valid");
    eprintln!(
        "phi_s {} ± {} vs FP {fp}; drift {} ± {}; window [{}, {}]",
        s.phi_mean,
        s.phi_mean_err,
        s.drift,
        s.drift_err,
        s.s_relax,
        s.s.last().unwrap()
    );
    assert_eq!(s.stationary, Some(true));
    assert!(s.phi_mean_err < 0.005 * fp, "error bar {}", s.phi_mean_err);
    assert!(
        (s.phi_mean - fp).abs() <= 4.0 * s.phi_mean_err + FP_TRUNCATION_CRITICAL_H001,
        "{} ± {} vs {fp}",
        s.phi_mean,
        s.phi_mean_err
    );
}

/// The relaxation rate measured against the Fokker–Planck λ1 (converged), with the allowance
/// for what separates them: the O(h) truncation of (3.4) and the estimator's bias from the
/// faster modes. Measured with 10⁵ impurities (`hcs mc --xi X --h H --particles 100000
/// --blocks 50 --seed 11`, `--start sharp --phi0 2` at ξ* = 1.5), rate − λ1 =
///
/// | ξ*  | h    | rate              | λ1      | difference        | allowance |
/// |-----|------|-------------------|---------|-------------------|-----------|
/// | 0.5 | 0.01 | 0.4963 ± 0.0038   | 0.5058  | −0.0096 (−1.9 %)  | 0.021     |
/// | 1   | 0.01 | 0.11162 ± 0.00088 | 0.10938 | +0.0022 (+2.0 %)  | 0.0049    |
/// | 1.5 | 0.01 | 0.4231 ± 0.0069   | 0.4124  | +0.0107 (+2.6 %)  | 0.032     |
/// | 0.5 | 0.05 | 0.5237 ± 0.0037   | 0.5417  | −0.018 (−3.3 %)   | 0.029     |
/// | 1   | 0.05 | 0.2618 ± 0.0022   | 0.2550  | +0.0069 (+2.7 %)  | 0.014     |
/// | 1.5 | 0.05 | 0.4063 ± 0.0035   | 0.3547  | +0.052 (+15 %)    | 0.062     |
///
/// (allowance: |difference| + 3 of its standard errors). The ordered phase at h = 0.05 is
/// where (3.4) fails: its λ1 is 13 % low (and the maximum-entropy 1/τ* = 0.517 is 27 % high).
const RATE_CASES: [(f64, f64, f64); 6] = [
    (0.5, 0.01, 0.021),
    (1.0, 0.01, 0.0049),
    (1.5, 0.01, 0.032),
    (0.5, 0.05, 0.029),
    (1.0, 0.05, 0.014),
    (1.5, 0.05, 0.062),
];

/// A default run's relaxation rate at (ξ*, h), from a sharp start at the kinetic φ_0s in the
/// ordered phase (a Maxwellian's slow particles escape φ ≈ 0 only at the rate ξ* − 1).
fn rate_run(xi: f64, h: f64, particles: u64, seed: u64) -> (f64, f64) {
    let mut spec = default_spec(xi, h, particles, seed);
    if xi > 1.0 {
        spec.start = Start::Sharp;
        spec.phi0 = 2.0;
    }
    let s = summary(&spec);
    assert_eq!(
        s.stationary,
        Some(true),
        "ξ* = {xi}, h = {h}: {:?}",
        s.not_stationary()
    );
    let rate = s
        .relaxation_rate
        .expect("ρ falls to e^-2 within half the window");
    (rate, s.relaxation_rate_err.expect("with its error"))
}

/// |rate − λ1| ≤ 4σ + the case's allowance, and σ ≤ `rel` of λ1 (so the test has teeth).
fn rate_agrees(xi: f64, h: f64, allowance: f64, particles: u64, rel: f64) {
    let (rate, err) = rate_run(xi, h, particles, 5);
    let lambda1 = fokker_planck::relaxation_rate(xi, h).unwrap();
    eprintln!(
        "ξ* = {xi}, h = {h}: rate {rate} ± {err} vs λ1 {lambda1} ({:+.1} σ)",
        (rate - lambda1) / err
    );
    assert!(err > 0.0 && err <= rel * lambda1, "error bar {err}");
    assert!(
        (rate - lambda1).abs() <= 4.0 * err + allowance,
        "ξ* = {xi}, h = {h}: {rate} ± {err} vs {lambda1}"
    );
}

/// The normal phase at h = 0.05, cheap enough for every test run.
#[test]
fn relaxation_rate_agrees_with_fokker_planck_in_the_normal_phase() {
    let (xi, h, allowance) = RATE_CASES[3];
    rate_agrees(xi, h, allowance, 2000, 0.1);
}

/// Every phase at h = 0.05 and 0.01, default runs (10⁴ impurities).
#[test]
#[ignore]
fn relaxation_rate_agrees_with_fokker_planck_in_every_phase() {
    for (xi, h, allowance) in RATE_CASES {
        rate_agrees(xi, h, allowance, 10_000, 0.05);
    }
}

/// The elastic bath, ξ* = 0, h = 0.2: D* (the MSD slope), the velocity autocorrelation and the
/// MSD against (4.7), e^{−ω_D τ} and (4.11), within 4σ at every lag. There the theory's
/// first-order (Sonine) error is below the test's resolution, measured with
/// `hcs mc --xi 0 --h 0.2 --particles 20000 --seed 2`: D* = 0.598 ± 0.008 against 0.5963 (at
/// h = 0.5 it is 0.487 ± 0.007 against 0.471, 3 % off).
#[test]
fn elastic_bath_diffusion_agrees_with_the_theory() {
    let (xi, h) = (0.0, 0.2);
    let spec = default_spec(xi, h, 4000, 2);
    let s = summary(&spec);
    let theory = spec.validate().unwrap().theory(&s);
    let (d, err) = (s.d_star.expect("decorrelated"), s.d_star_err.unwrap());
    let want = theory.d_star.unwrap();
    eprintln!("D* {d} ± {err} vs {want}");
    assert!(err < 0.05 * want);
    assert!((d - want).abs() <= 4.0 * err, "D* {d} ± {err} vs {want}");
    // The window reaches well past the crossover 1/ω_D = 1.79.
    assert!(s.lag.last().unwrap() > &(10.0 * theory.msd_crossover.unwrap()));
    for j in 1..s.lag.len() {
        let (c, ce, ct) = (s.vacf[j], s.vacf_err[j], theory.vacf[j]);
        assert!(
            (c - ct).abs() <= 4.0 * ce,
            "C({}) = {c} ± {ce} vs {ct}",
            s.lag[j]
        );
        let (m, me, mt) = (s.msd[j], s.msd_err[j], theory.msd[j]);
        assert!(
            (m - mt).abs() <= 4.0 * me,
            "MSD({}) = {m} ± {me} vs {mt}",
            s.lag[j]
        );
    }
}
