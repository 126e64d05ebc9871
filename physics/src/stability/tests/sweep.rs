//! A sweep of the advance ratio for the soft in-plane baseline: the first two lag
//! modes' exponents, labelled consistently along the sweep (run with
//! `--nocapture` to print the markdown table).

use super::common::{ROTOR_SPEED, baseline_model, trimmed};
use crate::blade::{ModeKind, ModesOptions, rotating_modes};
use crate::rotor::RotorModel;
use crate::stability::{StabilityOptions, StabilityReport, references, references_from, stability};

/// The sweep μ = 0, 0.05, ..., 0.4 about the coupled trim (each from the
/// previous trim), each point's modes followed from the previous point's.
pub fn soft_inplane_sweep() -> Vec<(f64, StabilityReport)> {
    sweep(&baseline_model(0.73))
}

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

/// Along the sweep, the exponents labelled lag 1 and lag 2 stay on the basis's
/// lag modes (participation above one half), their frequencies move
/// continuously (< 0.03/rev per step of 0.05 in μ) and stay near the rotating
/// natural frequencies; lag 1 is stable and lag 2 weakly damped or weakly
/// unstable (|ζ| < 0.02).
#[test]
fn lag_modes_are_labelled_consistently_along_mu() {
    let sweep = soft_inplane_sweep();
    let mut table = String::from(
        "| μ | lag 1 ζ (1/rev) | lag 1 ω (1/rev) | lag 1 ζ (1/s) | lag 2 ζ (1/rev) | lag 2 ω (1/rev) | lag 2 ζ (1/s) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let mut previous: Option<[(f64, usize); 2]> = None;
    for (mu, r) in &sweep {
        let lag = [1, 2].map(|o| r.mode(ModeKind::Lag, o).expect("lag mode"));
        table.push_str(&format!(
            "| {mu:.2} | {:.6} | {:.5} | {:.4} | {:.6} | {:.5} | {:.4} |\n",
            lag[0].real_per_rev,
            lag[0].imag_per_rev,
            lag[0].real_per_s,
            lag[1].real_per_rev,
            lag[1].imag_per_rev,
            lag[1].real_per_s
        ));
        for (e, nu) in lag.iter().zip([0.73, 4.46]) {
            assert!(e.participation > 0.5, "μ {mu}: {e:?}");
            // Lag 1 falls from 0.70 in hover to 0.675/rev at μ = 0.4 with the
            // pitched coupling (0.732 with the unpitched model), hence 0.07.
            assert!((e.imag_per_rev - nu).abs() < 0.07, "μ {mu}: {e:?}");
        }
        // Lag 1 is stable; lag 2 is near neutral along the sweep (weakly unstable
        // around μ = 0.3), the flap–lag–torsion coupling of the pitched blade (see
        // `lag2.rs` for the independent checks and the README).
        assert!(lag[0].real_per_rev < 0.0, "μ {mu}: {:?}", lag[0]);
        assert!(lag[1].real_per_rev.abs() < 0.02, "μ {mu}: {:?}", lag[1]);
        if let Some(p) = previous {
            for (e, (w, k)) in lag.iter().zip(p) {
                assert_eq!(e.mode_index, k);
                // 0.03: lag 1 moves smoothly by 0.0201/rev from μ = 0.35 to 0.4
                // (0.6948 → 0.6747) as its damping grows with the coupling.
                assert!(
                    (e.imag_per_rev - w).abs() < 0.03,
                    "μ {mu}: {e:?} after ω = {w}"
                );
            }
        }
        previous = Some(lag.map(|e| (e.imag_per_rev, e.mode_index)));
    }
    println!("{table}");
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
