//! Shared pieces of the stability tests: an independent integrator and the
//! rotor set-ups.

use nalgebra::DMatrix;

/// Φ(2π) of ẋ = A(ψ)x by the classical 4th-order Runge–Kutta method with
/// `steps` steps: a path independent of the Magnus integrator under test.
pub fn rk4_transition(a: impl Fn(f64) -> DMatrix<f64>, steps: usize) -> DMatrix<f64> {
    let h = 2.0 * std::f64::consts::PI / steps as f64;
    let dim = a(0.0).nrows();
    let mut x = DMatrix::<f64>::identity(dim, dim);
    for n in 0..steps {
        let t = n as f64 * h;
        let (a0, am, a1) = (a(t), a(t + 0.5 * h), a(t + h));
        let k1 = &a0 * &x;
        let k2 = &am * (&x + &k1 * (0.5 * h));
        let k3 = &am * (&x + &k2 * (0.5 * h));
        let k4 = &a1 * (&x + &k3 * h);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    x
}

use crate::blade::ModesOptions;
use crate::fixtures::{CHORD, rotor_model, tuned_baseline_blade};
use crate::rotor::{
    AircraftParams, Conditions, Numerics, PeriodicState, Perturbation, RotorModel, RotorParams,
    TrimState, conditions_at, trim,
};

/// The studies' baseline rotor (`docs/physics.md` §12) with its blade tuned to flap
/// 1.12/rev, torsion 3.2/rev and the given lag frequency (0.73 soft, 1.43 stiff
/// in-plane), six coupled rotating modes on the default mesh.
pub fn baseline_model(lag: f64) -> RotorModel {
    let opts = ModesOptions::default();
    rotor_model(
        tuned_baseline_blade(CHORD, lag, &opts),
        RotorParams::baseline(),
        &opts,
    )
}

/// The trimmed 1 g level flight of the baseline aircraft at advance ratio μ
/// (the rotor's coupled trim), as the blade conditions and periodic response the
/// stability analysis linearizes about. `guess`: a neighbouring trim.
pub fn trimmed(model: &RotorModel, mu: f64, guess: Option<&TrimState>) -> (Conditions, TrimState) {
    let ac = AircraftParams {
        advance_ratio: mu,
        ..AircraftParams::baseline()
    };
    trimmed_aircraft(model, &ac, guess)
}

/// The trim of a given aircraft.
pub fn trimmed_aircraft(
    model: &RotorModel,
    ac: &AircraftParams,
    guess: Option<&TrimState>,
) -> (Conditions, TrimState) {
    let t = trim(model, ac, &Numerics::default(), guess).expect("trim");
    (
        conditions_at(ac, &t.state, &Perturbation::default()),
        t.state,
    )
}

/// Axisymmetric hover: the baseline aircraft at μ = 0 with its CG on the mast,
/// so that the trim needs no cyclic and the blade response is constant.
pub fn axisymmetric_hover(model: &RotorModel) -> (Conditions, PeriodicState) {
    let ac = AircraftParams {
        advance_ratio: 0.0,
        cg_ahead_of_mast: 0.0,
        ..AircraftParams::baseline()
    };
    let (c, s) = trimmed_aircraft(model, &ac, None);
    (c, s.response)
}

/// [`trimmed`] from a cold start: conditions and periodic blade response.
pub fn operating_point(model: &RotorModel, mu: f64) -> (Conditions, PeriodicState) {
    let (c, s) = trimmed(model, mu, None);
    (c, s.response)
}

/// Ω of the studies' baseline (`docs/physics.md` §12): ΩR = 218 m/s, R = 4.91 m.
pub const ROTOR_SPEED: f64 = 218.0 / 4.91;

/// ∂Q_el/∂q at (q, θ) by central differences of the elastic forces (independent of
/// the analytic `rotor::elastic::elastic_tangent`).
pub fn elastic_jacobian(model: &RotorModel, q: &[f64], theta: f64) -> DMatrix<f64> {
    let n = q.len();
    let h = 1e-6;
    let mut j = DMatrix::zeros(n, n);
    for c in 0..n {
        let mut x = q.to_vec();
        x[c] += h;
        let fp = crate::rotor::elastic::elastic_forces(model, &x, theta);
        x[c] -= 2.0 * h;
        let fm = crate::rotor::elastic::elastic_forces(model, &x, theta);
        for r in 0..n {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

/// The baseline blade (soft in-plane) reduced to its first mode of `kind`, with
/// the rotor parameters and sections adjusted by `adjust`: the one-mode models
/// of the strip-theory checks.
pub fn single_mode_model(
    kind: crate::blade::ModeKind,
    adjust: impl FnOnce(&mut RotorParams, &mut crate::blade::BladeProperties),
) -> RotorModel {
    let full = baseline_model(0.73);
    let basis = full.basis.single_mode(kind).expect("the mode exists");
    let (mut rotor, mut blade) = (full.rotor, full.blade.clone());
    adjust(&mut rotor, &mut blade);
    RotorModel::new(basis, blade, rotor, 3)
}

/// ∫₀¹ f dr by the composite Simpson rule on `n` (even) intervals: a quadrature
/// independent of the rotor's Gauss points.
pub fn simpson(f: impl Fn(f64) -> f64, n: usize) -> f64 {
    let h = 1.0 / n as f64;
    let mut s = f(0.0) + f(1.0);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// (ζ, ω) per rev of the only mode of a one-mode `model` about `state`, checked
/// to be labelled `kind`.
pub fn single_exponent(
    model: &RotorModel,
    state: &PeriodicState,
    cond: &Conditions,
    kind: crate::blade::ModeKind,
) -> (f64, f64) {
    let r = crate::stability::stability(
        model,
        state,
        cond,
        &crate::stability::references(&model.basis),
        1.0,
        &crate::stability::StabilityOptions::default(),
    )
    .expect("stability");
    let e = &r.exponents[0];
    assert_eq!(e.kind, kind);
    (e.real_per_rev, e.imag_per_rev)
}
