//! The terminal: setup and restore (raw mode, alternate screen, hidden cursor, mouse capture),
//! the panic hook, and the event loop.
//!
//! Restoration happens on every way out: a normal quit and an error return (a guard's `Drop`),
//! a panic (our hook restores, then runs the previous one), and every signal that ends or
//! stops the process ([`super::lifeline`]: TERM, HUP, INT and QUIT end the loop; TSTP and
//! Ctrl-Z restore and stop, CONT takes the terminal back and redraws everything). When the
//! terminal itself goes away the lifeline ends the process within a second, saving the
//! settings, even though crossterm's reader never returns then.
//!
//! The loop is event driven: it blocks in `poll`, drains every pending event, draws once if
//! something changed, and waits until the terminal has read the frame ([`super::pacing`]: a
//! slow link never holds a queue of frames). An idle dashboard draws nothing (the poll wakes
//! four times a second only to look at the lifeline's flags), a running demo or tour wakes it
//! for its next timed step, and a live scene (a simulation shown as it runs) for its next
//! frame. Each draw is wrapped in a synchronized update, so terminals that support it show
//! whole frames.

use super::app::App;
use super::input;
use super::lifeline::Lifeline;
use super::pacing::{Output, Pacing};
use super::render;
use super::update::{Action, Effect, update};
use ratatui::crossterm::cursor::{Hide, Show};
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{
    BeginSynchronizedUpdate, EndSynchronizedUpdate, EnterAlternateScreen, LeaveAlternateScreen,
    disable_raw_mode, enable_raw_mode,
};
use ratatui::{Terminal, backend::CrosstermBackend};
use std::io;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The dashboard's terminal, whose frames are drawn into memory and sent by [`Pacing`].
type Screen = Terminal<CrosstermBackend<Output>>;

/// How long a poll waits before looking at the lifeline's flags again.
const FLAG_CHECK: Duration = Duration::from_millis(250);

/// Takes the terminal: raw mode, the alternate screen, the cursor hidden, and mouse capture
/// when `mouse`. Safe to repeat (after a stop, the shell may have reset the modes).
pub(super) fn enter(mouse: bool) -> io::Result<()> {
    // Raw mode is dropped first so that crossterm takes the current modes as the ones to
    // restore, then set again: after SIGCONT the shell may have put the terminal back to
    // cooked mode behind crossterm's back.
    disable_raw_mode()?;
    enable_raw_mode()?;
    execute!(io::stdout(), EnterAlternateScreen, Hide)?;
    if mouse {
        execute!(io::stdout(), EnableMouseCapture)?;
    }
    Ok(())
}

/// Gives the terminal back: mouse capture off, the main screen, the cursor shown, cooked mode.
/// Every step is tried even when an earlier one fails (a terminal half gone).
pub(super) fn leave(mouse: bool) {
    if mouse {
        let _ = execute!(io::stdout(), DisableMouseCapture);
    }
    let _ = execute!(io::stdout(), LeaveAlternateScreen, Show);
    let _ = disable_raw_mode();
}

/// Undoes the terminal setup when dropped.
struct Restore {
    mouse: bool,
}

impl Drop for Restore {
    fn drop(&mut self) {
        leave(self.mouse);
    }
}

/// Sets the terminal up, runs the dashboard until the user quits, a signal ends it or the
/// terminal goes away, restores the terminal, and runs `finish` (once, whichever thread gets
/// there first: see [`Lifeline`]). `changed` sees the state after every change, so that what
/// `finish` saves is current even when the lifeline has to finish for a stuck loop. Returns the
/// signal that ended the dashboard (SIGHUP for a lost terminal; SIGINT or SIGQUIT for Ctrl-C or
/// Ctrl-\ typed as keys), `None` when the user quit.
///
/// # Errors
/// Terminal I/O errors (the terminal is restored and `finish` run first).
pub fn run(
    app: &mut App,
    mouse: bool,
    mut changed: impl FnMut(&App),
    finish: Box<dyn Fn() + Send + Sync>,
) -> io::Result<Option<i32>> {
    let lifeline = Lifeline::start(mouse, finish)?;
    let outcome = (|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            leave(mouse);
            previous(info);
        }));
        enter(mouse).inspect_err(|_| leave(mouse))?;
        let _restore = Restore { mouse };
        let output = Output::default();
        let mut terminal = Terminal::new(CrosstermBackend::new(output.clone()))?;
        let outcome = event_loop(&mut terminal, &output, app, &lifeline, &mut changed);
        // ratatui's `Drop` shows the cursor and, when that fails, reports it with `eprintln!`,
        // which panics when stderr is the same lost terminal (before the settings are saved).
        // So the cursor is shown here, and a terminal that cannot take it is not dropped: the
        // process is about to end, and `leave` has already given back what could be.
        if terminal.show_cursor().is_err() {
            std::mem::forget(terminal);
        }
        outcome
    })();
    lifeline.left_loop();
    lifeline.finish();
    // A signal that came from outside, else one whose key was typed (Ctrl-C in raw mode).
    outcome.map(|key| lifeline.ended_by().or(key))
}

/// Draws a frame at the terminal's size, then waits until the terminal has read it
/// ([`Pacing`]); a size the app does not know yet reaches it first, as [`Action::Resize`] (a
/// resize while stopped sends no event).
fn draw(
    terminal: &mut Screen,
    output: &Output,
    app: &mut App,
    lifeline: &Lifeline,
    pacing: &mut Pacing,
) -> io::Result<()> {
    let size = terminal.size()?;
    if app.size != (size.width, size.height) {
        update(app, Action::Resize(size.width, size.height));
    }
    output.hold();
    let begun = execute!(terminal.backend_mut(), BeginSynchronizedUpdate);
    let completed = terminal.draw(|frame| render::draw(frame, app)).map(|_| ());
    let ended = execute!(terminal.backend_mut(), EndSynchronizedUpdate);
    let frame = output.release();
    begun?;
    completed?;
    ended?;
    pacing.send(&frame, (size.width, size.height), lifeline)
}

fn event_loop(
    terminal: &mut Screen,
    output: &Output,
    app: &mut App,
    lifeline: &Arc<Lifeline>,
    changed: &mut impl FnMut(&App),
) -> io::Result<Option<i32>> {
    let mut dirty = true;
    let mut split = input::SplitEscape::default();
    let size = terminal.size()?;
    let mut pacing = Pacing::start((size.width, size.height), lifeline)?;
    loop {
        if lifeline.stopping() {
            return Ok(None);
        }
        if lifeline.take_redraw() {
            // Back from a stop: the screen is the shell's; draw every cell again.
            terminal.clear()?;
            dirty = true;
        }
        if dirty {
            draw(terminal, output, app, lifeline, &mut pacing)?;
            changed(app);
            dirty = false;
        }
        // Sleep until an event, the next timed step of the demo or tour, or the flag check.
        let mut wait = super::demo::due(app).map_or(FLAG_CHECK, |t| {
            t.saturating_duration_since(Instant::now()).min(FLAG_CHECK)
        });
        if app.scene_view().live() {
            wait = wait.min(Duration::from_secs(1) / super::scenes::LIVE_FRAMES);
        }
        let mut effect = None;
        if event::poll(wait)? {
            // Drain everything pending (up to an effect), then draw once.
            loop {
                let ev = event::read()?;
                if split.keep(&ev, Instant::now()) {
                    let outcome = input::handle(app, &ev);
                    dirty |= outcome.redraw;
                    effect = outcome.effect;
                }
                if effect.is_some() || !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
        // Answers still on their way would reach the shell once the terminal is given back.
        if matches!(
            effect,
            Some(Effect::Quit | Effect::Interrupted(_) | Effect::Suspend)
        ) {
            pacing.drain();
        }
        match effect {
            Some(Effect::Quit) => return Ok(None),
            Some(Effect::Interrupted(sig)) => return Ok(Some(sig)),
            Some(Effect::Suspend) => lifeline.suspend(),
            Some(Effect::Save) => {
                super::save::save_scene(app);
                dirty = true;
            }
            None => {}
        }
        dirty |= app.poll_background(false);
        dirty |= super::demo::tick(app, Instant::now());
    }
}
