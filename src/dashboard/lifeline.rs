//! What ends or pauses the dashboard from outside its event loop: signals, and the loss of the
//! terminal.
//!
//! The event loop cannot be relied on to notice either. When the terminal goes away (an SSH
//! connection drops, a window closes, `tmux kill-session`), a read of it returns 0 bytes or
//! EIO at once, every time, and crossterm's reader reads again without returning: the loop
//! never gets back to its flags and the process spins on a core. So two threads watch:
//!
//! - the **signal thread** (signal-hook's iterator): SIGTERM, SIGHUP, SIGINT and SIGQUIT end
//!   the dashboard; SIGTSTP gives the terminal back and stops the process (as `less`, `htop`
//!   and `vim` do), and so does Ctrl-Z, which raw mode delivers as a key; SIGCONT takes the
//!   terminal again and asks the loop for a full redraw;
//! - the **hangup thread**: `poll(2)` on the terminal asking for no events, which returns
//!   only on POLLHUP, POLLERR or POLLNVAL, that is when the terminal has closed. It reads
//!   nothing, so crossterm still gets every byte.
//!
//! Ending asks the loop to stop and waits [`GRACE`] for it (the loop looks every 250 ms). A
//! loop that has not left by then is stuck, and the thread finishes for it: gives the
//! terminal back when there still is one, runs the finish action (the settings are saved),
//! and exits the process with status 128 + the signal's number (129 for a lost terminal).
//! The finish action runs once, whichever thread gets to it first; a second caller waits
//! until the first is done. Every output to the terminal holds [`Lifeline::screen`], so a
//! suspend never interleaves with half a frame.

use super::terminal::{enter, leave};
use rustix::event::{PollFd, PollFlags, poll};
use signal_hook::consts::{SIGCONT, SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGTSTP};
use signal_hook::iterator::Signals;
use std::io::{self, IsTerminal};
use std::os::fd::{AsFd, OwnedFd};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, Once};
use std::time::{Duration, Instant};

/// How long an ending waits for the event loop to leave before finishing for it. With the
/// loop's 250 ms look at its flags, a terminal loss ends the process within a second.
pub(crate) const GRACE: Duration = Duration::from_millis(500);

/// The signals the dashboard handles.
const SIGNALS: [i32; 6] = [SIGTERM, SIGHUP, SIGINT, SIGQUIT, SIGTSTP, SIGCONT];

/// The shared state of the event loop and its two watchers.
pub(crate) struct Lifeline {
    mouse: bool,
    stop: AtomicBool,
    redraw: AtomicBool,
    left: AtomicBool,
    ended_by: AtomicI32,
    screen: Mutex<()>,
    finish: Box<dyn Fn() + Send + Sync>,
    finished: Once,
}

impl Lifeline {
    /// Registers the signals and starts the two watchers. `mouse`: whether mouse capture is to
    /// be undone and redone; `finish`: what ending runs (once).
    ///
    /// # Errors
    /// The signal handlers could not be registered or a thread could not be started.
    pub fn start(mouse: bool, finish: Box<dyn Fn() + Send + Sync>) -> io::Result<Arc<Self>> {
        let lifeline = Arc::new(Self {
            mouse,
            stop: AtomicBool::new(false),
            redraw: AtomicBool::new(false),
            left: AtomicBool::new(false),
            ended_by: AtomicI32::new(0),
            screen: Mutex::new(()),
            finish,
            finished: Once::new(),
        });
        let mut signals = Signals::new(SIGNALS)?;
        let l = Arc::clone(&lifeline);
        std::thread::Builder::new()
            .name("hcs-signals".into())
            .spawn(move || {
                for sig in signals.forever() {
                    match sig {
                        SIGTSTP => l.suspend(),
                        SIGCONT => l.resume(),
                        sig => l.end(sig, true),
                    }
                }
            })?;
        if let Some(tty) = terminal_fd() {
            let l = Arc::clone(&lifeline);
            std::thread::Builder::new()
                .name("hcs-hangup".into())
                .spawn(move || {
                    if wait_for_hangup(&tty) {
                        l.end(SIGHUP, false);
                    }
                })?;
        }
        Ok(lifeline)
    }

    /// Whether the event loop should end.
    pub(crate) fn stopping(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Whether the screen must be drawn anew (after a stop); clears the request.
    pub(crate) fn take_redraw(&self) -> bool {
        self.redraw.swap(false, Ordering::Relaxed)
    }

    /// The right to write to the terminal (held for a frame, or for a suspend or resume).
    pub(crate) fn screen(&self) -> MutexGuard<'_, ()> {
        self.screen
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The event loop has returned: an ending in progress leaves the finish to it.
    pub(crate) fn left_loop(&self) {
        self.left.store(true, Ordering::SeqCst);
    }

    /// Runs the finish action, once in all.
    pub(crate) fn finish(&self) {
        self.finished.call_once(|| (self.finish)());
    }

    /// Gives the terminal back and stops the process (SIGSTOP, which cannot be caught: the
    /// shell sees a stopped job); the process goes on when SIGCONT comes, and the signal thread
    /// takes the terminal again.
    pub(crate) fn suspend(&self) {
        {
            let _screen = self.screen();
            leave(self.mouse);
        }
        let _ = signal_hook::low_level::raise(signal_hook::consts::SIGSTOP);
    }

    /// Takes the terminal again after a stop and asks for a full redraw.
    fn resume(&self) {
        let _screen = self.screen();
        // A failure here shows at the next draw, as an error of the loop.
        let _ = enter(self.mouse);
        self.redraw.store(true, Ordering::Relaxed);
    }

    /// Ends the dashboard for signal `sig` (SIGHUP for a lost terminal): asks the loop to stop
    /// and, if it has not left within [`GRACE`], finishes for it and exits with status 128 + sig,
    /// as the shell reports a process the signal ended. `restore`: whether a terminal is still
    /// there to give back.
    fn end(&self, sig: i32, restore: bool) {
        let _ = self
            .ended_by
            .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst);
        self.stop.store(true, Ordering::SeqCst);
        let deadline = Instant::now() + GRACE;
        while !self.left.load(Ordering::SeqCst) && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(10));
        }
        if self.left.load(Ordering::SeqCst) {
            return;
        }
        if restore {
            // Not behind the screen lock: a loop stuck in a write may hold it for ever.
            leave(self.mouse);
        }
        self.finish();
        std::process::exit(i32::from(crate::error::signal_status(
            self.ended_by.load(Ordering::SeqCst),
        )));
    }

    /// The signal that ended the dashboard (SIGHUP for a lost terminal), if one did.
    pub(crate) fn ended_by(&self) -> Option<i32> {
        Some(self.ended_by.load(Ordering::SeqCst)).filter(|&s| s != 0)
    }
}

/// The terminal the dashboard reads: standard input when it is one (as crossterm reads),
/// else `/dev/tty`; `None` without a terminal.
fn terminal_fd() -> Option<OwnedFd> {
    let stdin = io::stdin();
    if stdin.is_terminal() {
        return stdin.as_fd().try_clone_to_owned().ok();
    }
    std::fs::File::open("/dev/tty").ok().map(OwnedFd::from)
}

/// Blocks until `tty` hangs up (true), or polling it fails for good (false).
fn wait_for_hangup(tty: &OwnedFd) -> bool {
    let gone = PollFlags::HUP | PollFlags::ERR | PollFlags::NVAL;
    loop {
        let mut fds = [PollFd::new(tty, PollFlags::empty())];
        match poll(&mut fds, None) {
            Ok(_) if fds[0].revents().intersects(gone) => return true,
            // Neither happens for long: poll returns only on those flags or a signal.
            Ok(_) | Err(rustix::io::Errno::INTR) => {}
            Err(_) => return false,
        }
    }
}
