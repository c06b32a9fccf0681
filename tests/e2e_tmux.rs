//! End to end: the real `hcs` binary in a tmux pane. Keys go in with send-keys, the screen
//! comes out with capture-pane; the window is resized to below the minimum and back; after
//! `q`, after every signal that ends it and after its key (Ctrl-C typed exits 130 as SIGINT
//! does), and across a stop (SIGTSTP, Ctrl-Z) the pane must be out of the alternate screen with
//! mouse reporting off and `stty -a` as before; a killed session or
//! server must end the process within 2 s with the settings saved (to
//! $XDG_CONFIG_HOME/hcs/config.toml); a lone Esc never quits.
//!
//! Without tmux the test says so on stderr and passes: it cannot run, but it never hides that.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

struct Tmux {
    socket: String,
    dir: PathBuf,
}

impl Tmux {
    fn new(name: &str) -> Self {
        let socket = format!("hcs-e2e-{}-{name}", std::process::id());
        let dir = std::env::temp_dir().join(&socket);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self { socket, dir }
    }

    fn run(&self, args: &[&str]) -> String {
        let out = Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .args(args)
            .output()
            .expect("tmux runs");
        assert!(
            out.status.success(),
            "tmux {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// A detached 100×30 session running a plain shell with a UTF-8 locale and a private
    /// config directory.
    fn start(&self) {
        let xdg = format!("XDG_CONFIG_HOME={}", self.dir.display());
        self.run(&[
            "new-session",
            "-d",
            "-s",
            "e2e",
            "-x",
            "100",
            "-y",
            "30",
            "-e",
            "LANG=C.UTF-8",
            "-e",
            &xdg,
            "-e",
            "NO_COLOR=",
            "sh",
        ]);
    }

    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "e2e"];
        args.extend_from_slice(keys);
        self.run(&args);
    }

    fn screen(&self) -> String {
        self.run(&["capture-pane", "-p", "-t", "e2e"])
    }

    fn flag(&self, name: &str) -> String {
        self.run(&["display", "-p", "-t", "e2e", &format!("#{{{name}}}")])
            .trim()
            .to_string()
    }

    /// Waits (up to 15 s) until the screen contains `needle`.
    fn wait_for(&self, needle: &str) -> String {
        self.wait_until(&format!("{needle:?}"), |s| s.contains(needle))
    }

    /// The screen once `ready` holds of it (polled; `what` names it if it never does).
    fn wait_until(&self, what: &str, ready: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let s = self.screen();
            if ready(&s) {
                return s;
            }
            assert!(
                start.elapsed() < Duration::from_secs(15),
                "timed out waiting for {what}; screen:\n{s}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn config(&self) -> PathBuf {
        self.dir.join("hcs").join("config.toml")
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["-L", &self.socket, "kill-server"])
            .output();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn tmux_available() -> bool {
    let found = Command::new("tmux")
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        eprintln!("skipping: tmux not found (the end-to-end dashboard test needs it)");
    }
    found
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_hcs")
}

/// The terminal is back to normal: the main screen and no mouse reporting.
fn assert_restored(t: &Tmux) {
    assert_eq!(t.flag("alternate_on"), "0", "still in the alternate screen");
    assert_eq!(t.flag("mouse_any_flag"), "0", "mouse reporting left on");
    assert_eq!(
        t.flag("mouse_button_flag"),
        "0",
        "mouse button reporting left on"
    );
}

#[test]
fn keys_resize_quit_and_restore() {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new("keys");
    t.start();
    t.keys(&[
        &format!("{} --xi 0.9 --h 0.01; echo HCS-EXIT=$?", bin()),
        "Enter",
    ]);
    t.wait_for("Parameters");
    assert_eq!(t.flag("alternate_on"), "1");
    assert_eq!(
        t.flag("mouse_any_flag"),
        "1",
        "mouse capture is on by default"
    );
    // A fine step of ξ* writes a frame diff, well under 16 KB (the same pipe sees it).
    let step = t.dir.join("step.out");
    t.run(&[
        "pipe-pane",
        "-t",
        "e2e",
        "-o",
        &format!("cat >> {}", step.display()),
    ]);
    t.keys(&["Right"]);
    t.wait_for("0.9100");
    std::thread::sleep(Duration::from_millis(300));
    t.run(&["pipe-pane", "-t", "e2e"]);
    let bytes = std::fs::metadata(&step).map_or(0, |m| m.len());
    assert!(
        bytes > 0 && bytes <= 16 * 1024,
        "one step wrote {bytes} bytes"
    );
    eprintln!("one xi step at 100x30 wrote {bytes} bytes to the terminal");
    // A typed value.
    t.keys(&["e", "2", "Enter"]);
    t.wait_for("2.000");
    // Resize below the minimum and back.
    t.run(&["resize-window", "-t", "e2e", "-x", "50", "-y", "12"]);
    t.wait_for("terminal too small (need 60");
    t.run(&["resize-window", "-t", "e2e", "-x", "100", "-y", "30"]);
    // Readouts is drawn below Parameters: waiting for it does not catch a frame half drawn.
    let s = t.wait_for("Readouts");
    assert!(s.contains("Parameters") && !s.contains("too small"), "{s}");
    // Help overlay opens and Esc closes it without quitting.
    t.keys(&["?"]);
    t.wait_for("Keys (Esc");
    t.keys(&["Escape"]);
    let start = Instant::now();
    while t.screen().contains("Keys (Esc") {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "help did not close"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(
        t.flag("alternate_on"),
        "1",
        "Esc with an overlay open must not quit"
    );
    t.keys(&["q"]);
    t.wait_for("HCS-EXIT=0");
    assert_restored(&t);
    let saved = std::fs::read_to_string(t.config()).expect("settings saved on quit");
    assert!(saved.contains("xi = 2.0"), "{saved}");
    let leftovers: Vec<_> = std::fs::read_dir(t.config().parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "only config.toml: {leftovers:?}");
}

fn wait_pid(path: &Path) -> String {
    let start = Instant::now();
    loop {
        if let Ok(p) = std::fs::read_to_string(path)
            && !p.trim().is_empty()
        {
            return p.trim().to_string();
        }
        assert!(start.elapsed() < Duration::from_secs(15), "no pid file");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Starts `hcs ARGS` from the pane's shell through `sh -c 'echo $$ > pid; exec …'` (so the pid
/// written is the dashboard's own), with the terminal's modes written to `stty.before` first
/// and to `stty.after` once it has exited; returns the pid when the first frame is up.
fn start_dashboard(t: &Tmux, args: &str) -> String {
    let pidfile = t.dir.join("pid");
    let stty = |name: &str| format!("stty -a > {}", t.dir.join(name).display());
    t.keys(&[
        &format!(
            "{}; sh -c 'echo $$ > {}; exec {} {args}'; echo HCS-EXIT=$?; {}",
            stty("stty.before"),
            pidfile.display(),
            bin(),
            stty("stty.after")
        ),
        "Enter",
    ]);
    t.wait_for("Parameters");
    wait_pid(&pidfile)
}

/// After the dashboard has exited: the terminal's modes are those it had before.
fn assert_modes_restored(t: &Tmux) {
    let read = |name: &str| {
        let path = t.dir.join(name);
        let start = Instant::now();
        loop {
            if let Ok(s) = std::fs::read_to_string(&path)
                && !s.is_empty()
            {
                return s;
            }
            assert!(start.elapsed() < Duration::from_secs(15), "no {name}");
            std::thread::sleep(Duration::from_millis(50));
        }
    };
    assert_eq!(read("stty.before"), read("stty.after"), "stty -a differs");
}

/// The state letter of process `pid` (`R`, `S`, `T` stopped, `Z` exited but not yet reaped),
/// or `None` when there is no such process.
fn process_state(pid: &str) -> Option<char> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // pid (comm) STATE …: the comm may hold spaces, the state follows the last ')'.
    stat.rsplit_once(')')?.1.trim_start().chars().next()
}

/// Waits up to `limit` for process `pid` to be in one of `states` (`None` in the list: gone).
fn wait_state(pid: &str, states: &[Option<char>], limit: Duration) -> Duration {
    let start = Instant::now();
    loop {
        let now = process_state(pid);
        if states.contains(&now) {
            return start.elapsed();
        }
        assert!(
            start.elapsed() < limit,
            "process {pid} is in state {now:?} after {limit:?}, not one of {states:?}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn send_signal(sig: &str, pid: &str) {
    let sent = Command::new("kill")
        .args([&format!("-{sig}"), pid])
        .status()
        .unwrap();
    assert!(sent.success(), "kill -{sig} {pid}");
}

#[test]
fn every_ending_signal_restores_the_terminal() {
    if !tmux_available() {
        return;
    }
    // Each exits as the shell reports a process the signal ended: 128 + its number.
    for (sig, status) in [("TERM", 143), ("HUP", 129), ("INT", 130), ("QUIT", 131)] {
        let t = Tmux::new(&format!("sig{sig}"));
        t.start();
        let pid = start_dashboard(&t, "--no-save");
        send_signal(sig, &pid);
        t.wait_for(&format!("HCS-EXIT={status}"));
        assert_restored(&t);
        assert_modes_restored(&t);
        assert!(!t.config().exists(), "--no-save wrote settings");
    }
}

#[test]
fn a_lost_terminal_ends_the_dashboard_and_saves() {
    if !tmux_available() {
        return;
    }
    // The session killed (its pane closed), then the whole tmux server: either way the
    // terminal is gone under the dashboard.
    for kill in ["kill-session", "kill-server"] {
        let t = Tmux::new(kill);
        t.start();
        let pid = start_dashboard(&t, "--xi 1.5 --h 0.02");
        if kill == "kill-session" {
            t.run(&["kill-session", "-t", "e2e"]);
        } else {
            t.run(&["kill-server"]);
        }
        let took = wait_state(&pid, &[None, Some('Z')], Duration::from_secs(2));
        eprintln!("{kill}: the dashboard was gone {took:?} after the terminal");
        let saved = std::fs::read_to_string(t.config()).expect("settings saved on terminal loss");
        assert!(
            saved.contains("xi = 1.5") && saved.contains("h = 0.02"),
            "{saved}"
        );
    }
}

#[test]
fn a_terminal_lost_while_stopped_still_ends_the_dashboard_and_saves() {
    if !tmux_available() {
        return;
    }
    // Ctrl-Z, then the terminal goes away: the kernel continues the orphaned, stopped job with
    // SIGHUP and SIGCONT, and the dashboard must end as it does when running.
    let t = Tmux::new("stopped-loss");
    t.start();
    let pid = start_dashboard(&t, "--xi 1.25");
    t.keys(&["C-z"]);
    wait_state(&pid, &[Some('T')], Duration::from_secs(5));
    t.run(&["kill-session", "-t", "e2e"]);
    wait_state(&pid, &[None, Some('Z')], Duration::from_secs(2));
    let saved = std::fs::read_to_string(t.config()).expect("settings saved on terminal loss");
    assert!(saved.contains("xi = 1.25"), "{saved}");
}

#[test]
fn stop_and_continue_give_the_terminal_back_and_take_it_again() {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new("tstp");
    t.start();
    let pid = start_dashboard(&t, "--no-save");
    // A stop from outside (kill -TSTP), then Ctrl-Z typed in the dashboard: each time the
    // process stops with the terminal as the shell had it, and `fg` brings the dashboard back
    // whole.
    for stop in ["signal", "key"] {
        if stop == "signal" {
            send_signal("TSTP", &pid);
        } else {
            t.keys(&["C-z"]);
        }
        wait_state(&pid, &[Some('T')], Duration::from_secs(5));
        assert_restored(&t);
        t.keys(&["fg", "Enter"]);
        wait_state(&pid, &[Some('S'), Some('R')], Duration::from_secs(5));
        let s = t.wait_for("Readouts");
        assert!(s.contains("Parameters"), "{s}");
        assert_eq!(t.flag("alternate_on"), "1", "after fg ({stop})");
        assert_eq!(t.flag("mouse_any_flag"), "1", "after fg ({stop})");
    }
    t.keys(&["q"]);
    wait_state(&pid, &[None, Some('Z')], Duration::from_secs(5));
    assert_restored(&t);
    // The shell ran the rest of the command line at the first stop: write the modes again now.
    let _ = std::fs::remove_file(t.dir.join("stty.after"));
    t.keys(&[
        &format!("stty -a > {}", t.dir.join("stty.after").display()),
        "Enter",
    ]);
    assert_modes_restored(&t);
}

/// Stops and continues while a live scene draws frames (scene 9, the molecular dynamics) never
/// leave a frame on the shell's screen nor the terminal out of raw mode after `fg`: a frame
/// drawn while the process stops or goes on again is not written, and nothing turns raw mode
/// off behind the resume. Eight rounds: each went wrong in about one of three (the frame) and
/// one of eight (the mode) before.
#[test]
fn stops_during_a_live_scene_leave_no_frame_on_the_shell_and_raw_mode_on() {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new("tstp-live");
    t.start();
    let pid = start_dashboard(&t, "--no-save");
    t.keys(&["9"]);
    t.wait_for("MD run");
    let tty = t.flag("pane_tty");
    let braille = |s: &str| s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c));
    for round in 0..8 {
        t.keys(&["C-z"]);
        wait_state(&pid, &[Some('T')], Duration::from_secs(5));
        std::thread::sleep(Duration::from_millis(300));
        let shell = t.screen();
        assert!(
            !braille(&shell),
            "round {round}: a frame on the shell's screen:\n{shell}"
        );
        t.keys(&["fg", "Enter"]);
        wait_state(&pid, &[Some('S'), Some('R')], Duration::from_secs(5));
        t.wait_for("MD run");
        std::thread::sleep(Duration::from_millis(500));
        let modes = Command::new("stty")
            .args(["-a", "-F", &tty])
            .output()
            .unwrap();
        let modes = String::from_utf8_lossy(&modes.stdout);
        assert!(
            modes.contains("-icanon") && modes.contains("-echo "),
            "round {round}: not in raw mode after fg:\n{modes}"
        );
    }
    t.keys(&["q"]);
    wait_state(&pid, &[None, Some('Z')], Duration::from_secs(5));
}

#[test]
fn an_arrow_key_split_over_a_slow_link_does_not_quit() {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new("esc");
    t.start();
    let pid = start_dashboard(&t, "--no-save");
    // ESC alone, then the rest of an up-arrow 50 ms later, as an SSH link may deliver it;
    // then Esc twice, as a user closing the help might.
    t.keys(&["Escape"]);
    std::thread::sleep(Duration::from_millis(50));
    t.keys(&["-l", "[A"]);
    // Neither quit nor a coarse step of ξ* (the '[' of the split arrow).
    std::thread::sleep(Duration::from_millis(300));
    let s = t.screen();
    let xi_row = s.lines().find(|l| l.contains("ξ*")).unwrap_or_default();
    assert!(xi_row.contains(" 0.9000 "), "ξ* moved:\n{s}");
    t.keys(&["?"]);
    t.wait_for("Keys (Esc");
    t.keys(&["Escape"]);
    t.keys(&["Escape"]);
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        process_state(&pid).is_some_and(|c| c != 'Z'),
        "Esc ended the dashboard"
    );
    assert_eq!(t.flag("alternate_on"), "1", "Esc quit the dashboard");
    t.keys(&["q"]);
    t.wait_for("HCS-EXIT=0");
    assert_restored(&t);
}

#[test]
fn no_mouse_leaves_mouse_reporting_off() {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new("nomouse");
    t.start();
    t.keys(&[
        &format!("{} --no-mouse --no-save; echo HCS-EXIT=$?", bin()),
        "Enter",
    ]);
    t.wait_for("Parameters");
    assert_eq!(t.flag("mouse_any_flag"), "0");
    t.keys(&["C-c"]);
    // "HCS-EXIT=$?" is on the screen from the typed command: wait for a printed code.
    let screen = t.wait_for("HCS-EXIT=1");
    assert!(screen.contains("HCS-EXIT=130"), "{screen}");
    assert_restored(&t);
}

/// Ctrl-C and Ctrl-\ typed as keys (raw mode sends them as keys, not signals) end the dashboard
/// as SIGINT and SIGQUIT would: exit status 130 and 131, the terminal restored, as `hcs --help`
/// says of Ctrl-C.
#[test]
fn a_signal_key_exits_as_its_signal_would() {
    if !tmux_available() {
        return;
    }
    for (key, status) in [("C-c", 130), ("C-\\", 131)] {
        let t = Tmux::new(&format!("sigkey{status}"));
        t.start();
        start_dashboard(&t, "--no-save");
        t.keys(&[key]);
        t.wait_for(&format!("HCS-EXIT={status}"));
        assert_restored(&t);
        assert_modes_restored(&t);
    }
}

/// `hcs ARGS` on a terminal: its progress bar on stderr shows the time left and `counted`;
/// Ctrl-C cancels the run (exit code 130, the error line `cancelled`) and erases the bar;
/// stdout (a file) gets nothing.
fn bar_shows_the_time_left_and_is_erased_on_ctrl_c(
    name: &str,
    args: &str,
    counted: &str,
    cancelled: &str,
) {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new(name);
    t.start();
    let out = t.dir.join("out.json");
    t.keys(&[
        &format!("{} {args} > {}; echo HCS-EXIT=$?", bin(), out.display()),
        "Enter",
    ]);
    // The first line has no rate yet ("ETA --"); a redraw (every 0.2 s, once some of the run
    // is done) gives the time left.
    let screen = t.wait_until("the time left on the bar", |s| {
        let eta = s.split("ETA ").nth(1).unwrap_or_default();
        eta.starts_with(|c: char| c.is_ascii_digit())
    });
    assert!(screen.contains(counted), "{screen}");
    t.keys(&["C-c"]);
    // "HCS-EXIT=$?" is on the screen from the typed command: wait for the printed code.
    let screen = t.wait_for("HCS-EXIT=1");
    assert!(screen.contains("HCS-EXIT=130"), "{screen}");
    assert!(screen.contains(cancelled), "{screen}");
    assert!(
        !screen.contains("ETA "),
        "the bar was left behind:\n{screen}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "");
}

#[test]
fn the_monte_carlo_bar_shows_the_time_left_and_is_erased_on_ctrl_c() {
    bar_shows_the_time_left_and_is_erased_on_ctrl_c(
        "mc-bar",
        "mc --xi 0.5 --h 0.01 --particles 2000000 --s-max 50",
        "particles",
        "error: the Monte Carlo run was cancelled",
    );
}

/// The molecular dynamics' line is the longest (about 100 characters before it is cut to the
/// terminal's width): the time left comes before the counts so that it is not the part cut.
#[test]
fn the_molecular_dynamics_bar_shows_the_time_left_and_is_erased_on_ctrl_c() {
    bar_shows_the_time_left_and_is_erased_on_ctrl_c(
        "md-bar",
        "md --alpha 0.9 --mass-ratio 5 --n 4000 --collisions 2e8",
        "collisions",
        "error: the molecular dynamics run was cancelled",
    );
}

#[test]
fn the_demo_runs_by_itself_pauses_on_space_and_quits() {
    if !tmux_available() {
        return;
    }
    let t = Tmux::new("demo");
    t.start();
    t.keys(&[&format!("{} demo; echo HCS-EXIT=$?", bin()), "Enter"]);
    t.wait_for(" demo ");
    // Without a key, the sweep moves on: two captures 3 s apart differ.
    let before = t.screen();
    std::thread::sleep(Duration::from_secs(3));
    let after = t.screen();
    assert_ne!(before, after, "the demo stood still:\n{after}");
    // After Space, nothing moves.
    t.keys(&["Space"]);
    t.wait_for(" paused ");
    std::thread::sleep(Duration::from_millis(300));
    let before = t.screen();
    std::thread::sleep(Duration::from_secs(3));
    let after = t.screen();
    assert_eq!(before, after, "the paused demo moved");
    t.keys(&["q"]);
    t.wait_for("HCS-EXIT=0");
    assert_restored(&t);
}
