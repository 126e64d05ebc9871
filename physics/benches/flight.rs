//! The flight-mechanics assembly of one design: derivatives from ten perturbation runs,
//! eigen-analysis and identification, T_F by Eqs. (9)-(12) and by the four-state
//! response. Run with `cargo bench -p rotor-physics --bench flight`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotor_physics::flight::*;

fn bench(c: &mut Criterion) {
    // Hingeless-helicopter-like derivatives at μ = 0.3 (illustrative, not published).
    let runs = fixtures::linear_runs(
        &fixtures::illustrative_paper_set(),
        &PerturbationSteps::default(),
    );
    let trim = fixtures::baseline_trim();
    let settings = FlightSettings::default();
    c.bench_function("flight_assemble_from_runs", |b| {
        b.iter(|| {
            let d = LongitudinalDerivatives::from_central_differences(
                black_box(&runs),
                0.0,
                &trim.scales,
            )
            .unwrap();
            assemble(&d, black_box(&trim), &settings).unwrap()
        })
    });
    let d = LongitudinalDerivatives::from_central_differences(&runs, 0.0, &trim.scales).unwrap();
    let model = LongitudinalModel::new(&d, trim.condition).unwrap();
    c.bench_function("flight_identify_modes", |b| {
        b.iter(|| identify_modes(black_box(&model)).unwrap())
    });
    let full = FullStepResponse::new(&model, &d);
    c.bench_function("flight_full_response_t_f", |b| {
        b.iter(|| black_box(&full).inflexion(2.0, 10.0, 5.0))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
