//! `rotor-worker`: runs analyses from the command line or leases them from a coordinator.
//!
//! Service mode: `rotor-worker --server URL --token T [--concurrency N] [--config worker.toml]`.

use clap::{Args, Parser, Subcommand};
use rotor_worker::cli::{self, AnalysisCommand};
use rotor_worker::service::{self, ServiceOptions, WorkerConfig};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

#[derive(Parser)]
#[command(
    version = rotor_worker::ANALYSIS_VERSION,
    about = "Rotor analyses: a worker of the coordinator, or single analyses",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(flatten)]
    service: ServiceArgs,
    #[command(subcommand)]
    command: Option<Command>,
}

/// Service mode: lease jobs from a coordinator.
#[derive(Args)]
struct ServiceArgs {
    /// Coordinator base URL, e.g. http://127.0.0.1:8750 (or env ROTOR_SERVER).
    #[arg(long, env = "ROTOR_SERVER")]
    server: Option<String>,
    /// Bearer token (else env ROTOR_TOKEN).
    #[arg(long, env = "ROTOR_TOKEN", hide_env_values = true)]
    token: Option<String>,
    /// Jobs run at once.
    #[arg(long, default_value_t = 1)]
    concurrency: usize,
    /// Leases taken ahead of a free slot, so that a slot starts its next job as
    /// soon as it finishes one (the result is posted and the next lease asked for
    /// meanwhile); heartbeated while they wait. 0: lease only for free slots.
    #[arg(
        long,
        env = "ROTOR_WORKER_PREFETCH",
        value_name = "N",
        default_value_t = 1
    )]
    prefetch: usize,
    /// Worker configuration (external analysis commands).
    #[arg(long)]
    config: Option<PathBuf>,
    /// This worker's id (default: host name and process id).
    #[arg(long)]
    worker_id: Option<String>,
    /// Long-poll wait per lease request (ms).
    #[arg(long, default_value_t = 2000)]
    lease_wait_ms: u64,
    /// The analysis build to present (default: this build's, see --version). A
    /// study's jobs all go to one build; give two builds the same id only when they
    /// compute the same numbers.
    #[arg(long)]
    analysis_id: Option<String>,
    /// Exit once no job has been offered for this many seconds while every slot is
    /// free (for batch allocations, e.g. a Slurm job; default: run until SIGTERM).
    #[arg(long, value_name = "N")]
    idle_exit_s: Option<f64>,
    /// Design set-ups (tuned blade, modal model) kept between jobs, least recently
    /// used dropped first; 0 builds them for every job (as before the cache; for
    /// benchmarks). The results are the same bit for bit either way.
    #[arg(long, value_name = "N", default_value_t = service::cache::CONTEXTS)]
    stage_cache: usize,
}

/// Single analyses on a study file.
#[derive(Subcommand)]
enum Command {
    #[command(flatten)]
    Analysis(AnalysisCommand),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    if let Some(Command::Analysis(command)) = &cli.command {
        return cli::exit_code(cli::run(command));
    }
    cli::exit_code(serve(cli.service))
}

/// The most leases a worker holds ahead of its free slots (`--prefetch`).
const MAX_PREFETCH: usize = 64;

/// Service mode: lease jobs from the coordinator until SIGTERM or SIGINT.
fn serve(a: ServiceArgs) -> anyhow::Result<()> {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
    let Some(server) = a.server else {
        anyhow::bail!("give --server URL (service mode) or a subcommand; see --help");
    };
    let token = a
        .token
        .filter(|t| !t.is_empty())
        .ok_or_else(|| anyhow::anyhow!("give --token or set ROTOR_TOKEN"))?;
    let config = match &a.config {
        Some(p) => WorkerConfig::from_file(p)?,
        None => WorkerConfig::default(),
    };
    let idle_exit = match a.idle_exit_s {
        Some(s) if s.is_finite() && s >= 0.0 => Some(Duration::from_secs_f64(s)),
        Some(s) => anyhow::bail!("--idle-exit-s: {s} is not a number of seconds ≥ 0"),
        None => None,
    };
    if a.prefetch > MAX_PREFETCH {
        anyhow::bail!(
            "--prefetch: {} leases held ahead is more than {MAX_PREFETCH}; each waits for a free slot",
            a.prefetch
        );
    }
    let host = std::env::var("HOSTNAME").unwrap_or_else(|_| "worker".into());
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT] {
        signal_hook::flag::register(sig, stop.clone())?;
    }
    service::run(
        ServiceOptions {
            server,
            token,
            concurrency: a.concurrency,
            prefetch: a.prefetch,
            config,
            worker_id: a
                .worker_id
                .unwrap_or_else(|| format!("{host}-{}", std::process::id())),
            lease_wait: Duration::from_millis(a.lease_wait_ms),
            analysis_id: a
                .analysis_id
                .unwrap_or_else(|| rotor_worker::ANALYSIS_ID.to_string()),
            idle_exit,
            cache: Arc::new(service::StageCache::with_capacity(
                a.stage_cache,
                if a.stage_cache == 0 {
                    0
                } else {
                    service::cache::BASELINES
                },
            )),
        },
        stop,
    )
}
