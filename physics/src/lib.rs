//! The analyses of one rotor design, as pure functions: blade modes, trim and
//! periodic response, Floquet stability, flight mechanics, and the recipe that
//! strings them into jobs.
//!
//! A pure library: no HTTP client, command line, logging set-up or signals (the
//! `rotor-worker` process adds them; `tests/dependencies.rs` keeps it so).

/// This build of the analysis: the crate version and a hash of the sources that
/// decide a result (`build.rs`: this crate's and the wire crate's, and the lock
/// file). Workers present it with every lease request; the coordinator keeps all
/// jobs of a study on one build. It keeps the program's name, `rotor-worker`: the
/// worker presents it, and the coordinator and the end-to-end tests read it.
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
#[doc(hidden)]
pub mod fixtures;
pub mod flight;
pub mod recipe;
pub mod rotor;
pub mod setup;
pub mod stability;
