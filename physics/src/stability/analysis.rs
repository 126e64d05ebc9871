//! One stability analysis: linearize about the periodic solution, integrate the
//! transition matrix, take the multipliers and exponents, identify the modes.

use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};

use super::error::StabilityError;
use super::floquet::{Multiplier, averaged_targets, exponent, exponent_signed, multipliers};
use super::identify::{Assignment, ModeReference, assign};
use super::linear::PeriodicSystem;
use super::report::{ModeExponent, StabilityReport};
use super::transition::{MagnusOrder, transition_matrix};
use crate::blade::{ModalBasis, ModeKind};
use crate::rotor::harmonic::PeriodicState;
use crate::rotor::{
    AircraftParams, Conditions, Perturbation, RotorModel, TrimState, conditions_at,
};

/// Numerical settings of the Floquet analysis.
///
/// The defaults come from a convergence study on the trimmed baselines (six FE
/// modes, 4 span Gauss points per element, pitched elastic forces). Largest error
/// of any exponent (real or imaginary part, per rev) against 192 samples / 96
/// steps:
///
/// | samples / steps | 32/24 | 32/32 | 32/36 | 48/36 | 64/48 | 64/72 | 96/48 |
/// |---|---|---|---|---|---|---|---|
/// | soft, μ = 0.3 | 1.4e-6 | 3.7e-7 | 3.6e-7 | 1.3e-7 | 9.0e-8 | 9.0e-8 | 2.2e-8 |
/// | soft, μ = 0.4 | 6.5e-6 | 1.1e-6 | 5.2e-7 | 5.5e-7 | 9.1e-8 | 8.2e-8 | 9.5e-8 |
/// | stiff, μ = 0.3 | 2.6e-5 | 4.8e-6 | 2.3e-6 | 2.3e-6 | 4.2e-7 | 9.6e-8 | 4.0e-7 |
///
/// The steps limit the accuracy: they must resolve the highest frequencies of
/// the linearized system, which the pitched elastic forces raised (stiff
/// in-plane blade: lag 2 at 8.85/rev, flap 3 at 8.22/rev; soft: flap 3 at
/// 7.56/rev). From 24 to 36 steps the stiff blade's error falls by 11 =
/// (36/24)⁶, the order of the Magnus method, while more samples at 36 steps
/// change nothing (32/36 vs 48/36). 24 steps, the earlier default, left
/// 2.6e-5 on the stiff blade. The samples are still piecewise-smooth
/// data (the span quadrature of the reverse-flow kink r = −μ sin ψ crossing a
/// Gauss point makes their Fourier series converge algebraically) but at 32
/// samples that costs ~1e-7. Cost: see the README (bench).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StabilityOptions {
    /// Azimuths at which M, C, K are linearized (A(ψ) is their Fourier
    /// interpolant, exact for harmonics below half this number).
    pub azimuth_samples: usize,
    /// Magnus steps over one revolution.
    pub steps_per_rev: usize,
    /// Order of the Magnus integrator.
    pub order: MagnusOrder,
    /// Relative difference step of the damping and stiffness matrices.
    pub fd_step: f64,
}

impl Default for StabilityOptions {
    fn default() -> Self {
        Self {
            azimuth_samples: 32,
            steps_per_rev: 36,
            order: MagnusOrder::Sixth,
            fd_step: 1e-5,
        }
    }
}

/// The Floquet solution of ẋ = A(ψ)x.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetAnalysis {
    /// Φ(2π).
    pub transition: DMatrix<f64>,
    /// The 2N multipliers and eigenvectors.
    pub multipliers: Vec<Multiplier>,
    /// λ_i = ζ_i + iω_i (per rev) of each multiplier, branch resolved against the
    /// reference frequency of the mode it is assigned to (the lower member of a
    /// conjugate pair gets −ω).
    pub exponents: Vec<Complex<f64>>,
    /// Per basis mode, its multipliers.
    pub assignments: Vec<Assignment>,
    /// Per multiplier, the frequency (per rev, signed) its branch was resolved
    /// against: Im of the matched eigenvalue of Ā, or, if Ā's eigenvectors could
    /// not be had, the reference of the mode it is assigned to.
    pub branch_targets: Vec<f64>,
    /// (1/2π)∮ tr A dψ.
    pub mean_trace: f64,
}

/// The reference (label, rotating frequency) of each mode of a basis. A basis
/// without frequencies (hand-made test shapes) gets 1/rev.
pub fn references(basis: &ModalBasis) -> Vec<ModeReference> {
    (0..basis.n_modes())
        .map(|k| {
            let (kind, ordinal) = basis
                .labels
                .get(k)
                .copied()
                .unwrap_or((ModeKind::Flap, k as u32 + 1));
            ModeReference {
                kind,
                ordinal,
                frequency_per_rev: basis.frequency_per_rev.get(k).copied().unwrap_or(1.0),
                damped: false,
                previous: None,
            }
        })
        .collect()
}

/// References for the next point of a sweep: the labels of `base` with the
/// exponents found at the previous point, so that the modes are followed by
/// continuity (the branches still come from Ā).
/// The steps of the sweep must be small enough for the multipliers to move less
/// than their spacing.
pub fn references_from(base: &[ModeReference], previous: &StabilityReport) -> Vec<ModeReference> {
    base.iter()
        .enumerate()
        .map(
            |(k, r)| match previous.exponents.iter().find(|e| e.mode_index == k) {
                Some(e) => ModeReference {
                    frequency_per_rev: e.imag_per_rev,
                    damped: true,
                    previous: Some([e.real_per_rev, e.imag_per_rev]),
                    ..*r
                },
                None => *r,
            },
        )
        .collect()
}

/// Transition matrix, multipliers, exponents and mode assignment of a periodic
/// system.
pub fn floquet(
    system: &PeriodicSystem,
    references: &[ModeReference],
    options: &StabilityOptions,
) -> Result<FloquetAnalysis, StabilityError> {
    if references.len() != system.n_modes {
        return Err(StabilityError::InvalidInput(format!(
            "{} mode references for {} modes",
            references.len(),
            system.n_modes
        )));
    }
    let phi = transition_matrix(system, options.steps_per_rev, options.order)?;
    let mults = multipliers(&phi)?;
    let assignments = assign(&mults, references)?;
    // Branches from Ā (see `floquet`'s module doc); the references only if its
    // eigenvectors cannot be had.
    let targets = averaged_targets(system.mean(), &mults).ok();
    let mut exponents = vec![Complex::new(0.0, 0.0); mults.len()];
    let mut branch_targets = vec![0.0; mults.len()];
    for (k, a) in assignments.iter().enumerate() {
        let is_pair = a.multipliers.len() == 2
            && mults[a.multipliers[0]].value.im != 0.0
            && (mults[a.multipliers[0]].value - mults[a.multipliers[1]].value.conj()).norm()
                <= 1e-9 * mults[a.multipliers[0]].value.norm();
        for (pos, &i) in a.multipliers.iter().enumerate() {
            let zeta = mults[i].value.norm().ln() / (2.0 * std::f64::consts::PI);
            branch_targets[i] = match &targets {
                Some(t) => t[i],
                None => references[k].target(zeta),
            };
            exponents[i] = match &targets {
                Some(_) if is_pair && pos == 1 => exponents[a.multipliers[0]].conj(),
                Some(t) => exponent_signed(mults[i].value, t[i]),
                None => {
                    let l = exponent(mults[i].value, references[k].target(zeta));
                    let pair_lower = pos == 1 && mults[i].value.im != 0.0;
                    if pair_lower { l.conj() } else { l }
                }
            };
        }
    }
    Ok(FloquetAnalysis {
        transition: phi,
        multipliers: mults,
        exponents,
        assignments,
        branch_targets,
        mean_trace: system.mean_trace(),
    })
}

/// The report of an analysis: per mode the exponent with the largest real part
/// among its multipliers (for a conjugate pair, its upper member).
pub fn report(
    analysis: &FloquetAnalysis,
    references: &[ModeReference],
    rotor_speed: f64,
    options: &StabilityOptions,
) -> StabilityReport {
    let exponents = analysis
        .assignments
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let i = a
                .multipliers
                .iter()
                .copied()
                .filter(|&i| analysis.exponents[i].im >= 0.0)
                .max_by(|&x, &y| {
                    analysis.exponents[x]
                        .re
                        .total_cmp(&analysis.exponents[y].re)
                })
                .unwrap_or(a.multipliers[0]);
            let l = analysis.exponents[i];
            let m = analysis.multipliers[i].value;
            let modulus = l.norm();
            ModeExponent {
                reference_frequency_per_rev: analysis.branch_targets[i].abs(),
                kind: references[k].kind,
                ordinal: references[k].ordinal,
                mode_index: k,
                real_per_rev: l.re,
                imag_per_rev: l.im,
                real_per_s: l.re * rotor_speed,
                imag_per_s: l.im * rotor_speed,
                damping_ratio: if modulus > 0.0 { -l.re / modulus } else { 0.0 },
                participation: a.participation,
                multiplier: [m.re, m.im],
            }
        })
        .collect();
    StabilityReport {
        rotor_speed,
        exponents,
        all_exponents: analysis.exponents.iter().map(|l| [l.re, l.im]).collect(),
        mean_trace: analysis.mean_trace,
        options: *options,
    }
}

/// Stability of the rotor's periodic solution `state` under `cond` (controls,
/// hub motion and inflow held), with modes labelled and frequencies resolved
/// against `references` (from [`references`] of the model's basis, or
/// [`references_from`] a previous sweep point). `rotor_speed` Ω (rad/s) converts
/// to per-second values.
pub fn stability(
    model: &RotorModel,
    state: &PeriodicState,
    cond: &Conditions,
    references: &[ModeReference],
    rotor_speed: f64,
    options: &StabilityOptions,
) -> Result<StabilityReport, StabilityError> {
    let system = PeriodicSystem::from_response(
        model,
        state,
        cond,
        options.azimuth_samples,
        options.fd_step,
    )?;
    let analysis = floquet(&system, references, options)?;
    Ok(report(&analysis, references, rotor_speed, options))
}

/// Stability of a trimmed flight: the blade conditions of the trim state
/// (controls, attitude, inflow held; no perturbation) via
/// [`crate::rotor::conditions_at`], the trim's periodic response, and the
/// model's basis modes as references. `rotor_speed` Ω in rad/s.
pub fn stability_at_trim(
    model: &RotorModel,
    aircraft: &AircraftParams,
    trim: &TrimState,
    rotor_speed: f64,
    options: &StabilityOptions,
) -> Result<StabilityReport, StabilityError> {
    let cond = conditions_at(aircraft, trim, &Perturbation::default());
    stability(
        model,
        &trim.response,
        &cond,
        &references(&model.basis),
        rotor_speed,
        options,
    )
}
