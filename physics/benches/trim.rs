//! One coupled trim (cold start) and one perturbation re-solve from the trimmed
//! state, baseline soft in-plane FE blade at μ = 0.3, default numerics.
//! Targets (issue 4): 50 ms and 15 ms on one core. Each also with the Newton
//! Jacobians fully differenced (`LinearizeMethod::Differenced`), the reference
//! the default hybrid linearization is measured against in the same run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotor_physics::blade::ModesOptions;
use rotor_physics::fixtures::{SOFT_LAG, rotor_model, tuned_baseline_blade};
use rotor_physics::rotor::perturb::perturb_using;
use rotor_physics::rotor::residual::LinearizeMethod;
use rotor_physics::rotor::trim::trim_using;
use rotor_physics::rotor::{
    AircraftParams, Numerics, PerturbInput, Perturbation, RotorModel, RotorParams, perturb, trim,
};

fn model() -> RotorModel {
    let rp = RotorParams::baseline();
    let opts = ModesOptions::default();
    rotor_model(tuned_baseline_blade(rp.chord(), SOFT_LAG, &opts), rp, &opts)
}

fn bench(c: &mut Criterion) {
    let m = model();
    let ac = AircraftParams::baseline();
    let n = Numerics::default();
    let t = trim(&m, &ac, &n, None).expect("trim");
    c.bench_function("coupled trim (cold start)", |b| {
        b.iter(|| trim(black_box(&m), &ac, &n, None).expect("trim"))
    });
    let input = PerturbInput {
        trim: t.state.clone(),
        perturbation: Perturbation {
            u: 1e-3,
            ..Perturbation::default()
        },
    };
    c.bench_function("perturbation re-solve (u)", |b| {
        b.iter(|| perturb(black_box(&m), &ac, &n, &input).expect("perturb"))
    });
    let reference = LinearizeMethod::Differenced;
    c.bench_function("coupled trim (cold start), differenced Jacobian", |b| {
        b.iter(|| trim_using(black_box(&m), &ac, &n, None, reference).expect("trim"))
    });
    c.bench_function("perturbation re-solve (u), differenced Jacobian", |b| {
        b.iter(|| perturb_using(black_box(&m), &ac, &n, &input, reference).expect("perturb"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
