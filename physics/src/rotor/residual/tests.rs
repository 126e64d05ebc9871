//! The per-azimuth linearization with its elastic part and its q̈ columns
//! analytic ([`LinearizeMethod::Hybrid`]) against the full residual differenced
//! ([`LinearizeMethod::Differenced`]), and the trim and re-solve that use it
//! against the same solves with the differenced Jacobian.

use std::sync::OnceLock;

use super::*;
use crate::blade::ModesOptions;
use crate::fixtures::{SOFT_LAG, rotor_model, tuned_baseline_blade};
use crate::rotor::elastic::{elastic_forces, elastic_tangent};
use crate::rotor::params::{AircraftParams, Numerics, RotorParams};
use crate::rotor::trim::{INFLOW_ONLY, Perturbation, Problem, Solved, trim_using};

/// The baseline soft in-plane FE blade (flap 1.12, lag 0.73, torsion 3.2 per
/// rev, six coupled rotating modes) with the CG and the AC off the elastic axis
/// (x_I = 0.005, x_A = −0.003) and k_m1 = k_m2/3, so that inertia,
/// aerodynamics and elasticity all couple bending and torsion.
fn offset_fe_model() -> &'static RotorModel {
    static MODEL: OnceLock<RotorModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let rp = RotorParams::baseline();
        let opts = ModesOptions::default();
        let mut props = tuned_baseline_blade(rp.chord(), SOFT_LAG, &opts);
        for s in &mut props.sections {
            s.x_i = 0.005;
            s.x_a = -0.003;
            // The baseline has k_m1 = 0; a flapwise radius of gyration a third of
            // the chordwise one exercises the e_ζ inertia terms.
            s.k_m1 = s.k_m2 / 3.0;
        }
        rotor_model(props, rp, &opts)
    })
}

/// Largest nodal displacement, slope or twist per unit modal coordinate.
fn mode_scale(model: &RotorModel, k: usize) -> f64 {
    let s = &model.basis.shapes[k];
    [&s.v, &s.w, &s.dv, &s.dw, &s.phi]
        .iter()
        .flat_map(|f| f.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()))
}

/// max|a − b| / max|b| over a block.
fn block_error(
    a: &Linearization,
    b: &Linearization,
    rows: (usize, usize),
    cols: (usize, usize),
) -> (f64, f64) {
    let va = a.jacobian.view((rows.0, cols.0), (rows.1, cols.1));
    let vb = b.jacobian.view((rows.0, cols.0), (rows.1, cols.1));
    ((va - vb).amax() / vb.amax(), vb.amax())
}

/// In forward flight (μ = 0.3, with pitch rate and inflow), at a pitched
/// (θ₀ = 10°, θ_1c = 2°, θ_1s = −6°) and deformed state (every mode moving
/// 0.03 R or rad of its largest displacement, slope or twist, with rates and
/// accelerations of the same order), every block of the Jacobian equals the
/// fully differenced one. Both use central differences with step 1e-6, whose
/// truncation (~h² ≈ 1e-12 of the third derivative) and round-off
/// (ε|R|/h ≈ 1e-10 |R|) bound the agreement; 1e-8 relative per block leaves a
/// factor ~10 to the round-off of the largest residual entries.
#[test]
fn hybrid_jacobian_equals_differenced_per_block() {
    let model = offset_fe_model();
    let n = model.n_modes();
    let amp = |k: usize, phase: f64| 0.03 / mode_scale(model, k) * (1.3 * k as f64 + phase).cos();
    let q: Vec<f64> = (0..n).map(|k| amp(k, 0.0)).collect();
    let qd: Vec<f64> = (0..n).map(|k| amp(k, 1.0)).collect();
    let qdd: Vec<f64> = (0..n).map(|k| amp(k, 2.0)).collect();
    let cond = Conditions {
        controls: Controls {
            theta_0: 10f64.to_radians(),
            theta_1c: 2f64.to_radians(),
            theta_1s: -6f64.to_radians(),
        },
        hub: HubMotion {
            velocity: [-0.3, 0.0, 0.02],
            angular_velocity: [0.0, 0.01, 0.0],
            acceleration: [0.0, 0.0, 1e-4],
        },
        inflow: 0.04,
    };
    let options = LinearizeOptions {
        step: 1e-6,
        central: true,
        parameters: [true; N_PARAMS],
    };
    let psi = 0.7;
    let lin = |m| linearize_with(model, &q, &qd, &qdd, psi, &cond, &options, m);
    let (a, d) = (
        lin(LinearizeMethod::Hybrid),
        lin(LinearizeMethod::Differenced),
    );
    let out = (a.outputs.clone() - &d.outputs).amax() / d.outputs.amax();
    assert!(out < 1e-14, "outputs {out:.2e}");
    let m = n + 6;
    let blocks = [
        ("K", (0, n), (0, n)),
        ("C", (0, n), (n, n)),
        ("M", (0, n), (2 * n, n)),
        ("θ₀, θ_1c, θ_1s", (0, n), (3 * n, 3)),
        ("λ_i, V, ω, A", (0, n), (3 * n + 3, N_PARAMS - 3)),
        ("hub loads: q", (n, 6), (0, n)),
        ("hub loads: q̇", (n, 6), (n, n)),
        ("hub loads: q̈", (n, 6), (2 * n, n)),
        ("hub loads: parameters", (n, 6), (3 * n, N_PARAMS)),
    ];
    for (name, rows, cols) in blocks {
        let (err, size) = block_error(&a, &d, rows, cols);
        eprintln!("{name}: relative difference {err:.2e} (largest entry {size:.3e})");
        assert!(err < 1e-8, "{name}: {err:.2e}");
    }
    assert_eq!(a.jacobian.shape(), (m, 3 * n + N_PARAMS));
    // Not a trivial agreement: the elastic part is most of K, its pitch
    // derivative a sizeable part of the pitch columns, and the q̈ columns of the
    // hub loads are not small against the others.
    let theta = cond.controls.pitch(psi);
    let kel = elastic_tangent(model, &q, theta);
    assert!(kel.amax() > 0.5 * d.stiffness().amax());
    let kt = DVector::from_vec(elastic_pitch_derivative(model, &q, theta));
    let pitch_cols = d.parameters().columns(0, 3).amax();
    eprintln!(
        "|∂Q_el/∂θ| {:.3e}, pitch columns {pitch_cols:.3e}",
        kt.amax()
    );
    assert!(kt.amax() > 1e-3 * pitch_cols);
    let hub_mass = d.jacobian.view((n, 2 * n), (6, n)).amax();
    assert!(hub_mass > 1e-3 * d.jacobian.rows(n, 6).amax());
}

/// ∂Q_el/∂θ against central differences of the elastic forces in θ (step 1e-5:
/// truncation ~1e-10 of |Q_el|), at the deformed state of the test above.
#[test]
fn elastic_pitch_derivative_equals_differences() {
    let model = offset_fe_model();
    let n = model.n_modes();
    let q: Vec<f64> = (0..n)
        .map(|k| 0.03 / mode_scale(model, k) * (0.7 * k as f64).sin().max(0.3))
        .collect();
    let theta = 0.2;
    let h = 1e-5;
    let (fp, fm) = (
        elastic_forces(model, &q, theta + h),
        elastic_forces(model, &q, theta - h),
    );
    let an = elastic_pitch_derivative(model, &q, theta);
    let scale = an.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0);
    for k in 0..n {
        let fd = (fp[k] - fm[k]) / (2.0 * h);
        assert!(
            (fd - an[k]).abs() < 1e-8 * scale,
            "mode {k}: {fd:.6e} vs {:.6e}",
            an[k]
        );
    }
    // Unpitched principal axes and no deformation: no elastic force to turn.
    assert!(
        elastic_pitch_derivative(model, &vec![0.0; n], theta)
            .iter()
            .all(|x| *x == 0.0)
    );
}

/// max over the coefficients of each mode of |a − b| / max|b| of that mode.
fn response_difference(a: &Solved, b: &Solved) -> f64 {
    let (ra, rb) = (&a.state.response, &b.state.response);
    let n = ra.n_modes;
    (0..n)
        .map(|k| {
            let idx = (0..ra.n_coef()).map(|c| c * n + k);
            let size = idx
                .clone()
                .fold(0.0f64, |m, i| m.max(rb.coefficients[i].abs()));
            idx.fold(0.0f64, |m, i| {
                m.max((ra.coefficients[i] - rb.coefficients[i]).abs())
            }) / size
        })
        .fold(0.0, f64::max)
}

fn scalar_difference(a: &Solved, b: &Solved) -> f64 {
    let (sa, sb) = (&a.state, &b.state);
    [
        (sa.controls.theta_0, sb.controls.theta_0),
        (sa.controls.theta_1c, sb.controls.theta_1c),
        (sa.controls.theta_1s, sb.controls.theta_1s),
        (sa.pitch_attitude, sb.pitch_attitude),
        (sa.inflow, sb.inflow),
    ]
    .iter()
    .map(|(x, y)| (x - y).abs() / y.abs())
    .fold(0.0, f64::max)
}

/// The coupled trim (default numerics, cold start) and a re-solve about it
/// (Δu, Δθ₀) reach the same state with the analytic elastic tangent as with the
/// fully differenced Jacobian, to 1e-9 relative, in no more Newton iterations.
#[test]
fn trim_and_resolve_agree_with_differenced_jacobian() {
    let model = offset_fe_model();
    let ac = AircraftParams::baseline();
    let numerics = Numerics::default();
    let solve = |m| trim_using(model, &ac, &numerics, None, m).expect("trim");
    let (a, d) = (
        solve(LinearizeMethod::Hybrid),
        solve(LinearizeMethod::Differenced),
    );
    let (dr, ds) = (response_difference(&a, &d), scalar_difference(&a, &d));
    eprintln!(
        "trim: response {dr:.2e}, scalars {ds:.2e}, iterations {} (differenced {})",
        a.iterations, d.iterations
    );
    assert!(dr < 1e-9 && ds < 1e-9, "{dr:.2e} {ds:.2e}");
    assert!(a.iterations <= d.iterations);
    let perturbations = [
        Perturbation {
            u: 1e-3,
            ..Perturbation::default()
        },
        Perturbation {
            theta_0: 1e-3,
            ..Perturbation::default()
        },
    ];
    for perturbation in perturbations {
        let resolve = |method| {
            Problem {
                model,
                ac: &ac,
                numerics: &numerics,
                perturbation,
                template: d.state.response.clone(),
                method,
            }
            .solve("re-solve", &d.state, INFLOW_ONLY)
            .expect("re-solve")
        };
        let (a, r) = (
            resolve(LinearizeMethod::Hybrid),
            resolve(LinearizeMethod::Differenced),
        );
        let (dr, ds) = (response_difference(&a, &r), scalar_difference(&a, &r));
        eprintln!(
            "re-solve {perturbation:?}: response {dr:.2e}, inflow {ds:.2e}, iterations {} (differenced {})",
            a.iterations, r.iterations
        );
        assert!(dr < 1e-9 && ds < 1e-9, "{dr:.2e} {ds:.2e}");
        assert!(a.iterations <= r.iterations);
        // The re-solve moved: the comparison is not of two copies of the start.
        assert!(response_difference(&r, &d) > 1e-6);
    }
}

/// Linearizing at several conditions at once gives, bit for bit, each
/// condition's own linearization, for conditions that share θ(ψ) (so share the
/// mass columns and elastic tangent), that differ in it, and in every other
/// parameter, with and without central differences and parameter columns.
#[test]
fn linearizing_conditions_together_gives_each_its_own_bits() {
    let model = offset_fe_model();
    let n = model.n_modes();
    let amp = |k: usize, phase: f64| 0.02 / mode_scale(model, k) * (0.9 * k as f64 + phase).sin();
    let q: Vec<f64> = (0..n).map(|k| amp(k, 0.3)).collect();
    let qd: Vec<f64> = (0..n).map(|k| amp(k, 1.1)).collect();
    let qdd: Vec<f64> = (0..n).map(|k| amp(k, 2.5)).collect();
    let base = Conditions {
        controls: Controls {
            theta_0: 9f64.to_radians(),
            theta_1c: 1f64.to_radians(),
            theta_1s: -5f64.to_radians(),
        },
        hub: HubMotion {
            velocity: [-0.25, 0.0, 0.01],
            angular_velocity: [0.0, 0.0, 0.0],
            acceleration: [0.0, 0.0, 0.0],
        },
        inflow: 0.035,
    };
    let mut faster = base;
    faster.hub.velocity[0] -= 0.01;
    let mut pitched = base;
    pitched.controls.theta_0 += 0.002;
    let mut rolled = base;
    rolled.hub.angular_velocity[1] = 0.01;
    rolled.hub.acceleration[2] = 1e-4;
    let mut pitched_again = pitched;
    pitched_again.inflow += 0.001;
    let conds = [base, faster, pitched, rolled, pitched_again, base];
    let psi = 2.1;
    for (central, parameters) in [(true, [true; N_PARAMS]), (false, [false; N_PARAMS])] {
        let options = LinearizeOptions {
            step: 1e-6,
            central,
            parameters,
        };
        for method in [LinearizeMethod::Hybrid, LinearizeMethod::Differenced] {
            let together = linearize_many(model, &q, &qd, &qdd, psi, &conds, &options, method);
            assert_eq!(together.len(), conds.len());
            for (i, (lin, cond)) in together.iter().zip(&conds).enumerate() {
                let alone = linearize_with(model, &q, &qd, &qdd, psi, cond, &options, method);
                let bits = |l: &Linearization| {
                    let o = l.outputs.iter().map(|x| x.to_bits());
                    o.chain(l.jacobian.iter().map(|x| x.to_bits()))
                        .collect::<Vec<u64>>()
                };
                assert_eq!(
                    bits(lin),
                    bits(&alone),
                    "condition {i}, {method:?}, central {central}"
                );
            }
        }
    }
}

/// The loads of several evaluations in one pass (four lanes with AVX, two
/// otherwise, one for what is left) are, bit for bit, the evaluations made one
/// at a time: different states, azimuths and conditions in the lanes, for 1 to
/// 7 evaluations; and so are the full residuals (`evaluate_into_many`, whose
/// elastic forces also go in lanes).
#[test]
fn evaluations_in_lanes_give_each_its_own_bits() {
    use super::loads_at::{loads_from_sums, loads_from_sums_many};
    let model = offset_fe_model();
    let n = model.n_modes();
    let state = |phase: f64| -> [Vec<f64>; 3] {
        let amp = |k: usize, p: f64| 0.02 / mode_scale(model, k) * (1.7 * k as f64 + p).cos();
        [0.0, 1.0, 2.0].map(|d| (0..n).map(|k| amp(k, phase + d)).collect())
    };
    let cond = |i: usize| Conditions {
        controls: Controls {
            theta_0: 0.15 + 0.01 * i as f64,
            theta_1c: 0.01,
            theta_1s: -0.08,
        },
        hub: HubMotion {
            velocity: [-0.3 + 0.04 * i as f64, 0.001, 0.02],
            angular_velocity: [0.0, 0.003 * i as f64, 0.0],
            acceleration: [0.0, 0.0, 1e-5 * i as f64],
        },
        inflow: 0.04,
    };
    let states: Vec<[Vec<f64>; 3]> = (0..7).map(|i| state(0.2 + 0.9 * i as f64)).collect();
    let conds: Vec<Conditions> = (0..7).map(cond).collect();
    let psis: Vec<f64> = (0..7).map(|i| 0.3 + 0.8 * i as f64).collect();
    let sums: Vec<ModalSums> = states
        .iter()
        .map(|s| ModalSums::new(model, &s[0], &s[1], &s[2]))
        .collect();
    let m = output_len(n);
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
    let alone: Vec<Vec<f64>> = (0..7)
        .map(|i| {
            let mut out = vec![0.0; m];
            loads_from_sums(model, &sums[i], psis[i], &conds[i], &mut out);
            out
        })
        .collect();
    // The lanes hold different evaluations.
    assert_ne!(bits(&alone[0]), bits(&alone[1]));
    for k in 1..=7 {
        let refs: Vec<&ModalSums> = sums[..k].iter().collect();
        let cs: Vec<&Conditions> = conds[..k].iter().collect();
        let mut outs = vec![vec![1.0; m]; k];
        loads_from_sums_many(model, &refs, &psis[..k], &cs, &mut outs);
        for i in 0..k {
            assert_eq!(bits(&outs[i]), bits(&alone[i]), "{k} evaluations, lane {i}");
        }
    }
    // Full residuals, one condition, the modal sums formed in lanes too.
    let views: Vec<[&[f64]; 3]> = states.iter().map(|s| [&s[0][..], &s[1], &s[2]]).collect();
    for k in 1..=7 {
        let mut outs = vec![vec![0.0; m]; k];
        evaluate_into_many(model, &views[..k], &psis[..k], &conds[0], &mut outs);
        for i in 0..k {
            let mut one = vec![0.0; m];
            let s = &states[i];
            evaluate_into(model, &s[0], &s[1], &s[2], psis[i], &conds[0], &mut one);
            assert_eq!(bits(&outs[i]), bits(&one), "{k} residuals, lane {i}");
        }
    }
}
