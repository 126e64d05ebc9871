//! Stored JSON baselines for end-to-end results (the design path of a study),
//! compared number by number within a stated tolerance.
//!
//! `check(name, got, tol)` compares `got` with `tests/golden/<name>.json`: objects
//! must have the same keys, arrays the same length, strings, booleans and nulls
//! must be equal, and numbers `a`, `b` must satisfy
//! `|a − b| ≤ tol.abs + tol.rel · max(|a|, |b|)`. Every mismatch is reported with
//! its JSON path before the test fails.
//!
//! **Updating.** `UPDATE_GOLDEN=1 cargo test -p rotor-e2e --test <test>` rewrites
//! the golden file from the current results (and prints the mismatches it
//! replaced). Review the diff and commit it with the change that moved it, giving
//! the reason. Without `UPDATE_GOLDEN`, a missing golden file is a failure.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::Value;

/// A tolerance `|a − b| ≤ abs + rel · max(|a|, |b|)`.
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    pub rel: f64,
    pub abs: f64,
}

/// Whether `UPDATE_GOLDEN` asks for the golden files to be rewritten.
pub fn updating() -> bool {
    std::env::var("UPDATE_GOLDEN").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// The golden file of `name`.
pub fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("golden")
        .join(format!("{name}.json"))
}

/// Every difference between `golden` and `got` beyond `tol`, as `path: golden → got`.
pub fn differences(golden: &Value, got: &Value, tol: Tolerance) -> Vec<String> {
    let mut out = Vec::new();
    walk("$", golden, got, tol, &mut out);
    out
}

fn walk(at: &str, g: &Value, v: &Value, tol: Tolerance, out: &mut Vec<String>) {
    match (g, v) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            let bound = tol.abs + tol.rel * a.abs().max(b.abs());
            // NaN never passes; equal values (infinities too) always do.
            let within = (a - b).abs() <= bound;
            if a != b && !within {
                out.push(format!("{at}: {a:e} → {b:e} (bound {bound:e})"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, x) in a {
                match b.get(k) {
                    Some(y) => walk(&format!("{at}.{k}"), x, y, tol, out),
                    None => out.push(format!("{at}.{k}: missing")),
                }
            }
            for k in b.keys().filter(|k| !a.contains_key(*k)) {
                out.push(format!("{at}.{k}: not in the golden file"));
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                out.push(format!("{at}: length {} → {}", a.len(), b.len()));
            }
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                walk(&format!("{at}[{i}]"), x, y, tol, out);
            }
        }
        _ if g == v => {}
        _ => out.push(format!("{at}: {g} → {v}")),
    }
}

/// Compare `got` with the golden file `name` (or rewrite it under `UPDATE_GOLDEN`).
pub fn check(name: &str, got: &Value, tol: Tolerance) {
    let file = path(name);
    let text = std::fs::read_to_string(&file).ok();
    let golden: Option<Value> = text
        .as_deref()
        .map(|t| serde_json::from_str(t).unwrap_or_else(|e| panic!("{}: {e}", file.display())));
    let diffs = golden
        .as_ref()
        .map(|g| differences(g, got, tol))
        .unwrap_or_default();
    if updating() {
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        let mut json = serde_json::to_string_pretty(got).unwrap();
        json.push('\n');
        std::fs::write(&file, json).unwrap();
        eprintln!(
            "golden {name}: written ({} difference(s) from the old file)",
            diffs.len()
        );
        for d in &diffs {
            eprintln!("  {d}");
        }
        return;
    }
    assert!(
        golden.is_some(),
        "no golden file {}; create it with UPDATE_GOLDEN=1",
        file.display()
    );
    if !diffs.is_empty() {
        let mut report = String::new();
        for d in diffs.iter().take(60) {
            let _ = writeln!(report, "  {d}");
        }
        panic!(
            "golden {name}: {} difference(s) beyond rel {:e}, abs {:e}:\n{report}\
             If the change is intended, rewrite it with UPDATE_GOLDEN=1, review the diff and commit it with the reason.",
            diffs.len(),
            tol.rel,
            tol.abs
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const T: Tolerance = Tolerance {
        rel: 1e-9,
        abs: 1e-12,
    };

    #[test]
    fn equal_documents_have_no_difference() {
        let v = json!({"a": [1.0, 2.5, {"b": "x"}], "c": null, "d": true});
        assert!(differences(&v, &v, T).is_empty());
    }

    #[test]
    fn numbers_within_and_beyond_the_tolerance() {
        let g = json!([1.0, 1.0, 0.0, 0.0]);
        let v = json!([1.0 + 5e-10, 1.0 + 5e-9, 5e-13, 5e-12]);
        let d = differences(&g, &v, T);
        assert_eq!(d.len(), 2, "{d:?}");
        assert!(
            d[0].starts_with("$[1]") && d[1].starts_with("$[3]"),
            "{d:?}"
        );
    }

    #[test]
    fn structure_and_labels_are_exact() {
        let g = json!({"state": "evaluated", "xs": [1, 2], "k": 1});
        let v = json!({"state": "failed", "xs": [1], "j": 1});
        let d = differences(&g, &v, T);
        assert_eq!(d.len(), 4, "{d:?}");
    }
}
