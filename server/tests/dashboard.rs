//! The dashboard's Rust side: the pages are HTML with their content type and
//! need no token, the assets are embedded (and reference nothing outside the
//! coordinator), ETags answer 304, an unknown study's page is a 404 page, and
//! the history endpoint needs a token like every read.

use rotor_api::StudySpec;
use rotor_api::client::Client;
use rotor_server::dashboard::{APP_CSS, APP_JS, INDEX_HTML};
use rotor_server::startup::{Coordinator, ServerConfig};

const TOKEN: &str = "tok-0123456789abcdef";

/// A coordinator on a fresh database (its runtime kept alive by the caller).
fn start(dir: &std::path::Path) -> (tokio::runtime::Runtime, String) {
    let rt = tokio::runtime::Runtime::new().unwrap();
    let cfg = ServerConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        db: dir.join("d.db"),
        token: Some(TOKEN.into()),
        ..ServerConfig::default()
    };
    let c = rt.block_on(Coordinator::start(&cfg)).unwrap();
    let url = format!("http://{}", c.addr);
    rt.spawn(c.serve(std::future::pending()));
    (rt, url)
}

/// A plain GET: status, headers and body, without a token unless given.
fn get(
    url: &str,
    token: Option<&str>,
    if_none_match: Option<&str>,
) -> (u16, ureq::http::HeaderMap, String) {
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into();
    let mut r = agent.get(url);
    if let Some(t) = token {
        r = r.header("Authorization", format!("Bearer {t}"));
    }
    if let Some(e) = if_none_match {
        r = r.header("If-None-Match", e);
    }
    let mut resp = r.call().unwrap();
    let status = resp.status().as_u16();
    let headers = resp.headers().clone();
    let body = resp.body_mut().read_to_string().unwrap_or_default();
    (status, headers, body)
}

fn header<'a>(h: &'a ureq::http::HeaderMap, name: &str) -> &'a str {
    h.get(name).and_then(|v| v.to_str().ok()).unwrap_or("")
}

fn case1() -> StudySpec {
    StudySpec::from_toml_str(include_str!("../../studies/case1-soft-inplane.toml")).unwrap()
}

#[test]
fn assets_are_embedded_small_and_self_contained() {
    let total = INDEX_HTML.len() + APP_JS.len() + APP_CSS.len();
    assert!(total < 300 * 1024, "page weight {total} bytes");
    for (name, text) in [
        ("index.html", INDEX_HTML),
        ("app.js", APP_JS),
        ("app.css", APP_CSS),
    ] {
        // Nothing fetched from elsewhere: the only absolute URL is SVG's namespace.
        let outside = text
            .replace("http://www.w3.org/2000/svg", "")
            .contains("://");
        assert!(!outside, "{name} refers to another host");
    }
    assert!(INDEX_HTML.contains("data-status=\"200\""));
    assert!(INDEX_HTML.contains("/assets/app.js") && INDEX_HTML.contains("/assets/app.css"));
    // The token goes in a header, from session storage; never in a URL.
    assert!(APP_JS.contains("sessionStorage") && APP_JS.contains("'Bearer '"));
    assert!(!APP_JS.contains("?token") && !APP_JS.contains("localStorage"));
}

#[test]
fn pages_assets_etags_and_404() {
    let dir = tempfile::tempdir().unwrap();
    let (_rt, url) = start(dir.path());

    // The shell, without a token.
    let (s, h, body) = get(&format!("{url}/"), None, None);
    assert_eq!(s, 200);
    assert_eq!(header(&h, "content-type"), "text/html; charset=utf-8");
    assert_eq!(body, INDEX_HTML);
    assert!(header(&h, "content-security-policy").contains("default-src 'self'"));

    // The assets as built in, with their types and an ETag that answers 304.
    for (path, text, ty) in [
        ("/assets/app.js", APP_JS, "text/javascript; charset=utf-8"),
        ("/assets/app.css", APP_CSS, "text/css; charset=utf-8"),
    ] {
        let (s, h, body) = get(&format!("{url}{path}"), None, None);
        assert_eq!((s, header(&h, "content-type")), (200, ty), "{path}");
        assert_eq!(body, text, "{path}");
        let tag = header(&h, "etag").to_string();
        assert!(tag.starts_with('"'), "{path}: {tag:?}");
        let (s, h, body) = get(&format!("{url}{path}"), None, Some(&tag));
        assert_eq!((s, body.as_str()), (304, ""), "{path}");
        assert_eq!(header(&h, "etag"), tag);
    }

    // An unknown study (or a design index that is not a number): the 404 page.
    for path in [
        "/studies/no-such-study",
        "/studies/x/designs/0",
        "/studies/x/designs/abc",
    ] {
        let (s, h, body) = get(&format!("{url}{path}"), None, None);
        assert_eq!(s, 404, "{path}");
        assert_eq!(
            header(&h, "content-type"),
            "text/html; charset=utf-8",
            "{path}"
        );
        assert!(body.contains("data-status=\"404\""), "{path}");
    }

    // A study's pages exist once it does.
    let client = Client::new(&url, Some(TOKEN.into()));
    let id = client.create_study(&case1()).unwrap().id;
    for path in [format!("/studies/{id}"), format!("/studies/{id}/designs/0")] {
        let (s, _, body) = get(&format!("{url}{path}"), None, None);
        assert_eq!(s, 200, "{path}");
        assert!(body.contains("data-status=\"200\""), "{path}");
    }

    // The history: a read like the others (401 without the token), with an ETag.
    let hist = format!("{url}/v1/studies/{id}/history");
    assert_eq!(get(&hist, None, None).0, 401);
    let (s, h, body) = get(&hist, Some(TOKEN), None);
    assert_eq!(s, 200);
    assert!(header(&h, "content-type").starts_with("application/json"));
    let v: rotor_api::views::HistoryView = serde_json::from_str(&body).unwrap();
    assert_eq!(v.study.id, id);
    assert_eq!(v.kind, "optimization");
    assert_eq!(v.study.kind.as_deref(), Some("optimization"));
    assert_eq!(v.variables.len(), case1().design_variables.len());
    assert!(!v.constraints.is_empty() && !v.points.is_empty());
    let tag = header(&h, "etag").to_string();
    let (s, _, body) = get(&hist, Some(TOKEN), Some(&tag));
    assert_eq!((s, body.as_str()), (304, ""));
    assert_eq!(get(&hist, Some(TOKEN), Some("\"other\"")).0, 200);
    let (s, _, body) = get(&format!("{url}/v1/studies/nope/history"), Some(TOKEN), None);
    assert_eq!(s, 404);
    assert!(body.contains("not_found"), "{body}");

    // Every other read gets an ETag too (the list the dashboard polls).
    let list = format!("{url}/v1/studies");
    let (s, h, _) = get(&list, Some(TOKEN), None);
    assert_eq!(s, 200);
    let tag = header(&h, "etag").to_string();
    assert_eq!(get(&list, Some(TOKEN), Some(&tag)).0, 304);
    // Another method on a page: the JSON 405 of every route.
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into();
    let mut r = agent.post(format!("{url}/")).send("").unwrap();
    assert_eq!(r.status().as_u16(), 405);
    assert!(
        r.body_mut()
            .read_to_string()
            .unwrap()
            .contains("method_not_allowed")
    );
    // Unknown API routes stay JSON errors.
    let (s, h, _) = get(&format!("{url}/v1/nothing"), Some(TOKEN), None);
    assert_eq!(s, 404);
    assert!(header(&h, "content-type").starts_with("application/problem+json"));
}
