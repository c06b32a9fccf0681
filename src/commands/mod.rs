//! The headless commands: each prints JSON (or text) on stdout for scripts and tests.

pub mod critical;
pub mod eval;
pub mod figure;
pub mod kinetic;
