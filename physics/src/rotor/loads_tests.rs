//! The two root-load paths against each other, and convergence of the trim and
//! loads in the numerical resolution.

use super::consistency_tests::section;
use super::harmonic::periodic_response;
use super::loads::root_loads;
use super::residual::{Conditions, Controls, HubMotion};
use super::testing::polynomial_flap_basis;
use super::{Numerics, RotorModel, RotorParams};
use crate::blade::{BladeProperties, Section};

/// Flap bending at the root by force summation and by modal curvature, for an
/// elastic flap-only blade in forward flight with n = 1..4 polynomial shapes
/// w = r², ..., r⁵ (EI chosen for a first flap frequency near 1.12/rev).
fn two_paths(n: usize) -> (f64, f64) {
    let ei = 0.0052;
    let s = Section {
        ei_flap: ei,
        k_m1: 0.0,
        k_m2: 0.0,
        ..section()
    };
    let model = RotorModel::new(
        polynomial_flap_basis(ei, n, 20),
        BladeProperties::uniform(s),
        RotorParams::baseline(),
        3,
    );
    let cond = Conditions {
        controls: Controls {
            theta_0: 0.14,
            theta_1c: 0.02,
            theta_1s: -0.08,
        },
        hub: HubMotion {
            velocity: [-0.3, 0.0, 0.0],
            ..HubMotion::default()
        },
        inflow: 0.03,
    };
    let numerics = Numerics {
        harmonics: 6,
        azimuth_points: 24,
        ..Numerics::default()
    };
    let r = periodic_response(&model, &cond, &numerics, None).unwrap();
    let l = root_loads(&model, &r.state, &cond, 72);
    (
        l.peak_to_peak.flap_bending,
        l.peak_to_peak.flap_bending_modal,
    )
}

/// Measured (θ₀ = 8°, μ = 0.3): the difference between the paths falls from 88 %
/// with one shape to 0.3 % with six (17 % with four), and the force summation
/// settles (0.04 % from six to seven shapes) well before the curvature does: the
/// two paths agree to the modal truncation, and force summation is the one to
/// use for the constraints.
#[test]
fn root_flap_bending_paths_agree_as_modes_are_added() {
    let r: Vec<(f64, f64)> = (1..=7).map(two_paths).collect();
    let d: Vec<f64> = r.iter().map(|(fs, mc)| (fs - mc).abs() / fs).collect();
    for (n, (fs, mc)) in r.iter().enumerate() {
        eprintln!(
            "{} shapes: force summation {fs:.6e}, modal curvature {mc:.6e}, difference {:.2e}",
            n + 1,
            d[n]
        );
    }
    for n in 1..6 {
        assert!(
            d[n] < d[n - 1],
            "difference does not fall with {} shapes: {d:?}",
            n + 1
        );
    }
    assert!(d[5] < 1e-2 && d[6] < 2e-2, "{d:?}");
    let fs_change = (r[6].0 - r[5].0).abs() / r[6].0;
    let mc_change = (r[6].1 - r[5].1).abs() / r[6].1;
    assert!(
        fs_change < 1e-3 && mc_change > fs_change,
        "{fs_change:.2e} {mc_change:.2e}"
    );
}

fn trim_and_loads(model: &RotorModel, n: &Numerics) -> [f64; 7] {
    let ac = super::AircraftParams::baseline();
    let t = super::trim::trim(model, &ac, n, None).unwrap();
    let s = &t.state;
    let cond = Conditions {
        controls: s.controls,
        hub: super::airframe::hub_motion(
            &ac,
            &super::airframe::BodyMotion::level(ac.advance_ratio, s.pitch_attitude),
        ),
        inflow: s.inflow,
    };
    let l = root_loads(model, &s.response, &cond, n.history_points);
    [
        s.controls.theta_0,
        s.controls.theta_1c,
        s.controls.theta_1s,
        s.pitch_attitude,
        s.inflow,
        l.peak_to_peak.flap_bending,
        l.peak_to_peak.torsion,
    ]
}

/// Trim state and peak-to-peak root loads change by less than 0.1 % when the
/// harmonics and azimuth points are raised above the defaults (8 and 32). The
/// trim alone converges with 4 harmonics to 5e-5; the force-summation root flap
/// bending, which carries the higher-harmonic inertial loads, sets the default:
/// measured, with 4 harmonics it is 4 % off (rigid stand-in), with 6 harmonics
/// 15 % off for the FE blade with offsets, with 8 within 0.04 % of 10-14.
#[test]
fn trim_and_loads_converge_in_harmonics_and_azimuth_points() {
    converges(&super::trim_tests::baseline_model());
}

/// The same with the six FE modes of the soft in-plane baseline blade.
#[test]
fn fe_trim_and_loads_converge_in_harmonics_and_azimuth_points() {
    converges(&super::fe_tests::fe_model(0.73, 0.0, 0.0));
}

fn converges(model: &RotorModel) {
    let d = Numerics::default();
    let base = trim_and_loads(model, &d);
    let names = ["θ0", "θ1c", "θ1s", "θF", "λi", "M_yR p-p", "M_xR p-p"];
    for (h, np) in [
        (d.harmonics + 2, d.azimuth_points + 8),
        (d.harmonics + 4, d.azimuth_points + 16),
    ] {
        let fine = trim_and_loads(
            model,
            &Numerics {
                harmonics: h,
                azimuth_points: np,
                ..d
            },
        );
        for i in 0..7 {
            let rel = (fine[i] - base[i]).abs() / fine[i].abs();
            eprintln!(
                "H = {h}, N_ψ = {np}: {} {:.6e} → {:.6e} ({rel:.2e})",
                names[i], base[i], fine[i]
            );
            assert!(rel < 1e-3, "{}: {rel:.2e}", names[i]);
        }
    }
}
