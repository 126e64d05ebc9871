//! The coordinator's connection handling under hostile clients (`server/src/serve.rs`),
//! against a real `rotor-server` process at `ulimit -n 1024`:
//!
//! - 5,000 idle connections (more than its descriptors): `/healthz` on fresh
//!   connections answers, p99 under 100 ms, and a study runs to its end;
//! - a half-sent header and a silent socket are closed after the header timeout;
//!   a declared body that never arrives gets an answer after the body timeout;
//! - at the connection limit with every connection serving a request, a new
//!   connection gets 503 with a JSON body.

use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_study, raise_open_file_limit, wait_over, write_worker_config,
};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

const TOKEN: &str = "connections-test-token";

fn addr(server: &Server) -> SocketAddr {
    server.url.strip_prefix("http://").unwrap().parse().unwrap()
}

/// One `GET path` on a fresh connection: the status line and the body.
fn get(addr: SocketAddr, path: &str) -> std::io::Result<(String, String)> {
    let mut s = TcpStream::connect_timeout(&addr, Duration::from_secs(5))?;
    s.set_read_timeout(Some(Duration::from_secs(10)))?;
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n"
    )?;
    let mut out = String::new();
    s.read_to_string(&mut out)?;
    let status = out.lines().next().unwrap_or_default().to_string();
    let body = out.split("\r\n\r\n").nth(1).unwrap_or_default().to_string();
    Ok((status, body))
}

/// Whether the server closes `s` within `within` (a read returns 0 or fails).
fn closed_within(s: &mut TcpStream, within: Duration) -> bool {
    s.set_read_timeout(Some(within)).unwrap();
    let mut buf = [0u8; 4096];
    let t0 = Instant::now();
    loop {
        match s.read(&mut buf) {
            Ok(0) => return true,
            Ok(_) => continue, // an answer (e.g. 408), then the close
            Err(e)
                if e.kind() == std::io::ErrorKind::WouldBlock
                    || e.kind() == std::io::ErrorKind::TimedOut =>
            {
                return false;
            }
            Err(_) => return t0.elapsed() < within, // reset: closed
        }
    }
}

#[test]
fn five_thousand_idle_connections_do_not_starve_the_coordinator() {
    assert!(
        raise_open_file_limit() >= 6_000,
        "this test needs 6,000 descriptors"
    );
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start_limited(&dir.path().join("c.db"), TOKEN, &[], Some(1024));
    let a = addr(&server);
    let mut idle = Vec::with_capacity(5_000);
    for _ in 0..5_000 {
        if let Ok(s) = TcpStream::connect_timeout(&a, Duration::from_secs(2)) {
            idle.push(s);
        }
    }
    assert!(
        idle.len() >= 4_000,
        "only {} connections opened",
        idle.len()
    );
    let mut times = Vec::new();
    for _ in 0..100 {
        let t0 = Instant::now();
        let (status, body) = get(a, "/healthz").expect("/healthz answers");
        times.push(t0.elapsed());
        assert!(status.contains(" 200 "), "{status} {body}");
    }
    times.sort();
    let p99 = times[98];
    eprintln!(
        "/healthz with {} idle connections: median {:?}, p99 {p99:?}",
        idle.len(),
        times[50]
    );
    assert!(p99 < Duration::from_millis(100), "p99 {p99:?}");
    // The study runs while the idle connections are held (and more arrive).
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&analytic_study(6)).unwrap().id;
    let cfg = write_worker_config(dir.path(), &[]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
    for _ in 0..1_000 {
        if let Ok(s) = TcpStream::connect_timeout(&a, Duration::from_secs(2)) {
            idle.push(s);
        }
    }
    let s = wait_over(&client, &id, Duration::from_secs(120));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
}

#[test]
fn slow_and_silent_clients_are_cut_off() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("s.db"),
        TOKEN,
        &["--header-timeout-ms", "500", "--body-timeout-ms", "500"],
    );
    let a = addr(&server);
    // Silent.
    let mut silent = TcpStream::connect(a).unwrap();
    assert!(
        closed_within(&mut silent, Duration::from_secs(5)),
        "a silent socket stays open"
    );
    // Half a header.
    let mut half = TcpStream::connect(a).unwrap();
    half.write_all(b"GET /healthz HTTP/1.1\r\nHost: t\r\n")
        .unwrap();
    assert!(
        closed_within(&mut half, Duration::from_secs(5)),
        "a half-sent header stays open"
    );
    // A keep-alive connection after its answer.
    let mut kept = TcpStream::connect(a).unwrap();
    kept.write_all(b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n")
        .unwrap();
    let mut buf = [0u8; 1024];
    let n = kept.read(&mut buf).unwrap();
    assert!(String::from_utf8_lossy(&buf[..n]).contains(" 200 "));
    assert!(
        closed_within(&mut kept, Duration::from_secs(5)),
        "an idle keep-alive connection stays open"
    );
    // A declared body that never comes.
    let mut body = TcpStream::connect(a).unwrap();
    write!(
        body,
        "POST /v1/studies HTTP/1.1\r\nHost: t\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{{\"name\""
    )
    .unwrap();
    let t0 = Instant::now();
    assert!(
        closed_within(&mut body, Duration::from_secs(5)),
        "an unsent body keeps its request open"
    );
    assert!(
        t0.elapsed() >= Duration::from_millis(400),
        "{:?}",
        t0.elapsed()
    );
    // Nothing was stored, and the coordinator still answers.
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let studies: Vec<serde_json::Value> = client.get_json("/v1/studies").unwrap();
    assert!(studies.is_empty());
}

#[test]
fn at_the_limit_with_every_connection_busy_a_new_one_gets_503() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("l.db"), TOKEN, &["--max-connections", "3"]);
    let a = addr(&server);
    // Three long polls (no job anywhere): every connection is serving a request.
    let polls: Vec<_> = (0..3)
        .map(|k| {
            let url = server.url.clone();
            std::thread::spawn(move || {
                let c = Client::new(&url, Some(TOKEN.into()));
                let req = rotor_api::LeaseRequest {
                    worker_id: rotor_api::WorkerId(format!("poll-{k}")),
                    kinds: vec![rotor_api::JobKind::Trim],
                    max_jobs: None,
                    analysis: None,
                    slots: None,
                };
                c.lease(&req, Duration::from_millis(3_000))
            })
        })
        .collect();
    std::thread::sleep(Duration::from_millis(800));
    let (status, body) = get(a, "/healthz").unwrap();
    assert!(status.contains(" 503 "), "{status}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["code"], "overloaded", "{body}");
    for p in polls {
        assert!(p.join().unwrap().unwrap().is_none());
    }
    // Once they are answered, their idle connections give way to a new one.
    let (status, _) = get(a, "/healthz").unwrap();
    assert!(status.contains(" 200 "), "{status}");
}
