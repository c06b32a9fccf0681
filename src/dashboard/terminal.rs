//! The terminal: setup and restore (raw mode, alternate screen, mouse capture), signals, the
//! panic hook, and the event loop.
//!
//! Restoration happens on every way out: a normal quit and an error return (a guard's `Drop`),
//! a panic (the hook `ratatui::init` installs restores raw mode and the screen; ours, wrapped
//! around it, first turns mouse capture off, which ratatui does not), and SIGTERM/SIGHUP (a
//! flag the loop checks, so the loop ends as if the user quit and the guard restores).
//!
//! The loop is event driven: it blocks in `poll`, drains every pending event, and draws once
//! if something changed; an idle dashboard draws nothing (the poll wakes four times a second
//! only to look at the signal flag). Each draw is wrapped in a synchronized update, so
//! terminals that support it show whole frames.

use super::app::App;
use super::input;
use super::render;
use ratatui::DefaultTerminal;
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{BeginSynchronizedUpdate, EndSynchronizedUpdate};
use std::io;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// How long a poll waits before looking at the signal flag again.
const SIGNAL_CHECK: Duration = Duration::from_millis(250);

/// Undoes the terminal setup when dropped.
struct Restore {
    mouse: bool,
}

impl Drop for Restore {
    fn drop(&mut self) {
        if self.mouse {
            let _ = execute!(io::stdout(), DisableMouseCapture);
        }
        ratatui::restore();
    }
}

/// Sets the terminal up, runs the dashboard until the user quits or a signal arrives, and
/// restores the terminal.
///
/// # Errors
/// Terminal I/O errors (the terminal is restored first).
pub fn run(app: &mut App, mouse: bool) -> io::Result<()> {
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP] {
        signal_hook::flag::register(sig, Arc::clone(&stop))?;
    }
    let mut terminal = ratatui::try_init().inspect_err(|_| ratatui::restore())?;
    let _restore = Restore { mouse };
    if mouse {
        let ratatui_hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let _ = execute!(io::stdout(), DisableMouseCapture);
            ratatui_hook(info);
        }));
        execute!(io::stdout(), EnableMouseCapture)?;
    }
    event_loop(&mut terminal, app, &stop)
}

fn draw(terminal: &mut DefaultTerminal, app: &mut App) -> io::Result<()> {
    execute!(terminal.backend_mut(), BeginSynchronizedUpdate)?;
    let completed = terminal
        .draw(|frame| {
            let area = frame.area();
            app.size = (area.width, area.height);
            render::draw(frame, app);
        })
        .map(|_| ());
    execute!(terminal.backend_mut(), EndSynchronizedUpdate)?;
    completed
}

fn event_loop(terminal: &mut DefaultTerminal, app: &mut App, stop: &AtomicBool) -> io::Result<()> {
    let size = terminal.size()?;
    app.size = (size.width, size.height);
    let mut dirty = true;
    while !app.quit && !stop.load(Ordering::Relaxed) {
        if dirty {
            draw(terminal, app)?;
            dirty = false;
        }
        if event::poll(SIGNAL_CHECK)? {
            // Drain everything pending, then draw once.
            loop {
                let ev = event::read()?;
                dirty |= input::handle(app, &ev);
                if app.quit || !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
        dirty |= app.poll_background(false);
    }
    Ok(())
}
