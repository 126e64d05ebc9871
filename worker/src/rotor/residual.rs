//! The implicit formulation (PHYSICS.md section 2): position of a point of the
//! deformed blade section, its inertial velocity and acceleration from jets, the
//! quasi-steady aerodynamic load, and the generalized force of each mode as the
//! virtual work of inertia plus aerodynamic loads by Gauss quadrature.
//!
//! Frames (all right-handed). Hub non-rotating frame H: x aft (ψ = 0 over the
//! tail), y starboard, z up along the shaft. Blade frame B = R_z(ψ)·H: x outboard,
//! y toward the leading edge, z up (Hodges–Dowell). The rotor turns
//! counter-clockwise seen from above, so the advancing blade is on the starboard side.
//!
//! A section at r is displaced to p₀ = (r + u, v, w) with the foreshortening
//! u = −½∫₀ʳ(v'² + w'²)dρ, and rotated by R_z(v')·R_y(−w')·R_x(θ + φ): lag slope,
//! flap slope, then total pitch about the deformed axis (an exact rotation that
//! agrees with the Hodges–Dowell moderate-deflection triad to second order in the
//! slopes). A point of the section is p₀ + η e_η + ζ e_ζ. The hub moves with
//! velocity V and acceleration A and rotates at the constant angular velocity ω
//! (pitch rate q = ω_y), all in H axes at the current instant.
//!
//! Section inertia integrates over the cross-section exactly through
//! ∫dm = m, ∫η dm = m x_I, ∫ζ dm = 0, ∫η² dm = m k_m2², ∫ζ² dm = m k_m1², ∫ηζ dm = 0.
//! Aerodynamics: relative air velocity at the point η = x_A − (alpha point)·c gives
//! α and U (in the section plane; radial flow ignored); lift ½ρcU²·a·sinα·cosα
//! normal to the relative velocity and drag ½ρcU²c_d0 along it act at the AC
//! (η = x_A), so x_A ≠ 0 makes a pitching moment about the EA; c_m,ac = 0. The
//! section also carries the pitch-rate couple ½ρc²U²·C_m,θ̇·(θ̇c/U) of Theodorsen's
//! low-frequency theory (`RotorParams::pitch_rate_moment`), θ̇ being the rate at which
//! the chord turns about the deformed span axis, ė_η·e_ζ (pitch controls, elastic
//! twist, and the components of flap, lag and body rates along the span).
//! Gravity on the blade is neglected.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::elastic::{Curvatures, add_elastic_forces, deformation_at, elastic_tangent};
use super::jet::{JVec3, Jet, carried, cross, dot, first, rot_z, second, value};
use super::model::RotorModel;

/// Blade pitch controls θ = θ₀ + θ_1c cos ψ + θ_1s sin ψ (rad).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Controls {
    pub theta_0: f64,
    pub theta_1c: f64,
    pub theta_1s: f64,
}

impl Controls {
    /// θ(ψ) as a jet in ψ.
    pub fn pitch(&self, psi: f64) -> f64 {
        self.theta_0 + self.theta_1c * psi.cos() + self.theta_1s * psi.sin()
    }
}

/// Motion of the hub relative to the undisturbed air, in H axes (x aft,
/// y starboard, z up), blade units.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HubMotion {
    /// Hub velocity V/(ΩR).
    pub velocity: [f64; 3],
    /// Hub angular velocity ω/Ω; ω_y is the pitch rate (nose up positive).
    pub angular_velocity: [f64; 3],
    /// Hub acceleration A/(Ω²R) (e.g. ω×(ω×d) when the hub rotates about the CG).
    pub acceleration: [f64; 3],
}

/// Everything but the blade state that the loads depend on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Conditions {
    pub controls: Controls,
    pub hub: HubMotion,
    /// λ_i, uniform induced inflow (ΩR), positive down through the disk along −z_H.
    pub inflow: f64,
}

/// Number of scalar condition parameters, in the order of [`Conditions::to_array`].
pub const N_PARAMS: usize = 13;

impl Conditions {
    /// θ₀, θ_1c, θ_1s, λ_i, V (3), ω (3), A (3).
    pub fn to_array(&self) -> [f64; N_PARAMS] {
        let c = &self.controls;
        let h = &self.hub;
        [
            c.theta_0,
            c.theta_1c,
            c.theta_1s,
            self.inflow,
            h.velocity[0],
            h.velocity[1],
            h.velocity[2],
            h.angular_velocity[0],
            h.angular_velocity[1],
            h.angular_velocity[2],
            h.acceleration[0],
            h.acceleration[1],
            h.acceleration[2],
        ]
    }

    pub fn from_array(p: &[f64; N_PARAMS]) -> Self {
        Self {
            controls: Controls {
                theta_0: p[0],
                theta_1c: p[1],
                theta_1s: p[2],
            },
            inflow: p[3],
            hub: HubMotion {
                velocity: [p[4], p[5], p[6]],
                angular_velocity: [p[7], p[8], p[9]],
                acceleration: [p[10], p[11], p[12]],
            },
        }
    }
}

/// Length of the output of [`evaluate_into`]: N residuals, hub force (3), hub moment (3).
pub fn output_len(n_modes: usize) -> usize {
    n_modes + 6
}

/// The modal residual R(q, q̇, q̈, ψ) = Q_el(q; θ(ψ)) − Q(q, q̇, q̈, ψ; conditions)
/// (m0Ω²R³ per unit modal coordinate): zero on a solution of the blade's equations
/// of motion. Q_el is the gradient of the strain energy of the pitched, deformed
/// blade ([`elastic`](super::elastic)); Q the virtual work of inertia and air loads.
pub fn residual(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
) -> DVector<f64> {
    let n = model.n_modes();
    let mut out = vec![0.0; output_len(n)];
    evaluate_into(model, q, qd, qdd, psi, cond, &mut out);
    DVector::from_column_slice(&out[..n])
}

/// The loads one blade exerts on the hub (force summation of inertia and aero
/// loads along the span), H axes: force (m0Ω²R²) and moment about the hub centre
/// (m0Ω²R³).
pub fn blade_hub_loads(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
) -> ([f64; 3], [f64; 3]) {
    let n = model.n_modes();
    let mut out = vec![0.0; output_len(n)];
    evaluate_into(model, q, qd, qdd, psi, cond, &mut out);
    (
        [out[n], out[n + 1], out[n + 2]],
        [out[n + 3], out[n + 4], out[n + 5]],
    )
}

/// Residual and hub loads in one pass into `out` (length [`output_len`]).
pub fn evaluate_into(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    out: &mut [f64],
) {
    evaluate_loads_into(model, q, qd, qdd, psi, cond, out);
    let n = model.n_modes();
    add_elastic_forces(model, q, cond.controls.pitch(psi), &mut out[..n]);
}

/// [`evaluate_into`] without the elastic forces: −Q (inertia and air loads) and
/// the hub loads. The elastic part depends on q and θ(ψ) only; linearizations
/// take its tangent analytically ([`elastic_tangent`](super::elastic::elastic_tangent)).
pub fn evaluate_loads_into(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    out: &mut [f64],
) {
    let n = model.n_modes();
    let rp = &model.rotor;
    let k_aero = rp.aero_factor();
    let (lift_slope, cd0) = (rp.lift_slope, rp.profile_drag);
    let chord = rp.chord();
    let alpha_back = rp.alpha_point_chords * chord;
    let hub = &cond.hub;
    let omega = hub.angular_velocity;
    out.iter_mut().for_each(|x| *x = 0.0);
    let qj: Vec<Jet> = (0..n).map(|k| Jet::new(q[k], qd[k], qdd[k])).collect();
    let (spsi, cpsi) = Jet::new(psi, 1.0, 0.0).sin_cos();
    let c = &cond.controls;
    let theta = Jet::constant(c.theta_0) + cpsi.scale(c.theta_1c) + spsi.scale(c.theta_1s);
    let (sp, cp) = (spsi.v, cpsi.v);
    let to_blade = |y: [f64; 3]| [cp * y[0] + sp * y[1], -sp * y[0] + cp * y[1], y[2]];
    let mut g = vec![0.0; n];
    let mut force = [0.0; 3];
    let mut moment = [0.0; 3];
    for p in model.points() {
        let z = Jet::default();
        let (mut v, mut w, mut dv, mut dw, mut ph) = (z, z, z, z, z);
        for (qk, s) in qj.iter().zip(&p.shapes) {
            v = v + qk.scale(s.v);
            w = w + qk.scale(s.w);
            dv = dv + qk.scale(s.dv);
            dw = dw + qk.scale(s.dw);
            ph = ph + qk.scale(s.phi);
        }
        let mut u = z;
        for k in 0..n {
            let row = &p.foreshortening[k * n..(k + 1) * n];
            let gk = row
                .iter()
                .zip(&qj)
                .fold(z, |acc, (gkl, ql)| acc + ql.scale(*gkl));
            u = u + qj[k] * gk;
            g[k] = gk.v;
        }
        let u = u.scale(-0.5);
        let (sa, ca) = dv.sin_cos();
        let (sb, cb) = dw.sin_cos();
        let (sc, cc) = (theta + ph).sin_cos();
        let e_eta_b: JVec3 = [
            -(ca * sb * sc) - sa * cc,
            -(sa * sb * sc) + ca * cc,
            cb * sc,
        ];
        let e_zeta_b: JVec3 = [
            -(ca * sb * cc) + sa * sc,
            -(sa * sb * cc) - ca * sc,
            cb * cc,
        ];
        let p0_b: JVec3 = [Jet::constant(p.r) + u, v, w];
        let p0 = carried(&omega, &rot_z(cpsi, spsi, &p0_b));
        let e_eta = carried(&omega, &rot_z(cpsi, spsi, &e_eta_b));
        let e_zeta = carried(&omega, &rot_z(cpsi, spsi, &e_zeta_b));
        let x0 = value(&p0);
        let (v0, a0) = (first(&p0), second(&p0));
        let vel0: [f64; 3] = std::array::from_fn(|i| hub.velocity[i] + v0[i]);
        let acc0: [f64; 3] = std::array::from_fn(|i| hub.acceleration[i] + a0[i]);
        let (en, ez) = (value(&e_eta), value(&e_zeta));
        let (den, dden, ddez) = (first(&e_eta), second(&e_eta), second(&e_zeta));

        // Quasi-steady aerodynamics from the relative air velocity.
        let eta_alpha = p.x_a - alpha_back;
        let rel: [f64; 3] = std::array::from_fn(|i| {
            let air = if i == 2 { -cond.inflow } else { 0.0 };
            air - vel0[i] - eta_alpha * den[i]
        });
        let ut = -dot(&rel, &en);
        let up = dot(&rel, &ez);
        let umag = (ut * ut + up * up).sqrt();
        let (f_eta, f_zeta) = if umag > 0.0 {
            (
                k_aero * (lift_slope * ut * up * up / umag - cd0 * umag * ut),
                k_aero * (lift_slope * ut * ut * up / umag + cd0 * umag * up),
            )
        } else {
            (0.0, 0.0)
        };
        let fa: [f64; 3] = std::array::from_fn(|i| f_eta * en[i] + f_zeta * ez[i]);
        // Pitch-rate couple τ about e_x = e_η × e_ζ: as a δe_η coefficient τ e_ζ its
        // virtual work is τ e_ζ·(δϑ × e_η) = τ δϑ·e_x.
        let tau = k_aero * chord * chord * umag * rp.pitch_rate_moment * dot(&den, &ez);

        // Load per length at the EA (f0) and the coefficients of δe_η and δe_ζ.
        let f0: [f64; 3] = std::array::from_fn(|i| -p.mass * acc0[i] - p.mass_xi * dden[i] + fa[i]);
        let feta: [f64; 3] = std::array::from_fn(|i| {
            -p.mass_xi * acc0[i] - p.mass_k2 * dden[i] + p.x_a * fa[i] + tau * ez[i]
        });
        let fzeta: [f64; 3] = std::array::from_fn(|i| -p.mass_k1 * ddez[i]);

        let (f0b, fetab, fzetab) = (to_blade(f0), to_blade(feta), to_blade(fzeta));
        let (sa, ca, sb, cb, sc, cc) = (sa.v, ca.v, sb.v, cb.v, sc.v, cc.v);
        let deta_da = [sa * sb * sc - ca * cc, -ca * sb * sc - sa * cc, 0.0];
        let deta_db = [-ca * cb * sc, -sa * cb * sc, -sb * sc];
        let dzeta_da = [sa * sb * cc + ca * sc, -ca * sb * cc + sa * sc, 0.0];
        let dzeta_db = [-ca * cb * cc, -sa * cb * cc, -sb * cc];
        let enb = value(&e_eta_b);
        let ezb = value(&e_zeta_b);
        // ∂e_η/∂θ = e_ζ and ∂e_ζ/∂θ = −e_η.
        let s_a = dot(&fetab, &deta_da) + dot(&fzetab, &dzeta_da);
        let s_b = dot(&fetab, &deta_db) + dot(&fzetab, &dzeta_db);
        let s_c = dot(&fetab, &ezb) - dot(&fzetab, &enb);
        for (k, s) in p.shapes.iter().enumerate() {
            let qk = -f0b[0] * g[k]
                + f0b[1] * s.v
                + f0b[2] * s.w
                + s_a * s.dv
                + s_b * s.dw
                + s_c * s.phi;
            out[k] -= p.weight * qk;
        }
        let m_arm = cross(&x0, &f0);
        let m_eta = cross(&en, &feta);
        let m_zeta = cross(&ez, &fzeta);
        for i in 0..3 {
            force[i] += p.weight * f0[i];
            moment[i] += p.weight * (m_arm[i] + m_eta[i] + m_zeta[i]);
        }
    }
    out[n..n + 3].copy_from_slice(&force);
    out[n + 3..n + 6].copy_from_slice(&moment);
}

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

/// How [`linearize_with`] takes the elastic part of the residual's derivatives.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LinearizeMethod {
    /// The q and q̇ columns of inertia and air loads ([`evaluate_loads_into`])
    /// and the parameter columns by differences; the q̈ columns analytically (the
    /// outputs are affine in q̈, [`mass`](self::mass)); the elastic forces, which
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
    let n = model.n_modes();
    let (mut f0, mut jac) = match method {
        LinearizeMethod::Differenced => {
            differenced(model, q, qd, qdd, psi, cond, options, evaluate_into, true)
        }
        LinearizeMethod::Hybrid => differenced(
            model,
            q,
            qd,
            qdd,
            psi,
            cond,
            options,
            evaluate_loads_into,
            false,
        ),
    };
    if method == LinearizeMethod::Hybrid {
        let theta = cond.controls.pitch(psi);
        mass::write_mass_columns(model, q, psi, theta, &mut jac, 2 * n);
        add_elastic_forces(model, q, theta, &mut f0[..n]);
        let mut kq = jac.view_mut((0, 0), (n, n));
        kq += elastic_tangent(model, q, theta);
        // θ = θ₀ + θ_1c cos ψ + θ_1s sin ψ.
        let dtheta = [1.0, psi.cos(), psi.sin()];
        if options.parameters[..3].iter().any(|&b| b) {
            let kt = elastic_pitch_derivative(model, q, theta);
            for (j, d) in dtheta.iter().enumerate() {
                if options.parameters[j] {
                    for k in 0..n {
                        jac[(k, 3 * n + j)] += d * kt[k];
                    }
                }
            }
        }
    }
    Linearization {
        outputs: DVector::from_vec(f0),
        jacobian: jac,
        n_modes: n,
    }
}

type Evaluate = fn(&RotorModel, &[f64], &[f64], &[f64], f64, &Conditions, &mut [f64]);

/// Outputs of `evaluate` and their derivatives by differences (see
/// [`LinearizeOptions`]); the q̈ columns are left zero unless `with_qdd`.
#[allow(clippy::too_many_arguments)]
fn differenced(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    options: &LinearizeOptions,
    evaluate: Evaluate,
    with_qdd: bool,
) -> (Vec<f64>, DMatrix<f64>) {
    let n = model.n_modes();
    let m = output_len(n);
    let mut x: Vec<f64> = [q, qd, qdd].concat();
    x.extend_from_slice(&cond.to_array());
    let eval = |x: &[f64], out: &mut [f64]| {
        let p: [f64; N_PARAMS] = std::array::from_fn(|i| x[3 * n + i]);
        let c = Conditions::from_array(&p);
        evaluate(model, &x[..n], &x[n..2 * n], &x[2 * n..3 * n], psi, &c, out);
    };
    let mut f0 = vec![0.0; m];
    eval(&x, &mut f0);
    let mut jac = DMatrix::zeros(m, x.len());
    let (mut fp, mut fm) = (vec![0.0; m], vec![0.0; m]);
    let (step, central) = (options.step, options.central);
    for j in 0..x.len() {
        let skipped = if j >= 3 * n {
            !options.parameters[j - 3 * n]
        } else {
            j >= 2 * n && !with_qdd
        };
        if skipped {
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

/// ∂Q_el/∂θ (m0Ω²R³ per rad and unit modal coordinate, length N) at (q; θ): the
/// pitch turns the principal axes, ∂κ_c/∂θ = κ_f and ∂κ_f/∂θ = −κ_c (curvatures
/// of [`elastic`](super::elastic)), so differentiating its Q_el,k gives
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

mod mass;
#[cfg(test)]
mod tests;
