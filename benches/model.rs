//! Criterion benchmarks of the model's hot paths, against their speed targets: φ_s ≤ 200 ns
//! per evaluation; a 200-point trajectory with ΔΦ ≤ 200 µs; the data of the dashboard's charts
//! ≤ 1 ms at 200 points each; the kinetic functions, η̄_s, P*_s, and a Fokker–Planck stationary
//! mean to 1e-6 in ≤ 5 ms.
//! Run: `cargo bench --bench model`. Medians are quoted in the README with the machine.

use criterion::{Criterion, criterion_group, criterion_main};
use hcs_model::{Params, critical, diffusion, fokker_planck, kinetic, maxent, relaxation};
use std::hint::black_box;

/// The parameter points the benchmarks cycle through: each phase, the critical point, and the
/// hard corners of the domain (h → 0 at ξ* → 1, where φ_s ≈ √(2h) is a double root; ξ* ≫ 1;
/// h → 1, where φ_s → ∞; h = 0 exactly).
fn points() -> Vec<Params> {
    [
        (0.5, 1e-3),
        (0.9, 1e-2),
        (1.0, 1e-3),
        (1.0, 1e-300),
        (1.0 + 1e-12, 1e-12),
        (1.1, 1e-3),
        (1.5, 1e-8),
        (3.0, 0.5),
        (1e6, 1e-300),
        (0.0, 1.0 - 1e-9),
    ]
    .into_iter()
    .map(|(xi, h)| Params::new(xi, h).unwrap())
    .collect()
}

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// Benchmarks `f` on one input per iteration, taking `inputs` in turn (so the median is the
/// mean over them).
fn round_robin<R>(c: &mut Criterion, name: &str, inputs: &[f64], f: impl Fn(f64) -> R) {
    c.bench_function(name, |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % inputs.len();
            black_box(f(black_box(inputs[i])))
        });
    });
}

fn bench(c: &mut Criterion) {
    let points = points();
    c.bench_function("phi_s (mean over 10 points incl. hard corners)", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % points.len();
            black_box(maxent::phi_s(black_box(points[i])))
        });
    });
    c.bench_function("stationary state and all response functions", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % points.len();
            let s = maxent::stationary(black_box(points[i]));
            black_box((
                s.free_energy(),
                s.entropy(),
                s.susceptibility(),
                s.expansion_coefficient(),
            ));
            black_box((s.heat_capacity(), s.tau(), diffusion::omega_d(&s)))
        });
    });
    let hs = log_grid(1e-8, 0.99, 200);
    c.bench_function("order-parameter chart: phi_s on 200 h at one xi", |b| {
        b.iter(|| {
            hs.iter()
                .map(|&h| maxent::phi_s(Params::new(black_box(1.05), h).unwrap()))
                .sum::<f64>()
        });
    });
    // 200 times over 40 τ* (linear), or 1e-3 … 1e15 (logarithmic) where τ* = ∞; the last four
    // are the corners: the power law, ξ* = 10⁶, h → 1, and the escape from rest at h = 10⁻³⁰⁰.
    for (name, xi, h, phi0) in [
        ("normal (0.5, 1e-3) from 1", 0.5, 1e-3, 1.0),
        ("ordered (1.5, 1e-3) from 0.01", 1.5, 1e-3, 0.01),
        ("critical (1, 1e-4) from 1", 1.0, 1e-4, 1.0),
        ("power law (1, 0) from 1 to s = 1e15", 1.0, 0.0, 1.0),
        ("xi = 1e6 (1e6, 0.5) from 1", 1e6, 0.5, 1.0),
        ("h -> 1 (0.5, 1 - 1e-9) from 1", 0.5, 1.0 - 1e-9, 1.0),
        ("escape (1.5, 1e-300) from 0", 1.5, 1e-300, 0.0),
    ] {
        let st = maxent::stationary(Params::new(xi, h).unwrap());
        let span = 40.0 * st.tau();
        let times: Vec<f64> = if span.is_finite() {
            (0..200).map(|i| span * f64::from(i) / 199.0).collect()
        } else {
            log_grid(1e-3, 1e15, 200)
        };
        c.bench_function(&format!("trajectory: 200 points with ΔΦ, {name}"), |b| {
            b.iter(|| relaxation::trajectory(&st, black_box(phi0), &times));
        });
    }
    round_robin(
        c,
        "kinetic functions: γ*, γ*′, n1*, n2*, B at one φ (mean over 64 φ)",
        &log_grid(1e-6, 1e3, 64),
        kinetic::KineticPoint::at,
    );
    let deltas: Vec<f64> = (0..64)
        .map(|i| -30.0 + 60.0 * f64::from(i) / 63.0)
        .collect();
    round_robin(
        c,
        "critical: η̄_s(δ) (mean over 64 δ in [−30, 30])",
        &deltas,
        critical::eta_s,
    );
    c.bench_function("critical: P*_s(x) at δ = 2 (one x)", |b| {
        b.iter(|| black_box(critical::p_star(black_box(2.0), black_box(1.1))));
    });
    for (name, xi, h) in [
        (
            "Fokker–Planck stationary mean, normal (0.5, 1e-3)",
            0.5,
            1e-3,
        ),
        (
            "Fokker–Planck stationary mean, critical (1, 1e-4)",
            1.0,
            1e-4,
        ),
        (
            "Fokker–Planck stationary mean, ordered (1.5, 1e-3)",
            1.5,
            1e-3,
        ),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| fokker_planck::stationary_mean(black_box(xi), black_box(h)).unwrap());
        });
    }
    let times = log_grid(1e-3, 1e6, 200);
    c.bench_function("MSD chart: MSD on 200 s", |b| {
        let omega = diffusion::omega_d(&maxent::stationary(Params::new(1.1, 1e-3).unwrap()));
        b.iter(|| {
            times
                .iter()
                .map(|&s| diffusion::msd(black_box(omega), s))
                .sum::<f64>()
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
