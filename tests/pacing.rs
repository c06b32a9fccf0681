//! The dashboard's flow control against a terminal played by the test on a pseudo-terminal: a
//! frame is followed by a cursor-position question, and no further frame comes before the
//! answer, however many keys arrive meanwhile; they are drawn together in one frame once it
//! comes. A terminal that never answers is asked once, and the dashboard works without.
#![cfg(unix)]

mod common;

use std::fs::File;
use std::io::{Read, Write};
use std::process::{Child, Command};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What the test's terminal has read, and how it answers.
#[derive(Default)]
struct Seen {
    out: Vec<u8>,
    /// Questions read and not yet answered: the cursor's place (1-based row, column).
    unanswered: Vec<(u16, u16)>,
    /// Where the scan for questions has got to.
    scanned: usize,
    questions: usize,
    answering: bool,
}

/// The dashboard on a pty of 100x30, and the test's terminal at the other end.
struct Far {
    child: Child,
    master: File,
    seen: Arc<Mutex<Seen>>,
}

/// A cursor-position question at the end of `bytes`: the place the cursor was moved to
/// before it (`CSI row ; col H` right before `CSI 6n`).
fn question_place(before: &[u8]) -> (u16, u16) {
    let text = String::from_utf8_lossy(before);
    let start = text
        .rfind("\x1b[")
        .expect("a cursor move before the question");
    let inner = text[start + 2..].strip_suffix('H').expect("CSI row;col H");
    let (row, col) = inner.split_once(';').expect("row;col");
    (row.parse().unwrap(), col.parse().unwrap())
}

impl Far {
    fn start(answering: bool) -> Self {
        let (master, end) = common::pty(Some((100, 30)));
        let home = std::env::temp_dir().join(format!("hcs-pacing-{}", std::process::id()));
        std::fs::create_dir_all(&home).unwrap();
        let child = common::spawn_on_pty(
            Command::new(env!("CARGO_BIN_EXE_hcs"))
                .args([
                    "--config",
                    "/dev/null",
                    "--no-save",
                    "--color",
                    "never",
                    "--theme",
                    "high-contrast",
                ])
                .env("HOME", &home)
                .env("XDG_CONFIG_HOME", &home),
            &end,
        );
        let seen = Arc::new(Mutex::new(Seen {
            answering,
            ..Seen::default()
        }));
        let (mut reader, mut answerer) = (master.try_clone().unwrap(), master.try_clone().unwrap());
        let s = Arc::clone(&seen);
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            // The pty reads EIO once the child, the last holder of the slave, has gone.
            while let Ok(n) = reader.read(&mut buf) {
                if n == 0 {
                    break;
                }
                let mut seen = s.lock().unwrap();
                seen.out.extend_from_slice(&buf[..n]);
                while let Some(at) = seen.out[seen.scanned..]
                    .windows(4)
                    .position(|w| w == b"\x1b[6n")
                {
                    let end = seen.scanned + at;
                    let place = question_place(&seen.out[..end]);
                    seen.unanswered.push(place);
                    seen.questions += 1;
                    seen.scanned = end + 4;
                }
                if seen.answering {
                    answer(&mut seen, &mut answerer);
                }
            }
        });
        Self {
            child,
            master,
            seen,
        }
    }

    /// Frames drawn so far (synchronized-update openings).
    fn frames(&self) -> usize {
        let seen = self.seen.lock().unwrap();
        seen.out.windows(8).filter(|w| w == b"\x1b[?2026h").count()
    }

    fn questions(&self) -> usize {
        self.seen.lock().unwrap().questions
    }

    /// Waits up to 10 s for `ready`.
    fn wait_until(&self, what: &str, ready: impl Fn(&Self) -> bool) {
        let until = Instant::now() + Duration::from_secs(10);
        while !ready(self) {
            assert!(Instant::now() < until, "never: {what}");
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Waits until the output has not grown for `quiet`.
    fn settle(&self, quiet: Duration) {
        let mut last = (self.seen.lock().unwrap().out.len(), Instant::now());
        loop {
            std::thread::sleep(Duration::from_millis(20));
            let len = self.seen.lock().unwrap().out.len();
            if len != last.0 {
                last = (len, Instant::now());
            } else if last.1.elapsed() >= quiet {
                return;
            }
        }
    }

    fn keys(&mut self, keys: &[u8]) {
        self.master.write_all(keys).unwrap();
    }

    fn answering(&mut self, on: bool) {
        let mut seen = self.seen.lock().unwrap();
        seen.answering = on;
        if on {
            answer(&mut seen, &mut self.master);
        }
    }

    /// What was written since byte `from`.
    fn text_since(&self, from: usize) -> String {
        String::from_utf8_lossy(&self.seen.lock().unwrap().out[from..]).into_owned()
    }

    fn written(&self) -> usize {
        self.seen.lock().unwrap().out.len()
    }

    fn quit(mut self) {
        self.answering(true);
        self.keys(b"q");
        let until = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                assert!(status.success(), "hcs ended with {status}");
                return;
            }
            assert!(Instant::now() < until, "hcs did not quit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// Answers every question read, in order.
fn answer(seen: &mut Seen, to: &mut File) {
    for (row, col) in seen.unanswered.drain(..) {
        to.write_all(format!("\x1b[{row};{col}R").as_bytes())
            .unwrap();
    }
}

#[test]
fn keys_that_come_while_a_frame_is_unread_are_drawn_in_one_frame() {
    let mut far = Far::start(true);
    far.wait_until("the first frame", |f| f.frames() >= 1);
    far.settle(Duration::from_millis(500));
    let before = far.frames();
    assert_eq!(
        far.questions(),
        before + 1,
        "one question before and after each frame"
    );

    // The terminal reads no more: the next frame must wait for it.
    far.answering(false);
    far.keys(b"\x1b[C");
    far.wait_until("the frame of the first key", |f| f.frames() == before + 1);
    for _ in 0..18 {
        far.keys(b"\x1b[C");
        std::thread::sleep(Duration::from_millis(20));
    }
    far.keys(b"?");
    far.settle(Duration::from_secs(1));
    assert_eq!(
        far.frames(),
        before + 1,
        "a frame was drawn before the terminal answered for the one before"
    );

    // Answered: one frame has everything that came meanwhile, the help overlay of the last key.
    let from = far.written();
    far.answering(true);
    far.wait_until("the frame after the answer", |f| f.frames() == before + 2);
    far.settle(Duration::from_millis(500));
    assert_eq!(
        far.frames(),
        before + 2,
        "the keys were drawn in more than one frame"
    );
    assert!(
        far.text_since(from).contains("Keys (Esc or ? closes)"),
        "the last key is not in the frame"
    );
    far.quit();
}

#[test]
fn a_terminal_that_never_answers_is_asked_once_and_still_drawn_for() {
    let mut far = Far::start(false);
    far.wait_until("the first frame", |f| f.frames() >= 1);
    for key in [b"2", b"3", b"?"] {
        let frames = far.frames();
        far.keys(key);
        far.wait_until("a frame for the key", |f| f.frames() > frames);
    }
    far.settle(Duration::from_millis(300));
    assert_eq!(far.questions(), 1, "a silent terminal was asked again");
    far.quit();
}
