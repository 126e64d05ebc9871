//! The dashboard's latency while a study runs: its pages, assets and data
//! endpoints, median and 99th percentile per route.
//!
//! `rotor-bench-dashboard [--studies N (1)] [--clients C (2)] [--pause-ms P (0)]`.
//! Starts `rotor-server` (a temporary database) and two `rotor-worker`s, submits
//! case 1 (the built-in analysis; N times one after another), and while each study
//! runs, C client threads request what an open dashboard requests, each as a
//! browser would: the shell `/`, `/studies/{id}`, `/studies/{id}/designs/0`, the
//! script and style (revalidated by ETag: 304), and with the token
//! `/v1/studies` and `/v1/studies/{id}/history` (each once fresh and once with
//! the previous answer's ETag, as the page polls) and `/v1/studies/{id}/designs/0`.
//! Prints the load average at the start and end, and per route the requests,
//! median and p99 (ms). Target: p99 under 50 ms. Build in release first
//! (`cargo build --release -p rotor-e2e -p rotor-server -p rotor-worker --bins`).

use rotor_api::client::Client;
use rotor_e2e::{Server, Worker, case1};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const TOKEN: &str = "bench-dashboard-0123456789";
const HELP: &str = "rotor-bench-dashboard [--studies N (1)] [--clients C (2)] [--pause-ms P (0)]
Latency of the dashboard's pages and data endpoints while case 1 runs (two workers):
median and p99 per route; target p99 < 50 ms.";

fn arg(args: &[String], name: &str, default: u64) -> u64 {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .unwrap_or_default()
        .split_whitespace()
        .take(3)
        .collect::<Vec<_>>()
        .join(" ")
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() as f64 - 1.0) * q).round() as usize]
}

type Samples = Arc<Mutex<BTreeMap<String, Vec<f64>>>>;

/// One client: the dashboard's requests in a loop until `stop`.
fn client(url: String, id: String, stop: Arc<AtomicBool>, samples: Samples, pause: Duration) {
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into();
    let mut tags: BTreeMap<String, String> = BTreeMap::new();
    let routes: Vec<(String, String, bool, bool)> = vec![
        // (label, path, token, conditional)
        ("page /".into(), "/".into(), false, false),
        (
            "page /studies/{id}".into(),
            format!("/studies/{id}"),
            false,
            false,
        ),
        (
            "page /studies/{id}/designs/0".into(),
            format!("/studies/{id}/designs/0"),
            false,
            false,
        ),
        (
            "asset app.js (304)".into(),
            "/assets/app.js".into(),
            false,
            true,
        ),
        (
            "asset app.css (304)".into(),
            "/assets/app.css".into(),
            false,
            true,
        ),
        ("GET /v1/studies".into(), "/v1/studies".into(), true, false),
        (
            "GET /v1/studies (If-None-Match)".into(),
            "/v1/studies".into(),
            true,
            true,
        ),
        (
            "GET /v1/studies/{id}/history".into(),
            format!("/v1/studies/{id}/history"),
            true,
            false,
        ),
        (
            "GET /v1/studies/{id}/history (If-None-Match)".into(),
            format!("/v1/studies/{id}/history"),
            true,
            true,
        ),
        (
            "GET /v1/studies/{id}/designs/0".into(),
            format!("/v1/studies/{id}/designs/0"),
            true,
            false,
        ),
    ];
    let mut local: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    while !stop.load(Ordering::Relaxed) {
        for (label, path, token, conditional) in &routes {
            let mut r = agent.get(format!("{url}{path}"));
            if *token {
                r = r.header("Authorization", format!("Bearer {TOKEN}"));
            }
            if *conditional && let Some(t) = tags.get(path) {
                r = r.header("If-None-Match", t);
            }
            let t0 = Instant::now();
            let mut resp = match r.call() {
                Ok(resp) => resp,
                Err(e) => panic!("{label}: {e}"),
            };
            let _ = resp.body_mut().with_config().limit(64 << 20).read_to_vec();
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let status = resp.status().as_u16();
            assert!(status == 200 || status == 304, "{label}: {status}");
            if let Some(t) = resp.headers().get("etag").and_then(|v| v.to_str().ok()) {
                tags.insert(path.clone(), t.to_string());
            }
            local.entry(label.clone()).or_default().push(ms);
            if !pause.is_zero() {
                std::thread::sleep(pause);
            }
        }
    }
    let mut all = samples.lock().unwrap();
    for (k, v) in local {
        all.entry(k).or_default().extend(v);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return;
    }
    let studies = arg(&args, "--studies", 1).max(1);
    let clients = arg(&args, "--clients", 2).max(1);
    let pause = Duration::from_millis(arg(&args, "--pause-ms", 0));
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!(
        "machine: {cores} cores, load average {} at the start; {studies} case-1 run(s), 2 workers, {clients} dashboard clients",
        load()
    );
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("bench.db"), TOKEN, &[]);
    let cfg = dir.path().join("none.toml");
    std::fs::write(&cfg, "").unwrap();
    let _workers: Vec<Worker> = (0..2)
        .map(|_| Worker::start(&server.url, TOKEN, &cfg, 1))
        .collect();
    let api = Client::new(&server.url, Some(TOKEN.into()));
    let samples: Samples = Arc::default();
    let mut busy = Duration::ZERO;
    for _ in 0..studies {
        let id = api.create_study(&case1()).unwrap().id;
        let stop = Arc::new(AtomicBool::new(false));
        let t0 = Instant::now();
        let threads: Vec<_> = (0..clients)
            .map(|_| {
                let (u, i, s, m) = (
                    server.url.clone(),
                    id.clone(),
                    stop.clone(),
                    samples.clone(),
                );
                std::thread::spawn(move || client(u, i, s, m, pause))
            })
            .collect();
        let s = loop {
            let s = api.study(&id).unwrap();
            if s.is_over() {
                break s;
            }
            std::thread::sleep(Duration::from_millis(100));
        };
        stop.store(true, Ordering::Relaxed);
        for t in threads {
            t.join().unwrap();
        }
        busy += t0.elapsed();
        assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
        assert_eq!(s.designs_evaluated, 23, "{s:?}");
    }
    println!(
        "studies ran {:.1} s in all under the clients; load average {} at the end",
        busy.as_secs_f64(),
        load()
    );
    println!(
        "{:<48} {:>8} {:>10} {:>10}",
        "route", "requests", "median ms", "p99 ms"
    );
    let mut all = Vec::new();
    let mut worst: f64 = 0.0;
    for (label, mut v) in std::mem::take(&mut *samples.lock().unwrap()) {
        v.sort_by(f64::total_cmp);
        let p99 = percentile(&v, 0.99);
        worst = worst.max(p99);
        println!(
            "{label:<48} {:>8} {:>10.2} {:>10.2}",
            v.len(),
            percentile(&v, 0.5),
            p99
        );
        all.extend(v);
    }
    all.sort_by(f64::total_cmp);
    println!(
        "{:<48} {:>8} {:>10.2} {:>10.2}",
        "all",
        all.len(),
        percentile(&all, 0.5),
        percentile(&all, 0.99)
    );
    println!(
        "target p99 < 50 ms on every route: {}",
        if worst < 50.0 { "met" } else { "NOT met" }
    );
}
