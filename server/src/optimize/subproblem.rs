//! The approximate subproblem about the expansion point: fit the pseudo-Taylor
//! approximations on the successful designs, add the funnel margins, bound by side
//! constraints and move limits, and solve by feasible directions.

use nalgebra::{DMatrix, DVector};

use super::approx::{Approximation, FitQuality, Fitter};
use super::bound::BoundNlp;
use super::bounds::{subproblem_box, to_scaled, to_user};
use super::error::StepError;
use super::feasible_directions::{Solution, SolveError, minimize};
use super::history::{Evaluated, Outcome};
use super::nlp::Nlp;
use super::problem::{Funnel, Order, Problem};
use super::proposal::{ApproximationReport, DesignReport, FunctionId, SubproblemReport};

/// minimize f̃(x) s.t. g̃_j(x) + m_j ≤ 0 on the approximations.
pub struct ApproxNlp {
    /// f̃.
    pub objective: Approximation,
    /// g̃_j.
    pub constraints: Vec<Approximation>,
    /// m_j, the funnel margins.
    pub margins: Vec<f64>,
}

impl Nlp for ApproxNlp {
    fn dimension(&self) -> usize {
        self.objective.x0.len()
    }
    fn constraint_count(&self) -> usize {
        self.constraints.len()
    }
    fn objective(&self, x: &DVector<f64>) -> f64 {
        self.objective.value(x)
    }
    fn constraints(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_iterator(
            self.constraints.len(),
            self.constraints
                .iter()
                .zip(&self.margins)
                .map(|(c, m)| c.value(x) + m),
        )
    }
    fn objective_gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        self.objective.gradient_at(x)
    }
    fn constraint_gradients(&self, x: &DVector<f64>) -> DMatrix<f64> {
        let n = self.dimension();
        let mut m = DMatrix::zeros(self.constraints.len(), n);
        for (j, c) in self.constraints.iter().enumerate() {
            m.set_row(j, &c.gradient_at(x).transpose());
        }
        m
    }
}

/// What the subproblem minimizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// f subject to the behaviour constraints.
    Main,
    /// The restoration objective, without behaviour constraints.
    Restoration,
}

/// A solved subproblem: the design (user units) and its report.
pub struct Solved {
    /// D of the proposal.
    pub variables: Vec<f64>,
    /// The report.
    pub report: DesignReport,
}

fn report_of(
    function: FunctionId,
    order: super::problem::Order,
    used: usize,
    q: super::approx::FitQuality,
) -> ApproximationReport {
    ApproximationReport {
        function,
        order,
        designs_used: used as u32,
        loo_rms: q.loo_rms,
        loo_max: q.loo_max,
        residual_rms: q.residual_rms,
    }
}

/// The designs, the expansion point's position among them, their scaled points and the
/// factorized fit, if they determine one.
type Setup<'a> = (Vec<&'a Evaluated>, usize, Vec<DVector<f64>>, Vec<Fitter>);

fn setup<'a>(
    problem: &Problem,
    used: Vec<&'a Evaluated>,
    expansion_index: u32,
) -> Option<Setup<'a>> {
    let pos = used.iter().position(|e| e.index == expansion_index)?;
    let points: Vec<DVector<f64>> = used
        .iter()
        .map(|e| to_scaled(problem, &e.variables))
        .collect();
    let fitters = Fitter::all(&points, pos, &problem.approximation);
    if fitters.is_empty() {
        return None;
    }
    Some((used, pos, points, fitters))
}

/// The fit of one function: the highest determined order, or with `by_loo` the order
/// whose leave-one-out error is smallest (highest order when none has one).
fn fit_best(
    fitters: &[Fitter],
    values: &[f64],
    pos: usize,
    by_loo: bool,
) -> Option<(Approximation, FitQuality, Order)> {
    let (first, rest) = fitters.split_first()?;
    let (a, q) = first.fit(values, pos);
    let mut best = (a, q, first.order());
    if by_loo {
        for fitter in rest {
            let (a, q) = fitter.fit(values, pos);
            if let Some(e) = q.loo_rms
                && best.1.loo_rms.is_none_or(|b| e < b)
            {
                best = (a, q, fitter.order());
            }
        }
    }
    Some(best)
}

/// Fits and solves; `Ok(None)` when the designs do not determine even a linear fit.
pub fn solve(
    problem: &Problem,
    sorted: &[&Evaluated],
    expansion_index: u32,
    goal: Goal,
    next_index: u32,
) -> Result<Option<Solved>, StepError> {
    let all: Vec<&Evaluated> = sorted
        .iter()
        .copied()
        .filter(|e| match goal {
            Goal::Main => e.ok().is_some(),
            Goal::Restoration => matches!(
                e.outcome,
                Outcome::Ok {
                    restoration_objective: Some(_),
                    ..
                }
            ),
        })
        .collect();
    // Designs that need restoration carry an artificial constraint value (paper: T_F
    // set to 5 s), a plateau no polynomial fits; once the designs free of the flag
    // determine a fit about the expansion point, the main fits use only those.
    let free: Vec<&Evaluated> = all
        .iter()
        .copied()
        .filter(|e| {
            !matches!(
                e.outcome,
                Outcome::Ok {
                    needs_restoration: true,
                    ..
                }
            )
        })
        .collect();
    let candidate = if goal == Goal::Main && free.len() < all.len() {
        setup(problem, free, expansion_index)
    } else {
        None
    };
    let Some((used, pos, points, fitters)) =
        candidate.or_else(|| setup(problem, all, expansion_index))
    else {
        return Ok(None);
    };
    let mut reports = Vec::new();
    let values = |pick: &dyn Fn(&Outcome) -> f64| -> Vec<f64> {
        used.iter().map(|e| pick(&e.outcome)).collect()
    };
    let mut terms = Vec::new();
    let (objective, constraints, margins) = match goal {
        Goal::Main => {
            let f = values(&|o| {
                if let Outcome::Ok { objective, .. } = o {
                    *objective
                } else {
                    0.0
                }
            });
            let Some((fa, fq, order)) =
                fit_best(&fitters, &f, pos, problem.approximation.order_by_loo)
            else {
                return Ok(None);
            };
            reports.push(report_of(FunctionId::Objective, order, used.len(), fq));
            let mut cons = Vec::new();
            let mut margins = Vec::new();
            for j in 0..problem.constraint_count {
                let g = values(&|o| {
                    if let Outcome::Ok { constraints, .. } = o {
                        constraints[j]
                    } else {
                        0.0
                    }
                });
                let Some((ga, gq, order)) =
                    fit_best(&fitters, &g, pos, problem.approximation.order_by_loo)
                else {
                    return Ok(None);
                };
                reports.push(report_of(
                    FunctionId::Constraint(j as u32),
                    order,
                    used.len(),
                    gq,
                ));
                margins.push(match problem.funnel {
                    Funnel::Off => 0.0,
                    Funnel::Margin {
                        margin,
                        fit_error_factor,
                    } => margin + fit_error_factor * gq.loo_rms.unwrap_or(0.0),
                });
                cons.push(ga);
            }
            // The worst case of several terms: each term fitted, for the bound
            // formulation (`bound.rs`).
            for i in 0..problem.objective_terms {
                let t = values(&|o| {
                    if let Outcome::Ok {
                        objective_terms, ..
                    } = o
                    {
                        objective_terms.get(i).copied().unwrap_or(0.0)
                    } else {
                        0.0
                    }
                });
                let Some((ta, tq, order)) =
                    fit_best(&fitters, &t, pos, problem.approximation.order_by_loo)
                else {
                    return Ok(None);
                };
                reports.push(report_of(
                    FunctionId::ObjectiveTerm(i as u32),
                    order,
                    used.len(),
                    tq,
                ));
                terms.push(ta);
            }
            (fa, cons, margins)
        }
        Goal::Restoration => {
            let r = values(&|o| {
                if let Outcome::Ok {
                    restoration_objective,
                    ..
                } = o
                {
                    restoration_objective.unwrap_or(0.0)
                } else {
                    0.0
                }
            });
            let Some((ra, rq, order)) =
                fit_best(&fitters, &r, pos, problem.approximation.order_by_loo)
            else {
                return Ok(None);
            };
            reports.push(report_of(FunctionId::Restoration, order, used.len(), rq));
            (ra, Vec::new(), Vec::new())
        }
    };
    let center = &used[pos].variables;
    let (side, user_bounds) = subproblem_box(problem, center, next_index);
    let nlp = ApproxNlp {
        objective,
        constraints,
        margins,
    };
    let x0 = side.project(&points[pos]);
    let solved = if terms.is_empty() {
        minimize(&nlp, &x0, &side, &problem.conmin)
    } else {
        let scale = BoundNlp::scale_for(&terms, &x0);
        let bound = BoundNlp {
            inner: &nlp,
            terms,
            scale,
        };
        // Back to x, the objective the worst term S τ.
        let strip = |mut s: Solution| {
            s.objective = scale * s.x[s.x.len() - 1];
            s.x = BoundNlp::design(&s.x);
            s
        };
        match minimize(
            &bound,
            &bound.start(&x0),
            &BoundNlp::side(&side),
            &problem.conmin,
        ) {
            Ok(s) => Ok(strip(s)),
            Err(SolveError::NotConverged {
                iterations,
                residual,
                last,
            }) => Err(SolveError::NotConverged {
                iterations,
                residual,
                last: Box::new(strip(*last)),
            }),
            Err(e) => Err(e),
        }
    };
    let (solution, converged) = match solved {
        Ok(s) => (s, true),
        Err(SolveError::NotConverged { last, .. }) => (*last, false),
        Err(e) => return Err(StepError::Subproblem(e.to_string())),
    };
    let sub = subproblem_report(&nlp, &solution, &side, converged, &problem.conmin);
    let report = DesignReport {
        expansion_index: Some(expansion_index),
        approximations: reports,
        subproblem: Some(sub),
        bounds: user_bounds,
        notes: Vec::new(),
    };
    Ok(Some(Solved {
        variables: to_user(problem, &solution.x),
        report,
    }))
}

fn subproblem_report(
    nlp: &ApproxNlp,
    s: &Solution,
    side: &super::nlp::SideBounds,
    converged: bool,
    conmin: &super::problem::ConminSettings,
) -> SubproblemReport {
    let ctmin = conmin.ctmin.abs();
    let with_margin = nlp.constraints(&s.x);
    let n = s.x.len();
    SubproblemReport {
        predicted_objective: s.objective,
        predicted_constraints: nlp.constraints.iter().map(|c| c.value(&s.x)).collect(),
        active_set: (0..with_margin.len())
            .filter(|&j| with_margin[j].abs() <= ctmin)
            .map(|j| j as u32)
            .collect(),
        violated_set: (0..with_margin.len())
            .filter(|&j| with_margin[j] > ctmin)
            .map(|j| j as u32)
            .collect(),
        at_lower: (0..n)
            .filter(|&i| s.x[i] <= side.lower[i])
            .map(|i| i as u32)
            .collect(),
        at_upper: (0..n)
            .filter(|&i| s.x[i] >= side.upper[i])
            .map(|i| i as u32)
            .collect(),
        margins: nlp.margins.clone(),
        iterations: s.iterations,
        converged,
    }
}
