//! Stiffness tuning: find EI_flap, EI_lag and GJ that put the first flap, lag and
//! torsion modes at target frequencies (`docs/physics.md` §2.3: tuning is a solve, not
//! a guess; paper: flap 1.12/rev, lag 0.73 or 1.43/rev, with x_I = x_A = 0).

use super::assembly::BeamModel;
use super::basis::ModeKind;
use super::error::BladeError;
use super::modes::{ModesOptions, spectrum};
use super::section::BladeProperties;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Target frequencies, per rev, of the first coupled flap, lag and torsion modes
/// of the blade with its chordwise offsets set to zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrequencyTargets {
    pub flap: f64,
    pub lag: f64,
    pub torsion: f64,
}

/// Solver settings of the tuning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TuningOptions {
    /// Largest allowed |ω − target| (per rev) over the three modes.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
}

impl Default for TuningOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 50,
        }
    }
}

/// The tuned blade.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedBlade {
    /// The input blade with its EI_flap, EI_lag and GJ distributions scaled
    /// (offsets and everything else as given).
    pub properties: BladeProperties,
    /// Scale factors applied to the input EI_flap, EI_lag and GJ distributions.
    pub scale_ei_flap: f64,
    pub scale_ei_lag: f64,
    pub scale_gj: f64,
    /// First flap, lag and torsion frequencies reached (per rev, offsets zero).
    pub frequencies: FrequencyTargets,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final max |ω − target| (per rev).
    pub residual: f64,
}

/// The paper's baseline blade before tuning (`docs/physics.md` §12): uniform
/// mass m = m0, mass radius of gyration k_m2 = 0.25 c, k_m1 = 0, no offsets, for
/// chord c (by R; πσ/N_b = 0.05498 for the studies' σ = 0.07 and N_b = 4). The
/// stiffnesses are only a starting point of the right order for [`tune_stiffness`].
pub fn baseline_blade(chord: f64) -> BladeProperties {
    BladeProperties::uniform(super::section::Section {
        mass: 1.0,
        ei_flap: 0.01,
        ei_lag: 0.02,
        gj: 0.002,
        x_i: 0.0,
        x_a: 0.0,
        k_m1: 0.0,
        k_m2: 0.25 * chord,
    })
}

/// Scales the EI_flap, EI_lag and GJ distributions of `props` (their spanwise
/// shapes are kept) so that, with x_I = x_A = 0, the first coupled flap, lag and
/// torsion modes at `modes.rotation` sit at the targets.
///
/// Newton on the squared frequencies λ_k in the three scale factors s_j, with the
/// exact derivatives ∂λ_k/∂s_j = x_kᵀ K_j x_k (mass-normalized x_k, K_j the
/// stiffness of family j). Each λ_k is concave in s (a minimum of Rayleigh
/// quotients affine in s), so a step from below never overshoots the root; steps
/// are limited to a tenfold decrease to stay positive from above.
pub fn tune_stiffness(
    props: &BladeProperties,
    targets: &FrequencyTargets,
    modes: &ModesOptions,
    options: &TuningOptions,
) -> Result<TunedBlade, BladeError> {
    let t = [targets.flap, targets.lag, targets.torsion];
    if t.iter().any(|f| !(f.is_finite() && *f > 0.0)) {
        return Err(BladeError::InvalidOptions {
            reason: format!("target frequencies must be positive (got {t:?})"),
        });
    }
    let mut zero_offsets = props.clone();
    for s in &mut zero_offsets.sections {
        s.x_i = 0.0;
        s.x_a = 0.0;
    }
    let model = BeamModel::assemble(&zero_offsets, modes.n_elements)?;
    let families = [&model.flap, &model.lag, &model.torsion];
    for (f, name) in families.iter().zip(["EI_flap", "EI_lag", "GJ"]) {
        if f.iter().all(|x| *x == 0.0) {
            return Err(BladeError::InvalidProperties {
                reason: format!("{name} is zero everywhere: nothing to scale"),
            });
        }
    }
    let centrifugal = &model.centrifugal * (modes.rotation * modes.rotation);
    let kinds = [ModeKind::Flap, ModeKind::Lag, ModeKind::Torsion];
    let mut s = Vector3::new(1.0, 1.0, 1.0);
    let mut residual = f64::INFINITY;
    let mut iterations = 0;
    for iteration in 0..=options.max_iterations {
        iterations = iteration;
        let k = families[0] * s[0] + families[1] * s[1] + families[2] * s[2] + &centrifugal;
        let spec = spectrum(&model.mass, &k, model.n_dofs())?;
        let mut lambda = Vector3::zeros();
        let mut jac = Matrix3::zeros();
        for (row, kind) in kinds.iter().enumerate() {
            let i = spec
                .labels
                .iter()
                .position(|l| *l == (*kind, 1))
                .ok_or(BladeError::ModeNotFound { kind: *kind })?;
            lambda[row] = spec.eigenvalues[i];
            let x = spec.vectors.column(i);
            for (col, kf) in families.iter().enumerate() {
                jac[(row, col)] = (x.transpose() * *kf * x)[(0, 0)];
            }
        }
        let omega = lambda.map(|l| l.max(0.0).sqrt());
        residual = (0..3).map(|i| (omega[i] - t[i]).abs()).fold(0.0, f64::max);
        if residual <= options.tolerance {
            let mut properties = props.clone();
            for sec in &mut properties.sections {
                sec.ei_flap *= s[0];
                sec.ei_lag *= s[1];
                sec.gj *= s[2];
            }
            return Ok(TunedBlade {
                properties,
                scale_ei_flap: s[0],
                scale_ei_lag: s[1],
                scale_gj: s[2],
                frequencies: FrequencyTargets {
                    flap: omega[0],
                    lag: omega[1],
                    torsion: omega[2],
                },
                iterations: iteration,
                residual,
            });
        }
        if iteration == options.max_iterations {
            break;
        }
        let f = Vector3::new(
            lambda[0] - t[0] * t[0],
            lambda[1] - t[1] * t[1],
            lambda[2] - t[2] * t[2],
        );
        let Some(step) = jac.lu().solve(&f) else {
            break;
        };
        for j in 0..3 {
            s[j] = (s[j] - step[j]).max(0.1 * s[j]);
        }
        if !s.iter().all(|x| x.is_finite()) {
            break;
        }
    }
    Err(BladeError::TuningNotConverged {
        iterations,
        residual,
    })
}
