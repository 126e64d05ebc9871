//! A coordinator in this process, on a free local port: what `rotor run` and
//! `rotor show` talk to over HTTP.

use rotor_server::scheduler::granularity::GranularityPolicy;
use rotor_server::startup::{Coordinator, ServerConfig};
use std::path::Path;

/// A running in-process coordinator.
pub struct Local {
    pub rt: tokio::runtime::Runtime,
    pub url: String,
    pub token: String,
    stop: tokio::sync::oneshot::Sender<()>,
    server: tokio::task::JoinHandle<anyhow::Result<()>>,
}

impl Local {
    /// Starts a coordinator on `db` (127.0.0.1, free port, a fresh random token).
    pub fn start(
        db: &Path,
        lease_ttl_ms: u64,
        job_granularity: GranularityPolicy,
    ) -> anyhow::Result<Self> {
        let token = uuid::Uuid::new_v4().simple().to_string();
        let cfg = ServerConfig {
            bind: ([127, 0, 0, 1], 0).into(),
            db: db.to_path_buf(),
            token: Some(token.clone()),
            lease_ttl_ms,
            job_granularity,
            ..ServerConfig::default()
        };
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()?;
        let coordinator = rt.block_on(Coordinator::start(&cfg))?;
        let url = format!("http://{}", coordinator.addr);
        let (stop, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let server = rt.spawn(coordinator.serve(async {
            let _ = stop_rx.await;
        }));
        Ok(Self {
            rt,
            url,
            token,
            stop,
            server,
        })
    }

    /// Stops serving and closes the database.
    pub fn stop(self) {
        let _ = self.stop.send(());
        let _ = self.rt.block_on(self.server);
    }
}

/// Where `rotor show` and `rotor plot` read a study: a database file (through a
/// coordinator started here for the purpose) or a running coordinator.
#[derive(clap::Args)]
pub struct Source {
    /// The SQLite file of `rotor run` or `rotor-server` (stopped).
    #[arg(required_unless_present = "server", conflicts_with = "server")]
    pub db: Option<std::path::PathBuf>,
    /// A running coordinator's URL instead of a database file.
    #[arg(long)]
    pub server: Option<String>,
    /// With --server: bearer token, when reads need one (else env ROTOR_TOKEN).
    #[arg(long)]
    pub token: Option<String>,
}

impl Source {
    /// Runs `f` with a client of the source and its name (the file or the URL).
    pub fn read<T>(
        &self,
        f: impl FnOnce(&rotor_api::client::Client, &str) -> anyhow::Result<T>,
    ) -> anyhow::Result<T> {
        let Some(db) = &self.db else {
            let (client, url) = crate::remote::endpoint(self.server.clone(), self.token.clone())?;
            return f(&client, &url);
        };
        anyhow::ensure!(db.is_file(), "no database at {}", db.display());
        let local = Local::start(db, 30_000, GranularityPolicy::default())?;
        let client = rotor_api::client::Client::new(&local.url, Some(local.token.clone()));
        let result = f(&client, &db.display().to_string());
        local.stop();
        result
    }
}
