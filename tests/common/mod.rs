//! Helpers shared by the command-line contract tests: run the real binary, and check the
//! bad-input contract (exit code 2, one line on stderr naming the parameter, nothing on stdout).
#![allow(dead_code)]

use std::process::{Command, Output};

/// `hcs` with `args`, in a UTF-8 locale on a colour terminal type (messages in ASCII and no
/// colour are what other environments get; see tests/cli_safety.rs).
pub fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hcs"));
    c.args(args)
        .env("LANG", "C.UTF-8")
        .env("TERM", "xterm-256color")
        .env_remove("LC_ALL")
        .env_remove("LC_CTYPE")
        .env_remove("NO_COLOR");
    c
}

/// Runs `hcs` with `args` ([`command`]).
pub fn hcs(args: &[&str]) -> Output {
    command(args).output().expect("the hcs binary runs")
}

/// Asserts the bad-input contract for `args`, with a message that names `flag`.
pub fn assert_usage_error(args: &[&str], flag: &str) {
    let stderr = usage_error(args);
    assert!(
        stderr.contains(flag),
        "{args:?}: {stderr} does not name {flag}"
    );
}

/// Asserts the bad-input contract for `args` (exit code 2, nothing on stdout, one line on
/// stderr) and returns that line.
pub fn usage_error(args: &[&str]) -> String {
    let out = hcs(args);
    let stderr = String::from_utf8_lossy(&out.stderr).trim_end().to_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    stderr
}

/// `hcs mc ARGS` parsed as the binary parses it.
pub fn mc_args(args: &[&str]) -> Result<hcs::monte_carlo::cli::McArgs, clap::Error> {
    use clap::Parser;
    #[derive(Parser)]
    struct Cli {
        #[command(subcommand)]
        command: McCommand,
    }
    #[derive(clap::Subcommand)]
    enum McCommand {
        Mc(hcs::monte_carlo::cli::McArgs),
    }
    let McCommand::Mc(a) = Cli::try_parse_from(["hcs", "mc"].iter().chain(args))?.command;
    Ok(a)
}

/// The dashboard at (ξ*, h) showing `scene`.
pub fn dashboard_at(scene: hcs::dashboard::scenes::Scene, xi: f64, h: f64) -> hcs::dashboard::App {
    use hcs::dashboard::app::Control as Knob;
    use hcs::dashboard::update::{preset_knobs, set};
    let c = hcs_model::params::Collision::default();
    let mut k = preset_knobs(0, &c, 1.0);
    set(&mut k, &c, Knob::Xi, xi).unwrap();
    set(&mut k, &c, Knob::H, h).unwrap();
    let themes = vec![hcs::theme::Theme::builtin_default()];
    let mut app = hcs::dashboard::App::new(k, c, themes, 0, hcs::dashboard::MarkerKind::Braille);
    app.open_scene(scene, None);
    app
}

/// Asserts that `flag` (after `base`) says one range for a text that is not its kind of value and
/// for a value out of range, and returns that range. Each of `bad` (a text that does not parse:
/// "x", and "1e30" for a count) is refused with the bad-input contract, naming the flag, as
/// "invalid value 'BAD' for 'FLAG …': WHY; it must be RANGE" (BAD may be a list ending in the
/// bad value); then `out_of_range`, when given
/// (a number that parses but is outside the range), is refused as "FLAG must be RANGE, got …"
/// with the same RANGE: the parser and the check read one text.
pub fn assert_one_range(
    base: &[&str],
    flag: &str,
    bad: &[&str],
    out_of_range: Option<&str>,
) -> String {
    let with = |value: &str| -> Vec<String> {
        base.iter()
            .copied()
            .chain([flag, value])
            .map(str::to_owned)
            .collect()
    };
    let run = |value: &str| {
        let args = with(value);
        usage_error(&args.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let mut ranges = bad.iter().map(|&text| {
        let parse = run(text);
        // In a list ("1,x"), clap quotes the value that failed, here the last.
        let value = text.rsplit(',').next().unwrap_or(text);
        assert!(
            parse.contains(&format!("invalid value '{value}' for '{flag} ")),
            "{flag} {text}: {parse} does not name the flag"
        );
        let (_, range) = parse
            .split_once("; it must be ")
            .unwrap_or_else(|| panic!("{flag} {text}: {parse} does not give the range"));
        range.to_owned()
    });
    let range = ranges.next().expect("a bad text");
    for other in ranges {
        assert_eq!(other, range, "{flag}: two ranges");
    }
    if let Some(value) = out_of_range {
        let check = run(value);
        assert!(
            check.contains(&format!("{flag} must be {range}, got ")),
            "{flag} {value}: {check} does not say the range of a bad text, {range:?}"
        );
    }
    range
}

/// A row of a table of flags for [`assert_ranges`]: the flag, whether it is a count, and a value
/// out of its range (`None`: there is none, as for a seed, any u64).
pub type RangeRow = (&'static str, bool, Option<&'static str>);

/// The flags of a run of `hcs mc` and `hcs mc sweep` (their shared `RunFlags`) with a value out
/// of range at ξ* = 1, h = 0.1: each fails before any simulation.
pub const MC_RUN_FLAGS: [RangeRow; 10] = [
    ("--phi0", false, Some("0")),
    ("--s-max", false, Some("0")),
    ("--s-relax", false, Some("-1")),
    ("--hist-max", false, Some("0")),
    ("--max-events", false, Some("0")),
    ("--particles", true, Some("1")),
    ("--points", true, Some("1")),
    ("--blocks", true, Some("1")),
    ("--hist-bins", true, Some("0")),
    ("--seed", true, None),
];

/// [`assert_one_range`] for each row after `base`, with the bad text "x", and "1e30" too for a
/// count; a seed's range is any u64.
pub fn assert_ranges(base: &[&str], rows: &[RangeRow]) {
    for &(flag, count, out) in rows {
        let bad: &[&str] = if count { &["x", "1e30"] } else { &["x"] };
        let range = assert_one_range(base, flag, bad, out);
        if flag == "--seed" {
            assert_eq!(range, format!("an integer in [0, {}]", u64::MAX));
        }
    }
}

/// A part's JSON and edits of it, each of which `hcs COMMAND merge` must refuse
/// ([`Edits::assert_refused`]).
pub struct Edits {
    part: serde_json::Value,
    /// The JSON pointer of the value each replaces, the replacement, and what the refusal
    /// says.
    edits: Vec<(String, serde_json::Value, String)>,
}

impl Edits {
    /// No edits yet of the part in the file `path`.
    pub fn of(path: &str) -> Self {
        let text = std::fs::read_to_string(path).expect("read");
        Self {
            part: serde_json::from_str(&text).expect("json"),
            edits: Vec::new(),
        }
    }

    /// The part's value at `pointer`.
    pub fn at(&self, pointer: &str) -> serde_json::Value {
        self.part.pointer(pointer).expect(pointer).clone()
    }

    /// Adds the edit that replaces the value at `pointer` with `value`, whose refusal says
    /// `says`.
    pub fn edit(&mut self, pointer: &str, value: serde_json::Value, says: &str) {
        self.edits
            .push((pointer.to_owned(), value, says.to_owned()));
    }

    /// The count at `pointer` in the part.
    pub fn count(&self, pointer: &str) -> u64 {
        self.at(pointer).as_u64().expect("a count")
    }

    /// The number at `pointer` in the part.
    pub fn number(&self, pointer: &str) -> f64 {
        self.at(pointer).as_f64().expect("a number")
    }

    /// [`Edits::edit`] of `field` of the part's first block.
    pub fn block(&mut self, field: &str, value: serde_json::Value, says: &str) {
        self.edit(&format!("/tally/blocks/0/{field}"), value, says);
    }

    /// Asserts that `hcs COMMAND merge FIRST bad.json` refuses the part with each edit made
    /// (written to bad.json in `dir`) by the bad-input contract ([`usage_error`]), its line
    /// "files: <bad.json's path>: " and then what the edit says.
    pub fn assert_refused(&self, command: &str, first: &str, dir: &std::path::Path) {
        let bad = dir.join("bad.json");
        let name = bad.display().to_string();
        for (pointer, value, says) in &self.edits {
            let mut edited = self.part.clone();
            *edited
                .pointer_mut(pointer)
                .unwrap_or_else(|| panic!("{pointer} is not in the part")) = value.clone();
            std::fs::write(&bad, edited.to_string()).expect("write");
            let stderr = usage_error(&[command, "merge", first, &name]);
            assert!(
                stderr.contains(&format!("files: {name}: {says}")),
                "{pointer}: {stderr}"
            );
        }
    }
}

/// Asserts what `hcs COMMAND merge` says, by the bad-input contract, of `part` given twice
/// after `first` ("files: PART is given twice"), of a copy of `part` under another name in `dir`
/// (`unit`, "block 0" or "replica 1", "appears in both PART and COPY") and of `first` with
/// `other`, a part of another run ("come from different runs: " and `differs`).
pub fn assert_merge_names(
    command: &str,
    [first, part, other]: [&str; 3],
    dir: &std::path::Path,
    unit: &str,
    differs: &str,
) {
    let says = |args: &[&str], want: String| {
        let stderr = usage_error(&[&[command, "merge"][..], args].concat());
        assert!(stderr.ends_with(&want), "{stderr} does not end with {want}");
    };
    says(
        &[first, part, part],
        format!("files: {part} is given twice"),
    );
    let copy = dir.join("copy.json").display().to_string();
    std::fs::copy(part, &copy).expect("copy");
    says(
        &[first, part, &copy],
        format!("files: {unit} appears in both {part} and {copy}"),
    );
    says(
        &[first, other],
        format!("files: {first} and {other} come from different runs: {differs}"),
    );
}

/// A fresh pseudo-terminal, `size` (columns, rows) when given: its master end, for the test to
/// play the terminal, and the path of its other end, for [`open_pty_end`].
#[cfg(unix)]
pub fn pty(size: Option<(u16, u16)>) -> (std::fs::File, std::path::PathBuf) {
    use rustix::pty::{OpenptFlags, grantpt, openpt, ptsname, unlockpt};
    let master = openpt(OpenptFlags::RDWR | OpenptFlags::NOCTTY).expect("a pty");
    grantpt(&master).unwrap();
    unlockpt(&master).unwrap();
    if let Some((ws_col, ws_row)) = size {
        let size = rustix::termios::Winsize {
            ws_row,
            ws_col,
            ws_xpixel: 0,
            ws_ypixel: 0,
        };
        rustix::termios::tcsetwinsize(&master, size).unwrap();
    }
    let name = ptsname(&master, Vec::new()).unwrap();
    let path = std::path::PathBuf::from(name.to_str().unwrap());
    (std::fs::File::from(master), path)
}

/// The other end of a [`pty`], opened for reading and writing (a child's standard stream).
#[cfg(unix)]
pub fn open_pty_end(path: &std::path::Path) -> std::fs::File {
    std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .unwrap()
}

/// Starts `command` with all three standard streams on the other end of a [`pty`], as on a
/// colour terminal in a UTF-8 locale (`NO_COLOR` removed).
#[cfg(unix)]
pub fn spawn_on_pty(command: &mut Command, end: &std::path::Path) -> std::process::Child {
    use std::process::Stdio;
    command
        .env("TERM", "xterm-256color")
        .env("LANG", "C.UTF-8")
        .env_remove("NO_COLOR")
        .stdin(Stdio::from(open_pty_end(end)))
        .stdout(Stdio::from(open_pty_end(end)))
        .stderr(Stdio::from(open_pty_end(end)))
        .spawn()
        .expect("hcs runs")
}
