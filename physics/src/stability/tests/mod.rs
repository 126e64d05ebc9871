//! Tests of the stability analysis against what it did not produce.

mod common;
mod convergence;
mod deformed_state;
mod hover;
mod integrator;
mod lag2;
mod lag_damping;
mod lock_in;
mod report;
mod rigid_flap;
mod sweep;
mod torsion_damping;
