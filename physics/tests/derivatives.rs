//! The stability and control derivatives from the real perturbation re-solves on
//! the case-1 baseline (soft in-plane, μ = 0.3): central differences converge as
//! the step squared until round-off, forward differences agree with them to first
//! order, and the derivatives have the physical signs and magnitude.

mod common;

use std::collections::BTreeMap;

use rotor_physics::flight::{PerturbationSteps, PerturbedVariable};
use rotor_physics::recipe::{
    DesignContext, Diagnostics, paper_loads, perturbation_of, rotor_perturbation, trim_stage,
};
use rotor_physics::rotor::{PerturbInput, Perturbation, perturb};

/// X, Z, M (paper units) at the trim with `p` applied.
fn loads(ctx: &DesignContext, trim: &rotor_physics::rotor::TrimState, p: Perturbation) -> [f64; 3] {
    let s = &ctx.setup;
    let input = PerturbInput {
        trim: trim.clone(),
        perturbation: p,
    };
    let out = perturb(&s.model, &s.aircraft, &s.numerics, &input).expect("perturb");
    let l = paper_loads(&out.forces, s.model.rotor.solidity);
    [l.x, l.z, l.m]
}

fn along(variable: PerturbedVariable, step: f64) -> Perturbation {
    let steps = PerturbationSteps {
        u: step,
        w: step,
        q: step,
        theta_1s: step,
        theta_0: step,
    };
    let k = PerturbedVariable::ALL
        .iter()
        .position(|&v| v == variable)
        .unwrap();
    rotor_perturbation(&perturbation_of(&steps, 2 * k as u32).unwrap())
}

/// Central difference (f(+h) − f(−h))/2h of X, Z, M in `variable`.
fn central(
    ctx: &DesignContext,
    t: &rotor_physics::rotor::TrimState,
    v: PerturbedVariable,
    h: f64,
) -> [f64; 3] {
    let (p, m) = (loads(ctx, t, along(v, h)), loads(ctx, t, along(v, -h)));
    std::array::from_fn(|i| (p[i] - m[i]) / (2.0 * h))
}

/// Step factors of the study's default steps h0, from 4h0 down to h0/128.
const FACTORS: [f64; 10] = [
    4.0, 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625, 0.0078125,
];

/// Successive differences of the central estimates fall by 4 per halving of the
/// step (the h² error term): every derivative shows at least two consecutive
/// halvings with a ratio of 4 ± 0.5 between the large steps (where the h⁴ term can
/// still bend the ratio) and the re-solves' round-off. The table printed
/// (`--nocapture`) runs on to h0/128.
#[test]
fn central_differences_converge_as_the_step_squared() {
    let spec = common::study("case1-soft-inplane.toml");
    let ctx = DesignContext::new(&spec, &BTreeMap::new()).unwrap();
    let trim = trim_stage(&ctx).unwrap().state;
    let base = [0.005, 0.005, 0.002, 0.005, 0.005];
    let names = ["X", "Z", "M"];
    let mut checked = 0;
    let mut header = String::from("| derivative | D(4h0) |");
    for f in &FACTORS[1..] {
        header += &format!(" D({f}h0) − D({}h0) |", 2.0 * f);
    }
    println!("{header}\n|---|---|{}", "---|".repeat(FACTORS.len() - 1));
    for (v, h0) in PerturbedVariable::ALL.into_iter().zip(base) {
        let d: Vec<[f64; 3]> = FACTORS
            .iter()
            .map(|f| central(&ctx, &trim, v, f * h0))
            .collect();
        for i in 0..3 {
            let diffs: Vec<f64> = (1..d.len()).map(|j| d[j][i] - d[j - 1][i]).collect();
            let mut row = format!("| {}_{v:?} | {:.8e} |", names[i], d[0][i]);
            for x in &diffs {
                row += &format!(" {x:.2e} |");
            }
            println!("{row}");
            // The h² error term shows as successive differences that fall by 4 per
            // halving. Far from zero step the h⁴ term can still bend the ratio (a
            // derivative whose h² coefficient is small), and near round-off noise
            // takes over; in between, every derivative must show at least two
            // consecutive halvings with a ratio of 4 ± 0.5.
            let mut run = 0;
            let mut best = 0;
            for j in 0..diffs.len() - 1 {
                let ratio = diffs[j] / diffs[j + 1];
                if diffs[j + 1].abs() > 1e-12 && (3.5..4.5).contains(&ratio) {
                    run += 1;
                    best = best.max(run);
                } else {
                    run = 0;
                }
            }
            assert!(best >= 2, "{}_{v:?}: differences {diffs:?}", names[i]);
            if best >= 2 {
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 15);
}

/// One-sided differences (f(h) − f(0))/h differ from the central ones by
/// h f''/2 + O(h²): the gap halves with the step (ratio 2 ± 0.4) wherever it is
/// above round-off. Measured at h0/8 and h0/16: at h0/2 the O(h²) term of M_w
/// (h² f'''/6) still cancels most of its small h f''/2 (the forward quotient is
/// 0.028391 at both h0/2 and h0/4), while the re-solves' round-off, ~1e-10/h, stays
/// two decades below the gaps.
#[test]
fn forward_differences_agree_with_central_to_first_order() {
    let spec = common::study("case1-soft-inplane.toml");
    let ctx = DesignContext::new(&spec, &BTreeMap::new()).unwrap();
    let trim = trim_stage(&ctx).unwrap().state;
    let f0 = loads(&ctx, &trim, Perturbation::default());
    let base = [0.005, 0.005, 0.002, 0.005, 0.005];
    let mut checked = 0;
    for (v, h) in PerturbedVariable::ALL.into_iter().zip(base) {
        let h = h / 8.0;
        // Round-off of a difference quotient at the smaller step, with a margin of 10:
        // Newton stops at a residual of 1e-10 (the study's trim tolerance), which
        // leaves ~1e-10 in the loads.
        let floor = 10.0 * 1e-10 / (h / 2.0);
        let c = central(&ctx, &trim, v, h / 4.0);
        let gap = |h: f64| -> [f64; 3] {
            let f = loads(&ctx, &trim, along(v, h));
            std::array::from_fn(|i| (f[i] - f0[i]) / h - c[i])
        };
        let (g1, g2) = (gap(h), gap(h / 2.0));
        for i in 0..3 {
            if g2[i].abs() < floor {
                continue;
            }
            checked += 1;
            let ratio = g1[i] / g2[i];
            assert!(
                (1.6..2.4).contains(&ratio),
                "{v:?} component {i}: gaps {} and {}",
                g1[i],
                g2[i]
            );
        }
    }
    assert!(checked >= 10, "only {checked} gaps above round-off");
}

/// The case-1 baseline at μ = 0.3: speed stability M_u > 0, pitch damping
/// M_q < 0, heave damping Z_w < 0, and the paper's premise that the hingeless
/// rotor's phugoid is unstable (ζ_P > 0). Z_w also against the rigid-blade,
/// uniform-inflow estimate (Padfield, Helicopter Flight Dynamics, ch. 4, forward flight):
/// Z_w = −(ρΩRA/m)·2aσμ/(8μ + aσ), plus the tail's −½ρV S_t a_t/m; the elastic
/// blade and the coupled inflow should not move it by more than 20 %.
#[test]
fn baseline_has_the_physical_signs_and_an_unstable_phugoid() {
    let spec = common::study("case1-soft-inplane.toml");
    let e = rotor_physics::recipe::evaluate(&spec, &BTreeMap::new()).unwrap();
    let d = Diagnostics::of(&e).unwrap();
    let si = &d.flight.derivatives;
    assert!(si.m_u > 0.0, "M_u = {}", si.m_u);
    assert!(si.m_q < 0.0, "M_q = {}", si.m_q);
    assert!(si.z_w < 0.0, "Z_w = {}", si.z_w);
    let phugoid = d.flight.modes.phugoid;
    assert!(phugoid.oscillatory, "{phugoid:?}");
    assert!(e.objective > 0.0, "ζ_P = {}", e.objective);
    assert_eq!(e.objective, phugoid.roots[0].re.max(phugoid.roots[1].re));

    let a = &spec.aircraft;
    let (mu, asig) = (
        spec.flight.as_ref().unwrap().advance_ratio,
        spec.rotor.lift_slope * spec.rotor.solidity_ratio(),
    );
    // ρ ΩR A / m = g / (C_W ΩR).
    let k = 9.80665 / (a.weight_coefficient * a.tip_speed_m_s);
    let rotor = -k * 2.0 * asig * mu / (8.0 * mu + asig);
    let tail = -k
        * 0.5
        * mu
        * a.tail
            .lift_capability(spec.rotor.solidity_ratio(), spec.rotor.lift_slope)
        * asig;
    let expected = rotor + tail;
    println!("Z_w = {} 1/s, Padfield estimate {expected}", si.z_w);
    assert!(
        (si.z_w / expected - 1.0).abs() < 0.2,
        "Z_w {} vs {expected}",
        si.z_w
    );
}

/// Hover (μ = 0): the same signs (`docs/physics.md` §8.1), and Z_w against the
/// rigid-blade momentum-theory value −(ρΩRA/m)·2aσλ0/(16λ0 + aσ), λ0 = √(C_T/2) (no
/// tail or fuselage contribution at zero speed), within 1 %: the formula is derived,
/// and what our model adds to it (profile drag's vertical component c_d0/a = 0.16 %,
/// the exact inflow angle, coning, elastic couplings) is estimated, in
/// `tests/bo105_hover.rs` (`closed_form_heave_damping`).
#[test]
fn hover_has_the_physical_signs() {
    let mut spec = common::study("case1-soft-inplane.toml");
    spec.flight.as_mut().unwrap().advance_ratio = 0.0;
    spec.validate().unwrap();
    let e = rotor_physics::recipe::evaluate(&spec, &BTreeMap::new()).unwrap();
    let d = Diagnostics::of(&e).unwrap();
    let si = &d.flight.derivatives;
    assert!(si.m_u > 0.0, "M_u = {}", si.m_u);
    assert!(si.m_q < 0.0, "M_q = {}", si.m_q);
    assert!(si.z_w < 0.0, "Z_w = {}", si.z_w);
    // The closed form's blade does not twist; at 3.2/rev ours does under the heave
    // (the coned section's pitch-rate couple, the bending–torsion terms), so the
    // comparison uses a torsionally stiff copy (10/rev), as `tests/bo105_hover.rs`.
    if let rotor_api::study::SectionProperties::Tuned(t) = &mut spec.rotor.sections {
        t.torsion_frequency = 10.0;
    }
    let e = rotor_physics::recipe::evaluate(&spec, &BTreeMap::new()).unwrap();
    let d = Diagnostics::of(&e).unwrap();
    let si = &d.flight.derivatives;
    let a = &spec.aircraft;
    let asig = spec.rotor.lift_slope * spec.rotor.solidity_ratio();
    let lambda0 = (d.trim.thrust_coefficient / 2.0).sqrt();
    let k = 9.80665 / (a.weight_coefficient * a.tip_speed_m_s);
    let expected = -k * 2.0 * asig * lambda0 / (16.0 * lambda0 + asig);
    println!(
        "hover: Z_w = {} 1/s (estimate {expected}), M_u = {}, M_q = {}, modes {:?}",
        si.z_w, si.m_u, si.m_q, d.flight.modes
    );
    assert!(
        (si.z_w / expected - 1.0).abs() < 0.01,
        "Z_w {} vs {expected}",
        si.z_w
    );
}
