//! The trim problem's equations at a point of its unknowns: the harmonic
//! balance (`harmonic.rs`) and the aircraft equations, and their Jacobian by the
//! chain rule through the per-azimuth linearization, the kinematics and the
//! airframe ([`Problem::evaluate`]); several problems at one point together, their
//! balances formed in one pass ([`Problem::evaluate_many`], the perturbation
//! re-solves' first Jacobians).

use nalgebra::{DMatrix, DVector};

use super::super::harmonic::{Balance, PeriodicState, balance_many, balance_using};
use super::super::residual::{Conditions, N_PARAMS};
use super::{Free, Problem, free_rows};

/// A point of a [`Problem`]'s unknowns, unpacked ([`Problem::point`]).
struct Point {
    state: PeriodicState,
    scalars: [f64; 5],
    cond: Conditions,
    /// d(conditions)/d(scalars) (N_PARAMS × 5), zero without a Jacobian.
    dp: DMatrix<f64>,
    /// The condition parameters whose derivative columns the Jacobian needs.
    needed: [bool; N_PARAMS],
}

/// A Newton start's residual, Jacobian and mean hub loads, formed beforehand
/// ([`Problem::evaluate_many`]).
pub(in crate::rotor) type First = (DVector<f64>, DMatrix<f64>, [f64; 6]);

impl Problem<'_> {
    #[cfg(test)]
    pub(super) fn residual(
        &self,
        y: &DVector<f64>,
        base: &[f64; 5],
        free: &Free,
        jac: bool,
    ) -> (DVector<f64>, DMatrix<f64>) {
        let (r, j, _) = self.evaluate(y, base, free, jac);
        (r, j)
    }

    /// [`residual`](Self::residual) and the mean per-blade hub loads it came from.
    pub(super) fn evaluate(
        &self,
        y: &DVector<f64>,
        base: &[f64; 5],
        free: &Free,
        jac: bool,
    ) -> (DVector<f64>, DMatrix<f64>, [f64; 6]) {
        let at = self.point(y, base, free, jac);
        let b = balance_using(
            self.model,
            &at.state,
            &at.cond,
            self.numerics,
            jac,
            at.needed,
            self.method,
        );
        self.equations(&at, &b, free, jac)
    }

    /// [`evaluate`](Self::evaluate) with the Jacobian for each of `problems` at the
    /// same point, bit for bit each problem's own, the balances formed together
    /// ([`balance_many`]). Problems that differentiate different condition
    /// parameters are balanced apart.
    pub(in crate::rotor) fn evaluate_many(
        problems: &[Problem],
        y: &DVector<f64>,
        base: &[f64; 5],
        free: &Free,
    ) -> Vec<(DVector<f64>, DMatrix<f64>, [f64; 6])> {
        let points: Vec<Point> = problems
            .iter()
            .map(|p| p.point(y, base, free, true))
            .collect();
        let Some(first) = problems.first() else {
            return Vec::new();
        };
        let shared = points
            .iter()
            .all(|p| p.needed == points[0].needed && p.state == points[0].state)
            && problems.iter().all(|p| {
                p.method == first.method
                    && std::ptr::eq(p.numerics, first.numerics)
                    && std::ptr::eq(p.model, first.model)
            });
        let balances = if shared {
            let conds: Vec<Conditions> = points.iter().map(|p| p.cond).collect();
            balance_many(
                first.model,
                &points[0].state,
                &conds,
                first.numerics,
                points[0].needed,
                first.method,
            )
        } else {
            problems
                .iter()
                .zip(&points)
                .map(|(pr, at)| {
                    balance_using(
                        pr.model,
                        &at.state,
                        &at.cond,
                        pr.numerics,
                        true,
                        at.needed,
                        pr.method,
                    )
                })
                .collect()
        };
        problems
            .iter()
            .zip(&points)
            .zip(&balances)
            .map(|((pr, at), b)| pr.equations(at, b, free, true))
            .collect()
    }

    /// The response, scalars and conditions at the unknowns `y`, and (with `jac`)
    /// d(conditions)/d(scalars).
    fn point(&self, y: &DVector<f64>, base: &[f64; 5], free: &Free, jac: bool) -> Point {
        let (st, s) = self.split(y, base, free);
        let cond = self.conditions(&s);
        // d(conditions)/d(scalars) by differences of the cheap kinematics.
        let mut dp = DMatrix::zeros(N_PARAMS, 5);
        if jac {
            for i in (0..5).filter(|&i| free[i]) {
                let h = 1e-7;
                let (mut sp, mut sm) = (s, s);
                sp[i] += h;
                sm[i] -= h;
                let (pp, pm) = (
                    self.conditions(&sp).to_array(),
                    self.conditions(&sm).to_array(),
                );
                for k in 0..N_PARAMS {
                    dp[(k, i)] = (pp[k] - pm[k]) / (2.0 * h);
                }
            }
        }
        let needed: [bool; N_PARAMS] = std::array::from_fn(|k| dp.row(k).iter().any(|d| *d != 0.0));
        Point {
            state: st,
            scalars: s,
            cond,
            dp,
            needed,
        }
    }

    /// The residual (and Jacobian) of the response and aircraft equations from the
    /// balance at `at`, and the mean hub loads.
    fn equations(
        &self,
        at: &Point,
        b: &Balance,
        free: &Free,
        jac: bool,
    ) -> (DVector<f64>, DMatrix<f64>, [f64; 6]) {
        let (st, s, dp) = (&at.state, at.scalars, &at.dp);
        let (_, eq) = self.aircraft(&b.mean_loads, &s);
        let nx = st.coefficients.len();
        let rows: Vec<usize> = (0..5).filter(|&i| free_rows(free)[i]).collect();
        let cols: Vec<usize> = (0..5).filter(|&i| free[i]).collect();
        let n = nx + cols.len();
        let mut r = DVector::zeros(n);
        r.rows_mut(0, nx).copy_from(&b.residual);
        for (k, &i) in rows.iter().enumerate() {
            r[nx + k] = eq[i];
        }
        if !jac {
            return (r, DMatrix::zeros(0, 0), b.mean_loads);
        }
        // The direct dependence of the aircraft equations on the scalars.
        let mut deq = DMatrix::zeros(5, 5);
        for i in (0..5).filter(|&i| free[i]) {
            let h = 1e-7;
            let (mut sp, mut sm) = (s, s);
            sp[i] += h;
            sm[i] -= h;
            let (_, ep) = self.aircraft(&b.mean_loads, &sp);
            let (_, em) = self.aircraft(&b.mean_loads, &sm);
            for k in 0..5 {
                deq[(k, i)] = (ep[k] - em[k]) / (2.0 * h);
            }
        }
        let smap = self.loads_map();
        let de_ds = &b.d_residual_dp * dp;
        let dl_ds = &b.d_loads_dp * dp;
        let deq_dx = &smap * &b.d_loads_dx;
        let deq_ds = &smap * dl_ds + deq;
        let mut j = DMatrix::zeros(n, n);
        j.view_mut((0, 0), (nx, nx)).copy_from(&b.d_residual_dx);
        for (c, &i) in cols.iter().enumerate() {
            j.view_mut((0, nx + c), (nx, 1)).copy_from(&de_ds.column(i));
        }
        for (k, &row) in rows.iter().enumerate() {
            for col in 0..nx {
                j[(nx + k, col)] = deq_dx[(row, col)];
            }
            for (c, &i) in cols.iter().enumerate() {
                j[(nx + k, nx + c)] = deq_ds[(row, i)];
            }
        }
        (r, j, b.mean_loads)
    }
}
