//! Cost of one optimizer step (9 variables, a grown history) and of one
//! feasible-directions solve (Rosen–Suzuki).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector};
use rotor_server::optimize::feasible_directions::minimize;
use rotor_server::optimize::nlp::{Nlp, SideBounds};
use rotor_server::optimize::{
    ConminSettings, Evaluated, Outcome, Problem, Proposal, Variable, step,
};

/// f = Σx² − aᵀx, g = (Σx² − 4)/4 (the tests' 9-variable ball).
fn evaluate(x: &[f64]) -> Outcome {
    let f = x
        .iter()
        .enumerate()
        .map(|(i, v)| v * v - (2.0 + (i % 3) as f64) * v)
        .sum();
    let g = (x.iter().map(|v| v * v).sum::<f64>() - 4.0) / 4.0;
    Outcome::Ok {
        objective: f,
        constraints: vec![g],
        restoration_objective: None,
        needs_restoration: false,
        objective_terms: Vec::new(),
    }
}

fn history(problem: &Problem, designs: usize) -> Vec<Evaluated> {
    let mut h: Vec<Evaluated> = Vec::new();
    while h.len() < designs {
        let Ok(Proposal::Designs { designs }) = step(problem, &h) else {
            break;
        };
        for d in designs {
            let outcome = evaluate(&d.variables);
            h.push(Evaluated {
                index: h.len() as u32,
                variables: d.variables,
                origin: d.origin,
                outcome,
            });
        }
    }
    h
}

struct RosenSuzuki;

impl Nlp for RosenSuzuki {
    fn dimension(&self) -> usize {
        4
    }
    fn constraint_count(&self) -> usize {
        3
    }
    fn objective(&self, x: &DVector<f64>) -> f64 {
        x[0] * x[0] + x[1] * x[1] + 2.0 * x[2] * x[2] + x[3] * x[3]
            - 5.0 * x[0]
            - 5.0 * x[1]
            - 21.0 * x[2]
            + 7.0 * x[3]
    }
    fn constraints(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_vec(vec![
            x.norm_squared() + x[0] - x[1] + x[2] - x[3] - 8.0,
            x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2] + 2.0 * x[3] * x[3] - x[0] - x[3] - 10.0,
            2.0 * x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + 2.0 * x[0] - x[1] - x[3] - 5.0,
        ])
    }
    fn objective_gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_vec(vec![
            2.0 * x[0] - 5.0,
            2.0 * x[1] - 5.0,
            4.0 * x[2] - 21.0,
            2.0 * x[3] + 7.0,
        ])
    }
    fn constraint_gradients(&self, x: &DVector<f64>) -> DMatrix<f64> {
        DMatrix::from_row_slice(
            3,
            4,
            &[
                2.0 * x[0] + 1.0,
                2.0 * x[1] - 1.0,
                2.0 * x[2] + 1.0,
                2.0 * x[3] - 1.0,
                2.0 * x[0] - 1.0,
                4.0 * x[1],
                2.0 * x[2],
                4.0 * x[3] - 1.0,
                4.0 * x[0] + 2.0,
                2.0 * x[1] - 1.0,
                2.0 * x[2],
                -1.0,
            ],
        )
    }
}

fn benches(c: &mut Criterion) {
    let vars = (0..9).map(|i| {
        let mut v = Variable::new(format!("x{i}"), 0.3, 0.01, 10.0);
        v.scale = 1.0;
        v
    });
    let problem = Problem::new(vars.collect(), 1);
    for n in [11, 22] {
        let h = history(&problem, n);
        c.bench_function(&format!("step, N = 9, {n} designs"), |b| {
            b.iter(|| step(black_box(&problem), black_box(&h)))
        });
    }
    let settings = ConminSettings::default();
    let x0 = DVector::zeros(4);
    let side = SideBounds::unbounded(4);
    c.bench_function("feasible directions, Rosen–Suzuki", |b| {
        b.iter(|| minimize(&RosenSuzuki, black_box(&x0), &side, &settings))
    });
}

criterion_group!(optimize, benches);
criterion_main!(optimize);
