//! Damped Newton iteration shared by the periodic response, the trim and the
//! perturbation re-solves.

use nalgebra::{DMatrix, DVector};

use super::error::RotorError;

/// Outcome of a converged Newton solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonResult {
    pub x: DVector<f64>,
    pub iterations: usize,
    /// Max-norm of the residual at `x`.
    pub residual_norm: f64,
}

/// Solves F(x) = 0. `full(x)` returns F and its Jacobian; `value(x)` only F (used
/// by the backtracking line search). `names(i)` names unknown i for the error.
///
/// The Jacobian is kept while it contracts the residual by at least 10 per step
/// (a chord iteration: a re-solve near a known solution needs one Jacobian) and
/// refreshed otherwise, or when a step with a kept Jacobian fails to descend.
pub fn solve(
    what: &str,
    x0: DVector<f64>,
    tolerance: f64,
    max_iterations: usize,
    full: impl FnMut(&DVector<f64>) -> (DVector<f64>, DMatrix<f64>),
    value: impl FnMut(&DVector<f64>) -> DVector<f64>,
    names: impl Fn(usize) -> String,
) -> Result<NewtonResult, RotorError> {
    solve_from(
        what,
        x0,
        None,
        tolerance,
        max_iterations,
        full,
        value,
        names,
    )
}

/// [`solve`] given F and its Jacobian at `x0` (`first`, formed beforehand, e.g.
/// together with other solves' at the same point), the same iterations as
/// [`solve`] when `first` is `full(x0)`.
#[allow(clippy::too_many_arguments)]
pub fn solve_from(
    what: &str,
    x0: DVector<f64>,
    first: Option<(DVector<f64>, DMatrix<f64>)>,
    tolerance: f64,
    max_iterations: usize,
    mut full: impl FnMut(&DVector<f64>) -> (DVector<f64>, DMatrix<f64>),
    mut value: impl FnMut(&DVector<f64>) -> DVector<f64>,
    names: impl Fn(usize) -> String,
) -> Result<NewtonResult, RotorError> {
    let mut x = x0;
    let mut worst = (0usize, 0.0f64);
    let (mut r, jac) = first.unwrap_or_else(|| full(&x));
    let mut lu = jac.lu();
    let mut fresh = true;
    let mut norm = max_norm(&r);
    for it in 0..=max_iterations {
        if norm < tolerance {
            return Ok(NewtonResult {
                x,
                iterations: it,
                residual_norm: norm,
            });
        }
        if it == max_iterations || !norm.is_finite() {
            break;
        }
        let dx = lu.solve(&(-&r)).ok_or_else(|| RotorError::Singular {
            what: what.to_string(),
            iteration: it,
            residual_norm: norm,
        })?;
        worst = dx.iter().enumerate().fold(
            (0, 0.0),
            |w, (i, d)| if d.abs() > w.1 { (i, d.abs()) } else { w },
        );
        let mut alpha = 1.0;
        let (xn, rn, nn, descended) = loop {
            let xn = &x + &dx * alpha;
            let rn = value(&xn);
            let nn = max_norm(&rn);
            if nn < (1.0 - 1e-4 * alpha) * norm {
                break (xn, rn, nn, true);
            }
            if alpha < 1.0 / 32.0 {
                break (xn, rn, nn, false);
            }
            alpha *= 0.5;
        };
        if !descended && !fresh {
            let (r1, j1) = full(&x);
            r = r1;
            lu = j1.lu();
            fresh = true;
            continue;
        }
        let ratio = nn / norm;
        x = xn;
        norm = nn;
        if ratio > 0.1 && norm >= tolerance {
            let (r1, j1) = full(&x);
            r = r1;
            lu = j1.lu();
            fresh = true;
        } else {
            r = rn;
            fresh = false;
        }
    }
    Err(RotorError::NotConverged {
        what: what.to_string(),
        iterations: max_iterations,
        residual_norm: norm,
        worst_unknown: names(worst.0),
        worst_step: worst.1,
    })
}

/// Max-norm, NaN-propagating.
pub fn max_norm(r: &DVector<f64>) -> f64 {
    r.iter().fold(0.0, |m: f64, x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x.abs())
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonlinear_system_and_reports_failure() {
        let f = |x: &DVector<f64>| DVector::from_vec(vec![x[0] * x[0] - 2.0, x[0] * x[1] - 1.0]);
        let j = |x: &DVector<f64>| DMatrix::from_row_slice(2, 2, &[2.0 * x[0], 0.0, x[1], x[0]]);
        let r = solve(
            "test",
            DVector::from_vec(vec![1.0, 1.0]),
            1e-12,
            20,
            |x| (f(x), j(x)),
            f,
            |i| format!("x{i}"),
        )
        .unwrap();
        assert!((r.x[0] - 2f64.sqrt()).abs() < 1e-12);
        assert!((r.x[1] - 1.0 / 2f64.sqrt()).abs() < 1e-12);
        // x² + 1 = 0 has no real root.
        let g = |x: &DVector<f64>| DVector::from_vec(vec![x[0] * x[0] + 1.0]);
        let e = solve(
            "no root",
            DVector::from_vec(vec![0.5]),
            1e-12,
            8,
            |x| (g(x), DMatrix::from_element(1, 1, 2.0 * x[0])),
            g,
            |_| "x".into(),
        )
        .unwrap_err();
        match e {
            RotorError::NotConverged {
                iterations,
                residual_norm,
                worst_unknown,
                ..
            } => {
                assert_eq!(iterations, 8);
                assert!(residual_norm >= 1.0);
                assert_eq!(worst_unknown, "x");
            }
            RotorError::Singular { .. } => {}
            other => panic!("{other:?}"),
        }
    }
}
