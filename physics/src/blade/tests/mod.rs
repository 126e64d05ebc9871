//! Tests of the structural model against results it did not produce.

mod baselines;
mod closed_form;
mod convergence;
mod kinematics;
mod pitched;
mod ritz;
mod rotating_table;
mod tuning;
