//! Blade root loads in the rotating frame (paper Eqs. 6-7: peak-to-peak flap
//! bending M_yR and torsion M_xR) by two paths:
//! - force summation: the moment about the root of all inertia and aerodynamic
//!   loads along the blade (the same quadrature as the residual);
//! - modal curvature: the section moments M = K(θ)·κ at the root, with the
//!   curvatures of the modal series in the principal axes turned by the pitch
//!   θ(ψ) (the same strain energy as the residual's elastic forces,
//!   [`elastic`](super::elastic)); at θ = 0 they are EI_flap·w''(0), EI_lag·v''(0),
//!   GJ·φ'(0). This path converges more slowly with the number of modes (torsion
//!   slowest; measured in `load_paths_tests.rs`).
//!
//! Sign conventions (blade frame B, x outboard, y leading edge, z up): M_yR is
//! positive when the blade bends up (= EI w''), M_zR positive bending toward the
//! leading edge (= EI v''), M_xR positive nose up (= GJ φ'). Units m0Ω²R³.

use serde::{Deserialize, Serialize};

use super::elastic::{Curvatures, SectionStiffness, deformation_at, section_moments};
use super::harmonic::PeriodicState;
use super::model::RotorModel;
use super::residual::{Conditions, evaluate_into, output_len};

/// Root-load time histories over one revolution and their peak-to-peak values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootLoads {
    /// ψ (rad), uniformly spaced over one revolution.
    pub azimuth: Vec<f64>,
    /// M_yR(ψ) by force summation.
    pub flap_bending: Vec<f64>,
    /// M_zR(ψ) by force summation.
    pub lag_bending: Vec<f64>,
    /// M_xR(ψ) by force summation.
    pub torsion: Vec<f64>,
    /// M_yR(ψ) by modal curvature (EI_flap·w''(0) at zero pitch).
    pub flap_bending_modal: Vec<f64>,
    /// M_zR(ψ) by modal curvature (EI_lag·v''(0) at zero pitch).
    pub lag_bending_modal: Vec<f64>,
    /// M_xR(ψ) by modal curvature, GJ·(φ' + v''w')(0).
    pub torsion_modal: Vec<f64>,
    pub peak_to_peak: PeakToPeak,
}

/// Peak-to-peak values (m0Ω²R³).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PeakToPeak {
    /// M_yR, Eq. (6).
    pub flap_bending: f64,
    /// M_xR, Eq. (7).
    pub torsion: f64,
    pub lag_bending: f64,
    pub flap_bending_modal: f64,
    pub torsion_modal: f64,
    pub lag_bending_modal: f64,
}

/// Root loads of the periodic state at `points` azimuths.
pub fn root_loads(
    model: &RotorModel,
    state: &PeriodicState,
    cond: &Conditions,
    points: usize,
) -> RootLoads {
    let n = model.n_modes();
    let stiffness = SectionStiffness::from(&model.blade.at(0.0));
    let shapes: Vec<_> = (0..n).map(|k| model.basis.shape(k, 0.0)).collect();
    let mut out = vec![0.0; output_len(n)];
    let mut r = RootLoads {
        azimuth: Vec::with_capacity(points),
        flap_bending: Vec::with_capacity(points),
        lag_bending: Vec::with_capacity(points),
        torsion: Vec::with_capacity(points),
        flap_bending_modal: Vec::with_capacity(points),
        lag_bending_modal: Vec::with_capacity(points),
        torsion_modal: Vec::with_capacity(points),
        peak_to_peak: PeakToPeak::default(),
    };
    for j in 0..points {
        let psi = 2.0 * std::f64::consts::PI * j as f64 / points as f64;
        let (q, qd, qdd) = state.at(psi);
        evaluate_into(model, &q, &qd, &qdd, psi, cond, &mut out);
        let m = [out[n + 3], out[n + 4], out[n + 5]];
        let (s, c) = psi.sin_cos();
        // Hub axes to blade axes: R_z(ψ)ᵀ.
        let mb = [c * m[0] + s * m[1], -s * m[0] + c * m[1], m[2]];
        r.azimuth.push(psi);
        r.torsion.push(mb[0]);
        r.flap_bending.push(-mb[1]);
        r.lag_bending.push(mb[2]);
        let d = deformation_at(&q, &shapes);
        let mm = section_moments(&stiffness, &Curvatures::new(&d, cond.controls.pitch(psi)));
        r.flap_bending_modal.push(mm.flap);
        r.lag_bending_modal.push(mm.lag);
        r.torsion_modal.push(mm.torsion);
    }
    r.peak_to_peak = PeakToPeak {
        flap_bending: peak_to_peak(&r.flap_bending),
        torsion: peak_to_peak(&r.torsion),
        lag_bending: peak_to_peak(&r.lag_bending),
        flap_bending_modal: peak_to_peak(&r.flap_bending_modal),
        torsion_modal: peak_to_peak(&r.torsion_modal),
        lag_bending_modal: peak_to_peak(&r.lag_bending_modal),
    };
    r
}

/// Peak-to-peak value of a periodic sampled signal, each extreme refined by the
/// parabola through it and its two neighbours (error O(Δψ⁴) instead of O(Δψ²)).
pub fn peak_to_peak(v: &[f64]) -> f64 {
    let n = v.len();
    if n < 3 {
        return v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min);
    }
    let refine = |i: usize| {
        let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
        let den = a - 2.0 * b + c;
        if den.abs() > 0.0 {
            b - (c - a) * (c - a) / (8.0 * den)
        } else {
            b
        }
    };
    let imax = (0..n).max_by(|&i, &j| v[i].total_cmp(&v[j])).unwrap_or(0);
    let imin = (0..n).min_by(|&i, &j| v[i].total_cmp(&v[j])).unwrap_or(0);
    refine(imax) - refine(imin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_to_peak_of_a_sampled_harmonic_is_refined() {
        let n = 36;
        let v: Vec<f64> = (0..n)
            .map(|j| (2.0 * std::f64::consts::PI * j as f64 / n as f64 + 0.13).sin())
            .collect();
        let raw =
            v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
        let p = peak_to_peak(&v);
        assert!((p - 2.0).abs() < 1e-4, "{p}");
        assert!((p - 2.0).abs() < 0.1 * (raw - 2.0).abs());
    }
}
