//! Authorization against a real coordinator: reads need a token unless
//! `--open-reads`; the `Bearer` scheme is case-insensitive; blank, short or
//! repeated tokens are refused at start with the reason; per-role tokens (worker,
//! submitter, reader) reach their own routes only (403 elsewhere, 401 for a
//! token that is none of ours).

use rotor_api::client::Client;
use rotor_e2e::{Server, analytic_study, binaries};
use std::io::{Read, Write};
use std::net::TcpStream;

const MAIN: &str = "main-token-0123456789";
const WORKER: &str = "worker-token-0123456789";
const SUBMITTER: &str = "submitter-token-0123456789";
const READER: &str = "reader-token-0123456789";

/// Status code of `method path` with `auth` as the Authorization header (if any).
fn status(url: &str, method: &str, path: &str, auth: Option<&str>, body: &str) -> u16 {
    let addr = url.trim_start_matches("http://");
    let mut s = TcpStream::connect(addr).unwrap();
    let auth = auth
        .map(|a| format!("Authorization: {a}\r\n"))
        .unwrap_or_default();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: t\r\n{auth}Content-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut out = String::new();
    s.read_to_string(&mut out).unwrap();
    out.split_whitespace().nth(1).unwrap().parse().unwrap()
}

fn start_refused(token: &str, extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(&binaries().server)
        .arg("--db")
        .arg(dir.path().join("x.db"))
        .args(["--bind", "127.0.0.1:0", "--token", token])
        .args(extra)
        .env_remove("ROTOR_TOKEN")
        .output()
        .unwrap();
    assert!(!out.status.success(), "started with token {token:?}");
    String::from_utf8_lossy(&out.stderr).to_string()
}

#[test]
fn tokens_are_checked_at_start() {
    let e = start_refused("   ", &[]);
    assert!(e.contains("token") && e.contains("blank"), "{e}");
    let e = start_refused("x", &[]);
    assert!(e.contains("1 characters, fewer than 16"), "{e}");
    let e = start_refused("two words-0123456789", &[]);
    assert!(e.contains("whitespace"), "{e}");
}

#[test]
fn reads_need_a_token_by_default_and_the_scheme_is_case_insensitive() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("a.db"), MAIN, &[]);
    let u = &server.url;
    assert_eq!(status(u, "GET", "/v1/studies", None, ""), 401);
    assert_eq!(
        status(u, "GET", "/v1/studies", Some(&format!("Bearer {MAIN}")), ""),
        200
    );
    assert_eq!(
        status(u, "GET", "/v1/studies", Some(&format!("bearer {MAIN}")), ""),
        200
    );
    assert_eq!(
        status(
            u,
            "GET",
            "/v1/studies",
            Some(&format!("BEARER  {MAIN} ")),
            ""
        ),
        200
    );
    assert_eq!(
        status(u, "GET", "/v1/studies", Some(&format!("Basic {MAIN}")), ""),
        401
    );
    assert_eq!(
        status(
            u,
            "GET",
            "/v1/studies",
            Some("Bearer wrong-token-0123456789"),
            ""
        ),
        401
    );
    // Operations stay open.
    assert_eq!(status(u, "GET", "/healthz", None, ""), 200);

    let open = Server::start(&dir.path().join("b.db"), MAIN, &["--open-reads"]);
    assert_eq!(status(&open.url, "GET", "/v1/studies", None, ""), 200);
    assert_eq!(status(&open.url, "POST", "/v1/studies", None, "{}"), 401);
}

#[test]
fn each_role_reaches_its_own_routes() {
    let dir = tempfile::tempdir().unwrap();
    // Per-role tokens through the environment, as a deployment gives them.
    let server = Server::start_with(
        &dir.path().join("r.db"),
        MAIN,
        &[],
        None,
        &[
            ("ROTOR_WORKER_TOKEN", WORKER),
            ("ROTOR_SUBMITTER_TOKEN", SUBMITTER),
            ("ROTOR_READER_TOKEN", READER),
        ],
    );
    let url = server.url.clone();
    let spec = serde_json::to_string(&analytic_study(4)).unwrap();
    let lease = r#"{"worker_id":"w","kinds":["external"]}"#;
    let b = |t: &str| format!("Bearer {t}");

    // Submitter: create, cancel, read; not the worker protocol.
    assert_eq!(
        status(&url, "POST", "/v1/studies", Some(&b(SUBMITTER)), &spec),
        201
    );
    assert_eq!(
        status(&url, "GET", "/v1/studies", Some(&b(SUBMITTER)), ""),
        200
    );
    assert_eq!(
        status(
            &url,
            "POST",
            "/v1/jobs/lease?wait_ms=0",
            Some(&b(SUBMITTER)),
            lease
        ),
        403
    );
    // Reader: read only.
    assert_eq!(
        status(&url, "GET", "/v1/studies", Some(&b(READER)), ""),
        200
    );
    assert_eq!(
        status(&url, "POST", "/v1/studies", Some(&b(READER)), &spec),
        403
    );
    assert_eq!(
        status(
            &url,
            "POST",
            "/v1/jobs/lease?wait_ms=0",
            Some(&b(READER)),
            lease
        ),
        403
    );
    // Worker: the worker protocol only.
    assert_eq!(
        status(
            &url,
            "POST",
            "/v1/jobs/lease?wait_ms=0",
            Some(&b(WORKER)),
            lease
        ),
        200
    );
    assert_eq!(
        status(&url, "GET", "/v1/studies", Some(&b(WORKER)), ""),
        403
    );
    assert_eq!(
        status(&url, "POST", "/v1/studies", Some(&b(WORKER)), &spec),
        403
    );
    // The main token: everything.
    let client = Client::new(&url, Some(MAIN.into()));
    assert_eq!(
        client
            .get_json::<Vec<serde_json::Value>>("/v1/studies")
            .unwrap()
            .len(),
        1
    );
}
