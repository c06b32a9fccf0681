//! Validated parameters of the heavy-impurity model.
//!
//! The model is fixed by two numbers: the control parameter ξ* (fluid cooling rate over the
//! impurity–fluid collision rate) and the field h (a measure of the mass ratio). Physical inputs
//! map onto them through the paper's relations (2.3) and (2.6):
//!
//! ```text
//! h  = (1 + α0)/2 · 1/(1 + m0/m)                 (2.3)
//! ξ* = κ (1 − α²) / (4√2 h),  κ = (g/g0)(σ/σ̄)²,  σ̄ = (σ + σ0)/2     (2.6)
//! ```
//!
//! Domain: ξ* ∈ [0, 10⁶] (the range over which every accuracy target is stated), h ∈ [0, 1).
//! Every violation is a [`ParamError`] that names the parameter and its allowed range.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest ξ* the model accepts: the accuracy targets are stated on ξ* ∈ [0, 10⁶].
pub const XI_MAX: f64 = 1e6;

/// An interval of finite numbers, `[min, max]` or `[min, max)`: the domain of a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// The smallest value (always included).
    pub min: f64,
    /// The upper end.
    pub max: f64,
    /// Whether `max` itself is excluded.
    pub max_open: bool,
    /// The range in the words of a [`ParamError`]: "a finite number in " and
    /// [`Domain::interval`].
    pub allowed: &'static str,
}

impl Domain {
    /// `[min, max]`, described as `allowed` in errors.
    pub const fn closed(min: f64, max: f64, allowed: &'static str) -> Self {
        Self {
            min,
            max,
            max_open: false,
            allowed,
        }
    }

    /// Whether `x` is a finite number in the interval.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite() && x >= self.min && (x < self.max || !self.max_open && x == self.max)
    }

    /// The interval as written in messages and help: `[0, 1e6]`, `[0, 1)`, `[1e-4, 1e3]` (a
    /// bound outside [10⁻³, 10³) in exponent form).
    pub fn interval(&self) -> String {
        let bound = |x: f64| {
            if x == 0.0 || (1e-3..1e3).contains(&x.abs()) {
                format!("{x}")
            } else {
                format!("{x:e}")
            }
        };
        let close = if self.max_open { ')' } else { ']' };
        format!("[{}, {}{close}", bound(self.min), bound(self.max))
    }

    /// `value` when it lies in the domain.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `name` and the domain.
    pub fn check(&self, name: &'static str, value: f64) -> Result<f64, ParamError> {
        check(name, self.allowed, value, self.contains(value))
    }
}

/// The domain of ξ*: [0, 10⁶] ([`XI_MAX`]).
pub const XI_DOMAIN: Domain = Domain::closed(0.0, XI_MAX, "a finite number in [0, 1e6]");

/// The domain of h: [0, 1) (h = 1 would be an impurity of zero mass, (2.3)).
pub const H_DOMAIN: Domain = Domain {
    min: 0.0,
    max: 1.0,
    max_open: true,
    allowed: "a finite number in [0, 1)",
};

/// Why an h in [`H_DOMAIN`] below the smallest normal double (2.2e-308) is refused: a subnormal
/// carries fewer digits than the accuracy targets need (φ_s ≈ h/(1−ξ*) at h = 1e-323 has two
/// bits; τ* came out 2.000 instead of 1.429 at ξ* = 0.3). h = 0, the limit, is kept.
pub const H_SUBNORMAL: &str = "0 or a finite number in [2.2250738585072014e-308, 1) (below, a \
                               subnormal double holds too few digits of h)";

/// The domain of a coefficient of restitution (α, α0): [0, 1].
pub const RESTITUTION_DOMAIN: Domain = Domain::closed(0.0, 1.0, "a finite number in [0, 1]");

/// The range of a parameter that must be positive (m0/m, σ0/σ, g, g0), in the words of a
/// [`ParamError`].
pub const POSITIVE: &str = "a finite number > 0";

/// A parameter that was missing, out of range or in conflict with another. Parameters are
/// named by their field in [`Inputs`] (`xi`, `h`, `alpha`, `mass_ratio`, `alpha0`,
/// `sigma_ratio`, `g`, `g0`; `kappa` for the derived κ); a user interface spells them its own
/// way (a command line as its flags).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamError {
    /// `name` is outside `allowed` (or not a finite number).
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// Its range, in words.
        allowed: &'static str,
        /// The value given.
        value: f64,
    },
    /// The count `name` is outside `allowed` (a count is shown as the integer given, which an
    /// `f64` could round).
    CountOutOfRange {
        /// The count's name.
        name: &'static str,
        /// Its range, in words.
        allowed: &'static str,
        /// The count given.
        value: u64,
    },
    /// `name` is outside `allowed`, a range that the value of another parameter, `by`, sets
    /// (for the reason `why`).
    OutOfRangeWith {
        /// The parameter's name.
        name: &'static str,
        /// Its range at `by_value`, in words.
        allowed: String,
        /// The value given.
        value: f64,
        /// The parameter that sets the range.
        by: &'static str,
        /// That parameter's value.
        by_value: f64,
        /// Why it sets the range.
        why: &'static str,
    },
    /// Both `a` and `b` were given, but they determine the same quantity.
    Overdetermined {
        /// One way of giving the quantity.
        a: &'static str,
        /// The other.
        b: &'static str,
    },
    /// Neither of the two ways to give a quantity was used.
    Missing {
        /// One way of giving the quantity.
        a: &'static str,
        /// The other.
        b: &'static str,
    },
    /// A derived quantity fell outside the model's domain.
    Derived {
        /// The derived quantity.
        name: &'static str,
        /// What it was derived from.
        from: &'static str,
        /// Why it is outside the domain.
        reason: String,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::OutOfRange {
                name,
                allowed,
                value,
            } => {
                write!(f, "{name} must be {allowed}, got {}", show(*value))
            }
            Self::CountOutOfRange {
                name,
                allowed,
                value,
            } => write!(f, "{name} must be {allowed}, got {value}"),
            Self::OutOfRangeWith {
                name,
                allowed,
                value,
                by,
                by_value,
                why,
            } => write!(
                f,
                "{name} must be {allowed} at {by} = {}, got {}: {why}",
                show(*by_value),
                show(*value)
            ),
            Self::Overdetermined { a, b } => {
                write!(
                    f,
                    "{a} and {b} both determine the same quantity: give only one"
                )
            }
            Self::Missing { a, b } => write!(f, "give {a} or {b}"),
            Self::Derived { name, from, reason } => {
                write!(f, "{name} derived from {from} is out of range: {reason}")
            }
        }
    }
}

impl std::error::Error for ParamError {}

impl ParamError {
    /// `Ok` when `ok` holds and `value` is finite, else [`ParamError::OutOfRange`].
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `name` and its range `allowed`.
    pub fn need(
        name: &'static str,
        allowed: &'static str,
        value: f64,
        ok: bool,
    ) -> Result<(), Self> {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(Self::OutOfRange {
                name,
                allowed,
                value,
            })
        }
    }

    /// `Ok` when `ok` holds, else [`ParamError::CountOutOfRange`].
    ///
    /// # Errors
    /// [`ParamError::CountOutOfRange`] naming `name` and its range `allowed`.
    pub fn need_count(
        name: &'static str,
        allowed: &'static str,
        value: u64,
        ok: bool,
    ) -> Result<(), Self> {
        if ok {
            Ok(())
        } else {
            Err(Self::CountOutOfRange {
                name,
                allowed,
                value,
            })
        }
    }

    /// The parameter the error is about (the first one for a conflict).
    pub fn param(&self) -> &'static str {
        match self {
            Self::OutOfRange { name, .. }
            | Self::CountOutOfRange { name, .. }
            | Self::OutOfRangeWith { name, .. }
            | Self::Derived { from: name, .. } => name,
            Self::Overdetermined { a, .. } | Self::Missing { a, .. } => a,
        }
    }
}

/// `x` as an error message shows it: the shortest digits that read back as `x`, in exponent form
/// (`1e308`, `-5e-324`) where the plain decimal would run to more than 16 digits.
pub fn show(x: f64) -> String {
    let magnitude = x.abs();
    if magnitude == 0.0 || !magnitude.is_finite() || (1e-4..1e16).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn check(
    name: &'static str,
    allowed: &'static str,
    value: f64,
    ok: bool,
) -> Result<f64, ParamError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(ParamError::OutOfRange {
            name,
            allowed,
            value,
        })
    }
}

/// The two numbers that fix the model: ξ* ∈ [0, 10⁶] and h ∈ [0, 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Params {
    xi: f64,
    h: f64,
}

impl Params {
    /// Validates ξ* ∈ [0, 10⁶] and h ∈ [0, 1).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming `xi` or `h` when a value is NaN, infinite or outside
    /// its range.
    pub fn new(xi: f64, h: f64) -> Result<Self, ParamError> {
        let xi = XI_DOMAIN.check("xi", xi)?;
        let h = H_DOMAIN.check("h", h)?;
        if h != 0.0 && !h.is_normal() {
            return Err(ParamError::OutOfRange {
                name: "h",
                allowed: H_SUBNORMAL,
                value: h,
            });
        }
        // −0.0 passes the range checks; store +0 so that sign-sensitive code never sees it.
        Ok(Self {
            xi: xi + 0.0,
            h: h + 0.0,
        })
    }

    /// The control parameter ξ*.
    pub fn xi(self) -> f64 {
        self.xi
    }

    /// The field h.
    pub fn h(self) -> f64 {
        self.h
    }
}

/// The collision constants that enter κ = (g/g0)(σ/σ̄)² and h: impurity restitution α0,
/// diameter ratio σ0/σ and contact values g, g0. Defaults: all 1 (κ = 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Collision {
    /// Impurity–fluid restitution coefficient α0 ∈ [0, 1].
    pub alpha0: f64,
    /// Diameter ratio σ0/σ > 0.
    pub sigma_ratio: f64,
    /// Fluid–fluid pair correlation at contact g > 0.
    pub g: f64,
    /// Impurity–fluid pair correlation at contact g0 > 0.
    pub g0: f64,
}

impl Default for Collision {
    fn default() -> Self {
        Self {
            alpha0: 1.0,
            sigma_ratio: 1.0,
            g: 1.0,
            g0: 1.0,
        }
    }
}

impl Collision {
    /// Validates α0 ∈ [0, 1], σ0/σ, g, g0 > 0, and κ = (g/g0)(σ/σ̄)² a normal double (finite,
    /// not rounded to 0 or to a subnormal).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] naming the offending constant; [`ParamError::Derived`] for κ,
    /// from the constant of g, g0, σ0/σ whose factor in κ is the largest (in magnitude of its
    /// logarithm).
    pub fn new(alpha0: f64, sigma_ratio: f64, g: f64, g0: f64) -> Result<Self, ParamError> {
        let positive = POSITIVE;
        let collision = Self {
            alpha0: RESTITUTION_DOMAIN.check("alpha0", alpha0)?,
            sigma_ratio: check("sigma_ratio", positive, sigma_ratio, sigma_ratio > 0.0)?,
            g: check("g", positive, g, g > 0.0)?,
            g0: check("g0", positive, g0, g0 > 0.0)?,
        };
        let kappa = collision.kappa();
        if kappa.is_normal() {
            return Ok(collision);
        }
        Err(ParamError::Derived {
            name: "kappa",
            from: collision.kappa_culprit(),
            reason: format!(
                "κ = (g/g0)(σ/σ̄)² {} to {} (g = {}, g0 = {}, σ0/σ = {}); it must be a finite \
                 number in [{:e}, {:e}]",
                if kappa < 1.0 {
                    "underflows"
                } else {
                    "overflows"
                },
                show(kappa),
                show(collision.g),
                show(collision.g0),
                show(collision.sigma_ratio),
                f64::MIN_POSITIVE,
                f64::MAX
            ),
        })
    }

    /// The constant of g, g0 and σ0/σ that moves κ furthest from 1: the one whose factor in κ
    /// (g, 1/g0, (σ/σ̄)²) has the logarithm of largest magnitude (g on a tie).
    fn kappa_culprit(self) -> &'static str {
        let half_sum = 0.5 * (1.0 + self.sigma_ratio);
        [
            ("g", self.g.ln()),
            ("g0", self.g0.ln()),
            ("sigma_ratio", 2.0 * half_sum.ln()),
        ]
        .into_iter()
        .fold(("g", -1.0), |best, (name, log)| {
            if log.abs() > best.1 {
                (name, log.abs())
            } else {
                best
            }
        })
        .0
    }

    /// κ as a message shows it: `κ = (g/g0)(σ/σ̄)² = 1` at the defaults, else with the constants
    /// it comes from.
    fn kappa_shown(self) -> String {
        let kappa = format!("κ = (g/g0)(σ/σ̄)² = {}", show(self.kappa()));
        if (self.g, self.g0, self.sigma_ratio) == (1.0, 1.0, 1.0) {
            kappa
        } else {
            format!(
                "{kappa} from g = {}, g0 = {}, σ0/σ = {}",
                show(self.g),
                show(self.g0),
                show(self.sigma_ratio)
            )
        }
    }

    /// Who is named when ξ*(α) = κ(1−α²)/(4√2 h) leaves the domain: the constant behind κ
    /// ([`Self::kappa_culprit`]) when κ > 1 weighs more in ξ* than 1/h does, else α.
    fn xi_culprit(self, h: f64) -> &'static str {
        let kappa = self.kappa();
        if kappa > 1.0 && kappa.ln() > -h.ln() {
            self.kappa_culprit()
        } else {
            "alpha"
        }
    }

    /// κ = (g/g0)(σ/σ̄)² with σ̄/σ = (1 + σ0/σ)/2 (2.6).
    pub fn kappa(self) -> f64 {
        let half_sum = 0.5 * (1.0 + self.sigma_ratio);
        self.g / self.g0 / (half_sum * half_sum)
    }

    /// h = (1 + α0)/2 · 1/(1 + m0/m) (2.3).
    pub fn h_from_mass_ratio(self, mass_ratio: f64) -> f64 {
        0.5 * (1.0 + self.alpha0) / (1.0 + mass_ratio)
    }

    /// m0/m = (1 + α0)/(2h) − 1 (2.3), when it is positive and finite, and +∞ at h = 0 (the
    /// infinitely heavy impurity of that limit); `None` where no mass ratio gives h (h ≥
    /// (1 + α0)/2) or where it overflows (h below about 1e-308).
    pub fn mass_ratio_from_h(self, h: f64) -> Option<f64> {
        if h == 0.0 {
            return Some(f64::INFINITY);
        }
        let m = (0.5 * (1.0 + self.alpha0) - h) / h;
        (m.is_finite() && m > 0.0).then_some(m)
    }

    /// ξ* = κ(1 − α²)/(4√2 h) (2.6), with ξ* = 0 for α = 1 at any h (no fluid cooling).
    /// `None` when α < 1 and ξ* is infinite (h = 0) or overflows (a huge κ or a tiny h).
    pub fn xi_from_alpha(self, alpha: f64, h: f64) -> Option<f64> {
        // 1 − α² = (1 − α)(1 + α) is exact for α near 1, where the subtraction would round.
        let cooling = (1.0 - alpha) * (1.0 + alpha);
        if cooling == 0.0 {
            return Some(0.0);
        }
        let xi = self.kappa() * cooling / (4.0 * std::f64::consts::SQRT_2 * h);
        xi.is_finite().then_some(xi)
    }

    /// The α ∈ [0, 1] with ξ*(α, h) = `xi`, if there is one: α = √(1 − 4√2 h ξ*/κ).
    pub fn alpha_from_xi(self, xi: f64, h: f64) -> Option<f64> {
        let cooling = 4.0 * std::f64::consts::SQRT_2 * h * xi / self.kappa();
        (cooling.is_finite() && cooling <= 1.0).then(|| (1.0 - cooling).sqrt())
    }
}

/// What a user may give: ξ* or α, h or m0/m, and the collision constants.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// ξ*, the reduced cooling rate (2.6).
    pub xi: Option<f64>,
    /// h = μ(1 + α0)/2, the field (2.3).
    pub h: Option<f64>,
    /// α, the fluid's restitution coefficient (gives ξ* with h).
    pub alpha: Option<f64>,
    /// m0/m, the mass ratio (gives h with α0).
    pub mass_ratio: Option<f64>,
    /// α0 ([`Collision::alpha0`]).
    pub alpha0: Option<f64>,
    /// σ0/σ ([`Collision::sigma_ratio`]).
    pub sigma_ratio: Option<f64>,
    /// g ([`Collision::g`]).
    pub g: Option<f64>,
    /// g0 ([`Collision::g0`]).
    pub g0: Option<f64>,
}

/// Validated inputs: the model parameters and what is known of the physical ones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Resolved {
    /// ξ* and h.
    pub params: Params,
    /// The collision constants.
    pub collision: Collision,
    /// α, when it was given.
    pub alpha: Option<f64>,
    /// m0/m, when given or derivable from h ([`Collision::mass_ratio_from_h`]: +∞ at h = 0).
    pub mass_ratio: Option<f64>,
}

impl Inputs {
    /// Resolves the inputs into [`Params`]: ξ* from `xi` or from `alpha` (2.6); h from `h` or
    /// from `mass_ratio` (2.3).
    ///
    /// # Errors
    /// A [`ParamError`] naming the parameter: out of range, both of a pair given, neither given,
    /// or a derived ξ* outside [0, 10⁶].
    pub fn resolve(&self) -> Result<Resolved, ParamError> {
        let d = Collision::default();
        let collision = Collision::new(
            self.alpha0.unwrap_or(d.alpha0),
            self.sigma_ratio.unwrap_or(d.sigma_ratio),
            self.g.unwrap_or(d.g),
            self.g0.unwrap_or(d.g0),
        )?;
        let alpha = self
            .alpha
            .map(|a| RESTITUTION_DOMAIN.check("alpha", a))
            .transpose()?;
        let h = match (self.h, self.mass_ratio) {
            (Some(_), Some(_)) => {
                return Err(ParamError::Overdetermined {
                    a: "h",
                    b: "mass_ratio",
                });
            }
            (None, None) => {
                return Err(ParamError::Missing {
                    a: "h",
                    b: "mass_ratio",
                });
            }
            (Some(h), None) => {
                let h = H_DOMAIN.check("h", h)?;
                // h = (1+α0)/2 · m/(m+m0) (2.3): below (1+α0)/2 for any m0/m > 0.
                let top = 0.5 * (1.0 + collision.alpha0);
                if h >= top {
                    return Err(ParamError::OutOfRangeWith {
                        name: "h",
                        allowed: format!("in [0, (1+α0)/2) = [0, {})", show(top)),
                        value: h,
                        by: "alpha0",
                        by_value: collision.alpha0,
                        why: "the mass ratio m0/m = (1+α0)/(2h) − 1 must be > 0",
                    });
                }
                h
            }
            (None, Some(m)) => {
                let m = check("mass_ratio", POSITIVE, m, m > 0.0)?;
                // h < 1 needs 1 + m0/m > 1 in floating point at α0 = 1: m0/m > 2⁻⁵³.
                check(
                    "mass_ratio",
                    "a finite number > 1.1102230246251565e-16 (2^-53) at alpha0 = 1, \
                     where h = (1+α0)/2 · 1/(1+m0/m) would round to 1",
                    m,
                    collision.h_from_mass_ratio(m) < 1.0,
                )?;
                collision.h_from_mass_ratio(m)
            }
        };
        let xi = match (self.xi, alpha) {
            (Some(_), Some(_)) => {
                return Err(ParamError::Overdetermined {
                    a: "xi",
                    b: "alpha",
                });
            }
            (None, None) => {
                return Err(ParamError::Missing {
                    a: "xi",
                    b: "alpha",
                });
            }
            (Some(xi), None) => xi,
            (None, Some(a)) => {
                let derived = collision
                    .xi_from_alpha(a, h)
                    .ok_or_else(|| ParamError::Derived {
                        name: "xi",
                        from: if h == 0.0 {
                            "alpha"
                        } else {
                            collision.xi_culprit(h)
                        },
                        reason: if h == 0.0 {
                            "ξ* = κ(1−α²)/(4√2 h) is infinite at h = 0 unless α = 1".into()
                        } else {
                            format!(
                                "ξ* = κ(1−α²)/(4√2 h) overflows ({}; h = {}), beyond the \
                                 model's domain [0, 1e6]",
                                collision.kappa_shown(),
                                show(h)
                            )
                        },
                    })?;
                if derived > XI_MAX {
                    return Err(ParamError::Derived {
                        name: "xi",
                        from: collision.xi_culprit(h),
                        reason: format!(
                            "ξ* = κ(1−α²)/(4√2 h) = {} exceeds the model's domain [0, 1e6] \
                             ({}; h = {})",
                            show(derived),
                            collision.kappa_shown(),
                            show(h)
                        ),
                    });
                }
                derived
            }
        };
        let params = Params::new(xi, h)?;
        let mass_ratio = self
            .mass_ratio
            .or_else(|| collision.mass_ratio_from_h(params.h()));
        Ok(Resolved {
            params,
            collision,
            alpha,
            mass_ratio,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_each_bad_value_by_name() {
        for (xi, h, name) in [
            (f64::NAN, 0.1, "xi"),
            (-1.0, 0.1, "xi"),
            (2e6, 0.1, "xi"),
            (f64::INFINITY, 0.1, "xi"),
            (1.0, 1.0, "h"),
            (1.0, -1e-300, "h"),
            (1.0, f64::NAN, "h"),
        ] {
            assert_eq!(
                Params::new(xi, h).unwrap_err().param(),
                name,
                "xi={xi} h={h}"
            );
        }
    }

    /// h = 0 and the smallest normal h are accepted; a subnormal h is refused by name, with the
    /// threshold written as the double it is.
    #[test]
    fn a_subnormal_h_is_refused() {
        assert!(Params::new(0.3, 0.0).is_ok());
        assert!(Params::new(0.3, f64::MIN_POSITIVE).is_ok());
        for h in [f64::MIN_POSITIVE / 2.0, 1e-320, 5e-324] {
            let e = Params::new(0.3, h).unwrap_err();
            assert_eq!(e.param(), "h");
            assert!(
                H_SUBNORMAL.contains(&format!("{:e}", f64::MIN_POSITIVE)),
                "{e}"
            );
        }
    }

    /// Each domain's words in errors say its numbers.
    #[test]
    fn domains_say_their_interval() {
        for (d, interval) in [
            (XI_DOMAIN, "[0, 1e6]"),
            (H_DOMAIN, "[0, 1)"),
            (RESTITUTION_DOMAIN, "[0, 1]"),
        ] {
            assert_eq!(d.interval(), interval);
            assert_eq!(d.allowed, format!("a finite number in {interval}"));
        }
        assert!(H_DOMAIN.contains(0.0) && !H_DOMAIN.contains(1.0));
        assert!(XI_DOMAIN.contains(XI_MAX) && !XI_DOMAIN.contains(f64::NAN));
        assert!(!RESTITUTION_DOMAIN.contains(-1e-300) && RESTITUTION_DOMAIN.contains(-0.0));
    }

    #[test]
    fn numbers_are_shown_short() {
        for (x, shown) in [
            (0.5, "0.5"),
            (1e6, "1000000"),
            (-0.0, "-0"),
            (1e308, "1e308"),
            (-5e-324, "-5e-324"),
            (1.2e-5, "1.2e-5"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(show(x), shown);
        }
    }

    #[test]
    fn a_mass_ratio_that_rounds_h_to_one_is_named() {
        let tiny = Inputs {
            xi: Some(1.0),
            mass_ratio: Some(5e-324),
            ..Default::default()
        };
        assert_eq!(tiny.resolve().unwrap_err().param(), "mass_ratio");
        let small = Inputs {
            mass_ratio: Some(1.2e-16),
            ..tiny
        };
        assert!(small.resolve().unwrap().params.h() < 1.0);
    }

    #[test]
    fn alpha_and_mass_ratio_map_onto_xi_and_h() {
        let r = Inputs {
            alpha: Some(0.9),
            mass_ratio: Some(99.0),
            ..Default::default()
        }
        .resolve()
        .unwrap();
        assert_eq!(r.params.h(), 0.01);
        let xi = (1.0 - 0.81) / (4.0 * std::f64::consts::SQRT_2 * 0.01);
        assert!((r.params.xi() - xi).abs() <= 4.0 * f64::EPSILON * xi);
        let back = r
            .collision
            .alpha_from_xi(r.params.xi(), r.params.h())
            .unwrap();
        assert!((back - 0.9).abs() < 1e-15);
    }

    #[test]
    fn a_kappa_outside_the_doubles_names_the_constant_behind_it() {
        for (g, g0, sigma_ratio, name) in [
            (1.0, 5e-324, 1.0, "g0"),
            (1e308, 1e-10, 1.0, "g"),
            (1e-300, 1e10, 1.0, "g"),
            (1.0, 1.0, 1e200, "sigma_ratio"),
        ] {
            let e = Collision::new(1.0, sigma_ratio, g, g0).unwrap_err();
            assert_eq!(e.param(), name, "{e}");
        }
        assert!(Collision::new(1.0, 1.0, 1e300, 1.0).is_ok());
    }

    #[test]
    fn xi_from_alpha_out_of_the_domain_names_what_drives_it() {
        let at = |g: f64, h: f64| Inputs {
            alpha: Some(0.9),
            h: Some(h),
            g: Some(g),
            ..Default::default()
        };
        assert_eq!(at(1e308, 0.01).resolve().unwrap_err().param(), "g");
        assert_eq!(at(1.0, 1e-9).resolve().unwrap_err().param(), "alpha");
        assert_eq!(at(10.0, 1e-9).resolve().unwrap_err().param(), "alpha");
    }

    #[test]
    fn h_above_what_alpha0_allows_is_refused() {
        let at = |h: f64, alpha0: f64| {
            Inputs {
                alpha: Some(0.9),
                h: Some(h),
                alpha0: Some(alpha0),
                ..Default::default()
            }
            .resolve()
        };
        let e = at(0.6, 0.0).unwrap_err();
        assert!(
            matches!(
                e,
                ParamError::OutOfRangeWith {
                    name: "h",
                    by: "alpha0",
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("[0, 0.5)"), "{e}");
        assert!(at(0.5, 0.0).is_err(), "m0/m = 0 at h = (1+α0)/2");
        let r = at(0.49, 0.0).unwrap();
        assert!(r.mass_ratio.unwrap() > 0.0);
    }

    #[test]
    fn conflicts_and_gaps_are_named() {
        let both = Inputs {
            xi: Some(1.0),
            alpha: Some(0.9),
            h: Some(0.1),
            ..Default::default()
        };
        assert_eq!(
            both.resolve().unwrap_err(),
            ParamError::Overdetermined {
                a: "xi",
                b: "alpha"
            }
        );
        let none = Inputs {
            h: Some(0.1),
            ..Default::default()
        };
        assert_eq!(none.resolve().unwrap_err().param(), "xi");
        let infinite = Inputs {
            alpha: Some(0.5),
            h: Some(0.0),
            ..Default::default()
        };
        assert_eq!(infinite.resolve().unwrap_err().param(), "alpha");
        let elastic = Inputs {
            alpha: Some(1.0),
            h: Some(0.0),
            ..Default::default()
        };
        assert_eq!(elastic.resolve().unwrap().params.xi(), 0.0);
    }
}
