//! Dashboard speed: one slider step (recompute what changed and render the whole dashboard
//! into a 160×48 buffer), the first frame, and the bytes a step writes to the terminal.
//!
//! Targets: a step ≤ 2 ms median; the first frame ≤ 100 ms; ≤ 16 KB per step at
//! 120×40. The byte counts are printed once (they are exact, not timed): run
//! `cargo bench --bench dashboard` and read the `bytes per step` lines.

use criterion::{Criterion, criterion_group, criterion_main};
use hcs::dashboard::app::Control;
use hcs::dashboard::render;
use hcs::dashboard::update::{Action, preset_knobs, update};
use hcs::dashboard::{App, MarkerKind};
use hcs::theme::{BUILTIN, Theme};
use hcs_model::params::Collision;
use ratatui::backend::CrosstermBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{BeginSynchronizedUpdate, EndSynchronizedUpdate};
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};
use std::cell::Cell;
use std::hint::black_box;
use std::io::{self, Write};
use std::rc::Rc;

fn app() -> App {
    let themes = BUILTIN
        .iter()
        .map(|(n, t)| Theme::parse(n, t, None).unwrap())
        .collect();
    let c = Collision::default();
    App::new(preset_knobs(0, &c, 1.0), c, themes, 0, MarkerKind::Braille)
}

/// One step of `control` back and forth (so the state stays bounded), then a full render.
fn step_and_render(app: &mut App, dir: &mut i8, buf: &mut Buffer) {
    update(
        app,
        Action::Step {
            dir: *dir,
            coarse: false,
        },
    );
    *dir = -*dir;
    let area = buf.area;
    render::render(app, area, buf);
}

fn slider_steps(c: &mut Criterion) {
    let area = Rect::new(0, 0, 160, 48);
    for (name, control) in [
        ("step xi (all charts) 160x48", Control::Xi),
        ("step h (point, decay, msd) 160x48", Control::H),
        ("step phi0 (decay only) 160x48", Control::Phi0),
        ("step alpha (all charts) 160x48", Control::Alpha),
    ] {
        let mut a = app();
        update(&mut a, Action::Select(control));
        let mut buf = Buffer::empty(area);
        let mut dir = 1;
        c.bench_function(name, |b| {
            b.iter(|| step_and_render(black_box(&mut a), &mut dir, &mut buf));
        });
    }
    let a = app();
    let mut buf = Buffer::empty(area);
    c.bench_function("render only (nothing changed) 160x48", |b| {
        b.iter(|| render::render(black_box(&a), area, &mut buf));
    });
}

fn first_frame(c: &mut Criterion) {
    let area = Rect::new(0, 0, 120, 40);
    c.bench_function("first frame: build the app and render 120x40", |b| {
        b.iter(|| {
            let a = app();
            let mut buf = Buffer::empty(area);
            render::render(&a, area, &mut buf);
            black_box(buf);
        });
    });
}

/// A writer that only counts the bytes written to it.
#[derive(Clone, Default)]
struct Count(Rc<Cell<usize>>);

impl Write for Count {
    fn write(&mut self, b: &[u8]) -> io::Result<usize> {
        self.0.set(self.0.get() + b.len());
        Ok(b.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Bytes the crossterm backend writes for one step after a first frame, with the
/// synchronized-update brackets the live loop adds.
fn bytes_per_step(control: Control, w: u16, h: u16) -> usize {
    let count = Count::default();
    let backend = CrosstermBackend::new(count.clone());
    let options = TerminalOptions {
        viewport: Viewport::Fixed(Rect::new(0, 0, w, h)),
    };
    let mut terminal = Terminal::with_options(backend, options).unwrap();
    let mut a = app();
    update(&mut a, Action::Select(control));
    terminal.draw(|f| render::draw(f, &a)).unwrap();
    count.0.set(0);
    update(
        &mut a,
        Action::Step {
            dir: 1,
            coarse: false,
        },
    );
    execute!(terminal.backend_mut(), BeginSynchronizedUpdate).unwrap();
    terminal.draw(|f| render::draw(f, &a)).unwrap();
    execute!(terminal.backend_mut(), EndSynchronizedUpdate).unwrap();
    count.0.get()
}

fn report_bytes(_: &mut Criterion) {
    for control in [Control::Xi, Control::H, Control::Alpha, Control::Phi0] {
        println!(
            "bytes per step at 120x40, {control:?}: {}",
            bytes_per_step(control, 120, 40)
        );
    }
}

criterion_group!(benches, slider_steps, first_frame, report_bytes);
criterion_main!(benches);
