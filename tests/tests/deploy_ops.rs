//! The operations a deployment relies on, with real processes: `rotor-server
//! backup` copies a running coordinator's database consistently, and a study
//! resumed from the copy finishes with the designs of an undisturbed run;
//! `rotor-worker --idle-exit-s N` ends a worker once the queue has been empty for
//! N seconds (what the Slurm batch script uses, so allocations are not held idle).

use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_study, backup, binaries, fingerprint, reference_run, wait_over,
    wait_until, write_worker_config,
};
use std::process::Command;
use std::time::{Duration, Instant};

const TOKEN: &str = "deploy-ops-token";

#[test]
fn a_study_resumed_from_a_backup_finishes_with_the_same_designs() {
    let dir = tempfile::tempdir().unwrap();
    let spec = analytic_study(12);

    // The undisturbed run.
    let straight = reference_run(dir.path(), TOKEN, &spec, &[]);
    assert_eq!(straight.len(), 12);

    // A slow run, copied while it runs (the worker keeps writing meanwhile).
    let live = dir.path().join("live.db");
    let copy = dir.path().join("copy.db");
    let id = {
        let server = Server::start(&live, TOKEN, &[]);
        let cfg = write_worker_config(dir.path(), &["--sleep-ms", "150"]);
        let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
        let client = Client::new(&server.url, Some(TOKEN.into()));
        let id = client.create_study(&spec).unwrap().id;
        wait_until(&client, &id, Duration::from_secs(120), |s| {
            s.designs_evaluated >= 4
        });
        let out = backup(&live, &copy);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(stdout.contains("(1 studies)"), "{stdout}");
        // A backup never overwrites.
        let again = backup(&live, &copy);
        assert!(!again.status.success());
        let err = String::from_utf8_lossy(&again.stderr);
        assert!(err.contains("--to") && err.contains("exists"), "{err}");
        // A missing database is named.
        let none = backup(&dir.path().join("none.db"), &dir.path().join("x.db"));
        assert!(!none.status.success());
        assert!(String::from_utf8_lossy(&none.stderr).contains("none.db"));
        id
        // The coordinator and the worker are killed here (SIGKILL on drop).
    };

    // The copy holds the study part-way, and resumes to the undisturbed answer.
    let server = Server::start(&copy, TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let at_backup = client.study(&id).unwrap();
    assert!(
        at_backup.designs_evaluated >= 4 && at_backup.designs_evaluated < 12,
        "the copy is not part-way: {at_backup:?}"
    );
    let cfg = write_worker_config(dir.path(), &[]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
    assert_eq!(
        wait_over(&client, &id, Duration::from_secs(120)).state,
        rotor_api::StudyState::Finished
    );
    assert_eq!(fingerprint(&client.designs(&id).unwrap()), straight);
}

#[test]
fn an_idle_worker_exits_after_its_idle_limit() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("idle.db"), TOKEN, &[]);
    let cfg = write_worker_config(dir.path(), &[]);
    let t0 = Instant::now();
    let mut w = Worker::start_with(&server.url, TOKEN, &cfg, 1, &["--idle-exit-s", "1.5"]);
    let status = w.child.wait().unwrap();
    let took = t0.elapsed();
    assert!(status.success(), "{status}");
    // Not before the limit; and within the limit plus one long poll (0.5 s) and
    // process start-up.
    assert!(took >= Duration::from_millis(1500), "{took:?}");
    assert!(took < Duration::from_secs(20), "{took:?}");

    // A worker with work keeps going while there is some, then exits: the study
    // finishes first.
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&analytic_study(6)).unwrap().id;
    let mut w = Worker::start_with(&server.url, TOKEN, &cfg, 2, &["--idle-exit-s", "1"]);
    let status = w.child.wait().unwrap();
    assert!(status.success(), "{status}");
    assert_eq!(
        client.study(&id).unwrap().state,
        rotor_api::StudyState::Finished
    );

    // A bad value is refused with the flag's name.
    let out = Command::new(&binaries().worker)
        .args(["--server", &server.url, "--idle-exit-s=-1"])
        .env("ROTOR_TOKEN", TOKEN)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--idle-exit-s"));
}
