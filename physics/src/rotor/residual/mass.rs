//! The q̈ columns of the linearization analytically. The residual and the hub
//! loads are affine in q̈ (inertia is linear in the accelerations; the
//! quasi-steady air loads see positions and velocities only), and in the jets of
//! [`evaluate_loads_into`](super::evaluate_loads_into) a q̈_l enters only the
//! second derivatives, through the value-level partials of the position function:
//! ∂p̈₀/∂q̈_l = R_z(ψ)·δp_l, ∂ë_η/∂q̈_l = R_z(ψ)·δe_l, ∂ë_ζ/∂q̈_l = R_z(ψ)·δz_l, with
//! the virtual displacements of mode l in blade axes
//! δp_l = (−g_l, v_l, w_l) (g_l = Σ_k G_lk q_k, the foreshortening gradient),
//! δe_l = ∂e_η/∂v'·v_l' + ∂e_η/∂w'·w_l' + e_ζ φ_l, δz_l = ∂e_ζ/∂v'·v_l' +
//! ∂e_ζ/∂w'·w_l' − e_η φ_l (the carried frame's rotation adds nothing to them).
//! The section's loads per length change by δf₀ = −m δp_l − m x_I δe_l,
//! δf_η = −m x_I δp_l − m k_m2² δe_l, δf_ζ = −m k_m1² δz_l, and the virtual work
//! with the same virtual displacements gives the symmetric mass matrix
//! M_kl = Σ w [m δp_k·δp_l + m x_I (δp_k·δe_l + δe_k·δp_l) + m k_m2² δe_k·δe_l
//! + m k_m1² δz_k·δz_l].

use nalgebra::DMatrix;

use super::super::jet::{cross, dot};
use super::super::model::RotorModel;
use super::{section_axes, section_axes_slopes};

/// Writes ∂(outputs)/∂q̈ (rows: N residuals, hub force, hub moment, as in
/// [`evaluate_into`](super::evaluate_into)) into columns `col0..col0 + N` of
/// `jac`, at the deformation `q`, azimuth ψ and blade pitch θ(ψ).
pub(super) fn write_mass_columns(
    model: &RotorModel,
    q: &[f64],
    psi: f64,
    theta: f64,
    jac: &mut DMatrix<f64>,
    col0: usize,
) {
    let n = model.n_modes();
    let (sp, cp) = psi.sin_cos();
    let to_hub = |x: [f64; 3]| [cp * x[0] - sp * x[1], sp * x[0] + cp * x[1], x[2]];
    let mut dp = vec![[0.0; 3]; n];
    let mut de = vec![[0.0; 3]; n];
    let mut dz = vec![[0.0; 3]; n];
    let mut mass = DMatrix::zeros(n, n);
    let mut hub = DMatrix::zeros(6, n);
    for p in model.points() {
        let (mut dv, mut dw, mut ph, mut v, mut w, mut u) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for (qk, s) in q.iter().zip(&p.shapes) {
            dv += qk * s.dv;
            dw += qk * s.dw;
            ph += qk * s.phi;
            v += qk * s.v;
            w += qk * s.w;
        }
        let (sa, ca) = dv.sin_cos();
        let (sb, cb) = dw.sin_cos();
        let (sc, cc) = (theta + ph).sin_cos();
        let [enb, ezb] = section_axes(sa, ca, sb, cb, sc, cc);
        let [deta_da, deta_db, dzeta_da, dzeta_db] =
            section_axes_slopes(sa, ca, sb, cb, sc, cc, 0.0);
        for (k, s) in p.shapes.iter().enumerate() {
            let row = &p.foreshortening[k * n..(k + 1) * n];
            let g: f64 = row.iter().zip(q).map(|(a, b)| a * b).sum();
            u -= 0.5 * q[k] * g;
            dp[k] = [-g, s.v, s.w];
            de[k] = std::array::from_fn(|i| deta_da[i] * s.dv + deta_db[i] * s.dw + ezb[i] * s.phi);
            dz[k] =
                std::array::from_fn(|i| dzeta_da[i] * s.dv + dzeta_db[i] * s.dw - enb[i] * s.phi);
        }
        let (wm, wxi, wk1, wk2) = (
            p.weight * p.mass,
            p.weight * p.mass_xi,
            p.weight * p.mass_k1,
            p.weight * p.mass_k2,
        );
        for l in 0..n {
            for k in l..n {
                let mkl = wm * dot(&dp[k], &dp[l])
                    + wxi * (dot(&dp[k], &de[l]) + dot(&de[k], &dp[l]))
                    + wk2 * dot(&de[k], &de[l])
                    + wk1 * dot(&dz[k], &dz[l]);
                mass[(k, l)] += mkl;
                if k != l {
                    mass[(l, k)] += mkl;
                }
            }
        }
        // Hub loads: Σ w f₀ and Σ w (p₀ × f₀ + e_η × f_η + e_ζ × f_ζ), whose
        // cross products turn with the frame, so they are formed in blade axes.
        let p0b = [p.r + u, v, w];
        for l in 0..n {
            let df0: [f64; 3] = std::array::from_fn(|i| -wm * dp[l][i] - wxi * de[l][i]);
            let dfe: [f64; 3] = std::array::from_fn(|i| -wxi * dp[l][i] - wk2 * de[l][i]);
            let dfz: [f64; 3] = std::array::from_fn(|i| -wk1 * dz[l][i]);
            let (a, b, c) = (cross(&p0b, &df0), cross(&enb, &dfe), cross(&ezb, &dfz));
            for i in 0..3 {
                hub[(i, l)] += df0[i];
                hub[(3 + i, l)] += a[i] + b[i] + c[i];
            }
        }
    }
    for l in 0..n {
        let f = to_hub([hub[(0, l)], hub[(1, l)], hub[(2, l)]]);
        let m = to_hub([hub[(3, l)], hub[(4, l)], hub[(5, l)]]);
        for k in 0..n {
            jac[(k, col0 + l)] = mass[(k, l)];
        }
        for i in 0..3 {
            jac[(n + i, col0 + l)] = f[i];
            jac[(n + 3 + i, col0 + l)] = m[i];
        }
    }
}
