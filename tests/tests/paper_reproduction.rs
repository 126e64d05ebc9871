//! The paper's three cases end to end (`rotor run`, 2 workers) judged against the
//! findings of its Results and Conclusions (`rotor_e2e::findings`,
//! `docs/paper-reproduction.md`). Every row the doc marks reproduced is asserted
//! here, so none regresses silently; the others are printed with our numbers.

use rotor_api::views::DesignView;
use rotor_e2e::binaries;
use rotor_e2e::findings::{self, CaseInfo, Finding};
use std::process::Command;

/// The rows `docs/paper-reproduction.md` marks reproduced.
const REPRODUCED: &[&str] = &["C1.1", "C1.2", "C1.4", "C1.5", "Concl.4"];

fn study(name: &str) -> String {
    format!("{}/../studies/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn run(name: &str, dir: &std::path::Path) -> Vec<DesignView> {
    let out = Command::new(&binaries().rotor)
        .args(["run", &study(name), "--workers", "2", "--quiet", "--json"])
        .arg("--db")
        .arg(dir.join(format!("{name}.db")))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "rotor run {name}: {}\n{stdout}",
        out.status
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    serde_json::from_value(v["designs"].clone()).unwrap()
}

/// The basis modes in constraint order (`zeta_1`, ...) of the study's baseline.
fn modes(name: &str) -> Vec<String> {
    let out = Command::new(&binaries().worker)
        .args(["evaluate", &study(name), "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["diagnostics"]["stability"]["exponents"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| format!("{}{}", e["kind"].as_str().unwrap(), e["ordinal"]))
        .collect()
}

fn deltas(name: &str) -> (f64, f64) {
    let spec = rotor_api::StudySpec::from_toml_str(&std::fs::read_to_string(study(name)).unwrap())
        .unwrap();
    (spec.constraints.delta_m_y, spec.constraints.delta_m_x)
}

#[test]
fn the_three_cases_reproduce_the_rows_marked_reproduced() {
    let dir = tempfile::tempdir().unwrap();
    let names = [
        "case1-soft-inplane",
        "case2-stiff-inplane",
        "case3-starting-set",
    ];
    let designs: Vec<_> = names.iter().map(|n| run(n, dir.path())).collect();
    let kinds: Vec<_> = names.iter().map(|n| modes(n)).collect();
    let info: Vec<CaseInfo> = (0..3)
        .map(|i| {
            let (dy, dx) = deltas(names[i]);
            CaseInfo {
                designs: &designs[i],
                modes: &kinds[i],
                delta_m_y: dy,
                delta_m_x: dx,
            }
        })
        .collect();
    let mut all: Vec<Finding> = findings::case1(&info[0]);
    all.extend(findings::case2(&info[1]));
    all.extend(findings::case3(&info[2]));
    all.extend(findings::conclusions(&info[0], &info[1]));
    for row in &all {
        eprintln!(
            "{:8} {:4} {}",
            row.id,
            if row.holds { "yes" } else { "no" },
            row.ours
        );
    }
    let regressed: Vec<_> = all
        .iter()
        .filter(|r| REPRODUCED.contains(&r.id) && !r.holds)
        .collect();
    assert!(
        regressed.is_empty(),
        "rows marked reproduced no longer hold: {regressed:#?}"
    );
    for id in REPRODUCED {
        assert!(all.iter().any(|r| r.id == *id), "no finding {id}");
    }
}
