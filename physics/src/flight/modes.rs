//! Eigenvalues of `[F]` and their identification as the phugoid and short-period pairs.
//!
//! Identification. Each eigenvalue λ_k gets a *phugoid participation*
//! p_k = (|ũ|² + |θ|²) / (|ũ|² + |w̃|² + |θ|²) from its eigenvector (u, w, θ, q), with
//! ũ = u/U_ref and w̃ = w/U_ref (w̃ is the angle-of-attack perturbation), U_ref =
//! max(V, 10 m/s) so that hover stays well scaled; q = λθ adds nothing and is left out.
//! The phugoid is the classical speed/attitude exchange at nearly constant incidence
//! (p ≈ 1); the short period is the incidence/pitch motion at nearly constant speed
//! (p < 1), and in hover the heave subsidence is pure w (p = 0).
//! The four roots are split into two pairs, a complex root always with its conjugate
//! (so two complex pairs have one split, otherwise up to three). Each admissible split
//! (P, S) is scored by mean p over P minus mean p over S; the best score wins. When two
//! splits score within [`AMBIGUITY_MARGIN`] of each other, the one whose P has the lower
//! mean |λ| wins, since the phugoid is the low-frequency mode. The margin and the
//! participations are reported so a doubtful case is visible.
//!
//! Objective: ζ_P, the real part of the phugoid pair; when the phugoid is two real
//! roots, the larger (least stable) of them.

use nalgebra::{Complex, Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use super::error::FlightError;
use super::longitudinal::{LongitudinalModel, state};

/// Two splits whose scores differ by less than this are decided by frequency.
pub const AMBIGUITY_MARGIN: f64 = 0.1;
const SCHUR_MAX_ITERATIONS: usize = 10_000;
const SVD_MAX_ITERATIONS: usize = 10_000;
/// Imaginary parts below this fraction of |λ| (plus an absolute floor) count as real.
const REAL_ROOT_TOLERANCE: f64 = 1e-9;

/// One eigenvalue, λ = re + i·im (1/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Root {
    /// Real part (1/s); negative is stable.
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
}

impl Root {
    /// As a complex number.
    pub fn complex(&self) -> Complex<f64> {
        Complex::new(self.re, self.im)
    }
}

/// One identified pair of eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModePair {
    /// The two roots; for a complex pair the one with positive imaginary part first, for
    /// two real roots the larger (less stable) first.
    pub roots: [Root; 2],
    /// True if the pair is a complex conjugate pair (an oscillation).
    pub oscillatory: bool,
    /// Undamped natural frequency ω_n = sqrt(λ1 λ2) for a complex pair, sqrt(|λ1 λ2|)
    /// otherwise (rad/s).
    pub natural_frequency_rad_s: f64,
    /// Damping ratio ζ = −Re λ / ω_n for a complex pair; for two real roots
    /// −(λ1 + λ2) / (2 sqrt(λ1 λ2)) when λ1 λ2 > 0 (≥ 1 for a stable pair), else None.
    pub damping_ratio: Option<f64>,
    /// Phugoid participation p of each root's eigenvector (module doc), same order.
    pub phugoid_participation: [f64; 2],
}

impl ModePair {
    fn new(mut a: (Complex<f64>, f64), mut b: (Complex<f64>, f64)) -> Self {
        let oscillatory = a.0.im.abs() > 0.0 || b.0.im.abs() > 0.0;
        if oscillatory {
            if a.0.im < b.0.im {
                std::mem::swap(&mut a, &mut b);
            }
        } else if a.0.re < b.0.re {
            std::mem::swap(&mut a, &mut b);
        }
        let product = (a.0 * b.0).re;
        let natural = product.abs().sqrt();
        let damping = if product > 0.0 {
            Some(-(a.0.re + b.0.re) / (2.0 * natural))
        } else {
            None
        };
        ModePair {
            roots: [
                Root {
                    re: a.0.re,
                    im: a.0.im,
                },
                Root {
                    re: b.0.re,
                    im: b.0.im,
                },
            ],
            oscillatory,
            natural_frequency_rad_s: natural,
            damping_ratio: damping,
            phugoid_participation: [a.1, b.1],
        }
    }

    /// Largest real part of the pair (1/s): ζ_P for the phugoid.
    pub fn max_real_part(&self) -> f64 {
        self.roots[0].re.max(self.roots[1].re)
    }
}

/// The identified longitudinal modes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LongitudinalModes {
    /// Phugoid pair.
    pub phugoid: ModePair,
    /// Short-period pair (in hover: pitch and heave subsidences).
    pub short_period: ModePair,
    /// Score of the chosen split minus that of the best alternative (–, at most 2).
    /// Below [`AMBIGUITY_MARGIN`] (and negative when frequency overruled a slightly
    /// better score) the identification rested on frequency rather than on the shapes.
    pub identification_margin: f64,
}

impl LongitudinalModes {
    /// ζ_P (1/s), the objective.
    pub fn phugoid_real_part(&self) -> f64 {
        self.phugoid.max_real_part()
    }
}

/// Eigenvalues of a real 4×4 matrix by the real Schur form, imaginary parts below
/// round-off set to zero and conjugates made exact.
pub fn eigenvalues(f: &Matrix4<f64>) -> Result<[Complex<f64>; 4], FlightError> {
    let schur = nalgebra::linalg::Schur::try_new(*f, f64::EPSILON, SCHUR_MAX_ITERATIONS).ok_or(
        FlightError::EigenNotConverged {
            dimension: 4,
            iterations: SCHUR_MAX_ITERATIONS,
        },
    )?;
    let ev = schur.complex_eigenvalues();
    let scale = f.abs().max().max(1e-300);
    Ok(std::array::from_fn(|k| {
        let l = ev[k];
        if l.im.abs() <= REAL_ROOT_TOLERANCE * (l.norm() + scale) {
            Complex::new(l.re, 0.0)
        } else {
            l
        }
    }))
}

/// A unit eigenvector of f for the eigenvalue λ: the right singular vector of F − λI
/// with the smallest singular value.
pub fn eigenvector(
    f: &Matrix4<f64>,
    lambda: Complex<f64>,
) -> Result<Vector4<Complex<f64>>, FlightError> {
    let a: Matrix4<Complex<f64>> = f.map(|x| Complex::new(x, 0.0)) - Matrix4::identity() * lambda;
    let svd = nalgebra::linalg::SVD::try_new(a, false, true, f64::EPSILON, SVD_MAX_ITERATIONS)
        .ok_or(FlightError::EigenvectorNotConverged {
            re: lambda.re,
            im: lambda.im,
            iterations: SVD_MAX_ITERATIONS,
        })?;
    let v_t = svd.v_t.expect("v_t requested");
    let (k, _) =
        svd.singular_values
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |best, (i, &s)| if s < best.1 { (i, s) } else { best },
            );
    Ok(v_t.row(k).transpose().map(|z| z.conj()))
}

/// Phugoid participation of an eigenvector (module doc).
pub fn phugoid_participation(v: &Vector4<Complex<f64>>, reference_speed_m_s: f64) -> f64 {
    let u = v[state::U].norm_sqr() / reference_speed_m_s.powi(2);
    let w = v[state::W].norm_sqr() / reference_speed_m_s.powi(2);
    let th = v[state::THETA].norm_sqr();
    let total = u + w + th;
    if total > 0.0 { (u + th) / total } else { 0.0 }
}

/// Reference speed U_ref = max(V, 10 m/s) of the participation measure.
pub fn reference_speed(flight_speed_m_s: f64) -> f64 {
    flight_speed_m_s.max(10.0)
}

/// Eigen-analysis and mode identification of the model.
pub fn identify_modes(model: &LongitudinalModel) -> Result<LongitudinalModes, FlightError> {
    let lambdas = eigenvalues(&model.f)?;
    let u_ref = reference_speed(model.trim.flight_speed_m_s);
    let mut roots = [(Complex::new(0.0, 0.0), 0.0); 4];
    for (k, &l) in lambdas.iter().enumerate() {
        let v = eigenvector(&model.f, l)?;
        roots[k] = (l, phugoid_participation(&v, u_ref));
    }
    identify_from_roots(roots)
}

/// Splits four (eigenvalue, participation) pairs into phugoid and short period.
pub fn identify_from_roots(
    roots: [(Complex<f64>, f64); 4],
) -> Result<LongitudinalModes, FlightError> {
    // The three ways to split {0,1,2,3} into two pairs, each tried both ways round.
    const SPLITS: [([usize; 2], [usize; 2]); 6] = [
        ([0, 1], [2, 3]),
        ([2, 3], [0, 1]),
        ([0, 2], [1, 3]),
        ([1, 3], [0, 2]),
        ([0, 3], [1, 2]),
        ([1, 2], [0, 3]),
    ];
    let admissible = |pair: [usize; 2]| {
        let (a, b) = (roots[pair[0]].0, roots[pair[1]].0);
        if a.im == 0.0 && b.im == 0.0 {
            true
        } else {
            let tol = 1e-8 * (a.norm() + b.norm() + 1e-300);
            (a - b.conj()).norm() <= tol && a.im != 0.0
        }
    };
    let mean_p = |pair: [usize; 2]| 0.5 * (roots[pair[0]].1 + roots[pair[1]].1);
    let mean_mag = |pair: [usize; 2]| 0.5 * (roots[pair[0]].0.norm() + roots[pair[1]].0.norm());
    let mut candidates: Vec<(f64, f64, [usize; 2], [usize; 2])> = SPLITS
        .iter()
        .filter(|(p, s)| admissible(*p) && admissible(*s))
        .map(|&(p, s)| (mean_p(p) - mean_p(s), mean_mag(p), p, s))
        .collect();
    if candidates.is_empty() {
        return Err(FlightError::UnpairableEigenvalues {
            roots: format!("{:?}", roots.map(|r| r.0)),
        });
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let best_score = candidates[0].0;
    // Among splits scoring near the best, prefer the lowest-frequency phugoid.
    let chosen = *candidates
        .iter()
        .filter(|c| best_score - c.0 < AMBIGUITY_MARGIN)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the best candidate passes its own filter");
    let runner_up = candidates
        .iter()
        .filter(|c| c.2 != chosen.2)
        .map(|c| c.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let margin = if runner_up.is_finite() {
        chosen.0 - runner_up
    } else {
        2.0
    };
    Ok(LongitudinalModes {
        phugoid: ModePair::new(roots[chosen.2[0]], roots[chosen.2[1]]),
        short_period: ModePair::new(roots[chosen.3[0]], roots[chosen.3[1]]),
        identification_margin: margin,
    })
}
