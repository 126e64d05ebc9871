//! The trim Jacobian against differences of the whole trim residual.

use super::*;

/// The trim Jacobian (chain rule through the per-azimuth linearization, the
/// kinematics and the airframe) equals a central difference of the whole
/// trim residual.
#[test]
fn trim_jacobian_matches_differencing() {
    let model = crate::rotor::trim_tests::baseline_model();
    let ac = AircraftParams::baseline();
    let numerics = Numerics {
        harmonics: 2,
        azimuth_points: 12,
        central_differences: true,
        ..Numerics::default()
    };
    let mut start = initial_guess(&model, &ac, &numerics);
    for (i, c) in start.response.coefficients.iter_mut().enumerate() {
        *c = 0.01 * (i as f64 * 0.9).cos();
    }
    let p = Problem {
        model: &model,
        ac: &ac,
        numerics: &numerics,
        perturbation: Perturbation {
            q: 0.01,
            ..Perturbation::default()
        },
        template: start.response.clone(),
        method: LinearizeMethod::default(),
    };
    let base = scalars(&start);
    for free in [TRIM, INFLOW_ONLY] {
        let mut y: Vec<f64> = start.response.coefficients.clone();
        y.extend((0..5).filter(|&i| free[i]).map(|i| base[i]));
        let y = DVector::from_vec(y);
        let (_, j) = p.residual(&y, &base, &free, true);
        let h = 1e-6;
        for c in 0..y.len() {
            let (mut yp, mut ym) = (y.clone(), y.clone());
            yp[c] += h;
            ym[c] -= h;
            let d = (p.residual(&yp, &base, &free, false).0
                - p.residual(&ym, &base, &free, false).0)
                / (2.0 * h);
            let err = (d - j.column(c)).amax();
            assert!(err < 1e-7, "column {c}: {err:.2e}");
        }
    }
}
