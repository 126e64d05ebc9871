//! /openapi.json is generated from the routes: every documented operation answers
//! (not the unknown-route fallback), the documented set is the expected surface, and
//! every operation is typed (request body, success and error schemas).

use rotor_api::client::Client;
use rotor_server::startup::{Coordinator, ServerConfig};

const EXPECTED: &[(&str, &str)] = &[
    ("get", "/healthz"),
    ("get", "/metrics"),
    ("get", "/v1/studies"),
    ("post", "/v1/studies"),
    ("get", "/v1/studies/{id}"),
    ("post", "/v1/studies/{id}/cancel"),
    ("post", "/v1/studies/{id}/unpin"),
    ("get", "/v1/studies/{id}/designs"),
    ("get", "/v1/studies/{id}/designs/{index}"),
    ("get", "/v1/studies/{id}/export"),
    ("get", "/v1/studies/{id}/iterations"),
    ("get", "/v1/studies/{id}/history"),
    ("post", "/v1/jobs/lease"),
    ("post", "/v1/jobs/complete"),
    ("post", "/v1/jobs/{id}/complete"),
    ("post", "/v1/jobs/{id}/fail"),
    ("post", "/v1/jobs/{id}/heartbeat"),
];

/// POST operations that take no request body.
const BODILESS: &[(&str, &str)] = &[
    ("post", "/v1/studies/{id}/cancel"),
    ("post", "/v1/studies/{id}/unpin"),
];

/// Operations that take no input and need no token, so that no client error (4xx)
/// is theirs to document; they document the error body on their 500.
const NO_CLIENT_ERRORS: &[(&str, &str)] = &[("get", "/healthz"), ("get", "/metrics")];

/// The served document, from a coordinator on a fresh database.
fn served_openapi() -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let rt = tokio::runtime::Runtime::new().unwrap();
    let cfg = ServerConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        db: dir.path().join("o.db"),
        token: Some("tok-0123456789abcdef".into()),
        ..ServerConfig::default()
    };
    let c = rt.block_on(Coordinator::start(&cfg)).unwrap();
    let url = format!("http://{}", c.addr);
    rt.spawn(c.serve(std::future::pending()));
    Client::new(&url, Some("tok-0123456789abcdef".into()))
        .get_json("/openapi.json")
        .unwrap()
}

/// The component a `$ref` names (`#/components/schemas/X`), if the document has it.
fn component<'a>(doc: &'a serde_json::Value, r: &str) -> Option<&'a serde_json::Value> {
    let name = r.strip_prefix("#/components/schemas/")?;
    doc["components"]["schemas"].get(name)
}

/// Whether `schema` is a `$ref` to a component, or an array of them.
fn is_ref(schema: &serde_json::Value) -> bool {
    schema["$ref"].is_string() || (schema["type"] == "array" && schema["items"]["$ref"].is_string())
}

/// Every `$ref` anywhere below `v`.
fn refs<'a>(v: &'a serde_json::Value, out: &mut Vec<&'a str>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                match (k.as_str(), x) {
                    ("$ref", serde_json::Value::String(r)) => out.push(r),
                    _ => refs(x, out),
                }
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| refs(x, out)),
        _ => {}
    }
}

#[test]
fn every_operation_is_typed() {
    let doc = served_openapi();
    let error_ref = "#/components/schemas/ErrorBody";
    assert!(component(&doc, error_ref).is_some(), "no ErrorBody schema");
    let mut problems = Vec::new();
    for (path, ops) in doc["paths"].as_object().unwrap() {
        for (method, op) in ops.as_object().unwrap() {
            let at = format!("{method} {path}");
            let key = (method.as_str(), path.as_str());
            // A request body (when the method takes one): JSON, a component's $ref.
            let takes_body =
                matches!(method.as_str(), "post" | "put" | "patch") && !BODILESS.contains(&key);
            match op.get("requestBody") {
                Some(b) => {
                    let schema = &b["content"]["application/json"]["schema"];
                    if !schema["$ref"].is_string() {
                        problems.push(format!("{at}: request body is not a $ref: {b}"));
                    }
                }
                None if takes_body => problems.push(format!("{at}: no request body")),
                None => {}
            }
            // Path parameters are the template's; the others are query parameters.
            for p in op["parameters"].as_array().into_iter().flatten() {
                let in_path = path.contains(&format!("{{{}}}", p["name"].as_str().unwrap()));
                if (p["in"] == "path") != in_path {
                    problems.push(format!("{at}: parameter {p} is in the wrong place"));
                }
            }
            let responses = op["responses"].as_object().unwrap();
            let mut success = 0;
            let mut client_errors = 0;
            for (status, r) in responses {
                let code: u16 = status.parse().unwrap_or(0);
                let content = r.get("content").and_then(|c| c.as_object());
                match code {
                    204 => {
                        success += 1;
                        if content.is_some_and(|c| !c.is_empty()) {
                            problems.push(format!("{at} {status}: a 204 with content"));
                        }
                    }
                    304 => {
                        if content.is_some_and(|c| !c.is_empty()) {
                            problems.push(format!("{at} {status}: a 304 with content"));
                        }
                    }
                    200..=299 => {
                        success += 1;
                        let Some(content) = content.filter(|c| !c.is_empty()) else {
                            problems.push(format!("{at} {status}: no content schema"));
                            continue;
                        };
                        for (media, m) in content {
                            let schema = &m["schema"];
                            let typed = if media == "application/json" {
                                is_ref(schema)
                            } else {
                                schema["type"] == "string"
                            };
                            if !typed {
                                problems.push(format!("{at} {status} {media}: untyped: {schema}"));
                            }
                        }
                    }
                    400.. => {
                        if (400..500).contains(&code) {
                            client_errors += 1;
                        }
                        let schema = content.and_then(|c| c.get(rotor_api::PROBLEM_JSON));
                        if schema.map(|m| &m["schema"]["$ref"]) != Some(&error_ref.into()) {
                            problems.push(format!("{at} {status}: not an ErrorBody"));
                        }
                    }
                    _ => problems.push(format!("{at} {status}: unexpected status")),
                }
            }
            if success == 0 {
                problems.push(format!("{at}: no success response"));
            }
            if client_errors == 0 && !NO_CLIENT_ERRORS.contains(&key) {
                problems.push(format!("{at}: no 4xx response"));
            }
            if !responses.keys().any(|s| s.starts_with(['4', '5'])) {
                problems.push(format!("{at}: no error response"));
            }
        }
    }
    let mut all = Vec::new();
    refs(&doc, &mut all);
    for r in all {
        if component(&doc, r).is_none() {
            problems.push(format!("unresolved $ref {r}"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn openapi_document_matches_the_routes() {
    let dir = tempfile::tempdir().unwrap();
    let rt = tokio::runtime::Runtime::new().unwrap();
    let cfg = ServerConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        db: dir.path().join("o.db"),
        token: Some("tok-0123456789abcdef".into()),
        ..ServerConfig::default()
    };
    let c = rt.block_on(Coordinator::start(&cfg)).unwrap();
    let url = format!("http://{}", c.addr);
    rt.spawn(c.serve(std::future::pending()));
    let client = Client::new(&url, Some("tok-0123456789abcdef".into()));
    let doc: serde_json::Value = client.get_json("/openapi.json").unwrap();
    let mut documented: Vec<(String, String)> = Vec::new();
    for (path, ops) in doc["paths"].as_object().unwrap() {
        for method in ops.as_object().unwrap().keys() {
            documented.push((method.clone(), path.clone()));
        }
    }
    documented.sort();
    let mut expected: Vec<(String, String)> = EXPECTED
        .iter()
        .map(|(m, p)| (m.to_string(), p.to_string()))
        .collect();
    expected.sort();
    assert_eq!(documented, expected);
    assert!(doc["components"]["securitySchemes"]["bearer"].is_object());
    // A sweep design's study-file parameters are part of the design view.
    let design = &doc["components"]["schemas"]["DesignView"]["properties"];
    assert!(design["parameters"].is_object(), "{design}");

    for (method, path) in &documented {
        let concrete = path.replace("{id}", "x").replace("{index}", "0");
        let r = match method.as_str() {
            "get" => client.get_text(&concrete).map(|_| ()),
            _ => client.post_raw(&concrete, "{}").map(|_| ()),
        };
        if let Err(e) = r {
            // 404 for the unknown study "x" or job "x" is fine; the route fallback is not.
            let msg = e.to_string();
            assert!(
                !msg.contains("no such endpoint") && e.status() != Some(405),
                "{method} {path}: {msg}"
            );
        }
    }
}
