//! Golden regression baselines: the physics results of every study's baseline
//! design, stored and compared, so that a change that moves them fails CI.
//!
//! For each study file the test evaluates the baseline design (every variable at
//! its baseline) with `rotor_physics::recipe::evaluate`, the one-process path of
//! `rotor-worker evaluate STUDY.toml`, and compares a curated set of results to a
//! JSON golden file:
//!
//! - `trim`: θ0, θ1c, θ1s, fuselage attitude (deg), λ_i, C_T;
//! - `flight`: the phugoid and short-period roots (1/s), ζ_P (the objective), T_F
//!   by Eqs. 9-12 and by the four-state response, n̈ at the T_F limit (2 s) by
//!   both methods and the restoration objective;
//! - `derivatives_si`, `derivatives_paper`: every stability and control
//!   derivative, SI and paper units;
//! - `exponents`: the characteristic exponents ζ_k, ω_k (per rev) of the basis
//!   modes, with their labels;
//! - `blade_frequencies`: the basis modes' rotating frequencies (per rev), with
//!   their labels;
//! - `root_loads`: the peak-to-peak root loads (m0Ω²R³) M_yR, M_xR and the lag
//!   bending moment, by force summation and by modal curvature;
//! - `constraints`: every behaviour constraint value, in the study's order;
//! - labels (compared exactly): mode labels, whether each flight pair is
//!   oscillatory, whether Eqs. 9-12 inflect, feasibility, restoration.
//!
//! Two sets of cases, both picked up by listing their folders (sorted):
//!
//! - every `studies/*.toml` → `physics/tests/golden/<stem>.json`, compared within
//!   the tolerance of its quantity family ([`TOLERANCES`], with the reasons): a
//!   study file added later is covered once it is blessed;
//! - every `physics/tests/golden/*.toml` → `physics/tests/golden/<stem>.json`, a
//!   frozen study compared **bit for bit** (each value's `to_bits`, stored as hex
//!   in the golden file's `bits`; [`FROZEN_REL`] says why, and when to relax it to
//!   1e-12). `case1-legacy.toml` is today's case-1 file,
//!   frozen: it sets none of the optional fields added later, so it must keep
//!   giving these results exactly. Do not re-calibrate it; re-bless it only for a
//!   deliberate change of the physics, and say so in the commit.
//!
//! Every mismatch of every case is reported at once (name, golden, got,
//! tolerance), then the test fails.
//!
//! **Blessing.** `UPDATE_GOLDEN=1 cargo test -p rotor-physics --test golden`
//! rewrites every golden file from the current results and prints what changed
//! (old → new and the relative change per quantity, added and removed
//! quantities, label changes); golden files without a study are removed.
//! Without `UPDATE_GOLDEN`, a missing golden file is a failure that names this
//! command. Review the printed changes and commit the golden files with the change
//! that moved them, giving the reason.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

#[path = "golden/curate.rs"]
mod curate;
use curate::curate;

const BLESS_COMMAND: &str = "UPDATE_GOLDEN=1 cargo test -p rotor-physics --test golden";

/// Tolerance of one quantity family: |got − golden| ≤ max(rel·|golden|, abs).
struct Tolerance {
    family: &'static str,
    rel: f64,
    abs: f64,
    why: &'static str,
}

/// The tolerances of the tolerance-compared studies, by family (the key's prefix
/// before the first dot). On one machine every result is deterministic (same
/// input, same bits; the frozen case checks it); these tolerances leave room for
/// another CPU or toolchain (matrixmultiply's kernel chosen by CPU features,
/// libm's sin/cos/exp in the last bit), amplified by the iterative solves and
/// the differencing, and are still orders of magnitude below what any physics
/// change moves. The reasons quote how far case 1's results move when the study's
/// `trim_tolerance` (where every Newton solve stops) goes from 1e-10 to 1e-12 or
/// 1e-9: the solver noise the tolerances must absorb, and a numerics change they
/// should still catch.
const TOLERANCES: &[Tolerance] = &[
    Tolerance {
        family: "blade_frequencies",
        rel: 1e-9,
        abs: 0.0,
        why: "pure functions of the study (beam FE eigenproblem, frequency tuning converged to round-off)",
    },
    Tolerance {
        family: "trim",
        rel: 1e-8,
        abs: 1e-12,
        why: "Newton to residual ≤ trim_tolerance 1e-10 (reached 5e-13): trim_tolerance 1e-12 moves it by 2e-16, stopping an iteration earlier (1e-9) by 9e-9",
    },
    Tolerance {
        family: "root_loads",
        rel: 1e-8,
        abs: 1e-14,
        why: "functions of the trim state (1e-8 as the trim)",
    },
    Tolerance {
        family: "exponents",
        rel: 1e-8,
        abs: 1e-10,
        why: "Floquet about the trim state: trim_tolerance 1e-12 moves them by 3e-10 (through the trim); abs 1e-10 per rev for ζ near zero (lag 2 of case 1 is +5e-4)",
    },
    Tolerance {
        family: "derivatives_si",
        rel: 1e-6,
        abs: 1e-9,
        why: "central differences (steps 2e-3..5e-3) of re-solves converged to 1e-10: trim_tolerance 1e-12 moves them by 1.6e-8, 1e-9 by 1.5e-6; abs floor for M_ẇ = 0",
    },
    Tolerance {
        family: "derivatives_paper",
        rel: 1e-6,
        abs: 1e-11,
        why: "as derivatives_si, paper units (/ρσA(ΩR)²)",
    },
    Tolerance {
        family: "flight",
        rel: 1e-6,
        abs: 1e-9,
        why: "eigenvalues of [F], T_F and n̈(2 s) are functions of the derivatives (trim_tolerance 1e-12 moves them by 8e-9, 1e-9 by 1.7e-6); abs floor for zero imaginary parts",
    },
    Tolerance {
        family: "constraints",
        rel: 1e-6,
        abs: 1e-10,
        why: "ζ_k (1e-8), load ratios (1e-8) and T_F/limit − 1 (1e-6, from the derivatives): the loosest of its sources",
    },
];

/// The frozen studies' tolerance, relative: 0 is bit for bit (`to_bits` equal).
/// Every result is deterministic on one machine and build (run to run, thread
/// count, order of the cases), so the blessing machine reproduces its bits; a CPU
/// with other SIMD kernels (matrixmultiply picks them at run time) or another libm
/// may differ in the last bits, amplified by the solves: should CI run on such a
/// machine, set this to 1e-12 rather than re-bless.
const FROZEN_REL: f64 = 0.0;

fn tolerance(family: &str) -> &'static Tolerance {
    TOLERANCES
        .iter()
        .find(|t| t.family == family)
        .unwrap_or_else(|| panic!("no tolerance for the quantity family {family:?}"))
}

fn family(key: &str) -> &str {
    key.split('.').next().unwrap_or(key)
}

/// How a case is compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Comparison {
    /// Within [`TOLERANCES`] (the studies).
    Tolerance,
    /// Bit for bit (the frozen studies).
    Bitwise,
}

/// One golden file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Golden {
    #[serde(rename = "_about")]
    about: String,
    /// The study file, relative to the repository root.
    study: String,
    comparison: Comparison,
    /// Labels and flags, compared exactly.
    labels: BTreeMap<String, String>,
    /// The curated results, by `family.name`.
    values: BTreeMap<String, f64>,
    /// For bitwise cases: each value's `f64::to_bits` in hex (exact, whatever the
    /// JSON number parser does with the last digit).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    bits: BTreeMap<String, String>,
}

struct Case {
    stem: String,
    study: PathBuf,
    golden: PathBuf,
    comparison: Comparison,
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn tomls(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap().to_string_lossy().into_owned()
}

fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for (dir, comparison) in [
        (repo_root().join("studies"), Comparison::Tolerance),
        (golden_dir(), Comparison::Bitwise),
    ] {
        for study in tomls(&dir) {
            let stem = stem(&study);
            assert!(
                cases.iter().all(|c: &Case| c.stem != stem),
                "{stem}.toml is both a study and a frozen study; their golden files would collide"
            );
            cases.push(Case {
                golden: golden_dir().join(format!("{stem}.json")),
                stem,
                study,
                comparison,
            });
        }
    }
    assert!(
        cases.iter().any(|c| c.comparison == Comparison::Tolerance),
        "no studies/*.toml found"
    );
    cases
}

fn relative_to_repo(p: &Path) -> String {
    let root = repo_root().canonicalize().unwrap();
    let p = p.canonicalize().unwrap();
    p.strip_prefix(&root)
        .unwrap_or(&p)
        .to_string_lossy()
        .into_owned()
}

fn golden_value(g: &Golden, key: &str) -> Option<f64> {
    match g.comparison {
        Comparison::Tolerance => g.values.get(key).copied(),
        Comparison::Bitwise => g.bits.get(key).and_then(|b| {
            u64::from_str_radix(b.trim_start_matches("0x"), 16)
                .ok()
                .map(f64::from_bits)
        }),
    }
}

fn keys<'a>(a: &'a BTreeMap<String, f64>, b: &'a BTreeMap<String, f64>) -> Vec<&'a String> {
    let mut k: Vec<&String> = a.keys().chain(b.keys()).collect();
    k.sort();
    k.dedup();
    k
}

fn compare_labels(golden: &Golden, got: &Golden, out: &mut Vec<String>) {
    let mut k: Vec<&String> = golden.labels.keys().chain(got.labels.keys()).collect();
    k.sort();
    k.dedup();
    for k in k {
        let (a, b) = (golden.labels.get(k), got.labels.get(k));
        if a != b {
            out.push(format!(
                "{k}: golden {}, got {} (labels compare exactly)",
                a.map_or("(none)".into(), |s| format!("{s:?}")),
                b.map_or("(none)".into(), |s| format!("{s:?}")),
            ));
        }
    }
}

/// Every mismatch of `got` against `golden`.
fn compare(golden: &Golden, got: &Golden) -> Vec<String> {
    let mut out = Vec::new();
    if golden.comparison != got.comparison {
        out.push(format!(
            "the golden file is for a {:?} comparison, the case is {:?}: re-bless",
            golden.comparison, got.comparison
        ));
        return out;
    }
    compare_labels(golden, got, &mut out);
    for k in keys(&golden.values, &got.values) {
        let g = golden_value(golden, k);
        let x = got.values.get(k).copied();
        match (g, x) {
            (None, Some(x)) => out.push(format!("{k}: not in the golden file, got {x:e}")),
            (Some(g), None) => out.push(format!("{k}: golden {g:e}, no longer computed")),
            (None, None) => out.push(format!("{k}: golden file has a value but no bits")),
            (Some(g), Some(x)) => match golden.comparison {
                Comparison::Bitwise => {
                    let rel = (x - g) / g.abs().max(f64::MIN_POSITIVE);
                    let same = if FROZEN_REL == 0.0 {
                        g.to_bits() == x.to_bits()
                    } else {
                        (x - g).abs() <= FROZEN_REL * g.abs()
                    };
                    if !same {
                        out.push(format!(
                            "{k}: golden {g:e}, got {x:e}, Δ {:.3e} (rel {rel:.3e}); tolerance: {}{}",
                            x - g,
                            if FROZEN_REL == 0.0 {
                                "bit for bit".to_string()
                            } else {
                                format!("rel {FROZEN_REL:e}")
                            },
                            if rel.abs() <= 1e-12 {
                                " (round-off level: evaluation order, or not the blessing machine's CPU/libm?)"
                            } else {
                                ""
                            }
                        ));
                    }
                    // The readable number must be the stored bits' (a hand edit of
                    // `values` alone would otherwise go unnoticed).
                    if let Some(&shown) = golden.values.get(k)
                        && (shown - g).abs() > 4.0 * f64::EPSILON * g.abs()
                    {
                        out.push(format!(
                            "{k}: the golden file shows {shown:e} but its bits are {g:e}: re-bless"
                        ));
                    }
                }
                Comparison::Tolerance => {
                    let t = tolerance(family(k));
                    let tol = (t.rel * g.abs()).max(t.abs);
                    // NaN is not within any tolerance.
                    let within = (x - g).abs() <= tol;
                    if !within {
                        out.push(format!(
                            "{k}: golden {g:e}, got {x:e}, |Δ| {:.3e} > tolerance {tol:.1e} ({} rel {:e}, abs {:e})",
                            (x - g).abs(),
                            t.family,
                            t.rel,
                            t.abs,
                        ));
                    }
                }
            },
        }
    }
    out
}

/// What blessing changes (every change, however small).
fn changes(old: &Golden, new: &Golden) -> Vec<String> {
    let mut out = Vec::new();
    compare_labels(old, new, &mut out);
    for k in keys(&old.values, &new.values) {
        let a = golden_value(old, k).or_else(|| old.values.get(k).copied());
        match (a, new.values.get(k).copied()) {
            (Some(a), Some(b)) if a.to_bits() != b.to_bits() => out.push(format!(
                "{k}: {a:e} → {b:e} (rel {:+.3e})",
                (b - a) / a.abs().max(f64::MIN_POSITIVE)
            )),
            (None, Some(b)) => out.push(format!("{k}: added, {b:e}")),
            (Some(a), None) => out.push(format!("{k}: removed (was {a:e})")),
            _ => {}
        }
    }
    out
}

fn write_golden(path: &Path, g: &Golden) {
    let mut text = serde_json::to_string_pretty(g).unwrap();
    text.push('\n');
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn read_golden(path: &Path) -> Result<Option<Golden>, String> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

fn blessing() -> bool {
    std::env::var("UPDATE_GOLDEN").is_ok_and(|v| !v.is_empty() && v != "0")
}

#[test]
fn baseline_results_match_the_golden_files() {
    let cases = cases();
    let bless = blessing();
    // The cases in parallel (2 cores; each evaluation is single-threaded).
    let results: Vec<Result<Golden, String>> = std::thread::scope(|s| {
        let handles: Vec<_> = cases.iter().map(|c| s.spawn(|| curate(c))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });

    let mut report = String::new();
    let mut failed = 0;
    for (case, got) in cases.iter().zip(results) {
        let rel = format!("{}/{}.json", relative_to_repo(&golden_dir()), case.stem);
        let got = match got {
            Ok(g) => g,
            Err(e) => {
                failed += 1;
                let _ = writeln!(report, "\n{}: evaluation failed: {e}", case.stem);
                continue;
            }
        };
        let old = match read_golden(&case.golden) {
            Ok(old) => old,
            Err(e) if bless => {
                println!("{rel}: unreadable ({e}); rewriting");
                None
            }
            Err(e) => {
                failed += 1;
                let _ = writeln!(
                    report,
                    "\n{}: golden file unreadable: {e}\n  re-create it with: {BLESS_COMMAND}",
                    case.stem
                );
                continue;
            }
        };
        if bless {
            match &old {
                None => println!(
                    "{rel}: created ({} values, {} labels)",
                    got.values.len(),
                    got.labels.len()
                ),
                Some(old) => {
                    let c = changes(old, &got);
                    if c.is_empty() && old == &got {
                        println!("{rel}: unchanged");
                    } else {
                        println!("{rel}: {} change(s)", c.len());
                        for line in c {
                            println!("  {line}");
                        }
                    }
                }
            }
            write_golden(&case.golden, &got);
            continue;
        }
        let Some(golden) = old else {
            failed += 1;
            let _ = writeln!(
                report,
                "\n{}: no golden file {rel}\n  create it with: {BLESS_COMMAND}",
                case.stem
            );
            continue;
        };
        let mismatches = compare(&golden, &got);
        if !mismatches.is_empty() {
            failed += 1;
            let _ = writeln!(
                report,
                "\n{} ({}, {:?} comparison): {} mismatch(es) against {rel}",
                case.stem,
                got.study,
                golden.comparison,
                mismatches.len()
            );
            let mut families: Vec<&str> = Vec::new();
            for m in &mismatches {
                let _ = writeln!(report, "  {m}");
                let f = family(m.split(':').next().unwrap_or(""));
                if !families.contains(&f) {
                    families.push(f);
                }
            }
            if golden.comparison == Comparison::Tolerance {
                for t in TOLERANCES.iter().filter(|t| families.contains(&t.family)) {
                    let _ = writeln!(
                        report,
                        "  tolerance of {}: rel {:e}, abs {:e}; {}",
                        t.family, t.rel, t.abs, t.why
                    );
                }
            }
        }
    }

    // Golden files whose study is gone.
    let known: Vec<&PathBuf> = cases.iter().map(|c| &c.golden).collect();
    let mut stale: Vec<PathBuf> = std::fs::read_dir(golden_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json") && !known.contains(&p))
        .collect();
    stale.sort();
    for p in stale {
        if bless {
            println!("{}: no study any more; removed", p.display());
            std::fs::remove_file(&p).unwrap();
        } else {
            failed += 1;
            let _ = writeln!(
                report,
                "\n{}: golden file without a study (studies/*.toml or physics/tests/golden/*.toml); remove it with: {BLESS_COMMAND}",
                p.display()
            );
        }
    }

    assert!(
        failed == 0,
        "golden baselines: {failed} of {} case(s) failed{report}\n\nIf the change is intended, rewrite the golden files with `{BLESS_COMMAND}`, review the printed changes and commit them with the reason.",
        cases.len()
    );
}
