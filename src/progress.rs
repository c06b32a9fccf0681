//! One line of progress on stderr for long work (`hcs mc`, `hcs md`, `hcs bench`): drawn only
//! when stderr is a terminal, redrawn in place five times a second, cut to the terminal's width,
//! and erased when the work ends, and on Ctrl-C (SIGINT) or SIGTERM, before the program stops
//! with 128 + the signal's number (130, 143). A second Ctrl-C stops the program at once.
//!
//! The line is written by hand rather than with a progress crate (indicatif): what the commands
//! need is one redrawn line and an ETA, and the part a crate does not do — erasing the line when
//! a signal arrives, and turning the signal into a cancelled run — has to be written here anyway.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use signal_hook::consts::{SIGINT, SIGTERM};

/// How often the line is redrawn.
const REDRAW: Duration = Duration::from_millis(200);

/// How often the drawing thread looks at the work and the signals.
const TICK: Duration = Duration::from_millis(50);

/// The estimated CPU time from which a run says so when it starts, where no progress line
/// shows it (stderr not a terminal: a batch job's log, a script): 10 core-minutes.
const LONG_RUN: Duration = Duration::from_secs(600);

/// A run's estimated CPU time, for a message: `40 core-seconds`, `25 core-minutes`, `13
/// core-hours` (two significant digits at most; the estimate is rough).
pub(crate) fn core_time(core_seconds: f64) -> String {
    let (value, unit) = match core_seconds {
        s if s < 120.0 => (s, "seconds"),
        s if s < 7200.0 => (s / 60.0, "minutes"),
        s => (s / 3600.0, "hours"),
    };
    let shown = if value < 10.0 {
        format!("{value:.1}")
    } else if value < 1e4 {
        let step = 10f64.powi(value.log10().floor() as i32 - 1);
        format!("{:.0}", (value / step).round() * step)
    } else {
        format!("{value:.1e}")
    };
    format!("{shown} core-{unit}")
}

/// On a stderr that is not a terminal, a warning when a run is estimated above [`LONG_RUN`]:
/// `what` (such as "9.1e11 events") and its [`core_time`], so that a batch job's log says at
/// once what is coming (on a terminal the progress line's ETA does).
pub(crate) fn warn_if_long(what: &str, core_seconds: f64) {
    if core_seconds > LONG_RUN.as_secs_f64() && !std::io::stderr().is_terminal() {
        crate::term::warning(&format!(
            "this run is estimated at {what}, about {}; no progress is shown (stderr is not a \
             terminal)",
            core_time(core_seconds)
        ));
    }
}

/// The signals that cancel a run while its line is drawn: Ctrl-C and SIGTERM (`kill`, a batch
/// system ending a job). SIGHUP keeps its default action, which ends the process as a shell
/// reports it (129) with nothing to erase on a terminal that has gone, and which `nohup` sets
/// to ignored: a handler here would undo that.
const CANCELLING: [i32; 2] = [SIGINT, SIGTERM];

/// Runs `work` on this thread while another redraws `status(elapsed)` on stderr, if stderr is a
/// terminal and that thread can be started (otherwise `work` runs alone, and signals keep
/// their default action).
///
/// On SIGINT or SIGTERM the line is erased and `interrupted(signal)` is called once with the
/// signal's number (it cancels the work, or ends the process); nothing is drawn after that. A
/// second such signal ends the process at once with [`crate::error::signal_status`] of it. The
/// signal handlers are removed when `work` returns.
pub(crate) fn while_working<T>(
    status: impl Fn(Duration) -> String + Sync,
    interrupted: impl Fn(i32) + Sync,
    work: impl FnOnce() -> T,
) -> T {
    if !std::io::stderr().is_terminal() {
        return work();
    }
    let outside = default_outside();
    outside.store(false, Ordering::SeqCst);
    // Set by the first signal; a signal that finds it set ends the process.
    let signalled = Arc::new(AtomicBool::new(false));
    // The number of the last signal received, 0 before any.
    let which = Arc::new(AtomicUsize::new(0));
    let mut handlers = Vec::new();
    for signal in CANCELLING {
        // In this order: the shutdown sees the flag as it was before this signal.
        for registered in [
            signal_hook::flag::register_conditional_shutdown(
                signal,
                i32::from(crate::error::signal_status(signal)),
                Arc::clone(&signalled),
            ),
            signal_hook::flag::register(signal, Arc::clone(&signalled)),
            signal_hook::flag::register_usize(
                signal,
                Arc::clone(&which),
                usize::try_from(signal).unwrap_or(0),
            ),
        ] {
            // Without a handler the signal keeps its default action: the work stops, the line
            // stays. Not worth refusing the work over.
            handlers.extend(registered.ok());
        }
    }
    let done = AtomicBool::new(false);
    // `Err(work)` when the drawing thread could not be started (a limit on threads): the work
    // then runs after the scope, without the line and with the signals' default actions.
    let out = std::thread::scope(|scope| {
        let drawing = std::thread::Builder::new().name("hcs-progress".into());
        let started = drawing.spawn_scoped(scope, || {
            let start = Instant::now();
            let mut drawn_at: Option<Instant> = None;
            let mut err = std::io::stderr();
            while !done.load(Ordering::Relaxed) {
                let signal = which.load(Ordering::Relaxed);
                if signal != 0 {
                    erase(&mut err);
                    interrupted(i32::try_from(signal).unwrap_or(SIGINT));
                    break;
                }
                if drawn_at.is_none_or(|t| t.elapsed() >= REDRAW) {
                    drawn_at = Some(Instant::now());
                    let line = fit(&status(start.elapsed()), width());
                    // Writing to a terminal fails only if it went away; the line is best effort.
                    let _ = write!(err, "\r\x1b[2K{line}");
                    let _ = err.flush();
                }
                std::thread::sleep(TICK);
            }
            erase(&mut err);
        });
        if started.is_err() {
            return Err(work);
        }
        let out = work();
        done.store(true, Ordering::Relaxed);
        Ok(out)
    });
    for id in handlers {
        signal_hook::low_level::unregister(id);
    }
    outside.store(true, Ordering::SeqCst);
    out.unwrap_or_else(|work| work())
}

/// While set, [`CANCELLING`]'s signals take their default action (they end the process).
/// signal-hook cannot give a signal back its default handler: once [`while_working`]'s actions
/// are unregistered the signal would be ignored for the rest of the program (its output written
/// to a slow pipe, or the work itself when the drawing thread could not start). A conditional
/// default action, registered once, stands in for the default while the flag is set, outside
/// `while_working`.
fn default_outside() -> &'static Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(true));
        for signal in CANCELLING {
            // Without it the signal keeps its default action until the first registration.
            let _ = signal_hook::flag::register_conditional_default(signal, Arc::clone(&flag));
        }
        flag
    })
}

/// A simulation's run under `control` ([`while_working`]): `work`'s result, or, when SIGINT or
/// SIGTERM cancelled it, [`crate::error::Error::cancelled`] naming `what` ("Monte Carlo"), with
/// 128 + the signal's number as its exit code.
///
/// # Errors
/// The cancellation, as above.
pub(crate) fn cancellable<T>(
    what: &str,
    control: &crate::control::Control,
    status: impl Fn(Duration) -> String + Sync,
    work: impl FnOnce() -> Result<T, crate::control::Cancelled>,
) -> Result<T, crate::error::Error> {
    let by = AtomicUsize::new(0);
    let interrupted = |signal: i32| {
        by.store(usize::try_from(signal).unwrap_or(0), Ordering::Relaxed);
        control.cancel();
    };
    // The drawing thread that stored the signal has been joined when while_working returns.
    while_working(status, interrupted, work).map_err(|crate::control::Cancelled| {
        let signal = i32::try_from(by.load(Ordering::Relaxed)).unwrap_or(0);
        crate::error::Error::cancelled(what, if signal == 0 { SIGINT } else { signal })
    })
}

/// Erases the progress line.
fn erase(err: &mut std::io::Stderr) {
    let _ = write!(err, "\r\x1b[2K");
    let _ = err.flush();
}

/// The width of a terminal that does not say: it cannot be read, or reads 0 (a pty whose size
/// was never set, such as `script`'s without `stty cols`).
const DEFAULT_WIDTH: usize = 80;

/// The terminal's width in columns ([`DEFAULT_WIDTH`] when it cannot be read or is 0).
fn width() -> usize {
    columns(ratatui::crossterm::terminal::size().ok().map(|(w, _)| w))
}

/// The width to draw in for a terminal that reports `reported` columns.
fn columns(reported: Option<u16>) -> usize {
    match reported {
        Some(w) if w > 0 => usize::from(w),
        _ => DEFAULT_WIDTH,
    }
}

/// Columns left free at the end of the line: the terminal's echo of Ctrl-C (`^C`) lands there,
/// on the line that is then erased, instead of wrapping to the next one and leaving the line
/// behind.
const FREE_COLUMNS: usize = 3;

/// `line` cut to `width` − [`FREE_COLUMNS`] characters.
fn fit(line: &str, width: usize) -> String {
    line.chars()
        .take(width.saturating_sub(FREE_COLUMNS))
        .collect()
}

/// A duration for a person: `42 s`, `3 min 05 s`, `2 h 10 min`.
pub(crate) fn human(d: Duration) -> String {
    let s = d.as_secs();
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, s % 3600 / 60),
    }
}

/// The line of a long run: a bar of the fraction `done`/`total`, the percentage, the time left,
/// `counted` (such as "120/10000 particles") and the collision rate `collisions`/elapsed, in
/// that order, so that a narrow terminal cuts the least needed first.
pub(crate) fn line(
    elapsed: Duration,
    done: f64,
    total: f64,
    counted: &str,
    collisions: f64,
) -> String {
    let frac = done / total.max(1.0);
    let width = 30;
    let fill = ((frac * width as f64) as usize).min(width);
    let rate = collisions / elapsed.as_secs_f64().max(1e-3);
    let left = eta(elapsed, done, total)
        .map_or_else(|| "ETA --".to_owned(), |d| format!("ETA {}", human(d)));
    format!(
        "[{}{}] {:5.1}%  {left}  {counted}  {rate:.2e} collisions/s",
        "#".repeat(fill),
        " ".repeat(width - fill),
        100.0 * frac,
    )
}

/// The time left when `done` of `total` took `elapsed`, if anything is done yet.
pub(crate) fn eta(elapsed: Duration, done: f64, total: f64) -> Option<Duration> {
    (done > 0.0 && done <= total)
        .then(|| elapsed.mul_f64((total - done) / done))
        .filter(|d| d.as_secs() < 100 * 365 * 86400)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn core_times_in_the_unit_that_reads() {
        for (seconds, shown) in [
            (42.0, "42 core-seconds"),
            (5.0, "5.0 core-seconds"),
            (1500.0, "25 core-minutes"),
            (600.0, "10 core-minutes"),
            (4.55e4, "13 core-hours"),
            (3600.0 * 123.4, "120 core-hours"),
            (3600.0 * 4.2e4, "4.2e4 core-hours"),
        ] {
            assert_eq!(core_time(seconds), shown, "{seconds}");
        }
    }

    #[test]
    fn durations_and_eta() {
        assert_eq!(human(Duration::from_secs(42)), "42 s");
        assert_eq!(human(Duration::from_secs(185)), "3 min 05 s");
        assert_eq!(human(Duration::from_secs(7800)), "2 h 10 min");
        let ten = Duration::from_secs(10);
        assert_eq!(eta(ten, 0.0, 4.0), None);
        assert_eq!(eta(ten, 1.0, 4.0), Some(Duration::from_secs(30)));
        assert_eq!(eta(ten, 4.0, 4.0), Some(Duration::ZERO));
    }

    #[test]
    fn a_terminal_of_no_width_is_drawn_at_80_columns() {
        assert_eq!(columns(Some(0)), 80);
        assert_eq!(columns(None), 80);
        assert_eq!(columns(Some(100)), 100);
        assert_eq!(columns(Some(1)), 1);
    }

    #[test]
    fn a_line_leaves_room_for_the_echo_of_ctrl_c() {
        assert_eq!(fit("φ_s by newton", 8), "φ_s b");
        assert_eq!(fit("short", 80), "short");
    }

    #[test]
    fn the_time_left_survives_an_80_column_terminal() {
        // The longest counted part of the commands: hcs md's collisions.
        let long = line(
            Duration::from_secs(10),
            1.393e6,
            2e7,
            "1.393e6/2.000e7 collisions",
            1.393e6,
        );
        let cut = fit(&long, 80);
        assert!(cut.contains("ETA 2 min 13 s"), "{cut}");
    }
}
