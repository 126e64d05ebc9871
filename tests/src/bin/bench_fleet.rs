//! A fleet of worker cores, simulated, against one real coordinator (issue 19):
//! how busy can one `rotor-server` keep N cores running S studies?
//!
//! `rotor-bench-fleet [--cores 16,64,256,1024] [--studies 32] [--seconds 15]
//! [--slots-per-worker 8] [--kind optimize|sweep] [--granularity auto,stages]`
//!
//! It starts `rotor-server` (the one next to this binary) on a temporary SQLite
//! file and keeps S studies running (case 1 and case 3 alternately; a finished
//! one is replaced). N simulated cores, grouped into workers of K slots, lease and
//! complete jobs over HTTP as `rotor-worker --concurrency K` does (one lease
//! request for the free slots, one completion request for the finished jobs), but
//! instead of computing they sleep for the job's duration. The durations are the
//! real ones of each stage on this machine, measured in this process at start
//! (`rotor_physics::recipe`, the baseline design of each study file, median of 5);
//! the outputs of the trim, stability and perturbation jobs are those real outputs (the
//! coordinator checks their shape), and the assembly answers an analytic
//! evaluation of the design's variables with the study's constraint names, so the
//! optimizer moves as it would. `--kind sweep` submits sweeps instead (every
//! design of a study leasable at once): the coordinator's own limit. The simulated
//! workers lease every kind, `condition` jobs included (one whole evaluation: the
//! sum of the stages' durations, answered like the assembly), and say their slots,
//! so the coordinator's `--job-granularity` (each value of `--granularity`, one
//! table each, default `auto`) decides how designs are cut.
//!
//! For each N it prints the slots' utilization (busy time / (N × window), after a
//! 2 s warm-up), the bound on it that the studies' own parallelism sets (each
//! optimization step's designs wait for the previous evaluation), the
//! coordinator's CPU time per completed job (from /proc) and the lease request
//! latency (p50/p99, requests that returned jobs). Build in release:
//! `cargo build --release -p rotor-e2e -p rotor-server --bins`.

use rotor_api::client::Client;
use rotor_api::{JobKind, JobResult, LeaseRequest, Stage, StudySpec};
use rotor_e2e::Server;
use rotor_physics::recipe::{
    DesignContext, assemble_stage, perturb_stage, stability_stage, trim_stage,
};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

const TOKEN: &str = "fleet-bench-0123456789abcdef";

/// One study file's stage durations (s) and real intermediate outputs.
struct Profile {
    spec: StudySpec,
    trim_s: f64,
    stability_s: f64,
    perturb_s: Vec<f64>,
    assemble_s: f64,
    trim: serde_json::Value,
    stability: serde_json::Value,
    perturb: Vec<serde_json::Value>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn timed<T>(f: impl Fn() -> T) -> (T, f64) {
    let mut times = Vec::new();
    let mut out = None;
    for _ in 0..5 {
        let t = Instant::now();
        out = Some(f());
        times.push(t.elapsed().as_secs_f64());
    }
    (out.unwrap(), median(times))
}

fn profile(file: &str) -> Profile {
    let path = format!("{}/../studies/{file}", env!("CARGO_MANIFEST_DIR"));
    let spec = StudySpec::from_toml_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let ctx = DesignContext::new(&spec, &BTreeMap::new()).unwrap();
    let (trim, trim_s) = timed(|| trim_stage(&ctx).unwrap());
    let (stability, stability_s) = timed(|| stability_stage(&ctx, &trim).unwrap());
    let mut perturb = Vec::new();
    let mut perturb_s = Vec::new();
    for index in 0..rotor_api::PERTURBATIONS {
        let (p, s) = timed(|| perturb_stage(&ctx, &trim, index).unwrap());
        perturb.push(p);
        perturb_s.push(s);
    }
    let (_, assemble_s) = timed(|| assemble_stage(&spec, &trim, &stability, &perturb).unwrap());
    Profile {
        trim: serde_json::to_value(&trim).unwrap(),
        stability: serde_json::to_value(&stability).unwrap(),
        perturb: perturb
            .iter()
            .map(|p| serde_json::to_value(p).unwrap())
            .collect(),
        spec,
        trim_s,
        stability_s,
        perturb_s,
        assemble_s,
    }
}

impl Profile {
    /// Work and longest chain of one design (s): the trim, then the stability
    /// and the ten perturbations in parallel, then the assembly.
    fn design(&self) -> (f64, f64) {
        let p: f64 = self.perturb_s.iter().sum();
        let longest = self
            .perturb_s
            .iter()
            .copied()
            .fold(self.stability_s, f64::max);
        (
            self.trim_s + self.stability_s + p + self.assemble_s,
            self.trim_s + longest + self.assemble_s,
        )
    }

    fn duration(&self, stage: Stage) -> f64 {
        match stage {
            Stage::Trim => self.trim_s,
            Stage::Stability => self.stability_s,
            Stage::Perturb { index } => self.perturb_s[index as usize],
            Stage::Condition => self.design().0,
            _ => self.assemble_s,
        }
    }

    /// The job's answer: a real intermediate output, or an analytic evaluation.
    fn output(&self, stage: Stage, input: &serde_json::Value) -> serde_json::Value {
        match stage {
            Stage::Trim => self.trim.clone(),
            Stage::Stability => self.stability.clone(),
            Stage::Perturb { index } => self.perturb[index as usize].clone(),
            _ => {
                let vars = &input["design"]["variables"];
                let mut r2 = 0.0;
                let mut f = 0.01;
                for v in &self.spec.design_variables {
                    let span = (v.bounds.upper - v.bounds.lower).abs().max(1e-12);
                    let u = (vars[&v.name].as_f64().unwrap_or(v.baseline) - v.baseline) / span;
                    r2 += u * u;
                    f += (u - 0.2).powi(2);
                }
                let constraints: Vec<_> = self
                    .spec
                    .behaviour_constraint_names()
                    .into_iter()
                    .enumerate()
                    .map(|(j, name)| {
                        serde_json::json!({"name": name, "value": r2 - 0.3 - 0.05 * j as f64})
                    })
                    .collect();
                let feasible = constraints.iter().all(|c| c["value"].as_f64() <= Some(0.0));
                serde_json::json!({"objective": f, "constraints": constraints,
                    "feasible": feasible, "diagnostics": {"needs_restoration": false}})
            }
        }
    }
}

/// A sweep of `file`'s first design variable over 24 levels.
fn sweep_of(spec: &StudySpec) -> StudySpec {
    let mut s = spec.clone();
    let v = &s.design_variables[0];
    let levels: Vec<f64> = (0..24)
        .map(|k| v.bounds.lower + (v.bounds.upper - v.bounds.lower) * k as f64 / 23.0)
        .collect();
    let sweep =
        serde_json::json!({"kind": "grid", "parameters": [{"name": v.name, "levels": levels}]});
    s.sweep = Some(serde_json::from_value(sweep).unwrap());
    s.validate().expect("sweep valid");
    s
}

/// CPU seconds (user + system) of process `pid`.
fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<f64> = after
        .split_whitespace()
        .filter_map(|x| x.parse().ok())
        .collect();
    // Fields 14 and 15 (utime, stime) are the 12th and 13th after the state.
    let ticks = unsafe { libc::sysconf(libc::_SC_CLK_TCK) } as f64;
    (f.get(10).unwrap_or(&0.0) + f.get(11).unwrap_or(&0.0)) / ticks
}

struct Tally {
    busy_s: f64,
    jobs: usize,
    /// Designs evaluated (their `assemble` or `condition` job done).
    designs: usize,
    lease_s: Vec<f64>,
}

/// One simulated worker of `slots` cores until `stop`.
fn worker(
    url: String,
    id: usize,
    slots: usize,
    profiles: Arc<Vec<(String, Profile)>>,
    stop: Arc<AtomicBool>,
    window: (Instant, Instant),
) -> Tally {
    let c = Client::new(&url, Some(TOKEN.into()));
    let req = LeaseRequest {
        worker_id: format!("sim-{id}").into(),
        kinds: JobKind::ALL.to_vec(),
        max_jobs: None,
        analysis: Some("fleet-sim".into()),
        slots: Some(slots as u32),
    };
    let mut running: Vec<(Instant, Instant, JobResult, bool)> = Vec::new();
    let mut t = Tally {
        busy_s: 0.0,
        jobs: 0,
        designs: 0,
        lease_s: Vec::new(),
    };
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        let (done, still): (Vec<_>, Vec<_>) =
            running.into_iter().partition(|(_, f, _, _)| *f <= now);
        running = still;
        if !done.is_empty() {
            let results: Vec<JobResult> = done.iter().map(|(_, _, r, _)| r.clone()).collect();
            if c.complete_batch(&results).is_err() {
                break;
            }
            for (s, f, _, last) in &done {
                t.designs += usize::from(*last);
                let (a, b) = ((*s).max(window.0), (*f).min(window.1));
                if b > a {
                    t.busy_s += (b - a).as_secs_f64();
                }
                t.jobs += 1;
            }
        }
        let free = slots - running.len();
        let next = running.iter().map(|(_, f, _, _)| *f).min();
        if free == 0 {
            if let Some(f) = next {
                std::thread::sleep(f.saturating_duration_since(Instant::now()));
            }
            continue;
        }
        let wait = next.map_or(Duration::from_millis(100), |f| {
            f.saturating_duration_since(Instant::now())
                .min(Duration::from_millis(100))
        });
        let t0 = Instant::now();
        let Ok(leases) = c.lease_batch(&req, free as u32, wait) else {
            break;
        };
        if !leases.is_empty() {
            t.lease_s.push(t0.elapsed().as_secs_f64());
        }
        let start = Instant::now();
        for l in leases {
            let stage: Stage =
                serde_json::from_value(l.job.input["stage"].clone()).unwrap_or(Stage::Assemble);
            let study = l.job.input["study"]["name"].as_str().unwrap_or("");
            let p = &profiles
                .iter()
                .find(|(name, _)| study.starts_with(name.as_str()))
                .unwrap_or(&profiles[0])
                .1;
            let finish = start + Duration::from_secs_f64(p.duration(stage));
            let output = p.output(stage, &l.job.input);
            running.push((
                start,
                finish,
                JobResult {
                    lease_id: l.lease_id,
                    job_id: l.job.id,
                    worker_id: req.worker_id.clone(),
                    output,
                    run_us: None,
                },
                matches!(stage, Stage::Assemble | Stage::Condition),
            ));
        }
    }
    t
}

fn arg<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(String::as_str)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!(
            "{}",
            include_str!("bench_fleet.rs")
                .lines()
                .take_while(|l| l.starts_with("//!"))
                .map(|l| l.trim_start_matches("//!").trim_start())
                .collect::<Vec<_>>()
                .join("\n")
        );
        return;
    }
    let cores: Vec<usize> = arg(&args, "--cores")
        .unwrap_or("16,64,256,1024")
        .split(',')
        .filter_map(|c| c.trim().parse().ok())
        .collect();
    let studies: usize = arg(&args, "--studies")
        .and_then(|s| s.parse().ok())
        .unwrap_or(32);
    let seconds: f64 = arg(&args, "--seconds")
        .and_then(|s| s.parse().ok())
        .unwrap_or(15.0);
    let per_worker: usize = arg(&args, "--slots-per-worker")
        .and_then(|s| s.parse().ok())
        .unwrap_or(8)
        .clamp(1, 64);
    let sweep = match arg(&args, "--kind").unwrap_or("optimize") {
        "optimize" => false,
        "sweep" => true,
        other => {
            eprintln!("--kind takes optimize or sweep, not {other:?}");
            std::process::exit(2);
        }
    };
    let granularities: Vec<String> = arg(&args, "--granularity")
        .unwrap_or("auto")
        .split(',')
        .map(|g| g.trim().to_string())
        .collect();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let profiles: Vec<(String, Profile)> = ["case1-soft-inplane.toml", "case3-starting-set.toml"]
        .iter()
        .map(|f| {
            let p = profile(f);
            (p.spec.name.clone(), p)
        })
        .collect();
    println!(
        "machine: {} cores, load {}; {studies} {} studies, {seconds} s per row, {per_worker} slots per worker",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" "),
        if sweep { "sweep" } else { "optimization" }
    );
    for (name, p) in &profiles {
        let (w, l) = p.design();
        println!(
            "  {name}: trim {:.1} ms, perturbation {:.1} ms (median of the ten), assembly {:.2} ms; a design {:.1} ms of work, {:.1} ms chain",
            p.trim_s * 1e3,
            median(p.perturb_s.clone()) * 1e3,
            p.assemble_s * 1e3,
            w * 1e3,
            l * 1e3
        );
    }
    let (w, l) = profiles
        .iter()
        .map(|(_, p)| p.design())
        .fold((0.0, 0.0), |a, d| (a.0 + d.0 / 2.0, a.1 + d.1 / 2.0));
    let profiles = Arc::new(profiles);
    for granularity in &granularities {
        println!("job granularity {granularity}:");
        println!(
            "{:>6} {:>12} {:>12} {:>10} {:>10} {:>14} {:>16}",
            "cores",
            "utilization",
            "study bound",
            "jobs/s",
            "designs/s",
            "coord CPU/job",
            "lease p50/p99"
        );
        for &n in &cores {
            let dir = tempfile::tempdir().unwrap();
            let server = Server::start(
                &dir.path().join("fleet.db"),
                TOKEN,
                &["--job-granularity", granularity],
            );
            let client = Client::new(&server.url, Some(TOKEN.into()));
            let spec = |k: usize| {
                let mut s = profiles[k % profiles.len()].1.spec.clone();
                if sweep {
                    s = sweep_of(&s);
                }
                s.name = format!("{}-{k}", s.name);
                s
            };
            let mut live: Vec<String> = (0..studies)
                .map(|k| client.create_study(&spec(k)).unwrap().id)
                .collect();
            let mut next = studies;
            let t0 = Instant::now();
            let window = (
                t0 + Duration::from_secs(2),
                t0 + Duration::from_secs_f64(2.0 + seconds),
            );
            let stop = Arc::new(AtomicBool::new(false));
            let workers = n.div_ceil(per_worker);
            let handles: Vec<_> = (0..workers)
                .map(|w| {
                    let slots = per_worker.min(n - w * per_worker);
                    let (url, p, s) = (server.url.clone(), profiles.clone(), stop.clone());
                    std::thread::spawn(move || worker(url, w, slots, p, s, window))
                })
                .collect();
            let mut cpu_at_start = None;
            while Instant::now() < window.1 {
                std::thread::sleep(Duration::from_millis(250));
                if Instant::now() >= window.0 && cpu_at_start.is_none() {
                    cpu_at_start = Some(cpu_seconds(server.child.id()));
                }
                for id in live.iter_mut() {
                    if client.study(id).is_ok_and(|s| s.state.is_over()) {
                        *id = client.create_study(&spec(next)).unwrap().id;
                        next += 1;
                    }
                }
            }
            let cpu_window = cpu_seconds(server.child.id()) - cpu_at_start.unwrap_or(0.0);
            let elapsed = t0.elapsed().as_secs_f64();
            stop.store(true, Ordering::Relaxed);
            let (mut busy, mut jobs, mut designs, mut lease) = (0.0, 0, 0, Vec::new());
            for h in handles {
                let t = h.join().unwrap();
                busy += t.busy_s;
                jobs += t.jobs;
                designs += t.designs;
                lease.extend(t.lease_s);
            }
            lease.sort_by(f64::total_cmp);
            let q = |f: f64| {
                lease
                    .get(((lease.len() as f64 - 1.0) * f) as usize)
                    .copied()
                    .unwrap_or(0.0)
                    * 1e3
            };
            let util = busy / (n as f64 * seconds);
            let bound = if sweep {
                1.0
            } else {
                (studies as f64 * w / l / n as f64).min(1.0)
            };
            let rate = jobs as f64 / elapsed;
            println!(
                "{n:>6} {:>11.1}% {:>11.1}% {rate:>10.0} {:>10.0} {:>11.3} ms {:>16}",
                util * 100.0,
                bound * 100.0,
                designs as f64 / elapsed,
                cpu_window / (rate * seconds).max(1.0) * 1e3,
                format!("{:.1}/{:.1} ms", q(0.5), q(0.99))
            );
        }
    }
}
