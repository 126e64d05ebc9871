//! Generated hostile requests against a real coordinator holding a study: 1,500
//! requests (seeded; `ROTOR_FUZZ_SEED`, `ROTOR_FUZZ_N`) over every route and
//! some that do not exist, with mangled paths (percent-encoded bytes, long and
//! empty segments), duplicated and malformed queries, missing, wrong and
//! lower-case credentials, wrong content types, and bodies derived from valid
//! ones by dropping, retyping and inflating fields, or plain garbage. Every
//! answer is a complete HTTP response below 500, the connection is never reset,
//! and the stored study is unchanged afterwards.

use rotor_api::client::Client;
use rotor_e2e::{Rng, Server, analytic_study, fingerprint};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

const TOKEN: &str = "fuzz-token-0123456789";

/// A JSON value mangled: a field dropped, retyped or inflated, recursively.
fn mangle(rng: &mut Rng, v: &serde_json::Value, depth: usize) -> serde_json::Value {
    use serde_json::{Value, json};
    let odd = [
        json!(null),
        json!(-1e308),
        json!(1e308),
        json!(-1),
        json!(0),
        json!(u64::MAX),
        json!(""),
        json!("\u{0}\u{1b}[31m"),
        json!("x".repeat(5000)),
        json!([]),
        json!({}),
        json!(true),
        json!([[[[[[[[[[1]]]]]]]]]]),
    ];
    if depth > 6 || rng.below(6) == 0 {
        return rng.pick(&odd).clone();
    }
    match v {
        Value::Object(m) => {
            let mut m = m.clone();
            let keys: Vec<String> = m.keys().cloned().collect();
            if !keys.is_empty() {
                let k = rng.pick(&keys).clone();
                match rng.below(4) {
                    0 => {
                        m.remove(&k);
                    }
                    1 => {
                        m.insert(k.clone(), mangle(rng, &m[&k], depth + 1));
                    }
                    2 => {
                        m.insert(format!("{k}_unknown"), json!(1));
                    }
                    _ => {
                        let inner = mangle(rng, &m[&k], depth + 1);
                        m.insert(k, inner);
                    }
                }
            }
            Value::Object(m)
        }
        Value::Array(a) if !a.is_empty() => {
            let mut a = a.clone();
            let i = rng.below(a.len());
            a[i] = mangle(rng, &a[i], depth + 1);
            if rng.below(3) == 0 {
                a.truncate(i);
            }
            Value::Array(a)
        }
        _ => rng.pick(&odd).clone(),
    }
}

/// Sends raw bytes; returns the status code and the body, or panics on a reset
/// or a broken answer.
fn send(addr: &str, request: &[u8], what: &str) -> (u16, String, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    // The server may answer (e.g. 413, 431) and close before the whole request is
    // written: a write error is fine when an answer follows.
    let _ = s.write_all(request);
    let mut out = Vec::new();
    match s.read_to_end(&mut out) {
        Ok(_) => {}
        Err(e) if !out.is_empty() => {
            let _ = e;
        }
        Err(e) => panic!("{what}: no answer ({e})"),
    }
    let text = String::from_utf8_lossy(&out);
    let (head, body) = text
        .split_once("\r\n\r\n")
        .map(|(h, b)| (h.to_string(), b.to_string()))
        .unwrap_or_default();
    let status = text
        .strip_prefix("HTTP/1.1 ")
        .and_then(|t| t.get(..3))
        .and_then(|c| c.parse().ok())
        .unwrap_or_else(|| {
            panic!(
                "{what}: not an HTTP answer: {:?}",
                &text[..text.len().min(200)]
            )
        });
    (status, head, body)
}

#[test]
fn generated_hostile_requests_get_no_5xx_and_change_nothing_stored() {
    let seed: u64 = std::env::var("ROTOR_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_F00D);
    let n: usize = std::env::var("ROTOR_FUZZ_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_500);
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("fuzz.db"),
        TOKEN,
        &[
            "--max-body-bytes",
            "65536",
            "--max-result-bytes",
            "65536",
            "--body-timeout-ms",
            "1000",
        ],
    );
    let addr = server.url.trim_start_matches("http://").to_string();
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let spec = analytic_study(6);
    let id = client.create_study(&spec).unwrap().id;
    let before = (
        client
            .get_text(&format!("/v1/studies/{id}/designs"))
            .unwrap(),
        fingerprint(&client.designs(&id).unwrap()),
    );
    let spec_json = serde_json::to_value(&spec).unwrap();
    let lease_json = serde_json::json!({"worker_id": "fuzz", "kinds": ["trim"], "max_jobs": 2});
    let result_json = serde_json::json!({"lease_id": "l", "job_id": "1", "worker_id": "fuzz", "output": {}, "seconds": 0.1});

    let mut rng = Rng(seed | 1);
    let segments = [
        id.as_str(),
        "%FF",
        "%00",
        "..",
        "",
        "0",
        "-1",
        "99999999999999999999",
        "nope",
        "%E2%82",
        "a%2Fb",
    ];
    let long = "x".repeat(20_000);
    // Beyond hyper's fixed request-target limit: its own 414.
    let longer = "y".repeat(70_000);
    let mut counts = std::collections::BTreeMap::<u16, usize>::new();
    let mut problems = std::collections::BTreeMap::<String, usize>::new();
    let mut created = 0;
    let mut slowest = (Duration::ZERO, String::new());
    for k in 0..n {
        // "G(T" does not parse as a method: hyper's own 400.
        let method = *rng.pick(&[
            "GET", "GET", "GET", "GET", "POST", "POST", "POST", "POST", "POST", "PUT", "DELETE",
            "PATCH", "HEAD", "OPTIONS", "G(T",
        ]);
        let seg = if rng.below(40) == 0 {
            long.as_str()
        } else if rng.below(60) == 0 {
            longer.as_str()
        } else {
            *rng.pick(&segments)
        };
        let seg2 = *rng.pick(&segments);
        let path = match rng.below(14) {
            0 => "/v1/studies".to_string(),
            1 => format!("/v1/studies/{seg}"),
            2 => format!("/v1/studies/{seg}/designs"),
            3 => format!("/v1/studies/{seg}/designs/{seg2}"),
            4 => format!("/v1/studies/{seg}/iterations"),
            5 => format!("/v1/studies/{seg}/export"),
            // Cancelling the real study would be a legitimate change.
            6 => format!(
                "/v1/studies/{}/cancel",
                if seg == id { "nope" } else { seg }
            ),
            7 => "/v1/jobs/lease".to_string(),
            8 => format!("/v1/jobs/{seg}/heartbeat"),
            9 => format!("/v1/jobs/{seg}/complete"),
            10 => "/v1/jobs/complete".to_string(),
            11 => format!("/v1/jobs/{seg}/fail"),
            12 => rng
                .pick(&[
                    "/healthz",
                    "/metrics",
                    "/openapi.json",
                    "/",
                    "/v2",
                    "//v1//studies",
                ])
                .to_string(),
            _ => format!("/{seg}/{seg2}"),
        };
        let query = match rng.below(6) {
            0 => "?wait_ms=0".to_string(),
            1 => "?wait_ms=0&wait_ms=1".to_string(),
            2 => "?wait_ms=-5".to_string(),
            3 => format!("?format={}", rng.pick(&["csv", "json", "xml", "%FF", ""])),
            4 => "?%FF=%FF&&=".to_string(),
            _ => String::new(),
        };
        let auth = match rng.below(6) {
            0 => String::new(),
            1 => "Authorization: Bearer wrong-token-0123456789\r\n".to_string(),
            2 => format!("Authorization: bearer {TOKEN}\r\n"),
            3 => "Authorization: Basic Zm9vOmJhcg==\r\n".to_string(),
            _ => format!("Authorization: Bearer {TOKEN}\r\n"),
        };
        let content_type = *rng.pick(&[
            "application/json",
            "application/json",
            "text/plain",
            "application/x-www-form-urlencoded",
            "",
        ]);
        let base = match rng.below(3) {
            0 => &spec_json,
            1 => &lease_json,
            _ => &result_json,
        };
        let body: Vec<u8> = match rng.below(8) {
            0 => Vec::new(),
            1 => (0..rng.below(300)).map(|_| rng.next_u64() as u8).collect(),
            2 => b"{\"name\": ".to_vec(),
            3 => "[".repeat(5000).into_bytes(),
            _ => serde_json::to_vec(&mangle(&mut rng, base, 0)).unwrap(),
        };
        // Keep the legitimate creation of an identical study from counting as
        // a change: mangled specs that happen to be valid create studies.
        let mut req = format!("{method} {path}{query} HTTP/1.1\r\nHost: fuzz\r\n{auth}");
        if !content_type.is_empty() {
            req.push_str(&format!("Content-Type: {content_type}\r\n"));
        }
        match rng.below(10) {
            0 => req.push_str("Content-Length: 99999999999\r\n"),
            1 => req.push_str(&format!("X-Big: {}\r\n", "h".repeat(40_000))),
            // More header fields than hyper reads: its own 431.
            2 => (0..150).for_each(|i| req.push_str(&format!("X-Many-{i}: {i}\r\n"))),
            _ => req.push_str(&format!("Content-Length: {}\r\n", body.len())),
        }
        req.push_str("Connection: close\r\n\r\n");
        let mut bytes = req.into_bytes();
        bytes.extend_from_slice(&body);
        let what = format!(
            "request {k}: {method} {}{query}",
            &path[..path.len().min(80)]
        );
        let t0 = std::time::Instant::now();
        let (status, head, body) = send(&addr, &bytes, &what);
        // Every error answer is an RFC 9457 problem with our code, hyper's own
        // refusals of a head it cannot parse (400, 414, 431) included.
        if status >= 400 && method != "HEAD" {
            assert!(
                head.to_ascii_lowercase()
                    .contains("\r\ncontent-type: application/problem+json"),
                "{what}: {status} without a problem content type: {head}"
            );
            let v: serde_json::Value = serde_json::from_str(&body).unwrap_or_else(|e| {
                panic!("{what}: {status} with a non-JSON body ({e}): {body:?}")
            });
            assert_eq!(v["status"], status, "{what}: {body}");
            for member in ["type", "title", "detail", "code"] {
                assert!(v[member].is_string(), "{what}: {status} {body}");
            }
            *problems
                .entry(v["code"].as_str().unwrap().to_string())
                .or_default() += 1;
        }
        let took = t0.elapsed();
        if took > slowest.0 {
            slowest = (took, what.clone());
        }
        assert!(status < 500, "{what}: answered {status}");
        if status == 201 {
            created += 1;
        }
        *counts.entry(status).or_default() += 1;
    }
    eprintln!(
        "fuzz: {n} requests (seed {seed:#x}), statuses {counts:?}; slowest {:?}: {}",
        slowest.0, slowest.1
    );
    eprintln!("fuzz: problem codes {problems:?}");
    if n >= 1000 {
        // The generator reached hyper's own refusals and the router's.
        for code in [
            "uri_too_long",
            "headers_too_large",
            "bad_request",
            "not_found",
        ] {
            assert!(problems.contains_key(code), "no {code} among {problems:?}");
        }
    }
    // Nothing stored changed: the study's designs are as before, and the only new
    // studies are those the coordinator said it created.
    let after = (
        client
            .get_text(&format!("/v1/studies/{id}/designs"))
            .unwrap(),
        fingerprint(&client.designs(&id).unwrap()),
    );
    assert_eq!(before, after);
    let all: Vec<serde_json::Value> = client.get_json("/v1/studies").unwrap();
    assert_eq!(all.len(), 1 + created);
    assert!(client.get_text("/healthz").is_ok());
}
