//! How a command fails: the process exit code and one line for stderr. Every command returns
//! an [`Error`]; `cli::main` prints its message through [`crate::term::error`] and exits with
//! its code.

use hcs_model::params::ParamError;

/// A failed command: its exit code and one line naming the flag (or file) and the problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// [`Error::USAGE`], [`Error::FAILURE`], or [`signal_status`] of the signal that cancelled
    /// the work.
    pub code: u8,
    /// One line, without the program's `error:` prefix.
    pub message: String,
}

impl Error {
    /// Bad input (a flag, a file, a missing terminal): nothing was computed.
    pub(crate) const USAGE: u8 = 2;
    /// The input was good but the work could not be done or written (stdout, the terminal).
    pub(crate) const FAILURE: u8 = 1;

    /// Bad input: exit code 2.
    pub(crate) fn usage(message: impl Into<String>) -> Self {
        Self {
            code: Self::USAGE,
            message: message.into(),
        }
    }

    /// A failure to do or write the work: exit code 1.
    pub(crate) fn failure(message: impl Into<String>) -> Self {
        Self {
            code: Self::FAILURE,
            message: message.into(),
        }
    }

    /// The `what` run cancelled by `signal` ("the Monte Carlo run was cancelled (SIGTERM)"):
    /// exit code [`signal_status`]`(signal)`, 130 for Ctrl-C, 143 for SIGTERM.
    pub(crate) fn cancelled(what: &str, signal: i32) -> Self {
        Self {
            code: signal_status(signal),
            message: format!("the {what} run was cancelled ({})", signal_name(signal)),
        }
    }

    /// The same error with its message rewritten by `f` (a context added).
    #[must_use]
    pub(crate) fn map(self, f: impl FnOnce(String) -> String) -> Self {
        Self {
            code: self.code,
            message: f(self.message),
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// The exit status of a process that `signal` ended, as a shell reports it: 128 + the signal's
/// number (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP). Every exit on a signal goes
/// through it: a cancelled run ([`Error::cancelled`]), a second Ctrl-C, the dashboard.
/// A number outside 1..=127 (no signal has one) gives 128 + 127 = 255 at most.
pub(crate) fn signal_status(signal: i32) -> u8 {
    128 + u8::try_from(signal.clamp(0, 127)).unwrap_or(127)
}

/// A signal's name for a message: `SIGINT`, `SIGTERM`, `SIGHUP`, else `signal N`.
pub(crate) fn signal_name(signal: i32) -> String {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM};
    match signal {
        SIGINT => "SIGINT".into(),
        SIGTERM => "SIGTERM".into(),
        SIGHUP => "SIGHUP".into(),
        SIGQUIT => "SIGQUIT".into(),
        n => format!("signal {n}"),
    }
}

/// A parameter out of the model's domain is bad input, in the words of the command line
/// ([`crate::args::describe`]: the flag named with its dashes).
impl From<ParamError> for Error {
    fn from(e: ParamError) -> Self {
        Self::usage(crate::args::describe(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

    /// The statuses `--help` promises (Exit status: 128 + N).
    #[test]
    fn a_signal_exits_as_the_shell_reports_it() {
        assert_eq!(signal_status(SIGINT), 130);
        assert_eq!(signal_status(SIGTERM), 143);
        assert_eq!(signal_status(SIGHUP), 129);
        assert_eq!(signal_status(1000), 255);
        let e = Error::cancelled("Monte Carlo", SIGTERM);
        assert_eq!(e.code, 143);
        assert_eq!(e.message, "the Monte Carlo run was cancelled (SIGTERM)");
        assert_eq!(Error::cancelled("molecular dynamics", SIGINT).code, 130);
    }
}
