//! The dynamics scene: its drawing (snapshot), its theory curves are the model's functions, its
//! Monte Carlo points are `hcs mc`'s results for the same runs (tests/dashboard_mc.rs checks
//! that only the shown scene runs).

mod common;

use hcs::dashboard::App;
use hcs::dashboard::render::frame;
use hcs::dashboard::save::scene_data;
use hcs::dashboard::scenes::Scene;
use hcs::dashboard::scenes::dynamics::{CRITICAL_H, theory};
use hcs::dashboard::scenes::simulation::{XI, spec};
use hcs::monte_carlo::{self, Control, Shard};
use hcs::snapshot::plain;
use hcs_model::fokker_planck::{DEFAULT_CELLS, FokkerPlanck};
use hcs_model::maxent;
use hcs_model::params::Params;

/// The dashboard at (ξ*, h) showing the dynamics scene.
fn app_at(xi: f64, h: f64) -> App {
    common::dashboard_at(Scene::Dynamics, xi, h)
}

/// The finished scene at ξ* = 1, h = 0.3 (cheap runs; seeded, so the drawing is fixed).
#[test]
fn snapshot_when_done() {
    let mut app = app_at(1.0, 0.3);
    assert!(plain(&frame(&app, 120, 40)).contains("MC 0/"));
    app.poll_background(true);
    insta::assert_snapshot!("dynamics_120x40", plain(&frame(&app, 120, 40)));
    let small = plain(&frame(&app, 60, 20));
    assert!(small.contains("relaxation rate"), "{small}");
    // The rate against h at ξ* = 1: a point at every h of the critical runs, the bars at ± σ.
    let panels = scene_data(&app).panels;
    let critical = &panels[4];
    let xs: Vec<f64> = critical.marks.iter().map(|m| m.x).collect();
    assert_eq!(xs, CRITICAL_H);
    let bars = &critical.curves.last().unwrap().points;
    for (i, m) in critical.marks.iter().enumerate() {
        assert!(bars[3 * i][1] < m.y && m.y < bars[3 * i + 1][1], "{m:?}");
    }
}

#[test]
fn theory_curves_are_the_model_functions() {
    let h = 0.01;
    let [rates, diffusion] = theory(h);
    for p in &rates[0].points {
        let fp = FokkerPlanck::new(p[0], h, DEFAULT_CELLS).unwrap();
        assert_eq!(p[1], fp.relaxation_rate(), "λ1 at {}", p[0]);
    }
    for p in &rates[1].points {
        let st = maxent::stationary(Params::new(p[0], h).unwrap());
        assert_eq!(p[1], st.inv_tau(), "1/τ* at {}", p[0]);
    }
    for p in &diffusion[0].points {
        let st = maxent::stationary(Params::new(p[0], h).unwrap());
        let omega = hcs_model::diffusion::omega_d(&st);
        assert_eq!(p[1], 1.0 / (3.0 * omega), "D* at {}", p[0]);
    }
}

/// The rate and D* marks are `hcs mc`'s for the scene's runs, and the bars are ± σ.
#[test]
fn monte_carlo_points_are_those_of_hcs_mc() {
    let h = 0.3;
    let mut app = app_at(0.5, h);
    app.poll_background(true);
    let panels = scene_data(&app).panels;
    let (rates, d_stars) = (&panels[0].marks, &panels[1].marks);
    let mut expected = (Vec::new(), Vec::new());
    for &xi in &XI {
        let config = spec(xi, h).validate().unwrap();
        let s = monte_carlo::run(&config, Shard::ALL, &Control::new())
            .unwrap()
            .summary()
            .unwrap();
        if let Some(r) = s.relaxation_rate {
            expected.0.push((xi, r));
        }
        if let Some(d) = s.d_star {
            expected.1.push((xi, d));
        }
    }
    let got = |marks: &[hcs::figures::Mark]| -> Vec<(f64, f64)> {
        marks.iter().map(|m| (m.x, m.y)).collect()
    };
    assert_eq!(got(rates), expected.0);
    assert_eq!(got(d_stars), expected.1);
    assert!(!expected.0.is_empty() && !expected.1.is_empty());
}
