//! The `rotor-worker` process around the analyses of [`rotor_physics`]: single
//! analyses from the command line (`cli`) and the lease loop of a coordinator's
//! worker (`service`).

pub use rotor_physics::{ANALYSIS_ID, ANALYSIS_VERSION};

pub mod cli;
pub mod service;
