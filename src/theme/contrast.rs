//! WCAG 2.x contrast of every builtin theme against its own background: ≥ 4.5 : 1 for text
//! (ordinary, muted, titles, notices), ≥ 3 : 1 for what is not text but must be seen (curves,
//! asymptotes, the marker, the focus mark, the slider and its empty track, the lock mark, the
//! panels' borders: what a projector must still show).
//!
//! The 16 ANSI colours are taken as xterm's default palette and the 256-colour indices as
//! xterm's cube and grey ramp. Every shipped theme with colours paints its own background
//! (`default` and `high-contrast` black, `light` white), so the contrast holds whatever the
//! terminal's background is; a `reset` pair of foreground and background (`monochrome`) is the
//! terminal's own, which the terminal keeps legible, and is not checked.

use super::{BUILTIN, Role, Theme};
use ratatui::style::Color;

/// xterm's default palette for ANSI colours 0–15.
const XTERM16: [(u8, u8, u8); 16] = [
    (0x00, 0x00, 0x00),
    (0xcd, 0x00, 0x00),
    (0x00, 0xcd, 0x00),
    (0xcd, 0xcd, 0x00),
    (0x00, 0x00, 0xee),
    (0xcd, 0x00, 0xcd),
    (0x00, 0xcd, 0xcd),
    (0xe5, 0xe5, 0xe5),
    (0x7f, 0x7f, 0x7f),
    (0xff, 0x00, 0x00),
    (0x00, 0xff, 0x00),
    (0xff, 0xff, 0x00),
    (0x5c, 0x5c, 0xff),
    (0xff, 0x00, 0xff),
    (0x00, 0xff, 0xff),
    (0xff, 0xff, 0xff),
];

/// The RGB of a colour; `None` for `reset`.
fn rgb(c: Color) -> Option<(u8, u8, u8)> {
    let ansi = |i: usize| Some(XTERM16[i]);
    match c {
        Color::Reset => None,
        Color::Black => ansi(0),
        Color::Red => ansi(1),
        Color::Green => ansi(2),
        Color::Yellow => ansi(3),
        Color::Blue => ansi(4),
        Color::Magenta => ansi(5),
        Color::Cyan => ansi(6),
        Color::Gray => ansi(7),
        Color::DarkGray => ansi(8),
        Color::LightRed => ansi(9),
        Color::LightGreen => ansi(10),
        Color::LightYellow => ansi(11),
        Color::LightBlue => ansi(12),
        Color::LightMagenta => ansi(13),
        Color::LightCyan => ansi(14),
        Color::White => ansi(15),
        Color::Rgb(r, g, b) => Some((r, g, b)),
        Color::Indexed(i @ 0..16) => ansi(usize::from(i)),
        Color::Indexed(i @ 16..232) => {
            let level = |v: u8| if v == 0 { 0 } else { 55 + 40 * v };
            let n = i - 16;
            Some((level(n / 36), level(n / 6 % 6), level(n % 6)))
        }
        Color::Indexed(i) => {
            let v = 8 + 10 * (i - 232);
            Some((v, v, v))
        }
    }
}

/// Relative luminance (WCAG 2.x): the sRGB channels linearised, weighted 0.2126, 0.7152, 0.0722.
fn luminance((r, g, b): (u8, u8, u8)) -> f64 {
    let lin = |v: u8| {
        let c = f64::from(v) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b)
}

/// The contrast ratio (L1 + 0.05) / (L2 + 0.05), lighter over darker.
fn ratio(a: (u8, u8, u8), b: (u8, u8, u8)) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

const TEXT: [Role; 5] = [
    Role::Text,
    Role::Muted,
    Role::Title,
    Role::Warning,
    Role::Ok,
];
const GRAPHICS: [Role; 9] = [
    Role::Curve,
    Role::Curve2,
    Role::Asymptote,
    Role::Marker,
    Role::Focus,
    Role::Slider,
    Role::Track,
    Role::Lock,
    Role::Border,
];

#[test]
fn the_ratio_matches_the_wcag_reference_values() {
    let (black, white) = ((0, 0, 0), (255, 255, 255));
    assert!((ratio(black, white) - 21.0).abs() < 1e-12);
    assert!((ratio(white, white) - 1.0).abs() < 1e-12);
    // #777777 on white is the classic just-failing grey: 4.48 : 1.
    assert!((ratio((0x77, 0x77, 0x77), white) - 4.478).abs() < 1e-3);
    assert_eq!(rgb(Color::Indexed(196)), Some((255, 0, 0)));
    assert_eq!(rgb(Color::Indexed(244)), Some((128, 128, 128)));
}

#[test]
fn every_builtin_theme_meets_wcag_contrast_on_its_own_background() {
    let mut failures = Vec::new();
    for (name, text) in BUILTIN {
        let t = Theme::parse(name, text, None).unwrap();
        let Some(bg) = rgb(t.color(Role::Background)) else {
            // On the terminal's own background only the terminal's own colours are sure.
            for (role, role_name, _) in super::ROLES {
                if t.color(role) != Color::Reset {
                    failures.push(format!("{name}.{role_name} on the terminal's background"));
                }
            }
            continue;
        };
        let checks = TEXT
            .iter()
            .map(|&r| (r, 4.5))
            .chain(GRAPHICS.iter().map(|&r| (r, 3.0)));
        for (role, min) in checks {
            if let Some(fg) = rgb(t.color(role)) {
                let r = ratio(fg, bg);
                if r < min {
                    failures.push(format!("{name}.{}: {r:.2} < {min}", role.name()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
