//! The paper's baseline blades: tuned, solved and printed.

use crate::blade::{
    BladeProperties, ModeKind, ModesOptions, ModesReport, TuningOptions, baseline_blade,
    rotating_modes, tune_stiffness,
};
use crate::fixtures::{CHORD, SOFT_LAG, STIFF_LAG, baseline_targets};
/// Ω = ΩR / R of the studies' baseline (218 m/s, 4.91 m; `docs/physics.md` §12),
/// rad/s.
const OMEGA: f64 = 218.0 / 4.91;

fn tuned_report(blade: &BladeProperties, lag: f64) -> ModesReport {
    let targets = baseline_targets(lag);
    let opts = ModesOptions::default();
    let tuned = tune_stiffness(blade, &targets, &opts, &TuningOptions::default()).unwrap();
    let modes = rotating_modes(&tuned.properties, &opts).unwrap();
    let report = ModesReport::new(&modes, &tuned.properties, OMEGA).with_tuning(&tuned);
    eprintln!("{report}");
    report
}

fn labels(r: &ModesReport) -> Vec<(ModeKind, u32)> {
    r.modes.iter().map(|m| (m.kind, m.ordinal)).collect()
}

#[test]
fn soft_inplane_baseline_modes() {
    use ModeKind::*;
    let r = tuned_report(&baseline_blade(CHORD), SOFT_LAG);
    assert_eq!(
        labels(&r),
        [
            (Lag, 1),
            (Flap, 1),
            (Torsion, 1),
            (Flap, 2),
            (Lag, 2),
            (Flap, 3)
        ]
    );
    // Zero offsets: flap, lag and torsion are uncoupled, each mode is pure.
    for m in &r.modes {
        let share = match m.kind {
            Flap => m.energy.flap,
            Lag => m.energy.lag,
            Torsion => m.energy.torsion,
        };
        assert!(share > 1.0 - 1e-12, "{m:?}");
    }
}

#[test]
fn stiff_inplane_baseline_modes() {
    use ModeKind::*;
    let r = tuned_report(&baseline_blade(CHORD), STIFF_LAG);
    assert_eq!(labels(&r)[..3], [(Flap, 1), (Lag, 1), (Torsion, 1)]);
}

#[test]
fn nonuniform_case3_style_blade_modes() {
    // Case 3 style: GJ and x_I given at 0, 50, 75 and 100 % span. With x_I ≠ 0 the
    // flap and torsion modes couple, and the shares show it.
    let mut blade = baseline_blade(CHORD);
    blade.stations = vec![0.0, 0.5, 0.75, 1.0];
    let s = blade.sections[0];
    blade.sections = [(1.3, 0.0), (1.0, 0.02), (0.8, 0.04), (0.7, 0.03)]
        .iter()
        .map(|&(gj, xi)| crate::blade::Section {
            gj: s.gj * gj,
            x_i: xi * CHORD,
            ..s
        })
        .collect();
    let r = tuned_report(&blade, SOFT_LAG);
    let torsion = r
        .modes
        .iter()
        .find(|m| m.kind == ModeKind::Torsion)
        .unwrap();
    assert!(
        torsion.energy.flap > 1e-4,
        "x_I couples flap into torsion: {torsion:?}"
    );
}
