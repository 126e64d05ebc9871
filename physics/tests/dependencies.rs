//! The physics is a pure library: its normal dependencies (what a build of
//! `rotor-physics` links) include no HTTP client (`ureq`, rotor-api's `client`
//! feature), no command line (`clap`), no logging set-up (`tracing-subscriber`)
//! and no signal handling (`signal-hook`). Those belong to the `rotor-worker`
//! process. Checked on `cargo tree`'s resolution of this package alone.

use std::process::Command;

/// Crates the physics must not depend on, directly or through another crate.
const FORBIDDEN: &[&str] = &["ureq", "clap", "tracing-subscriber", "signal-hook"];

#[test]
fn the_physics_depends_on_no_client_cli_logging_or_signal_crate() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "tree",
            "-p",
            "rotor-physics",
            "-e",
            "normal",
            "--prefix",
            "none",
            "--locked",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree = String::from_utf8(out.stdout).unwrap();
    // One crate per line: `name vX.Y.Z [(path)] [(*)]`.
    let crates: Vec<&str> = tree
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    // The listing is the real one: the package itself and its own dependencies.
    for expected in ["rotor-physics", "rotor-api", "nalgebra"] {
        assert!(crates.contains(&expected), "{expected} missing:\n{tree}");
    }
    let found: Vec<&str> = FORBIDDEN
        .iter()
        .copied()
        .filter(|f| crates.contains(f))
        .collect();
    assert!(
        found.is_empty(),
        "rotor-physics depends on {found:?}, which belong to the worker process:\n{tree}"
    );
}
