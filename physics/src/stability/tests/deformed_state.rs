//! Where the deformed-state elastic terms move the exponents: the elastic part
//! of K(ψ) replaced by K(θ(ψ)) + s·(K_T(q(ψ), θ(ψ)) − K(θ(ψ))), with K(θ) the
//! pitched stiffness at q = 0 and K_T the tangent stiffness at the trimmed,
//! deformed state (the trim itself is the model's), s = 0, 0.5, 1; and the
//! GJ v''w' part of K_T − K(θ) split from the (EI_z − EI_y) part.
use nalgebra::{Complex, DMatrix};

use super::common::{
    ROTOR_SPEED, axisymmetric_hover, baseline_model, elastic_jacobian, operating_point,
};
use crate::blade::ModeKind;
use crate::rotor::elastic::strain_stiffness;
use crate::rotor::{Conditions, PeriodicState, RotorModel};
use crate::stability::linear::azimuth;
use crate::stability::{
    ModalMatrices, PeriodicSystem, StabilityOptions, floquet, modal_matrices, references, report,
};

/// The same model with GJ = 0 in the sections (its spring part takes the
/// linear GJ stiffness, so only the deformed-state GJ terms go).
fn without_gj(model: &RotorModel) -> RotorModel {
    let mut blade = model.blade.clone();
    for s in &mut blade.sections {
        s.gj = 0.0;
    }
    RotorModel::new(
        model.basis.clone(),
        blade,
        model.rotor,
        model.gauss_per_element,
    )
}

/// (K_T − K(θ)) split into the (EI_z − EI_y) part and the GJ part.
fn deformed_parts(
    model: &RotorModel,
    bare: &RotorModel,
    q: &[f64],
    theta: f64,
) -> [DMatrix<f64>; 3] {
    let k = |m: &RotorModel| strain_stiffness(m, theta) + m.spring_stiffness();
    let jel = elastic_jacobian(model, q, theta);
    let all = &jel - k(model);
    let bending = elastic_jacobian(bare, q, theta) - k(bare);
    let gj = &all - &bending;
    [jel, bending, gj]
}

/// Elastic variant: scale of the bending part and of the GJ part.
fn elastic_k(
    model: &RotorModel,
    bare: &RotorModel,
    q: &[f64],
    theta: f64,
    s: [f64; 2],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let [jel, bending, gj] = deformed_parts(model, bare, q, theta);
    let base = &jel - &bending - &gj;
    (jel, base + bending * s[0] + gj * s[1])
}

fn system(
    model: &RotorModel,
    cond: &Conditions,
    state: &PeriodicState,
    s: [f64; 2],
    options: &StabilityOptions,
) -> PeriodicSystem {
    let bare = without_gj(model);
    let n_s = options.azimuth_samples;
    let samples: Vec<DMatrix<f64>> = (0..n_s)
        .map(|j| {
            let psi = azimuth(j, n_s);
            let (q, qd, qdd) = state.at(psi);
            let m = modal_matrices(model, &q, &qd, &qdd, psi, cond, options.fd_step);
            let (jel, k) = elastic_k(model, &bare, &q, cond.controls.pitch(psi), s);
            ModalMatrices {
                stiffness: &m.stiffness - &jel + k,
                ..m
            }
            .state_matrix(psi)
            .unwrap()
        })
        .collect();
    PeriodicSystem::from_samples(model.n_modes(), samples).unwrap()
}

fn averaged_eigen(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut v: Vec<Complex<f64>> = a
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|z| z.im >= 0.0)
        .collect();
    v.sort_by(|a, b| a.im.total_cmp(&b.im));
    v
}

fn row(
    model: &RotorModel,
    cond: &Conditions,
    state: &PeriodicState,
    s: [f64; 2],
) -> Vec<(ModeKind, u32, f64, f64)> {
    let options = StabilityOptions::default();
    let sys = system(model, cond, state, s, &options);
    let refs = references(&model.basis);
    let f = floquet(&sys, &refs, &options).unwrap();
    let r = report(&f, &refs, ROTOR_SPEED, &options);
    r.exponents
        .iter()
        .map(|e| (e.kind, e.ordinal, e.real_per_rev, e.imag_per_rev))
        .collect()
}

/// Lag 1 of the stiff in-plane blade, ω (1/rev) for each scale of the
/// deformed-state terms ([bending part, GJ part]).
fn lag1(r: &[(ModeKind, u32, f64, f64)]) -> (f64, f64) {
    let e = r.iter().find(|e| e.0 == ModeKind::Lag && e.1 == 1).unwrap();
    (e.2, e.3)
}

const SCALES: [[f64; 2]; 5] = [[0.0, 0.0], [0.5, 0.5], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];

/// The stiff in-plane blade's lag-1 shift (1.43 → 1.62/rev in trimmed flight)
/// is the (EI_z − EI_y) deformed-state coupling acting through the air, not a
/// Floquet branch artefact and not the GJ v''w' term. Measured (baseline rotor,
/// lag 1.43 / flap 1.12 / torsion 3.2 per rev; ζ, ω per rev):
///
/// | s (bending, GJ) | hover, vacuum | hover, air | μ = 0.3 Floquet | μ = 0.3 Ā |
/// |---|---|---|---|---|
/// | 0, 0 | 0 + 1.4536i | −0.0088 + 1.4331i | −0.0132 + 1.4315i | −0.0101 + 1.4298i |
/// | ½, ½ | 0 + 1.4432i | −0.0706 + 1.5418i | −0.0560 + 1.5438i | −0.0830 + 1.5527i |
/// | 1, 1 | 0 + 1.4134i | −0.1012 + 1.6149i | −0.0629 + 1.6233i | −0.1195 + 1.6411i |
/// | 1, 0 | | −0.1014 + 1.6143i | −0.0638 + 1.6223i | |
/// | 0, 1 | | −0.0102 + 1.4351i | −0.0144 + 1.4339i | |
///
/// In vacuum the terms lower lag 1 (a conservative lag–torsion stiffness
/// coupling K_T[lag, torsion] ≈ ΔEI ∫ w₀'' v'' φ dr, torsion above it); in air
/// they raise it by 0.18/rev. Hover is exact (A constant: Floquet = the
/// eigenvalues), and the μ = 0.3 branch agrees with Ā's eigenvalue. The
/// quasi-static twist under a lag-1 deflection (vacuum K at the hover state:
/// K[torsion, lag] = 1.04, K[torsion, torsion] = 11.2) is −4.8 rad per R of tip
/// lead: a lead of 0.01 R twists the tip 2.8° nose down, an equivalent pitch–lag
/// coupling of order 5 rad/rad.
#[test]
fn stiff_blade_lag_shift_is_the_bending_torsion_term_through_the_air() {
    let model = baseline_model(1.43);
    let (cond, state) = axisymmetric_hover(&model);
    let mut vac = model.clone();
    vac.rotor.lock_number = 1e-9;
    let mut last = (f64::NEG_INFINITY, f64::INFINITY);
    for s in [[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]] {
        let air = lag1(&row(&model, &cond, &state, s));
        let vacuum = lag1(&row(&vac, &cond, &state, s));
        eprintln!("hover s = {s:?}: air {air:?}, vacuum {vacuum:?}");
        assert!(vacuum.0.abs() < 1e-6, "{vacuum:?}");
        assert!(air.1 > last.0 && vacuum.1 < last.1, "{air:?} {vacuum:?}");
        last = (air.1, vacuum.1);
    }
    assert!(last.0 > 1.6 && last.1 < 1.42, "{last:?}");
    // The equivalent pitch–lag coupling: quasi-static twist of the torsion mode
    // under a lag-1 deflection, from the vacuum stiffness at the trimmed state.
    let psi = 0.9;
    let (q, qd, qdd) = state.at(psi);
    let k = modal_matrices(&vac, &q, &qd, &qdd, psi, &cond, 1e-6).stiffness;
    let label = |kind, ordinal| {
        model
            .basis
            .labels
            .iter()
            .position(|l| *l == (kind, ordinal))
            .unwrap()
    };
    let (l, t) = (label(ModeKind::Lag, 1), label(ModeKind::Torsion, 1));
    let twist = -k[(t, l)] / k[(t, t)] * model.basis.shape(t, 1.0).phi;
    let coupling = twist / model.basis.shape(l, 1.0).v;
    eprintln!(
        "K[torsion, lag] {:.4}, K[torsion, torsion] {:.4}: tip twist per tip lag deflection {coupling:.2} rad/R",
        k[(t, l)],
        k[(t, t)]
    );
    assert!(coupling.abs() > 1.0, "{coupling}");
    let (cond, state) = operating_point(&model, 0.3);
    let mut omega = Vec::new();
    for s in SCALES {
        let options = StabilityOptions::default();
        let sys = system(&model, &cond, &state, s, &options);
        let mean = averaged_eigen(sys.mean());
        let e = lag1(&row(&model, &cond, &state, s));
        let nearest = mean
            .iter()
            .map(|z| (z.im - e.1).abs())
            .fold(f64::INFINITY, f64::min);
        eprintln!("μ = 0.3, s = {s:?}: lag 1 {e:?}, nearest Ā frequency {nearest:.4} away");
        // The alias a wrong branch would give, 2 − ω ≈ 1.36, is 0.3 from Ā's 1.67.
        assert!(nearest < 0.05, "branch: {e:?} vs Ā {mean:?}");
        omega.push(e.1);
    }
    assert!(omega[0] < 1.45 && omega[2] > 1.6, "{omega:?}");
    // The GJ v''w' part moves it by < 0.005/rev either way.
    assert!((omega[2] - omega[3]).abs() < 0.005 && (omega[4] - omega[0]).abs() < 0.005);
}

/// Soft in-plane blade: the lag-2 instability at μ = 0.3 grows with the
/// deformed-state scale and comes from the bending part. Measured (ζ of lag 2,
/// per rev, with the section's pitch-rate moment): s = 0: −0.0084, ½: −0.0032,
/// 1: +0.0005; bending only +0.0003, GJ only −0.0078. (Without the pitch-rate
/// moment, torsion nearly undamped: −0.0069, +0.0013, +0.0094.)
#[test]
fn soft_blade_lag2_instability_grows_with_the_deformed_state_terms() {
    let model = baseline_model(0.73);
    let (cond, state) = operating_point(&model, 0.3);
    let zeta: Vec<f64> = SCALES
        .iter()
        .map(|&s| {
            let r = row(&model, &cond, &state, s);
            let e = r.iter().find(|e| e.0 == ModeKind::Lag && e.1 == 2).unwrap();
            eprintln!("soft, μ = 0.3, s = {s:?}: lag 2 {:+.5} {:.4}", e.2, e.3);
            e.2
        })
        .collect();
    assert!(
        zeta[0] < -0.004 && zeta[1] > zeta[0] + 0.003 && zeta[2] > zeta[1] + 0.003,
        "{zeta:?}"
    );
    assert!(
        (zeta[2] - zeta[3]).abs() < 0.001 && (zeta[4] - zeta[0]).abs() < 0.001,
        "{zeta:?}"
    );
}
