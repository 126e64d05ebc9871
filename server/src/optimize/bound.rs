//! The bound formulation of a min-max objective (several flight conditions, the
//! worst case): minimize max_i f̃_i(x) as
//!
//!   minimize τ over (x, τ)  subject to  f̃_i(x)/S − τ ≤ 0 (each term),
//!                                       g̃_j(x) + m_j ≤ 0 (the behaviour constraints),
//!
//! a smooth problem the feasible-directions solver handles as it is, where the
//! max itself has a kink wherever two terms cross. S scales τ so that the term
//! constraints are O(1) like the normalized behaviour constraints (the solver's
//! constraint thickness CT and CTMIN are absolute): S = max_i |f̃_i(x_0)|, at
//! least [`MIN_SCALE`]. At a solution max_i f̃_i(x) = S τ: the bound is tight.

use nalgebra::{DMatrix, DVector};

use super::approx::Approximation;
use super::nlp::{Nlp, SideBounds};
use super::subproblem::ApproxNlp;

/// The smallest scale S of τ (objective units; 1e-3 1/s for ζ_P): terms that are
/// all about zero still get constraints of a usable size.
pub const MIN_SCALE: f64 = 1e-3;

/// minimize τ s.t. f̃_i(x)/S − τ ≤ 0 and the inner problem's constraints; the
/// variables are x (the inner problem's) then τ.
pub struct BoundNlp<'a> {
    /// The behaviour constraints g̃_j + m_j (its objective is not used).
    pub inner: &'a ApproxNlp,
    /// f̃_i, the objective's terms.
    pub terms: Vec<Approximation>,
    /// S, objective units per unit of τ.
    pub scale: f64,
}

impl BoundNlp<'_> {
    /// S for terms expanded about `x0`.
    pub fn scale_for(terms: &[Approximation], x0: &DVector<f64>) -> f64 {
        terms
            .iter()
            .map(|t| t.value(x0).abs())
            .fold(MIN_SCALE, f64::max)
    }

    /// (x, τ) with τ at the largest term: the start, the bound tight.
    pub fn start(&self, x: &DVector<f64>) -> DVector<f64> {
        let worst = self
            .terms
            .iter()
            .map(|t| t.value(x))
            .fold(f64::NEG_INFINITY, f64::max);
        let mut z = DVector::zeros(x.len() + 1);
        z.rows_mut(0, x.len()).copy_from(x);
        z[x.len()] = worst / self.scale;
        z
    }

    /// The side bounds of (x, τ): x's, τ free.
    pub fn side(side: &SideBounds) -> SideBounds {
        let n = side.lower.len();
        let mut lower = DVector::from_element(n + 1, f64::NEG_INFINITY);
        let mut upper = DVector::from_element(n + 1, f64::INFINITY);
        lower.rows_mut(0, n).copy_from(&side.lower);
        upper.rows_mut(0, n).copy_from(&side.upper);
        SideBounds { lower, upper }
    }

    /// x of (x, τ).
    pub fn design(z: &DVector<f64>) -> DVector<f64> {
        z.rows(0, z.len() - 1).into_owned()
    }
}

impl Nlp for BoundNlp<'_> {
    fn dimension(&self) -> usize {
        self.inner.dimension() + 1
    }
    fn constraint_count(&self) -> usize {
        self.inner.constraint_count() + self.terms.len()
    }
    fn objective(&self, z: &DVector<f64>) -> f64 {
        z[z.len() - 1]
    }
    fn constraints(&self, z: &DVector<f64>) -> DVector<f64> {
        let x = Self::design(z);
        let tau = z[z.len() - 1];
        let inner = self.inner.constraints(&x);
        let mut g = DVector::zeros(self.constraint_count());
        g.rows_mut(0, inner.len()).copy_from(&inner);
        for (i, t) in self.terms.iter().enumerate() {
            g[inner.len() + i] = t.value(&x) / self.scale - tau;
        }
        g
    }
    fn objective_gradient(&self, z: &DVector<f64>) -> DVector<f64> {
        let mut d = DVector::zeros(z.len());
        d[z.len() - 1] = 1.0;
        d
    }
    fn constraint_gradients(&self, z: &DVector<f64>) -> DMatrix<f64> {
        let x = Self::design(z);
        let n = x.len();
        let inner = self.inner.constraint_gradients(&x);
        let mut m = DMatrix::zeros(self.constraint_count(), n + 1);
        m.view_mut((0, 0), (inner.nrows(), n)).copy_from(&inner);
        for (i, t) in self.terms.iter().enumerate() {
            let row = inner.nrows() + i;
            let grad = t.gradient_at(&x) / self.scale;
            for k in 0..n {
                m[(row, k)] = grad[k];
            }
            m[(row, n)] = -1.0;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::feasible_directions::minimize;
    use crate::optimize::problem::{ConminSettings, Order};

    fn linear(f0: f64, gradient: &[f64]) -> Approximation {
        let n = gradient.len();
        Approximation {
            x0: DVector::zeros(n),
            f0,
            gradient: DVector::from_column_slice(gradient),
            hessian: DMatrix::zeros(n, n),
            order: Order::Linear,
        }
    }

    fn quadratic(f0: f64, gradient: &[f64], diagonal: &[f64]) -> Approximation {
        let mut a = linear(f0, gradient);
        a.hessian = DMatrix::from_diagonal(&DVector::from_column_slice(diagonal));
        a.order = Order::DiagonalQuadratic;
        a
    }

    /// Minimizes the worst of `terms` subject to `inner`'s constraints in the
    /// bound formulation from `x0`: the design, the worst term there, the bound
    /// variable τ (unscaled) and the scale.
    fn solve_min_max(
        inner: &ApproxNlp,
        terms: &[Approximation],
        side: &SideBounds,
        x0: &DVector<f64>,
    ) -> (DVector<f64>, f64, f64) {
        let scale = BoundNlp::scale_for(terms, x0);
        let nlp = BoundNlp {
            inner,
            terms: terms.to_vec(),
            scale,
        };
        let s = minimize(
            &nlp,
            &nlp.start(x0),
            &BoundNlp::side(side),
            &ConminSettings::default(),
        )
        .expect("solves");
        let x = BoundNlp::design(&s.x);
        let worst = terms.iter().map(|t| t.value(&x)).fold(f64::MIN, f64::max);
        let tau = s.x[x.len()] * scale;
        (x, worst, tau)
    }

    /// min over x ∈ [−1, 1] of max(x, −x) + 2 (a V, kink at 0): the bound
    /// formulation finds x = 0, value 2, where the max has no gradient.
    #[test]
    fn the_worst_of_two_crossing_lines_is_minimized_at_their_crossing() {
        let inner = ApproxNlp {
            objective: linear(0.0, &[0.0]),
            constraints: vec![],
            margins: vec![],
        };
        let terms = vec![linear(2.0, &[1.0]), linear(2.0, &[-1.0])];
        let x0 = DVector::from_element(1, 0.7);
        let side = SideBounds {
            lower: DVector::from_element(1, -1.0),
            upper: DVector::from_element(1, 1.0),
        };
        let (x, worst, tau) = solve_min_max(&inner, &terms, &side, &x0);
        assert!(x[0].abs() < 1e-4, "x = {}", x[0]);
        assert!((worst - 2.0).abs() < 1e-4, "worst {worst}");
        let scale = BoundNlp::scale_for(&terms, &x0);
        assert!((tau - worst).abs() < 1e-4 * scale, "the bound is tight");
    }

    /// Two parabolas (x−1)² and (x+1)² + 0.5 in x ∈ [−3, 3] with the constraint
    /// x ≤ −0.5 … (x ≥ 0.5 would be the unconstrained min-max point x = 0.125):
    /// the minimax of max((x−1)², (x+1)²+0.5) is where they cross, x = −1/8
    /// (1 − 2x + x² = 1 + 2x + x² + 0.5 → x = −0.125), value 1.265625; with
    /// x ≤ −0.5 the answer is the bound x = −0.5, value 2.25.
    #[test]
    fn a_behaviour_constraint_binds_the_min_max_point() {
        let parabolas = vec![
            quadratic(1.0, &[-2.0], &[2.0]),
            quadratic(1.5, &[2.0], &[2.0]),
        ];
        let side = SideBounds {
            lower: DVector::from_element(1, -3.0),
            upper: DVector::from_element(1, 3.0),
        };
        let x0 = DVector::from_element(1, 1.0);
        for (bound, want_x, want) in [(None, -0.125, 1.265625), (Some(-0.5), -0.5, 2.25)] {
            let (constraints, margins) = match bound {
                // g = x − bound ≤ 0.
                Some(b) => (vec![linear(-b, &[1.0])], vec![0.0]),
                None => (vec![], vec![]),
            };
            let inner = ApproxNlp {
                objective: linear(0.0, &[0.0]),
                constraints,
                margins,
            };
            let (x, worst, _) = solve_min_max(&inner, &parabolas, &side, &x0);
            assert!(
                (x[0] - want_x).abs() < 1e-3,
                "bound {bound:?}: x = {}",
                x[0]
            );
            assert!(
                (worst - want).abs() < 1e-3,
                "bound {bound:?}: worst {worst}"
            );
        }
    }
}
