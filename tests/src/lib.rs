//! End-to-end test helpers: build and locate the binaries, start coordinator and
//! worker processes, write study files for the analytic external analysis.

pub mod findings;
pub mod golden;
pub mod webdriver;

use rotor_api::StudySpec;
use rotor_api::client::Client;
use rotor_api::study::{AnalysisChoice, Bounds, DesignVariable, ExternalAnalysis, VariableTarget};
use rotor_api::views::{DesignView, StudySummary};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The built binaries of the other packages.
pub struct Binaries {
    pub server: PathBuf,
    pub worker: PathBuf,
    pub rotor: PathBuf,
}

/// Builds `rotor-server`, `rotor` and `rotor-worker` once per test process (a nested
/// cargo build in the same target directory and profile) and returns their paths.
pub fn binaries() -> &'static Binaries {
    static B: OnceLock<Binaries> = OnceLock::new();
    B.get_or_init(|| {
        // The profile of the running executable: a release bench builds (or checks)
        // the release binaries it starts, not a whole debug build beside them.
        let release = target_dir().ends_with("release");
        let status = Command::new(env!("CARGO"))
            .args([
                "build",
                "-p",
                "rotor-server",
                "-p",
                "rotor-worker",
                "-p",
                "rotor-e2e",
                "--bins",
            ])
            .args(release.then_some("--release"))
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
            .status()
            .expect("cargo build runs");
        assert!(
            status.success(),
            "cargo build of the service binaries failed"
        );
        let dir = target_dir();
        let b = Binaries {
            server: dir.join("rotor-server"),
            worker: dir.join("rotor-worker"),
            rotor: dir.join("rotor"),
        };
        for p in [&b.server, &b.worker, &b.rotor] {
            assert!(p.exists(), "{} was not built", p.display());
        }
        b
    })
}

/// The directory of the built binaries: this executable's, or its parent when this
/// is a test binary in `deps/`.
pub fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    let dir = exe.parent().expect("exe dir");
    if dir.ends_with("deps") {
        dir.parent().expect("target dir").to_path_buf()
    } else {
        dir.to_path_buf()
    }
}

/// The analytic analysis binary (a binary of this crate).
pub fn analytic() -> PathBuf {
    binaries();
    target_dir().join("rotor-e2e-analytic")
}

/// A worker configuration naming the analytic command `analytic` (with `args`).
pub fn write_worker_config(dir: &Path, args: &[&str]) -> PathBuf {
    let p = dir.join("worker.toml");
    let args: Vec<String> = args.iter().map(|a| format!("{a:?}")).collect();
    std::fs::write(
        &p,
        format!(
            "[commands.analytic]\nprogram = {:?}\nargs = [{}]\ntimeout_s = 30\n",
            analytic().display().to_string(),
            args.join(", ")
        ),
    )
    .unwrap();
    p
}

/// The paper's case 1 study file, as a base for other studies.
pub fn case1() -> StudySpec {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    ))
    .unwrap();
    StudySpec::from_toml_str(&text).unwrap()
}

/// The analytic 3-variable study (external command `analytic`, one constraint).
pub fn analytic_study(max_designs: u32) -> StudySpec {
    let mut s = case1();
    s.name = "analytic-ball".into();
    s.analysis = AnalysisChoice::External(ExternalAnalysis {
        command: "analytic".into(),
        constraints: 1,
    });
    s.constraints.linear.clear();
    let var = |name: &str, baseline: f64| DesignVariable {
        name: name.into(),
        target: VariableTarget::External,
        station: None,
        baseline,
        bounds: Bounds {
            lower: -3.0,
            upper: 3.0,
        },
        scale: 1.0,
    };
    s.design_variables = vec![var("x1", 0.5), var("x2", 0.5), var("x3", 0.5)];
    s.optimizer.max_designs = max_designs;
    s.optimizer.move_limits.absolute.clear();
    s.optimizer.move_limits.schedule.clear();
    s.optimizer.move_limits.relative = 0.5;
    s.optimizer.restoration.enabled = false;
    s.optimizer.starting_set = Default::default();
    s.validate().expect("the analytic study is valid");
    s
}

/// The analytic study with four given starting designs, all ready at once.
pub fn four_at_once() -> StudySpec {
    let mut s = analytic_study(9);
    s.optimizer.starting_set = rotor_api::study::StartingSet::Given(
        [0.5, 0.8, 0.2, -0.4]
            .iter()
            .map(|&x1| {
                std::collections::BTreeMap::from([
                    ("x1".to_string(), x1),
                    ("x2".to_string(), 0.5),
                    ("x3".to_string(), 0.5),
                ])
            })
            .collect(),
    );
    s.validate().expect("valid study");
    s
}

/// The analytic answer (paraboloid, ball constraint) for a lease, as `worker_id`
/// posts it.
pub fn analytic_answer(lease: &rotor_api::Lease, worker_id: &str) -> rotor_api::JobResult {
    let v = &lease.job.input["design"]["variables"];
    let x = |n: &str| v[n].as_f64().unwrap();
    let (x1, x2, x3) = (x("x1"), x("x2"), x("x3"));
    let f = (x1 - 1.0).powi(2) + (x2 - 2.0).powi(2) + (x3 + 0.5).powi(2);
    let g = x1 * x1 + x2 * x2 + x3 * x3 - 4.0;
    rotor_api::JobResult {
        lease_id: lease.lease_id.clone(),
        job_id: lease.job.id.clone(),
        worker_id: worker_id.into(),
        output: serde_json::json!({"objective": f, "constraints": [{"name": "g_1", "value": g}], "feasible": g <= 0.0}),
        run_us: None,
    }
}

/// f* and x* of the analytic problem.
pub fn analytic_optimum() -> (f64, [f64; 3]) {
    let c = [1.0f64, 2.0, -0.5];
    let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    (
        (n - 2.0).powi(2),
        [2.0 * c[0] / n, 2.0 * c[1] / n, 2.0 * c[2] / n],
    )
}

/// A coordinator process.
pub struct Server {
    pub child: Child,
    pub url: String,
}

impl Server {
    /// Starts `rotor-server` on a free port with `db`; extra flags in `args`. Its log
    /// level is `ROTOR_SERVER_LOG` (default `warn`), its log on this process's stderr.
    pub fn start(db: &Path, token: &str, args: &[&str]) -> Server {
        Self::start_limited(db, token, args, None)
    }

    /// The same with its open-file limit (soft and hard) set to `nofile`, as
    /// `ulimit -n` would.
    pub fn start_limited(db: &Path, token: &str, args: &[&str], nofile: Option<u64>) -> Server {
        Self::start_with(db, token, args, nofile, &[])
    }

    /// The general form: an open-file limit (soft and hard) and extra environment
    /// variables (e.g. per-role tokens).
    pub fn start_with(
        db: &Path,
        token: &str,
        args: &[&str],
        nofile: Option<u64>,
        env: &[(&str, &str)],
    ) -> Server {
        let mut cmd = Command::new(&binaries().server);
        cmd.envs(env.iter().copied());
        if let Some(n) = nofile {
            use std::os::unix::process::CommandExt as _;
            // SAFETY: setrlimit is async-signal-safe; the closure touches no
            // memory shared with the parent.
            unsafe {
                cmd.pre_exec(move || {
                    let lim = libc::rlimit {
                        rlim_cur: n,
                        rlim_max: n,
                    };
                    if libc::setrlimit(libc::RLIMIT_NOFILE, &lim) != 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                    Ok(())
                });
            }
        }
        cmd.arg("--db").arg(db).args(["--token", token]);
        if !args.contains(&"--bind") {
            cmd.args(["--bind", "127.0.0.1:0"]);
        }
        let mut child = cmd
            .args(args)
            // Quiet unless asked (the throughput bench measures logging at info too).
            .env(
                "RUST_LOG",
                std::env::var("ROTOR_SERVER_LOG").unwrap_or_else(|_| "warn".into()),
            )
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("rotor-server starts");
        let out = child.stdout.take().unwrap();
        let mut line = String::new();
        BufReader::new(out).read_line(&mut line).unwrap();
        let url = line
            .trim()
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
            .to_string();
        Server { child, url }
    }

    /// SIGKILL.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.kill();
    }
}

/// xorshift64*: a small seeded generator for the fault tests (kill moments,
/// generated requests): enough to draw, reproducibly, from a seed.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// One of `xs`.
    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// A metric of the coordinator's `/metrics` (0 when absent).
pub fn metric(client: &Client, name: &str) -> f64 {
    let text = client.get_text("/metrics").unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix(name)?.trim().parse().ok())
        .unwrap_or(0.0)
}

/// The designs of `spec` run undisturbed: a coordinator on `dir/ref.db`, one
/// worker with two slots and the analytic analysis's flags `worker_args`.
pub fn reference_run(
    dir: &Path,
    token: &str,
    spec: &StudySpec,
    worker_args: &[&str],
) -> Vec<String> {
    let server = Server::start(&dir.join("ref.db"), token, &[]);
    let ref_dir = dir.join("ref");
    std::fs::create_dir_all(&ref_dir).unwrap();
    let cfg = write_worker_config(&ref_dir, worker_args);
    let _w = Worker::start(&server.url, token, &cfg, 2);
    let client = Client::new(&server.url, Some(token.into()));
    let id = client.create_study(spec).unwrap().id;
    let s = wait_over(&client, &id, Duration::from_secs(120));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    fingerprint(&client.designs(&id).unwrap())
}

/// `rotor-server backup --db DB --to TO` (which also integrity-checks the copy).
pub fn backup(db: &Path, to: &Path) -> std::process::Output {
    Command::new(&binaries().server)
        .arg("backup")
        .arg("--db")
        .arg(db)
        .arg("--to")
        .arg(to)
        .env("RUST_LOG", "warn")
        .output()
        .unwrap()
}

/// Whether the tests that need root may run: true as root; false otherwise,
/// unless `ROTOR_REQUIRE_ROOT_TESTS=1` (CI as root), which makes it a failure.
/// `what` names what the test needs, for the messages.
pub fn root_tests_allowed(what: &str) -> bool {
    let required = std::env::var("ROTOR_REQUIRE_ROOT_TESTS").is_ok_and(|v| v == "1");
    // SAFETY: geteuid has no preconditions.
    let root = unsafe { libc::geteuid() } == 0;
    assert!(
        root || !required,
        "ROTOR_REQUIRE_ROOT_TESTS=1 but not root: cannot {what}"
    );
    if !root {
        eprintln!("skipped: needs root to {what} (ROTOR_REQUIRE_ROOT_TESTS=1 requires it)");
    }
    root
}

/// Raises this process's open-file soft limit to its hard limit (a test that
/// holds thousands of sockets); returns the new soft limit.
pub fn raise_open_file_limit() -> u64 {
    let mut lim = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit/setrlimit with a valid resource and a live rlimit.
    unsafe {
        libc::getrlimit(libc::RLIMIT_NOFILE, &mut lim);
        lim.rlim_cur = lim.rlim_max;
        libc::setrlimit(libc::RLIMIT_NOFILE, &lim);
        libc::getrlimit(libc::RLIMIT_NOFILE, &mut lim);
    }
    lim.rlim_cur
}

/// A worker process.
pub struct Worker {
    pub child: Child,
}

impl Worker {
    /// Starts `rotor-worker` against `url`.
    pub fn start(url: &str, token: &str, config: &Path, concurrency: usize) -> Worker {
        Self::start_with(url, token, config, concurrency, &[])
    }

    /// The same with extra flags (`--worker-id`, `--analysis-id`, ...).
    pub fn start_with(
        url: &str,
        token: &str,
        config: &Path,
        concurrency: usize,
        extra: &[&str],
    ) -> Worker {
        let child = Command::new(&binaries().worker)
            .args([
                "--server",
                url,
                "--concurrency",
                &concurrency.to_string(),
                "--lease-wait-ms",
                "500",
            ])
            .arg("--config")
            .arg(config)
            .args(extra)
            .env("ROTOR_TOKEN", token)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("rotor-worker starts");
        Worker { child }
    }

    /// SIGKILL.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// SIGTERM, then wait for the exit.
    pub fn terminate(&mut self) -> std::process::ExitStatus {
        // SAFETY: kill(2) on our own child with a valid signal.
        unsafe {
            libc::kill(self.child.id() as libc::pid_t, libc::SIGTERM);
        }
        self.child.wait().unwrap()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Polls the study until it is over (panics after `timeout`).
pub fn wait_over(client: &Client, id: &str, timeout: Duration) -> StudySummary {
    let t0 = Instant::now();
    loop {
        match client.study(id) {
            Ok(s) if s.is_over() => return s,
            _ => {}
        }
        assert!(
            t0.elapsed() < timeout,
            "study {id} not over after {timeout:?}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Polls until `pred` holds for the study (panics after `timeout`).
pub fn wait_until(
    client: &Client,
    id: &str,
    timeout: Duration,
    pred: impl Fn(&StudySummary) -> bool,
) -> StudySummary {
    let t0 = Instant::now();
    loop {
        if let Ok(s) = client.study(id)
            && pred(&s)
        {
            return s;
        }
        assert!(
            t0.elapsed() < timeout,
            "condition on study {id} not met after {timeout:?}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The designs as comparable data: index, phase, state, variables and objective and
/// constraints as bit patterns.
pub fn fingerprint(designs: &[DesignView]) -> Vec<String> {
    designs
        .iter()
        .map(|d| {
            let vars: Vec<String> = d
                .variables
                .iter()
                .map(|(k, v)| format!("{k}={:016x}", v.to_bits()))
                .collect();
            let cons: Vec<String> = d
                .constraints
                .iter()
                .flatten()
                .map(|(k, v)| format!("{k}={:016x}", v.to_bits()))
                .collect();
            format!(
                "{} {} {} f={} [{}] [{}] {:?}",
                d.index,
                d.phase,
                d.state,
                d.objective
                    .map(|f| format!("{:016x}", f.to_bits()))
                    .unwrap_or_default(),
                vars.join(","),
                cons.join(","),
                d.failure
            )
        })
        .collect()
}
