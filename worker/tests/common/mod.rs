//! Shared helpers of the `rotor-worker` command-line tests: the study files and
//! the built binary.

#![allow(dead_code)]

use rotor_api::StudySpec;

/// The study file `name` of the repository's `studies/`.
pub fn study(name: &str) -> StudySpec {
    let path = format!("{}/../studies/{name}", env!("CARGO_MANIFEST_DIR"));
    StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The path of the study file `name`.
pub fn study_path(name: &str) -> String {
    format!("{}/../studies/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Runs the built `rotor-worker` with `args`.
pub fn worker(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_rotor-worker"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs `rotor-worker` with `args`, which must succeed, and parses its JSON output.
pub fn worker_json(args: &[&str]) -> serde_json::Value {
    let out = worker(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}
