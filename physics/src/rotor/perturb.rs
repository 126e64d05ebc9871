//! The unit of work of the stability and control derivatives (`docs/physics.md`
//! §4.5 and §8.1): the periodic response and the inflow re-solved about a trimmed
//! state with one perturbation of u, w, q, θ_1s or θ₀, everything else held,
//! returning the aircraft forces and moments. Serializable input and output so
//! that a worker can run each perturbation as a separate job.

use serde::{Deserialize, Serialize};

use super::airframe::Loads;
use super::error::RotorError;
use super::harmonic::PeriodicState;
use super::model::RotorModel;
use super::params::{AircraftParams, Numerics};
use super::residual::LinearizeMethod;
use super::trim::{INFLOW_ONLY, Perturbation, Problem, TrimState, scalars, validate};

/// The unit of work of the stability derivatives: the periodic response and
/// inflow re-solved about a trimmed state with one perturbation, everything else
/// held.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PerturbInput {
    pub trim: TrimState,
    pub perturbation: Perturbation,
}

/// Aircraft forces and moments (rotor + airframe, about the CG, without weight) in
/// flight-mechanics body axes: X forward, Y right, Z down; L roll (right wing
/// down), M pitch (nose up), N yaw (nose right). Coefficient units
/// (ρA(ΩR)², ρA(ΩR)²R).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct AircraftForces {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub l: f64,
    pub m: f64,
    pub n: f64,
}

impl AircraftForces {
    /// From loads in the hub-body axes (x aft, y starboard, z up): a rotation by π
    /// about y.
    pub fn from_body(l: &Loads) -> Self {
        Self {
            x: -l.force[0],
            y: l.force[1],
            z: -l.force[2],
            l: -l.moment[0],
            m: l.moment[1],
            n: -l.moment[2],
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PerturbOutput {
    pub forces: AircraftForces,
    /// Re-solved induced inflow λ_i.
    pub inflow: f64,
    pub thrust_coefficient: f64,
    pub iterations: usize,
    pub residual_norm: f64,
}

/// Re-solves the response and inflow with the perturbation applied.
pub fn perturb(
    model: &RotorModel,
    ac: &AircraftParams,
    numerics: &Numerics,
    input: &PerturbInput,
) -> Result<PerturbOutput, RotorError> {
    perturb_using(model, ac, numerics, input, LinearizeMethod::default())
}

/// [`perturb`] with the Newton Jacobian's per-azimuth linearizations taken by
/// `method`.
pub fn perturb_using(
    model: &RotorModel,
    ac: &AircraftParams,
    numerics: &Numerics,
    input: &PerturbInput,
    method: LinearizeMethod,
) -> Result<PerturbOutput, RotorError> {
    let mut one = perturb_many(
        model,
        ac,
        numerics,
        &input.trim,
        std::slice::from_ref(&input.perturbation),
        method,
    )?;
    one.pop().expect("one output per perturbation")
}

/// [`perturb_using`] for each of `perturbations` about the same trimmed state,
/// each output bit for bit what [`perturb_using`] gives alone. The re-solves all
/// start at the trimmed state, so their first Newton Jacobians are formed
/// together ([`Problem::evaluate_many`]): the modal sums and their moved copies
/// at each azimuth once for all, the mass columns and elastic tangent once per
/// distinct blade pitch. The outer error is bad input; each re-solve's own
/// failure is its entry's.
pub fn perturb_many(
    model: &RotorModel,
    ac: &AircraftParams,
    numerics: &Numerics,
    trim: &TrimState,
    perturbations: &[Perturbation],
    method: LinearizeMethod,
) -> Result<Vec<Result<PerturbOutput, RotorError>>, RotorError> {
    validate(ac, numerics)?;
    let problems: Vec<Problem> = perturbations
        .iter()
        .map(|&perturbation| Problem {
            model,
            ac,
            numerics,
            perturbation,
            template: PeriodicState::zeros(model.n_modes(), numerics.harmonics),
            method,
        })
        .collect();
    let start = TrimState {
        response: trim.response.resized(numerics.harmonics),
        ..trim.clone()
    };
    let y0 = Problem::unknowns(&start, &INFLOW_ONLY);
    let base = scalars(&start);
    let firsts = Problem::evaluate_many(&problems, &y0, &base, &INFLOW_ONLY);
    Ok(problems
        .iter()
        .zip(firsts)
        .map(|(problem, first)| {
            let s =
                problem.solve_from("perturbation re-solve", &start, INFLOW_ONLY, Some(first))?;
            Ok(PerturbOutput {
                forces: AircraftForces::from_body(&s.balance.total),
                inflow: s.state.inflow,
                thrust_coefficient: s.balance.thrust_coefficient,
                iterations: s.iterations,
                residual_norm: s.residual_norm,
            })
        })
        .collect())
}
