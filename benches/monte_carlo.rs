//! Monte Carlo throughput: impurity–bath collisions per second on one core.
//!
//! One block of particles runs on the calling thread (no rayon), so the figure is per core.
//! The element count is the number of collisions of that (deterministic) block, so criterion's
//! throughput line reads directly in collisions per second (wall clock). On a shared machine the
//! wall clock undercounts, so the benchmark also prints collisions per second of this thread's
//! CPU time (Linux: /proc/thread-self/schedstat), the figure that is "per core".
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hcs::monte_carlo::{Control, Spec, Start, run_tally_block};

/// This thread's CPU time in seconds, where the kernel reports it.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("monte_carlo");
    // The CLI's grid (200 points over s_max); s_max long enough for ~10 collisions per grid
    // step, as in real runs (at h = 0.01 and s_max = 50: ~15 per step).
    for (name, xi, h, s_max) in [
        ("ordered_xi1.5_h0.01", 1.5, 0.01, 50.0),
        ("critical_xi1_h0.01", 1.0, 0.01, 50.0),
        ("elastic_xi0_h0.5", 0.0, 0.5, 2000.0),
    ] {
        let mut spec = Spec::new(xi, h);
        spec.particles = 40;
        spec.blocks = 2;
        spec.s_max = Some(s_max);
        spec.start = Start::Sharp;
        spec.phi0 = if xi > 1.0 { 2.0 } else { 0.1 };
        let config = spec.validate().expect("valid spec");
        let collisions = run_tally_block(&config, 0, &Control::new())
            .expect("not cancelled")
            .blocks()[0]
            .collisions;
        // At least a CPU-second, so the clock's granularity and the first runs' noise fade.
        if let Some(t0) = cpu_seconds() {
            let mut reps = 0u64;
            let mut t1 = t0;
            while t1 - t0 < 1.0 {
                black_box(run_tally_block(&config, 0, &Control::new()).is_ok());
                reps += 1;
                t1 = cpu_seconds().unwrap_or(f64::INFINITY);
            }
            if t1.is_finite() {
                let rate = (reps * collisions) as f64 / (t1 - t0);
                println!("{name}: {rate:.3e} collisions per CPU-second ({collisions} per run)");
            }
        }
        group.throughput(Throughput::Elements(collisions));
        group.bench_function(name, |b| {
            b.iter(|| run_tally_block(black_box(&config), 0, &Control::new()));
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
