//! The coordinator library: the optimizer (pure), the store (SQL), the scheduler
//! and the HTTP routes.

pub mod dashboard;
pub mod head_errors;
pub mod optimize;
pub mod routes;
pub mod scheduler;
pub mod serve;
pub mod startup;
pub mod store;
pub mod study_problem;
pub mod sweep;
