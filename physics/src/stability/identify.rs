//! Which Floquet multiplier belongs to which blade mode.
//!
//! The state is x = (Δq, Δq̇) in the modal coordinates of the basis. The share
//! of basis mode k in a Floquet mode is its participation factor (Pérez-Arriaga,
//! Verghese & Schweppe 1982): with right and left eigenvectors r, l of Φ,
//! p_k = |l_k r_k| + |l_{N+k} r_{N+k}|, normalized to sum 1. It is the relative
//! sensitivity of the multiplier to the diagonal entries of coordinate k, and it
//! does not depend on how the coordinates are scaled. That matters here: a
//! mass-normalized torsion coordinate is ~70 rad of twist per unit, and the flap
//! motion that a torsion oscillation drives through the lift carries far more
//! energy than the torsion itself, so an energy share would call the torsion
//! mode "flap"; the flap coordinates barely feed back on the torsion, so their
//! participation factors in it are small.
//!
//! A complex conjugate pair of multipliers is one oscillatory Floquet mode and
//! goes to one basis mode as a unit; a real multiplier counts half (two real ones
//! make a mode whose frequency is locked at an integer or half-integer per rev).
//! Units are assigned greedily in order of decreasing participation, each basis
//! mode taking two halves; along a sweep, by continuity of the multipliers
//! instead (see [`assign`]).

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

use super::error::StabilityError;
use super::floquet::Multiplier;
use crate::blade::ModeKind;

/// What the analysis knows of a basis mode before it starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModeReference {
    pub kind: ModeKind,
    /// 1 = first mode of its kind.
    pub ordinal: u32,
    /// The rotating natural frequency ν (`damped` false), or the mode's Floquet
    /// frequency at the previous point of a sweep (`damped` true). The branch of
    /// the Floquet frequency is resolved against the averaged system Ā (see
    /// [`super::floquet`]); this is the fallback if Ā's eigenvectors fail.
    pub frequency_per_rev: f64,
    /// Whether `frequency_per_rev` already includes the effect of damping. If not,
    /// the branch is resolved against √(ν² − ζ²), the damped frequency of an
    /// oscillator with natural frequency ν and decay rate ζ: against ν itself a
    /// heavily damped mode (flap, ζ ≈ −γ/16) is ambiguous, as ν ± f are about
    /// equally near ν when ν is close to an integer.
    pub damped: bool,
    /// The mode's exponent (ζ, ω per rev) at the previous point of a sweep. When
    /// every mode has one, the multipliers are assigned by continuity instead of
    /// by participation (see [`assign`]).
    #[serde(default)]
    pub previous: Option<[f64; 2]>,
}

impl ModeReference {
    /// The frequency to resolve an exponent with real part `zeta` against.
    pub fn target(&self, zeta: f64) -> f64 {
        let f = self.frequency_per_rev.abs();
        if self.damped {
            f
        } else {
            (f * f - zeta * zeta).max(0.0).sqrt()
        }
    }
}

/// The multipliers that make up one basis mode's Floquet mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// Indices into the multiplier list (two: a conjugate pair or two real ones).
    pub multipliers: Vec<usize>,
    /// Participation of the basis mode in the first of them (0..1).
    pub participation: f64,
}

/// Participation factors of each basis mode in the Floquet mode with right and
/// left eigenvectors `right`, `left` (sums to 1).
pub fn participation(right: &[Complex<f64>], left: &[Complex<f64>], n: usize) -> Vec<f64> {
    let e: Vec<f64> = (0..n)
        .map(|k| (left[k] * right[k]).norm() + (left[n + k] * right[n + k]).norm())
        .collect();
    let total: f64 = e.iter().sum();
    e.iter()
        .map(|x| if total > 0.0 { x / total } else { 0.0 })
        .collect()
}

/// Groups the 2N multipliers into units (conjugate pairs, real singles) and
/// assigns them to the N basis modes; entry k of the result is mode k's.
///
/// Without previous exponents, by participation factor. With them (a sweep),
/// by continuity: the distance in the complex plane from a unit's multipliers
/// to the mode's previous multiplier exp(2π(ζ + iω)), smallest first. The
/// multipliers move continuously with the flight condition and carry no branch
/// ambiguity, while participation is least reliable exactly where labels matter,
/// for two modes strongly mixed by the aerodynamics (shares near one half).
pub fn assign(
    multipliers: &[Multiplier],
    references: &[ModeReference],
) -> Result<Vec<Assignment>, StabilityError> {
    let n = references.len();
    if multipliers.len() != 2 * n {
        return Err(StabilityError::InvalidInput(format!(
            "{} multipliers for {n} modes",
            multipliers.len()
        )));
    }
    let units = units(multipliers);
    let shares: Vec<Vec<f64>> = units
        .iter()
        .map(|u| {
            let m = &multipliers[u[0]];
            participation(m.vector.as_slice(), m.left.as_slice(), n)
        })
        .collect();
    let previous: Option<Vec<Complex<f64>>> = references
        .iter()
        .map(|r| {
            r.previous.map(|[zeta, omega]| {
                (Complex::new(zeta, omega) * (2.0 * std::f64::consts::PI)).exp()
            })
        })
        .collect();
    let scores: Vec<Vec<f64>> = match &previous {
        None => shares.clone(),
        Some(prev) => units
            .iter()
            .map(|u| {
                prev.iter()
                    .map(|p| {
                        -u.iter()
                            .map(|&i| (multipliers[i].value - p).norm())
                            .fold(f64::INFINITY, f64::min)
                    })
                    .collect()
            })
            .collect(),
    };
    let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
    for (u, s) in scores.iter().enumerate() {
        for (k, &p) in s.iter().enumerate() {
            candidates.push((p, u, k));
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut capacity = vec![2usize; n];
    let mut owner: Vec<Option<usize>> = vec![None; units.len()];
    for &(_, u, k) in &candidates {
        if owner[u].is_none() && capacity[k] >= units[u].len() {
            owner[u] = Some(k);
            capacity[k] -= units[u].len();
        }
    }
    // A pair left over when two modes each hold one real multiplier: give it to
    // the better scoring one (that mode then reports its least stable exponent
    // among three).
    for u in 0..units.len() {
        if owner[u].is_some() {
            continue;
        }
        let best = |open: bool| {
            (0..n)
                .filter(|&k| !open || capacity[k] > 0)
                .max_by(|&a, &b| scores[u][a].total_cmp(&scores[u][b]))
        };
        if let Some(k) = best(true).or_else(|| best(false)) {
            owner[u] = Some(k);
            capacity[k] = capacity[k].saturating_sub(units[u].len());
        }
    }
    let mut out: Vec<Assignment> = (0..n)
        .map(|_| Assignment {
            multipliers: Vec::new(),
            participation: 0.0,
        })
        .collect();
    for (u, o) in owner.iter().enumerate() {
        let Some(k) = *o else {
            return Err(StabilityError::InvalidInput(
                "mode identification left a multiplier unassigned".into(),
            ));
        };
        if out[k].multipliers.is_empty() {
            out[k].participation = shares[u][k];
        }
        out[k].multipliers.extend_from_slice(&units[u]);
    }
    if let Some(k) = out.iter().position(|a| a.multipliers.is_empty()) {
        return Err(StabilityError::InvalidInput(format!(
            "mode identification found no multiplier for basis mode {}",
            k + 1
        )));
    }
    Ok(out)
}

/// Conjugate pairs (upper member first) and real singles.
fn units(multipliers: &[Multiplier]) -> Vec<Vec<usize>> {
    let is_real = |z: Complex<f64>| z.im.abs() <= 1e-13 * z.norm().max(1e-300);
    let mut used = vec![false; multipliers.len()];
    let mut out = Vec::new();
    for i in 0..multipliers.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let z = multipliers[i].value;
        if is_real(z) {
            out.push(vec![i]);
            continue;
        }
        let partner = (0..multipliers.len())
            .filter(|&j| !used[j])
            .min_by(|&a, &b| {
                let da = (multipliers[a].value - z.conj()).norm();
                let db = (multipliers[b].value - z.conj()).norm();
                da.total_cmp(&db)
            });
        match partner {
            Some(j) => {
                used[j] = true;
                out.push(if z.im > 0.0 { vec![i, j] } else { vec![j, i] });
            }
            None => out.push(vec![i]),
        }
    }
    out
}
