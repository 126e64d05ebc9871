//! The inertia and air loads of [`evaluate_loads_into`](super::evaluate_loads_into)
//! from the modal sums, written once over a [`Lane`] type: in `f64` one
//! evaluation, in [`F4`] (AVX) or [`F2`] (SSE2) four or two side by side
//! (differenced columns of a linearization, azimuths of a balance), each lane
//! with the bits of the `f64` evaluation (`lanes.rs`; test
//! `evaluations_in_lanes_give_each_its_own_bits`).

use super::super::jet::{JetOf, carried, cross, dot, first, rot_z, second, value};
#[cfg(target_arch = "x86_64")]
use super::super::lanes::F4;
use super::super::lanes::{F2, Lane, Wide, each3, each6, have_f4};
use super::super::model::RotorModel;
use super::sums::ModalSums;
use super::{Conditions, section_axes, section_axes_slopes};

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

impl<S: Wide> SumsAt<S> for [&ModalSums] {
    #[inline(always)]
    fn jets(&self, i: usize) -> [JetOf<S>; 6] {
        each6!(|k| {
            JetOf::new(
                S::gather(|l| self[l].jets[i][k].v),
                S::gather(|l| self[l].jets[i][k].d),
                S::gather(|l| self[l].jets[i][k].dd),
            )
        })
    }
    #[inline(always)]
    fn trig(&self, i: usize) -> [S; 6] {
        each6!(|k| S::gather(|l| self[l].trig[i][k]))
    }
    #[inline(always)]
    fn g(&self, i: usize, k: usize) -> S {
        let n = self[0].n_modes();
        S::gather(|l| self[l].g[i * n + k])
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

impl<S: Wide> CondAt<S> {
    #[inline(always)]
    fn of_each(c: &[&Conditions]) -> Self {
        let each = |f: &dyn Fn(&Conditions) -> [f64; 3]| each3!(|i| S::gather(|l| f(c[l])[i]));
        let k = |x: &Conditions| [x.controls.theta_0, x.controls.theta_1c, x.controls.theta_1s];
        Self {
            theta: each(&k),
            inflow: S::gather(|l| c[l].inflow),
            velocity: each(&|x| x.hub.velocity),
            omega: each(&|x| x.hub.angular_velocity),
            acceleration: each(&|x| x.hub.acceleration),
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

/// [`loads_from_sums`] for each l: `sums[l]` at `psi[l]` and `conds[l]` into
/// `outs[l]`, each bit for bit its own evaluation, four at a time in [`F4`]
/// lanes where the processor has AVX, two at a time in [`F2`] otherwise.
pub(super) fn loads_from_sums_many(
    model: &RotorModel,
    sums: &[&ModalSums],
    psi: &[f64],
    conds: &[&Conditions],
    outs: &mut [Vec<f64>],
) {
    let m = super::output_len(model.n_modes());
    let fits = m <= MAX_OUTPUTS;
    let f4 = fits && have_f4();
    let mut i = 0;
    while i < sums.len() {
        let rest = sums.len() - i;
        let w = if f4 && rest >= 4 {
            4
        } else if fits && rest >= 2 {
            2
        } else {
            1
        };
        let r = i..i + w;
        let (s, p, c, o) = (
            &sums[r.clone()],
            &psi[r.clone()],
            &conds[r.clone()],
            &mut outs[r],
        );
        match w {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `have_f4()` said this processor has AVX.
            4 => unsafe { loads_f4(model, s, p, c, o) },
            2 => loads_wide::<F2>(model, s, p, c, o),
            _ => loads_from_sums(model, s[0], p[0], c[0], &mut o[0]),
        }
        i += w;
    }
}

/// The longest output the lane buffers hold (N + 6 ≤ 32, N ≤ 26 modes).
const MAX_OUTPUTS: usize = 32;

/// [`loads_wide`] in four lanes, compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn loads_f4(
    model: &RotorModel,
    sums: &[&ModalSums],
    psi: &[f64],
    conds: &[&Conditions],
    outs: &mut [Vec<f64>],
) {
    loads_wide::<F4>(model, sums, psi, conds, outs);
}

/// The loads of `S::N` evaluations in the lanes of `S`.
#[inline(always)]
fn loads_wide<S: Wide>(
    model: &RotorModel,
    sums: &[&ModalSums],
    psi: &[f64],
    conds: &[&Conditions],
    outs: &mut [Vec<f64>],
) {
    let n = outs[0].len();
    let mut lanes = [S::splat(0.0); MAX_OUTPUTS];
    let lanes = &mut lanes[..n];
    let psi = S::gather(|l| psi[l]);
    loads_at(model, sums, psi, &CondAt::of_each(conds), lanes);
    for (l, out) in outs.iter_mut().enumerate() {
        for (x, v) in out.iter_mut().zip(lanes.iter()) {
            *x = v.lane(l);
        }
    }
}

/// The loads over lanes (see [`loads_from_sums`]); every expression keeps the
/// scalar's order of operations, with scalars on the right of mixed products.
#[inline(always)]
fn loads_at<S: Lane>(
    model: &RotorModel,
    sums: &(impl SumsAt<S> + ?Sized),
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
    let mut force = [zero; 3];
    let mut moment = [zero; 3];
    for (i, p) in model.points().iter().enumerate() {
        let [v, w, dv, dw, ph, u] = sums.jets(i);
        let t = sums.trig(i);
        let (sa, ca) = dv.sin_cos_from(t[0], t[1]);
        let (sb, cb) = dw.sin_cos_from(t[2], t[3]);
        // θ + φ by the angle-addition formulas: the sums keep sin φ, cos φ.
        let (sc, cc) = (theta + ph).sin_cos_from(st * t[5] + ct * t[4], ct * t[5] - st * t[4]);
        let [e_eta_b, e_zeta_b] = section_axes(sa, ca, sb, cb, sc, cc);
        let p0_b = [JetOf::constant(S::splat(p.r)) + u, v, w];
        let p0 = carried(&omega, &rot_z(cpsi, spsi, &p0_b));
        let e_eta = carried(&omega, &rot_z(cpsi, spsi, &e_eta_b));
        let e_zeta = carried(&omega, &rot_z(cpsi, spsi, &e_zeta_b));
        let x0 = value(&p0);
        let (v0, a0) = (first(&p0), second(&p0));
        let vel0: [S; 3] = each3!(|i| cond.velocity[i] + v0[i]);
        let acc0: [S; 3] = each3!(|i| cond.acceleration[i] + a0[i]);
        let (en, ez) = (value(&e_eta), value(&e_zeta));
        let (den, dden, ddez) = (first(&e_eta), second(&e_eta), second(&e_zeta));

        // Quasi-steady aerodynamics from the relative air velocity.
        let eta_alpha = p.x_a - alpha_back;
        let rel: [S; 3] = each3!(|i| {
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
        let fa: [S; 3] = each3!(|i| f_eta * en[i] + f_zeta * ez[i]);
        // Pitch-rate couple τ about e_x = e_η × e_ζ: as a δe_η coefficient τ e_ζ its
        // virtual work is τ e_ζ·(δϑ × e_η) = τ δϑ·e_x.
        let mut tau = umag * (k_aero * chord * chord) * rp.pitch_rate_moment * dot(&den, &ez);
        if rp.section_moment != 0.0 {
            // c_m,ac: the couple ½ρc²U²c_m,ac about the AC (nose up positive).
            tau = tau + umag * (k_aero * chord) * umag * rp.section_moment;
        }

        // Load per length at the EA (f0) and the coefficients of δe_η and δe_ζ.
        let f0: [S; 3] = each3!(|i| acc0[i] * -p.mass - dden[i] * p.mass_xi + fa[i]);
        let feta: [S; 3] = each3!(|i| {
            acc0[i] * -p.mass_xi - dden[i] * p.mass_k2 + fa[i] * p.x_a + tau * ez[i]
        });
        let fzeta: [S; 3] = each3!(|i| ddez[i] * -p.mass_k1);

        let (f0b, fetab, fzetab) = (
            to_blade(cp, sp, f0),
            to_blade(cp, sp, feta),
            to_blade(cp, sp, fzeta),
        );
        let (sa, ca, sb, cb, sc, cc) = (sa.v, ca.v, sb.v, cb.v, sc.v, cc.v);
        let [deta_da, deta_db, dzeta_da, dzeta_db] =
            section_axes_slopes(sa, ca, sb, cb, sc, cc, zero);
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

/// Hub to blade axes: a rotation by −ψ about z, given (cos ψ, sin ψ).
#[inline(always)]
fn to_blade<S: Lane>(cp: S, sp: S, y: [S; 3]) -> [S; 3] {
    [cp * y[0] + sp * y[1], -sp * y[0] + cp * y[1], y[2]]
}
