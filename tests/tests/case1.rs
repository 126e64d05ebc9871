//! Case 1 of the paper through the service with the built-in analysis: `rotor run
//! studies/case1-soft-inplane.toml` with 1 and with 2 workers gives the same designs
//! and evaluations bit for bit, and its best feasible design has a stable phugoid,
//! better than the baseline's (README "The paper's three cases"); `rotor plot`
//! draws its histories; the 1-worker design path equals the stored golden path
//! (`tests/golden/case1-path.json`, within 1e-9 relative; `UPDATE_GOLDEN=1`
//! rewrites it).

use rotor_api::views::DesignView;
use rotor_e2e::binaries;
use std::process::Command;

fn rotor_run(workers: usize) -> (serde_json::Value, Vec<DesignView>) {
    let dir = tempfile::tempdir().unwrap();
    let study = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    );
    let db = dir.path().join("case1.db");
    let out = Command::new(&binaries().rotor)
        .args([
            "run",
            study,
            "--workers",
            &workers.to_string(),
            "--quiet",
            "--json",
        ])
        .arg("--db")
        .arg(&db)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "rotor run: {}\n{stdout}", out.status);
    check_plots(&db, &dir.path().join("plots"));
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let designs = serde_json::from_value(v["designs"].clone()).unwrap();
    (v["study"].clone(), designs)
}

/// `rotor plot` on the database: the paper's figures, each an SVG holding its
/// series (T_F, both lag modes, both root loads, both flight modes).
fn check_plots(db: &std::path::Path, out: &std::path::Path) {
    let run = Command::new(&binaries().rotor)
        .arg("plot")
        .arg(db)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for (file, series) in [
        ("objective.svg", &["objective"][..]),
        ("variables.svg", &["gj", "x_i", "x_a"]),
        ("constraints.svg", &["t_f", "zeta_1", "root_torsion"]),
        ("t_f.svg", &["T_F", "limit"]),
        ("lag_modes.svg", &["lag 1", "lag 2"]),
        ("root_loads.svg", &["flap bending", "torsion"]),
        (
            "poles.svg",
            &["short period, feasible", "phugoid, infeasible"],
        ),
    ] {
        let svg = std::fs::read_to_string(out.join(file)).unwrap();
        assert!(svg.starts_with("<svg"), "{file}");
        for name in series {
            assert!(svg.contains(name), "{file} lacks {name}");
        }
    }
}

#[test]
fn case1_runs_end_to_end_and_does_not_depend_on_worker_count() {
    let (s1, d1) = rotor_run(1);
    let (s2, d2) = rotor_run(2);
    assert_eq!(s1["state"], "finished", "{s1}");
    assert_eq!(d1, d2, "1 and 2 workers differ");
    // The whole path, design by design: phases, states, variables, objective and
    // constraints. The run is bit for bit repeatable on one build; 1e-9 relative
    // leaves room for another libm, not for a change of the physics or the
    // optimizer: the Lock number 5.04 → 5.040005 (1e-6 relative) moves the
    // baseline's ζ_P by 6.6e-7 relative and the later designs by up to 2.
    rotor_e2e::golden::check(
        "case1-path",
        &serde_json::to_value(&d1).unwrap(),
        rotor_e2e::golden::Tolerance {
            rel: 1e-9,
            abs: 1e-12,
        },
    );
    assert!(
        d1.iter().all(|d| d.state != rotor_api::DesignState::Failed),
        "a design failed: {d1:?}"
    );
    let baseline = d1[0].objective.expect("baseline evaluated");
    let best = d1
        .iter()
        .filter_map(|d| d.objective)
        .fold(f64::INFINITY, f64::min);
    let feasible = d1.iter().filter(|d| d.feasible == Some(true)).count();
    eprintln!(
        "case 1: {} designs, baseline phugoid real part {baseline}, lowest {best}, {feasible} feasible, best feasible {}",
        d1.len(),
        s2["best_feasible"]
    );
    assert!(
        best < baseline,
        "no design improves on the baseline's {baseline}"
    );
    // The study's answer is its best feasible design (the paper, too, stopped
    // "arbitrarily" and shows infeasible designs late in the run).
    let answer = d1
        .iter()
        .filter(|d| d.feasible == Some(true))
        .min_by(|a, b| a.objective.unwrap().total_cmp(&b.objective.unwrap()))
        .expect("no feasible design");
    let final_objective = answer.objective.unwrap();
    assert!(
        final_objective < baseline && final_objective < 0.0,
        "best feasible phugoid real part {final_objective} vs baseline {baseline}"
    );
}
