//! The study endpoints over real HTTP: two studies at once, iterations (predicted
//! versus actual), one design's diagnostics, CSV and JSON export, cancel, metrics,
//! and the token on read endpoints when configured.

use rotor_api::client::Client;
use rotor_e2e::{Server, Worker, analytic_study, case1, wait_over, write_worker_config};
use std::time::Duration;

const TOKEN: &str = "rest-token-0123456789abcdef";

#[test]
fn studies_run_side_by_side_and_report_everything() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("rest.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let a = client.create_study(&analytic_study(10)).unwrap().id;
    let mut other = analytic_study(8);
    other.name = "second".into();
    let b = client.create_study(&other).unwrap().id;
    let cfg = write_worker_config(dir.path(), &[]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
    let sa = wait_over(&client, &a, Duration::from_secs(60));
    let sb = wait_over(&client, &b, Duration::from_secs(60));
    assert_eq!(
        (sa.state.as_str(), sb.state.as_str()),
        ("finished", "finished")
    );
    assert!(sa.best_feasible.is_some());
    let list: Vec<serde_json::Value> = client.get_json("/v1/studies").unwrap();
    assert_eq!(list.len(), 2);

    let designs = client.designs(&a).unwrap();
    let iters: Vec<serde_json::Value> = client
        .get_json(&format!("/v1/studies/{a}/iterations"))
        .unwrap();
    assert_eq!(
        iters[0]["through"], -1,
        "the first call sees an empty history"
    );
    let proposed: Vec<&serde_json::Value> = iters
        .iter()
        .flat_map(|i| i["designs"].as_array().unwrap())
        .collect();
    assert_eq!(
        proposed.len(),
        designs.len(),
        "every design comes from one optimizer call"
    );
    let compared = proposed
        .iter()
        .filter(|d| d["predicted"]["objective"].is_f64() && d["actual"]["objective"].is_f64())
        .count();
    assert!(
        compared >= 1,
        "no design with predicted and actual values: {iters:?}"
    );
    assert!(
        proposed
            .iter()
            .any(|d| d["move_limits"]["x1"]["lower"].is_f64())
    );

    let d0: serde_json::Value = client
        .get_json(&format!("/v1/studies/{a}/designs/0"))
        .unwrap();
    assert!(d0["evaluation"]["diagnostics"]["radius"].is_f64(), "{d0}");
    assert_eq!(d0["phase"], "baseline");

    let csv = client
        .get_text(&format!("/v1/studies/{a}/export?format=csv"))
        .unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "index,phase,state,feasible,objective,x1,x2,x3,g_1,failure"
    );
    assert_eq!(lines.count(), designs.len());
    let json: serde_json::Value = client
        .get_json(&format!("/v1/studies/{a}/export?format=json"))
        .unwrap();
    assert_eq!(json["designs"].as_array().unwrap().len(), designs.len());
    assert_eq!(json["spec"]["name"], "analytic-ball");
    let e = client
        .get_text(&format!("/v1/studies/{a}/export?format=xml"))
        .unwrap_err();
    assert_eq!(e.status(), Some(400));

    let metrics = client.get_text("/metrics").unwrap();
    assert!(metrics.contains("rotor_jobs{state=\"done\"}"), "{metrics}");
    assert_eq!(client.get_text("/healthz").unwrap().trim(), "ok");
}

#[test]
fn cancel_and_read_auth() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("cancel.db"), TOKEN, &["--auth-reads"]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&case1()).unwrap().id;
    let anon = Client::new(&server.url, None);
    let e = anon.study(&id).unwrap_err();
    assert_eq!((e.status(), e.code()), (Some(401), Some("unauthorized")));
    let s = client.cancel(&id).unwrap();
    assert_eq!(s.state, rotor_api::StudyState::Cancelled);
    let designs = client.designs(&id).unwrap();
    assert!(
        !designs.is_empty()
            && designs
                .iter()
                .all(|d| d.state == rotor_api::DesignState::Cancelled)
    );
    let e = client.cancel(&id).unwrap_err();
    assert_eq!((e.status(), e.code()), (Some(409), Some("conflict")));
}
