//! The linearized modal equations about a periodic solution,
//! M(ψ) Δq̈ + C(ψ) Δq̇ + K(ψ) Δq = 0, and their first-order form ẋ = A(ψ) x with
//! x = (Δq, Δq̇) and A = [[0, I], [−M⁻¹K, −M⁻¹C]] (`docs/physics.md` §7; paper
//! Eq. 5 is the constraint on its characteristic exponents).
//!
//! M, C and K are the derivatives of the rotor's implicit residual
//! `R(q, q̇, q̈, ψ; conditions)` (the same function the periodic response and the
//! trim solve) at the periodic state, with the conditions (controls, hub motion,
//! inflow) held. They are taken here by differences of
//! [`crate::rotor::residual::evaluate_loads_into`] (the residual without its
//! elastic forces, whose tangent is added analytically:
//! [`crate::rotor::elastic::elastic_tangent`]) rather than through
//! [`crate::rotor::linearize`] for two reasons: the residual is affine in q̈
//! (inertia is linear in the accelerations, the quasi-steady aerodynamics does
//! not see them), so M comes from one-sided differences without truncation
//! error, 5N + 1 evaluations per azimuth instead of 6N + 1; and the steps are
//! scaled per mode (see [`modal_matrices`]), which the torsion columns need. A
//! test checks all three matrices against the rotor's `linearize`.
//!
//! A(ψ) is sampled at `azimuth_samples` equally spaced azimuths and kept as its
//! trigonometric interpolant (a Fourier series exact for every harmonic below
//! half the sample count), so the integrator can evaluate it anywhere for the cost
//! of a few matrix additions.

use std::f64::consts::PI;

use nalgebra::DMatrix;

use super::error::StabilityError;
use crate::rotor::RotorModel;
use crate::rotor::elastic::elastic_tangent;
use crate::rotor::harmonic::PeriodicState;
use crate::rotor::residual::{Conditions, evaluate_loads_into_many, output_len};

/// Mass M = ∂R/∂q̈, damping C = ∂R/∂q̇ and stiffness K = ∂R/∂q (N×N,
/// m0Ω²R³ per unit modal coordinate, time by 1/Ω) at one azimuth.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalMatrices {
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
}

impl ModalMatrices {
    /// A = [[0, I], [−M⁻¹K, −M⁻¹C]] (2N×2N, per rev).
    pub fn state_matrix(&self, psi: f64) -> Result<DMatrix<f64>, StabilityError> {
        let n = self.mass.nrows();
        let lu = self.mass.clone().lu();
        let mk = lu
            .solve(&self.stiffness)
            .ok_or(StabilityError::SingularMass { psi })?;
        let mc = lu
            .solve(&self.damping)
            .ok_or(StabilityError::SingularMass { psi })?;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mc[(i, j)];
            }
        }
        if a.iter().all(|x| x.is_finite()) {
            Ok(a)
        } else {
            Err(StabilityError::NonFinite(format!("A(ψ = {psi:.4})")))
        }
    }
}

/// M, C, K of the residual at (q, q̇, q̈, ψ) with the conditions held. `step` is
/// the difference step of C and K in physical terms: the step of modal
/// coordinate k is h_k = step·max(1, |x|)/s_k, with s_k ≥ 1 the mode's largest
/// nodal displacement, slope or twist per unit coordinate. Mass-normalized
/// modes differ widely in scale (a torsion coordinate is ~70 rad of twist per
/// unit, a flap coordinate ~2 of tip deflection), and the residual is as
/// nonlinear in the twist angle as in the flap slope, so a step uniform in the
/// coordinates would leave the torsion columns with 10⁴ times the truncation
/// error of the others.
#[allow(clippy::too_many_arguments)]
pub fn modal_matrices(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    step: f64,
) -> ModalMatrices {
    let n = model.n_modes();
    let m = output_len(n);
    let x: Vec<f64> = [q, qd, qdd].concat();
    let scales: Vec<f64> = model.basis.shapes.iter().map(mode_scale).collect();
    // Affine in q̈: a unit step is exact and keeps round-off at ε|R|.
    const MASS_STEP: f64 = 1.0;
    // The points evaluated: x, then x ± h_j e_j for the C and K columns, then
    // x + e_j for the M columns; all of them several in one pass of the loads
    // (`evaluate_loads_into_many`, bit for bit one at a time).
    let moved = |j: usize, to: f64| {
        let mut y = x.clone();
        y[j] = to;
        y
    };
    let mut points = vec![x.clone()];
    let mut steps = Vec::with_capacity(2 * n);
    for j in 0..2 * n {
        let xj = x[j];
        let h = step * xj.abs().max(1.0) / scales[j % n];
        steps.push(h);
        points.push(moved(j, xj + h));
        points.push(moved(j, xj - h));
    }
    for (j, xj) in x.iter().enumerate().skip(2 * n) {
        points.push(moved(j, xj + MASS_STEP));
    }
    let states: Vec<[&[f64]; 3]> = points.iter().map(|y| split3(y, n)).collect();
    let mut outs = vec![vec![0.0; m]; points.len()];
    evaluate_loads_into_many(model, &states, &vec![psi; points.len()], cond, &mut outs);
    let f0 = &outs[0];
    let mut mats = [
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    ];
    for (j, h) in steps.iter().enumerate() {
        let (block, col) = (j / n, j % n);
        let (fp, fm) = (&outs[1 + 2 * j], &outs[2 + 2 * j]);
        for i in 0..n {
            mats[block][(i, col)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    for col in 0..n {
        let fp = &outs[1 + 4 * n + col];
        for i in 0..n {
            mats[2][(i, col)] = (fp[i] - f0[i]) / MASS_STEP;
        }
    }
    let [mut stiffness, damping, mass] = mats;
    // The elastic forces depend on q and θ(ψ) only: their tangent analytically,
    // not by 2N + N + 1 more evaluations of the strain energy.
    stiffness += elastic_tangent(model, q, cond.controls.pitch(psi));
    ModalMatrices {
        mass,
        damping,
        stiffness,
    }
}

/// (q, q̇, q̈) of a stacked state of N coordinates each.
fn split3(x: &[f64], n: usize) -> [&[f64]; 3] {
    [&x[..n], &x[n..2 * n], &x[2 * n..]]
}

/// Largest nodal |v|, |w|, |v'|, |w'|, |φ| of a mode shape, at least 1.
fn mode_scale(shape: &crate::blade::basis::ModeShape) -> f64 {
    [
        &shape.v,
        &shape.w,
        &shape.dv,
        &shape.dw,
        &shape.phi,
        &shape.phi_mid,
    ]
    .iter()
    .flat_map(|f| f.iter())
    .fold(1.0f64, |m, x| m.max(x.abs()))
}

/// A periodic state matrix A(ψ) (2π-periodic, 2N×2N, per rev) held as the
/// trigonometric interpolant of equally spaced samples.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicSystem {
    /// N, the number of modal coordinates (the state has 2N entries).
    pub n_modes: usize,
    /// A(ψ_j) at ψ_j = 2πj/S, j = 0..S.
    pub samples: Vec<DMatrix<f64>>,
    /// Fourier coefficients: [A₀, A_1c, A_1s, A_2c, ...] up to the highest harmonic
    /// below S/2, then (S even) the Nyquist cosine term.
    coefficients: Vec<DMatrix<f64>>,
}

impl PeriodicSystem {
    /// From samples at ψ_j = 2πj/S: at least one, each 2N×2N and finite.
    pub fn from_samples(
        n_modes: usize,
        samples: Vec<DMatrix<f64>>,
    ) -> Result<Self, StabilityError> {
        let s = samples.len();
        let dim = 2 * n_modes;
        if s == 0 || n_modes == 0 {
            return Err(StabilityError::InvalidInput(format!(
                "a periodic system needs at least one mode and one sample (got {n_modes} modes, {s} samples)"
            )));
        }
        if let Some(j) = samples.iter().position(|a| a.shape() != (dim, dim)) {
            return Err(StabilityError::InvalidInput(format!(
                "sample {j} is {:?}, expected {dim}×{dim}",
                samples[j].shape()
            )));
        }
        if let Some(j) = samples
            .iter()
            .position(|a| !a.iter().all(|x| x.is_finite()))
        {
            return Err(StabilityError::NonFinite(format!(
                "A(ψ = {:.4})",
                azimuth(j, s)
            )));
        }
        let mut coefficients = vec![DMatrix::zeros(dim, dim)];
        for a in &samples {
            coefficients[0] += a / s as f64;
        }
        let highest = (s - 1) / 2;
        for h in 1..=highest {
            let (mut c, mut sn) = (DMatrix::zeros(dim, dim), DMatrix::zeros(dim, dim));
            for (j, a) in samples.iter().enumerate() {
                let (si, co) = (h as f64 * azimuth(j, s)).sin_cos();
                c += a * (2.0 * co / s as f64);
                sn += a * (2.0 * si / s as f64);
            }
            coefficients.push(c);
            coefficients.push(sn);
        }
        if s.is_multiple_of(2) && s > 0 {
            let mut c = DMatrix::zeros(dim, dim);
            for (j, a) in samples.iter().enumerate() {
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                c += a * (sign / s as f64);
            }
            coefficients.push(c);
        }
        Ok(Self {
            n_modes,
            samples,
            coefficients,
        })
    }

    /// Samples `azimuth_samples` values of a given A(ψ) (tests, hand-made systems).
    pub fn from_fn(
        n_modes: usize,
        azimuth_samples: usize,
        a: impl Fn(f64) -> DMatrix<f64>,
    ) -> Result<Self, StabilityError> {
        let samples = (0..azimuth_samples)
            .map(|j| a(azimuth(j, azimuth_samples)))
            .collect();
        Self::from_samples(n_modes, samples)
    }

    /// The linearization of the rotor about `state` with `cond` held, sampled at
    /// `azimuth_samples` azimuths with relative difference step `fd_step`.
    pub fn from_response(
        model: &RotorModel,
        state: &PeriodicState,
        cond: &Conditions,
        azimuth_samples: usize,
        fd_step: f64,
    ) -> Result<Self, StabilityError> {
        if state.n_modes != model.n_modes() {
            return Err(StabilityError::InvalidInput(format!(
                "periodic state has {} modes, the model {}",
                state.n_modes,
                model.n_modes()
            )));
        }
        if azimuth_samples == 0 {
            return Err(StabilityError::InvalidInput(
                "azimuth_samples must be at least 1".into(),
            ));
        }
        let mut samples = Vec::with_capacity(azimuth_samples);
        for j in 0..azimuth_samples {
            let psi = azimuth(j, azimuth_samples);
            let (q, qd, qdd) = state.at(psi);
            let mats = modal_matrices(model, &q, &qd, &qdd, psi, cond, fd_step);
            samples.push(mats.state_matrix(psi)?);
        }
        Self::from_samples(model.n_modes(), samples)
    }

    /// Size of the state, 2N.
    pub fn dim(&self) -> usize {
        2 * self.n_modes
    }

    /// A(ψ) from the Fourier series.
    pub fn state_matrix(&self, psi: f64) -> DMatrix<f64> {
        let mut a = self.coefficients[0].clone();
        let s = self.samples.len();
        let highest = (s - 1) / 2;
        // In place, entry by entry: the same products and sums as `a += &c * co`
        // without a temporary matrix per term.
        for h in 1..=highest {
            let (si, co) = (h as f64 * psi).sin_cos();
            a.zip_apply(&self.coefficients[2 * h - 1], |x, c| *x += c * co);
            a.zip_apply(&self.coefficients[2 * h], |x, c| *x += c * si);
        }
        if s.is_multiple_of(2) {
            let co = (0.5 * s as f64 * psi).cos();
            a.zip_apply(&self.coefficients[2 * highest + 1], |x, c| *x += c * co);
        }
        a
    }

    /// Ā, the period average of A(ψ) (the constant-coefficient system of hover).
    pub fn mean(&self) -> &DMatrix<f64> {
        &self.coefficients[0]
    }

    /// (1/2π)∮ tr A(ψ) dψ (per rev): by Liouville's formula, the sum of all 2N
    /// characteristic exponents' real parts.
    pub fn mean_trace(&self) -> f64 {
        self.mean().trace()
    }
}

/// Azimuth j of `points` equally spaced over one revolution (rad).
pub fn azimuth(j: usize, points: usize) -> f64 {
    2.0 * PI * j as f64 / points as f64
}
