//! Service overhead: the worker CPU a study spends per design through the
//! coordinator, against direct evaluations of the same designs, paired in one call.
//!
//! `rotor-bench-overhead [--study PATH] [--repeat R (2)] [--caches 8,0]`. Each
//! repeat runs the following, service first in even repeats and direct first (on
//! the previous repeat's designs) in odd ones, the cache sizes in reverse order:
//! - per cache size C of `--caches` (`rotor-worker --stage-cache C`; 0 = every job
//!   builds its own set-up, the worker before the cache): a `rotor-server` on a
//!   temporary database, the study submitted, one `rotor-worker --concurrency 1`
//!   until the study is over; the worker's CPU (user + system, `getrusage` of the
//!   reaped child);
//! - direct: one `rotor-worker evaluate STUDY --set VAR=VALUE ...` process per
//!   design of that study (the service's designs, values written round-trip exact),
//!   their summed CPU, and whether each objective equals the service's bit for bit.
//!
//! It prints each run's CPU, CPU per design and the ratio service / direct of the
//! same repeat, then the medians. Build it in release next to the binaries it runs:
//! `cargo build --release -p rotor-e2e -p rotor-server -p rotor-worker --bins`.

use rotor_api::StudySpec;
use rotor_api::client::Client;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const TOKEN: &str = "bench-0123456789abcdef";
const HELP: &str = "rotor-bench-overhead [--study PATH] [--repeat R (2)] [--caches LIST (8,0)]
Worker CPU per design through a rotor-server (one worker, --stage-cache C for each C)
against one `rotor-worker evaluate` process per design, paired in each repeat.";

/// CPU seconds (user + system) of the reaped children so far.
fn children_cpu() -> f64 {
    // SAFETY: getrusage writes into the struct we pass.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut u) };
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(u.ru_utime) + s(u.ru_stime)
}

fn bin(name: &str) -> PathBuf {
    rotor_e2e::target_dir().join(name)
}

fn start_server(db: &Path) -> (Child, String) {
    let mut child = Command::new(bin("rotor-server"))
        .arg("--db")
        .arg(db)
        .args(["--token", TOKEN, "--bind", "127.0.0.1:0"])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("rotor-server starts (build it in release next to this bench)");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .trim()
        .strip_prefix("listening on ")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .to_string();
    (child, url)
}

/// A design as the bench compares it: its variables (name, value) and objective.
type DesignPoint = (Vec<(String, f64)>, Option<f64>);

/// One study through the coordinator with one worker keeping `cache` set-ups:
/// the worker's CPU seconds and the designs (variables, objective).
fn service(spec: &StudySpec, cache: usize) -> (f64, Vec<DesignPoint>) {
    let dir = tempfile::tempdir().unwrap();
    let (mut server, url) = start_server(&dir.path().join("bench.db"));
    let client = Client::new(&url, Some(TOKEN.into()));
    let id = client.create_study(spec).expect("study submitted").id;
    let before = children_cpu();
    let mut worker = Command::new(bin("rotor-worker"))
        .args([
            "--server",
            &url,
            "--concurrency",
            "1",
            "--lease-wait-ms",
            "500",
        ])
        .args(["--stage-cache", &cache.to_string()])
        .env("ROTOR_TOKEN", TOKEN)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("rotor-worker starts");
    let t0 = Instant::now();
    while !client.study(&id).is_ok_and(|s| s.is_over()) {
        assert!(t0.elapsed() < Duration::from_secs(600), "study not over");
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: kill(2) on our own child with a valid signal.
    unsafe { libc::kill(worker.id() as libc::pid_t, libc::SIGTERM) };
    worker.wait().unwrap();
    let cpu = children_cpu() - before;
    let designs = client
        .designs(&id)
        .unwrap()
        .into_iter()
        .map(|d| (d.variables.into_iter().collect(), d.objective))
        .collect();
    let _ = server.kill();
    let _ = server.wait();
    (cpu, designs)
}

/// One `rotor-worker evaluate --json` per design: summed CPU seconds and how many
/// objectives equal the service's bit for bit.
fn direct(study: &Path, designs: &[DesignPoint]) -> (f64, usize) {
    let before = children_cpu();
    let mut same = 0;
    for (vars, objective) in designs {
        let mut cmd = Command::new(bin("rotor-worker"));
        cmd.arg("evaluate").arg(study).arg("--json");
        for (k, v) in vars {
            cmd.args(["--set", &format!("{k}={v:?}")]);
        }
        let out = cmd
            .stderr(Stdio::inherit())
            .output()
            .expect("evaluate runs");
        assert!(out.status.success(), "rotor-worker evaluate failed");
        let ev: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        if ev["objective"].as_f64().map(f64::to_bits) == objective.map(f64::to_bits) {
            same += 1;
        }
    }
    (children_cpu() - before, same)
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

fn main() {
    let mut study = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    ));
    let (mut repeat, mut caches) = (2usize, vec![8usize, 0]);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--study" => study = PathBuf::from(value()),
            "--repeat" => repeat = value().parse().expect("--repeat N"),
            "--caches" => {
                caches = value()
                    .split(',')
                    .map(|c| c.parse().expect("--caches 8,0"))
                    .collect()
            }
            _ => {
                println!("{HELP}");
                return;
            }
        }
    }
    let spec = StudySpec::from_toml_str(&std::fs::read_to_string(&study).unwrap()).unwrap();
    let mut ratios: Vec<Vec<f64>> = vec![Vec::new(); caches.len()];
    let (mut per_direct, mut per_service) = (Vec::new(), vec![Vec::new(); caches.len()]);
    let mut designs = Vec::new();
    for r in 0..repeat {
        // Even repeats: the service runs first (their designs feed the direct
        // run); odd repeats: direct first, on the designs of the last repeat.
        let direct_first = r % 2 == 1;
        let mut direct_cpu = 0.0;
        let mut run_direct = |designs: &Vec<_>| {
            let (cpu, same) = direct(&study, designs);
            println!(
                "repeat {r}: direct, {} evaluate processes: {cpu:.2} s CPU, {:.1} ms/design, {same}/{} objectives bit-equal to the service's",
                designs.len(),
                1e3 * cpu / designs.len() as f64,
                designs.len()
            );
            per_direct.push(1e3 * cpu / designs.len() as f64);
            cpu
        };
        if direct_first {
            direct_cpu = run_direct(&designs);
        }
        let mut runs = vec![0.0; caches.len()];
        let mut order: Vec<usize> = (0..caches.len()).collect();
        if direct_first {
            order.reverse();
        }
        for k in order {
            let (cpu, d) = service(&spec, caches[k]);
            println!(
                "repeat {r}: service, --stage-cache {}: {cpu:.2} s worker CPU, {} designs, {:.1} ms/design",
                caches[k],
                d.len(),
                1e3 * cpu / d.len() as f64
            );
            runs[k] = cpu;
            per_service[k].push(1e3 * cpu / d.len() as f64);
            designs = d;
        }
        if !direct_first {
            direct_cpu = run_direct(&designs);
        }
        for (k, s) in runs.iter().enumerate() {
            ratios[k].push(s / direct_cpu);
            println!(
                "repeat {r}: ratio service (--stage-cache {}) / direct = {:.3}",
                caches[k],
                s / direct_cpu
            );
        }
    }
    println!(
        "median direct: {:.1} ms CPU/design",
        median(per_direct.clone())
    );
    for (k, c) in caches.iter().enumerate() {
        println!(
            "median service --stage-cache {c}: {:.1} ms worker CPU/design, ratio {:.3} (repeats: {:?})",
            median(per_service[k].clone()),
            median(ratios[k].clone()),
            ratios[k]
                .iter()
                .map(|x| (x * 1000.0).round() / 1000.0)
                .collect::<Vec<_>>()
        );
    }
}
