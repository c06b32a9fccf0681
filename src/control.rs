//! Progress and cancellation shared between a long simulation and whoever watches it (a
//! progress line, the dashboard): all atomics, polled from another thread while the run goes
//! on.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Progress and cancellation of one run: a cancel flag, the units finished (particles of a
/// Monte Carlo) and the collisions counted so far.
#[derive(Debug, Default)]
pub struct Control {
    cancel: AtomicBool,
    particles: AtomicU64,
    collisions: AtomicU64,
}

impl Control {
    /// A fresh control: not cancelled, nothing done.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the run to stop; it returns [`Cancelled`] soon after (each simulation says how
    /// soon).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// True once [`Control::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Particles (units of work) finished so far.
    pub fn particles_done(&self) -> u64 {
        self.particles.load(Ordering::Relaxed)
    }

    /// Collisions counted so far.
    pub fn collisions(&self) -> u64 {
        self.collisions.load(Ordering::Relaxed)
    }

    /// Counts `n` more units finished.
    pub fn add_done(&self, n: u64) {
        self.particles.fetch_add(n, Ordering::Relaxed);
    }

    /// Counts `n` more collisions.
    pub fn add_collisions(&self, n: u64) {
        self.collisions.fetch_add(n, Ordering::Relaxed);
    }
}

/// The run was cancelled through its [`Control`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the run was cancelled")
    }
}

impl std::error::Error for Cancelled {}
