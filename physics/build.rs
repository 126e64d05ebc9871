//! The analysis build's fingerprint: a hash (FNV-1a, 64 bits) of the sources that
//! decide a result — this crate's (the physics) and the wire crate's `src/`, and
//! the locked dependency versions — as `ROTOR_SOURCE_HASH` for [`ANALYSIS_ID`].
//! The worker process's own sources (`worker/src`: command line, lease loop) do not
//! decide a result and are not hashed. The
//! coordinator keeps every job of a study on one analysis build.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let roots = [here.join("src"), here.join("../api/src")];
    let lock = here.join("../Cargo.lock");
    let mut all = Vec::new();
    for r in &roots {
        println!("cargo:rerun-if-changed={}", r.display());
        files(r, &mut all);
    }
    println!("cargo:rerun-if-changed={}", lock.display());
    all.push(lock);
    all.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for b in bytes {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for p in &all {
        let rel = p.strip_prefix(&here).unwrap_or(p);
        eat(rel.to_string_lossy().as_bytes());
        eat(&std::fs::read(p).unwrap_or_default());
    }
    println!("cargo:rustc-env=ROTOR_SOURCE_HASH={h:016x}");
}
