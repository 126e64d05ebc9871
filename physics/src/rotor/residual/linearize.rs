//! The per-azimuth linearization of the residual and hub loads: M, C, K and the
//! parameter derivatives that the harmonic-balance Newton Jacobians are
//! assembled from ([`LinearizeMethod`]).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::super::elastic::{Curvatures, add_elastic_forces, deformation_at, elastic_tangent};
use super::super::model::RotorModel;
use super::loads_at::loads_from_sums_many;
use super::sums::ModalSums;
use super::{Conditions, N_PARAMS, evaluate_into, mass, output_len};

/// Derivatives of [`evaluate_into`]'s outputs (rows: N residuals, hub force,
/// hub moment) with respect to q, q̇, q̈ and the [`Conditions`] parameters
/// (columns: 3N + [`N_PARAMS`]) at one azimuth: inertia and air loads by
/// differences, the elastic forces analytically ([`LinearizeMethod`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// Outputs at the point of linearization.
    pub outputs: DVector<f64>,
    /// (N + 6) × (3N + N_PARAMS).
    pub jacobian: DMatrix<f64>,
    pub n_modes: usize,
}

impl Linearization {
    /// ∂R/∂q̈ (N×N): the mass matrix at this azimuth.
    pub fn mass(&self) -> DMatrix<f64> {
        let n = self.n_modes;
        self.jacobian.view((0, 2 * n), (n, n)).into_owned()
    }
    /// ∂R/∂q̇ (N×N).
    pub fn damping(&self) -> DMatrix<f64> {
        let n = self.n_modes;
        self.jacobian.view((0, n), (n, n)).into_owned()
    }
    /// ∂R/∂q (N×N).
    pub fn stiffness(&self) -> DMatrix<f64> {
        let n = self.n_modes;
        self.jacobian.view((0, 0), (n, n)).into_owned()
    }
    /// ∂R/∂p (N×N_PARAMS).
    pub fn parameters(&self) -> DMatrix<f64> {
        let n = self.n_modes;
        self.jacobian.view((0, 3 * n), (n, N_PARAMS)).into_owned()
    }
}

/// Options of [`linearize`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearizeOptions {
    /// Relative step: h = step·max(1, |x|).
    pub step: f64,
    /// Central (O(h²)) or forward (O(h), half the cost) differences. The residual
    /// is affine in q̈, so the mass matrix is exact either way up to round-off.
    pub central: bool,
    /// Which [`Conditions`] parameters to differentiate (the others' columns stay
    /// zero); the q, q̇, q̈ columns are always computed.
    pub parameters: [bool; N_PARAMS],
}

impl Default for LinearizeOptions {
    /// Central differences, step 1e-6, state columns only (M, C, K).
    fn default() -> Self {
        Self {
            step: 1e-6,
            central: true,
            parameters: [false; N_PARAMS],
        }
    }
}

/// How [`linearize_with`] takes the derivatives.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LinearizeMethod {
    /// The q, q̇ and parameter columns of inertia and air loads
    /// ([`evaluate_loads_into`](super::evaluate_loads_into)) by differences;
    /// the q̈ columns analytically (the outputs are affine in q̈; `residual/mass.rs`);
    /// the elastic forces, which
    /// depend on q and θ(ψ) only, by their analytic tangent ∂Q_el/∂q
    /// ([`elastic_tangent`]) and pitch derivative ∂Q_el/∂θ
    /// ([`elastic_pitch_derivative`]). What the Newton Jacobians use.
    #[default]
    Hybrid,
    /// Every column by differences of the full residual: the reference the
    /// analytic path is tested and benchmarked against.
    Differenced,
}

/// Linearizes the residual and hub loads about (q, q̇, q̈) at azimuth ψ
/// ([`LinearizeMethod::Hybrid`]).
pub fn linearize(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    options: &LinearizeOptions,
) -> Linearization {
    linearize_with(
        model,
        q,
        qd,
        qdd,
        psi,
        cond,
        options,
        LinearizeMethod::Hybrid,
    )
}

/// [`linearize`] by the given method.
#[allow(clippy::too_many_arguments)]
pub fn linearize_with(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    options: &LinearizeOptions,
    method: LinearizeMethod,
) -> Linearization {
    let mut one = linearize_many(
        model,
        q,
        qd,
        qdd,
        psi,
        std::slice::from_ref(cond),
        options,
        method,
    );
    one.pop().expect("one linearization per condition")
}

/// [`linearize_with`] at each of `conds` about the same (q, q̇, q̈) and ψ, each
/// bit for bit what [`linearize_with`] gives at that condition alone: with
/// [`LinearizeMethod::Hybrid`] the modal sums and each of their 4N moved copies
/// are formed once for all the conditions (they depend on the state only), and
/// the mass columns, elastic tangent and pitch derivative once per distinct θ(ψ).
/// What the perturbation re-solves' first Jacobians share (`perturb_many`).
#[allow(clippy::too_many_arguments)]
pub fn linearize_many(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    conds: &[Conditions],
    options: &LinearizeOptions,
    method: LinearizeMethod,
) -> Vec<Linearization> {
    let n = model.n_modes();
    let parts = match method {
        LinearizeMethod::Differenced => conds
            .iter()
            .map(|c| differenced(model, q, qd, qdd, psi, c, options))
            .collect(),
        LinearizeMethod::Hybrid => differenced_loads(model, q, qd, qdd, psi, conds, options),
    };
    if method == LinearizeMethod::Differenced {
        return parts
            .into_iter()
            .map(|(f0, jac)| Linearization {
                outputs: DVector::from_vec(f0),
                jacobian: jac,
                n_modes: n,
            })
            .collect();
    }
    // θ = θ₀ + θ_1c cos ψ + θ_1s sin ψ.
    let dtheta = [1.0, psi.cos(), psi.sin()];
    let pitch_columns = options.parameters[..3].iter().any(|&b| b);
    // Per distinct θ: the index of the first condition with it, its elastic
    // tangent and pitch derivative.
    let mut by_theta: Vec<(f64, usize, DMatrix<f64>, Vec<f64>)> = Vec::new();
    let mut out = Vec::with_capacity(conds.len());
    for (i, (cond, (mut f0, mut jac))) in conds.iter().zip(parts).enumerate() {
        let theta = cond.controls.pitch(psi);
        let known = by_theta
            .iter()
            .position(|(t, ..)| t.to_bits() == theta.to_bits());
        match known {
            Some(t) => {
                let first: &Linearization = &out[by_theta[t].1];
                jac.columns_mut(2 * n, n)
                    .copy_from(&first.jacobian.columns(2 * n, n));
            }
            None => {
                mass::write_mass_columns(model, q, psi, theta, &mut jac, 2 * n);
                let kt = if pitch_columns {
                    elastic_pitch_derivative(model, q, theta)
                } else {
                    Vec::new()
                };
                by_theta.push((theta, i, elastic_tangent(model, q, theta), kt));
            }
        }
        let (_, _, tangent, kt) = &by_theta[known.unwrap_or(by_theta.len() - 1)];
        add_elastic_forces(model, q, theta, &mut f0[..n]);
        let mut kq = jac.view_mut((0, 0), (n, n));
        kq += tangent;
        if pitch_columns {
            for (j, d) in dtheta.iter().enumerate() {
                if options.parameters[j] {
                    for k in 0..n {
                        jac[(k, 3 * n + j)] += d * kt[k];
                    }
                }
            }
        }
        out.push(Linearization {
            outputs: DVector::from_vec(f0),
            jacobian: jac,
            n_modes: n,
        });
    }
    out
}

/// The outputs of [`evaluate_into`] and all their derivatives by differences
/// (see [`LinearizeOptions`]).
#[allow(clippy::too_many_arguments)]
fn differenced(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    options: &LinearizeOptions,
) -> (Vec<f64>, DMatrix<f64>) {
    let n = model.n_modes();
    let m = output_len(n);
    let mut x: Vec<f64> = [q, qd, qdd].concat();
    x.extend_from_slice(&cond.to_array());
    let eval = |x: &[f64], out: &mut [f64]| {
        let p: [f64; N_PARAMS] = std::array::from_fn(|i| x[3 * n + i]);
        let c = Conditions::from_array(&p);
        evaluate_into(model, &x[..n], &x[n..2 * n], &x[2 * n..3 * n], psi, &c, out);
    };
    let mut f0 = vec![0.0; m];
    eval(&x, &mut f0);
    let mut jac = DMatrix::zeros(m, x.len());
    let (mut fp, mut fm) = (vec![0.0; m], vec![0.0; m]);
    let (step, central) = (options.step, options.central);
    for j in 0..x.len() {
        if j >= 3 * n && !options.parameters[j - 3 * n] {
            continue;
        }
        let xj = x[j];
        let h = step * xj.abs().max(1.0);
        x[j] = xj + h;
        eval(&x, &mut fp);
        if central {
            x[j] = xj - h;
            eval(&x, &mut fm);
            for i in 0..m {
                jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        } else {
            for i in 0..m {
                jac[(i, j)] = (fp[i] - f0[i]) / h;
            }
        }
        x[j] = xj;
    }
    (f0, jac)
}

/// Moved copies of the modal sums evaluated per pass of the loads (a multiple
/// of two, so that a central difference's two steps share a pass).
const WIDTH: usize = 4;

/// The outputs of [`evaluate_loads_into`](super::evaluate_loads_into) and their
/// q, q̇ and parameter columns by differences (see [`LinearizeOptions`]) at each
/// of `conds`, the modal sums moved by each step rather than summed again
/// ([`ModalSums`]) and each moved copy used for every condition; the q̈ columns
/// are left zero. The evaluations go several at a time
/// ([`loads_from_sums_many`]): the steps of [`WIDTH`] / 2 columns (central) or
/// of [`WIDTH`] columns (forward), and the parameter steps.
fn differenced_loads(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    conds: &[Conditions],
    options: &LinearizeOptions,
) -> Vec<(Vec<f64>, DMatrix<f64>)> {
    let n = model.n_modes();
    let m = output_len(n);
    let (step, central) = (options.step, options.central);
    let base = ModalSums::new(model, q, qd, qdd);
    let mut parts: Vec<(Vec<f64>, DMatrix<f64>)> = conds
        .iter()
        .map(|_| (vec![0.0; m], DMatrix::zeros(m, 3 * n + N_PARAMS)))
        .collect();
    // Column j from the outputs at +h_p (fp) and, if central, at −h_m (fm).
    let column =
        |jac: &mut DMatrix<f64>, f0: &[f64], j: usize, hp: f64, hm: f64, fp: &[f64], fm: &[f64]| {
            for i in 0..m {
                jac[(i, j)] = if central {
                    (fp[i] - fm[i]) / (hp + hm)
                } else {
                    (fp[i] - f0[i]) / hp
                };
            }
        };
    // The outputs at the base sums: the condition itself, then each parameter
    // column's steps (+, and − if central).
    for (cond, (f0, jac)) in conds.iter().zip(&mut parts) {
        let p = cond.to_array();
        // (condition, column, signed step as represented; 0 for the condition).
        let mut evals = vec![(*cond, usize::MAX, 0.0)];
        for j in (0..N_PARAMS).filter(|&j| options.parameters[j]) {
            let h = step * p[j].abs().max(1.0);
            let mut pp = p;
            pp[j] = p[j] + h;
            evals.push((Conditions::from_array(&pp), j, pp[j] - p[j]));
            if central {
                pp[j] = p[j] - h;
                evals.push((Conditions::from_array(&pp), j, pp[j] - p[j]));
            }
        }
        let k = evals.len();
        let mut results = vec![vec![0.0; m]; k];
        let at: Vec<&Conditions> = evals.iter().map(|e| &e.0).collect();
        loads_from_sums_many(model, &vec![&base; k], &vec![psi; k], &at, &mut results);
        f0.copy_from_slice(&results[0]);
        let per = if central { 2 } else { 1 };
        for (c, e) in evals[1..].chunks(per).enumerate() {
            let r = 1 + c * per;
            let (hp, hm, fm) = if central {
                (e[0].2, -e[1].2, &results[r + 1])
            } else {
                (e[0].2, 0.0, &results[r])
            };
            column(jac, f0, 3 * n + e[0].1, hp, hm, &results[r], fm);
        }
    }
    // The state columns: the sums moved by each step (+h, and −h if central),
    // WIDTH moves at a time, each group evaluated at every condition.
    let mut x: Vec<f64> = [q, qd].concat();
    let moves: Vec<(usize, bool)> = (0..2 * n)
        .flat_map(|j| std::iter::once((j, true)).chain(central.then_some((j, false))))
        .collect();
    let mut moved = vec![base.clone(); WIDTH];
    let mut res: Vec<Vec<Vec<f64>>> = conds.iter().map(|_| vec![vec![0.0; m]; WIDTH]).collect();
    for group in moves.chunks(WIDTH) {
        let w = group.len();
        // The steps as represented, so that the sums and the coordinates agree.
        let mut steps = [0.0; WIDTH];
        for (slot, &(j, plus)) in group.iter().enumerate() {
            let (l, rate) = (j % n, j >= n);
            let xj = x[j];
            let h = step * xj.abs().max(1.0);
            x[j] = if plus { xj + h } else { xj - h };
            steps[slot] = x[j] - xj;
            base.moved_into(
                &mut moved[slot],
                model,
                l,
                steps[slot],
                rate,
                &x[..n],
                &x[n..],
                qdd,
            );
            x[j] = xj;
        }
        let sums: Vec<&ModalSums> = moved[..w].iter().collect();
        for (cond, out) in conds.iter().zip(&mut res) {
            let (psis, cs) = ([psi; WIDTH], [cond; WIDTH]);
            loads_from_sums_many(model, &sums, &psis[..w], &cs[..w], &mut out[..w]);
        }
        for ((f0, jac), out) in parts.iter_mut().zip(&res) {
            if central {
                for (k, pair) in group.chunks(2).enumerate() {
                    let (a, b) = (2 * k, 2 * k + 1);
                    column(jac, f0, pair[0].0, steps[a], -steps[b], &out[a], &out[b]);
                }
            } else {
                for (slot, &(j, _)) in group.iter().enumerate() {
                    column(jac, f0, j, steps[slot], 0.0, &out[slot], &out[slot]);
                }
            }
        }
    }
    parts
}

/// ∂Q_el/∂θ (m0Ω²R³ per rad and unit modal coordinate, length N) at (q; θ): the
/// pitch turns the principal axes, ∂κ_c/∂θ = κ_f and ∂κ_f/∂θ = −κ_c (curvatures
/// of [`elastic`](crate::rotor::elastic)), so differentiating its Q_el,k gives
/// Σ w (EI_lag − EI_flap)(κ_f ∂κ_c/∂q_k + κ_c ∂κ_f/∂q_k); the springs and the
/// torsion do not see θ. Zero on the undeformed blade.
pub fn elastic_pitch_derivative(model: &RotorModel, q: &[f64], theta: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.n_modes()];
    for (p, st) in model.points().iter().zip(model.section_stiffness()) {
        let kap = Curvatures::new(&deformation_at(q, &p.shapes), theta);
        let (s, c) = (kap.sin, kap.cos);
        let e = p.weight * (st.ei_lag - st.ei_flap);
        for (o, sk) in out.iter_mut().zip(&p.shapes) {
            let dc = sk.d2v * c + sk.d2w * s + kap.flapwise * sk.phi;
            let df = sk.d2w * c - sk.d2v * s - kap.chordwise * sk.phi;
            *o += e * (kap.flapwise * dc + kap.chordwise * df);
        }
    }
    out
}
