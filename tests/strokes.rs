//! Curves told apart without colour: with the monochrome theme, or any theme with colour off
//! (`--color never`, NO_COLOR), every named curve of every chart of every scene and figure has a
//! stroke of its own, and the chart's legend shows each entry with its own stroke sample, no two
//! alike.

use hcs::chart::text::{Look, Plotted};
use hcs::dashboard::app::Control;
use hcs::dashboard::scenes::Scene;
use hcs::dashboard::update::{preset_knobs, set};
use hcs::dashboard::{App, MarkerKind, save};
use hcs::figures::{self, Live, Panel};
use hcs::theme::{BUILTIN, Theme};
use hcs_model::params::Collision;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

/// Every panel a user can see: each scene's (the figure scene at every figure) at points in
/// both phases and at the transition, at two fields.
fn every_panel() -> Vec<(String, Panel)> {
    let mut out = Vec::new();
    let c = Collision::default();
    for (xi, h) in [(0.9, 1e-2), (1.0, 1e-3), (1.2, 1e-2)] {
        let mut k = preset_knobs(0, &c, 1.0);
        set(&mut k, &c, Control::Xi, xi).unwrap();
        set(&mut k, &c, Control::H, h).unwrap();
        let mut app = App::new(k, c, vec![Theme::builtin_default()], 0, MarkerKind::Braille);
        app.headless();
        for scene in Scene::ALL {
            // The Monte Carlo runs once (its curves are the same at every point).
            if scene == Scene::Simulation && xi != 0.9 {
                continue;
            }
            let figs: Vec<Option<u8>> = if scene == Scene::Figure {
                (1..=figures::COUNT).map(Some).collect()
            } else {
                vec![None]
            };
            for fig in figs {
                app.open_scene(scene, fig);
                app.poll_background(true);
                let d = save::scene_data(&app);
                for (i, p) in d.panels.into_iter().enumerate() {
                    out.push((format!("{} panel {i} at xi={xi} h={h}", d.scene), p));
                }
            }
        }
    }
    let printed = (1..=figures::COUNT).flat_map(|n| {
        let at = Live {
            xi: 1.1,
            h: 1e-3,
            phi0: 1.0,
        };
        figures::live(n, &at)
            .unwrap()
            .panels
            .into_iter()
            .enumerate()
            .map(move |(i, p)| (format!("fig{n} panel {i}"), p))
    });
    out.extend(printed);
    out
}

fn colourless() -> Vec<Theme> {
    let mono = BUILTIN.iter().find(|(n, _)| *n == "monochrome").unwrap();
    vec![
        Theme::parse(mono.0, mono.1, None).unwrap(),
        Theme::builtin_default().without_color(),
    ]
}

#[test]
fn without_colour_every_curve_and_legend_entry_has_its_own_stroke() {
    let panels = every_panel();
    assert!(panels.len() > 40, "{}", panels.len());
    for theme in colourless() {
        for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
            let look = Look {
                theme: &theme,
                marker,
            };
            for (what, panel) in &panels {
                let plotted = Plotted::new(panel);
                let plot = plotted.plot(&look);
                // The legend's stroke rows (the marks' error bars are the marks' row, ○).
                let named = plot.legend_entries();
                let mut samples: Vec<String> =
                    named.iter().map(|s| s.sample(look.unicode())).collect();
                samples.sort_unstable();
                samples.dedup();
                assert_eq!(
                    samples.len(),
                    named.len(),
                    "{what} ({}): {:?}",
                    theme.name,
                    named
                        .iter()
                        .map(|s| (&s.name, s.stroke))
                        .collect::<Vec<_>>()
                );
                // Drawn large, the legend shows every entry after its own sample.
                let area = Rect::new(0, 0, 160, 48);
                let mut buf = Buffer::empty(area);
                plotted.render(area, &mut buf, &look);
                let text = hcs::snapshot::plain(&buf);
                for s in &named {
                    let entry = format!("{} {}", s.sample(look.unicode()), s.name);
                    assert!(
                        text.contains(&entry),
                        "{what}: no legend entry {entry:?}\n{text}"
                    );
                }
            }
        }
    }
}
