//! The memory budget of a command: what it will hold and print, estimated from its sizes
//! before it starts, against one limit.
//!
//! Every command whose memory grows with its arguments (`hcs mc` and `hcs mc merge`,
//! `hcs critical`, `hcs eval --s`, `hcs kinetic --phi`) computes an estimate in bytes (the data
//! it holds, plus its output, which is built in memory before it is printed) and refuses with
//! [`check`] when the estimate is above `--max-memory` (default [`MAX_MEMORY`]). The estimates
//! are upper bounds for the data the sizes make; the program's own fixed footprint (code,
//! thread stacks, the allocator's per-thread arenas) comes on top.

use clap::Args;

/// The default of `--max-memory`: 2 GB.
pub(crate) const MAX_MEMORY: f64 = 2e9;

/// The `--max-memory` flag, shared by the commands that take sizes.
#[derive(Debug, Clone, Copy, Args)]
pub(crate) struct Budget {
    /// Refuse to start when the data held and printed is estimated above this many bytes
    /// (a number with an optional k, M, G or T suffix, powers of 1000; inf for no limit).
    #[arg(long, value_name = "BYTES", default_value = "2G", value_parser = parse)]
    pub(crate) max_memory: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_memory: MAX_MEMORY,
        }
    }
}

impl Budget {
    /// Checks an estimate against the limit.
    ///
    /// # Errors
    /// One line: "{what} needs ~{estimate}; the limit is {limit} (--max-memory)…".
    pub(crate) fn check(&self, what: &str, bytes: f64) -> Result<(), String> {
        check(what, bytes, self.max_memory)
    }
}

/// Checks that `bytes` (what the sizes named by `what` need) is within `limit`.
///
/// # Errors
/// One line naming `what`, the estimate, the limit and how to go on.
pub(crate) fn check(what: &str, bytes: f64, limit: f64) -> Result<(), String> {
    if bytes <= limit {
        Ok(())
    } else {
        Err(format!(
            "{what} needs ~{}; the limit is {} (--max-memory); lower them, or raise --max-memory \
             if the machine has the memory",
            show(bytes),
            show(limit)
        ))
    }
}

/// Bytes for people: "512 B", "775 MB", "98 GB", "inf".
pub(crate) fn show(bytes: f64) -> String {
    const UNITS: [&str; 6] = ["B", "kB", "MB", "GB", "TB", "PB"];
    if !bytes.is_finite() {
        return "inf".into();
    }
    let mut v = bytes;
    let mut u = 0;
    while v >= 1000.0 && u + 1 < UNITS.len() {
        v /= 1000.0;
        u += 1;
    }
    if u == 0 || v >= 10.0 {
        format!("{v:.0} {}", UNITS[u])
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// The smallest `--max-memory`: one byte (a limit below it would refuse every command, and
/// [`show`] would print it as "0 B").
pub(crate) const MIN_MEMORY: f64 = 1.0;

/// Parses `--max-memory`: a number of bytes ≥ [`MIN_MEMORY`] with an optional k, M, G or T
/// (×10³ … ×10¹²; a trailing B is allowed), or inf.
///
/// # Errors
/// A message with the allowed forms.
pub(crate) fn parse(s: &str) -> Result<f64, String> {
    let bad = || {
        format!(
            "expected at least {} such as 2G, 500M or 1e9 (or inf), got {}",
            show(MIN_MEMORY),
            crate::term::quote(s)
        )
    };
    let enough = |v: f64| if v >= MIN_MEMORY { Ok(v) } else { Err(bad()) };
    // The number itself through the parser of every float flag: a literal that underflows is
    // refused as such, not read as 0.
    let number = |t: &str| match crate::args::number(t) {
        Err(e) if t.parse::<f64>().is_ok() => Err(e),
        other => other.map_err(|_| bad()),
    };
    // As every other number: no spaces ([`crate::args::number`]).
    let t = s;
    if t.parse::<f64>().is_ok() {
        return enough(number(t)?);
    }
    let t = t.strip_suffix(['B', 'b']).unwrap_or(t);
    let (num, scale) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let scale = match c.to_ascii_lowercase() {
                'k' => 1e3,
                'm' => 1e6,
                'g' => 1e9,
                't' => 1e12,
                _ => return Err(bad()),
            };
            (&t[..i], scale)
        }
        _ => (t, 1.0),
    };
    enough(number(num)? * scale)
}

/// Bytes of a JSON number as `serde_json` writes an f64 (at most 24 characters), with its
/// separator.
pub(crate) const JSON_F64: f64 = 25.0;

/// Bytes held and printed for `rows` records of `fields` numbers each, printed as pretty JSON
/// with lines of at most `line` bytes a number (indent, key, 24 characters of number, comma):
/// the records (8 bytes a number) and the text, built in memory before it is printed (plus 20
/// bytes of braces a record; its buffer may reach twice its length while it grows).
pub(crate) fn json_rows(rows: f64, fields: f64, line: f64) -> f64 {
    rows * (fields * (8.0 + 2.0 * line) + 2.0 * 20.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_sizes_and_refuses_the_rest() {
        assert_eq!(parse("2G"), Ok(2e9));
        assert_eq!(parse("500MB"), Ok(5e8));
        assert_eq!(parse("1e9"), Ok(1e9));
        assert_eq!(parse("1.5k"), Ok(1500.0));
        assert_eq!(parse("inf"), Ok(f64::INFINITY));
        assert_eq!(parse("1"), Ok(1.0));
        assert_eq!(parse("0.001k"), Ok(1.0));
        for bad in [
            "0", "0.5", "0.999", "0.5k_", "9e-4k", "-1G", "nan", "2X", "G", "", "1e400x", " 1",
            "1 ", "2 G",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_refusal_names_the_sizes_and_the_limit() {
        assert!(check("--x", 2e9, MAX_MEMORY).is_ok());
        let e = check("--blocks × --points", 9.8e10, MAX_MEMORY).unwrap_err();
        assert!(
            e.starts_with("--blocks × --points needs ~98 GB; the limit is 2.0 GB (--max-memory)"),
            "{e}"
        );
        assert_eq!(show(775e6), "775 MB");
        assert_eq!(show(512.0), "512 B");
    }
}
