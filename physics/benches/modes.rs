//! Time to build and solve the coupled rotating modes of the baseline blade on
//! the default mesh (issue 3 target: under 1 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use rotor_physics::blade::{
    FrequencyTargets, ModesOptions, TuningOptions, baseline_blade, rotating_modes, tune_stiffness,
};
use std::hint::black_box;

fn modes(c: &mut Criterion) {
    let opts = ModesOptions::default();
    let targets = FrequencyTargets {
        flap: 1.12,
        lag: 0.73,
        torsion: 3.2,
    };
    let mut blade = tune_stiffness(
        &baseline_blade(0.055),
        &targets,
        &opts,
        &TuningOptions::default(),
    )
    .expect("tuning")
    .properties;
    for s in &mut blade.sections {
        s.x_i = 0.025 * 0.055;
    }
    c.bench_function("modes_default_mesh", |b| {
        b.iter(|| rotating_modes(black_box(&blade), black_box(&opts)).expect("modes"))
    });
    c.bench_function("tune_default_mesh", |b| {
        b.iter(|| {
            tune_stiffness(
                black_box(&baseline_blade(0.055)),
                &targets,
                &opts,
                &TuningOptions::default(),
            )
        })
    });
}

criterion_group!(benches, modes);
criterion_main!(benches);
