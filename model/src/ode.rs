//! An explicit embedded Runge–Kutta integrator for one scalar ODE y′ = f(t, y): the
//! Dormand–Prince 5(4) pair (J. R. Dormand and P. J. Prince, J. Comput. Appl. Math. 6, 19 (1980);
//! E. Hairer, S. P. Nørsett and G. Wanner, *Solving ODEs I*, Table II.5.2), with local
//! extrapolation (the 5th-order solution is kept), first-same-as-last stages, Hairer's initial
//! step (II.4) and a PI step-size controller (Gustafsson; Hairer–Wanner II.4 and IV.2).
//!
//! Every step ends exactly on the requested end time, so a caller that needs the solution at a
//! list of times gets each one without interpolation.
//!
//! Written by hand: a scalar Dormand–Prince stepper is sixty lines, and the ODE crates would bring
//! dependencies and dense vector machinery for a one-dimensional problem.

/// The Dormand–Prince 5(4) tableau: nodes c, stages a, 5th-order weights b, and the error weights
/// e = b − b̂ (b̂ the embedded 4th-order weights).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Local error tolerance: a step is accepted when its error estimate is at most
/// `atol + rtol·max(|y_old|, |y_new|)`. `atol = 0` gives pure relative control, which also
/// works from y = 0 when the solution leaves 0 linearly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Absolute tolerance.
    pub atol: f64,
    /// Relative tolerance.
    pub rtol: f64,
}

/// How [`Dopri5::advance`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The requested end time was reached exactly.
    Reached,
    /// An accepted step made the caller's stop condition true (before the end time).
    Stopped,
    /// The step size underflowed or f returned a non-finite value: the state is the last good one.
    Failed,
}

/// A Dormand–Prince 5(4) integration of y′ = f(t, y) in progress, forward in t.
#[derive(Debug, Clone)]
pub struct Dopri5<F> {
    f: F,
    tol: Tolerance,
    t: f64,
    y: f64,
    /// f(t, y), reused as the first stage of the next step (FSAL).
    dy: f64,
    /// The step the controller proposes next (0 until the first step is chosen).
    step: f64,
    /// The previous accepted error ratio, for the PI controller.
    err_prev: f64,
}

impl<F: FnMut(f64, f64) -> f64> Dopri5<F> {
    /// Starts at (t0, y0).
    pub fn new(mut f: F, t0: f64, y0: f64, tol: Tolerance) -> Self {
        let dy = f(t0, y0);
        Self {
            f,
            tol,
            t: t0,
            y: y0,
            dy,
            step: 0.0,
            err_prev: 1e-4,
        }
    }

    /// The current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The current state.
    pub fn y(&self) -> f64 {
        self.y
    }

    fn scale(&self, y_new: f64) -> f64 {
        self.tol.atol + self.tol.rtol * self.y.abs().max(y_new.abs())
    }

    /// Hairer's starting step (Solving ODEs I, II.4): h with h·|f| ≈ 1% of the tolerance scale,
    /// then corrected by the estimated second derivative; never beyond `span`.
    fn initial_step(&mut self, span: f64) -> f64 {
        let sc = self.scale(self.y);
        let (d0, d1) = (self.y.abs() / sc, self.dy.abs() / sc);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6 * span.max(f64::MIN_POSITIVE)
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(span);
        let y1 = self.y + h0 * self.dy;
        let d2 = ((self.f)(self.t + h0, y1) - self.dy).abs() / sc / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6 * h0)
        } else {
            (0.01 / d1.max(d2)).powf(0.2)
        };
        let h = (100.0 * h0).min(h1);
        if h.is_finite() && h > 0.0 {
            h.min(span)
        } else {
            span
        }
    }

    /// Advances to `t_end ≥ t`, landing on it exactly, unless an accepted step makes `stop(y)` true
    /// first. A step shortened to land on `t_end` does not shrink the next one.
    pub fn advance(&mut self, t_end: f64, mut stop: impl FnMut(f64) -> bool) -> Outcome {
        if self.step == 0.0 && t_end > self.t {
            self.step = self.initial_step(t_end - self.t);
        }
        while self.t < t_end {
            let natural = self.step;
            let last = self.t + natural >= t_end;
            let h = if last { t_end - self.t } else { natural };
            // NaN or zero steps, or steps below the resolution of t.
            if h.is_nan() || h <= 0.0 || self.t + h == self.t {
                return Outcome::Failed;
            }
            let (y_new, dy_new, err) = self.trial(h);
            // An estimate below the rounding of the increment itself is noise: without this floor
            // a long linear stretch (y′ constant, |Δy| huge) would cap the step at tol/ε.
            let noise = 16.0 * f64::EPSILON * (y_new - self.y).abs();
            let ratio = if err <= noise {
                0.0
            } else {
                err / self.scale(y_new)
            };
            if ratio.is_nan() || ratio > 1.0 || !y_new.is_finite() {
                // Rejected (or NaN): shrink without the PI memory, at most by 10.
                let shrink = if ratio.is_finite() {
                    (0.9 * ratio.powf(-0.2)).clamp(0.1, 0.9)
                } else {
                    0.1
                };
                self.step = h * shrink;
                continue;
            }
            // PI controller (β = 0.04, α = 0.2 − 0.75β), growth within [0.2, 10].
            let grow = if ratio == 0.0 {
                10.0
            } else {
                (0.9 * ratio.powf(-0.17) * self.err_prev.powf(0.04)).clamp(0.2, 10.0)
            };
            self.err_prev = ratio.max(1e-4);
            self.step = if last {
                (h * grow).max(natural)
            } else {
                h * grow
            };
            self.t = if last { t_end } else { self.t + h };
            self.y = y_new;
            self.dy = dy_new;
            if stop(self.y) && self.t < t_end {
                return Outcome::Stopped;
            }
        }
        Outcome::Reached
    }

    /// One step of size h: (y_new, f(t + h, y_new), |error estimate|).
    fn trial(&mut self, h: f64) -> (f64, f64, f64) {
        let mut k = [0.0; 7];
        k[0] = self.dy;
        let mut y_new = self.y;
        for i in 1..7 {
            let incr: f64 = A[i][..i].iter().zip(&k[..i]).map(|(a, k)| a * k).sum();
            y_new = self.y + h * incr;
            k[i] = (self.f)(self.t + C[i] * h, y_new);
        }
        // Row 7 of A is b (FSAL): y_new is the 5th-order solution and k[6] = f(t + h, y_new).
        let err: f64 = h * E.iter().zip(&k).map(|(e, k)| e * k).sum::<f64>();
        (y_new, k[6], err.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_satisfies_the_order_conditions() {
        // Row sums give c; b satisfies the bushy-tree conditions Σ b c^k = 1/(k+1) to order 5
        // and the embedded weights b̂ = b − e to order 4.
        for i in 0..7 {
            let sum: f64 = A[i].iter().sum();
            assert!((sum - C[i]).abs() < 1e-15, "row {i}");
        }
        let b = A[6];
        for k in 0..5 {
            let got: f64 = (0..6).map(|i| b[i] * C[i].powi(k)).sum();
            assert!((got - 1.0 / (f64::from(k) + 1.0)).abs() < 1e-15, "b, k={k}");
        }
        for k in 0..4 {
            let got: f64 = (0..7)
                .map(|i| (if i < 6 { b[i] } else { 0.0 } - E[i]) * C[i].powi(k))
                .sum();
            assert!((got - 1.0 / (f64::from(k) + 1.0)).abs() < 1e-15, "b̂, k={k}");
        }
        // Σ b_i a_ij c_j = 1/6 and Σ b_i a_ij c_j² = 1/12 (two of the order-3, 4 trees).
        let bac = |p: i32| -> f64 {
            (0..6)
                .map(|i| b[i] * (0..i).map(|j| A[i][j] * C[j].powi(p)).sum::<f64>())
                .sum()
        };
        assert!((bac(1) - 1.0 / 6.0).abs() < 1e-15);
        assert!((bac(2) - 1.0 / 12.0).abs() < 1e-15);
    }

    #[test]
    fn lands_on_each_time_and_meets_the_tolerance() {
        // y′ = −2ty, y(0) = 1: y = exp(−t²).
        let tol = Tolerance {
            atol: 0.0,
            rtol: 1e-12,
        };
        let mut ode = Dopri5::new(|t, y| -2.0 * t * y, 0.0, 1.0, tol);
        for t in [0.0, 0.1, 0.5, 1.0, 2.0, 3.0] {
            assert_eq!(ode.advance(t, |_| false), Outcome::Reached);
            assert_eq!(ode.t(), t);
            let want = (-t * t).exp();
            assert!(
                ((ode.y() - want) / want).abs() < 1e-10,
                "t={t}: {}",
                ode.y()
            );
        }
    }

    #[test]
    fn stops_when_the_condition_holds() {
        // y′ = y from 1: stop once y ≥ 2 (t ≥ ln 2).
        let tol = Tolerance {
            atol: 0.0,
            rtol: 1e-10,
        };
        let mut ode = Dopri5::new(|_, y| y, 0.0, 1.0, tol);
        assert_eq!(ode.advance(10.0, |y| y >= 2.0), Outcome::Stopped);
        assert!(ode.y() >= 2.0 && ode.t() < 10.0);
        assert!((ode.y() - ode.t().exp()).abs() < 1e-9 * ode.y());
    }

    #[test]
    fn reports_failure_instead_of_looping() {
        let tol = Tolerance {
            atol: 1e-12,
            rtol: 0.0,
        };
        let mut ode = Dopri5::new(|_, _| f64::NAN, 0.0, 1.0, tol);
        assert_eq!(ode.advance(1.0, |_| false), Outcome::Failed);
        assert_eq!(ode.y(), 1.0);
    }
}
