//! Coordinator start-up from its configuration: open the database (migrations,
//! recovery), start the lease reaper, bind and serve until SIGTERM or Ctrl-C.

use serde::Deserialize;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use crate::routes::{self, App};
use crate::scheduler::{Scheduler, SchedulerConfig};
use crate::store::Store;

/// The coordinator's settings (a TOML file, overridden by command-line flags).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServerConfig {
    /// Address to listen on; port 0 picks a free port.
    pub bind: SocketAddr,
    /// The SQLite file.
    pub db: PathBuf,
    /// The main bearer token, every role (else env `ROTOR_TOKEN`); at least 16
    /// characters.
    pub token: Option<String>,
    /// A token for workers only (else env `ROTOR_WORKER_TOKEN`).
    pub worker_token: Option<String>,
    /// A token to create, cancel and read studies (else env `ROTOR_SUBMITTER_TOKEN`).
    pub submitter_token: Option<String>,
    /// A token to read studies only (else env `ROTOR_READER_TOKEN`).
    pub reader_token: Option<String>,
    /// Open the read endpoints to anyone who reaches the port (`--open-reads`);
    /// by default they need a token with the reader role.
    pub open_reads: bool,
    /// Earlier name of the (now default) protected reads; kept so that old
    /// configuration files still load. No effect.
    pub auth_reads: bool,
    /// Largest request body accepted (bytes), except job results.
    pub max_body_bytes: usize,
    /// Largest job result or other worker-protocol body accepted (bytes).
    pub max_result_bytes: usize,
    /// Lease duration (ms).
    pub lease_ttl_ms: u64,
    /// Attempts per job before it fails.
    pub max_attempts: u32,
    /// Longest long-poll wait of a lease request (ms).
    pub max_lease_wait_ms: u64,
    /// Most connections open at once (default: the open-file limit less 64, at
    /// most 16,384); beyond it the longest-idle connection is closed, or, if all
    /// are serving requests, the new one gets 503 (`serve.rs`).
    pub max_connections: Option<usize>,
    /// Longest wait for a request head, from a connection's opening or the end of
    /// its previous response: the header and keep-alive idle timeout (ms).
    pub header_timeout_ms: u64,
    /// Longest wait for a request body (ms).
    pub body_timeout_ms: u64,
    /// How a new design's built-in analysis is cut into jobs: `auto` (one job
    /// per flight condition when the conditions in flight fill the slots of the
    /// workers seen lately, or those are more than 8; else 13 per condition),
    /// `stages` or `conditions`. The results are the same bit for bit.
    pub job_granularity: crate::scheduler::granularity::GranularityPolicy,
}

impl Default for ServerConfig {
    fn default() -> Self {
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 8750)),
            db: PathBuf::from("rotor.db"),
            token: None,
            worker_token: None,
            submitter_token: None,
            reader_token: None,
            open_reads: false,
            auth_reads: false,
            max_body_bytes: 1 << 20,
            max_result_bytes: 64 << 20,
            lease_ttl_ms: 30_000,
            max_attempts: 3,
            max_lease_wait_ms: 5_000,
            max_connections: None,
            header_timeout_ms: 20_000,
            body_timeout_ms: 30_000,
            job_granularity: Default::default(),
        }
    }
}

impl ServerConfig {
    /// The connection limits of `serve.rs`, the default connection limit from
    /// this process's open-file limit.
    pub fn connection_limits(&self) -> crate::serve::ConnectionLimits {
        let max_connections = self.max_connections.unwrap_or_else(|| {
            let soft = open_file_limit().map_or(1024, |l| l.rlim_cur);
            (soft.saturating_sub(64) as usize).clamp(16, 16_384)
        });
        crate::serve::ConnectionLimits {
            max_connections,
            header_timeout: Duration::from_millis(self.header_timeout_ms.max(1)),
            body_timeout: Duration::from_millis(self.body_timeout_ms.max(1)),
            drain_timeout: Duration::from_secs(10),
            max_content_length: self.max_body_bytes.max(self.max_result_bytes) as u64,
        }
    }

    /// Reads a TOML configuration file.
    pub fn from_file(path: &std::path::Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
        toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
    }

    fn scheduler(&self) -> SchedulerConfig {
        SchedulerConfig {
            lease_ttl: Duration::from_millis(self.lease_ttl_ms.max(1)),
            max_attempts: self.max_attempts.max(1),
            max_lease_wait: Duration::from_millis(self.max_lease_wait_ms),
            granularity: self.job_granularity,
        }
    }
}

/// A started coordinator: its address and scheduler; `serve` runs it.
pub struct Coordinator {
    pub addr: SocketAddr,
    pub sched: Arc<Scheduler>,
    listener: tokio::net::TcpListener,
    router: axum::Router,
    limits: crate::serve::ConnectionLimits,
    /// Held for the coordinator's life: see [`lock_database`].
    _lock: std::fs::File,
}

/// The lock file beside the database, `<db>.lock`.
pub fn lock_path(db: &std::path::Path) -> PathBuf {
    let mut p = db.as_os_str().to_owned();
    p.push(".lock");
    PathBuf::from(p)
}

/// Takes the exclusive lock that makes one coordinator the only one on `db`.
///
/// Leases and ready queues live in the coordinator's memory, so a second
/// coordinator on the same file would lease the same jobs again and run the
/// optimizer twice. The lock (flock on `<db>.lock`, holding our pid for the
/// message) is released by the kernel when the process ends, however it ends, so
/// a restart after SIGKILL finds it free.
pub fn lock_database(db: &std::path::Path) -> anyhow::Result<std::fs::File> {
    use std::io::{Read, Seek, Write};
    let path = lock_path(db);
    let mut f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| anyhow::anyhow!("cannot open the lock file {}: {e}", path.display()))?;
    match f.try_lock() {
        Ok(()) => {
            f.set_len(0)?;
            f.rewind()?;
            writeln!(f, "{}", std::process::id())?;
            Ok(f)
        }
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut pid = String::new();
            let _ = f.read_to_string(&mut pid);
            anyhow::bail!(
                "database {} is in use by another coordinator (pid {}, lock file {}): stop it first, or read it while it runs through its REST API (`rotor show --server URL`)",
                db.display(),
                pid.trim(),
                path.display()
            )
        }
        Err(std::fs::TryLockError::Error(e)) => {
            anyhow::bail!("cannot lock {}: {e}", path.display())
        }
    }
}

impl Coordinator {
    /// Opens the database, recovers, binds the listener.
    pub async fn start(cfg: &ServerConfig) -> anyhow::Result<Self> {
        let from = |given: &Option<String>, env: &str| {
            given
                .clone()
                .or_else(|| std::env::var(env).ok().filter(|t| !t.is_empty()))
        };
        let token = from(&cfg.token, "ROTOR_TOKEN").ok_or_else(|| {
            anyhow::anyhow!("no token: give --token, `token` in the config file, or ROTOR_TOKEN")
        })?;
        let tokens = routes::Tokens::new(
            &token,
            from(&cfg.worker_token, "ROTOR_WORKER_TOKEN").as_deref(),
            from(&cfg.submitter_token, "ROTOR_SUBMITTER_TOKEN").as_deref(),
            from(&cfg.reader_token, "ROTOR_READER_TOKEN").as_deref(),
        )
        .map_err(|e| anyhow::anyhow!("{e}"))?;
        if cfg.open_reads && !cfg.bind.ip().is_loopback() {
            tracing::warn!(bind = %cfg.bind, "reads are open (--open-reads) on a non-loopback address: anyone who reaches the port reads every study");
        }
        let lock = lock_database(&cfg.db)?;
        let store = Store::open(&cfg.db).await?;
        let sched = Scheduler::new(store, cfg.scheduler());
        sched.recover().await?;
        tokio::spawn(sched.clone().reaper());
        let app = Arc::new(App {
            sched: sched.clone(),
            tokens,
            open_reads: cfg.open_reads,
            max_result_bytes: cfg.max_result_bytes,
        });
        let router = routes::router(app, cfg.max_body_bytes);
        let listener = tokio::net::TcpListener::bind(cfg.bind).await?;
        let addr = listener.local_addr()?;
        let limits = cfg.connection_limits();
        tracing::info!(%addr, db = %cfg.db.display(), max_connections = limits.max_connections, "coordinator listening");
        Ok(Self {
            addr,
            sched,
            listener,
            router,
            limits,
            _lock: lock,
        })
    }

    /// Serves until `shutdown` resolves; then closes the database.
    pub async fn serve(
        self,
        shutdown: impl std::future::Future<Output = ()> + Send + 'static,
    ) -> anyhow::Result<()> {
        // Answers are written whole (TCP_NODELAY is set on every connection: Nagle's
        // algorithm would only hold back the tail of a large one, a batch of
        // leases, until the worker acknowledges the rest).
        crate::serve::serve(self.listener, self.router, self.limits, shutdown).await;
        if let Err(e) = self.sched.flush_counters().await {
            tracing::warn!(error = %e, "final counter flush failed");
        }
        self.sched.store().close().await;
        Ok(())
    }
}

/// Resolves on SIGTERM or Ctrl-C.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {}
        _ = term => {}
    }
}

/// Logs to stderr, filtered by `RUST_LOG` (default `info`).
pub fn init_tracing() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .try_init();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_file_overrides_defaults_and_rejects_unknown_keys() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("server.toml");
        std::fs::write(
            &p,
            "bind = \"0.0.0.0:9000\"\nlease_ttl_ms = 1500\nauth_reads = true\n",
        )
        .unwrap();
        let c = ServerConfig::from_file(&p).unwrap();
        assert_eq!(c.bind.port(), 9000);
        assert_eq!(c.lease_ttl_ms, 1500);
        assert!(c.auth_reads);
        assert_eq!(c.max_attempts, ServerConfig::default().max_attempts);
        std::fs::write(&p, "lease_ttl = 5\n").unwrap();
        let e = ServerConfig::from_file(&p).unwrap_err().to_string();
        assert!(e.contains("lease_ttl"), "{e}");
    }
}

/// This process's open-file limits (soft `rlim_cur`, hard `rlim_max`).
fn open_file_limit() -> std::io::Result<libc::rlimit> {
    let mut lim = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit with a valid resource and a pointer to a live rlimit.
    if unsafe { libc::getrlimit(libc::RLIMIT_NOFILE, &mut lim) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(lim)
}

/// Raises this process's open-file soft limit to its hard limit and returns the
/// new soft limit: every connection holds a descriptor, and the usual soft limit
/// (1024, systemd's default) is reached by a few hundred idle clients and workers.
/// The systemd unit sets the hard limit (`LimitNOFILE`).
pub fn raise_open_file_limit() -> std::io::Result<u64> {
    let mut lim = open_file_limit()?;
    // SAFETY: setrlimit with a valid resource and a pointer to a live,
    // initialized rlimit.
    unsafe {
        if lim.rlim_cur < lim.rlim_max {
            let raised = libc::rlimit {
                rlim_cur: lim.rlim_max,
                rlim_max: lim.rlim_max,
            };
            if libc::setrlimit(libc::RLIMIT_NOFILE, &raised) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            lim = raised;
        }
    }
    Ok(lim.rlim_cur)
}

#[cfg(test)]
mod limit_tests {
    #[test]
    fn the_soft_limit_becomes_the_hard_limit() {
        let n = super::raise_open_file_limit().unwrap();
        let lim = super::open_file_limit().unwrap();
        assert_eq!(lim.rlim_cur, lim.rlim_max);
        assert_eq!(n, lim.rlim_cur);
    }
}
