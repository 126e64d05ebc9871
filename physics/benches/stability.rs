//! Time of one Floquet stability analysis at default settings (issue 5 target:
//! 10 ms on one core): the soft in-plane baseline blade (six coupled modes) at
//! μ = 0.3 about the coupled trim: linearization at the default azimuth samples,
//! transition matrix, multipliers, mode identification. The trim is solved once,
//! outside the timed loop.

use criterion::{Criterion, criterion_group, criterion_main};
use rotor_physics::blade::ModesOptions;
use rotor_physics::fixtures::{CHORD, SOFT_LAG, rotor_model, tuned_baseline_blade};
use rotor_physics::rotor::{
    AircraftParams, Numerics, Perturbation, RotorParams, conditions_at, trim,
};
use rotor_physics::stability::{StabilityOptions, references, stability};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let opts = ModesOptions::default();
    let model = rotor_model(
        tuned_baseline_blade(CHORD, SOFT_LAG, &opts),
        RotorParams::baseline(),
        &opts,
    );
    let ac = AircraftParams::baseline();
    let trimmed = trim(&model, &ac, &Numerics::default(), None)
        .expect("trim")
        .state;
    let cond = conditions_at(&ac, &trimmed, &Perturbation::default());
    let state = trimmed.response;
    let refs = references(&model.basis);
    let options = StabilityOptions::default();
    let mut group = c.benchmark_group("stability");
    group.sample_size(30);
    group.bench_function("floquet_baseline_mu_0.3", |b| {
        b.iter(|| {
            stability(
                black_box(&model),
                black_box(&state),
                &cond,
                &refs,
                44.4,
                &options,
            )
            .expect("stability")
        })
    });
    let system = rotor_physics::stability::PeriodicSystem::from_response(
        &model,
        &state,
        &cond,
        options.azimuth_samples,
        options.fd_step,
    )
    .expect("system");
    group.bench_function("transition_and_identification", |b| {
        b.iter(|| rotor_physics::stability::floquet(black_box(&system), &refs, &options))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
