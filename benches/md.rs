//! Molecular dynamics throughput: collisions per second of one box on one core, at the
//! densities of the side-by-side with Smallenburg's EDMD (scripts/md-peers) and over N.
//!
//! Each measurement starts one elastic box (α = 1, one impurity of the fluid's mass and size: the
//! system the peers simulate; and one of an impurity 10σ across, in a grid of its own), lets it
//! melt for N collisions, then times `System::step` over a fixed
//! number of collisions, with the box's arrays where `hcs md` puts them at that N. Criterion's
//! throughput reads in collisions per second (wall clock); on a shared machine the benchmark also
//! prints collisions per CPU-second of this thread (/proc/thread-self/schedstat), the figure the
//! README compares.
use std::hint::black_box;
use std::time::Instant;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use hcs::md::pages::{Arrays, Heap, Huge};
use hcs::md::system::System;
use hcs::md::{HUGE_MIN, Spec};

/// This thread's CPU time in seconds, where the kernel reports it.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn collisions<A: Arrays>(sys: &mut System<A>, n: u64) {
    let mut done = 0;
    while done < n {
        done += u64::from(sys.step());
    }
}

/// One measurement of a box of `fluid` particles at `density` and an impurity `sigma_ratio` σ
/// across, its arrays in `A`.
fn measure<A: Arrays>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    fluid: u64,
    density: f64,
    sigma_ratio: f64,
) {
    let mut spec = Spec::new(1.0, 1.0);
    spec.fluid = fluid;
    spec.impurities = 1;
    spec.density = density;
    spec.sigma_ratio = sigma_ratio;
    let config = spec.validate().expect("valid spec");
    let mut sys = hcs::md::start_in::<A>(&config, 0);
    collisions(&mut sys, fluid);
    let per_iter = 100_000;
    group.throughput(Throughput::Elements(per_iter));
    let (mut cpu, mut count) = (0.0, 0u64);
    group.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            let c0 = cpu_seconds();
            for _ in 0..iters {
                collisions(black_box(&mut sys), per_iter);
            }
            if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
                cpu += b - a;
                count += iters * per_iter;
            }
            start.elapsed()
        });
    });
    if cpu > 0.0 {
        println!(
            "md/{name}: {:.3e} collisions per CPU-second",
            count as f64 / cpu
        );
    }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("md");
    group.sample_size(10);
    for (name, fluid, density, sigma_ratio) in [
        ("n4000_density0.05", 4000, 0.05, 1.0),
        (
            "n4000_packing0.25",
            4000,
            0.25 * 6.0 / std::f64::consts::PI,
            1.0,
        ),
        ("n1000_density0.05", 1000, 0.05, 1.0),
        ("n32000_density0.05", 32_000, 0.05, 1.0),
        ("n256000_density0.05", 256_000, 0.05, 1.0),
        ("n4000_density0.05_sigma0_10", 4000, 0.05, 10.0),
    ] {
        // The place of the arrays `hcs md` takes at this N.
        if fluid as usize >= HUGE_MIN {
            measure::<Huge>(&mut group, name, fluid, density, sigma_ratio);
        } else {
            measure::<Heap>(&mut group, name, fluid, density, sigma_ratio);
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
