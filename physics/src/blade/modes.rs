//! Coupled rotating natural modes of the blade and the modal basis built on them.

use super::assembly::{BeamModel, NodeDof, mid_dof, node_dof};
use super::basis::{ModalBasis, ModeKind, ModeShape};
use super::error::BladeError;
use super::section::BladeProperties;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// Default number of elements. The convergence tests (`tests::convergence`)
/// measure h⁴ convergence; with 10 elements the uniform blade's first flap and
/// first torsion frequencies are within 1e-6 of exact, the second flap within
/// 3.3e-5 and the third flap within 2.5e-4 (0.002/rev at 7.5/rev).
pub const DEFAULT_ELEMENTS: usize = 10;

/// Default number of modes kept in the basis (the paper uses six).
pub const DEFAULT_MODES: usize = 6;

/// Mesh and solver options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModesOptions {
    /// Number of equal beam elements.
    pub n_elements: usize,
    /// Number of modes kept (lowest first).
    pub n_modes: usize,
    /// Rotation factor Ω/Ω_ref scaling every centrifugal term: 1 = rotating at the
    /// reference speed, 0 = non-rotating. Frequencies are per Ω_ref either way.
    pub rotation: f64,
}

impl Default for ModesOptions {
    fn default() -> Self {
        Self {
            n_elements: DEFAULT_ELEMENTS,
            n_modes: DEFAULT_MODES,
            rotation: 1.0,
        }
    }
}

/// Share of a mode's kinetic energy (at unit modal velocity) carried by each
/// motion. The shares are the diagonal blocks x_fᵀ M_ff x_f of the mass matrix
/// (f = lag v, flap w, twist φ, rotary inertia included), divided by their sum;
/// the x_I cross term M_wφ is left out of both. Kinetic rather than strain energy
/// because the kinetic blocks are positive for every blade, while the centrifugal
/// softening makes the lag stiffness block indefinite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergyShares {
    pub flap: f64,
    pub lag: f64,
    pub torsion: f64,
}

impl EnergyShares {
    /// The dominant motion (largest share; ties go flap, lag, torsion).
    pub fn dominant(&self) -> ModeKind {
        if self.flap >= self.lag && self.flap >= self.torsion {
            ModeKind::Flap
        } else if self.lag >= self.torsion {
            ModeKind::Lag
        } else {
            ModeKind::Torsion
        }
    }
}

/// The solved modes: the modal basis plus what the report needs.
#[derive(Debug, Clone, PartialEq)]
pub struct RotatingModes {
    /// The kept modes as a modal basis (elastic_stiffness = Φᵀ K_el Φ).
    pub basis: ModalBasis,
    /// Energy shares of each kept mode.
    pub energy: Vec<EnergyShares>,
    /// Options the modes were computed with.
    pub options: ModesOptions,
}

/// All eigenpairs of one model, sorted by frequency.
pub(crate) struct Spectrum {
    /// Squared frequencies (per Ω_ref²), ascending.
    pub eigenvalues: Vec<f64>,
    /// Mass-normalized eigenvectors (columns), same order.
    pub vectors: DMatrix<f64>,
    /// Energy shares of the lowest modes (as many as were asked for).
    pub energy: Vec<EnergyShares>,
    /// Labels of the same modes.
    pub labels: Vec<(ModeKind, u32)>,
}

/// Eigenpairs of one symmetric-definite block K x = λ M x: M = L Lᵀ, eigen of
/// L⁻¹ K L⁻ᵀ, x = L⁻ᵀ y, so that xᵀ M x = 1.
fn block_eigen(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>), BladeError> {
    let chol = mass
        .clone()
        .cholesky()
        .ok_or(BladeError::MassNotPositiveDefinite)?;
    let l = chol.l();
    let x = l
        .solve_lower_triangular(stiffness)
        .ok_or(BladeError::MassNotPositiveDefinite)?;
    let mut a = l
        .solve_lower_triangular(&x.transpose())
        .ok_or(BladeError::MassNotPositiveDefinite)?;
    a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let vectors = l
        .transpose()
        .solve_upper_triangular(&eig.eigenvectors)
        .ok_or(BladeError::MassNotPositiveDefinite)?;
    Ok((eig.eigenvalues.iter().copied().collect(), vectors))
}

/// All eigenpairs of the model, sorted by frequency; energy shares and labels of
/// the lowest `n_labelled`.
///
/// Fields (lag v, flap w, twist φ) that share no mass or stiffness entry are
/// solved apart: lag is always alone at zero pitch, and flap and twist separate
/// when x_I = 0. The eigenpairs are those of the whole problem at a fraction of
/// the cost (the eigen solve is cubic in size); any coupling entry, however small,
/// keeps its fields together.
pub(crate) fn spectrum(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    n_labelled: usize,
) -> Result<Spectrum, BladeError> {
    let n = mass.nrows();
    let field: Vec<usize> = (0..n).map(BeamModel::field_of).collect();
    // Fields (lag, flap, twist) that share a nonzero mass or stiffness entry.
    let mut group = [0usize, 1, 2];
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (group[field[i]], group[field[j]]);
            if a != b && (mass[(i, j)] != 0.0 || stiffness[(i, j)] != 0.0) {
                let (keep, gone) = (a.min(b), a.max(b));
                group
                    .iter_mut()
                    .filter(|g| **g == gone)
                    .for_each(|g| *g = keep);
            }
        }
    }
    let mut pairs: Vec<(f64, DVector<f64>)> = Vec::with_capacity(n);
    for g in 0..3 {
        let idx: Vec<usize> = (0..n).filter(|&i| group[field[i]] == g).collect();
        if idx.is_empty() {
            continue;
        }
        let sub =
            |a: &DMatrix<f64>| DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
        let (vals, vecs) = block_eigen(&sub(mass), &sub(stiffness))?;
        for (val, col) in vals.into_iter().zip(vecs.column_iter()) {
            let mut x = DVector::zeros(n);
            for (k, &i) in idx.iter().enumerate() {
                x[i] = col[k];
            }
            pairs.push((val, x));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let eigenvalues: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let vectors = DMatrix::from_columns(&pairs.into_iter().map(|p| p.1).collect::<Vec<_>>());
    let energy: Vec<EnergyShares> = (0..n_labelled.min(n))
        .map(|k| energy_shares(mass, &vectors.column(k).into_owned()))
        .collect();
    let mut counts = [0u32; 3];
    let labels = energy
        .iter()
        .map(|e| {
            let kind = e.dominant();
            let c = &mut counts[kind as usize];
            *c += 1;
            (kind, *c)
        })
        .collect();
    Ok(Spectrum {
        eigenvalues,
        vectors,
        energy,
        labels,
    })
}

fn energy_shares(mass: &DMatrix<f64>, x: &DVector<f64>) -> EnergyShares {
    let mut e = [0.0; 3];
    let n = x.len();
    for i in 0..n {
        let fi = BeamModel::field_of(i);
        for j in 0..n {
            if BeamModel::field_of(j) == fi {
                e[fi] += x[i] * mass[(i, j)] * x[j];
            }
        }
    }
    let total = e[0] + e[1] + e[2];
    EnergyShares {
        lag: e[0] / total,
        flap: e[1] / total,
        torsion: e[2] / total,
    }
}

/// Sign that makes the tip value of a mode's dominant motion positive, so the
/// output is deterministic.
fn sign_convention(n_elements: usize, x: &DVector<f64>, kind: ModeKind) -> f64 {
    let d = match kind {
        ModeKind::Lag => NodeDof::V,
        ModeKind::Flap => NodeDof::W,
        ModeKind::Torsion => NodeDof::Phi,
    };
    match node_dof(n_elements, d) {
        Some(i) if x[i] < 0.0 => -1.0,
        _ => 1.0,
    }
}

/// Nodal mode shape from a global eigenvector.
pub(crate) fn mode_shape(n_elements: usize, x: &DVector<f64>) -> ModeShape {
    let get = |node, d| node_dof(node, d).map_or(0.0, |i| x[i]);
    let nodal = |d| (0..=n_elements).map(|i| get(i, d)).collect::<Vec<f64>>();
    ModeShape {
        v: nodal(NodeDof::V),
        dv: nodal(NodeDof::DV),
        w: nodal(NodeDof::W),
        dw: nodal(NodeDof::DW),
        phi: nodal(NodeDof::Phi),
        phi_mid: (0..n_elements).map(|e| x[mid_dof(e)]).collect(),
    }
}

/// Coupled rotating natural modes of a blade: assembles the beam model and keeps
/// the lowest `options.n_modes` modes. Errors if a kept mode has ω² < 0.
pub fn rotating_modes(
    props: &BladeProperties,
    options: &ModesOptions,
) -> Result<RotatingModes, BladeError> {
    let model = BeamModel::assemble(props, options.n_elements)?;
    modes_of_model(&model, options)
}

/// Same as [`rotating_modes`] on an already assembled model (options.n_elements
/// is taken from the model).
pub fn modes_of_model(
    model: &BeamModel,
    options: &ModesOptions,
) -> Result<RotatingModes, BladeError> {
    if !options.rotation.is_finite() {
        return Err(BladeError::InvalidOptions {
            reason: "rotation must be finite".into(),
        });
    }
    let n_modes = options.n_modes;
    if n_modes == 0 || n_modes > model.n_dofs() {
        return Err(BladeError::InvalidOptions {
            reason: format!("n_modes must be in 1..={} (got {n_modes})", model.n_dofs()),
        });
    }
    let spec = spectrum(&model.mass, &model.stiffness(options.rotation), n_modes)?;
    if let Some(k) = (0..n_modes).find(|&k| spec.eigenvalues[k] < 0.0) {
        return Err(BladeError::NegativeEigenvalue {
            mode: k,
            eigenvalue: spec.eigenvalues[k],
        });
    }
    let ne = model.n_elements();
    let mut phi = DMatrix::zeros(model.n_dofs(), n_modes);
    let mut shapes = Vec::with_capacity(n_modes);
    for k in 0..n_modes {
        let mut x = spec.vectors.column(k).into_owned();
        x *= sign_convention(ne, &x, spec.labels[k].0);
        shapes.push(mode_shape(ne, &x));
        phi.set_column(k, &x);
    }
    let elastic_stiffness = phi.transpose() * model.elastic_stiffness() * &phi;
    Ok(RotatingModes {
        basis: ModalBasis {
            nodes: model.nodes.clone(),
            frequency_per_rev: spec.eigenvalues[..n_modes]
                .iter()
                .map(|l| l.sqrt())
                .collect(),
            labels: spec.labels[..n_modes].to_vec(),
            shapes,
            elastic_stiffness,
        },
        energy: spec.energy[..n_modes].to_vec(),
        options: ModesOptions {
            n_elements: ne,
            ..*options
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blade::baseline_blade;
    use crate::fixtures::{CHORD, SOFT_LAG, tuned_baseline_blade};

    fn coupled_blade() -> BladeProperties {
        let mut b = tuned_baseline_blade(CHORD, SOFT_LAG, &ModesOptions::default());
        for s in &mut b.sections {
            s.x_i = 0.2 * CHORD;
        }
        b
    }

    /// Global vector of a mode from its nodal shape (inverse of `mode_shape`).
    fn global(shape: &ModeShape, n: usize) -> DVector<f64> {
        let mut x = DVector::zeros(6 * (shape.v.len() - 1));
        for node in 1..shape.v.len() {
            for (d, vals) in [
                (NodeDof::V, &shape.v),
                (NodeDof::DV, &shape.dv),
                (NodeDof::W, &shape.w),
                (NodeDof::DW, &shape.dw),
                (NodeDof::Phi, &shape.phi),
            ] {
                x[node_dof(node, d).unwrap()] = vals[node];
            }
        }
        for (e, p) in shape.phi_mid.iter().enumerate() {
            x[mid_dof(e)] = *p;
        }
        assert_eq!(x.len(), n);
        x
    }

    #[test]
    fn split_blocks_give_the_full_solve() {
        // x_I ≠ 0 (lag apart, flap–twist together) and x_I = 0 (three blocks).
        for blade in [coupled_blade(), baseline_blade(0.055)] {
            let model = BeamModel::assemble(&blade, DEFAULT_ELEMENTS).unwrap();
            let k = model.stiffness(1.0);
            let split = spectrum(&model.mass, &k, model.n_dofs()).unwrap();
            let (mut full, _) = block_eigen(&model.mass, &k).unwrap();
            full.sort_by(f64::total_cmp);
            for (a, b) in split.eigenvalues.iter().zip(&full) {
                assert!((a - b).abs() < 1e-9 * b.abs().max(1.0), "{a} vs {b}");
            }
            for (c, x) in split.vectors.column_iter().enumerate() {
                let m = (x.transpose() * &model.mass * x)[(0, 0)];
                assert!((m - 1.0).abs() < 1e-10, "mode {c}: generalized mass {m}");
            }
        }
    }

    #[test]
    fn basis_is_mass_normalized_orthogonal_and_carries_its_elastic_stiffness() {
        let props = coupled_blade();
        let opts = ModesOptions::default();
        let modes = rotating_modes(&props, &opts).unwrap();
        let model = BeamModel::assemble(&props, opts.n_elements).unwrap();
        let b = &modes.basis;
        let phi = DMatrix::from_columns(
            &b.shapes
                .iter()
                .map(|s| global(s, model.n_dofs()))
                .collect::<Vec<_>>(),
        );
        let gm = phi.transpose() * &model.mass * &phi;
        let gk = phi.transpose() * model.stiffness(1.0) * &phi;
        for i in 0..b.n_modes() {
            for j in 0..b.n_modes() {
                let id = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (gm[(i, j)] - id).abs() < 1e-9,
                    "generalized mass ({i},{j}) = {}",
                    gm[(i, j)]
                );
                let w2 = id * b.frequency_per_rev[i].powi(2);
                assert!(
                    (gk[(i, j)] - w2).abs() < 1e-8,
                    "generalized stiffness ({i},{j})"
                );
            }
        }
        let gel = phi.transpose() * model.elastic_stiffness() * &phi;
        assert!((gel - &b.elastic_stiffness).abs().max() < 1e-12);
        // Flap's centrifugal share is positive: its elastic part is below ω².
        let f1 = b
            .labels
            .iter()
            .position(|l| *l == (ModeKind::Flap, 1))
            .unwrap();
        assert!(b.elastic_stiffness[(f1, f1)] < b.frequency_per_rev[f1].powi(2));
        // Sign convention: tip value of the dominant motion positive.
        for (s, l) in b.shapes.iter().zip(&b.labels) {
            let tip = match l.0 {
                ModeKind::Flap => *s.w.last().unwrap(),
                ModeKind::Lag => *s.v.last().unwrap(),
                ModeKind::Torsion => *s.phi.last().unwrap(),
            };
            assert!(tip > 0.0, "{l:?}");
        }
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let mut b = baseline_blade(0.055);
        b.sections[0].mass = -1.0;
        assert!(matches!(
            rotating_modes(&b, &ModesOptions::default()),
            Err(BladeError::InvalidProperties { .. })
        ));
        let mut b = baseline_blade(0.055);
        b.stations = vec![0.0, 0.9];
        assert!(rotating_modes(&b, &ModesOptions::default()).is_err());
        let opts = ModesOptions {
            n_modes: 0,
            ..ModesOptions::default()
        };
        assert!(rotating_modes(&baseline_blade(0.055), &opts).is_err());
        // x_I beyond the radius of gyration: no positive-definite mass.
        let mut b = baseline_blade(0.055);
        for s in &mut b.sections {
            s.x_i = 2.0 * s.k_m2;
        }
        assert_eq!(
            rotating_modes(&b, &ModesOptions::default()),
            Err(BladeError::MassNotPositiveDefinite)
        );
        // A section thicker than it is wide (k_m1 > k_m2) with GJ = 0: the propeller
        // moment turns the blade broadside, a static divergence.
        let mut b = baseline_blade(0.055);
        for s in &mut b.sections {
            s.gj = 0.0;
            s.k_m1 = 2.0 * s.k_m2;
        }
        assert!(matches!(
            rotating_modes(&b, &ModesOptions::default()),
            Err(BladeError::NegativeEigenvalue { .. })
        ));
    }
}
