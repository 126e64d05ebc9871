//! `rotor run` interrupted and run again: Ctrl-C (SIGINT) leaves the study running
//! in the database and exits 130; the same command resumes that study instead of
//! starting another, and the designs equal those of an uninterrupted run. `--new`
//! starts a second study; `rotor show` reads them back.

use rotor_api::views::DesignView;
use rotor_e2e::{analytic_study, binaries, fingerprint, write_worker_config};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn rotor(study: &Path, db: &Path, config: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(&binaries().rotor);
    c.arg("run")
        .arg(study)
        .args(["--workers", "2", "--quiet", "--json"])
        .arg("--db")
        .arg(db)
        .arg("--worker-config")
        .arg(config)
        .args(extra);
    c
}

fn finished(out: Output) -> (serde_json::Value, Vec<DesignView>, String) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{}: {stdout}\n{stderr}", out.status);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let designs = serde_json::from_value(v["designs"].clone()).unwrap();
    (v["study"].clone(), designs, stderr)
}

#[test]
fn an_interrupted_run_resumes_with_the_same_designs() {
    let dir = tempfile::tempdir().unwrap();
    let spec = analytic_study(12);
    let study = dir.path().join("analytic.toml");
    std::fs::write(&study, toml::to_string(&spec).unwrap()).unwrap();
    let config = write_worker_config(dir.path(), &["--sleep-ms", "150"]);

    let (_, straight, _) = finished(
        rotor(&study, &dir.path().join("straight.db"), &config, &[])
            .output()
            .unwrap(),
    );
    assert_eq!(straight.len(), 12);

    let db = dir.path().join("resumed.db");
    let child = rotor(&study, &db, &config, &[])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1200));
    // SAFETY: kill(2) with the pid of our own child and a valid signal number.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    let id = stderr
        .split("interrupted: study ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no interruption message: {stderr}"))
        .to_string();

    let (status, resumed, stderr) = finished(rotor(&study, &db, &config, &[]).output().unwrap());
    assert!(stderr.contains(&format!("resuming study {id}")), "{stderr}");
    let evaluated_before: usize = stderr
        .split(&format!("resuming study {id} from {} (", db.display()))
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(
        evaluated_before < 12,
        "the study had finished before the interruption"
    );
    assert_eq!(status["id"], id.as_str());
    assert_eq!(status["state"], "finished");
    assert_eq!(fingerprint(&resumed), fingerprint(&straight));

    let (again, _, stderr) = finished(rotor(&study, &db, &config, &["--new"]).output().unwrap());
    assert_ne!(again["id"], id.as_str(), "{stderr}");
    assert!(!stderr.contains("resuming"), "{stderr}");

    // `rotor show` reads the database back: both studies listed, the resumed
    // one's designs as JSON equal to what `rotor run` printed.
    let show = |args: &[&str]| {
        Command::new(&binaries().rotor)
            .arg("show")
            .arg(&db)
            .args(args)
            .output()
            .unwrap()
    };
    let out = show(&[]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains(&id) && text.contains(again["id"].as_str().unwrap()));
    let out = show(&["--study", &id, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let shown: Vec<DesignView> = serde_json::from_value(v["designs"].clone()).unwrap();
    assert_eq!(fingerprint(&shown), fingerprint(&straight));
    let out = show(&["--study", &id, "--csv"]);
    let csv = String::from_utf8_lossy(&out.stdout);
    assert!(csv.starts_with("index,phase,state,feasible,objective,x1,x2,x3"));
    assert_eq!(csv.lines().count(), 13);
    let out = show(&["--study", "no-such-study"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains("no-such-study") && err.contains("404"),
        "{err}"
    );
}
