//! `rotor`: the embedded default. `rotor run STUDY.toml --workers N [--db PATH]`
//! starts the coordinator on a free local port with an SQLite file, N `rotor-worker`
//! child processes, submits the study, shows its progress, prints the table of
//! designs and leaves the database for later inspection.
//!
//! Run again on the same database after an interruption (Ctrl-C, a crash), it
//! resumes the unfinished study with the same spec instead of starting another
//! (`--new` starts another anyway): the coordinator reruns what was in flight.

use anyhow::Context;
use clap::{Parser, Subcommand};
use rotor_api::StudySpec;
use rotor_api::client::Client;
use rotor_api::views::StudySummary;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::AtomicBool;

mod local;
mod plot;
mod plot_sweep;
mod remote;
mod show;
mod table;
mod watch;

use local::Local;
use watch::{Watched, interrupt_flag, watch};

#[derive(Parser)]
#[command(version, about = "Design studies of hingeless-rotor blades")]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a study file with a local coordinator and N local workers.
    Run(RunArgs),
    /// Show the studies of a database or a coordinator and the designs of one.
    Show(show::ShowArgs),
    /// Submit a study file to a running coordinator (`--wait` follows it).
    Submit(remote::SubmitArgs),
    /// Validate a study file (`--json` prints the spec as the REST body).
    Check(remote::CheckArgs),
    /// Plot a study's iteration histories as SVG (the paper's Figs. 2-8).
    Plot(plot::PlotArgs),
}

#[derive(clap::Args)]
struct RunArgs {
    /// The study file (TOML).
    study: PathBuf,
    /// Worker processes to start (1-64).
    #[arg(long, default_value_t = 2,
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    workers: usize,
    /// The SQLite file (default: STUDY.db next to the study file's name, in the
    /// current directory).
    #[arg(long)]
    db: Option<PathBuf>,
    /// Worker configuration passed to every worker (external analysis commands).
    #[arg(long)]
    worker_config: Option<PathBuf>,
    /// Lease duration (ms).
    #[arg(long, default_value_t = 30_000)]
    lease_ttl_ms: u64,
    /// How each design is cut into jobs: auto (one job per flight condition
    /// when the conditions in flight fill the workers' slots, else 13 per
    /// condition), stages or conditions. The results are the same bit for bit.
    #[arg(long, value_name = "auto|stages|conditions", default_value = "auto")]
    job_granularity: rotor_server::scheduler::granularity::GranularityPolicy,
    /// No progress bar (for scripts and CI).
    #[arg(long)]
    quiet: bool,
    /// Print the final designs as JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Submit a new study even when the database holds an unfinished one with
    /// the same spec (which is otherwise resumed).
    #[arg(long)]
    new: bool,
}

fn main() {
    // A closed pipe (`rotor show db | head`) ends us quietly, as it does any
    // Unix filter, instead of a panic in println!.
    // SAFETY: restoring the default disposition of a signal before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Cmd::Run(a) => run(a),
        Cmd::Show(a) => show::show(a).map(|()| 0),
        Cmd::Submit(a) => remote::submit(a),
        Cmd::Check(a) => remote::check(a),
        Cmd::Plot(a) => plot::plot(a).map(|()| 0),
    };
    match result {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("rotor: {e:#}");
            std::process::exit(1);
        }
    }
}

fn worker_binary() -> anyhow::Result<PathBuf> {
    let exe = std::env::current_exe().context("cannot locate this executable")?;
    let dir = exe.parent().context("executable has no directory")?;
    let w = dir.join(format!("rotor-worker{}", std::env::consts::EXE_SUFFIX));
    anyhow::ensure!(
        w.exists(),
        "rotor-worker not found next to {} (build it with `cargo build -p rotor-worker`)",
        exe.display()
    );
    Ok(w)
}

fn stop_workers(children: &mut [Child]) {
    for c in children.iter() {
        // SAFETY: kill(2) with a pid we own and a valid signal number.
        unsafe {
            libc::kill(c.id() as libc::pid_t, libc::SIGTERM);
        }
    }
    for c in children.iter_mut() {
        let _ = c.wait();
    }
}

fn run(a: RunArgs) -> anyhow::Result<i32> {
    let spec = match remote::read_spec(&a.study)? {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return Ok(2);
        }
    };
    let db = a.db.clone().unwrap_or_else(|| {
        let stem = a
            .study
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("study");
        PathBuf::from(format!("{stem}.db"))
    });
    let log_path = db.with_extension("log");
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)
        .with_context(|| format!("cannot open {}", log_path.display()))?;
    // The coordinator logs warnings to the log file, leaving the terminal to the bar.
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    let log_for_tracing = log.try_clone()?;
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(false)
        .with_writer(move || log_for_tracing.try_clone().expect("log file handle"))
        .try_init();

    let worker = worker_binary()?;
    let local = Local::start(&db, a.lease_ttl_ms, a.job_granularity)?;
    let (url, token) = (local.url.clone(), local.token.clone());

    let mut children = Vec::new();
    for k in 0..a.workers {
        let mut cmd = Command::new(&worker);
        cmd.arg("--server")
            .arg(&url)
            .args(["--lease-wait-ms", "500"])
            .arg("--worker-id")
            .arg(format!("local-{k}"))
            .env("ROTOR_TOKEN", &token)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::from(log.try_clone()?));
        if let Some(c) = &a.worker_config {
            cmd.arg("--config").arg(c);
        }
        match cmd.spawn() {
            Ok(c) => children.push(c),
            Err(e) => {
                // No orphans: the ones started would retry a vanished coordinator.
                stop_workers(&mut children);
                local.stop();
                anyhow::bail!("cannot start {}: {e}", worker.display());
            }
        }
    }

    // Ctrl-C: stop watching, let the workers finish their jobs (the terminal
    // signals them too), stop the coordinator cleanly; the study stays running
    // in the database, to be resumed.
    let interrupted = interrupt_flag();
    let result = drive(&url, &token, &spec, &a, &db, &interrupted);
    stop_workers(&mut children);
    local.stop();
    result
}

/// The newest unfinished study in the database whose spec equals `spec`.
fn resumable(client: &Client, spec: &StudySpec) -> anyhow::Result<Option<StudySummary>> {
    let want = serde_json::to_value(spec)?;
    let studies: Vec<StudySummary> = client
        .get_json("/v1/studies")
        .map_err(|e| anyhow::anyhow!("listing the studies: {e}"))?;
    for s in studies.into_iter().rev().filter(|s| !s.is_over()) {
        let export: serde_json::Value = client
            .get_json(&format!("/v1/studies/{}/export?format=json", s.id))
            .map_err(|e| anyhow::anyhow!("reading study {}: {e}", s.id))?;
        if export.get("spec") == Some(&want) {
            return Ok(Some(s));
        }
    }
    Ok(None)
}

fn drive(
    url: &str,
    token: &str,
    spec: &StudySpec,
    a: &RunArgs,
    db: &Path,
    interrupted: &AtomicBool,
) -> anyhow::Result<i32> {
    let client = Client::new(url, Some(token.to_string()));
    let resumed = if a.new {
        None
    } else {
        resumable(&client, spec)?
    };
    let id = match resumed {
        Some(s) => {
            eprintln!(
                "resuming study {} from {} ({} of {} designs evaluated; --new starts another)",
                s.id,
                db.display(),
                s.designs_evaluated + s.designs_failed,
                spec.design_budget()
            );
            s.id
        }
        None => {
            client
                .create_study(spec)
                .map_err(|e| anyhow::anyhow!("submitting the study: {e}"))?
                .id
        }
    };
    // The dashboard of the embedded coordinator, for as long as this runs. Its
    // reads need this run's token, which the page asks for (never in the URL).
    eprintln!(
        "dashboard: {url}/studies/{id} (served while this runs)\n  the page asks once for this run's read token: {token}"
    );
    let footer = format!(
        "database: {} (read it back: rotor show {})",
        db.display(),
        db.display()
    );
    match watch(&client, &id, spec, a.quiet, a.json, interrupted, &footer)? {
        Watched::Over(code) => Ok(code),
        Watched::Interrupted => {
            eprintln!(
                "interrupted: study {id} is left running in {}; run the same command again to resume it",
                db.display()
            );
            Ok(130)
        }
    }
}
