//! The web dashboard in a real browser (issue #15): `rotor-server` with protected
//! reads and two `rotor-worker`s run case 1 while headless Chromium, driven over
//! WebDriver, watches it. Checked: the page asks for the token once; the study
//! appears in the list; its objective history gains points while it runs, with
//! no page reload (a marker set on `window` survives); the designs table ends
//! with all 23 designs; a design page shows the phugoid root the API reports;
//! unknown studies and designs get the 404 page; a lost coordinator gets the
//! banner. Screenshots go beside the test binaries, or to `docs/screenshots/`
//! with `UPDATE_SCREENSHOTS=1`.
//!
//! Skipped with a message when Chromium or chromedriver is missing, unless
//! `ROTOR_REQUIRE_BROWSER=1`.

use rotor_api::client::Client;
use rotor_e2e::webdriver::{Browser, browser_tests_allowed};
use rotor_e2e::{Server, Worker, case1, wait_over};
use serde_json::json;
use std::path::PathBuf;
use std::time::Duration;

const TOKEN: &str = "dashboard-token-0123456789";
const LONG: Duration = Duration::from_secs(180);

/// Where the screenshots go: `docs/screenshots/` with `UPDATE_SCREENSHOTS=1`
/// (to commit them, as the README shows them), else beside the test binaries,
/// so that a plain test run leaves the work tree as it was.
fn screenshots() -> PathBuf {
    if std::env::var("UPDATE_SCREENSHOTS").is_ok_and(|v| v == "1") {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/screenshots"))
    } else {
        rotor_e2e::target_dir().join("screenshots")
    }
}

#[test]
fn dashboard_follows_case1_in_a_browser() {
    if !browser_tests_allowed() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut server = Server::start(&dir.path().join("dash.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let browser = Browser::start(1280, 800).expect("headless chromium starts");

    // The list asks for the token (reads are protected), once.
    browser.goto(&format!("{}/", server.url));
    browser.wait_for(
        "the token form",
        "return !document.getElementById('login').hidden",
        LONG,
    );
    browser.exec(
        "document.getElementById('token').value = arguments[0];
         document.getElementById('login').requestSubmit();",
        json!([TOKEN]),
    );
    browser.wait_for(
        "the empty list",
        "return document.getElementById('studies').textContent.includes('No studies yet')",
        LONG,
    );

    // The study appears once submitted (the list polls; no reload).
    let id = client.create_study(&case1()).unwrap().id;
    let cfg = dir.path().join("none.toml");
    std::fs::write(&cfg, "").unwrap();
    let _w1 = Worker::start(&server.url, TOKEN, &cfg, 1);
    let _w2 = Worker::start(&server.url, TOKEN, &cfg, 1);
    let name = case1().name;
    let link = browser.wait_for(
        "the study in the list",
        &format!(
            "const a = document.querySelector('#studies-table a[href=\"/studies/{id}\"]');
             return a && a.textContent"
        ),
        LONG,
    );
    assert_eq!(link, json!(name));
    // The token is in session storage, never in the address.
    let url = browser.exec("return location.href", json!([]));
    assert!(!url.as_str().unwrap().contains(TOKEN), "{url}");

    // The study page: its objective history grows while the study runs.
    browser.goto(&format!("{}/studies/{id}", server.url));
    browser.exec("window.__rotorMarker = 'no reload'", json!([]));
    let points = "const f = document.getElementById('fig-objective');
                  return f ? Number(f.dataset.points) : 0";
    let first = browser
        .wait_for(
            "a first point",
            &format!("const n = (() => {{ {points} }})(); return n > 0 && n"),
            LONG,
        )
        .as_u64()
        .unwrap();
    let state = client.study(&id).unwrap();
    assert!(
        !state.is_over(),
        "the study ended before the page showed it running"
    );
    let more = browser
        .wait_for(
            "more points while the study runs",
            &format!("const n = (() => {{ {points} }})(); return n > {first} && n"),
            LONG,
        )
        .as_u64()
        .unwrap();
    assert!(more > first);
    assert_eq!(
        browser.exec("return window.__rotorMarker", json!([])),
        json!("no reload"),
        "the page was reloaded"
    );

    // At the end: all 23 designs in the table, the page never reloaded.
    let s = wait_over(&client, &id, LONG);
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert_eq!(s.designs_total, 23);
    browser.wait_for(
        "23 rows in the designs table",
        "return document.querySelectorAll('#designs-table tbody tr').length === 23",
        LONG,
    );
    browser.wait_for(
        "the live label cleared once the study is over",
        "return document.getElementById('live').textContent === ''",
        LONG,
    );
    assert_eq!(
        browser.exec("return window.__rotorMarker", json!([])),
        json!("no reload")
    );
    for fig in [
        "fig-objective",
        "fig-var-0",
        "fig-tf",
        "fig-damping",
        "fig-loads",
        "fig-constraints",
        "fig-poles",
    ] {
        let n = browser.exec(
            "const f = document.getElementById(arguments[0]); return f ? Number(f.dataset.points) : -1",
            json!([fig]),
        );
        assert!(n.as_i64().unwrap() > 0, "{fig}: {n}");
    }
    // Sorting by objective, by keyboard-reachable header buttons.
    browser.exec(
        "document.querySelector('#designs-table th button[data-key=\"objective\"]').click()",
        json!([]),
    );
    let sorted = browser.exec(
        "return [...document.querySelectorAll('#designs-table tbody tr')].map(r => r.children[4].textContent)",
        json!([]),
    );
    assert_eq!(sorted.as_array().unwrap().len(), 23);
    browser.exec("window.scrollTo(0, 0)", json!([]));
    browser.screenshot(&screenshots().join("study.png"));
    browser.exec(
        "document.getElementById('fig-poles').scrollIntoView({block: 'center'})",
        json!([]),
    );
    browser.screenshot(&screenshots().join("study-poles.png"));
    eprintln!("screenshots in {}", screenshots().display());

    // A design page: the phugoid root as the API has it.
    let design: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    let re = design["evaluation"]["diagnostics"]["flight"]["modes"]["phugoid"]["roots"][0]["re"]
        .as_f64()
        .unwrap();
    browser.goto(&format!("{}/studies/{id}/designs/0", server.url));
    let text = browser.wait_for(
        "the phugoid root",
        "const p = document.getElementById('phugoid-root'); return p && p.textContent",
        LONG,
    );
    let text = text.as_str().unwrap();
    assert!(text.starts_with("Phugoid root: "), "{text}");
    let shown: f64 = text["Phugoid root: ".len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .replace('−', "-")
        .parse()
        .unwrap();
    assert!(
        (shown - re).abs() <= 1e-3 * re.abs(),
        "shown {shown}, API {re}"
    );
    assert!(text.contains('±') && text.contains("1/s"), "{text}");
    for table in [
        "constraints-table",
        "eigen-table",
        "deriv-table",
        "floquet-table",
        "modes-table",
        "loads-table",
    ] {
        let rows = browser.exec(
            "const t = document.getElementById(arguments[0]); return t ? t.tBodies[0].rows.length : 0",
            json!([table]),
        );
        assert!(rows.as_u64().unwrap() > 0, "{table}");
    }
    browser.screenshot(&screenshots().join("design.png"));

    // Phone width: nothing wider than the screen but the tables' own scrollers.
    browser.resize(390, 844);
    browser.goto(&format!("{}/studies/{id}", server.url));
    browser.wait_for(
        "the table at phone width",
        "return document.querySelectorAll('#designs-table tbody tr').length === 23",
        LONG,
    );
    let overflow = browser.exec(
        "return document.documentElement.scrollWidth - window.innerWidth",
        json!([]),
    );
    assert!(overflow.as_i64().unwrap() <= 1, "overflow {overflow} px");
    browser.screenshot(&screenshots().join("study-phone.png"));
    browser.resize(1280, 800);

    // Unknown study and unknown design: the 404 page.
    for path in [
        "/studies/no-such-study".to_string(),
        format!("/studies/{id}/designs/999"),
    ] {
        browser.goto(&format!("{}{path}", server.url));
        let h = browser.wait_for(
            "the 404 page",
            "const h = document.querySelector('.notfound h1'); return h && h.textContent",
            LONG,
        );
        assert!(h.as_str().unwrap().contains("404"), "{path}: {h}");
    }

    // A lost coordinator: the banner, while the page keeps retrying.
    browser.goto(&format!("{}/", server.url));
    browser.wait_for(
        "the list again",
        &format!("return !!document.querySelector('#studies-table a[href=\"/studies/{id}\"]')"),
        LONG,
    );
    server.kill();
    let banner = browser.wait_for(
        "the lost-connection banner",
        "const b = document.getElementById('banner'); return !b.hidden && b.textContent",
        LONG,
    );
    assert!(banner.as_str().unwrap().contains("retrying"), "{banner}");
}

/// `rotor run` prints its dashboard's URL when it starts, with the token as a
/// hint beside it (never in the URL), and serves the page while it runs.
#[test]
fn rotor_run_prints_the_dashboard_url() {
    use std::io::BufRead;
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("analytic.toml");
    std::fs::write(
        &study,
        toml::to_string(&rotor_e2e::analytic_study(12)).unwrap(),
    )
    .unwrap();
    let config = rotor_e2e::write_worker_config(dir.path(), &["--sleep-ms", "300"]);
    let mut child = std::process::Command::new(&rotor_e2e::binaries().rotor)
        .arg("run")
        .arg(&study)
        .args(["--workers", "1", "--quiet", "--json"])
        .arg("--db")
        .arg(dir.path().join("run.db"))
        .arg("--worker-config")
        .arg(&config)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = std::io::BufReader::new(child.stderr.take().unwrap()).lines();
    let url = lines
        .by_ref()
        .map_while(Result::ok)
        .find_map(|l| {
            l.strip_prefix("dashboard: ")
                .and_then(|u| u.split_whitespace().next())
                .map(str::to_string)
        })
        .expect("a dashboard line");
    let hint = lines.next().unwrap().unwrap();
    let token = hint
        .strip_prefix("  the page asks once for this run's read token: ")
        .unwrap_or_else(|| panic!("no token hint: {hint}"))
        .trim()
        .to_string();
    assert!(token.len() >= 16, "{hint}");
    assert!(!url.contains(&token), "the token is in the URL {url}");
    let (base, path) = url.split_at(url.find("/studies/").expect("a study page"));
    let page = Client::new(base, None).get_text(path).unwrap();
    assert!(page.contains("/assets/app.js"), "{page}");
    let id = path.trim_start_matches("/studies/");
    let hist: rotor_api::views::HistoryView = Client::new(base, Some(token))
        .get_json(&format!("/v1/studies/{id}/history"))
        .unwrap();
    assert_eq!(hist.study.id, id);
    // SAFETY: kill(2) on our own child with a valid signal.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let _ = child.wait();
}
