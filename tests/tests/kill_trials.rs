//! SIGKILL at seeded random moments: in each trial a worker, the coordinator or
//! both are killed once or twice while the study runs (or while it is being
//! created), restarted, and the study finishes. Every trial's designs equal the
//! undisturbed run's bit for bit, and every crash image of the database passes
//! SQLite's integrity check (`rotor-server backup`, which copies with VACUUM INTO
//! and checks the copy: a damaged page fails either step).
//!
//! The seed (default fixed, so that CI draws the same targets and moments each
//! run) is printed; `ROTOR_KILL_SEED=N` draws others, `ROTOR_KILL_TRIALS=N`
//! changes the number of trials (default 6).

use rotor_api::client::Client;
use rotor_e2e::{
    Rng, Server, Worker, analytic_study, backup, fingerprint, reference_run, wait_over,
    write_worker_config,
};
use std::path::Path;
use std::time::{Duration, Instant};

const TOKEN: &str = "kill-trials-token";

#[derive(Debug, Clone, Copy)]
enum Target {
    Worker,
    Coordinator,
    Both,
}

fn integrity_ok(db: &Path, scratch: &Path) {
    let copy = scratch.join(format!(
        "check-{}.db",
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos()
    ));
    let out = backup(db, &copy);
    assert!(
        out.status.success(),
        "integrity of {}: {}",
        db.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_file(copy);
}

#[test]
fn seeded_sigkills_leave_the_designs_bit_identical() {
    let seed: u64 = std::env::var("ROTOR_KILL_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_261_217);
    let trials: u64 = std::env::var("ROTOR_KILL_TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(6);
    eprintln!("kill trials: seed {seed} (ROTOR_KILL_SEED={seed} repeats it), {trials} trials");
    let mut rng = Rng(seed);
    let spec = analytic_study(10);
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_worker_config(dir.path(), &["--sleep-ms", "60"]);

    let reference = reference_run(dir.path(), TOKEN, &spec, &["--sleep-ms", "60"]);

    for trial in 0..trials {
        // The first trial always hits a coordinator; the rest draw.
        let target = match (trial, rng.below(3)) {
            (0, _) | (_, 1) => Target::Coordinator,
            (_, 0) => Target::Worker,
            _ => Target::Both,
        };
        let kills = 1 + rng.below(2);
        let db = dir.path().join(format!("trial-{trial}.db"));
        let mut server = Server::start(&db, TOKEN, &["--lease-ttl-ms", "1000"]);
        let addr = server.url.trim_start_matches("http://").to_string();
        let client = Client::new(&server.url, Some(TOKEN.into()));
        let mut worker = Worker::start(&server.url, TOKEN, &cfg, 2);
        let id = client.create_study(&spec).unwrap().id;
        let mut moments = Vec::new();
        for _ in 0..kills {
            let at = Duration::from_millis(50 + rng.below(900) as u64);
            moments.push(at);
            let t0 = Instant::now();
            while t0.elapsed() < at {
                std::thread::sleep(Duration::from_millis(5));
            }
            if matches!(target, Target::Worker | Target::Both) {
                worker.kill();
            }
            if matches!(target, Target::Coordinator | Target::Both) {
                server.kill();
                integrity_ok(&db, dir.path());
                server = Server::start(&db, TOKEN, &["--bind", &addr, "--lease-ttl-ms", "1000"]);
            }
            if matches!(target, Target::Worker | Target::Both) {
                worker = Worker::start(&server.url, TOKEN, &cfg, 2);
            }
        }
        let s = wait_over(&client, &id, Duration::from_secs(120));
        eprintln!(
            "trial {trial}: {target:?} killed at {moments:?}: {:?}, {} designs",
            s.state, s.designs_evaluated
        );
        assert_eq!(
            s.state,
            rotor_api::StudyState::Finished,
            "trial {trial} (seed {seed}): {s:?}"
        );
        assert_eq!(
            fingerprint(&client.designs(&id).unwrap()),
            reference,
            "trial {trial} (seed {seed}): {target:?} killed at {moments:?}"
        );
        drop(worker);
        server.kill();
        integrity_ok(&db, dir.path());
    }
}
