//! The bench's entries for the relaxation (2.7) and its Lyapunov decay (2.24b), to 1e-8
//! relative, with the reference cases of assets/reference/relaxation.json: for each case of
//! the table, four of its times spread over the decay while ΔΦ > 1e-280 (the power law out to
//! s = 1e95, h = 1e-300 escapes, ξ* = 1e6, h → 1 included).
//!
//! A call is one trajectory from s = 0 to the case's s, so the time per call is what one point
//! of `hcs eval --s` costs. The naive methods integrate the textbook rate (2.7) in φ itself and
//! take Δφ = φ − φ_s: however small their steps, Δφ then has a noise floor at ~1e-16 φ_s.
//! (DP45 in φ at rtol 1e-12 is left out: on the power law to s = 1e95 it is too slow for
//! `--quick`, and it fails by the same floor.)

use super::{Cases, Computation, Method, rows};
use hcs_model::ode::{Dopri5, Tolerance};
use hcs_model::{Params, maxent, relaxation};
use hcs_reference::relaxation::{Case, Sample, TABLE};

/// Points of each reference case used: this many, evenly spread over its counted times.
const PER_CASE: usize = 4;

/// Below this ΔΦ the target no longer applies.
const COUNTED: f64 = 1e-280;

/// Steps of the fixed-step RK4 method, whatever the time span.
const RK4_STEPS: usize = 1000;

fn stationary(x: &[f64]) -> maxent::Stationary {
    maxent::stationary(Params::new(x[0], x[1]).expect("reference inputs are in the domain"))
}

/// The program's trajectory (inputs ξ*, h, φ0, s) at its one time.
fn point(x: &[f64]) -> relaxation::Point {
    relaxation::trajectory(&stationary(x), x[2], &[x[3]])[0]
}

/// The textbook rate (2.7): dφ/ds = h(1+φ)^{3/2} − ((1+φ)^½ − ξ*)φ.
fn textbook_rate(xi: f64, h: f64, phi: f64) -> f64 {
    let a = (1.0 + phi).sqrt();
    h * a * a * a - (a - xi) * phi
}

/// φ(s) by Dormand–Prince 5(4) on (2.7) in φ, relative tolerance `rtol`.
fn phi_dopri(x: &[f64], rtol: f64) -> f64 {
    let (xi, h) = (x[0], x[1]);
    let tol = Tolerance { atol: 0.0, rtol };
    let mut ode = Dopri5::new(|_, phi| textbook_rate(xi, h, phi), 0.0, x[2], tol);
    ode.advance(x[3], |_| false);
    ode.y()
}

/// φ(s) by classical RK4 on (2.7) in φ with [`RK4_STEPS`] equal steps.
fn phi_rk4(x: &[f64]) -> f64 {
    let (xi, h) = (x[0], x[1]);
    let f = |phi: f64| textbook_rate(xi, h, phi);
    let dt = x[3] / RK4_STEPS as f64;
    let mut phi = x[2];
    for _ in 0..RK4_STEPS {
        let k1 = f(phi);
        let k2 = f(phi + 0.5 * dt * k1);
        let k3 = f(phi + 0.5 * dt * k2);
        let k4 = f(phi + dt * k3);
        phi += dt / 6.0 * (k1 + 2.0 * (k2 + k3) + k4);
    }
    phi
}

/// Δφ from a naive φ(s): the subtraction φ − φ_s.
fn naive_delta(x: &[f64], phi: f64) -> f64 {
    phi - stationary(x).phi
}

/// The relaxation computations and their methods.
pub fn computations() -> Vec<Computation> {
    let (mut delta_phi, mut delta_free) = (Cases::default(), Cases::default());
    for r in rows::<Case>(TABLE) {
        let counted: Vec<&Sample> = r
            .points
            .iter()
            .filter(|p| p.delta_free_energy > COUNTED && p.s > 0.0)
            .collect();
        let n = counted.len();
        for k in 1..=PER_CASE.min(n) {
            let p = counted[k * n / PER_CASE.min(n) - 1];
            let input = vec![r.xi, r.h, r.phi0, p.s];
            delta_phi.push(input.clone(), p.delta_phi);
            delta_free.push(input, p.delta_free_energy);
        }
    }
    let dopri = |name, note, rtol| {
        Method::new(name, note, false, move |x| {
            naive_delta(x, phi_dopri(x, rtol))
        })
    };
    vec![
        Computation {
            name: "relaxation Δφ(s)",
            target: 1e-8,
            cases: delta_phi,
            methods: vec![
                Method::new(
                    "factored rate",
                    "DP45 in z, ln|Δφ| and σ (tol 1e-12)",
                    true,
                    |x| point(x).delta_phi,
                ),
                dopri("DP45 1e-6", "DP45 on (2.7) in φ, rtol 1e-6", 1e-6),
                dopri("DP45 1e-9", "DP45 on (2.7) in φ, rtol 1e-9", 1e-9),
                Method::new("RK4", "RK4 on (2.7) in φ, 1000 steps", false, |x| {
                    naive_delta(x, phi_rk4(x))
                }),
            ],
        },
        Computation {
            name: "Lyapunov decay ΔΦ(s)",
            target: 1e-8,
            cases: delta_free,
            methods: vec![
                Method::new(
                    "integral",
                    "∫(H − h)dφ by GL; closed form far off",
                    true,
                    |x| point(x).delta_free_energy,
                ),
                Method::new(
                    "subtraction",
                    "Φ(φ(s)) − Φ(φ̄_s) (2.12), same φ(s)",
                    false,
                    |x| {
                        let (xi, h) = (x[0], x[1]);
                        let phi = point(x).phi;
                        maxent::free_energy(xi, h, phi)
                            - maxent::free_energy(xi, h, stationary(x).phi)
                    },
                ),
            ],
        },
    ]
}
