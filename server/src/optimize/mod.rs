//! The optimizer: pseudo-Taylor approximations, the method of feasible directions,
//! move limits, the starting-set algorithm (Eqs. 13-17), restoration, and the
//! "funnel down the middle" option.
//!
//! Pure and deterministic: [`step`] maps (problem, history) to the next [`Proposal`].
//! The history may come in any order (it is sorted by index); the same history gives
//! the same proposal bit for bit. No I/O, no clock, no randomness, no hash-map order.
//!
//! Protocol with the coordinator:
//! 1. Call `step` with every design of the study, including proposed-but-unevaluated
//!    ones as [`Outcome::Pending`].
//! 2. On [`Proposal::Designs`], give the designs consecutive indices in list order,
//!    store each one's `origin` and pass it back unchanged in [`Evaluated::origin`].
//! 3. On [`Proposal::Wait`], call again when one of `waiting_for` is evaluated.
//! 4. On [`Proposal::Finished`], the study is over.
//!
//! A failed design counts as infeasible and is excluded from every fit.
//!
//! The method, its CONMIN parameters, the paper interpretations and the measured
//! comparison with COBYLA are in `optimize/README.md`.

pub mod approx;
mod bound;
mod bounds;
pub mod direction;
mod driver;
mod error;
pub mod feasible_directions;
mod history;
pub mod independence;
pub mod line_search;
pub mod nlp;
mod problem;
mod proposal;
mod starting_set;
mod subproblem;
mod view;

#[cfg(test)]
mod tests;

pub use error::StepError;
pub use history::{Evaluated, Origin, Outcome, Phase};
pub use problem::{
    ApproximationSettings, ConminSettings, Funnel, MoveLimitStage, MoveLimits, Order, Problem,
    RestorationSettings, StartingSetMode, StopRules, Variable,
};
pub use proposal::{
    ApproximationReport, BestDesign, DesignReport, FinishReason, FunctionId, Proposal,
    ProposedDesign, SubproblemReport, VariableBounds,
};

/// The next proposal for a study, from its settings and its whole history.
///
/// # Errors
/// [`StepError`] when the problem is unusable or the history inconsistent with it
/// (duplicate indices, wrong lengths, non-finite numbers).
pub fn step(problem: &Problem, history: &[Evaluated]) -> Result<Proposal, StepError> {
    driver::step(problem, history)
}

/// The best design of a history (feasible if any is, else the least infeasible),
/// as [`Proposal::Finished`] reports it; for drivers other than [`step`] (sweeps).
///
/// # Errors
/// As [`step`], for a history inconsistent with the problem.
pub fn best_of(problem: &Problem, history: &[Evaluated]) -> Result<Option<BestDesign>, StepError> {
    let sorted = view::sorted_history(problem, history)?;
    Ok(view::best_design(problem, &sorted))
}
