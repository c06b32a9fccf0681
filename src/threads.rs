//! The threads of `hcs mc` and `hcs md`: how many (`RAYON_NUM_THREADS`, checked), at most one
//! per unit of parallel work (a block of `hcs mc`, a replica of `hcs md`: each runs on one
//! thread, so threads beyond them would have nothing to do), and the rayon pool that runs
//! them.
//!
//! The pool is built here, explicitly, rather than by rayon on first use: rayon's implicit
//! global pool panics when it cannot start its threads (a pids cgroup, `ulimit -u`, an
//! address-space limit too small for the threads' stacks). Here a pool that cannot start asks
//! for half as many threads, down to one, and then for the calling thread alone, with one
//! warning line; only when even that fails is it an error (exit code 1).

use std::ffi::OsStr;

use crate::error::Error;

/// The variable that sets the number of threads, as rayon names it.
pub(crate) const VAR: &str = "RAYON_NUM_THREADS";

/// What [`VAR`] asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Asked {
    /// Unset, or 0 (rayon's meaning): one thread a core the process may run on
    /// ([`std::thread::available_parallelism`], which follows the CPU affinity and a cgroup's
    /// CPU quota).
    PerCore,
    /// This many threads.
    Exactly(usize),
}

/// The most threads [`VAR`] may ask for: rayon's own ceiling ([`rayon::max_num_threads`]).
fn most() -> usize {
    rayon::max_num_threads()
}

/// Reads [`VAR`]'s value (`None`: unset): 0 or unset for one thread a core, or a whole number
/// of threads from 1 to [`most`], in decimal digits only.
///
/// # Errors
/// One line naming the variable, what it accepts and the value given.
pub(crate) fn parse(value: Option<&OsStr>) -> Result<Asked, String> {
    let Some(value) = value else {
        return Ok(Asked::PerCore);
    };
    let text = value.to_str();
    let n = text
        .filter(|t| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()))
        .and_then(|t| t.parse::<usize>().ok())
        .filter(|&n| n <= most());
    match n {
        Some(0) => Ok(Asked::PerCore),
        Some(n) => Ok(Asked::Exactly(n)),
        None => Err(format!(
            "{VAR}: expected a whole number of threads from 1 to {}, or 0 for one a core, got {}",
            most(),
            crate::term::quote(&value.to_string_lossy())
        )),
    }
}

/// [`VAR`] as this process has it ([`parse`]).
///
/// # Errors
/// A usage error (exit code 2) for a value [`parse`] refuses.
pub(crate) fn asked() -> Result<Asked, Error> {
    parse(std::env::var_os(VAR).as_deref()).map_err(Error::usage)
}

/// The threads of a run: a rayon pool and its size.
pub(crate) struct Threads {
    pool: rayon::ThreadPool,
    count: usize,
    asked: Asked,
}

impl Threads {
    /// The pool's threads.
    pub(crate) fn count(&self) -> usize {
        self.count
    }

    /// Runs `work` in the pool: its parallel iterators use the pool's threads.
    pub(crate) fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        self.pool.install(work)
    }

    /// When [`VAR`] asked for more threads than the run's `units` (its blocks or replicas, one
    /// a thread; `unit` names them, "blocks", and `flag` sets them, "--blocks") in a shard of
    /// `shards`, one warning line: the threads that would sit idle, and how to give them work.
    /// Nothing when the number was not asked for (one a core by default: a run with fewer
    /// units than cores is not a mistake on a machine of one's own).
    pub(crate) fn warn_idle(&self, units: usize, unit: &str, flag: &str, shards: usize) {
        if let Some(text) = idle_warning(self.asked, units, unit, flag, shards) {
            crate::term::warning(&text);
        }
    }
}

/// The warning of [`Threads::warn_idle`], if there is one.
fn idle_warning(
    asked: Asked,
    units: usize,
    unit: &str,
    flag: &str,
    shards: usize,
) -> Option<String> {
    let Asked::Exactly(n) = asked else {
        return None;
    };
    if n <= units {
        return None;
    }
    let (place, over) = if shards == 1 {
        ("the run", String::new())
    } else {
        ("this shard", format!(" ({n} a shard over {shards} shards)"))
    };
    let unit = if units == 1 {
        unit.strip_suffix('s').unwrap_or(unit)
    } else {
        unit
    };
    let idle = match n - units {
        1 => "1 thread".to_owned(),
        k => format!("{k} threads"),
    };
    Some(format!(
        "{VAR}={n} but {place} has {units} {unit}, one a thread: {idle} would sit idle, so it \
         starts {units}; give {flag} ≥ {}{over} to keep {n} busy, or {VAR}={units}",
        n * shards
    ))
}

/// The cores this process may run on, as rayon counts them by default.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// Starts the threads of a run of `units` units of parallel work, as `asked`: that many
/// threads (one a core for [`Asked::PerCore`]), at most `units`. When they cannot be started,
/// half as many, down to one, then the calling thread alone, with one warning line naming
/// what was asked, what runs and why.
///
/// # Errors
/// A failure (exit code 1) when not even the calling thread can run the pool.
pub(crate) fn start(asked: Asked, units: usize) -> Result<Threads, Error> {
    let wanted = match asked {
        Asked::PerCore => cores(),
        Asked::Exactly(n) => n,
    }
    .min(units.max(1));
    let mut n = wanted;
    if let Some((most, limit)) = crate::budget::most_threads(&crate::budget::system_limits())
        && most < n
    {
        crate::term::warning(&format!(
            "starting {most} threads, not {wanted}: the stacks of more would take over half of \
             what {} leaves",
            limit.describe()
        ));
        n = most;
    }
    let mut first_error = None;
    let fallback = |count: usize, error: &Option<String>, alone: bool| {
        let runs = if alone {
            "running on the calling thread alone".to_owned()
        } else {
            format!("running on {count}")
        };
        crate::term::warning(&format!(
            "could not start {wanted} threads ({}); {runs}: the process is at a limit on \
             threads or memory (ulimit -u, ulimit -v, a pids cgroup)",
            error.as_deref().unwrap_or("no reason given")
        ));
    };
    loop {
        match rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|i| format!("hcs-worker-{i}"))
            .build()
        {
            Ok(pool) => {
                if first_error.is_some() {
                    fallback(n, &first_error, false);
                }
                return Ok(Threads {
                    pool,
                    count: n,
                    asked,
                });
            }
            Err(e) => {
                first_error.get_or_insert_with(|| e.to_string());
                if n == 1 {
                    break;
                }
                n /= 2;
            }
        }
    }
    // No thread could be started: the calling thread becomes the pool's one worker.
    match rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .use_current_thread()
        .build()
    {
        Ok(pool) => {
            fallback(1, &first_error, true);
            Ok(Threads {
                pool,
                count: 1,
                asked,
            })
        }
        Err(e) => Err(Error::failure(format!(
            "could not start a thread for the run ({}; then {e}): the process is at a limit on \
             threads or memory (ulimit -u, ulimit -v, a pids cgroup)",
            first_error.as_deref().unwrap_or("no reason given")
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayon_num_threads_is_a_count_or_0_for_one_a_core() {
        let p = |s: &str| parse(Some(OsStr::new(s)));
        assert_eq!(parse(None), Ok(Asked::PerCore));
        assert_eq!(p("0"), Ok(Asked::PerCore));
        assert_eq!(p("1"), Ok(Asked::Exactly(1)));
        assert_eq!(p("8"), Ok(Asked::Exactly(8)));
        assert_eq!(p(&most().to_string()), Ok(Asked::Exactly(most())));
        // The number the help (src/cli.rs, Environment) and the README give.
        #[cfg(target_pointer_width = "64")]
        assert_eq!(most(), 65535);
        for bad in [
            "abc",
            "-1",
            "",
            "2.5",
            " 4",
            "4 ",
            "+4",
            "1e3",
            "0x10",
            &(most() + 1).to_string(),
            "99999999999999999999999",
        ] {
            let e = p(bad).unwrap_err();
            assert!(
                e.starts_with("RAYON_NUM_THREADS: expected a whole number of threads from 1 to"),
                "{bad:?}: {e}"
            );
            assert!(e.contains("or 0 for one a core"), "{e}");
        }
    }

    #[test]
    fn threads_beyond_the_units_are_warned_of_only_when_asked_for() {
        assert_eq!(
            idle_warning(Asked::Exactly(8), 4, "blocks", "--blocks", 16).as_deref(),
            Some(
                "RAYON_NUM_THREADS=8 but this shard has 4 blocks, one a thread: 4 threads would \
                 sit idle, so it starts 4; give --blocks ≥ 128 (8 a shard over 16 shards) to \
                 keep 8 busy, or RAYON_NUM_THREADS=4"
            )
        );
        assert_eq!(
            idle_warning(Asked::Exactly(2), 1, "replicas", "--replicas", 1).as_deref(),
            Some(
                "RAYON_NUM_THREADS=2 but the run has 1 replica, one a thread: 1 thread would \
                 sit idle, so it starts 1; give --replicas ≥ 2 to keep 2 busy, or \
                 RAYON_NUM_THREADS=1"
            )
        );
        assert_eq!(
            idle_warning(Asked::Exactly(4), 4, "blocks", "--blocks", 1),
            None
        );
        assert_eq!(
            idle_warning(Asked::Exactly(2), 4, "blocks", "--blocks", 2),
            None
        );
        assert_eq!(
            idle_warning(Asked::PerCore, 1, "blocks", "--blocks", 1),
            None
        );
    }

    #[test]
    fn a_pool_has_at_most_one_thread_a_unit() {
        let t = start(Asked::Exactly(3), 2).unwrap();
        assert_eq!(t.count(), 2);
        assert_eq!(t.install(rayon::current_num_threads), 2);
        let t = start(Asked::Exactly(2), 5).unwrap();
        assert_eq!(t.install(rayon::current_num_threads), 2);
        assert_eq!(start(Asked::PerCore, 1).unwrap().count(), 1);
    }
}
