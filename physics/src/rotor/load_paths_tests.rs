//! The two root-load paths (force summation and modal curvature, [`loads`](super::loads))
//! as finite-element modes are added, on the baseline blades of the three studies'
//! kinds (20 elements, μ = 0.3).
//!
//! Why the curvature path converges slowly: the root moment of a truncated modal
//! series is the Galerkin solution's, and for a cantilever its influence function
//! (the moment at the root of a unit load at r) is the modal series of a step at
//! r = 0 (for torsion Σ 2 sin(a_n r)/a_n, a_n = (2n − 1)π/2), which misses a
//! load within ~1/a_N of the root. Torsion converges last: besides the airloads
//! and the propeller moment it carries the Hodges–Dowell bending–torsion moment
//! (EI_z − EI_y)[(w''² − v''²) sc + v''w''(c² − s²)], a distributed torque as
//! concentrated at the root as the curvatures are. Force summation integrates
//! the loads directly and settles with few modes. What the truncation allows is
//! measured here, not assumed: the difference must fall with every step
//! 6 → 10 → 20 → 40 modes, to a few per cent at 40, while force summation moves
//! less than 0.1 % from 20 to 40 (0.3 % on the stiff in-plane blade).
//!
//! With the complete basis of a 10-element mesh (all 60 modes) the remaining
//! difference on the stiff in-plane blade is the mesh's own (the FE root moment
//! of cubic-Hermite bending and quadratic twist): flap 0.8 %, lag 1.9 %, torsion
//! 3.6 % (measured, not asserted: 60-mode trims are slow for a unit test).

use super::{AircraftParams, Numerics};
use crate::blade::ModesOptions;

const MODES: [usize; 4] = [6, 10, 20, 40];

/// Peak-to-peak root loads of both paths, `[flap, flap_modal, lag, lag_modal,
/// torsion, torsion_modal]`, of the FE blade with `n_modes` modes on 20 elements
/// tuned to 1.12 / `lag` / 3.2 per rev with uniform offsets x_I, x_A (by R), and
/// the p-p of the unrotated lag curvature moment EI_lag·v''(0).
fn paths_with_modes(n_modes: usize, lag: f64, x_i: f64, x_a: f64) -> ([f64; 6], f64) {
    let ac = AircraftParams::baseline();
    let opts = ModesOptions {
        n_modes,
        n_elements: 20,
        ..ModesOptions::default()
    };
    let model = super::fe_tests::fe_model_with(lag, x_i, x_a, &opts);
    let n = Numerics::default();
    let t = super::trim::trim(&model, &ac, &n, None).unwrap();
    let s = &t.state;
    let cond = super::residual::Conditions {
        controls: s.controls,
        hub: super::airframe::hub_motion(
            &ac,
            &super::airframe::BodyMotion::level(ac.advance_ratio, s.pitch_attitude),
        ),
        inflow: s.inflow,
    };
    let l = super::loads::root_loads(&model, &s.response, &cond, n.history_points);
    let ei_lag = model.blade.at(0.0).ei_lag;
    let shapes: Vec<_> = (0..n_modes).map(|k| model.basis.shape(k, 0.0)).collect();
    let unrotated: Vec<f64> = l
        .azimuth
        .iter()
        .map(|&psi| {
            let (q, _, _) = s.response.at(psi);
            ei_lag * (0..n_modes).map(|k| q[k] * shapes[k].d2v).sum::<f64>()
        })
        .collect();
    let p = &l.peak_to_peak;
    (
        [
            p.flap_bending,
            p.flap_bending_modal,
            p.lag_bending,
            p.lag_bending_modal,
            p.torsion,
            p.torsion_modal,
        ],
        super::loads::peak_to_peak(&unrotated),
    )
}

/// Relative difference of the curvature path from force summation of path `i`
/// (0 flap, 1 lag, 2 torsion).
fn difference(r: &[f64; 6], i: usize) -> f64 {
    (r[2 * i] - r[2 * i + 1]).abs() / r[2 * i]
}

/// The runs over [`MODES`], printed.
fn runs(lag: f64, x_i: f64, x_a: f64) -> Vec<([f64; 6], f64)> {
    let runs: Vec<_> = MODES
        .iter()
        .map(|&nm| paths_with_modes(nm, lag, x_i, x_a))
        .collect();
    for (nm, (r, _)) in MODES.iter().zip(&runs) {
        eprintln!(
            "{nm} modes: flap {:.5e}/{:.5e} ({:.4}), lag {:.5e}/{:.5e} ({:.4}), torsion {:.5e}/{:.5e} ({:.4})",
            r[0],
            r[1],
            difference(r, 0),
            r[2],
            r[3],
            difference(r, 1),
            r[4],
            r[5],
            difference(r, 2)
        );
    }
    runs
}

/// Asserts, for each path in `monotone`, that the difference falls with every
/// step of [`MODES`]; for every path, that it ends below `bound[i]` at 40 modes;
/// and that force summation moves less than `settle_bound` from 20 to 40 modes.
fn assert_converge(
    runs: &[([f64; 6], f64)],
    monotone: &[usize],
    bound: [f64; 3],
    settle_bound: f64,
) {
    for &i in monotone {
        for k in 1..runs.len() {
            assert!(
                difference(&runs[k].0, i) < difference(&runs[k - 1].0, i),
                "path {i}: the difference grows from {} to {} modes",
                MODES[k - 1],
                MODES[k]
            );
        }
    }
    let (last, before) = (&runs[3].0, &runs[2].0);
    for i in 0..3 {
        assert!(difference(last, i) < bound[i], "path {i} at 40 modes");
        let settle = (last[2 * i] - before[2 * i]).abs() / last[2 * i];
        assert!(
            settle < settle_bound,
            "force summation {i} moves {settle:.2e}"
        );
    }
}

/// Soft in-plane baseline (case 1; zero offsets, θ₀ ≈ 9°). Measured (6, 10, 20,
/// 40 modes), curvature path vs force summation: flap 9.2, 7.6, 3.6, 1.9 %; lag
/// 16.3, 9.4, 4.3, 1.4 %; torsion 50, 43, 20, 3.9 %; force summation moves
/// 0.01 / 0.02 / 0.04 % from 20 to 40. The lag moment by the unrotated
/// EI_lag·v''(0) moves *away* (to > 15 %): the curvature path must use the same
/// pitched stiffness as the residual, M = K(θ)·κ.
#[test]
fn soft_in_plane_root_load_paths_converge_with_modes() {
    let runs = runs(0.73, 0.0, 0.0);
    assert_converge(&runs, &[0, 1, 2], [0.025, 0.02, 0.05], 1e-3);
    let unrotated: Vec<f64> = runs.iter().map(|(r, u)| (r[2] - u).abs() / r[2]).collect();
    eprintln!("unrotated lag curvature moment vs force summation: {unrotated:.3?}");
    assert!(unrotated[3] > unrotated[0] && unrotated[3] > 0.15);
}

/// With offsets (x_I = 0.09c, x_A = −0.055c, θ₀ ≈ 18°, a strongly coupled
/// blade). Measured (6, 10, 20, 40 modes): flap 26.7, 20.2, 8.9, 3.7 %; lag 11.6,
/// 7.7, 2.6, 0.6 %; torsion 53, 20, 5.5, 1.5 %.
#[test]
fn offset_blade_root_load_paths_converge_with_modes() {
    let runs = runs(0.73, 0.005, -0.003);
    assert_converge(&runs, &[0, 1, 2], [0.045, 0.01, 0.025], 1e-3);
}

/// Stiff in-plane baseline (case 2, lag 1.43/rev). Measured (6, 10, 20, 40
/// modes): flap 19.3, 13.8, 5.8, 2.2 %; torsion 65, 30, 14, 2.7 %; lag 3.5, 0.4,
/// 2.7, 2.6 % — not monotone, and at the mesh's own limit (1.9 % with the
/// complete 10-element basis, see the module doc), so only bounded. Force
/// summation itself moves 0.31 % in flap from 20 to 40 modes (0.05 % more to
/// 60 on 40 elements): on this blade the higher flap–lag modes still change the
/// response, not only its root moment.
#[test]
fn stiff_in_plane_root_load_paths_converge_with_modes() {
    let runs = runs(1.43, 0.0, 0.0);
    assert_converge(&runs, &[0, 2], [0.03, 0.035, 0.04], 5e-3);
}
