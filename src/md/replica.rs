//! One replica as it runs: its box, the clock of its samples (every τ step of about N/2
//! collisions) and the rescaling of its velocities (module docs of [`super`]). [`super::run_replica`]
//! runs one in blocks; the dashboard's molecular dynamics scene runs one live, in chunks, with
//! the same trajectory whatever the chunks (samples are at fixed τ, blocks at fixed collision
//! counts).

use super::pages::{Arrays, Heap};
use super::system::{Counts, System};
use super::{Cancelled, Config, Control, REORDER_MIN, REORDER_SAMPLES, RESCALE_FACTOR, start_in};

/// Collisions between two looks at the control (progress and cancel).
const REPORT_EVERY: u64 = 1 << 14;

/// A box in its scaled variables, with its sampling clock.
#[derive(Debug, Clone)]
pub(crate) struct Replica<A: Arrays = Heap> {
    sys: System<A>,
    /// τ between samples.
    dtau: f64,
    /// τ of the next sample, counted from the start of the current block.
    next_sample: f64,
    /// 3N: Σ_fluid v² at fluid temperature 1.
    target: f64,
    samples: u64,
    collisions: u64,
    /// τ of the blocks ended so far.
    tau_done: f64,
}

impl<A: Arrays> Replica<A> {
    /// Replica `replica` of `config` at its start ([`super::start`]).
    pub(crate) fn new(config: &Config, replica: usize) -> Self {
        let sys = start_in(config, replica);
        let fluid = sys.physics().fluid as f64;
        Self {
            dtau: config.sample_step(),
            next_sample: config.sample_step(),
            target: 3.0 * fluid,
            samples: 0,
            collisions: 0,
            tau_done: 0.0,
            sys,
        }
    }

    /// The box.
    pub fn system(&self) -> &System<A> {
        &self.sys
    }

    /// Collisions so far.
    pub(crate) fn collisions(&self) -> u64 {
        self.collisions
    }

    /// τ = ∫v_rms dt since the start.
    pub(crate) fn tau(&self) -> f64 {
        self.tau_done + self.sys.counts().tau
    }

    /// Runs `collisions` more collisions, calling `sample` with the box at each sample time,
    /// and telling `control` of the collisions done.
    ///
    /// # Errors
    /// [`Cancelled`] when `control` was cancelled (looked at every 2¹⁴ collisions).
    pub fn run(
        &mut self,
        collisions: u64,
        control: &Control,
        mut sample: impl FnMut(&System<A>),
    ) -> Result<(), Cancelled> {
        let end = self.collisions + collisions;
        let mut reported = self.collisions;
        while self.collisions < end {
            let sys = &mut self.sys;
            let t = sys.next_time();
            let tau = sys.counts().tau;
            if tau + sys.v_rms() * (t - sys.now()) >= self.next_sample {
                let ts = sys.now() + (self.next_sample - tau) / sys.v_rms();
                sys.advance_to(ts.clamp(sys.now(), t));
                sample(sys);
                self.next_sample += self.dtau;
                self.samples += 1;
                let drift = sys.fluid_v2() / self.target;
                if sys.physics().fluid >= REORDER_MIN
                    && self.samples.is_multiple_of(REORDER_SAMPLES)
                {
                    sys.reorder();
                }
                if !(1.0 / RESCALE_FACTOR..=RESCALE_FACTOR).contains(&drift) {
                    sys.rebuild(drift.recip().sqrt());
                }
                continue;
            }
            if sys.step() {
                self.collisions += 1;
                if self.collisions - reported >= REPORT_EVERY {
                    control.add_collisions(self.collisions - reported);
                    reported = self.collisions;
                    if control.is_cancelled() {
                        return Err(Cancelled);
                    }
                }
            }
        }
        control.add_collisions(self.collisions - reported);
        Ok(())
    }

    /// Ends a block: its counters, then the fluid temperature back to 1 ([`System::rebuild`]).
    pub(crate) fn end_block(&mut self) -> Counts {
        let counts = self.sys.take_counts();
        self.sys.rebuild((self.target / self.sys.fluid_v2()).sqrt());
        self.next_sample -= counts.tau;
        self.tau_done += counts.tau;
        counts
    }
}
