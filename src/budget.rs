//! The memory budget of a command: what it will hold and print, estimated from its sizes
//! before it starts, against one limit.
//!
//! Every command whose memory grows with its arguments (`hcs mc` and `hcs mc merge`,
//! `hcs critical`, `hcs eval --s`, `hcs kinetic --phi`, `hcs md`) computes an estimate in bytes
//! (the data it holds, plus its output, which is built in memory before it is printed) and
//! refuses when the estimate is above `--max-memory`. Its default is [`MAX_MEMORY`], or less
//! where the process runs under a memory limit ([`system_limits`]: `ulimit -v`, `ulimit -d`,
//! a cgroup's), so that a run that cannot fit is refused with a message naming the limit
//! instead of ending in the allocator's abort. The estimates are upper bounds for the data the
//! sizes make; the program's own footprint (code, thread stacks, the allocator's per-thread
//! arenas) comes on top, and under a limit is taken off it first ([`Limit::budget`]).

use std::path::{Path, PathBuf};

use clap::Args;

/// The default of `--max-memory`: 2 GB, or less under a memory limit ([`Budget::limit`]).
pub(crate) const MAX_MEMORY: f64 = 2e9;

/// What the program needs besides the data its sizes make, in bytes, under any limit: code,
/// libraries, the main thread's stack and the allocator's own, with room for the pages of the
/// binary that a cgroup counts once they are read (docs/performance/memory.md).
pub(crate) const OWN: f64 = 40e6;

/// A worker thread's stack: Rust's default, which rayon keeps.
const STACK: u64 = 2 << 20;

/// The address space glibc reserves for each thread's malloc arena.
const MALLOC_ARENA: u64 = 64 << 20;

/// What each worker thread needs under an address-space limit (`ulimit -v`, which counts
/// address space reserved, not memory used): its stack and its malloc arena. Under `ulimit -d`
/// and a cgroup only the stack counts ([`THREAD_STACK`]).
pub(crate) const THREAD_ADDRESS_SPACE: f64 = (STACK + MALLOC_ARENA) as f64;

/// A worker thread's stack, with its guard page.
pub(crate) const THREAD_STACK: f64 = (STACK + 4096) as f64;

/// The share of a limit, less [`OWN`] and the threads, that the estimates may fill: the
/// estimates are upper bounds, and the rest is a margin for the allocator's fragmentation and
/// what no estimate counts (docs/performance/memory.md).
pub(crate) const SHARE: f64 = 0.9;

/// The `--max-memory` flag, shared by the commands that take sizes.
#[derive(Debug, Clone, Copy, Default, Args)]
pub(crate) struct Budget {
    /// Refuse to start when the data held and printed is estimated above this many bytes
    /// (its help, with the default, is [`help`]'s).
    #[arg(long, value_name = "BYTES", value_parser = parse)]
    pub(crate) max_memory: Option<f64>,
}

/// The id clap gives the `--max-memory` argument.
pub(crate) const FLAG_ID: &str = "max_memory";

/// The help of `--max-memory`, with the default it takes from [`MAX_MEMORY`], [`SHARE`],
/// [`OWN`] and the threads' needs.
pub(crate) fn help() -> String {
    format!(
        "Refuse to start when the data held and printed is estimated above this many bytes (a \
         number with an optional k, M, G or T suffix, powers of 1000; inf for no limit) \
         [default: {}, or less under a memory limit: {:.0} % of the smallest of ulimit -v, ulimit \
         -d and the cgroup's memory limit, less {} for the program and each thread's {} MiB \
         stack (and, under ulimit -v, its {} MiB malloc arena)]",
        show(MAX_MEMORY),
        SHARE * 100.0,
        show(OWN),
        STACK >> 20,
        MALLOC_ARENA >> 20
    )
}

/// A limit on the memory of this process, set outside it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Limit {
    /// Bytes.
    pub(crate) bytes: f64,
    /// What sets it.
    pub(crate) kind: LimitKind,
}

/// What sets a [`Limit`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum LimitKind {
    /// The soft RLIMIT_AS: `ulimit -v`, which counts address space.
    AddressSpace,
    /// The soft RLIMIT_DATA: `ulimit -d`.
    Data,
    /// A cgroup's `memory.max` (v2) or `memory.limit_in_bytes` (v1): this file.
    Cgroup(PathBuf),
}

impl Limit {
    /// The limit as it is set: `ulimit -v 500000 kB`, `the cgroup's /sys/fs/cgroup/…/memory.max
    /// of 1.0 GB`.
    pub(crate) fn describe(&self) -> String {
        let kb = (self.bytes / 1024.0).round();
        match &self.kind {
            LimitKind::AddressSpace => format!("ulimit -v {kb} kB"),
            LimitKind::Data => format!("ulimit -d {kb} kB"),
            LimitKind::Cgroup(file) => {
                format!("the cgroup's {} of {}", file.display(), show(self.bytes))
            }
        }
    }

    /// What the program itself takes of this limit with `threads` worker threads.
    pub(crate) fn own(&self, threads: usize) -> f64 {
        let per_thread = match self.kind {
            LimitKind::AddressSpace => THREAD_ADDRESS_SPACE,
            LimitKind::Data | LimitKind::Cgroup(_) => THREAD_STACK,
        };
        OWN + threads as f64 * per_thread
    }

    /// The budget this limit leaves the data of a run with `threads` worker threads: [`SHARE`]
    /// of the limit less [`Limit::own`] (0 when that is all of it).
    pub(crate) fn budget(&self, threads: usize) -> f64 {
        (SHARE * (self.bytes - self.own(threads))).max(0.0)
    }
}

/// The limits this process runs under: its soft RLIMIT_AS and RLIMIT_DATA, and the memory
/// limit of its cgroup and the cgroup's ancestors (v2, or v1's memory controller), each where
/// it is set.
pub(crate) fn system_limits() -> Vec<Limit> {
    use rustix::process::{Resource, getrlimit};
    let mut limits = Vec::new();
    for (resource, kind) in [
        (Resource::As, LimitKind::AddressSpace),
        (Resource::Data, LimitKind::Data),
    ] {
        if let Some(bytes) = getrlimit(resource).current {
            limits.push(Limit {
                bytes: bytes as f64,
                kind,
            });
        }
    }
    if let Ok(text) = std::fs::read_to_string("/proc/self/cgroup") {
        let read = |p: &Path| std::fs::read_to_string(p).ok();
        limits.extend(cgroup_limit(&text, Path::new("/sys/fs/cgroup"), read));
    }
    limits
}

/// The smallest memory limit on the cgroup named in `proc_self_cgroup` (the text of
/// /proc/self/cgroup) and its ancestors, under the cgroup file system mounted at `root`:
/// `memory.max` for cgroup v2 (the line `0::PATH`), `memory.limit_in_bytes` under
/// `root/memory` for v1 (the line `N:…memory…:PATH`); `read` gives a file's text. `None`
/// where no level sets one.
pub(crate) fn cgroup_limit(
    proc_self_cgroup: &str,
    root: &Path,
    read: impl Fn(&Path) -> Option<String>,
) -> Option<Limit> {
    let mut found: Option<Limit> = None;
    for line in proc_self_cgroup.lines() {
        let mut fields = line.splitn(3, ':');
        let (Some(id), Some(controllers), Some(path)) =
            (fields.next(), fields.next(), fields.next())
        else {
            continue;
        };
        let (base, file) = if id == "0" && controllers.is_empty() {
            (root.to_path_buf(), "memory.max")
        } else if controllers.split(',').any(|c| c == "memory") {
            (root.join("memory"), "memory.limit_in_bytes")
        } else {
            continue;
        };
        let mut dir = base.join(path.trim_start_matches('/'));
        loop {
            let at = dir.join(file);
            if let Some(bytes) = read(&at).as_deref().and_then(memory_limit)
                && found.as_ref().is_none_or(|f| bytes < f.bytes)
            {
                found = Some(Limit {
                    bytes,
                    kind: LimitKind::Cgroup(at),
                });
            }
            if dir == base || !dir.pop() {
                break;
            }
        }
    }
    found
}

/// A cgroup memory limit file's value in bytes: `None` for none (`max` in v2; in v1, a value
/// of 2⁶² bytes or more, as the kernel writes for none: 9223372036854771712).
pub(crate) fn memory_limit(text: &str) -> Option<f64> {
    let text = text.trim();
    if text == "max" {
        return None;
    }
    text.parse::<u64>()
        .ok()
        .filter(|&b| b < 1 << 62)
        .map(|b| b as f64)
}

impl Budget {
    /// The budget of a run with `threads` worker threads (0 for a command without them), and
    /// the limit that set it when it is not `--max-memory` or the 2 GB default: the given
    /// `--max-memory`, or the smallest of 2 GB and each limit's [`Limit::budget`].
    pub(crate) fn limit(&self, threads: usize) -> (f64, Option<Limit>) {
        self.limit_under(threads, &system_limits())
    }

    /// [`Budget::limit`] under `limits`.
    fn limit_under(&self, threads: usize, limits: &[Limit]) -> (f64, Option<Limit>) {
        if let Some(given) = self.max_memory {
            return (given, None);
        }
        let mut budget = (MAX_MEMORY, None);
        for limit in limits {
            let b = limit.budget(threads);
            if b < budget.0 {
                budget = (b, Some(limit.clone()));
            }
        }
        budget
    }

    /// Checks an estimate against the budget of a command without worker threads.
    ///
    /// # Errors
    /// As [`Budget::check_threads`].
    pub(crate) fn check(&self, what: &str, bytes: f64) -> Result<(), String> {
        self.check_threads(what, bytes, 0)
    }

    /// Checks an estimate against the budget of a run with `threads` worker threads
    /// ([`Budget::limit`]); with `--max-memory` given, an estimate above what a limit leaves is
    /// warned of on stderr (the estimates are upper bounds: such a run may still fit).
    ///
    /// # Errors
    /// One line: "{what} needs ~{estimate}; the limit is {limit} (--max-memory)…", or
    /// "--max-memory: {what} needs ~{estimate}; the budget is {budget} (from {the limit that
    /// set it}…)…".
    pub(crate) fn check_threads(
        &self,
        what: &str,
        bytes: f64,
        threads: usize,
    ) -> Result<(), String> {
        self.check_under(what, bytes, threads, &system_limits())
    }

    /// [`Budget::check_threads`] under `limits`.
    fn check_under(
        &self,
        what: &str,
        bytes: f64,
        threads: usize,
        limits: &[Limit],
    ) -> Result<(), String> {
        let (budget, from) = self.limit_under(threads, limits);
        if let Some(limit) = from {
            return if bytes <= budget {
                Ok(())
            } else {
                Err(format!(
                    "--max-memory: {what} needs ~{}; the budget is {} (from {}: {} % of it less \
                     {} for the program and {threads} threads); lower them, or raise the limit",
                    show(bytes),
                    show(budget),
                    limit.describe(),
                    SHARE * 100.0,
                    show(limit.own(threads)),
                ))
            };
        }
        check(what, bytes, budget)?;
        // A given --max-memory is the user's to give: the estimates are upper bounds
        // (docs/performance/memory.md), so a run above what a limit leaves may still fit; it
        // is warned of, not refused.
        if self.max_memory.is_some()
            && let Some(limit) = limits.iter().find(|l| bytes > l.budget(threads))
        {
            crate::term::warning(&format!(
                "{what} needs ~{}, above the {} that {} leaves it: the run may end in an \
                 allocation failure (exit status 134)",
                show(bytes),
                show(limit.budget(threads)),
                limit.describe()
            ));
        }
        Ok(())
    }
}

/// The most worker threads whose stacks take at most half of what each of `limits` leaves
/// beside [`OWN`] (at least 1), and the limit that sets it, if one does.
pub(crate) fn most_threads(limits: &[Limit]) -> Option<(usize, Limit)> {
    limits
        .iter()
        .map(|l| {
            let n = (0.5 * (l.bytes - OWN) / THREAD_STACK).floor().max(1.0);
            (n.min(usize::MAX as f64) as usize, l.clone())
        })
        .min_by_key(|(n, _)| *n)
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
    fn cgroup_limits_are_read_from_the_process_cgroup_and_its_ancestors() {
        use std::collections::HashMap;
        let files = |pairs: &[(&str, &str)]| -> HashMap<PathBuf, String> {
            pairs
                .iter()
                .map(|(p, t)| (PathBuf::from(p), (*t).to_owned()))
                .collect()
        };
        let root = Path::new("/sys/fs/cgroup");
        // v2: the job's limit is on an ancestor of the step's cgroup.
        let v2 = files(&[
            ("/sys/fs/cgroup/slurm/job_7/step_0/memory.max", "max\n"),
            ("/sys/fs/cgroup/slurm/job_7/memory.max", "4000000000\n"),
            ("/sys/fs/cgroup/slurm/memory.max", "8000000000\n"),
        ]);
        let got = cgroup_limit("0::/slurm/job_7/step_0\n", root, |p| v2.get(p).cloned()).unwrap();
        assert_eq!(got.bytes, 4e9);
        assert_eq!(
            got.describe(),
            "the cgroup's /sys/fs/cgroup/slurm/job_7/memory.max of 4.0 GB"
        );
        // v1: the memory controller's line, its "no limit" value ignored.
        let v1 = files(&[
            (
                "/sys/fs/cgroup/memory/a/b/memory.limit_in_bytes",
                "9223372036854771712",
            ),
            ("/sys/fs/cgroup/memory/a/memory.limit_in_bytes", "536870912"),
        ]);
        let text = "9:name=systemd:/\n4:cpu,memory:/a/b\n0::/\n";
        let got = cgroup_limit(text, root, |p| v1.get(p).cloned()).unwrap();
        assert_eq!(got.bytes, 536_870_912.0);
        assert_eq!(
            got.kind,
            LimitKind::Cgroup("/sys/fs/cgroup/memory/a/memory.limit_in_bytes".into())
        );
        assert_eq!(cgroup_limit("0::/\n", root, |_| None), None);
        assert_eq!(cgroup_limit("garbage", root, |_| Some("1".into())), None);
        assert_eq!(memory_limit("max"), None);
        assert_eq!(memory_limit("1048576\n"), Some(1_048_576.0));
        assert_eq!(memory_limit("9223372036854771712"), None);
        assert_eq!(memory_limit("-1"), None);
    }

    #[test]
    fn the_default_budget_is_the_smallest_limit_less_the_program() {
        let v = Limit {
            bytes: 500_000.0 * 1024.0,
            kind: LimitKind::AddressSpace,
        };
        assert_eq!(v.describe(), "ulimit -v 500000 kB");
        // 512 MB less 40 MB and two threads' 66 MiB, 90 % of the rest.
        let two = 0.9 * (512e6 - 40e6 - 2.0 * 69_206_016.0);
        assert!((v.budget(2) - two).abs() < 1.0, "{}", v.budget(2));
        let default = Budget::default();
        assert_eq!(default.limit_under(2, &[]), (MAX_MEMORY, None));
        let (b, from) = default.limit_under(2, std::slice::from_ref(&v));
        assert_eq!((b, from.as_ref()), (v.budget(2), Some(&v)));
        let e = default
            .check_under("--x", 7.03e8, 2, std::slice::from_ref(&v))
            .unwrap_err();
        assert_eq!(
            e,
            "--max-memory: --x needs ~703 MB; the budget is 300 MB (from ulimit -v 500000 kB: 90 \
             % of it less 178 MB for the program and 2 threads); lower them, or raise the limit"
        );
        assert!(
            default
                .check_under("--x", 2.9e8, 2, std::slice::from_ref(&v))
                .is_ok()
        );
        // A limit above 2 GB leaves the default.
        let big = Limit {
            bytes: 1e12,
            kind: LimitKind::Data,
        };
        assert_eq!(
            default.limit_under(8, std::slice::from_ref(&big)).0,
            MAX_MEMORY
        );
        // A given --max-memory is taken as given.
        let given = Budget {
            max_memory: Some(5e9),
        };
        assert_eq!(given.limit_under(2, std::slice::from_ref(&v)), (5e9, None));
        assert!(
            given
                .check_under("--x", 7.03e8, 2, std::slice::from_ref(&v))
                .is_ok()
        );
        assert_eq!(most_threads(&[]), None);
        assert_eq!(
            most_threads(std::slice::from_ref(&v)).map(|(n, _)| n),
            Some(112)
        );
    }

    #[test]
    fn the_refusal_names_the_sizes_and_the_limit() {
        assert!(check("--x", 2e9, MAX_MEMORY).is_ok());
        assert!(check("--x", 2.1e9, MAX_MEMORY).is_err());
        let e = check("--blocks × --points", 9.8e10, MAX_MEMORY).unwrap_err();
        assert!(
            e.starts_with("--blocks × --points needs ~98 GB; the limit is 2.0 GB (--max-memory)"),
            "{e}"
        );
        assert_eq!(show(775e6), "775 MB");
        assert_eq!(show(512.0), "512 B");
    }
}
