//! `Idempotency-Key` on `POST /v1/studies`, against a real coordinator: a retry
//! with the same key and body returns the first study (200, no duplicate), also
//! after the coordinator restarts; the same key with another body is 409; a bad
//! key is 400 naming the header; `Client::create_study` sends a fresh key.

use rotor_api::client::Client;
use rotor_e2e::{Server, analytic_study};

const TOKEN: &str = "idempotency-token-0123456789";

#[test]
fn a_retried_submission_returns_the_first_study() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("i.db");
    let mut server = Server::start(&db, TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let spec = analytic_study(4);

    let first = client.create_study_with_key(&spec, "key-1").unwrap();
    let again = client.create_study_with_key(&spec, "key-1").unwrap();
    assert_eq!(first.id, again.id);
    let list = |c: &Client| {
        c.get_json::<Vec<serde_json::Value>>("/v1/studies")
            .unwrap()
            .len()
    };
    assert_eq!(list(&client), 1);

    // Another body under the same key.
    let mut other = spec.clone();
    other.name = "another-study".into();
    let e = client.create_study_with_key(&other, "key-1").unwrap_err();
    assert_eq!(e.status(), Some(409), "{e}");
    assert!(e.to_string().contains(&first.id), "{e}");
    // A new key is a new study; the plain client call uses a fresh key each time.
    let second = client.create_study_with_key(&spec, "key-2").unwrap();
    assert_ne!(second.id, first.id);
    let third = client.create_study(&spec).unwrap();
    assert_ne!(third.id, second.id);
    assert_eq!(list(&client), 3);

    // Bad keys name the header.
    for bad in ["", "with space", &"k".repeat(201)] {
        let e = client.create_study_with_key(&spec, bad).unwrap_err();
        assert_eq!(e.status(), Some(400), "{bad:?}: {e}");
        assert!(e.to_string().contains("Idempotency-Key"), "{e}");
    }

    // The key is stored: after a restart the retry still finds the first study.
    let addr = server.url.trim_start_matches("http://").to_string();
    server.kill();
    let server = Server::start(&db, TOKEN, &["--bind", &addr]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let after = client.create_study_with_key(&spec, "key-1").unwrap();
    assert_eq!(after.id, first.id);
    assert_eq!(list(&client), 3);
}
