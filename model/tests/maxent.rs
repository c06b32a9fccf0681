//! The maximum-entropy theory and diffusion against assets/reference/maxent.json (mpmath,
//! 120–780 digits; assets/reference/maxent.py). Tolerances are the accuracy targets:
//! φ_s ≤ 1e-13 relative, every other observable ≤ 1e-12, D*(s) and MSD(s) ≤ 1e-12.

mod common;

use common::{cases, num, rel_err};
use hcs_model::{Params, diffusion, maxent};

const PHI_TOL: f64 = 1e-13;
const OBS_TOL: f64 = 1e-12;

#[test]
fn matches_the_reference_table() {
    let mut worst: Vec<(&str, f64, f64, f64)> = Vec::new();
    let mut record = |name: &'static str, xi: f64, h: f64, got: f64, want: f64| {
        let e = rel_err(got, want);
        assert!(
            got.is_finite() || got == want,
            "{name} at xi={xi} h={h}: {got} vs {want}"
        );
        match worst.iter_mut().find(|w| w.0 == name) {
            Some(w) if w.3 < e => *w = (name, xi, h, e),
            Some(_) => {}
            None => worst.push((name, xi, h, e)),
        }
    };
    for case in cases("maxent") {
        let (xi, h) = (num(&case["xi"]), num(&case["h"]));
        let st = maxent::stationary(Params::new(xi, h).unwrap());
        record("phi_s", xi, h, st.phi, num(&case["phi_s"]));
        record(
            "free_energy",
            xi,
            h,
            st.free_energy(),
            num(&case["free_energy"]),
        );
        record("entropy", xi, h, st.entropy(), num(&case["entropy"]));
        record(
            "susceptibility",
            xi,
            h,
            st.susceptibility(),
            num(&case["susceptibility"]),
        );
        match (
            st.expansion_coefficient(),
            case["expansion_coefficient"].is_null(),
        ) {
            (Some(a), false) => record(
                "expansion_coefficient",
                xi,
                h,
                a,
                num(&case["expansion_coefficient"]),
            ),
            (None, true) => {}
            (got, _) => panic!("alpha_h at xi={xi} h={h}: {got:?}"),
        }
        record(
            "heat_capacity",
            xi,
            h,
            st.heat_capacity(),
            num(&case["heat_capacity"]),
        );
        record("inv_tau", xi, h, st.inv_tau(), num(&case["inv_tau"]));
        let omega = diffusion::omega_d(&st);
        record("omega_d", xi, h, omega, num(&case["omega_d"]));
        for (i, t) in case["times"].as_array().unwrap().iter().enumerate() {
            let t = num(t);
            record(
                "diffusion_s",
                xi,
                h,
                diffusion::diffusion_s(omega, t),
                num(&case["diffusion_s"][i]),
            );
            record("msd", xi, h, diffusion::msd(omega, t), num(&case["msd"][i]));
        }
    }
    let mut failed = false;
    for (name, xi, h, e) in &worst {
        let tol = if *name == "phi_s" { PHI_TOL } else { OBS_TOL };
        eprintln!("{name:>22}: max rel err {e:.2e} (at xi={xi}, h={h}), target {tol:.0e}");
        failed |= *e > tol;
    }
    assert!(!failed, "an observable exceeds its accuracy target");
}
