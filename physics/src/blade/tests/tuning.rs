//! Stiffness tuning to the paper's baseline frequencies.

use crate::blade::{
    BladeError, FrequencyTargets, ModeKind, ModesOptions, TuningOptions, baseline_blade,
    rotating_modes, tune_stiffness,
};
use crate::fixtures::{CHORD, SOFT_LAG, STIFF_LAG, baseline_targets, tuned_baseline};

fn check_tuning(targets: FrequencyTargets) {
    let opts = ModesOptions::default();
    let tuned = tune_stiffness(
        &baseline_blade(CHORD),
        &targets,
        &opts,
        &TuningOptions::default(),
    )
    .expect("tuning converges");
    // Independent re-solve of the tuned blade through the public modes path.
    let modes = rotating_modes(&tuned.properties, &opts).expect("modes");
    let first = |kind| {
        let i = modes
            .basis
            .labels
            .iter()
            .position(|l| *l == (kind, 1))
            .expect("mode kept");
        modes.basis.frequency_per_rev[i]
    };
    for (kind, target) in [
        (ModeKind::Flap, targets.flap),
        (ModeKind::Lag, targets.lag),
        (ModeKind::Torsion, targets.torsion),
    ] {
        let f = first(kind);
        assert!(
            (f - target).abs() < 1e-6,
            "{kind:?}: {f} vs target {target}"
        );
    }
    let s = &tuned.properties.sections[0];
    assert!(s.ei_flap > 0.0 && s.ei_lag > 0.0 && s.gj > 0.0);
    eprintln!(
        "targets {targets:?}: EI_flap {:.6e} EI_lag {:.6e} GJ {:.6e} in {} iterations",
        s.ei_flap, s.ei_lag, s.gj, tuned.iterations
    );
}

#[test]
fn tuning_reproduces_the_soft_inplane_baseline() {
    check_tuning(baseline_targets(SOFT_LAG));
}

#[test]
fn tuning_reproduces_the_stiff_inplane_baseline() {
    check_tuning(baseline_targets(STIFF_LAG));
}

#[test]
fn tuning_keeps_offsets_and_tunes_with_them_at_zero() {
    let mut blade = baseline_blade(CHORD);
    for s in &mut blade.sections {
        s.x_i = 0.1 * CHORD;
        s.x_a = -0.02 * CHORD;
    }
    let targets = baseline_targets(SOFT_LAG);
    let opts = ModesOptions::default();
    let tuned = tune_stiffness(&blade, &targets, &opts, &TuningOptions::default()).unwrap();
    assert_eq!(tuned.properties.sections[0].x_i, 0.1 * CHORD);
    let plain = tuned_baseline(CHORD, SOFT_LAG, &opts);
    assert!((tuned.scale_gj - plain.scale_gj).abs() < 1e-9 * plain.scale_gj);
}

#[test]
fn tuning_that_runs_out_of_iterations_reports_them() {
    let targets = baseline_targets(STIFF_LAG);
    let opts = TuningOptions {
        tolerance: 1e-10,
        max_iterations: 1,
    };
    match tune_stiffness(
        &baseline_blade(CHORD),
        &targets,
        &ModesOptions::default(),
        &opts,
    ) {
        Err(BladeError::TuningNotConverged {
            iterations,
            residual,
        }) => {
            assert_eq!(iterations, 1);
            assert!(residual > 1e-10 && residual.is_finite());
        }
        other => panic!("expected non-convergence, got {other:?}"),
    }
}
