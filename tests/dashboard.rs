//! The dashboard without a terminal: rendering at several sizes, insta snapshots of the whole
//! dashboard for every preset, per-cell theme styles, the update logic through `App`, and the
//! input mapping.
//!
//! Snapshots live in tests/snapshots/. A mismatch fails the test; run with INSTA_UPDATE=no in
//! CI so that nothing is written, and review changes locally with `cargo insta review`.

mod common;

use hcs::chart::ascii::ascii_of;
use hcs::dashboard::app::{Control, PRESETS};
use hcs::dashboard::render::frame;
use hcs::dashboard::render::layout;
use hcs::dashboard::update::{Action, Effect, Outcome, preset_knobs, update};
use hcs::dashboard::{App, Lock, MarkerKind, input};
use hcs::snapshot::plain;
use hcs::theme::Role;
use hcs::theme::{BUILTIN, Theme};
use hcs_model::params::Collision;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::Rect;
use ratatui::style::Color;

fn themes() -> Vec<Theme> {
    BUILTIN
        .iter()
        .map(|(n, t)| Theme::parse(n, t, None).unwrap())
        .collect()
}

fn app_at(preset: usize, marker: MarkerKind) -> App {
    let knobs = preset_knobs(preset, &Collision::default(), 1.0);
    let mut app = App::new(knobs, Collision::default(), themes(), 0, marker);
    app.size = (120, 40);
    app
}

fn text(app: &App, w: u16, h: u16) -> String {
    plain(&frame(app, w, h))
}

fn key(code: KeyCode) -> Event {
    Event::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

fn press(app: &mut App, code: KeyCode) -> Outcome {
    input::handle(app, &key(code))
}

#[test]
fn every_size_from_the_minimum_up_draws_the_whole_dashboard() {
    let app = app_at(0, MarkerKind::Braille);
    for (w, h) in [
        (60, 20),
        (80, 24),
        (120, 40),
        (160, 48),
        (300, 100),
        (400, 120),
    ] {
        let t = text(&app, w, h);
        assert_eq!(t.lines().count(), usize::from(h));
        for needle in [
            "Parameters",
            "Readouts",
            "ξ*",
            "φ̄_s",
            "τ*",
            "ω_D",
            "D*",
            "δ",
            "m0/m",
            "ε0/ε",
        ] {
            assert!(t.contains(needle), "{w}x{h} lacks {needle}:\n{t}");
        }
        assert!(!t.contains("too small"), "{w}x{h}");
    }
    let big = text(&app, 120, 40);
    for title in [
        "Order parameter",
        "Free-energy decay",
        "Relaxation time",
        "Mean square displacement MSD(s)",
    ] {
        assert!(big.contains(title), "120x40 lacks {title}:\n{big}");
    }
}

#[test]
fn below_the_minimum_a_message_replaces_the_dashboard() {
    let app = app_at(0, MarkerKind::Braille);
    for (w, h) in [(59, 20), (60, 19), (20, 5), (1, 1)] {
        let t = text(&app, w, h);
        if w >= 40 {
            assert!(
                t.contains("terminal too small (need 60×20)"),
                "{w}x{h}:\n{t}"
            );
        }
        assert!(!t.contains("Parameters"));
    }
    let t = text(&app, 0, 0);
    assert!(t.is_empty());
}

#[test]
fn snapshots_of_every_preset() {
    for (i, p) in PRESETS.iter().enumerate() {
        let app = app_at(i, MarkerKind::Braille);
        insta::assert_snapshot!(format!("preset_{i}_120x40"), text(&app, 120, 40), p.name);
    }
}

#[test]
fn snapshots_at_the_minimum_and_large_sizes_and_in_ascii() {
    let app = app_at(0, MarkerKind::Braille);
    insta::assert_snapshot!("preset_0_60x20", text(&app, 60, 20));
    insta::assert_snapshot!("preset_0_300x100", text(&app, 300, 100));
    let ascii = app_at(2, MarkerKind::Ascii);
    insta::assert_snapshot!("preset_2_ascii_80x24", text(&ascii, 80, 24));
    let mut help = app_at(0, MarkerKind::Braille);
    update(&mut help, Action::ToggleHelp);
    insta::assert_snapshot!("help_overlay_60x20", text(&help, 60, 20));
}

#[test]
fn ascii_mode_is_pure_7_bit() {
    for (w, h) in [(60, 20), (120, 40), (300, 100)] {
        for p in 0..PRESETS.len() {
            let mut app = app_at(p, MarkerKind::Ascii);
            let t = text(&app, w, h);
            assert!(t.is_ascii(), "preset {p} at {w}x{h}:\n{t}");
            update(&mut app, Action::ToggleHelp);
            assert!(text(&app, w, h).is_ascii(), "help overlay at {w}x{h}");
        }
    }
    // A message that names a symbol (the lock's) spells it out.
    let mut app = app_at(0, MarkerKind::Ascii);
    update(&mut app, Action::ToggleLock);
    let t = text(&app, 120, 40);
    assert!(
        t.is_ascii() && t.contains("lock: alpha (moving h re-derives xi*)"),
        "{t}"
    );
}

#[test]
fn every_symbol_the_unicode_dashboard_draws_has_an_ascii_form() {
    for p in 0..PRESETS.len() {
        for marker in [MarkerKind::Braille, MarkerKind::Halfblock, MarkerKind::Dot] {
            let mut app = app_at(p, marker);
            update(&mut app, Action::ToggleHelp);
            for cell in frame(&app, 120, 40).content() {
                let s = cell.symbol();
                // Braille dots are drawn as `*`-dots in ASCII mode (Marker::Dot), not mapped.
                let c = s.chars().next().unwrap();
                // Labels (Greek, superscripts) have ASCII spellings of their own (Glyphs).
                let label = c.is_alphabetic() || "⁰¹²³⁴⁵⁶⁷⁸⁹⁻×∞".contains(c);
                if !s.is_ascii() && !label && !('\u{2800}'..='\u{28ff}').contains(&c) {
                    assert_ne!(ascii_of(s), "?", "{s:?} has no ASCII form");
                }
            }
        }
    }
}

/// The cell where `needle` starts in `buf`.
fn find(buf: &Buffer, needle: &str) -> (u16, u16) {
    let area = buf.area;
    for y in 0..area.height {
        let row: Vec<&str> = (0..area.width).map(|x| buf[(x, y)].symbol()).collect();
        // One cell a character, with its combining marks (U+0300 … U+036F) in the same cell.
        let mut n: Vec<String> = Vec::new();
        for c in needle.chars() {
            match n.last_mut() {
                Some(last) if ('\u{300}'..='\u{36f}').contains(&c) => last.push(c),
                _ => n.push(c.into()),
            }
        }
        for x in 0..row.len().saturating_sub(n.len() - 1) {
            if (0..n.len()).all(|i| row[x + i] == n[i]) {
                return (x as u16, y);
            }
        }
    }
    panic!("{needle:?} not drawn");
}

#[test]
fn each_theme_paints_each_role_where_it_belongs() {
    for (i, theme) in themes().iter().enumerate() {
        let mut app = app_at(0, MarkerKind::Braille);
        app.theme_index = i;
        let buf = frame(&app, 120, 40);
        let fg = |pos: (u16, u16)| buf[pos].fg;
        // The focused control's name (ξ*, focused at start).
        let (x, y) = find(&buf, "▶ξ*");
        assert_eq!(
            fg((x + 1, y)),
            theme.color(Role::Focus),
            "{} focus",
            theme.name
        );
        assert_eq!(
            fg((x - 1, y)),
            theme.color(Role::Border),
            "{} border",
            theme.name
        );
        let (x, y) = find(&buf, "Parameters");
        assert_eq!(fg((x, y)), theme.color(Role::Title), "{} title", theme.name);
        // The lock mark on ξ*.
        let (lx, ly) = (x + 32, y + 1);
        assert_eq!(buf[(lx, ly)].symbol(), "L");
        assert_eq!(fg((lx, ly)), theme.color(Role::Lock), "{} lock", theme.name);
        // The slider knob, its filled part and its track.
        let row: Vec<(u16, &str)> = (0..36).map(|c| (c, buf[(c, ly)].symbol())).collect();
        let knob = row.iter().find(|(_, s)| *s == "●").unwrap().0;
        assert_eq!(
            fg((knob, ly)),
            theme.color(Role::Marker),
            "{} knob",
            theme.name
        );
        assert_eq!(
            fg((knob - 1, ly)),
            theme.color(Role::Slider),
            "{} fill",
            theme.name
        );
        assert_eq!(
            fg((knob + 1, ly)),
            theme.color(Role::Track),
            "{} track",
            theme.name
        );
        // Every chart cell drawn by a curve has one of the curve colours; the φ̄_s legend
        // sample has the curve colour.
        let (x, y) = find(&buf, "━━ φ̄_s");
        assert_eq!(
            fg((x, y)),
            theme.color(Role::Curve),
            "{} legend",
            theme.name
        );
        let (x, y) = find(&buf, "┈┈ critical");
        assert_eq!(
            fg((x, y)),
            theme.color(Role::Asymptote),
            "{} asymptote",
            theme.name
        );
        // Background everywhere.
        let bg = theme.color(Role::Background);
        for y in 0..40 {
            for x in 0..120 {
                assert_eq!(buf[(x, y)].bg, bg, "{} background at {x},{y}", theme.name);
            }
        }
    }
}

#[test]
fn without_colour_every_cell_is_the_terminal_default() {
    let mut app = app_at(0, MarkerKind::Braille);
    app.theme_index = 2;
    app.color = false;
    let buf = frame(&app, 120, 40);
    for cell in buf.content() {
        assert_eq!((cell.fg, cell.bg), (Color::Reset, Color::Reset));
    }
    // The focused value is still marked without colour.
    let (x, y) = find(&buf, "▶ξ*");
    assert_eq!(buf[(x + 8, y)].symbol(), "0");
    assert!(
        buf[(x + 8, y)]
            .modifier
            .contains(ratatui::style::Modifier::REVERSED)
    );
}

#[test]
fn phi0_recomputes_only_the_decay_chart_and_nothing_recomputes_when_unchanged() {
    let mut app = app_at(0, MarkerKind::Braille);
    let before = app.scene_view().computes();
    let point = app.shared.point.computes;
    update(&mut app, Action::Select(Control::Phi0));
    update(
        &mut app,
        Action::Step {
            dir: 1,
            coarse: false,
        },
    );
    let after = app.scene_view().computes();
    for ((name, b), (_, a)) in before.iter().zip(&after) {
        let want = if *name == "decay" { b + 1 } else { *b };
        assert_eq!(*a, want, "{name} after a φ0 step");
    }
    assert_eq!(
        app.shared.point.computes, point,
        "φ_s is not recomputed for φ0"
    );
    // h moves recompute the point, decay and MSD, not the h-sweeps.
    update(&mut app, Action::Select(Control::H));
    update(
        &mut app,
        Action::Step {
            dir: 1,
            coarse: false,
        },
    );
    let h_step = app.scene_view().computes();
    for ((name, b), (_, a)) in after.iter().zip(&h_step) {
        let changed = matches!(*name, "decay" | "msd");
        assert_eq!(
            *a,
            if changed { b + 1 } else { *b },
            "{name} after an h step"
        );
    }
    assert_eq!(app.shared.point.computes, point + 1, "φ_s once per step");
    // Redraw-only actions recompute nothing.
    for a in [
        Action::ToggleHelp,
        Action::ToggleHelp,
        Action::NextTheme,
        Action::ToggleInverseTau,
        Action::Resize(80, 24),
    ] {
        update(&mut app, a);
    }
    assert_eq!(app.scene_view().computes(), h_step);
}

#[test]
fn typed_entry_accepts_refuses_and_cancels() {
    let mut app = app_at(0, MarkerKind::Braille);
    assert!(press(&mut app, KeyCode::Char('e')).redraw);
    for c in "1.25".chars() {
        press(&mut app, KeyCode::Char(c));
    }
    // Keys that are not part of a number are ignored while typing.
    assert_eq!(press(&mut app, KeyCode::Char('q')), Outcome::default());
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.knobs.xi, 1.25);
    assert!(app.entry.is_none());
    // Out of range: refused with a message, the old value kept.
    press(&mut app, KeyCode::Enter);
    for c in "2e6".chars() {
        press(&mut app, KeyCode::Char(c));
    }
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.knobs.xi, 1.25);
    let (msg, _) = app.message.clone().unwrap();
    assert!(msg.contains("refused") && msg.contains("[0, 1e6]"), "{msg}");
    // Esc closes the entry without quitting, and a second Esc (nothing open) does not quit
    // either: only q and Ctrl-C do.
    press(&mut app, KeyCode::Char('e'));
    press(&mut app, KeyCode::Char('7'));
    assert_eq!(press(&mut app, KeyCode::Esc).effect, None);
    assert_eq!(app.knobs.xi, 1.25);
    assert_eq!(
        press(&mut app, KeyCode::Esc).effect,
        None,
        "a lone Esc must not quit"
    );
    press(&mut app, KeyCode::Char('?'));
    let effects = [press(&mut app, KeyCode::Esc), press(&mut app, KeyCode::Esc)].map(|o| o.effect);
    assert!(
        !app.help && effects == [None, None],
        "Esc twice closes the help, then nothing"
    );
    assert_eq!(
        press(&mut app, KeyCode::Char('q')).effect,
        Some(Effect::Quit)
    );
}

#[test]
fn the_terminals_signal_keys_quit_as_their_signals_or_suspend_in_raw_mode() {
    let ctrl = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL));
    let app = app_at(0, MarkerKind::Braille);
    // They quit as their signals would (exit status 128 + SIGINT, 128 + SIGQUIT). Ctrl-\\
    // arrives as itself or, from some terminals, as Ctrl-4 (both are byte 0x1c).
    for (c, sig) in [('c', 2), ('\\', 3), ('4', 3)] {
        assert_eq!(
            input::action(&app, &ctrl(c)),
            Some(Action::Interrupt(sig)),
            "Ctrl-{c}"
        );
    }
    let mut app = app_at(0, MarkerKind::Braille);
    assert_eq!(
        input::handle(&mut app, &ctrl('c')).effect,
        Some(Effect::Interrupted(2))
    );
    assert_eq!(
        input::handle(&mut app, &ctrl('z')),
        Outcome {
            redraw: false,
            effect: Some(Effect::Suspend)
        },
        "a suspend draws nothing itself"
    );
}

#[test]
fn typed_h_zero_is_the_end_stop_and_alpha_lock_refuses_it() {
    let mut app = app_at(6, MarkerKind::Braille); // α = 0.95, α locked
    assert_eq!(app.knobs.lock, Lock::Alpha);
    update(&mut app, Action::Select(Control::H));
    update(&mut app, Action::BeginEntry);
    update(&mut app, Action::EntryChar('0'));
    update(&mut app, Action::EntryCommit);
    assert_eq!(
        app.knobs.h, 1e-2,
        "α < 1 locked: h = 0 would make ξ* infinite"
    );
    update(&mut app, Action::ToggleLock);
    assert_eq!(app.knobs.lock, Lock::Xi);
    update(&mut app, Action::BeginEntry);
    update(&mut app, Action::EntryChar('0'));
    update(&mut app, Action::EntryCommit);
    assert_eq!((app.knobs.h, app.knobs.alpha), (0.0, Some(1.0)));
    let t = text(&app, 120, 40);
    assert!(
        t.contains("h = 0: φ̄_s = 1.9") && t.contains("(off axis)"),
        "{t}"
    );
}

#[test]
fn alpha_unreachable_is_said_and_keeps_xi() {
    let mut app = app_at(0, MarkerKind::Braille);
    update(&mut app, Action::BeginEntry);
    for c in "30".chars() {
        update(&mut app, Action::EntryChar(c));
    }
    update(&mut app, Action::EntryCommit);
    assert_eq!((app.knobs.xi, app.knobs.alpha), (30.0, None));
    let t = text(&app, 120, 40);
    // The status says why; the value field a whole word.
    assert!(t.contains("α unreachable"), "{t}");
    let row = t.lines().find(|l| l.contains("│ α ")).unwrap();
    assert!(row.contains(" none ") && !row.contains("unreach"), "{row}");
    // The lock cannot move to an unreachable α.
    update(&mut app, Action::ToggleLock);
    assert_eq!(app.knobs.lock, Lock::Xi);
}

#[test]
fn lock_reset_presets_and_themes_cycle() {
    let mut app = app_at(0, MarkerKind::Braille);
    let start = app.knobs;
    press(&mut app, KeyCode::Char('l'));
    assert_eq!(app.knobs.lock, Lock::Alpha);
    press(&mut app, KeyCode::Right);
    assert_ne!(app.knobs, start);
    press(&mut app, KeyCode::Char('r'));
    assert_eq!(app.knobs, start);
    for i in 0..PRESETS.len() + 1 {
        press(&mut app, KeyCode::Char('p'));
        assert_eq!(app.preset, Some((i) % PRESETS.len()));
    }
    for i in 1..=4 {
        press(&mut app, KeyCode::Char('t'));
        assert_eq!(app.theme_index, i % 4);
    }
}

#[test]
fn only_key_presses_count_and_mouse_moves_are_ignored() {
    let mut app = app_at(0, MarkerKind::Braille);
    let mut release = KeyEvent::new(KeyCode::Right, KeyModifiers::NONE);
    release.kind = KeyEventKind::Release;
    assert_eq!(
        input::handle(&mut app, &Event::Key(release)),
        Outcome::default()
    );
    let mv = MouseEvent {
        kind: MouseEventKind::Moved,
        column: 20,
        row: 2,
        modifiers: KeyModifiers::NONE,
    };
    assert_eq!(
        input::handle(&mut app, &Event::Mouse(mv)),
        Outcome::default()
    );
    assert_eq!(app.knobs, preset_knobs(0, &Collision::default(), 1.0));
    let shift_right = KeyEvent::new(KeyCode::Right, KeyModifiers::SHIFT);
    input::handle(&mut app, &Event::Key(shift_right));
    assert_eq!(app.knobs.xi, 1.0);
    press(&mut app, KeyCode::Char('['));
    assert_eq!(app.knobs.xi, 0.9);
}

#[test]
fn mouse_click_drag_and_wheel_move_sliders() {
    let mut app = app_at(0, MarkerKind::Braille);
    let a = layout(Rect::new(0, 0, 120, 40)).unwrap();
    let row = hcs::dashboard::render::controls::row(a.controls, Control::Alpha);
    let track = hcs::dashboard::render::controls::track(row, Control::Alpha);
    let ev = |kind, column| {
        Event::Mouse(MouseEvent {
            kind,
            column,
            row: row.y,
            modifiers: KeyModifiers::NONE,
        })
    };
    // Click at the right end: α = 1, so ξ* = 0.
    input::handle(
        &mut app,
        &ev(MouseEventKind::Down(MouseButton::Left), track.right() - 1),
    );
    assert_eq!(
        (app.knobs.alpha, app.knobs.xi, app.focus),
        (Some(1.0), 0.0, Control::Alpha)
    );
    // Drag to the middle.
    input::handle(
        &mut app,
        &ev(
            MouseEventKind::Drag(MouseButton::Left),
            track.x + track.width / 2,
        ),
    );
    let a_mid = app.knobs.alpha.unwrap();
    assert!((a_mid - 0.5).abs() < 0.05, "{a_mid}");
    input::handle(
        &mut app,
        &ev(MouseEventKind::Up(MouseButton::Left), track.x),
    );
    // The wheel steps by the fine step.
    input::handle(&mut app, &ev(MouseEventKind::ScrollUp, track.x));
    assert!((app.knobs.alpha.unwrap() - (a_mid + 0.001)).abs() < 1e-12);
    // The h end stop.
    let hrow = hcs::dashboard::render::controls::row(a.controls, Control::H);
    let stop = hcs::dashboard::render::controls::end_stop(hrow);
    update(&mut app, Action::Select(Control::Xi));
    input::handle(
        &mut app,
        &Event::Mouse(MouseEvent {
            kind: MouseEventKind::Down(MouseButton::Left),
            column: stop.x,
            row: hrow.y,
            modifiers: KeyModifiers::NONE,
        }),
    );
    assert_eq!(app.knobs.h, 0.0);
}

#[test]
fn small_windows_page_through_the_charts() {
    let mut app = app_at(0, MarkerKind::Braille);
    let first = text(&app, 60, 20);
    assert!(first.contains("c: charts 1/4"), "{first}");
    press(&mut app, KeyCode::Char('c'));
    let second = text(&app, 60, 20);
    assert!(
        second.contains("c: charts 2/4") && second.contains("ΔΦ(s)"),
        "{second}"
    );
}

/// The charts draw straight segments between samples (40 per decade, see `sweep_h`). Against the exact
/// curve at the midpoints, the error must stay below half a braille dot of the largest chart
/// (400×120: ~55 rows × 4 dots over ≤ 13 decades, so half a dot is ≥ 0.02 decade); the bound
/// asserted is 0.005 decade.
#[test]
fn sampled_curves_are_within_half_a_dot_of_the_exact_ones() {
    use hcs::dashboard::memo::{Current, sweep};
    use hcs_model::maxent::stationary;
    use hcs_model::params::Params;
    let mut worst: f64 = 0.0;
    for xi in [0.0, 0.5, 0.9, 0.99, 1.0, 1.01, 1.1, 2.0, 10.0, 1e3, 1e6] {
        let s = sweep(xi);
        for w in s.windows(2) {
            let h = (w[0].h * w[1].h).sqrt();
            let exact = stationary(Params::new(xi, h).unwrap());
            for (a, b, e) in [
                (w[0].phi, w[1].phi, exact.phi),
                (w[0].tau(), w[1].tau(), exact.tau()),
                (w[0].inv_tau(), w[1].inv_tau(), exact.inv_tau()),
            ] {
                let mid = 0.5 * (a.log10() + b.log10());
                worst = worst.max((mid - e.log10()).abs());
            }
        }
        for h in [1e-8, 1e-4, 1e-2, 0.5] {
            let p = Current::at(xi, h);
            let d = hcs::dashboard::render::msd::compute(&p);
            for w in d.msd.windows(2) {
                let s_mid = (w[0][0] * w[1][0]).sqrt();
                let exact = hcs_model::diffusion::msd(p.omega, s_mid).log10();
                worst = worst.max((0.5 * (w[0][1].log10() + w[1][1].log10()) - exact).abs());
            }
        }
    }
    eprintln!("worst interpolation error: {worst:.2e} decade");
    assert!(worst < 5e-3, "{worst}");
}

/// Resizing at any moment is safe: every size, including the odd ones just above the minimum
/// and far beyond the largest supported, draws without a panic, in every marker mode.
#[test]
fn any_size_draws_without_panicking() {
    let mut apps = vec![app_at(0, MarkerKind::Braille), app_at(8, MarkerKind::Ascii)];
    let mut overlay = app_at(3, MarkerKind::Halfblock);
    update(&mut overlay, Action::ToggleHelp);
    apps.push(overlay);
    let mut typing = app_at(5, MarkerKind::Dot);
    update(&mut typing, Action::BeginEntry);
    update(&mut typing, Action::EntryChar('1'));
    apps.push(typing);
    let widths = (0..=70)
        .step_by(5)
        .chain([59, 61, 99, 100, 101, 201, 401, 500]);
    for w in widths {
        for h in (0..=40).step_by(3).chain([19, 21, 121, 200]) {
            for app in &apps {
                let t = text(app, w, h);
                assert_eq!(t.lines().count(), usize::from(h));
            }
        }
    }
}

/// The decay chart shows the true decay over all 20 decades of its axis: late in the decay
/// log10 ΔΦ falls with the linear-relaxation slope −2/(τ* ln 10) (2.26), with no noise floor.
#[test]
fn the_decay_has_no_noise_floor() {
    use hcs::dashboard::memo::Current;
    use hcs::dashboard::render::decay;
    for (xi, h, phi0) in [
        (1.1, 1e-2, 1.0),
        (0.5, 1e-3, 3.0),
        (0.9, 1e-2, 1e-3),
        (2.0, 0.5, 10.0),
    ] {
        let p = Current::at(xi, h);
        let d = decay::compute(&p, phi0);
        assert_eq!(d.y[1].log10() - d.y[0].log10(), 20.0);
        let last = d.decay.last().unwrap()[1].log10();
        assert!(
            last.is_finite() && last < d.y[0].log10() + 1.5,
            "{xi} {h}: ends at {last}"
        );
        let want = -2.0 / (p.st.tau() * std::f64::consts::LN_10);
        let n = d.decay.len();
        let (a, b) = (d.decay[n - 21], d.decay[n - 1]);
        let slope = (b[1].log10() - a[1].log10()) / (b[0] - a[0]);
        assert!(
            (slope / want - 1.0).abs() < 1e-3,
            "{xi} {h}: slope {slope} vs {want}"
        );
    }
}

/// The readout's phase is the paper's (by ξ*), with the critical domain named where |δ| ≤ 1 at
/// small h: the paper's Fig. 1 points at h = 10⁻² are in it, those at h = 10⁻³ (δ = ±3.2) not.
#[test]
fn the_phase_readout_names_the_phase_and_the_critical_domain() {
    let row = |preset: usize| {
        let s = text(&app_at(preset, MarkerKind::Braille), 120, 40);
        let line = s
            .lines()
            .find(|l| l.contains(" phase "))
            .unwrap()
            .to_string();
        line.split('│').nth(1).unwrap().trim().to_string()
    };
    let cases = [
        (0, "normal, critical domain"),
        (1, "critical"),
        (2, "ordered, critical domain"),
        (3, "normal"),
        (4, "critical"),
        (5, "ordered"),
    ];
    for (preset, phase) in cases {
        let r = row(preset);
        let value = r.strip_prefix("phase").map(str::trim);
        assert_eq!(value, Some(phase), "preset {}", PRESETS[preset].name);
    }
}

/// At h = 0 the mass ratio is ∞ and ε0/ε shows its limit h → 0: (1+α0)/[2(1−ξ*)] below
/// ξ* = 1 (the paper's T0/T, 3.13), ∞ from ξ* = 1 on; never "-".
#[test]
fn readouts_at_zero_h_show_the_limits() {
    let readout = |xi: f64, alpha0: f64, name: &str| {
        let collision = Collision {
            alpha0,
            ..Collision::default()
        };
        let knobs = hcs::dashboard::app::Knobs {
            xi,
            h: 0.0,
            alpha: None,
            phi0: 1.0,
            lock: Lock::Xi,
        };
        let app = App::new(knobs, collision, themes(), 0, MarkerKind::Braille);
        let s = text(&app, 120, 40);
        let line = s
            .lines()
            .find(|l| l.contains(&format!(" {name} ")))
            .unwrap()
            .to_string();
        let cell = line.split('│').nth(1).unwrap().trim().to_string();
        cell.strip_prefix(name).unwrap().trim().to_string()
    };
    for (xi, alpha0) in [(0.5, 1.0), (0.8, 0.6), (0.0, 1.0)] {
        let limit = 0.5 * (1.0 + alpha0) / (1.0 - xi);
        let shown: f64 = readout(xi, alpha0, "ε0/ε").parse().unwrap();
        assert!(
            (shown - limit).abs() <= 5e-4 * limit,
            "ξ* = {xi}, α0 = {alpha0}: {shown}"
        );
        assert_eq!(readout(xi, alpha0, "m0/m"), "∞");
    }
    for xi in [1.0, 1.5] {
        assert_eq!(readout(xi, 1.0, "ε0/ε"), "∞", "ξ* = {xi}");
    }
}

/// The order-parameter chart draws the asymptote of (2.9) that holds at this ξ* (normal below 1,
/// critical at 1, ordered above) and, off ξ* = 1 where the chart has a critical domain (ξ* = 0.9
/// and 1.1 included), its form (2.9b); never the critical √(2h) away from ξ* = 1.
#[test]
fn the_order_chart_draws_each_asymptote_in_its_regime() {
    use hcs::dashboard::render::order;
    let sweep: Vec<_> = [1e-6, 1e-4, 1e-2, 0.1]
        .iter()
        .map(|&h| hcs_model::maxent::stationary(hcs_model::Params::new(1.0, h).unwrap()))
        .collect();
    let cases: [(f64, &[&str]); 7] = [
        (0.2, &["normal (2.9)"]),
        (0.85, &["normal (2.9)"]),
        (0.9, &["normal (2.9)", "critical domain (2.9b)"]),
        (1.0, &["critical (2.9)"]),
        (1.1, &["ordered (2.9)", "critical domain (2.9b)"]),
        (1.15, &["ordered (2.9)"]),
        (1.5, &["ordered (2.9)"]),
    ];
    for (xi, names) in cases {
        let d = order::compute(xi, &sweep);
        let drawn: Vec<&str> = d.asymptotes.iter().map(|(n, _)| *n).collect();
        assert_eq!(drawn, names, "ξ* = {xi}");
    }
}

/// The rest of an arrow key split from its ESC (`[`, `A` within 100 ms of a lone Esc) is dropped,
/// so it does not act as a coarse step; the same keys typed later act as usual.
/// Asserts that `split` drops every character of `text`, arriving at `at`.
fn drops_all(split: &mut input::SplitEscape, text: &str, at: std::time::Instant) {
    for c in text.chars() {
        assert!(!split.keep(&key(KeyCode::Char(c)), at), "{c:?} kept");
    }
}

#[test]
fn the_rest_of_a_split_escape_sequence_is_dropped() {
    use std::time::{Duration, Instant};
    let t0 = Instant::now();
    let ms = |n| t0 + Duration::from_millis(n);
    let char_key = |c| key(KeyCode::Char(c));
    let mut split = input::SplitEscape::default();
    // ESC, then "[1;2A" (Shift-Up) 30 ms later, then a real '[' a second later.
    assert!(split.keep(&key(KeyCode::Esc), ms(0)));
    drops_all(&mut split, "[1;2A", ms(30));
    assert!(
        split.keep(&char_key('['), ms(1000)),
        "a '[' typed later is a key"
    );
    // A mouse report split the same way, then a digit key: the digit acts (scene 2).
    assert!(split.keep(&key(KeyCode::Esc), ms(2000)));
    drops_all(&mut split, "[<0;10;5M", ms(2010));
    assert!(split.keep(&char_key('2'), ms(2020)));
    // Esc then '[' 200 ms later: two keys.
    assert!(split.keep(&key(KeyCode::Esc), ms(3000)));
    assert!(split.keep(&char_key('['), ms(3200)));
}

#[test]
fn a_late_answer_to_the_background_query_never_reaches_the_keys() {
    use std::time::{Duration, Instant};
    let t0 = Instant::now();
    let ms = |n| t0 + Duration::from_millis(n);
    let alt = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::ALT));
    let char_key = |c| key(KeyCode::Char(c));
    // As crossterm reads "ESC ]11;rgb:ffff/ffff/ffff ESC \": Alt-], the text, Alt-\.
    let mut split = input::SplitEscape::default();
    assert!(!split.keep(&alt(']'), ms(0)));
    drops_all(&mut split, "11;rgb:ffff/ffff/ffff", ms(1));
    assert!(!split.keep(&alt('\\'), ms(1)));
    assert!(
        split.keep(&char_key('g'), ms(2)),
        "a key after the answer acts"
    );
    // Ended by BEL (Ctrl-G), and arriving split from its ESC.
    assert!(split.keep(&key(KeyCode::Esc), ms(100)));
    drops_all(&mut split, "]11;rgb:0000/0000/0000", ms(110));
    let bel = Event::Key(KeyEvent::new(KeyCode::Char('g'), KeyModifiers::CONTROL));
    assert!(!split.keep(&bel, ms(110)));
    assert!(split.keep(&char_key('r'), ms(111)));
    // An Alt-] typed by hand drops nothing a person types after it.
    assert!(!split.keep(&alt(']'), ms(1000)));
    assert!(split.keep(&char_key('q'), ms(1400)));
    // Through the whole input path, an answer changes nothing on screen.
    let mut app = app_at(0, MarkerKind::Braille);
    let before = text(&app, 120, 40);
    let mut split = input::SplitEscape::default();
    let answer = [alt(']')]
        .into_iter()
        .chain("11;rgb:ffff/ffff/ffff".chars().map(char_key))
        .chain([alt('\\')]);
    for ev in answer {
        if split.keep(&ev, ms(5000)) {
            input::handle(&mut app, &ev);
        }
    }
    assert_eq!(text(&app, 120, 40), before);
}

#[test]
fn the_demo_sweeps_through_the_transition_then_tours_the_figures() {
    use hcs::dashboard::demo::{self, SWEEP, SWEEP_TICKS, Stage};
    use hcs::dashboard::gallery::Mode;
    use std::time::{Duration, Instant};
    let mut app = app_at(0, MarkerKind::Braille);
    let t0 = Instant::now();
    let interval = Duration::from_secs(8);
    let step = interval / SWEEP_TICKS;
    demo::start(&mut app, interval, false, t0);
    assert_eq!(app.knobs.xi, SWEEP.0);
    assert!(text(&app, 100, 30).contains("normal phase: φ̄_s ∝ h"));
    // Nothing is due before the first step.
    assert!(!demo::tick(&mut app, t0 + step / 2));
    let mut now = t0;
    let mut seen = Vec::new();
    while app.gallery.is_none() {
        now += step;
        assert!(demo::tick(&mut app, now));
        seen.push(app.knobs.xi);
        assert!(seen.len() < 1000, "the sweep never ends");
    }
    let top = seen.iter().copied().fold(0.0, f64::max);
    assert!((top - SWEEP.1).abs() < 1e-9, "up to {top}");
    assert_eq!(seen.len(), 200, "0.5 → 1.5 → 0.5 in steps of 0.01");
    // Passing ξ* = 1 at h = 1e-2, the caption said so.
    let mut at_one = app_at(0, MarkerKind::Braille);
    demo::start(&mut at_one, interval, false, t0);
    hcs::dashboard::update::set(&mut at_one.knobs, &Collision::default(), Control::Xi, 1.0)
        .unwrap();
    at_one.refresh();
    assert!(text(&at_one, 100, 30).contains("critical: χ and τ* peak"));
    // The tour, one figure per interval, from Fig. 1 to Fig. 12, then the end.
    let g = app.gallery.unwrap();
    assert_eq!((g.mode, g.selected), (Mode::Tour, 1));
    for fig in 2..=12 {
        assert!(!demo::tick(&mut app, now + interval / 2));
        now += interval;
        assert!(demo::tick(&mut app, now));
        assert_eq!(app.gallery.unwrap().selected, fig);
    }
    now += interval;
    demo::tick(&mut app, now);
    assert_eq!(app.demo.unwrap().stage, Stage::End);
    assert!(
        !demo::tick(&mut app, now + 10 * interval),
        "stopped at the end"
    );
    assert!(text(&app, 100, 30).contains("the end"));
    // q quits the demo from its tour too.
    assert_eq!(
        press(&mut app, KeyCode::Char('q')).effect,
        Some(Effect::Quit)
    );
    // With --loop, the last figure leads back to the sweep.
    let mut kiosk = app_at(0, MarkerKind::Braille);
    demo::start(&mut kiosk, interval, true, t0);
    hcs::dashboard::gallery::open_at(&mut kiosk, Mode::Tour, 12);
    kiosk.gallery.as_mut().unwrap().timer = Some(demo::Timer::running(interval, t0));
    kiosk.demo.as_mut().unwrap().stage = Stage::Tour;
    assert!(demo::tick(&mut kiosk, t0 + interval));
    assert!(kiosk.gallery.is_none());
    assert_eq!(kiosk.demo.unwrap().stage, Stage::Sweep { up: true });
    assert_eq!(kiosk.knobs.xi, SWEEP.0);
}

#[test]
fn space_pauses_the_demo_and_a_slider_key_takes_over() {
    use hcs::dashboard::demo;
    use std::time::{Duration, Instant};
    let mut app = app_at(0, MarkerKind::Braille);
    let t0 = Instant::now();
    let interval = Duration::from_secs(8);
    demo::start(&mut app, interval, false, t0);
    assert!(demo::running(&app));
    press(&mut app, KeyCode::Char(' '));
    assert!(!demo::running(&app));
    assert!(text(&app, 100, 30).contains(" paused "));
    let xi = app.knobs.xi;
    assert!(!demo::tick(&mut app, t0 + 100 * interval), "paused");
    assert_eq!(app.knobs.xi, xi);
    press(&mut app, KeyCode::Char(' '));
    assert!(demo::running(&app));
    // → steps ξ* by hand and the sweep waits.
    press(&mut app, KeyCode::Right);
    assert!(!demo::running(&app));
    assert!((app.knobs.xi - (xi + 0.01)).abs() < 1e-12);
    press(&mut app, KeyCode::Char(' '));
    // Any other key of the dashboard takes over too, and acts.
    press(&mut app, KeyCode::Tab);
    assert!(!demo::running(&app));
    assert_eq!(app.focus, Control::H);
    // q quits.
    assert_eq!(
        press(&mut app, KeyCode::Char('q')).effect,
        Some(Effect::Quit)
    );
}

#[test]
fn presentation_mode_shows_one_chart_large_in_every_scene() {
    use hcs::dashboard::scenes::Scene;
    for (i, scene) in Scene::ALL.iter().enumerate() {
        if *scene == Scene::Simulation {
            continue;
        }
        let mut app = app_at(0, MarkerKind::Braille);
        app.open_scene(*scene, Some(3));
        press(&mut app, KeyCode::Char('z'));
        assert!(app.present);
        for (w, h) in [(80, 24), (100, 30), (160, 48)] {
            let t = text(&app, w, h);
            assert!(
                t.contains(&format!("{}: chart 1 of", scene.title())),
                "{w}x{h}\n{t}"
            );
            assert!(t.contains("z back"), "{w}x{h}\n{t}");
            // No sliders: the readouts stay, the parameter panel's controls go.
            assert!(!t.contains("lock: ξ*"), "{w}x{h}\n{t}");
            assert!(t.contains("φ̄_s") && t.contains("τ*"), "{w}x{h}\n{t}");
            if i == 0 {
                insta::assert_snapshot!(format!("present_scene_1_{w}x{h}"), t);
            }
        }
        press(&mut app, KeyCode::Char('c'));
        if app.scene_view().charts() > 1 {
            assert!(text(&app, 100, 30).contains("chart 2 of"));
        }
        press(&mut app, KeyCode::Char('z'));
        // The sliders are back, or for a scene with a run of its own the run's parameters.
        let t = text(&app, 100, 30);
        if *scene == Scene::MolecularDynamics {
            assert!(
                t.contains("MD run (fixed)") && !t.contains("lock: ξ*"),
                "{t}"
            );
        } else {
            assert!(t.contains("Parameters") && t.contains("lock: ξ*"), "{t}");
        }
    }
}

/// Presentation mode shows every knob the arrow keys move (ξ*, h, α, φ0), with the focus
/// mark on the one they move, at every size, in Unicode and in ASCII; on the free-energy
/// chart, which φ0 moves, too.
#[test]
fn presentation_mode_shows_every_knob_and_the_focus() {
    for marker in [MarkerKind::Braille, MarkerKind::Ascii] {
        let u = marker != MarkerKind::Ascii;
        let names: [&str; 4] = if u {
            ["ξ*", "h", "α", "φ0"]
        } else {
            ["xi*", "h", "alpha", "phi0"]
        };
        let mark = if u { "▶" } else { ">" };
        let mut app = app_at(0, marker);
        press(&mut app, KeyCode::Char('z'));
        // The second chart of scene 1, the free-energy decay from φ0.
        press(&mut app, KeyCode::Char('c'));
        for focus in 0..4 {
            for (w, h) in [(60, 20), (80, 24), (160, 48)] {
                let t = text(&app, w, h);
                assert!(t.contains("chart 2 of"), "{w}x{h}\n{t}");
                for (i, name) in names.iter().enumerate() {
                    let marked = format!("{mark}{name} ");
                    let plain = format!(" {name} ");
                    assert!(
                        t.contains(&marked) == (i == focus) && (i == focus || t.contains(&plain)),
                        "{w}x{h}, focus on {}: {name}\n{t}",
                        names[focus]
                    );
                }
            }
            press(&mut app, KeyCode::Down);
        }
    }
}

#[test]
fn the_hint_line_fits_every_width_and_keeps_quit_and_help() {
    let app = app_at(0, MarkerKind::Braille);
    for w in [60u16, 80, 100, 120, 160] {
        let t = text(&app, w, 30);
        let last = t.lines().last().unwrap().trim_end().to_string();
        assert!(last.starts_with(" q quit  ? help"), "{w}: {last:?}");
        assert!(last.chars().count() <= usize::from(w));
        // It ends on a whole key: the line as drawn is the line as built.
        let built = hcs::dashboard::render::status::hint_line(
            usize::from(w),
            &hcs::dashboard::render::Ctx::of(&app, &app.theme()),
        );
        assert_eq!(last, built.trim_end(), "{w}");
    }
}

/// On the molecular dynamics scene, which runs its own parameters, the keys that would move the
/// knobs (or the focus, the lock, a preset, a reset, a typed value, a click on the panel) leave
/// them as they are and the status line says why; the hint line leaves those keys out, and the
/// parameter panel shows the run (its config's N and α) in place of the sliders. On another
/// scene the same keys act again.
#[test]
fn knob_keys_do_not_act_on_the_md_scene_and_say_so() {
    use hcs::dashboard::scenes::{Scene, md};
    let mut app = app_at(0, MarkerKind::Braille);
    app.open_scene(Scene::MolecularDynamics, None);
    let before = app.knobs;
    let focus = app.focus;
    let s = md::spec();
    for code in [
        KeyCode::Right,
        KeyCode::Left,
        KeyCode::Char(']'),
        KeyCode::Tab,
        KeyCode::Down,
        KeyCode::Char('e'),
        KeyCode::Enter,
        KeyCode::Char('l'),
        KeyCode::Char('p'),
        KeyCode::Char('r'),
    ] {
        app.message = None;
        assert!(press(&mut app, code).redraw, "{code:?}");
        assert_eq!(
            (app.knobs, app.focus),
            (before, focus),
            "{code:?} moved the knobs"
        );
        assert!(app.entry.is_none() && app.preset.is_none(), "{code:?}");
        let t = text(&app, 80, 24);
        let status = t.lines().last().unwrap();
        assert!(
            status.contains("md runs its own fixed parameters"),
            "{code:?}: {status}"
        );
    }
    // A click on the panel's first row, where the ξ* slider is elsewhere.
    let a = layout(Rect::new(0, 0, 120, 40)).unwrap();
    let row = hcs::dashboard::render::controls::row(a.controls, Control::Xi);
    let click = Event::Mouse(MouseEvent {
        kind: MouseEventKind::Down(MouseButton::Left),
        column: row.right() - 3,
        row: row.y,
        modifiers: KeyModifiers::NONE,
    });
    input::handle(&mut app, &click);
    assert_eq!(app.knobs, before, "a click moved the knobs");
    app.message = None;
    let t = text(&app, 120, 40);
    assert!(
        t.contains("MD run (fixed)") && !t.contains("lock: ξ*"),
        "{t}"
    );
    let n_row = t.lines().find(|l| l.starts_with("│ N ")).unwrap();
    let n_row: String = n_row.chars().take(36).collect();
    assert!(
        n_row
            .trim_end_matches(['│', ' '])
            .ends_with(&format!(" {}", s.fluid)),
        "{n_row}"
    );
    let hints = t.lines().last().unwrap();
    assert!(hints.starts_with(" q quit  ? help"), "{hints}");
    for word in ["select", "step", "coarse", "type", "lock", "preset"] {
        assert!(!hints.contains(word), "{word} in {hints}");
    }
    // Back on scene 1 the same key steps ξ* again.
    press(&mut app, KeyCode::Char('1'));
    press(&mut app, KeyCode::Right);
    assert!(app.knobs.xi > before.xi);
    assert!(text(&app, 120, 40).contains("lock: ξ*"));
}

/// A status message wider than the window is cut after a whole word and ends in "…" (at 80×24
/// the saved files' message was clipped mid-name: "… and ./hcs-max-entro").
#[test]
fn a_status_message_too_wide_is_cut_with_an_ellipsis() {
    let mut app = app_at(0, MarkerKind::Braille);
    let saved = "saved ./hcs-max-entropy-004.json, ./hcs-max-entropy-004.svg and \
                 ./hcs-max-entropy-004.txt";
    app.message = Some((saved.into(), hcs::dashboard::app::Tone::Info));
    let t = text(&app, 80, 24);
    let status = t.lines().last().unwrap().trim_end();
    assert!(status.ends_with('…'), "{status}");
    assert!(status.chars().count() <= 80, "{status}");
    assert!(
        status.starts_with(" saved ./hcs-max-entropy-004.json, ./hcs-max-entropy-004.svg"),
        "{status}"
    );
    // One that fits is shown whole.
    let t = text(&app, 120, 40);
    assert_eq!(t.lines().last().unwrap().trim_end(), format!(" {saved}"));
}

/// Each scene keeps its own chart page: `c` on scene 8 turns scene 8's, scene 9 then opens on
/// its first chart, and scene 8 comes back on the page it was left at.
#[test]
fn each_scene_keeps_its_own_chart_page() {
    let mut app = app_at(0, MarkerKind::Braille);
    let title = |app: &App| text(app, 100, 30).lines().next().unwrap().to_string();
    press(&mut app, KeyCode::Char('8'));
    assert!(title(&app).contains("charts 1/"), "{}", title(&app));
    press(&mut app, KeyCode::Char('c'));
    assert!(title(&app).contains("charts 2/"), "{}", title(&app));
    press(&mut app, KeyCode::Char('9'));
    assert!(title(&app).contains("charts 1/"), "{}", title(&app));
    press(&mut app, KeyCode::Char('8'));
    assert!(title(&app).contains("charts 2/"), "{}", title(&app));
}

/// A scene's pager counts the charts it draws, whatever its computations gave: at h = 3e-8,
/// below the Fokker–Planck solver's range, scene 5 still draws three (the two of the solver
/// empty, saying why), as at h = 1e-2.
#[test]
fn a_scene_draws_as_many_charts_as_its_pager_counts() {
    use hcs::dashboard::render::Ctx;
    use hcs::dashboard::scenes::Scene;
    let theme = Theme::builtin_default();
    for scene in [
        Scene::MaxEntropy,
        Scene::Kinetic,
        Scene::Deterministic,
        Scene::Critical,
        Scene::Distribution,
    ] {
        for (xi, h) in [(1.2, 3e-8), (1.1, 1e-2), (0.5, 0.0)] {
            let mut app = common::dashboard_at(scene, xi, h);
            app.headless();
            app.poll_background(true);
            let view = app.scene_view();
            let drawn = view.data(&Ctx::of(&app, &theme)).len();
            assert_eq!(view.charts(), drawn, "{scene:?} at ξ* = {xi}, h = {h}");
        }
    }
}
