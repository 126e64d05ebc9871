//! `rotor-server backup`: a consistent copy of a coordinator's database while the
//! coordinator runs.
//!
//! `VACUUM INTO` reads the database inside one read transaction, so the copy is
//! the committed state at one instant (SQLite's WAL lets the running coordinator
//! go on writing meanwhile), and writes it compacted, as a database of its own
//! without a WAL. It goes to a temporary file beside the target, is checked with
//! `PRAGMA integrity_check`, then renamed into place: a crash never leaves a
//! partial backup under the target's name.

use anyhow::Context as _;
use sqlx::Connection as _;
use sqlx::sqlite::{SqliteConnectOptions, SqliteConnection};
use std::path::Path;
use std::time::Duration;

/// Copies the database `db` to `to` (which must not exist); returns the number of
/// studies in the copy.
pub async fn backup(db: &Path, to: &Path) -> anyhow::Result<i64> {
    anyhow::ensure!(db.is_file(), "--db {}: no such database file", db.display());
    anyhow::ensure!(
        !to.exists(),
        "--to {}: the file exists; give a new name (a backup never overwrites)",
        to.display()
    );
    let partial = to.with_extension(format!(
        "{}partial",
        to.extension()
            .map(|e| format!("{}.", e.to_string_lossy()))
            .unwrap_or_default()
    ));
    let _ = std::fs::remove_file(&partial);
    let mut source = SqliteConnection::connect_with(
        &SqliteConnectOptions::new()
            .filename(db)
            .read_only(true)
            .busy_timeout(Duration::from_secs(30)),
    )
    .await
    .with_context(|| format!("opening {}", db.display()))?;
    let target = partial
        .to_str()
        .ok_or_else(|| anyhow::anyhow!("--to {}: not a UTF-8 path", to.display()))?;
    sqlx::query("VACUUM INTO ?")
        .bind(target)
        .execute(&mut source)
        .await
        .with_context(|| format!("copying {} to {target}", db.display()))?;
    source.close().await?;
    let mut copy =
        SqliteConnection::connect_with(&SqliteConnectOptions::new().filename(&partial)).await?;
    let check: String = sqlx::query_scalar("PRAGMA integrity_check")
        .fetch_one(&mut copy)
        .await?;
    anyhow::ensure!(check == "ok", "the copy fails its integrity check: {check}");
    let studies: i64 = sqlx::query_scalar("SELECT count(*) FROM studies")
        .fetch_one(&mut copy)
        .await?;
    copy.close().await?;
    std::fs::rename(&partial, to)
        .with_context(|| format!("renaming {} to {}", partial.display(), to.display()))?;
    Ok(studies)
}
