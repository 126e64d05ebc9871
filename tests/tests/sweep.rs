//! A sweep study end to end: case 1 with a 2 × 2 grid over the Lock number (a
//! study-file parameter) and the GJ scale (a design variable), through `rotor run`
//! with 2 workers. The same spec gives the same designs and evaluations twice; a
//! design's objective is `rotor-worker evaluate --set ...` of the same values, bit
//! for bit; the root loads are referred to the baseline with the same parameters;
//! `rotor show` (table and CSV) lists the parameter, `rotor plot` draws one figure
//! per parameter.

use rotor_api::views::DesignView;
use rotor_e2e::{binaries, fingerprint};
use std::path::Path;
use std::process::{Command, Output};

const GRID: &str = r#"
[sweep]
kind = "grid"

[[sweep.parameters]]
name = "rotor.lock_number"
levels = [5.5, 7.0]

[[sweep.parameters]]
name = "gj"
levels = [0.8, 1.0]
"#;

fn write_study(dir: &Path) -> std::path::PathBuf {
    let case1 = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    ))
    .unwrap();
    let path = dir.join("sweep.toml");
    std::fs::write(&path, format!("{case1}\n{GRID}")).unwrap();
    path
}

fn ok(out: Output, what: &str) -> String {
    assert!(
        out.status.success(),
        "{what}: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn rotor_run(study: &Path, db: &Path) -> (serde_json::Value, Vec<DesignView>) {
    let out = Command::new(&binaries().rotor)
        .arg("run")
        .arg(study)
        .args(["--workers", "2", "--quiet", "--json", "--db"])
        .arg(db)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(&ok(out, "rotor run")).unwrap();
    (
        v["study"].clone(),
        serde_json::from_value(v["designs"].clone()).unwrap(),
    )
}

#[test]
fn a_grid_sweep_runs_through_the_service_reproducibly() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path());
    let (s1, d1) = rotor_run(&study, &dir.path().join("a.db"));
    let (s2, d2) = rotor_run(&study, &dir.path().join("b.db"));
    assert_eq!(s1["state"], "finished", "{s1}");
    assert_eq!(s1["finish_reason"], "sweep_complete", "{s1}");
    assert_eq!(s2["finish_reason"], "sweep_complete");
    assert_eq!(fingerprint(&d1), fingerprint(&d2), "two runs differ");
    let params = |d: &[DesignView]| -> Vec<_> { d.iter().map(|x| x.parameters.clone()).collect() };
    assert_eq!(params(&d1), params(&d2));

    // The grid, first parameter slowest; every design evaluated.
    let got: Vec<(f64, f64)> = d1
        .iter()
        .map(|d| (d.parameters["rotor.lock_number"], d.variables["gj"]))
        .collect();
    assert_eq!(got, [(5.5, 0.8), (5.5, 1.0), (7.0, 0.8), (7.0, 1.0)]);
    for d in &d1 {
        assert_eq!(d.phase, rotor_api::DesignPhase::Sweep);
        assert_eq!(d.state, rotor_api::DesignState::Evaluated, "{d:?}");
        assert_eq!((d.variables["x_i"], d.variables["x_a"]), (0.0, 0.0));
    }

    // Design 2 is `rotor-worker evaluate` with the same values, bit for bit.
    let out = Command::new(&binaries().worker)
        .arg("evaluate")
        .arg(&study)
        .args(["--set", "rotor.lock_number=7", "--set", "gj=0.8", "--json"])
        .output()
        .unwrap();
    let e: rotor_api::Evaluation = serde_json::from_str(&ok(out, "evaluate")).unwrap();
    assert_eq!(d1[2].objective.unwrap().to_bits(), e.objective.to_bits());
    for c in &e.constraints {
        let served = d1[2].constraints.as_ref().unwrap()[&c.name];
        assert_eq!(served.to_bits(), c.value.to_bits(), "{}", c.name);
    }
    // The Lock number changes the answer.
    assert_ne!(d1[0].objective, d1[2].objective);

    // Root loads against the baseline with the same parameters: design 3 is the
    // baseline blade at γ = 7, so its ratios are 1 (g = 1/(1 + ΔM) − 1), as is
    // design 1's, the study's own baseline.
    for k in [1, 3] {
        let g = d1[k].constraints.as_ref().unwrap();
        assert!(
            (g["root_flap_bending"] - (1.0 / 1.3 - 1.0)).abs() < 1e-12,
            "{g:?}"
        );
        assert!(
            (g["root_torsion"] - (1.0 / 1.5 - 1.0)).abs() < 1e-12,
            "{g:?}"
        );
    }

    check_show_and_plot(&dir.path().join("a.db"), dir.path());
}

fn check_show_and_plot(db: &Path, dir: &Path) {
    let rotor = &binaries().rotor;
    let csv = ok(
        Command::new(rotor)
            .arg("show")
            .arg(db)
            .arg("--csv")
            .output()
            .unwrap(),
        "rotor show --csv",
    );
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        head.iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("{n}: {head:?}"))
    };
    let (lock, gj) = (col("rotor.lock_number"), col("gj"));
    assert!(
        col("objective") < gj && gj < lock && lock < col("t_f"),
        "{head:?}"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[3][lock].parse::<f64>().unwrap(), 7.0);
    let table = ok(
        Command::new(rotor).arg("show").arg(db).output().unwrap(),
        "rotor show",
    );
    assert!(
        table.contains("rotor.lock_number") && table.contains("sweep"),
        "{table}"
    );

    let out = dir.join("plots");
    ok(
        Command::new(rotor)
            .arg("plot")
            .arg(db)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap(),
        "rotor plot",
    );
    for file in ["sweep_rotor_lock_number.svg", "sweep_gj.svg"] {
        let svg = std::fs::read_to_string(out.join(file)).unwrap();
        assert!(svg.starts_with("<svg"), "{file}");
        for series in ["objective", "t_f", "zeta_1", "root_torsion"] {
            assert!(svg.contains(series), "{file} lacks {series}");
        }
    }
}

/// Over REST: a bad sweep is a 422 naming the field; a good one's designs are all
/// listed at once, with their phase and parameters, before any worker runs.
#[test]
fn rest_refuses_a_bad_sweep_and_lists_a_good_ones_designs() {
    use rotor_api::client::{Client, ClientError};
    let dir = tempfile::tempdir().unwrap();
    let server = rotor_e2e::Server::start(&dir.path().join("rest.db"), "tok-0123456789abcdef", &[]);
    let client = Client::new(&server.url, Some("tok-0123456789abcdef".into()));
    let study = write_study(dir.path());
    let spec =
        rotor_api::StudySpec::from_toml_str(&std::fs::read_to_string(&study).unwrap()).unwrap();
    let mut body = serde_json::to_value(&spec).unwrap();
    body["sweep"]["parameters"][0]["levels"] = serde_json::json!([5.5, 70.0]);
    match client.post_raw("/v1/studies", &body.to_string()) {
        Err(ClientError::Status {
            status,
            body: Some(b),
            ..
        }) => {
            assert_eq!(status, 422);
            assert_eq!(b.code, "invalid_study");
            assert_eq!(b.field.as_deref(), Some("sweep.parameters[0].levels[1]"));
        }
        other => panic!("{other:?}"),
    }
    let id = client.create_study(&spec).unwrap().id;
    let s = client.study(&id).unwrap();
    assert_eq!((s.designs_total, s.phase.as_str()), (4, "sweep"));
    let designs = client.designs(&id).unwrap();
    assert_eq!(designs[3].parameters["rotor.lock_number"], 7.0);
    assert!(
        designs
            .iter()
            .all(|d| d.phase == rotor_api::DesignPhase::Sweep
                && d.state == rotor_api::DesignState::Pending)
    );
}
