//! Floquet multipliers Λ (eigenvalues of Φ(2π)), their eigenvectors, and the
//! characteristic exponents λ = ζ + iω with Λ = exp(2πλ) (ζ, ω per rev, i.e. in
//! units of Ω; paper Eq. 5 constrains ζ).
//!
//! ω is determined by Λ only modulo an integer (and the sign of ω by the choice of
//! the conjugate): ω ∈ {±arg Λ/2π + j}. The branch is resolved against the
//! eigenvalues of the period-averaged state matrix Ā = (1/2π)∮A dψ, each matched
//! to a multiplier by the similarity of their eigenvectors ([`averaged_targets`]):
//! in hover A is constant, Φ = exp(2πĀ) has Ā's eigenvectors and the match and
//! the branch are exact; in forward flight Ā is the constant-coefficient
//! approximation, the standard reference for the branch. A reference from the
//! basis's rotating frequencies is not enough: the mode's frequency in the
//! linearized system (pitched structural coupling, aerodynamic stiffness) can
//! differ from it by more than the distance to the nearest half-integer (the
//! baseline's third flap mode: ν = 7.457, exponent 7.535/rev in hover).
//! [`exponent`] (nearest to a given reference) remains the fallback.

use nalgebra::{Complex, DMatrix, DVector, Schur};

use super::error::StabilityError;

/// One Floquet multiplier with its right and left eigenvectors in
/// x = (Δq, Δq̇).
#[derive(Debug, Clone, PartialEq)]
pub struct Multiplier {
    /// Λ, eigenvalue of Φ(2π).
    pub value: Complex<f64>,
    /// Right eigenvector r (Φr = Λr), 2N complex entries, |r| = 1.
    pub vector: DVector<Complex<f64>>,
    /// Left eigenvector l (lᵀΦ = Λlᵀ), |l| = 1.
    pub left: DVector<Complex<f64>>,
}

const QR_ITERATIONS: usize = 10_000;
const INVERSE_ITERATIONS: usize = 8;

/// All 2N multipliers of Φ with their eigenvectors (Schur form for the values,
/// inverse iteration for the vectors).
pub fn multipliers(phi: &DMatrix<f64>) -> Result<Vec<Multiplier>, StabilityError> {
    eigen_pairs(phi)
}

/// Eigenvalues of a real square matrix with right and left eigenvectors.
pub fn eigen_pairs(phi: &DMatrix<f64>) -> Result<Vec<Multiplier>, StabilityError> {
    let dim = phi.nrows();
    let schur = Schur::try_new(phi.clone(), f64::EPSILON, QR_ITERATIONS).ok_or(
        StabilityError::EigenNotConverged {
            size: dim,
            iterations: QR_ITERATIONS,
        },
    )?;
    let values = schur.complex_eigenvalues();
    let phic: DMatrix<Complex<f64>> = phi.map(|x| Complex::new(x, 0.0));
    let phit = phic.transpose();
    let mut out = Vec::with_capacity(dim);
    for &value in values.iter() {
        out.push(Multiplier {
            value,
            vector: eigenvector(&phic, value)?,
            left: eigenvector(&phit, value)?,
        });
    }
    Ok(out)
}

/// Eigenvector of `m` for its eigenvalue `value` by inverse iteration.
fn eigenvector(
    m: &DMatrix<Complex<f64>>,
    value: Complex<f64>,
) -> Result<DVector<Complex<f64>>, StabilityError> {
    let dim = m.nrows();
    let scale = m.norm().max(1.0);
    // A shift a little off Λ keeps (Φ − σI) invertible; convergence is then
    // geometric with ratio |Λ − σ|/|Λ' − σ| for the nearest other multiplier Λ'.
    let sigma = value + Complex::new(1e-10 * scale, 1e-10 * scale);
    let lu = (m - DMatrix::from_diagonal_element(dim, dim, sigma)).lu();
    let mut v = DVector::from_fn(dim, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    v /= Complex::new(v.norm(), 0.0);
    let mut residual = f64::INFINITY;
    for _ in 0..INVERSE_ITERATIONS {
        let Some(w) = lu.solve(&v) else { break };
        let norm = w.norm();
        if !(norm.is_finite() && norm > 0.0) {
            break;
        }
        v = w / Complex::new(norm, 0.0);
        residual = (m * &v - &v * value).norm() / scale;
        if residual < 1e-12 {
            break;
        }
    }
    if residual < 1e-8 {
        Ok(v)
    } else {
        Err(StabilityError::EigenvectorNotConverged {
            re: value.re,
            im: value.im,
            iterations: INVERSE_ITERATIONS,
            residual,
        })
    }
}

/// The characteristic exponent λ = ln(Λ)/2π + i·j (per rev) of multiplier Λ
/// whose imaginary part is nearest the signed frequency `target` (per rev),
/// conjugate included: Im λ has the sign of `target` unless Λ is real.
pub fn exponent_signed(multiplier: Complex<f64>, target: f64) -> Complex<f64> {
    let two_pi = 2.0 * std::f64::consts::PI;
    if multiplier.im == 0.0 {
        return exponent(multiplier, target.abs());
    }
    let zeta = multiplier.norm().ln() / two_pi;
    let base = multiplier.im.atan2(multiplier.re) / two_pi;
    Complex::new(zeta, base + (target - base).round())
}

/// Per multiplier, the signed imaginary part of the eigenvalue of Ā (`mean`)
/// whose right eigenvector is most similar to the multiplier's, one-to-one,
/// greedily by decreasing similarity |v̂ᴴr̂| of the unit eigenvectors. Real
/// multipliers (a frequency locked at an integer or half-integer) have real
/// eigenvectors, equally similar to v and v̄; they take |Im μ|.
pub fn averaged_targets(
    mean: &DMatrix<f64>,
    multipliers: &[Multiplier],
) -> Result<Vec<f64>, StabilityError> {
    let eig = eigen_pairs(mean)?;
    let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
    for (i, m) in multipliers.iter().enumerate() {
        for (j, e) in eig.iter().enumerate() {
            let s = m.vector.dotc(&e.vector).norm() / (m.vector.norm() * e.vector.norm());
            candidates.push((s, i, j));
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut target = vec![None; multipliers.len()];
    let mut taken = vec![false; eig.len()];
    for &(_, i, j) in &candidates {
        if target[i].is_none() && !taken[j] {
            target[i] = Some(eig[j].value.im);
            taken[j] = true;
        }
    }
    Ok(target
        .into_iter()
        .zip(multipliers)
        .map(|(t, m)| {
            let t = t.unwrap_or(0.0);
            if m.value.im == 0.0 { t.abs() } else { t }
        })
        .collect())
}

/// The characteristic exponent λ = ln(Λ)/2π + i·j (per rev) of multiplier Λ,
/// with the branch j and the conjugate chosen so that Im λ ≥ 0 is nearest
/// `reference_frequency` (per rev). A real positive Λ gives an integer frequency,
/// a real negative Λ a half-integer one.
pub fn exponent(multiplier: Complex<f64>, reference_frequency: f64) -> Complex<f64> {
    let two_pi = 2.0 * std::f64::consts::PI;
    let zeta = multiplier.norm().ln() / two_pi;
    // Fractional frequency in [0, ½].
    let f = multiplier.im.atan2(multiplier.re).abs() / two_pi;
    let target = reference_frequency.abs();
    let mut best = f;
    for base in [f, -f] {
        let j = (target - base).round();
        for jj in [j - 1.0, j, j + 1.0] {
            let w = base + jj;
            if w >= 0.0 && (w - target).abs() < (best - target).abs() {
                best = w;
            }
        }
    }
    Complex::new(zeta, best)
}
