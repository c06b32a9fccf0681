//! Flow control by round trip: one frame at a time on its way to the terminal.
//!
//! A write to a terminal returns as soon as the kernel has the bytes: the pty's buffer takes
//! 20 kB before a writer blocks, and over SSH the channel window takes far more. On a slow link
//! a loop that draws whenever something changes therefore queues frames that the terminal shows
//! one by one, seconds after the keys that made them (docs/performance/dashboard.md). So after
//! each frame the loop asks the terminal where its cursor is (DSR 6, `CSI 6n`). A terminal
//! answers in the order it reads, that is once it has read the whole frame; the loop draws
//! nothing before the answer, and the keys that come meanwhile go into the next frame
//! together. On a local terminal the answer takes well under a millisecond; over SSH, a round
//! trip.
//!
//! The question goes through crossterm (`cursor::position`), which keeps the other events that
//! arrive while it waits, and gives up after 2 s. So a frame that the link would take longer
//! than [`PIECE`] to carry is sent in pieces, each followed by a question: the frame is drawn
//! into memory ([`Output`]), cut before an escape sequence, and the cursor is saved and moved
//! for each question and restored after it (DECSC, DECRC), so the pieces join as one frame. The
//! link's speed is the bytes of the last piece over the time its answer took beyond the
//! quickest answer (the round trip). The cursor's place names the question (its column, in
//! the second row), so that an answer is known for its own:
//!
//! - the first question is asked before anything is drawn, so that its answer waits for no
//!   frame: a terminal that does not answer it in its 2 s is not asked again (the cost of a
//!   terminal that ignores DSR 6, once, at the start);
//! - a wait that gives up while a frame is still on its way asks again (up to [`ASKS_MOST`]
//!   times a frame); the earlier question's answer comes later and is read, as stale, by a
//!   later wait. With more than [`UNANSWERED_MOST`] questions open the terminal is not asked
//!   again;
//! - when the dashboard is quit or stopped by a key (`q`, Ctrl-C, Ctrl-Z) with questions
//!   open, [`Pacing::drain`] reads their answers, so that they do not reach the shell as typed
//!   text. A signal from outside ends or stops it without (its handler is not the loop), so
//!   an answer still on its way then can reach the shell; questions stay open only after a
//!   wait gave up, that is on a link that took over 2 s for one piece.

use crate::dashboard::lifeline::Lifeline;
use ratatui::crossterm::cursor::{MoveTo, RestorePosition, SavePosition, position};
use ratatui::crossterm::terminal::is_raw_mode_enabled;
use ratatui::crossterm::{event, queue};
use std::cell::RefCell;
use std::io::{self, Write};
use std::rc::Rc;
use std::sync::MutexGuard;
use std::time::{Duration, Instant};

/// How many questions the cursor's column tells apart (columns 1 to 8 of the second row).
const TAGS: u16 = 8;
/// The row the cursor is moved to before a question (0-based): not the first, where a
/// terminal's answer would read like a modified F3 key (`CSI 1 ; m R`).
const ROW: u16 = 1;
/// How long a piece of a frame should take the link: half of crossterm's wait.
const PIECE: Duration = Duration::from_secs(1);
/// The smallest piece a frame is cut into, in bytes.
const PIECE_LEAST: usize = 512;
/// How many times one wait asks again after crossterm gives up (2 s each).
const ASKS_MOST: u32 = 8;
/// How many questions may be open before the terminal is not asked again.
const UNANSWERED_MOST: u32 = 4;
/// A wait shorter than this that ends without an answer was interrupted (a resize), not timed
/// out: crossterm waits 2 s.
const GAVE_UP: Duration = Duration::from_millis(1500);
/// A piece answered within this beyond a round trip says only that the link is at least
/// that fast.
const MEASURABLE: Duration = Duration::from_millis(50);
/// How long [`Pacing::drain`] waits at most, and at least for a quiet terminal.
const DRAIN_MOST: Duration = Duration::from_secs(3);
const DRAIN_QUIET: Duration = Duration::from_millis(300);

/// The dashboard's output: standard output, or memory while a frame is drawn
/// ([`Output::hold`]), so that [`Pacing::send`] can send the frame in pieces. A clone shares
/// the hold (the terminal owns one, the loop keeps another).
#[derive(Debug, Default, Clone)]
pub(super) struct Output {
    held: Rc<RefCell<Option<Vec<u8>>>>,
}

impl Output {
    /// Keeps what is written from now on, until [`Output::release`].
    pub(super) fn hold(&self) {
        self.held.borrow_mut().get_or_insert_with(Vec::new).clear();
    }

    /// What was written since [`Output::hold`]; writes go to standard output again.
    pub(super) fn release(&self) -> Vec<u8> {
        self.held.borrow_mut().take().unwrap_or_default()
    }
}

impl Write for Output {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        match &mut *self.held.borrow_mut() {
            Some(frame) => {
                frame.extend_from_slice(bytes);
                Ok(bytes.len())
            }
            None => io::stdout().write(bytes),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match *self.held.borrow() {
            Some(_) => Ok(()),
            None => io::stdout().flush(),
        }
    }
}

/// The round-trip state of one dashboard session.
#[derive(Debug)]
pub(super) struct Pacing {
    /// Whether the terminal is asked: it answered the first question, and not too many
    /// questions are open.
    on: bool,
    /// The last wait's tag, counted modulo [`TAGS`].
    tag: u16,
    /// Questions asked whose answers have not been read.
    open: u32,
    /// The longest a question has waited for its answer.
    slowest: Duration,
    /// The shortest a question has waited: the round trip, as near as is known.
    quickest: Duration,
    /// The link's speed in bytes a second, when a piece has taken it measurably longer than a
    /// round trip (`None` before: no limit known).
    speed: Option<f64>,
}

impl Pacing {
    /// Asks the terminal once, before anything is drawn (so that the answer cannot wait
    /// behind a frame on a slow link): a terminal that does not answer within crossterm's
    /// 2 s is not asked again. `size`: the terminal's (columns, rows).
    ///
    /// # Errors
    /// The terminal could not be written to.
    pub(super) fn start(size: (u16, u16), lifeline: &Lifeline) -> io::Result<Self> {
        let mut pacing = Self {
            on: true,
            tag: 0,
            open: 0,
            slowest: Duration::ZERO,
            quickest: Duration::MAX,
            speed: None,
        };
        // An interrupted wait (a resize) is asked again; one that timed out is final.
        let tag = pacing.next_tag(size);
        for _ in 0..3 {
            let (answered, waited) = pacing.ask(&[], tag, lifeline)?;
            if answered {
                return Ok(pacing);
            }
            if waited >= GAVE_UP {
                break;
            }
        }
        pacing.on = false;
        Ok(pacing)
    }

    /// Sends a frame, in pieces the link carries within [`PIECE`] each, and waits until the
    /// terminal has read it (see the module's doc). `size`: the terminal's (columns, rows);
    /// an ending (`lifeline` stopping) sends the rest at once and does not wait.
    ///
    /// # Errors
    /// The terminal could not be written to.
    pub(super) fn send(
        &mut self,
        frame: &[u8],
        size: (u16, u16),
        lifeline: &Lifeline,
    ) -> io::Result<()> {
        let mut rest = frame;
        while !rest.is_empty() {
            if !self.on || lifeline.stopping() {
                return write_owned(rest, lifeline).map(drop);
            }
            let piece = self.piece();
            let (now, later) = rest.split_at(cut(rest, piece));
            rest = later;
            self.settle(now, size, lifeline)?;
        }
        Ok(())
    }

    /// The place of the next wait's questions: the next column of the tags' row. A terminal
    /// narrower or lower than that clamps the cursor, and its answers say the clamped place.
    fn next_tag(&mut self, (columns, rows): (u16, u16)) -> (u16, u16) {
        self.tag = (self.tag + 1) % TAGS;
        (
            self.tag.min(columns.saturating_sub(1)),
            ROW.min(rows.saturating_sub(1)),
        )
    }

    /// The bytes the link carries in [`PIECE`], from its last measured speed.
    fn piece(&self) -> usize {
        self.speed.map_or(usize::MAX, |speed| {
            // Saturating: a speed beyond usize (a fast local link) is no limit.
            ((speed * PIECE.as_secs_f64()) as usize).max(PIECE_LEAST)
        })
    }

    /// Writes `bytes` and waits until the terminal has read them, asking again (at the same
    /// place: any of the answers says they were read) when crossterm gives up.
    fn settle(&mut self, bytes: &[u8], size: (u16, u16), lifeline: &Lifeline) -> io::Result<()> {
        let tag = self.next_tag(size);
        let sent = Instant::now();
        let (mut answered, _) = self.ask(bytes, tag, lifeline)?;
        for _ in 1..ASKS_MOST {
            if answered || lifeline.stopping() {
                break;
            }
            if self.open > UNANSWERED_MOST {
                self.on = false;
                break;
            }
            answered = self.ask(&[], tag, lifeline)?.0;
        }
        if answered {
            self.measure(bytes.len(), sent.elapsed());
        }
        Ok(())
    }

    /// Takes the link's speed from a piece of `bytes` answered `took` after it was sent:
    /// bytes over the time beyond a round trip when that is measurable, else a bound from
    /// below (the speed is raised to it, never lowered).
    fn measure(&mut self, bytes: usize, took: Duration) {
        #[allow(clippy::cast_precision_loss)] // a frame's bytes, far below 2^52
        let bytes = bytes as f64;
        let beyond = took.saturating_sub(self.quickest);
        if beyond > MEASURABLE {
            self.speed = Some(bytes / beyond.as_secs_f64());
        } else if let Some(speed) = self.speed {
            self.speed = Some(speed.max(bytes / MEASURABLE.as_secs_f64()));
        }
    }

    /// Writes `bytes` and one question after them, the cursor at `tag`; returns whether the
    /// answer read was one to a question at `tag`, and how long it took. The answer read may
    /// be a late one to an earlier question; none within 2 s leaves the question open. Out of
    /// raw mode (the terminal given back for a stop) it writes and asks nothing.
    fn ask(
        &mut self,
        bytes: &[u8],
        tag: (u16, u16),
        lifeline: &Lifeline,
    ) -> io::Result<(bool, Duration)> {
        // The question under the same lock as the bytes: a suspend or a resume never comes
        // between, and crossterm's `position`, which turns raw mode on and off around its read
        // when it finds it off, never undoes a resume's raw mode.
        let Some(_screen) = write_owned(bytes, lifeline)? else {
            return Ok((true, Duration::ZERO));
        };
        let mut out = io::stdout();
        queue!(out, SavePosition, MoveTo(tag.0, tag.1))?;
        out.flush()?;
        self.open += 1;
        let asked = Instant::now();
        let answer = position();
        let waited = asked.elapsed();
        queue!(out, RestorePosition)?;
        let Ok(at) = answer else {
            return Ok((false, waited));
        };
        self.open -= 1;
        let ours = at == tag;
        if ours {
            self.slowest = self.slowest.max(waited);
            self.quickest = self.quickest.min(waited);
        }
        Ok((ours, waited))
    }

    /// Reads the answers to the questions still open, so that none reaches the shell once the
    /// terminal is given back; keys typed meanwhile are dropped. Waits twice the slowest round
    /// trip seen (at least 300 ms; again after each key; at most 3 s in all), at once when no
    /// question is open or the terminal never answered.
    pub(super) fn drain(&mut self) {
        if self.open == 0 || self.slowest.is_zero() {
            return;
        }
        let quiet = (2 * self.slowest).max(DRAIN_QUIET);
        let until = Instant::now() + DRAIN_MOST;
        // crossterm's poll reads and parses whatever arrives, answers included, and returns
        // true only for a key, mouse or resize event.
        while let Some(left) = until.checked_duration_since(Instant::now()) {
            match event::poll(quiet.min(left)) {
                Ok(true) => {
                    let _ = event::read();
                }
                Ok(false) | Err(_) => break,
            }
        }
        self.open = 0;
    }
}

/// Writes `bytes` to the terminal while it is the dashboard's, that is in raw mode, under the
/// screen lock (which a suspend and a resume take to give the terminal back and take it
/// again), and returns the lock for what is to follow; `None`, writing nothing, while the
/// terminal is the shell's: a frame drawn as the process stops or goes on again is dropped
/// (the resume redraws everything).
///
/// # Errors
/// The terminal could not be written to.
fn write_owned<'l>(bytes: &[u8], lifeline: &'l Lifeline) -> io::Result<Option<MutexGuard<'l, ()>>> {
    let screen = lifeline.screen();
    if !is_raw_mode_enabled()? {
        return Ok(None);
    }
    let mut out = io::stdout();
    out.write_all(bytes)?;
    out.flush()?;
    Ok(Some(screen))
}

/// Where to cut `bytes` for a piece of about `most` bytes: nowhere when they are at most a
/// quarter more (a short last piece would cost a round trip for little); else before the last
/// escape sequence that starts within `most`, else before the first one after, else at the
/// end. A cut before ESC never splits a sequence or a character.
fn cut(bytes: &[u8], most: usize) -> usize {
    const ESC: u8 = 0x1b;
    if bytes.len() <= most.saturating_add(most / 4) {
        return bytes.len();
    }
    let within = bytes[1..=most]
        .iter()
        .rposition(|&b| b == ESC)
        .map(|i| i + 1);
    within
        .or_else(|| {
            bytes[most..]
                .iter()
                .position(|&b| b == ESC)
                .map(|i| i + most)
        })
        .filter(|&at| at > 0)
        .unwrap_or(bytes.len())
}

#[cfg(test)]
mod tests {
    use super::cut;

    #[test]
    fn frames_are_cut_before_an_escape_and_never_empty() {
        let frame = b"\x1b[1;1Habc\x1b[31mdef\x1b[0m";
        // The whole frame (21 bytes) fits, or is at most a quarter more than a piece.
        assert_eq!(cut(frame, 100), frame.len());
        assert_eq!(cut(frame, 17), frame.len());
        assert_eq!(cut(frame, 16), 9);
        // Before the last ESC within the first 12 bytes (at 9).
        assert_eq!(cut(frame, 12), 9);
        // None within (only the leading one, which would give an empty piece): the next one.
        assert_eq!(cut(frame, 5), 9);
        // No ESC after the first: all of it.
        assert_eq!(cut(b"\x1b[1;1Habcdefgh", 4), 14);
        // No limit known.
        assert_eq!(cut(frame, usize::MAX), frame.len());
        let mut rest: &[u8] = frame;
        let mut pieces = Vec::new();
        while !rest.is_empty() {
            let at = cut(rest, 6);
            assert!(at > 0);
            pieces.push(&rest[..at]);
            rest = &rest[at..];
        }
        assert_eq!(pieces.concat(), frame);
        assert!(pieces.iter().all(|p| p[0] == 0x1b));
    }
}
