//! The `rotor` client commands against a real coordinator and worker processes:
//! `check` validates a study file (exit 2 naming the field), `submit` without a
//! token is refused with the coordinator's 401, `submit --wait` follows the study
//! to its end, `show --server` reads the same designs back and `plot --server`
//! draws them.

use rotor_api::views::DesignView;
use rotor_e2e::{Server, Worker, analytic_study, binaries, fingerprint, write_worker_config};
use std::process::{Command, Output};

const TOKEN: &str = "cli-token-0123456789abcdef";

fn rotor(args: &[&str]) -> Output {
    Command::new(&binaries().rotor)
        .args(args)
        .env_remove("ROTOR_TOKEN")
        .env_remove("ROTOR_SERVER")
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

#[test]
fn submit_wait_and_show_against_a_running_coordinator() {
    let dir = tempfile::tempdir().unwrap();
    let spec = analytic_study(8);
    let study = dir.path().join("analytic.toml");
    std::fs::write(&study, toml::to_string(&spec).unwrap()).unwrap();
    let study = study.to_str().unwrap();

    let out = rotor(&["check", study]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("valid study \"analytic-ball\""));
    let out = rotor(&["check", study, "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json, serde_json::to_value(&spec).unwrap());
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        toml::to_string(&spec)
            .unwrap()
            .replace("max_designs = 8", "max_designs = 0"),
    )
    .unwrap();
    let out = rotor(&["check", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("max_designs"),
        "{}",
        text(&out.stderr)
    );

    let server = Server::start(&dir.path().join("remote.db"), TOKEN, &[]);
    let cfg = write_worker_config(dir.path(), &[]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
    let out = rotor(&["submit", study, "--server", &server.url]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("401"), "{}", text(&out.stderr));

    let out = rotor(&[
        "submit",
        study,
        "--server",
        &server.url,
        "--token",
        TOKEN,
        "--wait",
        "--quiet",
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["study"]["state"], "finished");
    let id = v["study"]["id"].as_str().unwrap().to_string();
    let designs: Vec<DesignView> = serde_json::from_value(v["designs"].clone()).unwrap();
    assert_eq!(designs.len(), 8);

    // Reads need the token too (the coordinator's default).
    let out = rotor(&["show", "--server", &server.url, "--study", &id]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("401"), "{}", text(&out.stderr));
    let out = rotor(&[
        "show",
        "--server",
        &server.url,
        "--token",
        TOKEN,
        "--study",
        &id,
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let shown: Vec<DesignView> = serde_json::from_value(v["designs"].clone()).unwrap();
    assert_eq!(fingerprint(&shown), fingerprint(&designs));
    let out = rotor(&["show", "--server", &server.url, "--token", TOKEN]);
    assert!(text(&out.stdout).contains(&id), "{}", text(&out.stdout));

    // `plot` from the coordinator: an external analysis has no built-in
    // diagnostics, so only the generic histories are drawn.
    let plots = dir.path().join("plots");
    let out = rotor(&[
        "plot",
        "--server",
        &server.url,
        "--token",
        TOKEN,
        "--study",
        &id,
        "--out",
        plots.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let mut files: Vec<String> = std::fs::read_dir(&plots)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    files.sort();
    assert_eq!(files, ["constraints.svg", "objective.svg", "variables.svg"]);

    // The running coordinator holds its database: `show DB` says so.
    let db = dir.path().join("remote.db");
    let out = rotor(&["show", db.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("in use by another coordinator"),
        "{}",
        text(&out.stderr)
    );
}
