//! [`add_elastic_forces`](super::elastic::add_elastic_forces) at several states
//! at once, in lanes ([`F4`] with AVX, else [`F2`]), each bit for bit the
//! one-state function's: the residual-only harmonic balance adds the elastic
//! forces of all its azimuths this way (`residual::evaluate_into_many`).

use super::elastic::add_elastic_forces;
#[cfg(target_arch = "x86_64")]
use super::lanes::F4;
use super::lanes::{F2, Wide, have_f4};
use super::model::RotorModel;

/// Adds Q_el(q_l; θ_l) to `outs[l][..N]` for each state l.
pub fn add_elastic_forces_many(
    model: &RotorModel,
    q: &[&[f64]],
    theta: &[f64],
    outs: &mut [Vec<f64>],
) {
    let f4 = have_f4();
    let mut i = 0;
    while i < q.len() {
        let rest = q.len() - i;
        let w = if f4 && rest >= 4 { 4 } else { rest.min(2) };
        let r = i..i + w;
        let (qs, ts, os) = (&q[r.clone()], &theta[r.clone()], &mut outs[r]);
        match w {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `have_f4()` said this processor has AVX.
            4 => unsafe { elastic_f4(model, qs, ts, os) },
            2 => elastic_wide::<F2>(model, qs, ts, os),
            _ => add_elastic_forces(model, qs[0], ts[0], &mut os[0]),
        }
        i += w;
    }
}

/// [`elastic_wide`] in four lanes, compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn elastic_f4(model: &RotorModel, q: &[&[f64]], theta: &[f64], outs: &mut [Vec<f64>]) {
    elastic_wide::<F4>(model, q, theta, outs);
}

/// The springs and the strain forces of `S::N` states in the lanes of `S`, in
/// the one-state function's order of operations.
#[inline(always)]
fn elastic_wide<S: Wide>(model: &RotorModel, q: &[&[f64]], theta: &[f64], outs: &mut [Vec<f64>]) {
    let n = model.n_modes();
    let ql: Vec<S> = (0..n).map(|k| S::gather(|l| q[l][k])).collect();
    let mut out: Vec<S> = (0..n).map(|k| S::gather(|l| outs[l][k])).collect();
    // K_spring q, each row summed from −0.0 in order (as `Iterator::sum`).
    let ks = model.spring_stiffness();
    for (k, o) in out.iter_mut().enumerate() {
        let mut sum = S::splat(-0.0);
        for (l, x) in ql.iter().enumerate() {
            sum = sum + *x * ks[(k, l)];
        }
        *o = *o + sum;
    }
    // ∂U/∂q (`elastic::add_strain_forces`).
    let th = S::gather(|l| theta[l]);
    let zero = S::splat(0.0);
    for (p, st) in model.points().iter().zip(model.section_stiffness()) {
        let (mut d2v, mut d2w, mut dw, mut phi, mut dphi) = (zero, zero, zero, zero, zero);
        for (qk, s) in ql.iter().zip(&p.shapes) {
            d2v = d2v + *qk * s.d2v;
            d2w = d2w + *qk * s.d2w;
            dw = dw + *qk * s.dw;
            phi = phi + *qk * s.phi;
            dphi = dphi + *qk * s.dphi;
        }
        let (s, c) = (th + phi).sin_cos();
        let chordwise = d2v * c + d2w * s;
        let flapwise = d2w * c - d2v * s;
        let torsion = dphi + d2v * dw;
        let mf = flapwise * (p.weight * st.ei_flap);
        let mc = chordwise * (p.weight * st.ei_lag);
        let mx = torsion * (p.weight * st.gj);
        for (o, sk) in out.iter_mut().zip(&p.shapes) {
            let dc = c * sk.d2v + s * sk.d2w + flapwise * sk.phi;
            let df = c * sk.d2w - s * sk.d2v - chordwise * sk.phi;
            let dx = dw * sk.d2v + sk.dphi + d2v * sk.dw;
            *o = *o + (mf * df + mc * dc + mx * dx);
        }
    }
    let mut lanes = [0.0; 4];
    for (k, o) in out.iter().enumerate() {
        o.store(&mut lanes);
        for (l, dst) in outs.iter_mut().enumerate() {
            dst[k] = lanes[l];
        }
    }
}
