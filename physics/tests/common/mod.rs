//! Shared helpers of the physics library's integration tests: the study files.

#![allow(dead_code)]

use rotor_api::StudySpec;

/// The study file `name` of the repository's `studies/`.
pub fn study(name: &str) -> StudySpec {
    let path = format!("{}/../studies/{name}", env!("CARGO_MANIFEST_DIR"));
    StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}
