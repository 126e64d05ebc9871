//! Pseudo-Taylor approximations: exact on polynomials of their order, order selection,
//! weighting, and the leave-one-out identity.

use nalgebra::{DMatrix, DVector};

use crate::optimize::approx::{Fitter, designs_needed};
use crate::optimize::{ApproximationSettings, Order};

/// Deterministic pseudo-random points (a 64-bit LCG), spread ±`spread` about `center`.
pub fn points(n: usize, count: usize, center: f64, spread: f64, seed: u64) -> Vec<DVector<f64>> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..count)
        .map(|_| DVector::from_fn(n, |_, _| center + spread * next()))
        .collect()
}

fn quadratic(x: &DVector<f64>, diagonal_only: bool) -> f64 {
    let n = x.len();
    let mut v = 1.5;
    for i in 0..n {
        v += (i as f64 + 1.0) * x[i] - 0.3 * (i as f64) * x[i] * x[i];
        if !diagonal_only {
            for j in (i + 1)..n {
                v += 0.2 * ((i + 2 * j) as f64).sin() * x[i] * x[j];
            }
        }
    }
    v
}

fn linear(x: &DVector<f64>) -> f64 {
    2.0 - x
        .iter()
        .enumerate()
        .map(|(i, v)| (i as f64 - 1.5) * v)
        .sum::<f64>()
}

fn assert_exact(f: impl Fn(&DVector<f64>) -> f64, n: usize, count: usize, want: Order) {
    let pts = points(n, count, 1.0, 0.5, n as u64 + count as u64);
    let vals: Vec<f64> = pts.iter().map(&f).collect();
    let fitter = Fitter::new(&pts, 0, &ApproximationSettings::default()).expect("determined");
    assert_eq!(fitter.order(), want);
    let (a, _) = fitter.fit(&vals, 0);
    for x in points(n, 20, 1.0, 1.0, 99) {
        let e = (a.value(&x) - f(&x)).abs();
        assert!(
            e <= 1e-9 * (1.0 + f(&x).abs()),
            "n = {n}, {want:?}: error {e}"
        );
    }
}

#[test]
fn linear_fit_is_exact_on_linear_functions_with_n_plus_1_designs() {
    for n in [1, 3, 9] {
        assert_exact(linear, n, designs_needed(Order::Linear, n), Order::Linear);
    }
}

#[test]
fn diagonal_fit_is_exact_on_separable_quadratics_with_2n_plus_1_designs() {
    for n in [2, 3, 9] {
        let count = designs_needed(Order::DiagonalQuadratic, n);
        assert_eq!(count, 2 * n + 1);
        assert_exact(|x| quadratic(x, true), n, count, Order::DiagonalQuadratic);
    }
}

#[test]
fn full_fit_is_exact_on_quadratics_with_enough_designs() {
    for n in [2, 3, 9] {
        let count = designs_needed(Order::FullQuadratic, n);
        assert_eq!(count, (n + 1) * (n + 2) / 2);
        assert_exact(|x| quadratic(x, false), n, count, Order::FullQuadratic);
        // Over-determined: still exact.
        assert_exact(|x| quadratic(x, false), n, count + 5, Order::FullQuadratic);
    }
}

#[test]
fn one_design_short_of_a_full_quadratic_falls_back_and_is_not_exact() {
    let n = 3;
    let count = designs_needed(Order::FullQuadratic, n) - 1;
    let pts = points(n, count, 1.0, 0.5, 7);
    let vals: Vec<f64> = pts.iter().map(|x| quadratic(x, false)).collect();
    let fitter = Fitter::new(&pts, 0, &ApproximationSettings::default()).unwrap();
    assert_eq!(fitter.order(), Order::DiagonalQuadratic);
    let (a, q) = fitter.fit(&vals, 0);
    let x = DVector::from_vec(vec![1.4, 0.6, 1.3]);
    assert!((a.value(&x) - quadratic(&x, false)).abs() > 1e-6);
    assert!(q.residual_rms > 1e-6);
}

#[test]
fn too_few_or_dependent_designs_give_no_fit() {
    let pts = points(3, 3, 0.0, 1.0, 1);
    assert!(Fitter::new(&pts, 0, &ApproximationSettings::default()).is_none());
    // Four designs on a plane x_3 = 0 do not determine ∂F/∂x_3.
    let plane: Vec<DVector<f64>> = points(2, 4, 0.0, 1.0, 2)
        .iter()
        .map(|p| DVector::from_vec(vec![p[0], p[1], 0.0]))
        .collect();
    assert!(Fitter::new(&plane, 0, &ApproximationSettings::default()).is_none());
}

#[test]
fn weights_fall_with_distance_and_weighting_improves_the_local_gradient() {
    // f = exp(x_1) + x_2²... about x_0 = 0, designs at many radii: the weighted linear
    // fit's gradient is closer to the true ∇f(0) = (1, 0) than the unweighted one.
    let f = |x: &DVector<f64>| x[0].exp() + x[1] * x[1];
    let mut pts = vec![DVector::zeros(2)];
    pts.extend(points(2, 30, 0.0, 1.5, 5));
    pts.extend(points(2, 6, 0.0, 0.05, 6));
    let vals: Vec<f64> = pts.iter().map(f).collect();
    let lin = |power: f64| ApproximationSettings {
        max_order: Order::Linear,
        weight_power: power,
        weight_radius: Some(0.1),
        ..ApproximationSettings::default()
    };
    let weighted = Fitter::new(&pts, 0, &lin(2.0)).unwrap();
    let plain = Fitter::new(&pts, 0, &lin(0.0)).unwrap();
    // Weights are monotone in distance.
    let r: Vec<f64> = pts[1..].iter().map(|p| p.norm()).collect();
    for a in 0..r.len() {
        for b in 0..r.len() {
            if r[a] < r[b] {
                assert!(weighted.weights[a] >= weighted.weights[b]);
            }
        }
    }
    assert!(plain.weights.iter().all(|&w| w == 1.0));
    let truth = DVector::from_vec(vec![1.0, 0.0]);
    let ew = (weighted.fit(&vals, 0).0.gradient - &truth).norm();
    let ep = (plain.fit(&vals, 0).0.gradient - &truth).norm();
    assert!(ew < 0.5 * ep, "weighted error {ew} vs unweighted {ep}");
}

#[test]
fn weighted_fit_matches_the_normal_equations() {
    // An independent solution of (ΦᵀWΦ) c = ΦᵀW (F − F_0) by Cholesky.
    let n = 3;
    let pts = points(n, 12, 0.5, 0.7, 11);
    let vals: Vec<f64> = pts
        .iter()
        .map(|x| (x[0] * x[1]).sin() + x[2].powi(3))
        .collect();
    let s = ApproximationSettings {
        max_order: Order::Linear,
        weight_power: 1.0,
        weight_radius: Some(0.4),
        ..ApproximationSettings::default()
    };
    let fitter = Fitter::new(&pts, 3, &s).unwrap();
    let (a, _) = fitter.fit(&vals, 3);
    let others: Vec<usize> = (0..pts.len()).filter(|&k| k != 3).collect();
    let phi = DMatrix::from_fn(others.len(), n, |r, c| pts[others[r]][c] - pts[3][c]);
    let w = DMatrix::from_diagonal(&DVector::from_iterator(
        others.len(),
        others
            .iter()
            .map(|&k| (1.0 + ((&pts[k] - &pts[3]).norm() / 0.4).powi(2)).recip()),
    ));
    let y = DVector::from_iterator(others.len(), others.iter().map(|&k| vals[k] - vals[3]));
    let c = (phi.transpose() * &w * &phi)
        .cholesky()
        .unwrap()
        .solve(&(phi.transpose() * &w * y));
    assert!((a.gradient - c).norm() <= 1e-10);
}

#[test]
fn leave_one_out_error_matches_brute_force_refits() {
    let n = 2;
    let pts = points(n, 9, 0.0, 1.0, 21);
    let f = |x: &DVector<f64>| x[0].sin() + 0.5 * x[1] * x[1] * x[0];
    let vals: Vec<f64> = pts.iter().map(f).collect();
    let s = ApproximationSettings {
        max_order: Order::Linear,
        ..ApproximationSettings::default()
    };
    let fitter = Fitter::new(&pts, 0, &s).unwrap();
    let (_, q) = fitter.fit(&vals, 0);
    // Brute force with the same weights: drop design k, refit, predict it.
    let weights = fitter.weights.clone();
    let mut errs = Vec::new();
    for k in 1..pts.len() {
        let idx: Vec<usize> = (1..pts.len()).filter(|&i| i != k).collect();
        let phi = DMatrix::from_fn(idx.len(), n, |r, c| pts[idx[r]][c] - pts[0][c]);
        let w = DMatrix::from_diagonal(&DVector::from_iterator(
            idx.len(),
            idx.iter().map(|&i| weights[i - 1]),
        ));
        let y = DVector::from_iterator(idx.len(), idx.iter().map(|&i| vals[i] - vals[0]));
        let c = (phi.transpose() * &w * &phi)
            .cholesky()
            .unwrap()
            .solve(&(phi.transpose() * &w * y));
        let pred = vals[0] + c.dot(&(&pts[k] - &pts[0]));
        errs.push((vals[k] - pred).abs());
    }
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    assert!(
        (q.loo_rms.unwrap() - rms).abs() <= 1e-10 * rms.max(1.0),
        "{:?} vs {rms}",
        q.loo_rms
    );
    let max = errs.iter().copied().fold(0.0, f64::max);
    assert!((q.loo_max.unwrap() - max).abs() <= 1e-10);
}

#[test]
fn exactly_determined_fit_has_no_leave_one_out_error() {
    let pts = points(3, 4, 0.0, 1.0, 3);
    let vals: Vec<f64> = pts.iter().map(linear).collect();
    let (_, q) = Fitter::new(&pts, 0, &ApproximationSettings::default())
        .unwrap()
        .fit(&vals, 0);
    assert_eq!(q.loo_rms, None);
}

#[test]
fn order_by_leave_one_out_prefers_the_order_that_predicts_best() {
    use crate::optimize::{Evaluated, Origin, Outcome, Phase, Problem, Proposal, Variable, step};
    // A linear objective with a small deterministic "analysis noise": enough designs for
    // a full quadratic, which then fits the noise; leave-one-out sees it and picks linear.
    let pts = points(3, 14, 1.0, 0.5, 17);
    let noisy = |x: &DVector<f64>, k: usize| linear(x) + 1e-3 * ((k * 7919) as f64).sin();
    let history: Vec<Evaluated> = pts
        .iter()
        .enumerate()
        .map(|(k, x)| Evaluated {
            index: k as u32,
            variables: x.iter().copied().collect(),
            origin: if k < 4 {
                Origin {
                    phase: Phase::StartingSet,
                    slot: Some(k as u32),
                    alpha: vec![],
                }
            } else {
                Origin::new(Phase::External)
            },
            outcome: Outcome::Ok {
                objective: noisy(x, k),
                constraints: vec![x.sum() - 10.0],
                restoration_objective: None,
                needs_restoration: false,
                objective_terms: Vec::new(),
            },
        })
        .collect();
    let vars = (0..3)
        .map(|i| Variable::new(format!("x{i}"), 1.0, -5.0, 5.0))
        .collect();
    let mut problem = Problem::new(vars, 1);
    problem.starting_set = crate::optimize::StartingSetMode::Given {
        designs: pts[..4]
            .iter()
            .map(|x| x.iter().copied().collect())
            .collect(),
    };
    let order_of = |problem: &Problem| match step(problem, &history).unwrap() {
        Proposal::Designs { designs } => designs[0].report.approximations[0].order,
        other => panic!("{other:?}"),
    };
    assert_eq!(order_of(&problem), Order::FullQuadratic);
    problem.approximation.order_by_loo = true;
    assert_eq!(order_of(&problem), Order::Linear);
}
