//! `rotor-server`: the coordinator alone, for workers on other machines.
//!
//! `rotor-server [--config server.toml] [--db PATH] [--bind ADDR] [--token T]`; prints
//! `listening on http://ADDR` on stdout once it accepts connections.
//!
//! `rotor-server backup --db PATH --to FILE`: a consistent copy of the database,
//! taken while the coordinator runs (`store/backup.rs`). To restore, stop the
//! coordinator, put the copy in the database's place (removing any `-wal` and
//! `-shm` files beside the old one) and start it: every study resumes.

use clap::{Parser, Subcommand};
use rotor_server::startup::{self, Coordinator, ServerConfig};
use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    version,
    about = "The rotor design-study coordinator",
    args_conflicts_with_subcommands = true
)]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
    /// TOML configuration file (flags override it).
    #[arg(long)]
    config: Option<PathBuf>,
    /// The SQLite file.
    #[arg(long)]
    db: Option<PathBuf>,
    /// Address to listen on (port 0: a free port).
    #[arg(long)]
    bind: Option<SocketAddr>,
    /// Bearer token (else the config file's, else env ROTOR_TOKEN).
    #[arg(long)]
    token: Option<String>,
    /// Open the read endpoints to anyone who reaches the port (default: they need
    /// a token with the reader role).
    #[arg(long)]
    open_reads: bool,
    /// Reads need a token (the default now; kept for old scripts).
    #[arg(long, hide = true)]
    auth_reads: bool,
    /// Lease duration in milliseconds.
    #[arg(long)]
    lease_ttl_ms: Option<u64>,
    /// Attempts per job before it fails.
    #[arg(long)]
    max_attempts: Option<u32>,
    /// How a new design is cut into jobs: auto (one job per flight condition when
    /// the conditions in flight fill the workers' slots, or beyond 8 slots),
    /// stages (13 per condition) or conditions (one per condition). The results
    /// are the same bit for bit.
    #[arg(long, value_name = "auto|stages|conditions")]
    job_granularity: Option<rotor_server::scheduler::granularity::GranularityPolicy>,
    /// Largest request body (bytes), except job results.
    #[arg(long)]
    max_body_bytes: Option<usize>,
    /// Largest job result (bytes).
    #[arg(long)]
    max_result_bytes: Option<usize>,
    /// Most connections open at once (default: the open-file limit less 64).
    #[arg(long)]
    max_connections: Option<usize>,
    /// Header and keep-alive idle timeout (ms).
    #[arg(long)]
    header_timeout_ms: Option<u64>,
    /// Request body timeout (ms).
    #[arg(long)]
    body_timeout_ms: Option<u64>,
}

#[derive(Subcommand)]
enum Command {
    /// Copy the database consistently while the coordinator runs (VACUUM INTO).
    Backup {
        /// The coordinator's SQLite file.
        #[arg(long)]
        db: PathBuf,
        /// The copy (must not exist).
        #[arg(long)]
        to: PathBuf,
    },
}

#[tokio::main]
async fn main() -> anyhow::Result<()> {
    startup::init_tracing();
    let a = Args::parse();
    if let Some(Command::Backup { db, to }) = &a.command {
        let studies = rotor_server::store::backup::backup(db, to).await?;
        println!(
            "backup of {} written to {} ({studies} studies)",
            db.display(),
            to.display()
        );
        return Ok(());
    }
    let mut cfg = match &a.config {
        Some(p) => ServerConfig::from_file(p)?,
        None => ServerConfig::default(),
    };
    if let Some(v) = a.db {
        cfg.db = v;
    }
    if let Some(v) = a.bind {
        cfg.bind = v;
    }
    if a.token.is_some() {
        cfg.token = a.token;
    }
    cfg.open_reads |= a.open_reads;
    if a.auth_reads {
        cfg.open_reads = false;
    }
    if let Some(v) = a.lease_ttl_ms {
        cfg.lease_ttl_ms = v;
    }
    if let Some(v) = a.max_attempts {
        cfg.max_attempts = v;
    }
    if let Some(v) = a.job_granularity {
        cfg.job_granularity = v;
    }
    if let Some(v) = a.max_body_bytes {
        cfg.max_body_bytes = v;
    }
    if let Some(v) = a.max_result_bytes {
        cfg.max_result_bytes = v;
    }
    if a.max_connections.is_some() {
        cfg.max_connections = a.max_connections;
    }
    if let Some(v) = a.header_timeout_ms {
        cfg.header_timeout_ms = v;
    }
    if let Some(v) = a.body_timeout_ms {
        cfg.body_timeout_ms = v;
    }
    match startup::raise_open_file_limit() {
        Ok(n) => tracing::debug!(open_files = n, "open-file limit"),
        Err(e) => tracing::warn!(error = %e, "could not raise the open-file limit"),
    }
    let c = Coordinator::start(&cfg).await?;
    println!("listening on http://{}", c.addr);
    std::io::stdout().flush()?;
    c.serve(startup::shutdown_signal()).await
}
