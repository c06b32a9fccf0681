//! Unit tests of the engine: conservation laws and the absence of overlaps.

use super::*;

/// A box of `fluid` spheres and `impurities` impurities of m0/m = 5, for 2 blocks of 10⁴
/// collisions.
fn spec(alpha: f64, fluid: u64, impurities: u64, density: f64) -> Spec {
    let mut spec = Spec::new(alpha, 5.0);
    spec.fluid = fluid;
    spec.impurities = impurities;
    spec.density = density;
    spec.collisions = 20_000;
    spec.blocks = 2;
    spec
}

fn small(alpha: f64, alpha0: f64, density: f64) -> Config {
    Spec {
        alpha0,
        ..spec(alpha, 500, 5, density)
    }
    .validate()
    .expect("valid")
}

fn run_events<A: Arrays>(sys: &mut System<A>, collisions: u64) {
    let mut done = 0;
    while done < collisions {
        done += u64::from(sys.step());
    }
}

#[test]
fn elastic_collisions_conserve_energy_and_momentum_to_round_off() {
    for density in [0.05, 0.5] {
        let config = small(1.0, 1.0, density);
        let mut sys = start(&config, 0);
        let e0 = sys.energy2();
        run_events(&mut sys, 40_000);
        let e1 = sys.energy2();
        // Each collision rounds the energy by a few ulps of the pair's; 4·10⁴ of them, with
        // random signs, move the total by ~√(4·10⁴) · 1e-16 = 2e-14 relative; the bound is 50×.
        assert!(((e1 - e0) / e0).abs() < 1e-12, "{e0} {e1}");
        let p = sys.momentum();
        let scale = (e0 * 505.0).sqrt();
        assert!(p.iter().all(|x| x.abs() < 1e-12 * scale), "{p:?}");
        assert!(
            (sys.fluid_v2()
                - (0..500)
                    .map(|i| events::dot(sys.velocity(i), sys.velocity(i)))
                    .sum::<f64>())
            .abs()
                < 1e-9 * e0
        );
    }
}

#[test]
fn no_overlaps_after_many_inelastic_events() {
    for density in [0.05, 0.8] {
        let config = small(0.7, 0.5, density);
        let mut sys = start(&config, 3);
        for _ in 0..5 {
            run_events(&mut sys, 4_000);
            let scale = (3.0 * 500.0 / sys.fluid_v2()).sqrt();
            sys.rebuild(scale);
            let worst = sys.worst_overlap();
            assert!(worst > -1e-10, "density {density}: overlap {worst}");
            let p = sys.momentum();
            assert!(p.iter().all(|x| x.abs() < 1e-9), "{p:?}");
        }
    }
}

#[test]
fn inelastic_collisions_lose_the_energy_the_counters_say() {
    let config = small(0.8, 0.9, 0.1);
    let mut sys = start(&config, 1);
    let before = sys.fluid_v2();
    run_events(&mut sys, 2_000);
    let c = *sys.counts();
    // Σ ΔE/E over collisions is Σ ln(1 + ΔE/E) to first order: with 2000 collisions of relative
    // size ~1e-3 the second order is ~2000 · 1e-6 / 2 = 1e-3 of the total.
    let predicted = (c.fluid_loss + c.impurity_exchange).exp();
    let measured = sys.fluid_v2() / before;
    assert!(
        (predicted / measured - 1.0).abs() < 2e-3,
        "{predicted} {measured}"
    );
    assert!(c.fluid > 0 && c.impurity > 0);
}

/// A missed collision lets a pair pass through each other: at high density many events happen
/// while they overlap, so checking every pair after every event finds it. The run has stale
/// events (partners that collided first), which take the second remembered collision.
#[test]
fn no_pair_overlaps_after_any_event() {
    let spec = Spec {
        alpha0: 0.8,
        ..spec(0.7, 100, 3, 0.8)
    };
    let config = spec.validate().expect("valid");
    let mut sys = start(&config, 2);
    for event in 0..6_000 {
        sys.step();
        let worst = sys.worst_overlap();
        assert!(worst > -1e-10, "event {event}: overlap {worst}");
    }
    assert!(sys.counts().stale > 100, "{:?}", sys.counts());
}

/// Renumbering keeps every plan: the renumbered box goes on with the same collisions, so after
/// as many more of them the multiset of speeds (and the clock) is the same to the bit.
#[test]
fn renumbering_changes_nothing_but_the_names() {
    let config = small(0.8, 0.9, 0.3);
    let mut sys = start(&config, 4);
    run_events(&mut sys, 3_000);
    let mut renumbered = sys.clone();
    renumbered.reorder();
    run_events(&mut sys, 5_000);
    run_events(&mut renumbered, 5_000);
    let speeds = |s: &System| {
        let mut v: Vec<u64> = (0..505)
            .map(|i| events::dot(s.velocity(i), s.velocity(i)).to_bits())
            .collect();
        v.sort_unstable();
        v
    };
    assert_eq!(sys.now().to_bits(), renumbered.now().to_bits());
    assert_eq!(speeds(&sys), speeds(&renumbered));
    assert!(renumbered.worst_overlap() > -1e-10);
}

/// A rescaling keeps the plans, each collision time from now divided by λ: the box goes on with
/// the collisions a box predicted afresh has, its velocities the same to round-off (amplified
/// by the chaotic dynamics over some 8 collisions a particle, from 1e-16 to below 1e-8).
#[test]
fn rescaling_keeps_the_collisions_a_fresh_prediction_finds() {
    let config = small(0.8, 0.9, 0.3);
    let mut sys = start(&config, 5);
    run_events(&mut sys, 3_000);
    let lambda = 1.7;
    sys.rebuild(lambda);
    let mut fresh = sys.clone();
    fresh.predict_all();
    run_events(&mut sys, 2_000);
    run_events(&mut fresh, 2_000);
    assert!((sys.now() / fresh.now() - 1.0).abs() < 1e-8);
    same_velocities(&sys, &fresh, 505);
    assert!(sys.worst_overlap() > -1e-10);
}

/// The place of the arrays changes nothing but where they are: a box in huge pages runs the
/// same trajectory as on the heap, to the bit, renumberings and rescalings included.
#[test]
fn a_box_in_huge_pages_runs_the_same_trajectory() {
    let config = small(0.8, 0.9, 0.3);
    let mut heap = start_in::<Heap>(&config, 6);
    let mut huge = start_in::<Huge>(&config, 6);
    for _ in 0..3 {
        run_events(&mut heap, 2_000);
        run_events(&mut huge, 2_000);
        heap.reorder();
        huge.reorder();
        heap.rebuild(1.3);
        huge.rebuild(1.3);
    }
    assert_eq!(heap.now().to_bits(), huge.now().to_bits());
    for i in 0..505 {
        assert_eq!(heap.position(i), huge.position(i), "particle {i}");
        assert_eq!(heap.velocity(i), huge.velocity(i), "particle {i}");
    }
}

/// Impurities 5σ across at n σ³ = 0.3: the start lattice's nearest neighbours (1.7σ) are closer
/// than the impurities' contact distance σ̄ = 3σ, so each impurity clears the sites around its
/// own. The start overlaps nothing, and neither does the run after it.
#[test]
fn large_impurities_start_clear_of_the_fluid() {
    let spec = Spec {
        sigma_ratio: 5.0,
        ..spec(0.8, 2000, 4, 0.3)
    };
    let config = spec.validate().expect("valid");
    let mut sys = start(&config, 7);
    assert!(sys.worst_overlap() >= 0.0, "{}", sys.worst_overlap());
    run_events(&mut sys, 5_000);
    assert!(sys.worst_overlap() > -1e-10, "{}", sys.worst_overlap());
    assert!(sys.counts().impurity > 0, "{:?}", sys.counts());
}

/// The refusal of a density too high for the start names the densest there is: a run at it
/// starts, one 1 % above is refused.
#[test]
fn the_densest_start_is_the_one_named() {
    let densest = |spec: &Spec| match spec.validate() {
        Err(ParamError::Derived {
            name: "density",
            reason,
            ..
        }) => {
            let after = reason.split(" is above ").nth(1).expect("a limit");
            after
                .split(',')
                .next()
                .unwrap()
                .parse::<f64>()
                .expect("a number")
        }
        other => panic!("{other:?}"),
    };
    for (sigma_ratio, impurities, density) in [(1.0, 40, 1.4), (5.0, 10, 1.0), (3.0, 20, 1.1)] {
        let mut spec = Spec::new(0.9, 10.0);
        spec.sigma_ratio = sigma_ratio;
        spec.impurities = impurities;
        spec.density = density;
        let limit = densest(&spec);
        spec.density = limit;
        assert!(spec.validate().is_ok(), "σ0 {sigma_ratio}: {limit}");
        spec.density = limit * 1.01;
        assert_eq!(densest(&spec), limit, "σ0 {sigma_ratio}");
    }
}

/// By default the impurities hold at most 1 % of the fluid's energy by the theory: N/100 of
/// them at equipartition (α = α0 = 1: T0/T = 1), fewer in the normal phase (α = 0.9, m0/m =
/// 10: T0/T = 1.6), one in the ordered phase (α = 0.7, m0/m = 15.6: T0/T ≈ 36); and they exclude
/// at most 1 % of the fluid's volume: one of σ0 = 5σ (σ̄³ = 27), five of σ0 = 3σ (σ̄³ = 8).
#[test]
fn default_impurities_hold_one_percent_of_the_energy() {
    for (sigma_ratio, expected) in [(5.0, 1), (3.0, 5)] {
        let spec = Spec {
            sigma_ratio,
            ..Spec::new(1.0, 4.0)
        };
        let config = spec.validate().expect("valid");
        assert_eq!(config.default_impurities(), expected, "σ0 {sigma_ratio}");
    }
    for (alpha, mass_ratio) in [(1.0, 4.0), (0.9, 10.0), (0.7, 15.6)] {
        let config = Spec::new(alpha, mass_ratio).validate().expect("valid");
        let k = config.default_impurities();
        let params = Params::new(config.xi_theory(), config.h()).expect("valid");
        let ratio = mass_ratio * hcs_model::maxent::stationary(params).phi;
        let share = |k: u64| k as f64 * ratio / 4000.0;
        match alpha {
            1.0 => assert_eq!(k, 40),
            0.7 => assert_eq!(k, 1, "T0/T {ratio}"),
            _ => assert!(
                share(k) <= 0.01 && share(k + 1) > 0.01 && k < 40,
                "{k} {ratio}"
            ),
        }
    }
}

/// A box whose impurities are far wider than the fluid's cells: `fluid` spheres at `density`
/// and three impurities of σ0 = `sigma_ratio`, in a grid of their own (k ≥ 2). They are as
/// heavy as a fluid particle, so that they cross their cells' faces often.
fn nested(fluid: u64, density: f64, sigma_ratio: f64) -> Config {
    let config = Spec {
        sigma_ratio,
        alpha0: 0.8,
        mass_ratio: 1.0,
        ..spec(0.7, fluid, 3, density)
    }
    .validate()
    .expect("valid");
    assert!(config.nest() >= 2, "k = {}", config.nest());
    config
}

/// The same box with its impurities in the fluid's grid of M³ cells (k = 1), as every box was
/// before the impurities had a grid of their own.
fn one_grid(config: &Config) -> Physics {
    Physics {
        cells: config.cells(),
        nest: 1,
        ..config.physics()
    }
}

/// Impurities in a grid of their own meet the fluid particles they meet in one grid with the
/// fluid: from the same start the two boxes run the same collisions, their velocities the same
/// to round-off (the times are predicted at other events, so they differ in the last bits, and
/// the chaotic dynamics amplifies that about tenfold a collision a particle: to ~1e-9 over the
/// 2 collisions a particle here; a missed collision would part the two at once).
#[test]
fn impurities_in_their_own_grid_meet_what_they_meet_in_one_grid() {
    let config = nested(500, 0.05, 8.0);
    let mut apart = start(&config, 8);
    let mut one = start_on::<Heap>(&config, 8, one_grid(&config));
    for _ in 0..2 {
        run_events(&mut apart, 500);
        run_events(&mut one, 500);
        apart.rebuild(1.2);
        one.rebuild(1.2);
    }
    assert!(apart.counts().impurity > 50, "{:?}", apart.counts());
    same_velocities(&apart, &one, 503);
}

/// Asserts that particles 0..`n` of two boxes have the same velocities within 1e-8 v_rms.
fn same_velocities(a: &System, b: &System, n: usize) {
    let v_rms = a.v_rms();
    for i in 0..n {
        let d = events::sub(a.velocity(i), b.velocity(i));
        assert!(
            events::dot(d, d).sqrt() < 1e-8 * v_rms,
            "particle {i}: {d:?}"
        );
    }
}

/// With the impurities in a grid of their own no collision is missed, at low density (n σ³ =
/// 0.05, σ0 = 8σ: k = 3) and in a dense box (n σ³ = 0.5, σ0 = 3σ: k = 2), where many events
/// happen at contact: after every event every pair's collision is no earlier than one of its
/// particles' next events, and nothing overlaps (checked at every 10th). The impurities' grid
/// has 4 cells a side or more, so that a crossing brings new cells into reach.
#[test]
fn impurities_in_their_own_grid_miss_no_collision() {
    for (fluid, density, sigma_ratio) in [(300, 0.05, 8.0), (300, 0.5, 3.0)] {
        let config = nested(fluid, density, sigma_ratio);
        assert!(config.cells() >= 4, "{}", config.cells());
        let mut sys = start(&config, 9);
        for event in 0..1_000 {
            sys.step();
            assert_eq!(sys.missed_pair(), None, "n σ³ {density}: event {event}");
            if event % 10 == 0 {
                let worst = sys.worst_overlap();
                assert!(
                    worst > -1e-10,
                    "n σ³ {density}: event {event}: overlap {worst}"
                );
            }
        }
        assert!(sys.counts().impurity > 10, "{:?}", sys.counts());
    }
}

#[test]
fn the_crossings_a_collision_are_as_estimated() {
    // Elastic, so the fluid stays Maxwellian at T0 = T, as the estimate assumes; at n σ³ =
    // 0.002 the crossings are about 70 a collision.
    for (density, collisions) in [(0.05, 20_000), (0.002, 5_000)] {
        let config = small(1.0, 1.0, density);
        let mut sys = start(&config, 0);
        run_events(&mut sys, collisions);
        let counts = sys.counts();
        let measured = counts.crossings as f64 / (counts.fluid + counts.impurity) as f64;
        let estimated = config.events_per_collision() - 1.0;
        assert!(
            (measured / estimated - 1.0).abs() < 0.1,
            "n σ³ = {density}: {measured} crossings a collision, estimated {estimated}"
        );
    }
}

#[test]
fn equipartition_in_a_box_at_zero_momentum() {
    let mut spec = Spec::new(1.0, 1.0);
    spec.impurities = 40;
    // Equal masses share the recoil equally: φ̄ = 1 exactly.
    assert_eq!(spec.validate().expect("valid").equipartition(), 1.0);
    // Heavier impurities recoil less: below m/m0 by about m0/(N m) + …, m/m0 as N → ∞.
    spec.mass_ratio = 4.0;
    let at = |fluid: u64| {
        Spec { fluid, ..spec }
            .validate()
            .expect("valid")
            .equipartition()
    };
    // N = 4000, K = 40: M = 4160 m, (1 − 4/4160)/(1 − 1/4160)/4 = 4156/(4 · 4159) = 1039/4159.
    assert!((at(4000) - 1039.0 / 4159.0).abs() < 1e-15, "{}", at(4000));
    assert!((at(4_000_000) - 0.25).abs() < 2e-7, "{}", at(4_000_000));
}
