//! The coordinator's HTTP connections: a bounded number of them, each with a
//! header and keep-alive timeout, and a clean refusal when all are busy.
//!
//! Every connection holds a file descriptor. Left alone, idle clients (sockets
//! that never send a request, half-sent headers, keep-alive connections nobody
//! uses) pile up until `accept` fails with EMFILE and nobody, workers included,
//! is served. So:
//!
//! - **Header and idle timeout** (`header_timeout`): a connection must deliver a
//!   complete request head within this time of being opened or of finishing its
//!   previous response (hyper's HTTP/1 header-read timer, which runs while a
//!   keep-alive connection waits for its next request), else it is closed.
//! - **Body timeout** (`body_timeout`): a request body must arrive within this
//!   time (the router's `RequestBodyTimeoutLayer`), else the request fails.
//! - **Connection limit** (`max_connections`): at the limit, a new connection
//!   evicts the connection that has been idle longest (one waiting for a request
//!   head, not one being served); if every connection is serving a request, the
//!   new one gets `503` with a JSON body and is closed.
//!
//! A long-polling lease request is a request being served: it is never evicted.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use hyper::server::conn::http1;
use hyper_util::rt::{TokioIo, TokioTimer};
use rotor_api::error::codes;
use rotor_api::{ErrorBody, PROBLEM_JSON};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Notify, watch};
use tower::ServiceExt as _;

use crate::head_errors::ProblemHeads;

/// Connection limits and timeouts.
#[derive(Debug, Clone, Copy)]
pub struct ConnectionLimits {
    /// Most connections open at once.
    pub max_connections: usize,
    /// Longest wait for a complete request head, from the connection's opening or
    /// the end of its previous response.
    pub header_timeout: Duration,
    /// Longest wait for a request body.
    pub body_timeout: Duration,
    /// On shutdown, how long requests in flight may take to finish.
    pub drain_timeout: Duration,
    /// The largest body any route takes (bytes): a request declaring more in its
    /// `Content-Length` is answered 413 at once, without waiting for the body.
    pub max_content_length: u64,
}

/// 413 before the body is read: the declared length exceeds every route's limit.
fn too_large(declared: u64, max: u64) -> axum::response::Response {
    let body = ErrorBody::new(
        413,
        codes::PAYLOAD_TOO_LARGE,
        format!("the request declares {declared} bytes; no endpoint takes more than {max}"),
        Some("Content-Length".into()),
    );
    let mut r = crate::routes::error::problem_response(&body);
    r.headers_mut().insert(
        axum::http::header::CONNECTION,
        axum::http::HeaderValue::from_static("close"),
    );
    r
}

/// One open connection, as the accept loop sees it.
struct Entry {
    /// Requests being served on it (0: idle, waiting for a request head).
    busy: Arc<AtomicUsize>,
    /// When it last finished a request or was opened (ms since the loop began).
    last_active_ms: Arc<AtomicU64>,
    /// Asks it to close (at once when idle, after its request otherwise).
    close: Arc<Notify>,
    /// Already asked to close.
    evicted: bool,
}

type Registry = Arc<Mutex<HashMap<u64, Entry>>>;

fn lock(r: &Registry) -> std::sync::MutexGuard<'_, HashMap<u64, Entry>> {
    r.lock().unwrap_or_else(|e| e.into_inner())
}

/// Asks the longest-idle connection not yet asked to close; false if every one
/// is busy (or already closing).
fn evict_one(registry: &Registry) -> bool {
    let mut map = lock(registry);
    let victim = map
        .iter()
        .filter(|(_, e)| !e.evicted && e.busy.load(Ordering::Acquire) == 0)
        .min_by_key(|(_, e)| e.last_active_ms.load(Ordering::Acquire))
        .map(|(id, _)| *id);
    match victim.and_then(|id| map.get_mut(&id)) {
        Some(e) => {
            e.evicted = true;
            e.close.notify_one();
            true
        }
        None => false,
    }
}

/// Makes room for one more connection: evicts idle ones until fewer than `max`
/// are open, waiting for each to close (their descriptors must be free before
/// the next accept); false if every connection is busy.
async fn make_room(registry: &Registry, freed: &Notify, max: usize) -> bool {
    loop {
        let (open, closing) = {
            let map = lock(registry);
            (map.len(), map.values().filter(|e| e.evicted).count())
        };
        if open < max {
            return true;
        }
        if open - closing >= max && !evict_one(registry) {
            return false;
        }
        // A closing connection frees its slot within a scheduling round; the
        // timeout only guards against a missed wake-up.
        let _ = tokio::time::timeout(Duration::from_millis(20), freed.notified()).await;
    }
}

/// The answer to a connection beyond the limit: 503 with a problem body, then
/// close. The answer goes out at once, before the request is
/// read; the write side is then shut and the request drained for up to a second,
/// so that the client can still send it and read the answer (closing with unread
/// data would reset the connection and lose the answer).
async fn refuse(mut tcp: TcpStream) {
    let body = serde_json::to_string(&ErrorBody::new(
        503,
        codes::OVERLOADED,
        "the coordinator is at its connection limit and every connection is serving a request; retry shortly",
        None,
    ))
    .unwrap_or_default();
    let head = format!(
        "HTTP/1.1 503 Service Unavailable\r\ncontent-type: {PROBLEM_JSON}\r\ncontent-length: {}\r\nretry-after: 1\r\nconnection: close\r\n\r\n",
        body.len()
    );
    let answer = async {
        tcp.write_all(head.as_bytes()).await?;
        tcp.write_all(body.as_bytes()).await?;
        tcp.shutdown().await?;
        let mut sink = [0u8; 4096];
        while tcp.read(&mut sink).await? > 0 {}
        Ok::<_, std::io::Error>(())
    };
    let _ = tokio::time::timeout(Duration::from_secs(1), answer).await;
}

/// Whether an accept error concerns only that one connection (retry at once).
fn is_connection_error(e: &std::io::Error) -> bool {
    use std::io::ErrorKind::*;
    matches!(
        e.kind(),
        ConnectionRefused | ConnectionAborted | ConnectionReset
    )
}

/// Serves `router` on `listener` under `limits` until `shutdown` resolves, then
/// lets the requests in flight finish (up to `drain_timeout`).
pub async fn serve(
    listener: TcpListener,
    router: axum::Router,
    limits: ConnectionLimits,
    shutdown: impl std::future::Future<Output = ()> + Send + 'static,
) {
    let router = router.layer(tower_http::timeout::RequestBodyTimeoutLayer::new(
        limits.body_timeout,
    ));
    let registry: Registry = Arc::new(Mutex::new(HashMap::new()));
    let freed = Arc::new(Notify::new());
    let (stop_tx, stop_rx) = watch::channel(false);
    let epoch = Instant::now();
    let mut builder = http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .keep_alive(true)
        .max_headers(crate::head_errors::MAX_HEADERS);
    let max = limits.max_connections.max(1);
    let max_content_length = limits.max_content_length;
    tokio::pin!(shutdown);
    let mut next_id = 0u64;
    loop {
        let accepted = tokio::select! {
            a = listener.accept() => a,
            () = &mut shutdown => break,
        };
        let (tcp, _peer) = match accepted {
            Ok(a) => a,
            Err(e) if is_connection_error(&e) => continue,
            Err(e) => {
                // EMFILE/ENFILE and the like: the limit should prevent them; wait
                // for descriptors to come back rather than spin.
                tracing::warn!(error = %e, "accept failed");
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            }
        };
        if let Err(e) = tcp.set_nodelay(true) {
            tracing::debug!(error = %e, "TCP_NODELAY not set");
        }
        if !make_room(&registry, &freed, max).await {
            tracing::warn!(
                max_connections = max,
                "connection limit reached, all busy: refusing"
            );
            tokio::spawn(refuse(tcp));
            continue;
        }
        let id = next_id;
        next_id += 1;
        let busy = Arc::new(AtomicUsize::new(0));
        let last_active_ms = Arc::new(AtomicU64::new(epoch.elapsed().as_millis() as u64));
        let close = Arc::new(Notify::new());
        lock(&registry).insert(
            id,
            Entry {
                busy: busy.clone(),
                last_active_ms: last_active_ms.clone(),
                close: close.clone(),
                evicted: false,
            },
        );
        let conn_busy = busy.clone();
        let service = {
            let router = router.clone();
            hyper::service::service_fn(move |req: hyper::Request<hyper::body::Incoming>| {
                let router = router.clone();
                let busy = busy.clone();
                let last = last_active_ms.clone();
                busy.fetch_add(1, Ordering::AcqRel);
                let declared = req
                    .headers()
                    .get(axum::http::header::CONTENT_LENGTH)
                    .and_then(|v| v.to_str().ok())
                    .and_then(|v| v.parse::<u64>().ok())
                    .filter(|&n| n > max_content_length);
                async move {
                    let answer = match declared {
                        Some(n) => Ok(too_large(n, max_content_length)),
                        None => router.oneshot(req.map(axum::body::Body::new)).await,
                    };
                    last.store(epoch.elapsed().as_millis() as u64, Ordering::Release);
                    busy.fetch_sub(1, Ordering::AcqRel);
                    answer
                }
            })
        };
        let conn = builder.serve_connection(TokioIo::new(ProblemHeads::new(tcp)), service);
        let registry = registry.clone();
        let freed = freed.clone();
        let mut stop_rx = stop_rx.clone();
        tokio::spawn(async move {
            tokio::pin!(conn);
            let mut closing = false;
            loop {
                tokio::select! {
                    r = conn.as_mut() => {
                        if let Err(e) = r {
                            tracing::debug!(error = %e, "connection ended");
                        }
                        break;
                    }
                    () = close.notified(), if !closing => {
                        if conn_busy.load(Ordering::Acquire) == 0 {
                            break; // idle: drop it, closing the socket
                        }
                        conn.as_mut().graceful_shutdown();
                        closing = true;
                    }
                    _ = stop_rx.changed(), if !closing => {
                        conn.as_mut().graceful_shutdown();
                        closing = true;
                    }
                }
            }
            lock(&registry).remove(&id);
            freed.notify_waiters();
        });
    }
    // Shutdown: no more accepts; idle connections close, busy ones after their
    // request.
    drop(listener);
    let _ = stop_tx.send(true);
    let t0 = Instant::now();
    while !lock(&registry).is_empty() && t0.elapsed() < limits.drain_timeout {
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}
