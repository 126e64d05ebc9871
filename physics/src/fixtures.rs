//! The tuned baseline blade, as the unit tests, the integration tests and the
//! benches build it: [`baseline_blade`] of a chord, its stiffnesses tuned
//! ([`tune_stiffness`], default tolerances) to flap 1.12, torsion 3.2 and a lag
//! frequency per rev (0.73 soft, 1.43 stiff in-plane; `docs/physics.md` §12), and
//! the rotor model on its coupled rotating modes. One construction, so that every
//! test and bench means the same blade. Not used by the analyses themselves: a
//! study's blade is tuned by [`setup`](crate::setup) from its own sections.

use crate::blade::{
    BladeProperties, FrequencyTargets, ModesOptions, TunedBlade, TuningOptions, baseline_blade,
    rotating_modes, tune_stiffness,
};
use crate::rotor::{Numerics, RotorModel, RotorParams};

/// First flap frequency of the baseline blades, per rev.
pub const FLAP: f64 = 1.12;
/// First torsion frequency of the baseline blades, per rev.
pub const TORSION: f64 = 3.2;
/// First lag frequency of the soft in-plane baseline, per rev.
pub const SOFT_LAG: f64 = 0.73;
/// First lag frequency of the stiff in-plane baseline, per rev.
pub const STIFF_LAG: f64 = 1.43;
/// The rounded c/R the blade and stability tests and the modes and stability
/// benches use; the rotor tests use the studies' `RotorParams::baseline().chord()`
/// (πσ/N_b = 0.05498).
pub const CHORD: f64 = 0.055;

/// Flap 1.12, `lag`, torsion 3.2 per rev.
pub fn baseline_targets(lag: f64) -> FrequencyTargets {
    FrequencyTargets {
        flap: FLAP,
        lag,
        torsion: TORSION,
    }
}

/// [`baseline_blade`] of `chord` (by R) tuned to [`baseline_targets`]`(lag)` on the
/// mesh of `opts`, with the tuning's report.
pub fn tuned_baseline(chord: f64, lag: f64, opts: &ModesOptions) -> TunedBlade {
    tune_stiffness(
        &baseline_blade(chord),
        &baseline_targets(lag),
        opts,
        &TuningOptions::default(),
    )
    .expect("tuning of the baseline blade")
}

/// The properties of [`tuned_baseline`].
pub fn tuned_baseline_blade(chord: f64, lag: f64, opts: &ModesOptions) -> BladeProperties {
    tuned_baseline(chord, lag, opts).properties
}

/// The rotor model of `blade` on its coupled rotating modes (the mesh and number
/// of modes of `opts`), with the default Gauss points per element.
pub fn rotor_model(blade: BladeProperties, rotor: RotorParams, opts: &ModesOptions) -> RotorModel {
    let modes = rotating_modes(&blade, opts).expect("modes of the blade");
    RotorModel::new(
        modes.basis,
        blade,
        rotor,
        Numerics::default().gauss_per_element,
    )
}
