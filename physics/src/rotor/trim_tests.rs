//! The coupled trim: every equation satisfied, C_T against C_W, convergence in the
//! numerical resolution.

use super::consistency_tests::section;
use super::harmonic::balance;
use super::newton::max_norm;
use super::testing::rigid_blade_basis;
use super::trim::{Solved, trim};
use super::{AircraftParams, Numerics, RotorModel, RotorParams};
use crate::blade::{BladeProperties, Section};

/// Rigid-blade hingeless stand-in (flap 1.12, lag 0.73, torsion 3.2 per rev) with
/// small offsets so that every coupling is exercised.
pub(crate) fn baseline_model() -> RotorModel {
    let s = Section {
        x_i: 0.002,
        x_a: 0.001,
        ..section()
    };
    RotorModel::new(
        rigid_blade_basis(&s, 1.12, 0.73, 3.2, 10),
        BladeProperties::uniform(s),
        RotorParams::baseline(),
        super::Numerics::default().gauss_per_element,
    )
}

fn check_equilibrium(model: &RotorModel, ac: &AircraftParams, n: &Numerics, t: &Solved) {
    let st = &t.state;
    let cond = super::residual::Conditions {
        controls: st.controls,
        hub: super::airframe::hub_motion(
            ac,
            &super::airframe::BodyMotion::level(ac.advance_ratio, st.pitch_attitude),
        ),
        inflow: st.inflow,
    };
    let b = balance(model, &st.response, &cond, n, false);
    assert!(
        max_norm(&b.residual) < 1e-8,
        "blade balance {:.2e}",
        max_norm(&b.residual)
    );
    let bal = &t.balance;
    let w = bal.weight;
    for (name, r) in [
        ("F_x", bal.total.force[0] + w[0]),
        ("F_z", bal.total.force[2] + w[2]),
        ("M_y", bal.total.moment[1]),
        ("M_x", bal.total.moment[0]),
        ("Glauert", bal.inflow_residual),
    ] {
        assert!(r.abs() < 1e-8, "{name} = {r:.2e}");
    }
    // Independent recomputation of the rotor force from the mean blade loads.
    let cf = model.rotor.coefficient_factor();
    assert!((cf * b.mean_loads[2] - bal.thrust_coefficient).abs() < 1e-12);
}

#[test]
fn hover_trim_has_thrust_equal_to_weight_and_momentum_inflow() {
    let model = baseline_model();
    let ac = AircraftParams {
        advance_ratio: 0.0,
        ..AircraftParams::baseline()
    };
    let n = Numerics::default();
    let t = trim(&model, &ac, &n, None).unwrap();
    check_equilibrium(&model, &ac, &n, &t);
    let ct = t.balance.thrust_coefficient;
    // In hover there is no airframe load: the rotor force balances the weight
    // alone, so C_T = C_W cos θ_F (θ_F from the CG offset, small).
    let th = t.state.pitch_attitude;
    assert!(th.abs() < 0.05);
    assert!((ct - ac.weight_coefficient * th.cos()).abs() < 1e-8);
    let f = t.balance.rotor_force;
    assert!(((f[0] * f[0] + f[2] * f[2]).sqrt() - ac.weight_coefficient).abs() < 1e-8);
    assert!((t.state.inflow - (ct / 2.0).sqrt()).abs() < 1e-8);
}

#[test]
fn forward_flight_trim_satisfies_every_equation() {
    let model = baseline_model();
    let ac = AircraftParams::baseline();
    let n = Numerics::default();
    let t = trim(&model, &ac, &n, None).unwrap();
    check_equilibrium(&model, &ac, &n, &t);
    let s = &t.state;
    eprintln!(
        "trim: θ0 {:.4}° θ1c {:.4}° θ1s {:.4}° θF {:.4}° λi {:.5} CT {:.6} it {}",
        s.controls.theta_0.to_degrees(),
        s.controls.theta_1c.to_degrees(),
        s.controls.theta_1s.to_degrees(),
        s.pitch_attitude.to_degrees(),
        s.inflow,
        t.balance.thrust_coefficient,
        t.iterations
    );
    // Physical signs: nose down, forward cyclic (θ_1s < 0), positive collective.
    assert!(s.pitch_attitude < 0.0 && s.controls.theta_1s < 0.0 && s.controls.theta_0 > 0.0);
    // The vertical balance in the earth frame: rotor + tail lift = weight, the
    // thrust differs from C_W by the drag and tail components only.
    let th = s.pitch_attitude;
    let f = t.balance.total.force;
    let up = -th.sin() * f[0] + th.cos() * f[2];
    assert!((up - ac.weight_coefficient).abs() < 1e-8);
}

/// The re-solve with no perturbation returns the trimmed loads (which balance
/// the weight), and the derivative signs of a hingeless rotor in forward flight:
/// pitch damping M_q < 0, heave damping Z_w < 0, speed stability M_u > 0.
#[test]
fn perturbation_resolve_reproduces_trim_and_gives_physical_signs() {
    use super::perturb::{PerturbInput, perturb};
    use super::trim::Perturbation;
    let model = baseline_model();
    let ac = AircraftParams::baseline();
    let n = Numerics::default();
    let t = trim(&model, &ac, &n, None).unwrap();
    let run = |p: Perturbation| {
        perturb(
            &model,
            &ac,
            &n,
            &PerturbInput {
                trim: t.state.clone(),
                perturbation: p,
            },
        )
        .unwrap()
    };
    let z = run(Perturbation::default());
    let w = t.balance.weight;
    assert!(
        (z.forces.x - w[0]).abs() < 1e-9,
        "X {:.3e} vs {:.3e}",
        z.forces.x,
        w[0]
    );
    assert!((z.forces.z - w[2]).abs() < 1e-9);
    assert!(z.forces.m.abs() < 1e-9);
    let d = 1e-3;
    let diff = |p: Perturbation, m: Perturbation| (run(p).forces, run(m).forces);
    let (qp, qm) = diff(
        Perturbation {
            q: d,
            ..Default::default()
        },
        Perturbation {
            q: -d,
            ..Default::default()
        },
    );
    let (wp, wm) = diff(
        Perturbation {
            w: d,
            ..Default::default()
        },
        Perturbation {
            w: -d,
            ..Default::default()
        },
    );
    let (up, um) = diff(
        Perturbation {
            u: d,
            ..Default::default()
        },
        Perturbation {
            u: -d,
            ..Default::default()
        },
    );
    let m_q = (qp.m - qm.m) / (2.0 * d);
    let z_w = (wp.z - wm.z) / (2.0 * d);
    let m_u = (up.m - um.m) / (2.0 * d);
    eprintln!("M_q {m_q:.4e} Z_w {z_w:.4e} M_u {m_u:.4e}");
    assert!(m_q < 0.0 && z_w < 0.0 && m_u > 0.0);
}

/// The re-solves formed together (their first Jacobians shared) give, bit for
/// bit, each re-solve's own output, with the analytic and the differenced
/// linearization; none of them is trivially converged (each iterates).
#[test]
fn perturbations_solved_together_give_each_its_own_bits() {
    use super::harmonic::PeriodicState;
    use super::perturb::{AircraftForces, perturb_many};
    use super::residual::LinearizeMethod;
    use super::trim::{INFLOW_ONLY, Perturbation, Problem, TrimState};
    let model = baseline_model();
    let ac = AircraftParams::baseline();
    let n = Numerics::default();
    let t = trim(&model, &ac, &n, None).unwrap();
    let d = 2e-3;
    // (u, w, q, θ_1s, θ₀)
    let p = |[u, w, q, theta_1s, theta_0]: [f64; 5]| Perturbation {
        u,
        w,
        q,
        theta_1s,
        theta_0,
    };
    let ps = [
        p([d, 0.0, 0.0, 0.0, 0.0]),
        p([-d, 0.0, 0.0, 0.0, 0.0]),
        p([0.0, 0.0, d, 0.0, 0.0]),
        p([0.0, 0.0, 0.0, 0.0, d]),
        p([0.0, 0.0, 0.0, -d, 0.0]),
        p([0.0, d, 0.0, 0.0, 0.0]),
    ];
    for method in [LinearizeMethod::Hybrid, LinearizeMethod::Differenced] {
        let together = perturb_many(&model, &ac, &n, &t.state, &ps, method).unwrap();
        for (p, out) in ps.iter().zip(together) {
            let out = out.unwrap();
            // The re-solve alone, its Newton iteration forming its own first
            // Jacobian.
            let problem = Problem {
                model: &model,
                ac: &ac,
                numerics: &n,
                perturbation: *p,
                template: PeriodicState::zeros(model.n_modes(), n.harmonics),
                method,
            };
            let start = TrimState {
                response: t.state.response.resized(n.harmonics),
                ..t.state.clone()
            };
            let alone = problem.solve("alone", &start, INFLOW_ONLY).unwrap();
            assert!(alone.iterations >= 1, "{p:?}");
            let forces = AircraftForces::from_body(&alone.balance.total);
            let bits = |f: &AircraftForces| [f.x, f.y, f.z, f.l, f.m, f.n].map(f64::to_bits);
            assert_eq!(bits(&out.forces), bits(&forces), "{p:?} {method:?}");
            assert_eq!(out.inflow.to_bits(), alone.state.inflow.to_bits());
            assert_eq!(out.iterations, alone.iterations);
            assert_eq!(out.residual_norm.to_bits(), alone.residual_norm.to_bits());
        }
    }
}

/// A trim that cannot converge in the allowed iterations says so, with the
/// iterations, the residual and the unknown that moved most.
#[test]
fn non_converged_trim_reports_iterations_residual_and_unknown() {
    let model = baseline_model();
    let ac = AircraftParams::baseline();
    let n = Numerics {
        max_iterations: 1,
        ..Numerics::default()
    };
    match trim(&model, &ac, &n, None) {
        Err(super::RotorError::NotConverged {
            iterations,
            residual_norm,
            worst_unknown,
            ..
        }) => {
            assert_eq!(iterations, 1);
            assert!(residual_norm > n.tolerance);
            assert!(!worst_unknown.is_empty());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let bad = AircraftParams {
        weight_coefficient: f64::NAN,
        ..ac
    };
    assert!(matches!(
        trim(&model, &bad, &Numerics::default(), None),
        Err(super::RotorError::InvalidInput(_))
    ));
}

/// The job payloads survive JSON (serde_json parses floats to within an ulp, so
/// the check is on results): the model (quadrature rebuilt on deserialization),
/// the perturbation input and output, and the trim report.
#[test]
fn payloads_round_trip_through_json() {
    use super::perturb::{PerturbInput, perturb};
    use super::trim::Perturbation;
    let model = baseline_model();
    let back: RotorModel = serde_json::from_str(&serde_json::to_string(&model).unwrap()).unwrap();
    assert_eq!(back.points().len(), model.points().len());
    let ac = AircraftParams::baseline();
    let n = Numerics::default();
    let t = trim(&model, &ac, &n, None).unwrap();
    let input = PerturbInput {
        trim: t.state.clone(),
        perturbation: Perturbation {
            w: 1e-3,
            ..Default::default()
        },
    };
    let input2: PerturbInput =
        serde_json::from_str(&serde_json::to_string(&input).unwrap()).unwrap();
    let out = perturb(&model, &ac, &n, &input).unwrap();
    let out2 = perturb(&back, &ac, &n, &input2).unwrap();
    let out3: super::PerturbOutput =
        serde_json::from_str(&serde_json::to_string(&out2).unwrap()).unwrap();
    for (a, b) in [
        (out.forces.x, out3.forces.x),
        (out.forces.z, out3.forces.z),
        (out.forces.m, out3.forces.m),
    ] {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    let r = super::trim_report(&model, &ac, &n).unwrap();
    let r2: super::TrimReport = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
    assert_eq!(r2.iterations, r.iterations);
    assert!((r2.theta_1s_deg - r.theta_1s_deg).abs() < 1e-12);
    let text = super::format_report(&r);
    assert!(text.contains("θ1s") && text.contains("M_yR"));
}
