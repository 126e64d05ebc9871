//! The analysis on the finite-element modes of the baseline blades (blade branch):
//! soft (0.73/rev) and stiff (1.43/rev) in-plane, flap 1.12, torsion 3.2.

use super::report::{format_report, trim_report};
use super::{AircraftParams, Numerics, RotorModel, RotorParams};
use crate::blade::ModesOptions;
use crate::fixtures::{rotor_model, tuned_baseline_blade};

pub(crate) fn fe_model(lag: f64, x_i: f64, x_a: f64) -> RotorModel {
    fe_model_with(lag, x_i, x_a, &ModesOptions::default())
}

/// The baseline blade tuned to 1.12 / `lag` / 3.2 per rev with uniform offsets
/// x_I, x_A (by R), on the mesh and modes of `opts`.
pub(crate) fn fe_model_with(lag: f64, x_i: f64, x_a: f64, opts: &ModesOptions) -> RotorModel {
    let rp = RotorParams::baseline();
    let mut props = tuned_baseline_blade(rp.chord(), lag, opts);
    for s in &mut props.sections {
        s.x_i = x_i;
        s.x_a = x_a;
    }
    rotor_model(props, rp, opts)
}

/// Baseline trims at μ = 0.3 converge. The root-load paths are compared in the
/// convergence studies of `load_paths_tests.rs`: with the pitched, nonlinear strain energy
/// ([`elastic`](super::elastic)) the basis of unpitched modes no longer
/// diagonalizes the structure, and six modes are not enough for the curvature
/// path (measured at 6 modes, 10 elements, soft in-plane: flap 5.8 %, lag 13.5 %;
/// before the pitched stiffness, with the linear K_el: 4.0 % and 1.7 %).
#[test]
fn baseline_fe_blades_trim_at_mu_0_3() {
    let ac = AircraftParams::baseline();
    let n = Numerics::default();
    for (lag, x_i, x_a) in [(0.73, 0.0, 0.0), (1.43, 0.0, 0.0), (0.73, 0.005, -0.003)] {
        let model = fe_model(lag, x_i, x_a);
        let r = trim_report(&model, &ac, &n).unwrap();
        eprintln!("lag {lag}/rev, x_I {x_i}, x_A {x_a}\n{}", format_report(&r));
        assert!(r.residual_norm < 1e-10);
        assert!(r.theta_1s_deg < 0.0 && r.pitch_attitude_deg < 0.0 && r.theta_0_deg > 0.0);
        let p = &r.root_loads.peak_to_peak;
        let flap = (p.flap_bending - p.flap_bending_modal).abs() / p.flap_bending;
        let lag_d = (p.lag_bending - p.lag_bending_modal).abs() / p.lag_bending;
        eprintln!(
            "paths differ: flap {:.2} %, lag {:.2} %",
            100.0 * flap,
            100.0 * lag_d
        );
    }
}

/// Trims converge along the advance-ratio sweep of the stability README, each from
/// a cold start, with the physical trend of the attitude (more nose-down with speed).
#[test]
fn soft_in_plane_trims_converge_from_hover_to_mu_0_4() {
    let model = fe_model(0.73, 0.0, 0.0);
    let n = Numerics::default();
    let mut last_attitude = f64::INFINITY;
    for mu in [0.0, 0.1, 0.2, 0.3, 0.4] {
        let ac = AircraftParams {
            advance_ratio: mu,
            ..AircraftParams::baseline()
        };
        let t = super::trim::trim(&model, &ac, &n, None).unwrap();
        let s = &t.state;
        eprintln!(
            "μ {mu}: θ0 {:.3}° θ1c {:.3}° θ1s {:.3}° θF {:.3}° λi {:.5} it {}",
            s.controls.theta_0.to_degrees(),
            s.controls.theta_1c.to_degrees(),
            s.controls.theta_1s.to_degrees(),
            s.pitch_attitude.to_degrees(),
            s.inflow,
            t.iterations
        );
        assert!(t.residual_norm < n.tolerance);
        assert!(s.pitch_attitude < last_attitude);
        last_attitude = s.pitch_attitude;
    }
}
