//! Global finite-element matrices of the clamped blade.
//!
//! Global degrees of freedom: the root node is clamped and carries none. Element e
//! (0-based, from r_e to r_{e+1}) contributes the block
//! `6e + [φ_mid, v, v', w, w', φ]` (its midpoint twist, then its outboard node), so
//! a mesh of N elements has 6N unknowns.

use super::element::{ELEMENT_DOFS, element_matrices_pitched};
use super::error::BladeError;
use super::section::BladeProperties;
use super::tension::CentrifugalTension;
use nalgebra::DMatrix;

/// The degrees of freedom of one node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeDof {
    V = 0,
    DV = 1,
    W = 2,
    DW = 3,
    Phi = 4,
}

/// Global index of a nodal degree of freedom (None at the clamped root, node 0).
pub fn node_dof(node: usize, dof: NodeDof) -> Option<usize> {
    (node > 0).then(|| 6 * (node - 1) + 1 + dof as usize)
}

/// Global index of the midpoint twist of element e.
pub fn mid_dof(element: usize) -> usize {
    6 * element
}

/// Assembled mass and stiffness matrices of a blade, nondimensional (mass by m0 R,
/// stiffness by m0 Ω_ref² R³). The total stiffness at rotation factor
/// ρ = Ω/Ω_ref is `flap + lag + torsion + ρ² centrifugal`.
#[derive(Debug, Clone)]
pub struct BeamModel {
    /// Node positions r/R, uniform from 0 to 1.
    pub nodes: Vec<f64>,
    /// Consistent mass matrix.
    pub mass: DMatrix<f64>,
    /// Flap bending stiffness (EI_flap).
    pub flap: DMatrix<f64>,
    /// Lag bending stiffness (EI_lag).
    pub lag: DMatrix<f64>,
    /// Torsional stiffness (GJ).
    pub torsion: DMatrix<f64>,
    /// Centrifugal stiffness per (Ω/Ω_ref)²: tension, lag softening, propeller
    /// moment, x_I flap–torsion coupling (see `element.rs`).
    pub centrifugal: DMatrix<f64>,
}

/// Checks that a property distribution describes a blade.
pub fn validate(props: &BladeProperties) -> Result<(), BladeError> {
    let bad = |reason: String| Err(BladeError::InvalidProperties { reason });
    let s = &props.stations;
    if s.len() < 2 || s.len() != props.sections.len() {
        return bad(format!(
            "need at least two stations and one section per station (got {} stations, {} sections)",
            s.len(),
            props.sections.len()
        ));
    }
    if s[0] != 0.0 || s[s.len() - 1] != 1.0 {
        return bad("stations must run from r/R = 0 to 1".into());
    }
    if s.iter().any(|x| !x.is_finite()) || s.windows(2).any(|w| w[1] <= w[0]) {
        return bad("stations must be strictly increasing".into());
    }
    for (r, x) in s.iter().zip(&props.sections) {
        let vals = [
            x.mass, x.ei_flap, x.ei_lag, x.gj, x.x_i, x.x_a, x.k_m1, x.k_m2,
        ];
        if vals.iter().any(|v| !v.is_finite()) {
            return bad(format!("non-finite section property at r/R = {r}"));
        }
        if x.mass <= 0.0 {
            return bad(format!("mass must be positive (r/R = {r})"));
        }
        if x.ei_flap < 0.0 || x.ei_lag < 0.0 || x.gj < 0.0 || x.k_m1 < 0.0 || x.k_m2 < 0.0 {
            return bad(format!(
                "stiffnesses and radii of gyration must be ≥ 0 (r/R = {r})"
            ));
        }
    }
    Ok(())
}

impl BeamModel {
    /// Assembles a uniform mesh of `n_elements` elements.
    pub fn assemble(props: &BladeProperties, n_elements: usize) -> Result<Self, BladeError> {
        Self::assemble_pitched(props, n_elements, 0.0)
    }

    /// Assembles the blade with its section principal axes turned by the uniform
    /// pitch θ (rad): `flap` and `lag` are then the EI_flap and EI_lag energies of
    /// the curvatures in the principal axes (coupling v and w), the mass carries
    /// the turned rotary inertia and x_I coupling, the centrifugal matrix is the
    /// zero-pitch one (see [`element_matrices_pitched`]). θ = 0 is [`Self::assemble`].
    pub fn assemble_pitched(
        props: &BladeProperties,
        n_elements: usize,
        pitch: f64,
    ) -> Result<Self, BladeError> {
        validate(props)?;
        if !pitch.is_finite() {
            return Err(BladeError::InvalidOptions {
                reason: "pitch must be finite".into(),
            });
        }
        if n_elements == 0 || n_elements > 200 {
            return Err(BladeError::InvalidOptions {
                reason: format!("n_elements must be in 1..=200 (got {n_elements})"),
            });
        }
        let nodes: Vec<f64> = (0..=n_elements)
            .map(|i| i as f64 / n_elements as f64)
            .collect();
        let n = 6 * n_elements;
        let tension = CentrifugalTension::new(props);
        let mut model = Self {
            nodes,
            mass: DMatrix::zeros(n, n),
            flap: DMatrix::zeros(n, n),
            lag: DMatrix::zeros(n, n),
            torsion: DMatrix::zeros(n, n),
            centrifugal: DMatrix::zeros(n, n),
        };
        for e in 0..n_elements {
            let em = element_matrices_pitched(
                props,
                &tension,
                model.nodes[e],
                model.nodes[e + 1],
                pitch,
            );
            let map = Self::element_map(e);
            for (global, local) in [
                (&mut model.mass, &em.mass),
                (&mut model.flap, &em.flap),
                (&mut model.lag, &em.lag),
                (&mut model.torsion, &em.torsion),
                (&mut model.centrifugal, &em.centrifugal),
            ] {
                for i in 0..ELEMENT_DOFS {
                    let Some(gi) = map[i] else { continue };
                    for j in 0..ELEMENT_DOFS {
                        if let Some(gj) = map[j] {
                            global[(gi, gj)] += local[(i, j)];
                        }
                    }
                }
            }
        }
        Ok(model)
    }

    /// Global index of each element degree of freedom (None where clamped).
    fn element_map(e: usize) -> [Option<usize>; ELEMENT_DOFS] {
        let a = |d| node_dof(e, d);
        let b = |d| node_dof(e + 1, d);
        use NodeDof::*;
        [
            a(V),
            a(DV),
            a(W),
            a(DW),
            a(Phi),
            Some(mid_dof(e)),
            b(V),
            b(DV),
            b(W),
            b(DW),
            b(Phi),
        ]
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.nodes.len() - 1
    }

    /// Number of unknowns (6 per element).
    pub fn n_dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// Elastic stiffness (bending and torsion strain energy only).
    pub fn elastic_stiffness(&self) -> DMatrix<f64> {
        &self.flap + &self.lag + &self.torsion
    }

    /// Total stiffness at rotation factor Ω/Ω_ref.
    pub fn stiffness(&self, rotation: f64) -> DMatrix<f64> {
        self.elastic_stiffness() + &self.centrifugal * (rotation * rotation)
    }

    /// Which field each global unknown belongs to: 0 = lag v, 1 = flap w, 2 = twist φ.
    pub fn field_of(dof: usize) -> usize {
        match dof % 6 {
            0 | 5 => 2,
            1 | 2 => 0,
            _ => 1,
        }
    }
}
