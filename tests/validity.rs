//! Where a theory is an approximation, the screen says so: every Fokker–Planck curve or panel
//! at finite h is labelled "O(h)" (3.4 is first order in h), the maximum-entropy curve an
//! estimate, and above the measured bound `H_VALID` the Fokker–Planck charts carry a note.

use hcs::dashboard::scenes::distribution::relaxation;
use hcs::dashboard::scenes::simulation::theory;
use hcs::figures::{FOKKER_PLANCK, MAX_ENTROPY};
use hcs_model::fokker_planck::H_VALID;

#[test]
fn fokker_planck_legends_and_titles_say_first_order_in_h() {
    assert!(FOKKER_PLANCK.contains("O(h)"), "{FOKKER_PLANCK}");
    let curves = theory(H_VALID);
    let labels: Vec<&str> = curves.iter().map(|c| c.label.as_str()).collect();
    assert!(labels.contains(&FOKKER_PLANCK), "{labels:?}");
    assert!(labels.contains(&MAX_ENTROPY), "{labels:?}");
    let panels = relaxation(1.5, H_VALID, 1.0).unwrap();
    assert_eq!(panels.len(), 2);
    for p in &panels {
        assert!(p.title.contains(FOKKER_PLANCK), "{}", p.title);
        assert!(
            p.short_title.as_deref().is_some_and(|t| t.contains("O(h)")),
            "{:?}",
            p.short_title
        );
    }
}

#[test]
fn above_the_measured_bound_the_fokker_planck_charts_carry_a_note() {
    for (h, noted) in [(H_VALID, false), (2.0 * H_VALID, true)] {
        for p in relaxation(1.5, h, 1.0).unwrap() {
            assert_eq!(p.note.is_some(), noted, "h = {h}: {:?}", p.note);
            if let Some(n) = p.note {
                assert!(n.contains(&H_VALID.to_string()), "{n}");
            }
        }
    }
}
