//! The coordinator's disk fills up mid-study: its database on a small tmpfs, a
//! filler file takes the rest. Writes are answered 507 `storage_full` (JSON),
//! reads go on, nothing stored is lost; once the filler is removed the study
//! finishes with the designs of an undisturbed run, and the database passes its
//! integrity check.
//!
//! Needs root (mount). Elsewhere it is skipped with a message, unless
//! `ROTOR_REQUIRE_ROOT_TESTS=1` (CI sets it as root).

use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_study, backup, fingerprint, reference_run, root_tests_allowed,
    wait_over, wait_until, write_worker_config,
};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

const TOKEN: &str = "disk-full-test-token";

/// A tmpfs of `size` at `at`, unmounted on drop.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(at: &Path, size: &str) -> Option<Tmpfs> {
        std::fs::create_dir_all(at).ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(at)
            .status()
            .is_ok_and(|s| s.success());
        ok.then(|| Tmpfs(at.to_path_buf()))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
    }
}

/// Writes `path` until the file system is full; returns the bytes written.
fn fill(path: &Path) -> u64 {
    let mut f = std::fs::File::create(path).unwrap();
    let block = vec![0xA5u8; 64 * 1024];
    let mut n = 0u64;
    loop {
        match f.write(&block) {
            Ok(0) | Err(_) => break,
            Ok(k) => n += k as u64,
        }
    }
    // Whatever is left below a block.
    while f.write(&[0u8; 512]).is_ok_and(|k| k > 0) {
        n += 512;
    }
    let _ = f.sync_all();
    n
}

#[test]
fn a_full_disk_answers_507_loses_nothing_and_the_study_finishes_once_freed() {
    if !root_tests_allowed("mount a tmpfs") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let fs = Tmpfs::mount(&dir.path().join("mnt"), "8m").expect("mount fails as root");
    let spec = analytic_study(10);
    let reference = reference_run(dir.path(), TOKEN, &spec, &[]);

    let db = fs.0.join("rotor.db");
    let server = Server::start(&db, TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&spec).unwrap().id;
    let cfg = write_worker_config(dir.path(), &["--sleep-ms", "100"]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
    wait_until(&client, &id, Duration::from_secs(60), |s| {
        s.designs_evaluated >= 2
    });

    let filler = fs.0.join("filler");
    let n = fill(&filler);
    assert!(n > 0);
    // A write: 507 with the JSON error.
    let e = client.create_study(&spec).unwrap_err();
    assert_eq!(e.status(), Some(507), "{e}");
    assert_eq!(e.code(), Some("storage_full"), "{e}");
    // While full, the study stalls but reads go on and show nothing lost.
    std::thread::sleep(Duration::from_secs(2));
    let during = client.study(&id).unwrap();
    assert_eq!(during.state, rotor_api::StudyState::Running, "{during:?}");
    assert!(during.designs_evaluated >= 2, "{during:?}");
    let stored_during = client.designs(&id).unwrap();
    assert!(client.get_text("/healthz").is_ok());

    // Space freed: the study finishes as if nothing happened.
    std::fs::remove_file(&filler).unwrap();
    let s = wait_over(&client, &id, Duration::from_secs(120));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    let designs = client.designs(&id).unwrap();
    assert_eq!(fingerprint(&designs), reference);
    // What was stored during the fill is unchanged in the final designs.
    for d in stored_during.iter().filter(|d| d.objective.is_some()) {
        assert_eq!(
            fingerprint(std::slice::from_ref(d)),
            fingerprint(std::slice::from_ref(&designs[d.index as usize]))
        );
    }
    // The second study was never created; the database is sound.
    let all: Vec<serde_json::Value> = client.get_json("/v1/studies").unwrap();
    assert_eq!(all.len(), 1);
    let copy = dir.path().join("check.db");
    let out = backup(&db, &copy);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    drop(server);
}
