//! Time to build and solve the coupled rotating modes of the baseline blade on
//! the default mesh (issue 3 target: under 1 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use rotor_physics::blade::{
    ModesOptions, TuningOptions, baseline_blade, rotating_modes, tune_stiffness,
};
use rotor_physics::fixtures::{CHORD, SOFT_LAG, baseline_targets, tuned_baseline_blade};
use std::hint::black_box;

fn modes(c: &mut Criterion) {
    let opts = ModesOptions::default();
    let targets = baseline_targets(SOFT_LAG);
    let mut blade = tuned_baseline_blade(CHORD, SOFT_LAG, &opts);
    for s in &mut blade.sections {
        s.x_i = 0.025 * CHORD;
    }
    c.bench_function("modes_default_mesh", |b| {
        b.iter(|| rotating_modes(black_box(&blade), black_box(&opts)).expect("modes"))
    });
    c.bench_function("tune_default_mesh", |b| {
        b.iter(|| {
            tune_stiffness(
                black_box(&baseline_blade(CHORD)),
                &targets,
                &opts,
                &TuningOptions::default(),
            )
        })
    });
}

criterion_group!(benches, modes);
criterion_main!(benches);
