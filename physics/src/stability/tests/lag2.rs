//! The weakly unstable second lag mode of the soft in-plane baseline in hover:
//! a finding of the pitched elastic model, checked by paths other than the
//! Floquet analysis. The constant-coefficient eigenvalues in hover from the
//! rotor's own `linearize` (at the trimmed, deformed state) show it; the
//! elastic Jacobian is symmetric (it is the Hessian of the strain energy); in
//! vacuum (γ → 0) every exponent has ζ = 0, so the structure and inertia are
//! conservative and the energy comes from the air; and with the elastic part of
//! K replaced by the old linear modal stiffness the mode is stable. So it is an
//! aeroelastic flap–lag–torsion coupling through the pitched principal axes and
//! the deformed-state (Hodges–Dowell) terms, not a structural sign error.
use nalgebra::{Complex, DMatrix};

use super::common::{axisymmetric_hover, baseline_model};
use crate::rotor::elastic::elastic_forces;
use crate::rotor::{LinearizeOptions, RotorModel, linearize};

fn jac_el(model: &RotorModel, q: &[f64], theta: f64) -> DMatrix<f64> {
    let n = q.len();
    let mut j = DMatrix::zeros(n, n);
    for c in 0..n {
        let h = 1e-6;
        let mut qp = q.to_vec();
        qp[c] += h;
        let fp = elastic_forces(model, &qp, theta);
        qp[c] -= 2.0 * h;
        let fm = elastic_forces(model, &qp, theta);
        for r in 0..n {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

fn eig(m: &DMatrix<f64>, c: &DMatrix<f64>, k: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = m.nrows();
    let lu = m.clone().lu();
    let mk = lu.solve(k).unwrap();
    let mc = lu.solve(c).unwrap();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-mk));
    a.view_mut((n, n), (n, n)).copy_from(&(-mc));
    let mut v: Vec<Complex<f64>> = a
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|z| z.im >= 0.0)
        .collect();
    v.sort_by(|a, b| a.im.total_cmp(&b.im));
    v
}

#[test]
fn second_lag_mode_instability_is_aeroelastic_and_from_the_pitched_coupling() {
    let model = baseline_model(0.73);
    let (cond, state) = axisymmetric_hover(&model);
    let psi = 0.9;
    let theta = cond.controls.pitch(psi);
    let (q, qd, qdd) = state.at(psi);
    let opts = LinearizeOptions {
        step: 1e-7,
        ..LinearizeOptions::default()
    };
    let lin = linearize(&model, &q, &qd, &qdd, psi, &cond, &opts);
    let (m, c, k) = (lin.mass(), lin.damping(), lin.stiffness());
    let lag2 = model
        .basis
        .labels
        .iter()
        .position(|l| *l == (crate::blade::ModeKind::Lag, 2))
        .unwrap();
    let nu = model.basis.frequency_per_rev[lag2];
    let near = |ev: &[Complex<f64>]| {
        *ev.iter()
            .min_by(|a, b| (a.im - nu).abs().total_cmp(&(b.im - nu).abs()))
            .unwrap()
    };
    // Measured: J_el asymmetry 3e-9 of 40.
    let jel = jac_el(&model, &q, theta);
    let asym = (&jel - jel.transpose()).amax() / jel.amax();
    assert!(asym < 1e-8, "elastic Jacobian asymmetry {asym:.2e}");
    // Measured: ζ = +0.00334 at ω = 4.4545.
    let full = near(&eig(&m, &c, &k));
    assert!(full.re > 0.002 && full.re < 0.006, "lag 2 {full}");
    // Measured: ζ = −0.00395 with the unpitched linear modal stiffness.
    let linear = &k - &jel + model.basis.elastic_stiffness.clone();
    let old = near(&eig(&m, &c, &linear));
    assert!(old.re < -0.002, "lag 2, linear stiffness {old}");
    let mut vac = model.clone();
    vac.rotor.lock_number = 1e-9;
    let lv = linearize(&vac, &q, &qd, &qdd, psi, &cond, &opts);
    for z in eig(&lv.mass(), &lv.damping(), &lv.stiffness()) {
        assert!(z.re.abs() < 1e-6, "vacuum exponent {z}");
    }
}
