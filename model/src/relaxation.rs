//! Relaxation to the homogeneous cooling state (paper Sec. II.C): the trajectory φ(s) of (2.7)
//! from any φ0 ≥ 0, its distance Δφ(s) = φ(s) − φ_s from the stationary state, and the Lyapunov
//! decay ΔΦ(s) = Φ(ξ*, h; φ(s)) − Φ(ξ*, h; φ_s) ≥ 0 (2.24b), exact down to the underflow limit.
//!
//! # The factored rate
//!
//! (2.7) is the Ginzburg–Landau flow (2.24) dφ/ds = −n̄(φ)(H(φ) − h), with H the equation of state
//! (2.10), H(x) = x(√(1+x) − ξ*)/(1+x)^{3/2}, n̄ = (1+φ)^{3/2} and h = H(φ_s). With
//! a = √(1+φ), b = √(1+φ_s) and the gap g = b − ξ* = h b³/φ_s ≥ 0, the difference factors exactly:
//!
//! ```text
//! H(φ) − H(φ_s) = Δφ · N/((a+b) a³ b³),   N = (1−h) b³ φ + g (1 + ab),
//! dΔφ/ds = −R(φ) Δφ,   R(φ) = N/((a+b) b³) = [(1−h) φ + (g/b³)(1 + ab)]/(a + b) ≥ 0.
//! ```
//!
//! N is a sum of non-negative terms (no cancellation anywhere, the critical point and h → 1
//! included), so R is accurate to a few ulp. R(φ_s) = 1/τ* (2.26); at h = 0, ξ* = 1 (g = 0,
//! φ_s = 0) R = φ/(a+1) ≈ Δφ/2, hence the power law Δφ ≈ 2/s.
//!
//! # Integration variables
//!
//! Each stretch of the trajectory is integrated in the variables in which its solution is
//! nearly linear, so that the steps are set by the requested times rather than by the solution:
//!
//! 1. **The escape from below** (φ0 < φ_s/2, e.g. at rest, φ0 = 0), until φ ≥ φ_s/2:
//!    z = ln(1 + φ/c) with dz/ds = (φ_s − φ) R(φ)/(φ + c). Near φ = 0 the flow is
//!    dφ/ds ≈ h + λφ, λ = ξ* − 1 + 3h/2 (the slope of (2.7) at 0), so with c = h/λ the escape
//!    is z ≈ λs exactly, however many decades it climbs (at h = 10⁻³⁰⁰ it climbs 300, driven by h
//!    alone); from φ0 > 0, c ≤ φ0/1024 makes it z ≈ z0 + λs from the start (an exponential in the
//!    integrated variable would cost ~50 steps per e-fold). So c = min(h/λ, φ_s, φ0/1024), each
//!    term where it is positive, but never below the smallest normal double (a subnormal φ0);
//!    z(0) = ln(1 + φ0/c) is formed as ln φ0 − ln c where φ0/c overflows (φ0 ≥ 10⁴ at
//!    ξ* = 10⁶, h = 10⁻³⁰⁰, c = 10⁻³⁰⁶). φ = c expm1(z) keeps φ relative-exact where φ_s + Δφ
//!    would lose it, and a relative tolerance on z is one on φ where z is small. The point s = 0
//!    is φ0 itself, exactly.
//! 2. **The decay**, ln|Δφ|: Δφ never changes sign (R is finite), so d ln|Δφ|/ds = −R. Its
//!    right-hand side tends to the constant 1/τ* as Δφ → 0, so the late relaxation is non-stiff
//!    and the steps grow without bound; an absolute tolerance on ln|Δφ| is a relative tolerance
//!    on Δφ, at every scale. While R > 2/τ* (the nonlinear stretch; at the critical point
//!    h = 0, ξ* = 1 all of it, R ≈ Δφ/2 and Δφ ≈ 2/s) the time is σ = ln(1 + R0 (s − s0)),
//!    R0 = R at the stretch's start s0: the power law Δφ = Δφ0/(1 + R0 (s − s0)) is then
//!    ln|Δφ| = ln|Δφ0| − σ, a straight line, instead of a curve that costs ~200 steps a decade.
//!
//! All use the scalar Dormand–Prince 5(4) integrator of [`crate::ode`], which ends a step on
//! every requested time (in σ: σ(s), and the state there is the state at s).
//!
//! # The Lyapunov decay
//!
//! ΔΦ = ∫_{φ_s}^{φ} (H(x) − h) dx = ∫ (x − φ_s) R(x)/a³ dx: a non-negative integrand, no
//! subtraction. In w = ln((1+x)/(1+φ_s)), x − φ_s = b² expm1(w), dx = (1+x) dw and a = b e^{w/2}:
//!
//! ```text
//! ΔΦ = ∫_0^W b² expm1(w) R(x(w)) / (b e^{w/2}) dw,   W = ln(1 + Δφ/b²).
//! ```
//!
//! The integrand is analytic in the strip |Im w| < 2π (its only singularities are the zeros of
//! a + b) whatever ξ*, h and Δφ, so 8-point Gauss–Legendre over |W| ≤ 2 is accurate to ~1e-15
//! (Bernstein ellipse ρ ≈ 12.6), for Δφ of 10⁻¹⁵⁰ as for 10⁶; narrower ranges need fewer nodes
//! (3 once |W| ≤ 0.02).
//!
//! Farther out (|W| > 2: φ more than e² times away from φ_s in 1 + φ) ΔΦ is of the order of its
//! terms and the free energy (2.12) is subtracted in closed form. With d = a − b = Δφ/(a + b),
//!
//! ```text
//! ΔΦ = (1−h) Δφ − W − 2ξ* d (1 − 1/(ab)),
//! ```
//!
//! whose terms cancel there by a small factor only (≤ 5 in the limits worked out: large ξ*,
//! h → 1, near the critical point). model/tests/relaxation.rs checks it: continuous with the
//! quadrature across the switch (10⁴ random ξ*, h), equal to Φ(φ) − Φ(φ_s) far out, and against
//! the mpmath table (φ0 = 10³; φ0 = 0 and 1 at ξ* = 10⁶, where W ≈ −29). So a point costs ≤ 8
//! evaluations of R however far φ is from φ_s.

use std::sync::OnceLock;

use serde::Serialize;

use crate::maxent::Stationary;
use crate::ode::{Dopri5, Outcome, Tolerance};
use crate::quadrature::GaussLegendre;

/// One point of a relaxation trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    /// Time s (in collisions, 2.5).
    pub s: f64,
    /// φ(s) (2.7).
    pub phi: f64,
    /// Δφ(s) = φ(s) − φ_s, computed directly (not as a difference).
    pub delta_phi: f64,
    /// ΔΦ(s) = Φ(ξ*, h; φ(s)) − Φ(ξ*, h; φ_s) ≥ 0 (2.12, 2.24b).
    pub delta_free_energy: f64,
}

/// Local tolerance on ln|Δφ| (absolute) per step: a relative 1e-12 on Δφ per step. The
/// trajectories of assets/reference/relaxation.json then err by ≤ 2.3e-11 (model/tests), 400
/// times inside the 1e-8 target; 1e-13 costs a third more steps for a tenth of the error.
const TOL_LOG: Tolerance = Tolerance {
    atol: 1e-12,
    rtol: 0.0,
};
/// Local tolerance on z = ln(1 + φ/c) (relative) per step: relative on φ while z ≪ 1, and at
/// most 1e-13 · 730 < 1e-10 on ln(φ + c) per step at the end of the longest escape
/// (h = 10⁻³⁰⁰, ξ* = 10⁶); 1e-12 there would leave 4e-10 in the table.
const TOL_ESCAPE: Tolerance = Tolerance {
    atol: 0.0,
    rtol: 1e-13,
};

/// The smallest scale c of the escape variable z = ln(1 + φ/c): the smallest normal double, so
/// that φ + c and (φ_s − φ)R(φ)/(φ + c) never lose precision to subnormal rounding. (Only a
/// subnormal φ0 or, outside the model's domain, h < ~10⁻³⁰² with large ξ* reach it; the
/// escape from a c above h/λ or φ0/1024 then climbs exponentially in z for a few dozen e-folds,
/// ~50 steps each.)
const ESCAPE_SCALE_MIN: f64 = f64::MIN_POSITIVE;

/// The widest |W| of the ΔΦ quadrature; beyond it the closed form (module docs).
const QUADRATURE_RANGE: f64 = 2.0;

/// The ΔΦ quadrature rule for a range of width `width` ≤ 2 in w, built once per size: the
/// integrand is analytic for |Im w| < 2π, so an n-point rule errs by ~ρ^(−2n) with
/// ρ ≈ (2π + √(4π² + width²/4))/(width/2); n = 8 at width 2 (ρ ≈ 12.6), 4 below 0.25 (ρ ≈ 100),
/// 3 below 0.02 (ρ ≈ 1250): ≤ 1e-16 relative in each case.
fn gauss_legendre(width: f64) -> &'static GaussLegendre {
    static RULES: [OnceLock<GaussLegendre>; 3] =
        [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let (slot, n) = if width <= 0.02 {
        (0, 3)
    } else if width <= 0.25 {
        (1, 4)
    } else {
        (2, 8)
    };
    RULES[slot].get_or_init(|| GaussLegendre::new(n))
}

/// The stationary quantities that enter the factored rate R(φ).
#[derive(Debug, Clone, Copy)]
struct Rate {
    xi: f64,
    phi_s: f64,
    /// b = √(1+φ_s).
    b: f64,
    /// ln b² = ln(1+φ_s).
    ln_b2: f64,
    /// 1 − h.
    one_minus_h: f64,
    /// g/b³ = h/φ_s (0 at h = 0).
    g_over_b3: f64,
}

impl Rate {
    fn new(st: &Stationary) -> Self {
        let b = 1.0 + st.eps;
        Self {
            xi: st.xi,
            phi_s: st.phi,
            b,
            ln_b2: 2.0 * st.eps.ln_1p(),
            one_minus_h: 1.0 - st.h,
            g_over_b3: st.gap / (b * b * b),
        }
    }

    /// R(φ) = [(1−h)φ + (g/b³)(1 + ab)]/(a + b), a = √(1+φ): −d ln|Δφ|/ds at φ.
    fn at(&self, phi: f64) -> f64 {
        self.at_with(phi, (1.0 + phi).sqrt())
    }

    /// R(φ) given a = √(1+φ).
    fn at_with(&self, phi: f64, a: f64) -> f64 {
        (self.one_minus_h * phi + self.g_over_b3 * (1.0 + a * self.b)) / (a + self.b)
    }

    /// R(φ)/p for p = φ + c > 0, given φ/p: [(1−h)(φ/p) + (g/b³)(1 + ab)/p]/(a + b).
    fn over(&self, phi: f64, fraction: f64, p: f64) -> f64 {
        let a = (1.0 + phi).sqrt();
        (self.one_minus_h * fraction + self.g_over_b3 * (1.0 + a * self.b) / p) / (a + self.b)
    }

    /// ΔΦ at φ = φ_s + Δφ (see the module docs). Both are passed: the caller knows each one
    /// accurately (φ − φ_s would cancel when φ → φ_s, φ_s + Δφ when φ ≪ φ_s).
    fn lyapunov(&self, phi: f64, delta: f64) -> f64 {
        if delta == 0.0 {
            return 0.0;
        }
        let b2 = self.b * self.b;
        let r = delta / b2;
        // W = ln((1+φ)/(1+φ_s)); far below φ_s as the difference of logarithms, which keeps
        // the small φ exactly (ln1p(r) would see r → −1).
        let big_w = if r < -0.5 {
            phi.ln_1p() - self.ln_b2
        } else {
            r.ln_1p()
        };
        if !big_w.is_finite() {
            // Only outside the domain: φ = +∞ (ΔΦ = +∞) or NaN.
            return if delta > 0.0 { f64::INFINITY } else { f64::NAN };
        }
        if big_w.abs() > QUADRATURE_RANGE {
            let a = (1.0 + phi).sqrt();
            let d = delta / (a + self.b);
            let closed =
                self.one_minus_h * delta - big_w - 2.0 * self.xi * d * (1.0 - 1.0 / (a * self.b));
            return closed.max(0.0);
        }
        // With u = expm1(w/2): e^{w/2} = 1 + u, expm1(w) = u(2 + u), a = b(1 + u).
        let integrand = |w: f64| {
            let u = (0.5 * w).exp_m1();
            let e = u * (2.0 + u);
            // x = φ_s + b² expm1(w), or b² e^w − 1 once x < φ_s/2, where that loses less.
            let x = if e < -0.5 {
                b2 * (1.0 + u) * (1.0 + u) - 1.0
            } else {
                self.phi_s + b2 * e
            };
            self.b * e * self.at_with(x.max(0.0), self.b * (1.0 + u)) / (1.0 + u)
        };
        gauss_legendre(big_w.abs())
            .integrate(0.0, big_w, integrand)
            .max(0.0)
    }
}

/// ΔΦ = Φ(ξ*, h; φ) − Φ(ξ*, h; φ_s) ≥ 0 (2.12, 2.24b): the Lyapunov function of the relaxation,
/// as the integral ∫_{φ_s}^{φ} (H(x) − h) dx of a non-negative integrand (module docs), never as a
/// difference of free energies, so it has no noise floor.
///
/// Domain: finite φ ≥ 0 (the caller validates). Accuracy: ~1e-14 relative, given φ; for φ close
/// to φ_s the difference φ − φ_s itself carries the rounding of φ (use [`trajectory`], which keeps
/// Δφ separately, for late times).
pub fn delta_free_energy(st: &Stationary, phi: f64) -> f64 {
    Rate::new(st).lyapunov(phi, phi - st.phi)
}

/// The relaxation (2.7) from φ(0) = `phi0` at each of `times`, in the order given (any order,
/// duplicates allowed): φ(s), Δφ(s) = φ(s) − φ_s and ΔΦ(s) (2.24b).
///
/// Precondition (the caller validates): `phi0` finite and ≥ 0, every s finite and ≥ 0. Outside it
/// nothing panics: a negative or NaN s is taken as 0, s = +∞ as the limit s → ∞.
///
/// Special trajectories: φ0 = φ_s gives Δφ ≡ 0 and ΔΦ ≡ 0. At h = 0 with ξ* > 1, φ = 0 is an
/// unstable fixed point of (2.7) (dφ/ds = (ξ* − 1)φ + O(φ²)): from φ0 = 0 the impurity stays at
/// rest forever, φ(s) = 0, Δφ = −φ_s, and any φ0 > 0 relaxes to φ_s.
///
/// Accuracy target: Δφ(s) and ΔΦ(s) within 1e-8 relative for ξ* ∈ [0, 10⁶],
/// h ∈ {0} ∪ [10⁻³⁰⁰, 1 − 10⁻⁹], φ0 ≥ 0, as long as ΔΦ(s) > 10⁻²⁸⁰ (below, Δφ stays
/// relative-accurate until it underflows to ±0), the power law Δφ ≈ 2/s at h = 0, ξ* = 1
/// included; checked against assets/reference/relaxation.json (mpmath) by
/// model/tests/relaxation.rs. If φ0 is within a relative 1e-8 of φ_s, Δφ(0) = φ0 − φ_s
/// inherits the rounding of φ_s (~1e-16 relative) amplified by φ_s/|Δφ(0)|.
///
/// Cost: one Dormand–Prince step (6 evaluations of R) per requested time at least, plus a few
/// per e-fold of the nonlinear stretches; ΔΦ costs ≤ 8 evaluations of R per point.
pub fn trajectory(st: &Stationary, phi0: f64, times: &[f64]) -> Vec<Point> {
    let rate = Rate::new(st);
    let phi_s = st.phi;
    let mut order: Vec<usize> = (0..times.len()).collect();
    order.sort_by(|&i, &j| clean(times[i]).total_cmp(&clean(times[j])));
    let mut points = vec![
        Point {
            s: 0.0,
            phi: 0.0,
            delta_phi: 0.0,
            delta_free_energy: 0.0
        };
        times.len()
    ];
    let mut emit = |i: usize, phi: f64, delta: f64| {
        points[i] = Point {
            s: times[i],
            phi,
            delta_phi: delta,
            delta_free_energy: rate.lyapunov(phi, delta),
        };
    };

    let delta0 = phi0 - phi_s;
    if delta0 == 0.0 || (phi0 == 0.0 && st.h == 0.0) {
        // At rest in the stationary state, or on the unstable fixed point φ = 0 (h = 0, ξ* > 1).
        for &i in &order {
            emit(i, phi0, delta0);
        }
        return points;
    }

    let mut k = 0; // next entry of `order`
    // s = 0 is the initial state itself, exactly (no round trip through an integration variable).
    while let Some(&i) = order.get(k) {
        if clean(times[i]) > 0.0 {
            break;
        }
        emit(i, phi0, delta0);
        k += 1;
    }
    let mut t0 = 0.0;
    let mut log0 = delta0.abs().ln();
    if delta0 < 0.0 && phi0 < 0.5 * phi_s {
        // Stretch 1: the escape in z = ln(1 + φ/c), until φ ≥ φ_s/2.
        let lambda = st.xi - 1.0 + 1.5 * st.h;
        let mut c = phi_s;
        if lambda > 0.0 && st.h > 0.0 {
            c = c.min(st.h / lambda);
        }
        if phi0 > 0.0 {
            c = c.min(phi0 / 1024.0);
        }
        // Never below the normal range: φ + c and the right-hand side stay relative-exact
        // (a subnormal φ0 made φ0/1024 underflow to 0, hence ln c = −∞ and NaN).
        let c = c.max(ESCAPE_SCALE_MIN);
        // φ = c expm1(z); past z = 1 as e^{z + ln c} − c, which cannot overflow for φ ≤ φ_s
        // (c e^z alone does, at c = 10⁻³⁰⁶).
        let ln_c = c.ln();
        // z0 = ln(1 + φ0/c); φ0/c overflows for φ0 ≥ 1.8e308·c (e.g. φ0 = 10⁶, c = 10⁻³⁰⁶ at
        // ξ* = 10⁶, h = 10⁻³⁰⁰), where ln(1 + φ0/c) = ln φ0 − ln c to within c/φ0 < 10⁻³⁰⁸.
        let ratio = phi0 / c;
        let z0 = if ratio.is_finite() {
            ratio.ln_1p()
        } else {
            phi0.ln() - ln_c
        };
        let phi_of = |z: f64| {
            if z <= 1.0 {
                c * z.exp_m1()
            } else {
                (z + ln_c).exp() - c
            }
        };
        let mut ode = Dopri5::new(
            |_, z: f64| {
                let phi = phi_of(z);
                // φ + c = c e^z, and φ/(φ + c) = −expm1(−z) exactly: R(φ)/(φ + c) without
                // forming (1−h)φ, which is subnormal (and rounds to nothing) for a subnormal φ0.
                let scale = if z <= 1.0 {
                    c * z.exp()
                } else {
                    (z + ln_c).exp()
                };
                (phi_s - phi) * rate.over(phi, -(-z).exp_m1(), scale)
            },
            0.0,
            z0,
            TOL_ESCAPE,
        );
        let far = |z: f64| phi_of(z) >= 0.5 * phi_s;
        follow(
            &mut ode,
            times,
            &order,
            &mut k,
            |s| s,
            far,
            |i, z| {
                let phi = phi_of(z);
                emit(i, phi, phi - phi_s);
            },
        );
        t0 = ode.t();
        // The flow never crosses φ_s; the floor only guards against an impossible overshoot.
        log0 = (phi_s - phi_of(ode.y()))
            .max(f64::MIN_POSITIVE * phi_s)
            .ln();
    }

    // Stretch 2: ln|Δφ|, in σ = ln(1 + R0 (s − t0)) while R > 2/τ*, then in s.
    let sign = delta0.signum();
    let rate_at = |log_delta: f64| rate.at(phi_s + sign * log_delta.exp());
    let late = 2.0 * rate.at(phi_s);
    let r0 = rate_at(log0);
    if r0 > late {
        let mut ode = Dopri5::new(
            |sigma: f64, log_delta: f64| -rate_at(log_delta) * sigma.exp() / r0,
            0.0,
            log0,
            TOL_LOG,
        );
        let linear = |log_delta: f64| rate_at(log_delta) <= late;
        let sigma = |s: f64| ((s - t0) * r0).ln_1p();
        follow(
            &mut ode,
            times,
            &order,
            &mut k,
            sigma,
            linear,
            |i, log_delta| {
                let delta = sign * log_delta.exp();
                emit(i, phi_s + delta, delta);
            },
        );
        t0 += ode.t().exp_m1() / r0;
        log0 = ode.y();
    }
    let mut ode = Dopri5::new(|_, log_delta: f64| -rate_at(log_delta), t0, log0, TOL_LOG);
    let mut underflowed = false;
    for &i in &order[k..] {
        let s = clean(times[i]);
        // |Δφ| only shrinks: once it underflows (or at s = ∞) it is ±0 at every later time.
        if !underflowed && s < f64::INFINITY {
            ode.advance(s, |_| false);
            underflowed = ode.y().exp() == 0.0;
        }
        let delta = if underflowed || s == f64::INFINITY {
            sign * 0.0
        } else {
            sign * ode.y().exp()
        };
        emit(i, phi_s + delta, delta);
    }
    points
}

/// A requested time as the integrators take it: NaN and negative times are 0.
fn clean(s: f64) -> f64 {
    if s > 0.0 { s } else { 0.0 }
}

/// One stretch of a trajectory: for the sorted times from `order[*k]` on, advances `ode` to
/// `clock(s)` (its own time at s) and hands each state to `emit`, until the stretch ends: a step
/// makes `done` true, or s = ∞ (left to the last stretch). `*k` is left at the first time not
/// emitted.
fn follow<F: FnMut(f64, f64) -> f64>(
    ode: &mut Dopri5<F>,
    times: &[f64],
    order: &[usize],
    k: &mut usize,
    clock: impl Fn(f64) -> f64,
    done: impl Fn(f64) -> bool,
    mut emit: impl FnMut(usize, f64),
) {
    while let Some(&i) = order.get(*k) {
        let s = clean(times[i]);
        if s == f64::INFINITY || ode.advance(clock(s), &done) == Outcome::Stopped || done(ode.y()) {
            break;
        }
        emit(i, ode.y());
        *k += 1;
    }
}
