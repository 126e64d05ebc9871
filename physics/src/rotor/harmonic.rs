//! Periodic response by harmonic balance (`docs/physics.md` §4.1): each modal
//! coordinate is a truncated Fourier series
//! q_k(ψ) = q_k0 + Σₙ (q_knc cos nψ + q_kns sin nψ), and the residual is projected
//! on the same harmonics (global Galerkin in time) by the trapezoidal rule on
//! `azimuth_points` equally spaced azimuths, which is exact for every product
//! harmonic below `azimuth_points` and so avoids aliasing when it is large enough.
//!
//! The Jacobian of the balance is assembled from the per-azimuth linearization
//! (K_j, C_j, M_j and the parameter derivatives), not by differencing the balance;
//! that linearization takes the elastic tangent and the mass matrix analytically
//! and differences the rest ([`LinearizeMethod::Hybrid`]; [`balance_using`] can
//! select the fully differenced reference).

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::error::RotorError;
use super::model::RotorModel;
use super::newton;
use super::params::Numerics;
use super::residual::{
    Conditions, LinearizeMethod, LinearizeOptions, N_PARAMS, evaluate_into_many, linearize_many,
    output_len,
};

/// Fourier coefficients of the modal coordinates. Layout: coefficient index c
/// (0 = mean, 2n−1 = cos nψ, 2n = sin nψ) major, mode minor: `coefficients[c·N + k]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicState {
    pub n_modes: usize,
    pub harmonics: usize,
    pub coefficients: Vec<f64>,
}

impl PeriodicState {
    pub fn zeros(n_modes: usize, harmonics: usize) -> Self {
        Self {
            n_modes,
            harmonics,
            coefficients: vec![0.0; n_modes * (2 * harmonics + 1)],
        }
    }

    /// Number of Fourier coefficients per mode, 2H + 1.
    pub fn n_coef(&self) -> usize {
        2 * self.harmonics + 1
    }

    /// q, q̇, q̈ at azimuth ψ.
    pub fn at(&self, psi: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.n_modes;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for c in 0..self.n_coef() {
            let (b, db, ddb) = basis_function(c, psi);
            for k in 0..n {
                let x = self.coefficients[c * n + k];
                q[k] += b * x;
                qd[k] += db * x;
                qdd[k] += ddb * x;
            }
        }
        (q, qd, qdd)
    }

    /// The same motion with `harmonics` harmonics (truncated or zero-padded).
    pub fn resized(&self, harmonics: usize) -> Self {
        let mut s = Self::zeros(self.n_modes, harmonics);
        let m = self.coefficients.len().min(s.coefficients.len());
        s.coefficients[..m].copy_from_slice(&self.coefficients[..m]);
        s
    }

    /// (mean, cos, sin) amplitudes of harmonic n of mode k.
    pub fn harmonic(&self, k: usize, n: usize) -> (f64, f64) {
        if n == 0 {
            (self.coefficients[k], 0.0)
        } else {
            let c = &self.coefficients;
            (
                c[(2 * n - 1) * self.n_modes + k],
                c[2 * n * self.n_modes + k],
            )
        }
    }

    /// Name of unknown i, for error reports.
    pub fn name(&self, i: usize) -> String {
        let (c, k) = (i / self.n_modes, i % self.n_modes);
        match c {
            0 => format!("mode {} mean", k + 1),
            c if c % 2 == 1 => format!("mode {} cos {}ψ", k + 1, c.div_ceil(2)),
            c => format!("mode {} sin {}ψ", k + 1, c / 2),
        }
    }
}

/// Fourier basis function c and its first two ψ-derivatives.
pub fn basis_function(c: usize, psi: f64) -> (f64, f64, f64) {
    if c == 0 {
        return (1.0, 0.0, 0.0);
    }
    let n = c.div_ceil(2) as f64;
    let (s, co) = (n * psi).sin_cos();
    if c % 2 == 1 {
        (co, -n * s, -n * n * co)
    } else {
        (s, n * co, -n * n * s)
    }
}

/// Galerkin weight of coefficient c on the uniform azimuth grid.
fn weight(c: usize, points: usize) -> f64 {
    if c == 0 {
        1.0 / points as f64
    } else {
        2.0 / points as f64
    }
}

/// Azimuth j of the uniform grid of `points`.
pub fn azimuth(j: usize, points: usize) -> f64 {
    2.0 * PI * j as f64 / points as f64
}

/// The harmonic balance at one state: the projected residual, the mean hub loads
/// of one blade over the revolution, and (optionally) their derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Balance {
    /// Projected residual E (N·(2H+1)).
    pub residual: DVector<f64>,
    /// Mean per-blade hub force (0..3) and moment (3..6) in H axes, blade units.
    pub mean_loads: [f64; 6],
    /// ∂E/∂x.
    pub d_residual_dx: DMatrix<f64>,
    /// ∂E/∂p (conditions parameters, N_PARAMS columns).
    pub d_residual_dp: DMatrix<f64>,
    /// ∂(mean loads)/∂x (6 rows).
    pub d_loads_dx: DMatrix<f64>,
    /// ∂(mean loads)/∂p.
    pub d_loads_dp: DMatrix<f64>,
}

/// Evaluates the balance; with `jacobian` false only `residual` and `mean_loads`
/// are filled (the derivative matrices are empty). `parameters` selects the
/// condition parameters whose derivative columns are needed.
pub fn balance(
    model: &RotorModel,
    state: &PeriodicState,
    cond: &Conditions,
    numerics: &Numerics,
    jacobian: bool,
) -> Balance {
    balance_with(model, state, cond, numerics, jacobian, [true; N_PARAMS])
}

/// [`balance`] differentiating only the selected condition parameters.
pub fn balance_with(
    model: &RotorModel,
    state: &PeriodicState,
    cond: &Conditions,
    numerics: &Numerics,
    jacobian: bool,
    parameters: [bool; N_PARAMS],
) -> Balance {
    balance_using(
        model,
        state,
        cond,
        numerics,
        jacobian,
        parameters,
        LinearizeMethod::default(),
    )
}

/// [`balance_with`] with the per-azimuth linearization by the given method.
pub fn balance_using(
    model: &RotorModel,
    state: &PeriodicState,
    cond: &Conditions,
    numerics: &Numerics,
    jacobian: bool,
    parameters: [bool; N_PARAMS],
    method: LinearizeMethod,
) -> Balance {
    if jacobian {
        let conds = std::slice::from_ref(cond);
        let mut one = balance_many(model, state, conds, numerics, parameters, method);
        return one.pop().expect("one balance per condition");
    }
    let n = model.n_modes();
    let nc = state.n_coef();
    let np = numerics.azimuth_points.max(2 * state.harmonics + 1);
    let mut acc = Accumulated::new(n * nc);
    // Every azimuth's outputs, several in one pass of the loads, then added in
    // azimuth order.
    let psis: Vec<f64> = (0..np).map(|j| azimuth(j, np)).collect();
    let at: Vec<_> = psis.iter().map(|&psi| state.at(psi)).collect();
    let states: Vec<[&[f64]; 3]> = at.iter().map(|(q, qd, qdd)| [&q[..], qd, qdd]).collect();
    let mut outs = vec![vec![0.0; output_len(n)]; np];
    evaluate_into_many(model, &states, &psis, cond, &mut outs);
    let mut bf = vec![(0.0, 0.0, 0.0); nc];
    for (psi, out) in psis.iter().zip(&outs) {
        for (c, b) in bf.iter_mut().enumerate() {
            *b = basis_function(c, *psi);
        }
        acc.add_outputs(out, n, &bf, np);
    }
    Balance {
        residual: acc.residual,
        mean_loads: acc.loads,
        d_residual_dx: DMatrix::zeros(0, 0),
        d_residual_dp: DMatrix::zeros(0, 0),
        d_loads_dx: DMatrix::zeros(0, 0),
        d_loads_dp: DMatrix::zeros(0, 0),
    }
}

/// The balance with its derivatives ([`balance_using`] with `jacobian` true) at
/// each of `conds` and the same state, each bit for bit what [`balance_using`]
/// gives at that condition alone; the per-azimuth state and linearization work
/// that does not depend on the condition is done once ([`linearize_many`]).
pub fn balance_many(
    model: &RotorModel,
    state: &PeriodicState,
    conds: &[Conditions],
    numerics: &Numerics,
    parameters: [bool; N_PARAMS],
    method: LinearizeMethod,
) -> Vec<Balance> {
    let options = LinearizeOptions {
        step: numerics.fd_step,
        central: numerics.central_differences,
        parameters,
    };
    let n = model.n_modes();
    let nc = state.n_coef();
    let nx = n * nc;
    let np = numerics.azimuth_points.max(2 * state.harmonics + 1);
    let mut acc: Vec<(Accumulated, [DMatrix<f64>; 4])> = conds
        .iter()
        .map(|_| {
            let d = [
                DMatrix::zeros(nx, nx),
                DMatrix::zeros(nx, N_PARAMS),
                DMatrix::zeros(6, nx),
                DMatrix::zeros(6, N_PARAMS),
            ];
            (Accumulated::new(nx), d)
        })
        .collect();
    let mut bf = vec![(0.0, 0.0, 0.0); nc];
    // d(output row)/dx at one azimuth, every entry rewritten at each azimuth.
    let mut dout_dx = DMatrix::zeros(n + 6, nx);
    for j in 0..np {
        let psi = azimuth(j, np);
        let (q, qd, qdd) = state.at(psi);
        for (c, b) in bf.iter_mut().enumerate() {
            *b = basis_function(c, psi);
        }
        let lins = linearize_many(model, &q, &qd, &qdd, psi, conds, &options, method);
        for (lin, (sums, [ex, ep, lx, lp])) in lins.iter().zip(&mut acc) {
            let (outputs, jac) = (lin.outputs.as_slice(), &lin.jacobian);
            sums.add_outputs(outputs, n, &bf, np);
            // d(output row)/dx_{c',l} = J_q b + J_q̇ b' + J_q̈ b'' (whole blocks
            // at a time, without per-entry index checks).
            let (jq, jqd, jqdd) = (jac.columns(0, n), jac.columns(n, n), jac.columns(2 * n, n));
            for (cp, &(b, db, ddb)) in bf.iter().enumerate() {
                let mut block = dout_dx.columns_mut(cp * n, n);
                block.zip_zip_apply(&jq, &jqd, |o, a, d| *o = a * b + d * db);
                block.zip_apply(&jqdd, |o, a| *o += a * ddb);
            }
            let jp = jac.columns(3 * n, N_PARAMS);
            for (c, &(b, _, _)) in bf.iter().enumerate() {
                let wb = weight(c, np) * b;
                ex.rows_mut(c * n, n)
                    .zip_apply(&dout_dx.rows(0, n), |o, a| *o += wb * a);
                ep.rows_mut(c * n, n)
                    .zip_apply(&jp.rows(0, n), |o, a| *o += wb * a);
            }
            let w = 1.0 / np as f64;
            lx.zip_apply(&dout_dx.rows(n, 6), |o, a| *o += w * a);
            lp.zip_apply(&jp.rows(n, 6), |o, a| *o += w * a);
        }
    }
    acc.into_iter()
        .map(|(sums, [ex, ep, lx, lp])| Balance {
            residual: sums.residual,
            mean_loads: sums.loads,
            d_residual_dx: ex,
            d_residual_dp: ep,
            d_loads_dx: lx,
            d_loads_dp: lp,
        })
        .collect()
}

/// The projected residual and the mean hub loads, summed over the azimuths.
struct Accumulated {
    residual: DVector<f64>,
    loads: [f64; 6],
}

impl Accumulated {
    fn new(nx: usize) -> Self {
        Self {
            residual: DVector::zeros(nx),
            loads: [0.0; 6],
        }
    }

    /// Adds one azimuth's outputs (N residuals, hub force, hub moment).
    fn add_outputs(&mut self, outputs: &[f64], n: usize, bf: &[(f64, f64, f64)], np: usize) {
        for (c, b) in bf.iter().enumerate() {
            let wb = weight(c, np) * b.0;
            let rows = self.residual.rows_mut(c * n, n);
            for (r, o) in rows.into_iter().zip(&outputs[..n]) {
                *r += wb * o;
            }
        }
        for i in 0..6 {
            self.loads[i] += outputs[n + i] / np as f64;
        }
    }
}

/// A converged periodic response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicResponse {
    pub state: PeriodicState,
    pub iterations: usize,
    pub residual_norm: f64,
}

/// Periodic response with the conditions (controls, hub motion, inflow) held.
pub fn periodic_response(
    model: &RotorModel,
    cond: &Conditions,
    numerics: &Numerics,
    guess: Option<&PeriodicState>,
) -> Result<PeriodicResponse, RotorError> {
    let n = model.n_modes();
    let start = guess
        .map(|g| g.resized(numerics.harmonics))
        .unwrap_or_else(|| PeriodicState::zeros(n, numerics.harmonics));
    let template = start.clone();
    let to_state = |x: &DVector<f64>| PeriodicState {
        coefficients: x.as_slice().to_vec(),
        ..template.clone()
    };
    let r = newton::solve(
        "periodic response",
        DVector::from_vec(start.coefficients.clone()),
        numerics.tolerance,
        numerics.max_iterations,
        |x| {
            let b = balance_with(model, &to_state(x), cond, numerics, true, [false; N_PARAMS]);
            (b.residual, b.d_residual_dx)
        },
        |x| balance(model, &to_state(x), cond, numerics, false).residual,
        |i| template.name(i),
    )?;
    Ok(PeriodicResponse {
        state: to_state(&r.x),
        iterations: r.iterations,
        residual_norm: r.residual_norm,
    })
}
