//! Coordinator throughput: jobs per second through lease + complete, with 1, 2 and 8
//! workers, and the 99th-percentile lease latency.
//!
//! `rotor-bench-service [--jobs N] [--repeat R] [--max-jobs C] [--complete batch|single]
//! [--workers 1,2,8] [--json]`. Starts `rotor-server` on a temporary SQLite file, submits studies
//! of one-job designs (an external analysis with a given starting set), and runs
//! worker threads whose analysis is a no-op: each leases up to C jobs in one request
//! (`max_jobs`, default 8; as a `rotor-worker --concurrency C` with all its slots
//! free), answers each at once and posts the results: all of them in one
//! `POST /v1/jobs/complete` (`batch`, the default: a worker's poster finds them all
//! finished), or one request each (`single`), so the figure is the coordinator's own
//! cost (HTTP, SQLite transactions, the optimizer call after each evaluation). Each
//! worker count runs R times (fresh database each); it prints the median jobs/s and
//! the lease latency percentiles over all runs, and checks that every study finished
//! with every design evaluated. `--json` adds one last line, a JSON object with each
//! run's jobs/s (for `bench/optuna_compare.py`). Build it in release
//! (`cargo build --release -p rotor-e2e -p rotor-server --bins`): it starts the
//! `rotor-server` next to itself.

use rotor_api::client::Client;
use rotor_api::study::StartingSet;
use rotor_api::{JobResult, Lease, LeaseRequest};
use rotor_e2e::{Server, analytic_study};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

const TOKEN: &str = "bench-0123456789abcdef";
const PER_STUDY: usize = 50;

fn study(k: usize) -> rotor_api::StudySpec {
    let mut s = analytic_study(PER_STUDY as u32);
    s.name = format!("bench-{k}");
    s.design_variables.truncate(1);
    s.design_variables[0].name = "x1".into();
    if let rotor_api::study::AnalysisChoice::External(e) = &mut s.analysis {
        e.constraints = 0;
    }
    s.optimizer.starting_set = StartingSet::Given(
        (0..PER_STUDY)
            .map(|i| BTreeMap::from([("x1".to_string(), -2.0 + 4.0 * i as f64 / PER_STUDY as f64)]))
            .collect(),
    );
    s.validate().expect("bench study valid");
    s
}

const HELP: &str = "rotor-bench-service [--jobs N (2000)] [--repeat R (3)] [--max-jobs C (8)] \
[--complete batch|single (batch)] [--workers LIST (1,2,8)] [--json]
Jobs per second through a rotor-server (lease plus complete) with a no-op analysis;
median and range over R runs per worker count, lease and completion latency percentiles.
--json: a last line with one JSON object (each run's jobs/s, the percentiles, the load).
The coordinator logs at ROTOR_SERVER_LOG (default warn) to stderr.";

/// One worker's no-op answer to a lease.
fn answer(lease: Lease, worker_id: &rotor_api::WorkerId) -> JobResult {
    let x = lease.job.input["design"]["variables"]["x1"]
        .as_f64()
        .unwrap_or(0.0);
    JobResult {
        lease_id: lease.lease_id,
        job_id: lease.job.id,
        worker_id: worker_id.clone(),
        output: serde_json::json!({"objective": x * x, "constraints": [], "feasible": true}),
        run_us: None,
    }
}

/// One run: jobs/s, and the lease and complete latencies (s; per request).
fn run(workers: usize, jobs: usize, max_jobs: u32, batch: bool) -> (f64, Vec<f64>, Vec<f64>) {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("bench.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let studies = jobs.div_ceil(PER_STUDY);
    for k in 0..studies {
        client.create_study(&study(k)).unwrap();
    }
    let total = studies * PER_STUDY;
    let done = Arc::new(AtomicUsize::new(0));
    let t0 = Instant::now();
    let handles: Vec<_> = (0..workers)
        .map(|w| {
            let url = server.url.clone();
            let done = done.clone();
            std::thread::spawn(move || {
                let c = Client::new(&url, Some(TOKEN.into()));
                let req = LeaseRequest {
                    worker_id: format!("bench-{w}").into(),
                    kinds: vec![],
                    max_jobs: None,
                    analysis: None,
                    slots: None,
                };
                let mut lat = Vec::new();
                let mut clat = Vec::new();
                while done.load(Ordering::Relaxed) < total {
                    let t = Instant::now();
                    let leases = c
                        .lease_batch(&req, max_jobs, Duration::from_millis(200))
                        .unwrap();
                    if leases.is_empty() {
                        continue;
                    }
                    lat.push(t.elapsed().as_secs_f64());
                    let n = leases.len();
                    let results: Vec<JobResult> = leases
                        .into_iter()
                        .map(|l| answer(l, &req.worker_id))
                        .collect();
                    if batch {
                        let t = Instant::now();
                        let a = c.complete_batch(&results).unwrap();
                        clat.push(t.elapsed().as_secs_f64());
                        assert!(a.results.iter().all(|i| i.status.is_stored()), "{a:?}");
                    } else {
                        for r in &results {
                            let t = Instant::now();
                            c.complete(r).unwrap();
                            clat.push(t.elapsed().as_secs_f64());
                        }
                    }
                    done.fetch_add(n, Ordering::Relaxed);
                }
                (lat, clat)
            })
        })
        .collect();
    let (mut lat, mut clat) = (Vec::new(), Vec::new());
    for h in handles {
        let (l, c) = h.join().unwrap();
        lat.extend(l);
        clat.extend(c);
    }
    let secs = t0.elapsed().as_secs_f64();
    let mut sorted = clat.clone();
    sorted.sort_by(f64::total_cmp);
    for st in client
        .get_json::<Vec<serde_json::Value>>("/v1/studies")
        .unwrap()
    {
        assert_eq!(st["state"], "finished", "{st}");
        assert_eq!(st["designs_evaluated"], PER_STUDY as i64, "{st}");
    }
    let metrics = client.get_text("/metrics").unwrap();
    let m = |name: &str| {
        metrics
            .lines()
            .find_map(|l| {
                l.strip_prefix(name)
                    .and_then(|v| v.trim().parse::<f64>().ok())
            })
            .unwrap_or(0.0)
    };
    eprintln!(
        "  {workers} workers: complete p50 {:.2} ms, p99 {:.2} ms; {} optimizer calls, {:.2} s of {secs:.2} s in the optimizer",
        percentile(&sorted, 0.5),
        percentile(&sorted, 0.99),
        m("rotor_optimizer_steps_total"),
        m("rotor_optimizer_seconds_total")
    );
    (total as f64 / secs, lat, clat)
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() as f64 - 1.0) * q).round() as usize] * 1e3
}

fn arg(args: &[String], name: &str, default: usize) -> usize {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return;
    }
    let batch = match args
        .iter()
        .position(|a| a == "--complete")
        .map(|i| args.get(i + 1))
    {
        None => true,
        Some(Some(m)) if m == "batch" => true,
        Some(Some(m)) if m == "single" => false,
        Some(m) => {
            eprintln!("--complete takes batch or single, not {m:?}\n{HELP}");
            std::process::exit(2);
        }
    };
    let worker_counts: Vec<usize> = args
        .iter()
        .position(|a| a == "--workers")
        .and_then(|i| args.get(i + 1))
        .map(|l| l.split(',').filter_map(|w| w.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1, 2, 8]);
    let jobs = arg(&args, "--jobs", 2000);
    let repeat = arg(&args, "--repeat", 3).max(1);
    let max_jobs =
        arg(&args, "--max-jobs", 8).clamp(1, rotor_api::MAX_JOBS_PER_LEASE as usize) as u32;
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let json = args.iter().any(|a| a == "--json");
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load_start = load_avg(&load);
    let mut rows = Vec::new();
    println!(
        "machine: {cores} cores, load average {}; {jobs} jobs per run, {repeat} runs per row, up to {max_jobs} jobs per lease request, completions {}",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" "),
        if batch { "batched" } else { "one per request" }
    );
    println!(
        "{:>8} {:>16} {:>14} {:>14} {:>17}",
        "workers", "jobs/s median", "jobs/s range", "lease p50/p99", "complete p50/p99"
    );
    for workers in worker_counts {
        let mut rates = Vec::new();
        let (mut lat, mut clat) = (Vec::new(), Vec::new());
        for _ in 0..repeat {
            let (rate, l, c) = run(workers, jobs, max_jobs, batch);
            rates.push(rate);
            lat.extend(l);
            clat.extend(c);
        }
        let runs = rates.clone();
        rates.sort_by(f64::total_cmp);
        lat.sort_by(f64::total_cmp);
        clat.sort_by(f64::total_cmp);
        println!(
            "{workers:>8} {:>16.0} {:>14} {:>14} {:>17}",
            rates[rates.len() / 2],
            format!("{:.0}-{:.0}", rates[0], rates[rates.len() - 1]),
            format!(
                "{:.2}/{:.2} ms",
                percentile(&lat, 0.5),
                percentile(&lat, 0.99)
            ),
            format!(
                "{:.2}/{:.2} ms",
                percentile(&clat, 0.5),
                percentile(&clat, 0.99)
            ),
        );
        rows.push(serde_json::json!({
            "workers": workers,
            "jobs_per_s": runs,
            "median": rates[rates.len() / 2],
            "lease_ms_p50_p99": [percentile(&lat, 0.5), percentile(&lat, 0.99)],
            "complete_ms_p50_p99": [percentile(&clat, 0.5), percentile(&clat, 0.99)],
        }));
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "load average at the end: {}",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    if json {
        let out = serde_json::json!({
            "unit": "job: one lease, a no-op answer and its completion (a one-job design)",
            "cores": cores,
            "jobs": jobs,
            "max_jobs": max_jobs,
            "batch": batch,
            "load_start": load_start,
            "load_end": load_avg(&load),
            "rows": rows,
        });
        println!("{out}");
    }
}

/// The three load averages of `/proc/loadavg`.
fn load_avg(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .take(3)
        .filter_map(|v| v.parse().ok())
        .collect()
}
