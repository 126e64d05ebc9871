//! The analyses of one rotor design, as pure functions: blade modes, trim and
//! periodic response, Floquet stability, flight mechanics, and the recipe that
//! strings them into jobs.

/// This build of the analysis: the crate version and a hash of the sources that
/// decide a result (`build.rs`). Workers present it with every lease request; the
/// coordinator keeps all jobs of a study on one build.
pub const ANALYSIS_ID: &str = concat!(
    "rotor-worker ",
    env!("CARGO_PKG_VERSION"),
    "+src.",
    env!("ROTOR_SOURCE_HASH")
);

/// [`ANALYSIS_ID`] without the program name (`rotor-worker --version`).
pub const ANALYSIS_VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    "+src.",
    env!("ROTOR_SOURCE_HASH")
);

pub mod blade;
pub mod cli;
pub mod flight;
pub mod recipe;
pub mod rotor;
pub mod service;
pub mod setup;
pub mod stability;
