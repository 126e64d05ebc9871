//! A sweep of the advance ratio with modes followed by continuity, on a blade
//! whose modes the aerodynamics mixes. The lag modes' sweep of the soft in-plane
//! baseline is the integration test `tests/lag_sweep.rs` (through the study
//! set-up; it holds the checks this module's lag sweep had).

use super::common::{ROTOR_SPEED, baseline_model, trimmed};
use crate::blade::{ModesOptions, rotating_modes};
use crate::rotor::RotorModel;
use crate::stability::{StabilityOptions, StabilityReport, references, references_from, stability};

/// The sweep μ = 0, 0.05, ..., 0.4 about the coupled trim (each from the
/// previous trim), each point's modes followed from the previous point's.
fn sweep(model: &RotorModel) -> Vec<(f64, StabilityReport)> {
    let base = references(&model.basis);
    let options = StabilityOptions::default();
    let mut out: Vec<(f64, StabilityReport)> = Vec::new();
    let mut last_trim = None;
    for i in 0..=8 {
        let mu = 0.05 * i as f64;
        let (cond, trim) = trimmed(model, mu, last_trim.as_ref());
        let state = trim.response.clone();
        last_trim = Some(trim);
        let refs = match out.last() {
            Some((_, prev)) => references_from(&base, prev),
            None => base.clone(),
        };
        let r = stability(model, &state, &cond, &refs, ROTOR_SPEED, &options).unwrap();
        out.push((mu, r));
    }
    out
}

/// A blade with chordwise offsets (x_I = +0.09c, x_A = −0.055c) whose second
/// flap and first torsion modes the aerodynamics mixes almost evenly
/// (participation ≈ ½ each): followed along μ by continuity of the multipliers,
/// every labelled exponent moves by less than 0.15/rev per step of 0.05 in μ
/// (labelled by participation alone, the two swap near μ = 0.22, and their
/// frequencies jump by ~0.5/rev to another branch). Why not a tighter bound:
/// with the pitched elastic forces the third flap mode (ω ≈ 7.4/rev) moves
/// smoothly and by much more than the others, 7.396, 7.369, 7.337, 7.326,
/// 7.327, 7.343, 7.377, 7.437, 7.534 at μ = 0, 0.05, ..., 0.4 (steps up to
/// 0.097/rev, second differences ≤ 0.036: a smooth curve, no jump), as the
/// cyclic pitch turns its principal axes; the 0.02/rev of the unpitched model
/// failed on that real motion, not on a swap.
#[test]
fn mixed_modes_are_followed_by_continuity() {
    let base = baseline_model(0.73);
    let mut props = base.blade.clone();
    for s in &mut props.sections {
        s.x_i = 0.005;
        s.x_a = -0.003;
    }
    let modes = rotating_modes(&props, &ModesOptions::default()).unwrap();
    let model = RotorModel::new(modes.basis, props, base.rotor, base.gauss_per_element);
    let sweep = sweep(&model);
    let shares: Vec<f64> = sweep[0]
        .1
        .exponents
        .iter()
        .map(|e| e.participation)
        .collect();
    assert!(
        shares.iter().any(|p| *p < 0.6),
        "no mixed mode in this design: {shares:?}"
    );
    for w in sweep.windows(2) {
        let ((_, a), (mu, b)) = (&w[0], &w[1]);
        for (x, y) in a.exponents.iter().zip(&b.exponents) {
            assert_eq!((x.kind, x.ordinal), (y.kind, y.ordinal));
            let d = (x.real_per_rev - y.real_per_rev).hypot(x.imag_per_rev - y.imag_per_rev);
            assert!(
                d < 0.15,
                "μ {mu}: {:?} {} jumps by {d:.3}",
                y.kind,
                y.ordinal
            );
        }
    }
}
