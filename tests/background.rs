//! The theme `auto` against a real pseudo-terminal: `hcs snapshot` on a pty whose other end
//! answers the background query (OSC 11) as a light terminal does picks `light`; one whose other
//! end answers nothing falls back to `default` (dark) once the query times out; `--theme`
//! wins over the answer. The frame's title bar names the theme in use.
#![cfg(unix)]

mod common;

use std::io::{Read, Write};
use std::process::Command;

/// How the far end of the pty behaves.
#[derive(Clone, Copy)]
enum Far {
    /// Answers OSC 11 with white, and the device-attributes query behind it.
    Light,
    /// Answers nothing.
    Silent,
}

/// Runs `hcs snapshot ARGS` on a fresh pty and returns what it wrote there and whether it asked
/// for the background.
fn on_pty(far: Far, args: &[&str]) -> (String, bool) {
    let (mut master, end) = common::pty(None);
    let mut child = common::spawn_on_pty(
        Command::new(env!("CARGO_BIN_EXE_hcs"))
            .arg("snapshot")
            .args([
                "--config",
                "/dev/null",
                "--color",
                "never",
                "--size",
                "120x40",
            ])
            .args(args)
            .env_remove("COLORFGBG"),
        &end,
    );
    let mut out = Vec::new();
    let mut asked = false;
    let mut buf = [0u8; 4096];
    // The pty reads EIO once the child, the last holder of the slave, has gone.
    while let Ok(n) = master.read(&mut buf) {
        if n == 0 {
            break;
        }
        out.extend_from_slice(&buf[..n]);
        if !asked && out.windows(6).any(|w| w == b"\x1b]11;?") {
            asked = true;
            if let Far::Light = far {
                master
                    .write_all(b"\x1b]11;rgb:ffff/ffff/ffff\x1b\\\x1b[?62;22c")
                    .unwrap();
            }
        }
    }
    assert!(child.wait().unwrap().success());
    (String::from_utf8_lossy(&out).into_owned(), asked)
}

#[test]
fn a_light_terminal_gets_the_light_theme() {
    let (screen, asked) = on_pty(Far::Light, &[]);
    assert!(asked, "the terminal was not asked:\n{screen}");
    assert!(screen.contains("theme light"), "{screen}");
}

#[test]
fn a_terminal_that_never_answers_gets_the_dark_default() {
    let (screen, asked) = on_pty(Far::Silent, &[]);
    assert!(asked, "the terminal was not asked:\n{screen}");
    assert!(screen.contains("theme default"), "{screen}");
}

#[test]
fn the_theme_flag_wins_over_the_terminal() {
    let (screen, asked) = on_pty(Far::Light, &["--theme", "high-contrast"]);
    assert!(!asked, "asked although --theme decides");
    assert!(screen.contains("theme high-contrast"), "{screen}");
}
