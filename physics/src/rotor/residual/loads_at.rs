//! The inertia and air loads of [`evaluate_loads_into`](super::evaluate_loads_into)
//! from the modal sums, written once over a [`Lane`] type: in `f64` one
//! evaluation, in [`F2`] two side by side (two differenced columns of a
//! linearization, or two azimuths of a balance), each lane with the bits of the
//! `f64` evaluation (`lanes.rs`; test `two_lanes_give_each_evaluation_its_own_bits`).

use super::super::jet::{JetOf, carried, cross, dot, first, rot_z, second, value};
use super::super::lanes::{F2, Lane};
use super::super::model::RotorModel;
use super::Conditions;
use super::sums::ModalSums;

/// What the loads read of the modal sums at span point `i`, per lane.
trait SumsAt<S> {
    /// [v, w, v', w', φ, u].
    fn jets(&self, i: usize) -> [JetOf<S>; 6];
    /// sin, cos of v', w', φ.
    fn trig(&self, i: usize) -> [S; 6];
    /// g_k = Σ_l G_kl q_l.
    fn g(&self, i: usize, k: usize) -> S;
}

impl SumsAt<f64> for ModalSums {
    #[inline(always)]
    fn jets(&self, i: usize) -> [JetOf<f64>; 6] {
        self.jets[i]
    }
    #[inline(always)]
    fn trig(&self, i: usize) -> [f64; 6] {
        self.trig[i]
    }
    #[inline(always)]
    fn g(&self, i: usize, k: usize) -> f64 {
        self.g[i * self.n_modes() + k]
    }
}

impl SumsAt<F2> for [&ModalSums; 2] {
    #[inline(always)]
    fn jets(&self, i: usize) -> [JetOf<F2>; 6] {
        let (a, b) = (&self[0].jets[i], &self[1].jets[i]);
        std::array::from_fn(|k| {
            JetOf::new(
                F2::new(a[k].v, b[k].v),
                F2::new(a[k].d, b[k].d),
                F2::new(a[k].dd, b[k].dd),
            )
        })
    }
    #[inline(always)]
    fn trig(&self, i: usize) -> [F2; 6] {
        let (a, b) = (&self[0].trig[i], &self[1].trig[i]);
        std::array::from_fn(|k| F2::new(a[k], b[k]))
    }
    #[inline(always)]
    fn g(&self, i: usize, k: usize) -> F2 {
        let n = self[0].n_modes();
        F2::new(self[0].g[i * n + k], self[1].g[i * n + k])
    }
}

/// [`Conditions`] per lane.
struct CondAt<S> {
    theta: [S; 3],
    inflow: S,
    velocity: [S; 3],
    omega: [S; 3],
    acceleration: [S; 3],
}

impl CondAt<f64> {
    fn of(c: &Conditions) -> Self {
        let k = &c.controls;
        Self {
            theta: [k.theta_0, k.theta_1c, k.theta_1s],
            inflow: c.inflow,
            velocity: c.hub.velocity,
            omega: c.hub.angular_velocity,
            acceleration: c.hub.acceleration,
        }
    }
}

impl CondAt<F2> {
    fn of(c: [&Conditions; 2]) -> Self {
        let [a, b] = c.map(CondAt::<f64>::of);
        let two = |x: &[f64; 3], y: &[f64; 3]| std::array::from_fn(|i| F2::new(x[i], y[i]));
        Self {
            theta: two(&a.theta, &b.theta),
            inflow: F2::new(a.inflow, b.inflow),
            velocity: two(&a.velocity, &b.velocity),
            omega: two(&a.omega, &b.omega),
            acceleration: two(&a.acceleration, &b.acceleration),
        }
    }
}

/// [`evaluate_loads_into`](super::evaluate_loads_into) from the modal sums of the
/// deformation.
pub(super) fn loads_from_sums(
    model: &RotorModel,
    sums: &ModalSums,
    psi: f64,
    cond: &Conditions,
    out: &mut [f64],
) {
    loads_at(model, sums, psi, &CondAt::<f64>::of(cond), out);
}

/// [`loads_from_sums`] twice in one pass: lane `l` is the evaluation of
/// `sums[l]` at `psi[l]` and `conds[l]` into `outs[l]`, bit for bit.
pub(super) fn loads_from_sums_pair(
    model: &RotorModel,
    sums: [&ModalSums; 2],
    psi: [f64; 2],
    conds: [&Conditions; 2],
    outs: [&mut [f64]; 2],
) {
    const MAX: usize = 32;
    let n = outs[0].len();
    if n > MAX {
        let [a, b] = outs;
        loads_from_sums(model, sums[0], psi[0], conds[0], a);
        loads_from_sums(model, sums[1], psi[1], conds[1], b);
        return;
    }
    let mut lanes = [F2::splat(0.0); MAX];
    let lanes = &mut lanes[..n];
    loads_at(
        model,
        &sums,
        F2::new(psi[0], psi[1]),
        &CondAt::<F2>::of(conds),
        lanes,
    );
    let [a, b] = outs;
    for ((x, y), l) in a.iter_mut().zip(b.iter_mut()).zip(lanes.iter()) {
        [*x, *y] = l.lanes();
    }
}

/// The loads over lanes (see [`loads_from_sums`]); every expression keeps the
/// scalar's order of operations, with scalars on the right of mixed products.
#[inline(always)]
fn loads_at<S: Lane>(
    model: &RotorModel,
    sums: &impl SumsAt<S>,
    psi: S,
    cond: &CondAt<S>,
    out: &mut [S],
) {
    let n = model.n_modes();
    let rp = &model.rotor;
    let k_aero = rp.aero_factor();
    let (lift_slope, cd0) = (rp.lift_slope, rp.profile_drag);
    let chord = rp.chord();
    let alpha_back = rp.alpha_point_chords * chord;
    let omega = cond.omega;
    let zero = S::splat(0.0);
    out.iter_mut().for_each(|x| *x = zero);
    let (spsi, cpsi) = JetOf::new(psi, S::splat(1.0), zero).sin_cos();
    let c = &cond.theta;
    let theta = JetOf::constant(c[0]) + cpsi.scale_by(c[1]) + spsi.scale_by(c[2]);
    let (st, ct) = theta.v.sin_cos();
    let (sp, cp) = (spsi.v, cpsi.v);
    let to_blade = |y: [S; 3]| [cp * y[0] + sp * y[1], -sp * y[0] + cp * y[1], y[2]];
    let mut force = [zero; 3];
    let mut moment = [zero; 3];
    for (i, p) in model.points().iter().enumerate() {
        let [v, w, dv, dw, ph, u] = sums.jets(i);
        let t = sums.trig(i);
        let (sa, ca) = dv.sin_cos_from(t[0], t[1]);
        let (sb, cb) = dw.sin_cos_from(t[2], t[3]);
        // θ + φ by the angle-addition formulas: the sums keep sin φ, cos φ.
        let (sc, cc) = (theta + ph).sin_cos_from(st * t[5] + ct * t[4], ct * t[5] - st * t[4]);
        let e_eta_b = [
            -(ca * sb * sc) - sa * cc,
            -(sa * sb * sc) + ca * cc,
            cb * sc,
        ];
        let e_zeta_b = [
            -(ca * sb * cc) + sa * sc,
            -(sa * sb * cc) - ca * sc,
            cb * cc,
        ];
        let p0_b = [JetOf::constant(S::splat(p.r)) + u, v, w];
        let p0 = carried(&omega, &rot_z(cpsi, spsi, &p0_b));
        let e_eta = carried(&omega, &rot_z(cpsi, spsi, &e_eta_b));
        let e_zeta = carried(&omega, &rot_z(cpsi, spsi, &e_zeta_b));
        let x0 = value(&p0);
        let (v0, a0) = (first(&p0), second(&p0));
        let vel0: [S; 3] = std::array::from_fn(|i| cond.velocity[i] + v0[i]);
        let acc0: [S; 3] = std::array::from_fn(|i| cond.acceleration[i] + a0[i]);
        let (en, ez) = (value(&e_eta), value(&e_zeta));
        let (den, dden, ddez) = (first(&e_eta), second(&e_eta), second(&e_zeta));

        // Quasi-steady aerodynamics from the relative air velocity.
        let eta_alpha = p.x_a - alpha_back;
        let rel: [S; 3] = std::array::from_fn(|i| {
            let air = if i == 2 { -cond.inflow } else { zero };
            air - vel0[i] - den[i] * eta_alpha
        });
        let ut = -dot(&rel, &en);
        let up = dot(&rel, &ez);
        let umag = (ut * ut + up * up).sqrt();
        let f_eta = umag.if_positive(
            (ut * lift_slope * up * up / umag - umag * cd0 * ut) * k_aero,
            zero,
        );
        let f_zeta = umag.if_positive(
            (ut * lift_slope * ut * up / umag + umag * cd0 * up) * k_aero,
            zero,
        );
        let fa: [S; 3] = std::array::from_fn(|i| f_eta * en[i] + f_zeta * ez[i]);
        // Pitch-rate couple τ about e_x = e_η × e_ζ: as a δe_η coefficient τ e_ζ its
        // virtual work is τ e_ζ·(δϑ × e_η) = τ δϑ·e_x.
        let mut tau = umag * (k_aero * chord * chord) * rp.pitch_rate_moment * dot(&den, &ez);
        if rp.section_moment != 0.0 {
            // c_m,ac: the couple ½ρc²U²c_m,ac about the AC (nose up positive).
            tau = tau + umag * (k_aero * chord) * umag * rp.section_moment;
        }

        // Load per length at the EA (f0) and the coefficients of δe_η and δe_ζ.
        let f0: [S; 3] = std::array::from_fn(|i| acc0[i] * -p.mass - dden[i] * p.mass_xi + fa[i]);
        let feta: [S; 3] = std::array::from_fn(|i| {
            acc0[i] * -p.mass_xi - dden[i] * p.mass_k2 + fa[i] * p.x_a + tau * ez[i]
        });
        let fzeta: [S; 3] = std::array::from_fn(|i| ddez[i] * -p.mass_k1);

        let (f0b, fetab, fzetab) = (to_blade(f0), to_blade(feta), to_blade(fzeta));
        let (sa, ca, sb, cb, sc, cc) = (sa.v, ca.v, sb.v, cb.v, sc.v, cc.v);
        let deta_da = [sa * sb * sc - ca * cc, -ca * sb * sc - sa * cc, zero];
        let deta_db = [-ca * cb * sc, -sa * cb * sc, -sb * sc];
        let dzeta_da = [sa * sb * cc + ca * sc, -ca * sb * cc + sa * sc, zero];
        let dzeta_db = [-ca * cb * cc, -sa * cb * cc, -sb * cc];
        let enb = value(&e_eta_b);
        let ezb = value(&e_zeta_b);
        // ∂e_η/∂θ = e_ζ and ∂e_ζ/∂θ = −e_η.
        let s_a = dot(&fetab, &deta_da) + dot(&fzetab, &dzeta_da);
        let s_b = dot(&fetab, &deta_db) + dot(&fzetab, &dzeta_db);
        let s_c = dot(&fetab, &ezb) - dot(&fzetab, &enb);
        for (k, s) in p.shapes.iter().enumerate() {
            let qk = -f0b[0] * sums.g(i, k)
                + f0b[1] * s.v
                + f0b[2] * s.w
                + s_a * s.dv
                + s_b * s.dw
                + s_c * s.phi;
            out[k] = out[k] - qk * p.weight;
        }
        let m_arm = cross(&x0, &f0);
        let m_eta = cross(&en, &feta);
        let m_zeta = cross(&ez, &fzeta);
        for i in 0..3 {
            force[i] = force[i] + f0[i] * p.weight;
            moment[i] = moment[i] + (m_arm[i] + m_eta[i] + m_zeta[i]) * p.weight;
        }
    }
    out[n..n + 3].copy_from_slice(&force);
    out[n + 3..n + 6].copy_from_slice(&moment);
}
