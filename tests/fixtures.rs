//! Small drawings compared cell by cell with `Buffer::with_lines`: a slider panel, a chart's
//! axes and a legend, each alone, so that a change to one of them shows here, in a dozen
//! lines, before it shows in every frame snapshot. Symbols only (styles are the theme tests').

use hcs::chart::text::{Look, Plotted};
use hcs::chart::{AxisSpec, Curve, Panel, Role, Scale, Stroke};
use hcs::dashboard::render::{Ctx, controls};
use hcs::dashboard::update::preset_knobs;
use hcs::dashboard::{App, MarkerKind};
use hcs::theme::{BUILTIN, Theme};
use hcs_model::params::Collision;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

fn theme() -> Theme {
    let (name, text) = BUILTIN[0];
    Theme::parse(name, text, None).unwrap()
}

/// `buf` with every style dropped: the symbols alone, as `Buffer::with_lines` writes them.
fn symbols(buf: &Buffer) -> Buffer {
    let mut plain = Buffer::empty(buf.area);
    for (to, from) in plain.content.iter_mut().zip(&buf.content) {
        to.set_symbol(from.symbol());
    }
    plain
}

/// A chart of `panel` drawn in 7-bit ASCII into `w`×`h` cells.
fn chart(panel: &Panel, w: u16, h: u16) -> Buffer {
    let theme = theme();
    let area = Rect::new(0, 0, w, h);
    let mut buf = Buffer::empty(area);
    let look = Look {
        theme: &theme,
        marker: MarkerKind::Ascii,
    };
    Plotted::new(panel).render(area, &mut buf, &look);
    symbols(&buf)
}

fn panel(curves: Vec<Curve>) -> Panel {
    Panel {
        equal_scale: false,
        short_title: None,
        note: None,
        title: "phi_s".into(),
        x: AxisSpec {
            label: "h".into(),
            scale: Scale::Linear,
            bounds: [0.0, 1.0],
        },
        y: AxisSpec {
            label: "phi".into(),
            scale: Scale::Log,
            bounds: [1e-2, 1.0],
        },
        curves,
        marks: Vec::new(),
        marks_label: None,
        now: None,
    }
}

/// The axes of [`panel`] in 30×9 cells: log y with a label per decade, linear x with ticks at
/// 0, 0.5, 1 (labelled as far as they fit), the axis titles in the bottom border.
const AXES: [&str; 9] = [
    "┌ phi_s ─────────────────────┐",
    "│ 1e0┤                       │",
    "│    │                       │",
    "│1e-1┤                       │",
    "│    │                       │",
    "│1e-2┤                       │",
    "│    └┬──────────┬──────────┬│",
    "│     0         0.5       1.0│",
    "└ ^ phi ──────────────── h > ┘",
];

#[test]
fn axes() {
    assert_eq!(chart(&panel(Vec::new()), 30, 9), Buffer::with_lines(AXES));
}

/// In ASCII each curve is drawn in its legend sample's character: a solid line in `*`, a
/// dashed one in `-`, so that without colour they stay apart where they run.
#[test]
fn ascii_curves_are_drawn_in_their_own_characters() {
    let curve = |y: f64, stroke| Curve {
        role: Role::Auto,
        label: String::new(),
        params: Vec::new(),
        stroke,
        points: vec![[0.0, y], [1.0, y]],
    };
    let drawn = chart(
        &panel(vec![curve(0.5, Stroke::Solid), curve(0.02, Stroke::Dashed)]),
        30,
        9,
    );
    // The plot's cells, right of the y axis.
    let row = |y: u16| (6..29).map(|x| drawn[(x, y)].symbol()).collect::<String>();
    let rows: Vec<String> = (1..6).map(row).collect();
    let solid = rows.iter().find(|r| r.contains('*')).expect("a row of *");
    let dashed = rows.iter().find(|r| r.contains('-')).expect("a row of -");
    assert!(!solid.contains('-') && !dashed.contains('*'), "{rows:#?}");
}

#[test]
fn legend() {
    // Points below the y range: nothing is plotted, the legend alone is drawn.
    let curve = |label: &str, stroke| Curve {
        role: Role::Auto,
        label: label.into(),
        params: Vec::new(),
        stroke,
        points: vec![[0.0, 1e-9], [1.0, 1e-9]],
    };
    let curves = vec![
        curve("theory", Stroke::Solid),
        curve("Monte Carlo", Stroke::Dashed),
    ];
    // Over the axes, in the emptiest corner (all are: the first, top right), each stroke's
    // sample and name.
    let mut want = AXES;
    want[1] = "│ 1e0┤         ** theory     │";
    want[2] = "│    │         -- Monte Carlo│";
    assert_eq!(chart(&panel(curves), 30, 9), Buffer::with_lines(want));
}

/// The parameter panel at the first preset (ξ* = 0.9, h = 10⁻²).
#[test]
fn sliders() {
    let knobs = preset_knobs(0, &Collision::default(), 1.0);
    let app = App::new(
        knobs,
        Collision::default(),
        vec![theme()],
        0,
        MarkerKind::Ascii,
    );
    let theme = theme();
    let area = Rect::new(0, 0, 40, 7);
    let mut buf = Buffer::empty(area);
    controls::render(&app, area, &mut buf, &Ctx::of(&app, &theme));
    // The focus mark, each name and value, the track filled to the knob, h's end stop 0 and
    // the lock L on the locked ξ*.
    let want = Buffer::with_lines([
        "┌ Parameters ──────────────────────────┐",
        "│>xi*    0.9000 ━━━━━━●────────────── L│",
        "│ h     1.00e-2 0━━━━━━━━━━━━━━●─────  │",
        "│ alpha  0.9742 ━━━━━━━━━━━━━━━━━━━●─  │",
        "│ phi0    1.000 ━━━━━━━━━━━●─────────  │",
        "│ L lock: xi* (l toggles)              │",
        "└──────────────────────────────────────┘",
    ]);
    assert_eq!(symbols(&buf), want);
}
