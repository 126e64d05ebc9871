//! The modal basis: coupled rotating normal modes as functions of span.
//!
//! This is the interface between the structural model (which computes the modes)
//! and the rotor loads (which evaluate the deformed blade at quadrature points).
//! Each mode is stored on the finite-element node grid in the element's own
//! interpolation: cubic Hermite for lag v and flap w (value and slope at the
//! nodes), quadratic Lagrange for the elastic twist φ (values at the nodes and at
//! each element's midpoint).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Dominant motion of a mode, from its modal energy shares: the wire type, so
/// that the diagnostics' readers (`rotor_api::diagnostics`) name modes as the
/// physics does.
pub use rotor_api::diagnostics::ModeKind;

/// One mode shape evaluated at a spanwise station (lengths by R).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShapeAt {
    /// Lead-lag displacement v (in plane, positive toward the leading edge, i.e. in
    /// the direction of rotation: Hodges–Dowell) and its first two derivatives in r.
    pub v: f64,
    pub dv: f64,
    pub d2v: f64,
    /// Flap displacement w (positive up) and its first two derivatives in r.
    pub w: f64,
    pub dw: f64,
    pub d2w: f64,
    /// Elastic twist φ (rad, positive nose up) and its derivative in r.
    pub phi: f64,
    pub dphi: f64,
}

/// One mode's nodal values on the node grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeShape {
    /// v at each node.
    pub v: Vec<f64>,
    /// dv/dr at each node.
    pub dv: Vec<f64>,
    /// w at each node.
    pub w: Vec<f64>,
    /// dw/dr at each node.
    pub dw: Vec<f64>,
    /// φ at each node.
    pub phi: Vec<f64>,
    /// φ at each element's midpoint (one fewer than the nodes).
    pub phi_mid: Vec<f64>,
}

/// Coupled rotating normal modes, mass-normalized (generalized mass 1 in units of
/// m0·R), sorted by frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModalBasis {
    /// Node positions r/R, from 0 (root, clamped) to 1 (tip).
    pub nodes: Vec<f64>,
    /// Natural frequency of each mode, per rev (ω/Ω).
    pub frequency_per_rev: Vec<f64>,
    /// Dominant motion and its ordinal (1 = first of that kind) per mode.
    pub labels: Vec<(ModeKind, u32)>,
    /// Mode shapes.
    pub shapes: Vec<ModeShape>,
    /// Modal elastic stiffness Φᵀ K_el Φ from the strain energy of bending (EI) and
    /// torsion (GJ) alone, nondimensional (m0 Ω² R³). Centrifugal stiffening, the
    /// lag softening and the propeller moment are *not* in it: in the implicit
    /// formulation they come out of the inertial loads on the deformed blade.
    pub elastic_stiffness: DMatrix<f64>,
}

impl ModalBasis {
    /// Number of modes in the basis.
    pub fn n_modes(&self) -> usize {
        self.shapes.len()
    }

    /// The basis reduced to its first mode of `kind` (None if it has none): the
    /// one-degree-of-freedom models of the closed-form checks.
    pub fn single_mode(&self, kind: ModeKind) -> Option<ModalBasis> {
        let k = self.labels.iter().position(|l| l.0 == kind)?;
        Some(ModalBasis {
            nodes: self.nodes.clone(),
            frequency_per_rev: vec![self.frequency_per_rev[k]],
            labels: vec![self.labels[k]],
            shapes: vec![self.shapes[k].clone()],
            elastic_stiffness: DMatrix::from_element(1, 1, self.elastic_stiffness[(k, k)]),
        })
    }

    /// Mode `k` and its derivatives at span station r (by R, clamped to [0, 1]).
    pub fn shape(&self, k: usize, r: f64) -> ShapeAt {
        let n = &self.nodes;
        let r = r.clamp(n[0], n[n.len() - 1]);
        let e = n.partition_point(|&x| x <= r).clamp(1, n.len() - 1) - 1;
        let (r0, r1) = (n[e], n[e + 1]);
        let h = r1 - r0;
        let xi = (r - r0) / h;
        let m = &self.shapes[k];
        let (v, dv, d2v) = hermite(m.v[e], m.dv[e], m.v[e + 1], m.dv[e + 1], h, xi);
        let (w, dw, d2w) = hermite(m.w[e], m.dw[e], m.w[e + 1], m.dw[e + 1], h, xi);
        let (phi, dphi) = quadratic(m.phi[e], m.phi_mid[e], m.phi[e + 1], h, xi);
        ShapeAt {
            v,
            dv,
            d2v,
            w,
            dw,
            d2w,
            phi,
            dphi,
        }
    }
}

/// Cubic Hermite interpolation on an element of length h at ξ ∈ [0, 1]: value,
/// first and second derivative with respect to r.
pub fn hermite(u0: f64, s0: f64, u1: f64, s1: f64, h: f64, xi: f64) -> (f64, f64, f64) {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    let n1 = 1.0 - 3.0 * x2 + 2.0 * x3;
    let n2 = h * (xi - 2.0 * x2 + x3);
    let n3 = 3.0 * x2 - 2.0 * x3;
    let n4 = h * (-x2 + x3);
    let d1 = (-6.0 * xi + 6.0 * x2) / h;
    let d2 = 1.0 - 4.0 * xi + 3.0 * x2;
    let d3 = (6.0 * xi - 6.0 * x2) / h;
    let d4 = -2.0 * xi + 3.0 * x2;
    let dd1 = (-6.0 + 12.0 * xi) / (h * h);
    let dd2 = (-4.0 + 6.0 * xi) / h;
    let dd3 = (6.0 - 12.0 * xi) / (h * h);
    let dd4 = (-2.0 + 6.0 * xi) / h;
    (
        n1 * u0 + n2 * s0 + n3 * u1 + n4 * s1,
        d1 * u0 + d2 * s0 + d3 * u1 + d4 * s1,
        dd1 * u0 + dd2 * s0 + dd3 * u1 + dd4 * s1,
    )
}

/// Quadratic Lagrange interpolation through ξ = 0, ½, 1 on an element of length h:
/// value and derivative with respect to r.
pub fn quadratic(p0: f64, pm: f64, p1: f64, h: f64, xi: f64) -> (f64, f64) {
    let l0 = (1.0 - xi) * (1.0 - 2.0 * xi);
    let lm = 4.0 * xi * (1.0 - xi);
    let l1 = xi * (2.0 * xi - 1.0);
    let d0 = (4.0 * xi - 3.0) / h;
    let dm = (4.0 - 8.0 * xi) / h;
    let d1 = (4.0 * xi - 1.0) / h;
    (l0 * p0 + lm * pm + l1 * p1, d0 * p0 + dm * pm + d1 * p1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_a_cubic_and_its_derivatives() {
        let f = |r: f64| 2.0 - r + 0.5 * r * r - 3.0 * r * r * r;
        let df = |r: f64| -1.0 + r - 9.0 * r * r;
        let d2f = |r: f64| 1.0 - 18.0 * r;
        let (a, b) = (0.3, 0.7);
        for &xi in &[0.0, 0.2, 0.5, 0.9, 1.0] {
            let r = a + xi * (b - a);
            let (u, du, ddu) = hermite(f(a), df(a), f(b), df(b), b - a, xi);
            assert!((u - f(r)).abs() < 1e-13);
            assert!((du - df(r)).abs() < 1e-12);
            assert!((ddu - d2f(r)).abs() < 1e-11);
        }
    }

    #[test]
    fn quadratic_reproduces_a_parabola() {
        let f = |r: f64| 1.0 + 2.0 * r - 4.0 * r * r;
        let df = |r: f64| 2.0 - 8.0 * r;
        let (a, b) = (0.1, 0.4);
        for &xi in &[0.0, 0.3, 0.5, 1.0] {
            let r = a + xi * (b - a);
            let (p, dp) = quadratic(f(a), f(0.5 * (a + b)), f(b), b - a, xi);
            assert!((p - f(r)).abs() < 1e-13);
            assert!((dp - df(r)).abs() < 1e-12);
        }
    }
}
