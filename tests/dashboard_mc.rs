//! The simulation scene: it draws at small and large sizes, its theory curves are the model's
//! functions, its Monte Carlo points are `hcs mc`'s results for the same runs, changing h
//! cancels the worker and hiding the scene pauses it.

mod common;

use hcs::dashboard::app::Control as Knob;
use hcs::dashboard::render::frame;
use hcs::dashboard::save::scene_data;
use hcs::dashboard::scenes::Scene;
use hcs::dashboard::scenes::simulation::{XI, spec, theory};
use hcs::dashboard::update::{preset_knobs, set};
use hcs::dashboard::{App, MarkerKind};
use hcs::figures::Panel;
use hcs::monte_carlo::{self, Control, Shard};
use hcs::snapshot::plain;
use hcs::theme::Theme;
use hcs_model::params::{Collision, Params};
use hcs_model::{deterministic, fokker_planck, maxent};

/// The dashboard at (ξ*, h) showing the simulation scene.
fn app_at(xi: f64, h: f64) -> App {
    common::dashboard_at(Scene::Simulation, xi, h)
}

fn panels(app: &App) -> Vec<Panel> {
    scene_data(app).panels
}

#[test]
fn draws_at_small_and_large_sizes_while_running_and_when_done() {
    let mut app = app_at(1.1, 0.3);
    for (w, h) in [(60, 20), (120, 40)] {
        let text = plain(&frame(&app, w, h));
        assert!(text.contains("simulation"), "{text}");
    }
    app.poll_background(true);
    for (w, h) in [(60, 20), (120, 40)] {
        let text = plain(&frame(&app, w, h));
        assert!(text.contains("Monte Carlo"), "{text}");
    }
}

#[test]
fn theory_curves_are_the_model_functions() {
    let h = 0.01;
    let curves = theory(h);
    assert_eq!(curves.len(), 3);
    for p in &curves[0].points {
        let want = maxent::stationary(Params::new(p[0], h).unwrap()).phi;
        assert_eq!(p[1], want, "max-entropy at {}", p[0]);
    }
    for p in &curves[1].points {
        assert_eq!(p[1], fokker_planck::stationary_mean(p[0], h).unwrap());
    }
    for p in &curves[2].points {
        let want = deterministic::phi_0s(p[0]);
        if want > 0.0 {
            assert_eq!(p[1], want);
        } else {
            assert!(p[1].is_nan(), "φ_0s = 0 is a break on the log axis");
        }
    }
}

#[test]
fn monte_carlo_points_are_those_of_hcs_mc() {
    let h = 0.3;
    let mut app = app_at(0.0, h);
    app.poll_background(true);
    let p = panels(&app);
    let (marks, bars) = (&p[0].marks, &p[0].curves[3].points);
    assert_eq!(marks.len(), XI.len());
    for (i, &xi) in XI.iter().enumerate() {
        let config = spec(xi, h).validate().unwrap();
        let s = monte_carlo::run(&config, Shard::ALL, &Control::new())
            .unwrap()
            .summary()
            .unwrap();
        assert_eq!((marks[i].x, marks[i].y), (xi, s.phi_mean));
        assert!(s.phi_mean_err > 0.0 && s.phi_mean_err.is_finite());
        // The bar is φ̄ ± σ (its lower end may be clamped at the axis bottom).
        assert_eq!(bars[3 * i + 1], [xi, s.phi_mean + s.phi_mean_err]);
        assert!(bars[3 * i][1] >= s.phi_mean - s.phi_mean_err);
    }
    // The histogram run at the current ξ* = 0 agrees with equipartition φ_s = h/(1 − h)
    // (2.8a, exact at ξ* = 0 for every theory) within 4σ.
    let config = spec(0.0, h).validate().unwrap();
    let s = monte_carlo::run(&config, Shard::ALL, &Control::new())
        .unwrap()
        .summary()
        .unwrap();
    let want = maxent::stationary(Params::new(0.0, h).unwrap()).phi;
    assert!(
        (s.phi_mean - want).abs() < 4.0 * s.phi_mean_err,
        "{} ± {} vs {want}",
        s.phi_mean,
        s.phi_mean_err
    );
    let hist = &p[1].curves;
    assert_eq!(hist[0].label, "P_s (Fokker–Planck, O(h))");
    assert_eq!(hist[1].label, "Monte Carlo");
    let w = s.hist_bin_width;
    for (j, &d) in s.hist_density.iter().enumerate() {
        assert_eq!(hist[1].points[2 * j], [j as f64 * w, d]);
    }
}

#[test]
fn at_h_zero_a_message_replaces_the_monte_carlo() {
    let app = app_at(1.1, 0.0);
    let p = panels(&app);
    assert!(p[0].title.contains("needs h > 0"), "{}", p[0].title);
    assert!(p[0].marks.is_empty());
    let text = plain(&frame(&app, 120, 40));
    assert!(text.contains("h > 0"), "{text}");
}

/// Changing h restarts the sweep; hiding the scene pauses its runs (no work while hidden) and
/// keeps what they received: shown again at the same parameters they go on where they stopped
/// (they used to restart from scratch). The worker's own cancellation is a unit test of the
/// scene's module.
#[test]
fn changing_h_restarts_the_monte_carlo_and_hiding_the_scene_pauses_it() {
    let mut app = app_at(1.1, 1e-3);
    let progress = |app: &App| panels(app)[0].title.clone();
    assert!(progress(&app).contains("MC 0/"), "{}", progress(&app));
    let c = Collision::default();
    set(&mut app.knobs, &c, Knob::H, 2e-3).unwrap();
    app.refresh();
    assert!(progress(&app).contains("h = 2e-3, MC 0/"));
    // Blocks received (of the runs still going, which are all of them here).
    let received = |app: &App| app.scenes[Scene::Simulation.index()].progress().unwrap().0;
    while received(&app) < 2 {
        app.scenes[Scene::Simulation.index()].poll(false);
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    app.open_scene(Scene::MaxEntropy, None);
    let runs = |app: &mut App| {
        app.scenes[Scene::Simulation.index()]
            .runs()
            .unwrap()
            .working()
    };
    assert!(!runs(&mut app), "nothing runs when hidden");
    app.scenes[Scene::Simulation.index()].poll(true);
    let kept = received(&app);
    assert!(kept >= 2, "{}", progress(&app));
    app.open_scene(Scene::Simulation, None);
    assert!(runs(&mut app), "shown again, it goes on");
    assert!(received(&app) >= kept, "{}: kept {kept}", progress(&app));
    assert!(progress(&app).contains("h = 2e-3"), "{}", progress(&app));
}

/// Only the shown scene runs the Monte Carlo (the simulation scene and the dynamics scene):
/// other scenes' refreshes start nothing.
#[test]
fn other_scenes_never_start_the_monte_carlo() {
    // The sweep and the run at the current ξ*; the dynamics scene's runs at ξ* = 1 too.
    for (mc, started) in [(Scene::Simulation, 2), (Scene::Dynamics, 3)] {
        let c = Collision::default();
        let k = preset_knobs(0, &c, 1.0);
        let mut app = App::new(k, c, vec![Theme::builtin_default()], 0, MarkerKind::Braille);
        let runs = |app: &App| {
            app.scenes[mc.index()]
                .computes()
                .into_iter()
                .find(|(n, _)| *n == "monte-carlo")
                .unwrap()
                .1
        };
        for scene in Scene::ALL.iter().filter(|s| **s != mc) {
            app.open_scene(*scene, None);
            set(&mut app.knobs, &c, Knob::H, 0.2).unwrap();
            app.refresh();
        }
        assert_eq!(runs(&app), 0, "{mc:?}");
        app.open_scene(mc, None);
        assert_eq!(runs(&app), started, "{mc:?}");
        app.refresh();
        assert_eq!(runs(&app), started, "unchanged knobs: nothing restarts");
        app.open_scene(Scene::MaxEntropy, None);
        assert!(
            !app.scenes[mc.index()].runs().unwrap().working(),
            "nothing runs when hidden"
        );
    }
}

/// While the scene's runs fill in, the title bar says how far they are; a scene without runs
/// says nothing of it.
#[test]
fn the_title_bar_shows_the_runs_progress() {
    let app = app_at(1.1, 1e-3);
    let bar = |app: &App| {
        plain(&frame(app, 120, 40))
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    let shown = bar(&app);
    let progress = shown
        .split(" MC ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next());
    let (got, all) = progress
        .and_then(|p| p.split_once('/'))
        .map(|(g, a)| (g.parse::<usize>().unwrap(), a.parse::<usize>().unwrap()))
        .unwrap_or_else(|| panic!("no 'MC got/all' in {shown:?}"));
    assert!(got < all && all > 0, "{shown}");
    let other = common::dashboard_at(Scene::MaxEntropy, 1.1, 1e-3);
    assert!(!bar(&other).contains(" MC "), "{}", bar(&other));
}

/// The title bar's `MC received/asked` counts every run of the scene until the last ends: as
/// one run finishes (the P(φ) run at the current ξ* usually before the sweep) neither number
/// drops, which would read as a restart.
#[test]
fn the_runs_progress_never_goes_back() {
    let mut app = app_at(1.1, 0.3);
    let scene = Scene::Simulation.index();
    let mut last = (0, 0);
    while let Some(now) = app.scenes[scene].progress() {
        assert!(now.0 >= last.0 && now.1 >= last.1, "{last:?} then {now:?}");
        assert!(now.0 <= now.1, "{now:?}");
        last = now;
        app.scenes[scene].poll(false);
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    assert!(last.1 > 0, "the runs were seen going");
}
