//! A network partition, for real: a worker on its own network namespace (its own
//! "host", joined to the coordinator's by a veth pair; no traffic leaves the
//! machine) is cut off mid-lease. Its lease expires, another worker finishes the
//! job, the link heals, the late result is refused (`lease_expired`), and the final
//! designs equal an undisturbed run's.
//!
//! Needs root and iproute2 (`ip netns`). Elsewhere it is skipped with a message,
//! unless `ROTOR_REQUIRE_ROOT_TESTS=1` (CI sets it), which makes a missing capability a
//! failure.

use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_study, binaries, fingerprint, metric, reference_run,
    root_tests_allowed, wait_over, wait_until, write_worker_config,
};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TOKEN: &str = "partition-test-token";

fn ip(args: &[&str]) -> bool {
    Command::new("ip")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn ip_ok(args: &[&str]) {
    let out = Command::new("ip").args(args).output().expect("ip runs");
    assert!(
        out.status.success(),
        "ip {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A namespace `ns` joined to this one by a veth pair: host side `host_if` with
/// 10.78.x.1, namespace side with 10.78.x.2. Removed on drop.
struct Host {
    ns: String,
    host_if: String,
}

impl Host {
    fn new(tag: u32) -> Option<Host> {
        let ns = format!("rotor-part-{tag}");
        let host_if = format!("rph{tag}");
        let peer_if = format!("rpn{tag}");
        let _ = ip(&["netns", "del", &ns]);
        if !ip(&["netns", "add", &ns]) {
            return None;
        }
        let h = Host {
            ns: ns.clone(),
            host_if: host_if.clone(),
        };
        ip_ok(&[
            "link", "add", &host_if, "type", "veth", "peer", "name", &peer_if,
        ]);
        ip_ok(&["link", "set", &peer_if, "netns", &ns]);
        ip_ok(&["addr", "add", "10.78.0.1/30", "dev", &host_if]);
        ip_ok(&["link", "set", &host_if, "up"]);
        ip_ok(&["-n", &ns, "addr", "add", "10.78.0.2/30", "dev", &peer_if]);
        ip_ok(&["-n", &ns, "link", "set", &peer_if, "up"]);
        ip_ok(&["-n", &ns, "link", "set", "lo", "up"]);
        Some(h)
    }

    fn cut(&self) {
        ip_ok(&["link", "set", &self.host_if, "down"]);
    }

    fn heal(&self) {
        ip_ok(&["link", "set", &self.host_if, "up"]);
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        let _ = ip(&["link", "del", &self.host_if]);
        let _ = ip(&["netns", "del", &self.ns]);
    }
}

#[test]
fn a_partitioned_worker_loses_its_lease_and_its_late_result_is_refused() {
    if !root_tests_allowed("add network namespaces") {
        return;
    }
    let host = Host::new(std::process::id() % 10_000).expect("`ip netns add` fails as root");
    let dir = tempfile::tempdir().unwrap();
    let spec = analytic_study(8);

    // The undisturbed run.
    let reference = reference_run(dir.path(), TOKEN, &spec, &[]);

    // The coordinator listens on every address: loopback for the local worker,
    // 10.78.0.1 for the other host. Short leases, so that the cut shows quickly.
    let server = Server::start(
        &dir.path().join("part.db"),
        TOKEN,
        &["--bind", "0.0.0.0:0", "--lease-ttl-ms", "1500"],
    );
    let port = server.url.rsplit(':').next().unwrap().to_string();
    let local_url = format!("http://127.0.0.1:{port}");
    let remote_url = format!("http://10.78.0.1:{port}");
    let client = Client::new(&local_url, Some(TOKEN.into()));

    // The remote worker alone first, with slow jobs (3 s each), so that it holds
    // the first lease when the link is cut.
    let slow = dir.path().join("slow");
    std::fs::create_dir_all(&slow).unwrap();
    let slow_cfg = write_worker_config(&slow, &["--sleep-ms", "3000"]);
    let log_path = dir.path().join("cut-off.log");
    let mut remote = Command::new("ip")
        .args(["netns", "exec", &host.ns])
        .arg(&binaries().worker)
        .args([
            "--server",
            &remote_url,
            "--worker-id",
            "cut-off",
            "--lease-wait-ms",
            "500",
        ])
        .arg("--config")
        .arg(&slow_cfg)
        .env("ROTOR_TOKEN", TOKEN)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log_path).unwrap())
        .spawn()
        .unwrap();
    let id = client.create_study(&spec).unwrap().id;
    let t0 = Instant::now();
    loop {
        let s: serde_json::Value = client.get_json(&format!("/v1/studies/{id}")).unwrap();
        if s["jobs"]["leased"].as_i64().unwrap_or(0) >= 1 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(30), "no lease: {s}");
        std::thread::sleep(Duration::from_millis(20));
    }
    host.cut();
    let cut_at = Instant::now();

    // The lease expires; a local worker takes the job over and the study goes on.
    let cfg = write_worker_config(dir.path(), &[]);
    let _local = Worker::start(&local_url, TOKEN, &cfg, 2);
    wait_until(&client, &id, Duration::from_secs(60), |s| {
        s.designs_evaluated >= 2
    });
    assert!(metric(&client, "rotor_lease_expiries_total") >= 1.0);
    // Past the remote job's end (3 s): its result is waiting to be posted.
    std::thread::sleep(Duration::from_secs(4).saturating_sub(cut_at.elapsed()));
    host.heal();

    // The late result is refused once the link is back.
    let t0 = Instant::now();
    let refused = loop {
        let log = std::fs::read_to_string(&log_path).unwrap_or_default();
        if log.contains("result refused") && log.contains("lease_expired") {
            break true;
        }
        if t0.elapsed() > Duration::from_secs(30) {
            break false;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let s = wait_over(&client, &id, Duration::from_secs(120));
    let _ = remote.kill();
    let _ = remote.wait();
    let log = std::fs::read_to_string(&log_path).unwrap_or_default();
    assert!(
        refused,
        "no refusal of the late result in the cut-off worker's log:\n{log}"
    );
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    let designs = client.designs(&id).unwrap();
    assert_eq!(fingerprint(&designs), reference);
    // The job the cut-off worker held was finished by another worker.
    let first: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    let jobs = first["jobs"].as_array().unwrap();
    assert!(
        jobs.iter().all(|j| j["worker_id"] != "cut-off")
            && jobs.iter().any(|j| j["attempts"].as_i64() >= Some(2)),
        "{jobs:?}"
    );
}
