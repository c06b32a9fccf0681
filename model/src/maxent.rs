//! The maximum-entropy theory of the paper's Sec. II: the order parameter φ_s(ξ*, h), the
//! equation of state, the free energies and the response functions.
//!
//! Throughout, u = (1+φ)^½ and ε = u − 1 = φ/((1+φ)^½ + 1) ≥ 0; c = 1 − ξ*. Everything is
//! written in ε (or in w = 1/u for large φ) so that no formula subtracts nearly equal numbers:
//!
//! - φ = ε(2 + ε);
//! - the gap (1+φ)^½ − ξ* = ε + c, which at φ_s equals h(1+φ_s)^{3/2}/φ_s by (2.8a);
//! - (2+φ)/(1+φ)^½ − 2 = ε²/(1+ε) (the left side cancels at small φ);
//! - φ − ln(1+φ) − 2ε²/(1+ε) = J(ε) = 2 Σ_{n≥3} (−1)^{n+1} (n−1)/n εⁿ, an O(ε³) function.
//!
//! Accuracy (against the mpmath tables in assets/reference/maxent.json, made by
//! assets/reference/maxent.py): φ_s within a few ulp, every other quantity within 1e-12
//! relative, for ξ* ∈ [0, 10⁶] and h ∈ {0} ∪ [1e-300, 1 − 1e-9].

use crate::params::Params;
use serde::{Deserialize, Serialize};

/// The phase, as the paper defines it (Sec. II.B): by the control parameter ξ* alone.
///
/// The transition is sharp only at h = 0: normal for ξ* < 1, ordered for ξ* > 1, the critical
/// point at ξ* = 1. At h > 0 the same names say on which side of ξ* = 1 the parameters lie
/// (`Critical` is then the critical isotherm ξ* = 1 itself); how close they are is measured by
/// δ = (ξ*−1)/√h and [`in_critical_domain`], not by a third phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// ξ* < 1: φ_s ∝ h as h → 0 (2.9, first line).
    Normal,
    /// ξ* = 1: the critical point at h = 0, φ_s ≈ (2h)^½ as h → 0 (2.9, second line).
    Critical,
    /// ξ* > 1: φ_s → ξ*² − 1 as h → 0 (2.9, third line).
    Ordered,
}

impl Phase {
    /// The phase at ξ*.
    pub fn of(xi: f64) -> Self {
        match xi.partial_cmp(&1.0) {
            Some(std::cmp::Ordering::Less) => Self::Normal,
            Some(std::cmp::Ordering::Equal) => Self::Critical,
            _ => Self::Ordered,
        }
    }

    /// The lower-case name used in JSON and on screen.
    pub fn name(self) -> &'static str {
        match self {
            Self::Normal => "normal",
            Self::Critical => "critical",
            Self::Ordered => "ordered",
        }
    }
}

/// The largest h at which the program calls a point "in the critical domain": 10⁻².
///
/// The domain is the scaling region ξ* − 1 = h^½ δ, φ = h^½ η of Sec. V.C, an h → 0 notion: the
/// scaled equation of state drops terms of relative order h^½ η (from (1+φ)^½ and (1+φ)^{3/2}
/// in (2.10): with φ = h^½η, h = φ[(1+φ)^½ − ξ*]/(1+φ)^{3/2} becomes 1 = η(η/2 − δ)(1 +
/// O(h^½η))). Asking h^½ ≤ 0.1 keeps them at the 10 % level: over |δ| ≤ 1 the scaled form
/// h^½(δ + (δ²+2)^½) of (2.9b) is within 14 % of φ_s at h = 10⁻² and within 4.5 % at h = 10⁻³.
/// The paper's own examples near the transition (Figs. 1, 7: h = 10⁻², 10⁻³) lie within.
pub const CRITICAL_DOMAIN_H_MAX: f64 = 1e-2;

/// Whether (ξ*, h) lies in the critical domain: |δ| = |ξ*−1|/√h ≤ 1 with 0 < h ≤
/// [`CRITICAL_DOMAIN_H_MAX`], or the critical point itself (ξ* = 1, h = 0).
///
/// The comparison |ξ*−1| ≤ √h allows for the rounding of the inputs: ε (2.2e-16, twice the
/// rounding of a decimal ξ* near 1) absolute, and 2ε relative for √h. So points on the boundary
/// in decimal (ξ* = 0.9 or 1.1 at h = 10⁻², where δ is exactly ∓1 but computes as
/// −0.9999999999999998 or 1.0000000000000009) are inside whichever way their rounding went.
pub fn in_critical_domain(xi: f64, h: f64) -> bool {
    if h == 0.0 {
        return xi == 1.0;
    }
    h > 0.0
        && h <= CRITICAL_DOMAIN_H_MAX
        && (xi - 1.0).abs() <= h.sqrt() * (1.0 + 2.0 * f64::EPSILON) + f64::EPSILON
}

/// δ = (ξ*−1)/h^½ (Sec. V.C), the distance from ξ* = 1 in units of the critical domain's width.
/// At h = 0 it is its limit, −∞ below ξ* = 1 and +∞ above, and undefined (NaN) at the critical
/// point itself, where the limit depends on the path. Exact to the rounding of one division.
pub fn delta(xi: f64, h: f64) -> f64 {
    (xi - 1.0) / h.sqrt()
}

/// The stationary state (2.8a) at one (ξ*, h), with the auxiliary quantities that make the
/// response functions free of cancellation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stationary {
    /// ξ*.
    pub xi: f64,
    /// h.
    pub h: f64,
    /// The order parameter φ_s (2.8a).
    pub phi: f64,
    /// ε = (1+φ_s)^½ − 1.
    pub eps: f64,
    /// The gap (1+φ_s)^½ − ξ* = h(1+φ_s)^{3/2}/φ_s ≥ 0 (2.8a); 1 − ξ* or 0 at h = 0.
    pub gap: f64,
}

/// The stationary state at `p`: φ_s(ξ*, h), the unique positive root of (2.8a), equivalently
/// of the equation of state h = φ[(1+φ)^½ − ξ*]/(1+φ)^{3/2} (2.10) with (1+φ)^½ > ξ*.
///
/// At h = 0, φ_s = max(0, ξ*² − 1). Otherwise the root is bracketed and polished by safeguarded
/// Newton on one of two cubics that have no cancellation where they are used:
///
/// - φ_s ≤ 1: q(ε) = ε(2+ε)(ε + 1 − ξ*) − h(1+ε)³ on ε ∈ [max(0, ξ*−1), √2 − 1];
/// - φ_s > 1: g(w) = w(ξ*(1 − w²) + w) − (1 − h) on w = 1/(1+φ)^½ ∈ (0, min(2^{−½}, 1/ξ*)],
///   which keeps its accuracy as h → 1 where q loses log10(1/(1−h)) digits.
///
/// Which branch holds is decided exactly: φ_s > 1 iff h > H(1) = (√2 − ξ*)/(2√2).
/// Accuracy: a few ulp; at most ~8 Newton steps from the asymptotic initial guesses.
pub fn stationary(p: Params) -> Stationary {
    let (xi, h) = (p.xi(), p.h());
    let c = 1.0 - xi;
    if h == 0.0 {
        return if xi <= 1.0 {
            Stationary {
                xi,
                h,
                phi: 0.0,
                eps: 0.0,
                gap: c,
            }
        } else {
            Stationary {
                xi,
                h,
                phi: (xi - 1.0) * (xi + 1.0),
                eps: xi - 1.0,
                gap: 0.0,
            }
        };
    }
    let h_at_one = 0.5 - xi / (2.0 * std::f64::consts::SQRT_2);
    let eps = if h <= h_at_one {
        // Initial guess: the critical-domain form φ ≈ ξ*−1 + √((ξ*−1)² + 2h) (2.9b), written
        // without cancellation, which also reduces to h/(1−ξ*) in the normal phase.
        let root = (c * c + 2.0 * h).sqrt();
        let phi0 = if c > 0.0 {
            2.0 * h / (c + root)
        } else {
            root - c
        };
        let guess = phi0 / ((1.0 + phi0).sqrt() + 1.0);
        let q = |e: f64| {
            let gap = e + c;
            let u = 1.0 + e;
            let value = e * (2.0 + e) * gap - h * u * u * u;
            let slope = 2.0 * u * gap + e * (2.0 + e) - 3.0 * h * u * u;
            (value, slope)
        };
        newton_bracketed(q, c.min(0.0).abs(), std::f64::consts::SQRT_2 - 1.0, guess)
    } else {
        let k = 1.0 - h;
        let hi = std::f64::consts::FRAC_1_SQRT_2.min(1.0 / xi);
        // Initial guess: ordered asymptote φ ≈ ξ*² − 1 + 2ξ*⁴h/(ξ*² − 1) (2.9) when it is
        // above 1, and the elastic root φ = h/(1−h) otherwise; whichever is larger.
        let ordered = if xi > std::f64::consts::SQRT_2 {
            let s = (xi - 1.0) * (xi + 1.0);
            s + 2.0 * xi.powi(4) * h / s
        } else {
            0.0
        };
        let phi0 = ordered.max(h / k).max(1.0);
        let guess = 1.0 / (1.0 + phi0).sqrt();
        let g = |w: f64| {
            let value = w * (xi * (1.0 - w * w) + w) - k;
            let slope = xi * (1.0 - 3.0 * w * w) + 2.0 * w;
            (value, slope)
        };
        let w = newton_bracketed(g, 0.0, hi, guess);
        (1.0 - w) / w
    };
    let phi = eps * (2.0 + eps);
    let u = 1.0 + eps;
    Stationary {
        xi,
        h,
        phi,
        eps,
        gap: h * u * u * u / phi,
    }
}

/// φ_s(ξ*, h) (2.8a); see [`stationary`].
pub fn phi_s(p: Params) -> f64 {
    stationary(p).phi
}

/// Safeguarded Newton on a function that increases through its root on [lo, hi], with
/// f(lo) < 0 ≤ f(hi) (rounding may make an end's sign wrong by an ulp, which only moves the
/// root onto that end). Returns as soon as a Newton step is below an ulp of the iterate (the
/// guess may already be the root); bisects whenever a step leaves the bracket or fails to halve
/// the one before, so it converges from any guess.
fn newton_bracketed(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64, guess: f64) -> f64 {
    let mut x = guess.clamp(lo, hi);
    let mut last_step = hi - lo;
    for _ in 0..200 {
        let (value, slope) = f(x);
        if value == 0.0 {
            return x;
        }
        if value < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - value / slope;
        if (newton - x).abs() <= f64::EPSILON * x.abs() {
            return newton;
        }
        let next = if newton > lo && newton < hi && (newton - x).abs() <= 0.5 * last_step {
            newton
        } else {
            0.5 * (lo + hi)
        };
        last_step = (next - x).abs();
        x = next;
        if hi - lo <= 2.0 * f64::EPSILON * x.abs() {
            break;
        }
    }
    x
}

/// ε = (1+φ)^½ − 1 = φ/((1+φ)^½ + 1), exact to rounding for every φ ≥ 0.
pub fn eps_of(phi: f64) -> f64 {
    phi / ((1.0 + phi).sqrt() + 1.0)
}

/// J(ε) = φ − ln(1+φ) − 2ε²/(1+ε) with φ = ε(2+ε): the part of the free energy that is O(ε³).
///
/// For ε ≤ 1/2 the series 2 Σ_{n≥3} (−1)^{n+1}(n−1)/n εⁿ (alternating, |term ratio| ≤ ε), summed
/// to rounding; above, the closed form ε(2 + ε + ε²)/(1+ε) − 2 ln(1+ε), which loses at most a
/// factor 9 of relative accuracy at ε = 1/2 and less beyond.
fn cubic_part(eps: f64) -> f64 {
    if eps <= 0.5 {
        let mut sum = 0.0;
        let mut power = eps * eps * eps;
        let mut n = 3.0;
        let mut sign = 1.0;
        loop {
            let term = sign * power * (n - 1.0) / n;
            sum += term;
            if term.abs() <= 1e-17 * sum.abs() {
                break;
            }
            power *= eps;
            n += 1.0;
            sign = -sign;
        }
        2.0 * sum
    } else {
        eps * (2.0 + eps + eps * eps) / (1.0 + eps) - 2.0 * eps.ln_1p()
    }
}

/// The variational (Gibbs) free energy Φ(ξ*, h; φ) (2.12, 2.24):
/// Φ = (1−h)φ − ln(1+φ) − 2ξ*[(2+φ)/(1+φ)^½ − 2], evaluated as J(ε) + 2(1−ξ*)ε²/(1+ε) − hφ,
/// whose terms cancel by at most a small factor (near the critical point Φ ≈ ½(1−ξ*)φ² + φ³/6 −
/// hφ, the Landau form 2.21). Domain: φ ≥ 0. Accuracy: ≤ 1e-12 relative at φ = φ_s.
pub fn free_energy(xi: f64, h: f64, phi: f64) -> f64 {
    free_energy_at(xi, h, eps_of(phi), phi)
}

/// Φ(ξ*, h; φ) from ε and φ = ε(2+ε); see [`free_energy`].
///
/// Two groupings of the same terms: for ε ≤ 1 the Landau-like J(ε) + 2(1−ξ*)ε²/(1+ε) − hφ,
/// whose O(ε) parts cancel analytically; for ε > 1 the textbook (1−h)φ − ln(1+φ) − 2ξ*ε²/(1+ε),
/// which keeps its accuracy as h → 1 where φ_s ~ (1−h)^{−2} and J − hφ would cancel.
fn free_energy_at(xi: f64, h: f64, eps: f64, phi: f64) -> f64 {
    let entropy_part = 2.0 * eps * eps / (1.0 + eps);
    if eps <= 1.0 {
        cubic_part(eps) + (1.0 - xi) * entropy_part - h * phi
    } else {
        (1.0 - h) * phi - phi.ln_1p() - xi * entropy_part
    }
}

/// The equation of state h(φ, ξ*) = φ[(1+φ)^½ − ξ*]/(1+φ)^{3/2} (2.10), with the bracket
/// written (1 − ξ*) + ε, which does not cancel near the critical point, where (1+φ)^½ → ξ* →
/// 1. Its value at φ_s is h.
pub fn equation_of_state(xi: f64, phi: f64) -> f64 {
    let eps = eps_of(phi);
    let u = 1.0 + eps;
    phi * ((1.0 - xi) + eps) / (u * u * u)
}

/// The impurity cooling rate ξ0*(φ) = (1+φ)^½ (1 − h(1+φ)/φ) (2.6), whose intercept with the
/// line ξ* gives φ_s (2.8ab, Fig. 2). −∞ at φ = 0 for h > 0.
pub fn xi0(h: f64, phi: f64) -> f64 {
    let u = (1.0 + phi).sqrt();
    if phi == 0.0 {
        return if h == 0.0 { 1.0 } else { f64::NEG_INFINITY };
    }
    u * (1.0 - h * (1.0 + phi) / phi)
}

impl Stationary {
    fn u(&self) -> f64 {
        1.0 + self.eps
    }

    /// (1+φ_s)^½ − ξ*(1 − φ_s/2) = gap + ξ*φ_s/2, a sum of non-negative terms: the denominator
    /// of χ and the numerator of 1/τ* (2.14, 2.26). Zero only at the critical point h = 0, ξ* = 1.
    fn stiffness(&self) -> f64 {
        self.gap + 0.5 * self.xi * self.phi
    }

    /// The phase at these parameters ([`Phase::of`] ξ*).
    pub fn phase(&self) -> Phase {
        Phase::of(self.xi)
    }

    /// Whether these parameters lie in the critical domain ([`in_critical_domain`]).
    pub fn critical_domain(&self) -> bool {
        in_critical_domain(self.xi, self.h)
    }

    /// The Gibbs free energy Φ(ξ*, h) = Φ(ξ*, h; φ_s) (2.12).
    pub fn free_energy(&self) -> f64 {
        free_energy_at(self.xi, self.h, self.eps, self.phi)
    }

    /// The "entropy" Σ = ∂Φ/∂ξ* = −2[(2+φ_s)/(1+φ_s)^½ − 2] = −2ε²/(1+ε) (2.13).
    pub fn entropy(&self) -> f64 {
        // 0 − x rather than −x: +0 (not −0) at φ_s = 0.
        0.0 - 2.0 * self.eps * self.eps / self.u()
    }

    /// The susceptibility χ = ∂φ_s/∂h = (1+φ_s)^{5/2}/[(1+φ_s)^½ − ξ*(1 − φ_s/2)] (2.14);
    /// +∞ at the critical point h = 0, ξ* = 1.
    pub fn susceptibility(&self) -> f64 {
        self.u().powi(5) / self.stiffness()
    }

    /// The expansion coefficient α_h = ∂φ_s/∂ξ* = χ φ_s/(1+φ_s)^{3/2} (2.15). `None` at the
    /// critical point h = 0, ξ* = 1, where it jumps from 0 to 2 (2.19).
    pub fn expansion_coefficient(&self) -> Option<f64> {
        let stiffness = self.stiffness();
        if stiffness == 0.0 {
            return None;
        }
        let u = self.u();
        Some(u * u * self.phi / stiffness)
    }

    /// The heat capacity C_h = α_h²/χ = φ_s²/[(1+φ_s)^½ (gap + ξ*φ_s/2)] (2.16); continuous
    /// through the critical point, where it is 0 (α̂ = −1).
    pub fn heat_capacity(&self) -> f64 {
        if self.phi == 0.0 {
            return 0.0;
        }
        self.phi * self.phi / (self.u() * self.stiffness())
    }

    /// The inverse relaxation time 1/τ* = [(1+φ_s)^½ − ξ*(1 − φ_s/2)]/(1+φ_s) = n̄/χ (2.26);
    /// 0 at the critical point (critical slowing down).
    pub fn inv_tau(&self) -> f64 {
        let u = self.u();
        self.stiffness() / (u * u)
    }

    /// The relaxation time τ* (2.26); +∞ at the critical point.
    pub fn tau(&self) -> f64 {
        let u = self.u();
        u * u / self.stiffness()
    }

    /// The mean energy ratio ε0/ε = (m0/m) φ_s (Sec. II.A, Fig. 3) for impurities of mass ratio
    /// `mass_ratio` and restitution `alpha0`. For m0/m = +∞ (h = 0) it is the limit h → 0 with
    /// m0/m = (1+α0)/(2h) − 1 (2.3): (1+α0)/[2(1−ξ*)] for ξ* < 1, where φ_s → h/(1−ξ*) (2.9;
    /// the temperature ratio T0/T of (3.13)), and +∞ for ξ* ≥ 1, where φ_s stays finite or
    /// vanishes only as h^½.
    pub fn energy_ratio(&self, mass_ratio: f64, alpha0: f64) -> f64 {
        if mass_ratio < f64::INFINITY {
            mass_ratio * self.phi
        } else if self.xi < 1.0 {
            0.5 * (1.0 + alpha0) / (1.0 - self.xi)
        } else {
            f64::INFINITY
        }
    }
}

/// The small-h asymptotes of φ_s (2.9) and the critical-domain form (2.9b).
pub mod asymptotes {
    /// Normal phase, ξ* < 1: φ_s → h/(1 − ξ*) (2.8b, 2.9).
    pub fn normal(xi: f64, h: f64) -> f64 {
        h / (1.0 - xi)
    }

    /// Critical point, ξ* = 1: φ_s → (2h)^½ (2.9).
    pub fn critical(h: f64) -> f64 {
        (2.0 * h).sqrt()
    }

    /// Ordered phase, ξ* > 1: φ_s → ξ*² − 1 + 2ξ*⁴h/(ξ*² − 1) (2.9).
    pub fn ordered(xi: f64, h: f64) -> f64 {
        let s = (xi - 1.0) * (xi + 1.0);
        s + 2.0 * xi.powi(4) * h / s
    }

    /// The critical domain, h ≪ 1 and |ξ* − 1| ≪ 1: φ_s ≈ ξ* − 1 + ((ξ*−1)² + 2h)^½ (2.9b),
    /// written without cancellation for ξ* < 1.
    pub fn crossover(xi: f64, h: f64) -> f64 {
        let d = xi - 1.0;
        let root = (d * d + 2.0 * h).sqrt();
        if d < 0.0 {
            2.0 * h / (root - d)
        } else {
            d + root
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn st(xi: f64, h: f64) -> Stationary {
        stationary(Params::new(xi, h).unwrap())
    }

    #[test]
    fn elastic_fluid_gives_equipartition() {
        for h in [1e-300, 1e-8, 0.1, 0.5, 0.9, 1.0 - 1e-9] {
            let s = st(0.0, h);
            let want = h / (1.0 - h);
            assert!(
                (s.phi - want).abs() <= 4.0 * f64::EPSILON * want,
                "h={h}: {} vs {want}",
                s.phi
            );
        }
    }

    /// The equation of state brackets h between φ_s(1 ∓ 8 eps): φ_s is the root to 8 ulp.
    /// (Comparing H(φ_s) with h directly is ill-conditioned in the ordered phase, where
    /// H′(φ_s)·ulp(φ_s) ≫ h; and as h → 1 H itself rounds near 1, so that corner is left to
    /// the mpmath tables.)
    #[test]
    fn equation_of_state_brackets_h_within_8_ulp() {
        for xi in [0.0, 0.5, 0.9, 1.0, 1.1, 1.4, 1.5, 2.0, 30.0, 1e6] {
            for h in [1e-300, 1e-12, 1e-6, 1e-3, 0.3, 0.9] {
                let s = st(xi, h);
                let below = equation_of_state(xi, s.phi * (1.0 - 8.0 * f64::EPSILON));
                let above = equation_of_state(xi, s.phi * (1.0 + 8.0 * f64::EPSILON));
                assert!(
                    below <= h && h <= above,
                    "xi={xi} h={h}: {below} {h} {above}"
                );
            }
        }
    }

    #[test]
    fn free_energy_is_continuous_at_its_switch() {
        let at = |eps: f64| free_energy_at(1.2, 1e-3, eps, eps * (2.0 + eps));
        let (below, above) = (at(1.0), at(1.0f64.next_up()));
        assert!((above - below).abs() <= 1e-15 * below.abs());
    }

    #[test]
    fn cubic_part_is_continuous_at_its_switch() {
        let below = cubic_part(0.5);
        let above = cubic_part(0.5f64.next_up());
        assert!((above - below).abs() <= 1e-15 * below);
    }
}
