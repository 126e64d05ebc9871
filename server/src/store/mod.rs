//! Every SQL statement of the coordinator, and nothing else. Each statement binds its
//! parameters; writers run inside `BEGIN IMMEDIATE` transactions (see [`Store::write`]).

pub mod backup;
pub mod designs;
pub mod jobs;
pub mod metrics;
pub mod steps;
pub mod studies;

use sqlx::sqlite::{
    SqliteConnectOptions, SqliteJournalMode, SqlitePool, SqlitePoolOptions, SqliteSynchronous,
};
use sqlx::{Sqlite, Transaction};
use std::path::Path;
use std::time::Duration;

/// A connection inside a transaction or from the pool.
pub type Conn = sqlx::SqliteConnection;

/// Store errors: the database itself failed.
pub type StoreError = sqlx::Error;

/// Counts by stored name (`SELECT state, COUNT(*) ...`) as counts by typed name;
/// an unknown stored name is a decode error naming it.
fn named_counts<T>(rows: Vec<(String, i64)>) -> Result<Vec<(T, i64)>, StoreError>
where
    T: std::str::FromStr<Err = rotor_api::UnknownName>,
{
    rows.into_iter()
        .map(|(name, n)| {
            name.parse()
                .map(|v| (v, n))
                .map_err(|e| sqlx::Error::ColumnDecode {
                    index: "state".into(),
                    source: Box::new(e),
                })
        })
        .collect()
}

/// The SQLite file: one writer connection (SQLite has a single writer anyway, so
/// queuing in the pool beats SQLITE_BUSY) and a few readers.
#[derive(Clone)]
pub struct Store {
    writer: SqlitePool,
    reader: SqlitePool,
}

static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("../migrations");

impl Store {
    /// Opens (creating if missing) the database at `path` and applies the migrations.
    pub async fn open(path: &Path) -> Result<Self, anyhow::Error> {
        let options = SqliteConnectOptions::new()
            .filename(path)
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Normal)
            .busy_timeout(Duration::from_secs(5))
            .foreign_keys(true)
            // Leases read their parents' outputs back: a page cache of 32 MiB per
            // connection (SQLite's default is 2 MiB) and the file memory-mapped
            // keep those reads out of pread(2) and its copies (the fleet bench's
            // profile: a third of the coordinator's CPU in them).
            .pragma("cache_size", "-32768")
            .pragma("mmap_size", "268435456");
        // An in-process SQLite connection cannot go stale: no ping before each use
        // (it would be one more round trip to the connection's thread).
        let writer = SqlitePoolOptions::new()
            .max_connections(1)
            .test_before_acquire(false)
            .connect_with(options.clone())
            .await?;
        MIGRATOR.run(&writer).await?;
        let reader = SqlitePoolOptions::new()
            .max_connections(4)
            .test_before_acquire(false)
            .connect_with(options.read_only(true))
            .await?;
        Ok(Self { writer, reader })
    }

    /// A write transaction, opened with `BEGIN IMMEDIATE` so that it holds the write
    /// lock from the start (a deferred transaction that upgrades gets SQLITE_BUSY at
    /// once, skipping the busy timeout).
    pub async fn write(&self) -> Result<Transaction<'static, Sqlite>, StoreError> {
        self.writer.begin_with("BEGIN IMMEDIATE").await
    }

    /// A read connection.
    pub async fn read(&self) -> Result<sqlx::pool::PoolConnection<Sqlite>, StoreError> {
        self.reader.acquire().await
    }

    /// Closes both pools (checkpointing the WAL).
    pub async fn close(&self) {
        self.reader.close().await;
        self.writer.close().await;
    }
}
