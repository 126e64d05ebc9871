//! The pitched-section finite-element model (`BeamModel::assemble_pitched`)
//! against the closed form of a uniform cantilever with turned principal axes.

use crate::blade::BeamModel;
use crate::blade::modes::modes_of_model;
use crate::blade::{BladeProperties, ModesOptions, Section};

fn section() -> Section {
    Section {
        mass: 1.0,
        ei_flap: 0.01,
        ei_lag: 0.03,
        gj: 0.002,
        x_i: 0.0,
        x_a: 0.0,
        k_m1: 0.0,
        k_m2: 1e-5,
    }
}

/// At θ = 0 the pitched assembly is the plain one, entry for entry.
#[test]
fn zero_pitch_is_the_plain_assembly() {
    let mut s = section();
    s.x_i = 0.003;
    s.k_m1 = 0.002;
    let props = BladeProperties::uniform(s);
    let a = BeamModel::assemble(&props, 6).unwrap();
    let b = BeamModel::assemble_pitched(&props, 6, 0.0).unwrap();
    assert_eq!(a.mass, b.mass);
    assert_eq!(a.flap, b.flap);
    assert_eq!(a.lag, b.lag);
    assert_eq!(a.torsion, b.torsion);
    assert!(BeamModel::assemble_pitched(&props, 6, f64::NAN).is_err());
}

/// Non-rotating uniform cantilever with principal axes turned by θ: two
/// uncoupled bending families in the principal axes, ω = β_j² sqrt(EI_y/m) and
/// β_j² sqrt(EI_z/m) (β_1L = 1.8751, β_2L = 4.6941; Blevins Table 8-1),
/// independent of θ, and the lowest mode moves along e_ζ = (0, −sin θ, cos θ):
/// its tip moves at the angle θ from e_z (v/w = −tan θ). 40 elements: measured within 1.3e-7 of the closed form
/// (the FE discretization of the second mode; the same at every θ).
#[test]
fn pitched_cantilever_has_the_unpitched_frequencies_and_turned_modes() {
    let s = section();
    let props = BladeProperties::uniform(s);
    let opts = ModesOptions {
        n_elements: 40,
        n_modes: 4,
        rotation: 0.0,
    };
    let mut exact: Vec<f64> = [1.875_104_068_711_961_f64, 4.694_091_132_974_175]
        .iter()
        .flat_map(|b| [b * b * s.ei_flap.sqrt(), b * b * s.ei_lag.sqrt()])
        .collect();
    exact.sort_by(f64::total_cmp);
    for theta_deg in [0.0_f64, 10.0, 30.0, 75.0] {
        let theta = theta_deg.to_radians();
        let model = BeamModel::assemble_pitched(&props, 40, theta).unwrap();
        let m = modes_of_model(&model, &opts).unwrap();
        for (w, e) in m.basis.frequency_per_rev.iter().zip(&exact) {
            assert!((w - e).abs() < 1e-6 * e, "θ = {theta_deg}°: {w} vs {e}");
        }
        let tip = 40;
        let sh = &m.basis.shapes[0];
        // Direction of the tip motion, angle from e_z (rad, modulo π: the sign
        // convention follows the dominant motion, lag beyond 45°).
        let angle = (-sh.v[tip] / sh.w[tip]).atan();
        assert!((angle - theta).abs() < 1e-8, "θ = {theta_deg}°: {angle}");
    }
}
