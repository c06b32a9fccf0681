//! The bench's entries for the maximum-entropy theory and the diffusion (targets: φ_s 1e-13
//! relative, every other observable 1e-12), with the reference cases of
//! assets/reference/maxent.json.

use super::{Cases, Computation, Method, rows};
use hcs_model::{Params, diffusion, maxent};
use hcs_reference::maxent::{Row, TABLE};

fn stationary(x: &[f64]) -> maxent::Stationary {
    maxent::stationary(Params::new(x[0], x[1]).expect("reference inputs are in the domain"))
}

/// The textbook equation of state h(φ) = φ[(1+φ)^½ − ξ*]/(1+φ)^{3/2}, subtraction and all.
fn naive_eos(xi: f64, phi: f64) -> f64 {
    phi * ((1.0 + phi).sqrt() - xi) / (1.0 + phi).powf(1.5)
}

/// What a careful user would write first: bisection on the textbook equation of state, from
/// the bracket [max(0, ξ*²−1), …] grown until it holds the root, to a relative width of 1e-16.
fn phi_s_bisection(xi: f64, h: f64) -> f64 {
    if h == 0.0 {
        return (xi * xi - 1.0).max(0.0);
    }
    let mut lo = (xi * xi - 1.0).max(0.0);
    let mut hi = lo + 1.0;
    while naive_eos(xi, hi) < h {
        hi *= 2.0;
    }
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if naive_eos(xi, mid) < h {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-16 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Newton on the expanded cubic (1−h)u³ − ξ*u² − u + ξ* = 0 in u = (1+φ)^½, from the right of the
/// root, then φ = u² − 1: short, and wrong in the corners (φ = u² − 1 cancels for small φ; the
/// expanded coefficients cancel as h → 1).
fn phi_s_expanded_cubic(xi: f64, h: f64) -> f64 {
    let mut u = xi.max(1.0) + 1.0 + 1.0 / (1.0 - h);
    for _ in 0..200 {
        let p = ((1.0 - h) * u - xi) * u * u - u + xi;
        let dp = (3.0 * (1.0 - h) * u - 2.0 * xi) * u - 1.0;
        let step = p / dp;
        u -= step;
        if step.abs() <= 1e-16 * u {
            break;
        }
    }
    u * u - 1.0
}

/// The maximum-entropy computations and their methods.
pub fn computations() -> Vec<Computation> {
    let rows: Vec<Row> = rows(TABLE);
    let by = |value: fn(&Row) -> f64| -> Cases {
        rows.iter().map(|r| (vec![r.xi, r.h], value(r))).collect()
    };
    let phi = by(|r| r.phi_s);
    let free_energy = by(|r| r.free_energy);
    let chi = by(|r| r.susceptibility);
    let inv_tau = by(|r| r.inv_tau);
    let omega = by(|r| r.omega_d);
    let mut msd = Cases::default();
    let mut ds = Cases::default();
    for r in &rows {
        for ((&t, &m), &d) in r.times.iter().zip(&r.msd).zip(&r.diffusion_s) {
            let input = vec![r.xi, r.h, t];
            msd.push(input.clone(), m);
            ds.push(input, d);
        }
    }
    vec![
        Computation {
            name: "phi_s",
            target: 1e-13,
            cases: phi,
            methods: vec![
                Method::new(
                    "stable cubics",
                    "safeguarded Newton on q(ε) or g(w)",
                    true,
                    |x| stationary(x).phi,
                ),
                Method::new("bisection", "bisection on textbook h(φ)", false, |x| {
                    phi_s_bisection(x[0], x[1])
                }),
                Method::new(
                    "expanded cubic",
                    "Newton on (1−h)u³−ξu²−u+ξ",
                    false,
                    |x| phi_s_expanded_cubic(x[0], x[1]),
                ),
            ],
        },
        Computation {
            name: "free energy Φ(φ̄_s)",
            target: 1e-12,
            cases: free_energy,
            methods: vec![
                Method::new(
                    "cancellation-free",
                    "J(ε) + 2(1−ξ)ε²/(1+ε) − hφ",
                    true,
                    |x| stationary(x).free_energy(),
                ),
                Method::new(
                    "textbook (2.12)",
                    "(1−h)φ − ln(1+φ) − 2ξ[(2+φ)/√(1+φ) − 2]",
                    false,
                    |x| {
                        let (xi, h, phi) = (x[0], x[1], stationary(x).phi);
                        (1.0 - h) * phi
                            - (1.0 + phi).ln()
                            - 2.0 * xi * ((2.0 + phi) / (1.0 + phi).sqrt() - 2.0)
                    },
                ),
            ],
        },
        Computation {
            name: "susceptibility χ",
            target: 1e-12,
            cases: chi,
            methods: vec![
                Method::new("gap form", "(1+φ)^{5/2}/(gap + ξφ/2)", true, |x| {
                    stationary(x).susceptibility()
                }),
                Method::new(
                    "textbook (2.14)",
                    "(1+φ)^{5/2}/[√(1+φ) − ξ(1 − φ/2)]",
                    false,
                    |x| {
                        let (xi, phi) = (x[0], stationary(x).phi);
                        (1.0 + phi).powf(2.5) / ((1.0 + phi).sqrt() - xi * (1.0 - 0.5 * phi))
                    },
                ),
            ],
        },
        Computation {
            name: "1/τ*",
            target: 1e-12,
            cases: inv_tau,
            methods: vec![
                Method::new("gap form", "(gap + ξφ/2)/(1+φ)", true, |x| {
                    stationary(x).inv_tau()
                }),
                Method::new(
                    "textbook (2.26)",
                    "[√(1+φ) − ξ(1 − φ/2)]/(1+φ)",
                    false,
                    |x| {
                        let (xi, phi) = (x[0], stationary(x).phi);
                        ((1.0 + phi).sqrt() - xi * (1.0 - 0.5 * phi)) / (1.0 + phi)
                    },
                ),
            ],
        },
        Computation {
            name: "ω_D",
            target: 1e-12,
            cases: omega,
            methods: vec![
                Method::new(
                    "half gap",
                    "h(1+φ)^{3/2}/(2φ) via the solver",
                    true,
                    |x| diffusion::omega_d(&stationary(x)),
                ),
                Method::new("textbook (4.5)", "½[√(1+φ) − ξ]", false, |x| {
                    let (xi, phi) = (x[0], stationary(x).phi);
                    0.5 * ((1.0 + phi).sqrt() - xi)
                }),
            ],
        },
        Computation {
            name: "MSD(s)",
            target: 1e-12,
            cases: msd,
            methods: vec![
                Method::new("series + expm1", "2s²·E2(ω s)", true, |x| {
                    diffusion::msd(diffusion::omega_d(&stationary(x)), x[2])
                }),
                Method::new(
                    "textbook (4.11)",
                    "(2/ω²)(ωs − 1 + e^{−ωs})",
                    false,
                    |x| {
                        let (w, s) = (diffusion::omega_d(&stationary(x)), x[2]);
                        if w == 0.0 {
                            s * s
                        } else {
                            2.0 / (w * w) * (w * s - 1.0 + (-w * s).exp())
                        }
                    },
                ),
            ],
        },
        Computation {
            name: "D*(s)",
            target: 1e-12,
            cases: ds,
            methods: vec![
                Method::new("expm1", "(s/3)·(−expm1(−ωs))/(ωs)", true, |x| {
                    diffusion::diffusion_s(diffusion::omega_d(&stationary(x)), x[2])
                }),
                Method::new("textbook (4.6)", "(1 − e^{−ωs})/(3ω)", false, |x| {
                    let (w, s) = (diffusion::omega_d(&stationary(x)), x[2]);
                    if w == 0.0 {
                        s / 3.0
                    } else {
                        (1.0 - (-w * s).exp()) / (3.0 * w)
                    }
                }),
            ],
        },
    ]
}
