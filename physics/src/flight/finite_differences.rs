//! Finite-difference construction of the derivatives from the perturbation runs: the
//! recipe runs the rotor at ±Δ of u, w, q, θ1s and θ0 about trim, one at a time, with
//! everything else held; each run's loads arrive here as a [`PerturbationRun`].

use serde::{Deserialize, Serialize};

use super::derivatives::{
    ForceMomentSet, LongitudinalDerivatives, PaperDerivatives, ReferenceScales, finite,
};
use super::error::FlightError;

/// The five trim variables perturbed to build the derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PerturbedVariable {
    /// Body-axis forward velocity u, in units of ΩR.
    U,
    /// Body-axis vertical velocity w (positive down), in units of ΩR.
    W,
    /// Pitch rate q (nose up), in units of Ω.
    Q,
    /// Longitudinal cyclic θ1s (rad).
    #[serde(rename = "theta_1s")]
    Theta1s,
    /// Collective θ0 (rad).
    #[serde(rename = "theta_0")]
    Theta0,
}

impl PerturbedVariable {
    /// All five, in the order of the paper's Eq. (1): u, w, q, θ1s, θ0.
    pub const ALL: [PerturbedVariable; 5] = [
        PerturbedVariable::U,
        PerturbedVariable::W,
        PerturbedVariable::Q,
        PerturbedVariable::Theta1s,
        PerturbedVariable::Theta0,
    ];

    fn index(self) -> usize {
        match self {
            PerturbedVariable::U => 0,
            PerturbedVariable::W => 1,
            PerturbedVariable::Q => 2,
            PerturbedVariable::Theta1s => 3,
            PerturbedVariable::Theta0 => 4,
        }
    }
}

/// One perturbation of the trim: `variable` changed by `step` (signed, paper units),
/// everything else held.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    /// Which variable.
    pub variable: PerturbedVariable,
    /// Signed increment in the paper's units (u, w by ΩR; q by Ω; angles in rad).
    pub step: f64,
}

/// Finite-difference step sizes, paper units, all positive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerturbationSteps {
    /// Δu/ΩR (–).
    pub u: f64,
    /// Δw/ΩR (–).
    pub w: f64,
    /// Δq/Ω (–).
    pub q: f64,
    /// Δθ1s (rad).
    pub theta_1s: f64,
    /// Δθ0 (rad).
    pub theta_0: f64,
}

impl Default for PerturbationSteps {
    /// About 1 m/s in u and w, 2.5 deg/s in q and 0.3 deg in the controls for a
    /// rotor of the baseline size (ΩR = 218 m/s, Ω = 44 rad/s): small against the trim
    /// values, large against the solver tolerances.
    fn default() -> Self {
        PerturbationSteps {
            u: 0.005,
            w: 0.005,
            q: 0.001,
            theta_1s: 0.005,
            theta_0: 0.005,
        }
    }
}

impl PerturbationSteps {
    /// The step of one variable.
    pub fn of(&self, variable: PerturbedVariable) -> f64 {
        match variable {
            PerturbedVariable::U => self.u,
            PerturbedVariable::W => self.w,
            PerturbedVariable::Q => self.q,
            PerturbedVariable::Theta1s => self.theta_1s,
            PerturbedVariable::Theta0 => self.theta_0,
        }
    }

    /// The ten runs of a central-difference set: +Δ then −Δ for u, w, q, θ1s, θ0.
    pub fn central_perturbations(&self) -> [Perturbation; 10] {
        let mut out = [Perturbation {
            variable: PerturbedVariable::U,
            step: 0.0,
        }; 10];
        for (k, variable) in PerturbedVariable::ALL.into_iter().enumerate() {
            let step = self.of(variable);
            out[2 * k] = Perturbation { variable, step };
            out[2 * k + 1] = Perturbation {
                variable,
                step: -step,
            };
        }
        out
    }

    /// The five runs of a forward-difference set (+Δ each); the trim run is the sixth.
    pub fn forward_perturbations(&self) -> [Perturbation; 5] {
        PerturbedVariable::ALL.map(|variable| Perturbation {
            variable,
            step: self.of(variable),
        })
    }
}

/// The loads of one perturbed run: the unit of work the recipe distributes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerturbationRun {
    /// What was perturbed, by how much.
    pub perturbation: Perturbation,
    /// Aircraft loads with that perturbation, paper units.
    pub loads: ForceMomentSet,
}

impl PaperDerivatives {
    /// Central differences D = (f(+Δ) − f(−Δ)) / 2Δ, error O(Δ²). `runs` must hold, for
    /// each of the five variables, exactly one run at +Δ and one at −Δ (same |Δ|).
    /// M_ẇ is left at zero.
    pub fn from_central_differences(runs: &[PerturbationRun]) -> Result<Self, FlightError> {
        let mut plus: [Option<(f64, [f64; 3])>; 5] = [None; 5];
        let mut minus: [Option<(f64, [f64; 3])>; 5] = [None; 5];
        for run in runs {
            let p = run.perturbation;
            finite("perturbation step", p.step)?;
            let slot = if p.step > 0.0 {
                &mut plus[p.variable.index()]
            } else if p.step < 0.0 {
                &mut minus[p.variable.index()]
            } else {
                return Err(FlightError::IncompletePerturbations {
                    reason: format!("zero step for {:?}", p.variable),
                });
            };
            if slot.is_some() {
                return Err(FlightError::IncompletePerturbations {
                    reason: format!("two runs for {:?} with the same sign", p.variable),
                });
            }
            *slot = Some((p.step, run.loads.as_array()));
        }
        let mut out = PaperDerivatives::default();
        for variable in PerturbedVariable::ALL {
            let k = variable.index();
            let (Some((hp, fp)), Some((hm, fm))) = (plus[k], minus[k]) else {
                return Err(FlightError::IncompletePerturbations {
                    reason: format!("{variable:?} needs one run at +step and one at -step"),
                });
            };
            if ((hp + hm) / hp).abs() > 1e-9 {
                return Err(FlightError::IncompletePerturbations {
                    reason: format!("{variable:?}: steps {hp} and {hm} are not symmetric"),
                });
            }
            let d = std::array::from_fn(|i| (fp[i] - fm[i]) / (hp - hm));
            out.set_column(variable, d);
        }
        Ok(out)
    }

    /// One-sided differences D = (f(Δ) − f(0)) / Δ, error O(Δ); Δ may be of either sign.
    /// `runs` must hold exactly one run per variable. M_ẇ is left at zero.
    pub fn from_forward_differences(
        trim: ForceMomentSet,
        runs: &[PerturbationRun],
    ) -> Result<Self, FlightError> {
        let mut seen = [false; 5];
        let mut out = PaperDerivatives::default();
        let f0 = trim.as_array();
        for run in runs {
            let p = run.perturbation;
            finite("perturbation step", p.step)?;
            let k = p.variable.index();
            if p.step == 0.0 || seen[k] {
                return Err(FlightError::IncompletePerturbations {
                    reason: format!("{:?}: zero step or repeated run", p.variable),
                });
            }
            seen[k] = true;
            let f = run.loads.as_array();
            out.set_column(p.variable, std::array::from_fn(|i| (f[i] - f0[i]) / p.step));
        }
        if let Some(k) = seen.iter().position(|s| !s) {
            return Err(FlightError::IncompletePerturbations {
                reason: format!("no run for {:?}", PerturbedVariable::ALL[k]),
            });
        }
        Ok(out)
    }
}

impl LongitudinalDerivatives {
    /// Central differences of the ten runs (see [`PaperDerivatives::from_central_differences`]),
    /// with M_ẇ supplied in paper units, converted to SI.
    pub fn from_central_differences(
        runs: &[PerturbationRun],
        m_wdot_paper: f64,
        scales: &ReferenceScales,
    ) -> Result<Self, FlightError> {
        let mut paper = PaperDerivatives::from_central_differences(runs)?;
        paper.m_wdot = finite("m_wdot_paper", m_wdot_paper)?;
        Self::from_paper(&paper, scales)
    }

    /// Forward differences from the trim loads and five runs, converted to SI.
    pub fn from_forward_differences(
        trim: ForceMomentSet,
        runs: &[PerturbationRun],
        m_wdot_paper: f64,
        scales: &ReferenceScales,
    ) -> Result<Self, FlightError> {
        let mut paper = PaperDerivatives::from_forward_differences(trim, runs)?;
        paper.m_wdot = finite("m_wdot_paper", m_wdot_paper)?;
        Self::from_paper(&paper, scales)
    }
}
