//! The bench's entries for the kinetic theory: erf, the friction and noise functions and the
//! deterministic limit, with the cases of assets/reference/{erf,kinetic,deterministic}.json.

use super::{Cases, Computation, Method, rows};
use hcs_model::{deterministic, erf, kinetic};
use hcs_reference as reference;

/// γ*(φ) as printed in the paper (b6a), with a given erf.
fn gamma_closed_form(phi: f64, erf: fn(f64) -> f64) -> f64 {
    let root = (2.0 * std::f64::consts::PI / 3.0).sqrt();
    (1.0 + 3.0 * phi) * (-1.5 * phi).exp() / (8.0 * phi)
        - root * (1.0 - 6.0 * phi - 9.0 * phi * phi) * erf((1.5 * phi).sqrt())
            / (16.0 * phi.powf(1.5))
}

/// n2*(φ) as printed in the paper (b6c), whose terms are ~φ^{−5/2} and cancel to O(1).
fn n2_closed_form(phi: f64) -> f64 {
    let root = (2.0 * std::f64::consts::PI / 3.0).sqrt();
    5.0 * (-1.0 + 2.0 * phi + 3.0 * phi * phi) * (-1.5 * phi).exp() / (48.0 * phi * phi)
        + 5.0
            * root
            * (1.0 - 3.0 * phi + 9.0 * phi * phi + 9.0 * phi.powi(3))
            * erf::erf((1.5 * phi).sqrt())
            / (96.0 * phi.powf(2.5))
}

/// Bisection on γ*(φ) = ξ* over [0, 2ξ*²] down to adjacent doubles: what one writes first.
fn phi_0s_bisection(xi: f64) -> f64 {
    if xi <= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 2.0 * xi * xi + 1.0);
    loop {
        let mid = 0.5 * (lo + hi);
        // A relative-width test alone never ends: adjacent doubles are 2.2e-16 apart.
        if mid <= lo || mid >= hi {
            break;
        }
        if kinetic::gamma(mid) < xi {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The kinetic-theory computations and their methods.
pub fn computations() -> Vec<Computation> {
    let erf_rows: Vec<reference::erf::Row> = rows(reference::erf::TABLE);
    let kinetic_rows: Vec<reference::kinetic::Row> = rows(reference::kinetic::TABLE);
    let det_rows: Vec<reference::deterministic::Row> = rows(reference::deterministic::TABLE);
    let at_phi = |value: fn(&reference::kinetic::Row) -> f64| -> Cases {
        kinetic_rows
            .iter()
            .map(|r| (vec![r.phi], value(r)))
            .collect()
    };
    vec![
        Computation {
            name: "erf",
            // "A few ulp", as 2 ulp: the bench compares with the double nearest the
            // 30-digit reference, which is itself up to ½ ulp off (the model's test compares with
            // all 30 digits and finds ≤ 1.2e-16).
            target: 2.0 * f64::EPSILON,
            cases: erf_rows
                .iter()
                .map(|r| (vec![r.x], r.erf.parse().expect("a decimal")))
                .collect(),
            methods: vec![
                Method::new(
                    "fdlibm rational",
                    "hcs_model::erf (FMA-evaluated)",
                    true,
                    |x| erf::erf(x[0]),
                ),
                Method::new("statrs 0.19.1", "statrs::function::erf::erf", false, |x| {
                    statrs::function::erf::erf(x[0])
                }),
            ],
        },
        Computation {
            name: "γ*(φ)",
            target: 1e-13,
            cases: at_phi(|r| r.gamma),
            methods: vec![
                Method::new(
                    "series + closed form",
                    "Kummer series below φ = 0.5",
                    true,
                    |x| kinetic::gamma(x[0]),
                ),
                Method::new("closed form (b6a)", "as printed, our erf", false, |x| {
                    gamma_closed_form(x[0], erf::erf)
                }),
                Method::new(
                    "closed form, statrs erf",
                    "as printed, statrs erf",
                    false,
                    |x| gamma_closed_form(x[0], statrs::function::erf::erf),
                ),
            ],
        },
        Computation {
            name: "n2*(φ)",
            target: 1e-13,
            cases: at_phi(|r| r.n2),
            methods: vec![
                Method::new(
                    "series + closed form",
                    "Kummer series below φ = 0.5",
                    true,
                    |x| kinetic::n2(x[0]),
                ),
                Method::new(
                    "closed form (b6c)",
                    "as printed: φ^{−5/2} terms cancel",
                    false,
                    |x| n2_closed_form(x[0]),
                ),
            ],
        },
        Computation {
            name: "γ*′(φ)",
            target: 1e-12,
            cases: at_phi(|r| r.gamma_prime),
            methods: vec![
                Method::new(
                    "series + closed form",
                    "(3/10)M(½, 7/2, −3φ/2)",
                    true,
                    |x| kinetic::gamma_prime(x[0]),
                ),
                Method::new(
                    "central difference",
                    "[γ*(φ+d) − γ*(φ−d)]/2d, d = 1e-6(1+φ)",
                    false,
                    |x| {
                        let d = 1e-6 * (1.0 + x[0]);
                        let lo = (x[0] - d).max(0.0);
                        (kinetic::gamma(x[0] + d) - kinetic::gamma(lo)) / (x[0] + d - lo)
                    },
                ),
            ],
        },
        Computation {
            name: "B(φ)",
            target: 1e-12,
            cases: at_phi(|r| r.b),
            methods: vec![Method::new(
                "shared point",
                "KineticPoint::at: one exp, one erf",
                true,
                |x| kinetic::KineticPoint::at(x[0]).b,
            )],
        },
        Computation {
            name: "φ̄_0s(ξ*)",
            target: 1e-12,
            cases: det_rows.iter().map(|r| (vec![r.xi], r.phi_0s)).collect(),
            methods: vec![
                Method::new(
                    "bracketed Newton",
                    "on (γ*−1) − (ξ*−1)",
                    true,
                    |x| deterministic::phi_0s(x[0]),
                ),
                Method::new("bisection", "on γ*(φ) − ξ*", false, |x| {
                    phi_0s_bisection(x[0])
                }),
            ],
        },
    ]
}
