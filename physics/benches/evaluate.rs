//! One complete design evaluation (issue 6): trim, Floquet stability, ten
//! perturbation re-solves and the assembly, in one thread, case-1 study at its
//! default settings. Targets: 250 ms, stretch 50 ms. Also the stages alone, and a
//! design other than the baseline (whose trim stage also trims the baseline for
//! the root-load constraints).

use std::collections::BTreeMap;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotor_api::StudySpec;
use rotor_physics::recipe::{
    DesignContext, assemble_stage, evaluate, perturb_stage, stability_stage, trim_stage,
};

fn study() -> StudySpec {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    );
    StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn bench(c: &mut Criterion) {
    let spec = study();
    let baseline = BTreeMap::new();
    c.bench_function("evaluate: case-1 baseline (complete)", |b| {
        b.iter(|| evaluate(black_box(&spec), &baseline).expect("evaluate"))
    });
    let other = BTreeMap::from([("gj".to_string(), 0.9), ("x_i".to_string(), 0.02)]);
    c.bench_function("evaluate: case-1 other design (+ baseline trim)", |b| {
        b.iter(|| evaluate(black_box(&spec), &other).expect("evaluate"))
    });
    c.bench_function("stage: design set-up (tuning, modes)", |b| {
        b.iter(|| DesignContext::new(black_box(&spec), &baseline).expect("set-up"))
    });
    let ctx = DesignContext::new(&spec, &baseline).unwrap();
    c.bench_function("stage: trim (trim, root loads)", |b| {
        b.iter(|| trim_stage(black_box(&ctx)).expect("trim"))
    });
    let trim = trim_stage(&ctx).unwrap();
    c.bench_function("stage: stability (Floquet)", |b| {
        b.iter(|| stability_stage(black_box(&ctx), &trim).expect("stability"))
    });
    let mut coarse = spec.clone();
    coarse.numerics.floquet_steps_per_rev = 24;
    let coarse_ctx = DesignContext::new(&coarse, &baseline).unwrap();
    let coarse_trim = trim_stage(&coarse_ctx).unwrap();
    c.bench_function(
        "stage: stability, 24 Magnus steps/rev (stability default)",
        |b| b.iter(|| stability_stage(black_box(&coarse_ctx), &coarse_trim).expect("stability")),
    );
    c.bench_function("stage: one perturbation", |b| {
        b.iter(|| perturb_stage(black_box(&ctx), &trim, 4).expect("perturb"))
    });
    let runs: Vec<_> = (0..10)
        .map(|i| perturb_stage(&ctx, &trim, i).unwrap())
        .collect();
    let stability = stability_stage(&ctx, &trim).unwrap();
    c.bench_function("stage: assemble", |b| {
        b.iter(|| assemble_stage(black_box(&spec), &trim, &stability, &runs).expect("assemble"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
