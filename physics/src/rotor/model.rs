//! The blade as the rotor loads see it: the modal basis and section properties
//! sampled once at the Gauss points of the spanwise quadrature.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::elastic::{SectionStiffness, strain_stiffness};
use super::params::RotorParams;
use crate::blade::{BladeProperties, ModalBasis, ShapeAt};

/// Gauss–Legendre nodes and weights on [0, 1].
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (x, w): (&[f64], &[f64]) = match n {
        1 => (&[0.0], &[2.0]),
        2 => (
            &[-0.577_350_269_189_625_8, 0.577_350_269_189_625_8],
            &[1.0, 1.0],
        ),
        3 => (
            &[-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4],
            &[
                0.555_555_555_555_555_6,
                0.888_888_888_888_888_8,
                0.555_555_555_555_555_6,
            ],
        ),
        4 => (
            &[
                -0.861_136_311_594_052_6,
                -0.339_981_043_584_856_3,
                0.339_981_043_584_856_3,
                0.861_136_311_594_052_6,
            ],
            &[
                0.347_854_845_137_453_9,
                0.652_145_154_862_546_1,
                0.652_145_154_862_546_1,
                0.347_854_845_137_453_9,
            ],
        ),
        _ => (
            &[
                -0.906_179_845_938_664,
                -0.538_469_310_105_683_1,
                0.0,
                0.538_469_310_105_683_1,
                0.906_179_845_938_664,
            ],
            &[
                0.236_926_885_056_189_1,
                0.478_628_670_499_366_5,
                0.568_888_888_888_888_9,
                0.478_628_670_499_366_5,
                0.236_926_885_056_189_1,
            ],
        ),
    };
    (
        x.iter().map(|t| 0.5 * (t + 1.0)).collect(),
        w.iter().map(|t| 0.5 * t).collect(),
    )
}

/// One spanwise quadrature point with everything the loads need there.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanPoint {
    /// r/R.
    pub r: f64,
    /// Quadrature weight (R).
    pub weight: f64,
    /// m/m0.
    pub mass: f64,
    /// m·x_I (m0 R).
    pub mass_xi: f64,
    /// m·k_m1² (m0 R²).
    pub mass_k1: f64,
    /// m·k_m2² (m0 R²).
    pub mass_k2: f64,
    /// x_A/R.
    pub x_a: f64,
    /// Each mode at r.
    pub shapes: Vec<ShapeAt>,
    /// G_kl(r) = ∫₀ʳ (v_k'v_l' + w_k'w_l') dρ, row-major N×N: the foreshortening
    /// u = −½ qᵀGq.
    pub foreshortening: Vec<f64>,
}

/// The blade, rotor parameters and the sampled quadrature: everything the
/// residual needs that does not change with the state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "ModelSpec", into = "ModelSpec")]
pub struct RotorModel {
    pub basis: ModalBasis,
    pub blade: BladeProperties,
    pub rotor: RotorParams,
    pub gauss_per_element: usize,
    points: Vec<SpanPoint>,
    /// EI_flap, EI_lag, GJ at each point.
    stiffness: Vec<SectionStiffness>,
    /// The part of the basis's elastic stiffness the section EI and GJ do not
    /// explain (see [`elastic`](super::elastic)).
    spring: DMatrix<f64>,
}

/// The serialized form: the sampled quadrature is rebuilt on deserialization.
#[derive(Clone, Serialize, Deserialize)]
struct ModelSpec {
    basis: ModalBasis,
    blade: BladeProperties,
    rotor: RotorParams,
    gauss_per_element: usize,
}

impl From<ModelSpec> for RotorModel {
    fn from(s: ModelSpec) -> Self {
        RotorModel::new(s.basis, s.blade, s.rotor, s.gauss_per_element)
    }
}

impl From<RotorModel> for ModelSpec {
    fn from(m: RotorModel) -> Self {
        ModelSpec {
            basis: m.basis,
            blade: m.blade,
            rotor: m.rotor,
            gauss_per_element: m.gauss_per_element,
        }
    }
}

impl RotorModel {
    /// Samples the basis and the sections at `gauss_per_element` Gauss points per
    /// element of the basis node grid (the mode shapes are piecewise polynomials
    /// on that grid, so per-element quadrature integrates them exactly).
    pub fn new(
        basis: ModalBasis,
        blade: BladeProperties,
        rotor: RotorParams,
        gauss_per_element: usize,
    ) -> Self {
        let mut m = Self {
            basis,
            blade,
            rotor,
            gauss_per_element,
            points: Vec::new(),
            stiffness: Vec::new(),
            spring: DMatrix::zeros(0, 0),
        };
        m.sample();
        m.stiffness = m
            .points
            .iter()
            .map(|p| SectionStiffness::from(&m.blade.at(p.r)))
            .collect();
        m.spring = &m.basis.elastic_stiffness - strain_stiffness(&m, 0.0);
        m
    }

    /// The model of a blade from its section properties: the coupled rotating FE
    /// modes (blade module) as the basis.
    pub fn from_properties(
        blade: BladeProperties,
        rotor: RotorParams,
        modes: &crate::blade::ModesOptions,
        gauss_per_element: usize,
    ) -> Result<Self, crate::blade::BladeError> {
        let m = crate::blade::rotating_modes(&blade, modes)?;
        Ok(Self::new(m.basis, blade, rotor, gauss_per_element))
    }

    fn sample(&mut self) {
        let n = self.basis.n_modes();
        let (xi, wi) = gauss_legendre(self.gauss_per_element.clamp(1, 5));
        let (x3, w3) = gauss_legendre(3);
        let nodes = self.basis.nodes.clone();
        let slope_product = |r: f64, g: &mut [f64], wt: f64| {
            let s: Vec<ShapeAt> = (0..n).map(|k| self.basis.shape(k, r)).collect();
            for k in 0..n {
                for l in 0..n {
                    g[k * n + l] += wt * (s[k].dv * s[l].dv + s[k].dw * s[l].dw);
                }
            }
        };
        let mut points = Vec::new();
        // Foreshortening integral accumulated over the elements already passed; the
        // integrand is a quartic on each element, so 3-point Gauss is exact.
        let mut g_left = vec![0.0; n * n];
        for e in 0..nodes.len() - 1 {
            let (a, b) = (nodes[e], nodes[e + 1]);
            let h = b - a;
            for (t, w) in xi.iter().zip(&wi) {
                let r = a + t * h;
                let mut g = g_left.clone();
                for (s, ws) in x3.iter().zip(&w3) {
                    slope_product(a + s * (r - a), &mut g, ws * (r - a));
                }
                let sec = self.blade.at(r);
                points.push(SpanPoint {
                    r,
                    weight: w * h,
                    mass: sec.mass,
                    mass_xi: sec.mass * sec.x_i,
                    mass_k1: sec.mass * sec.k_m1 * sec.k_m1,
                    mass_k2: sec.mass * sec.k_m2 * sec.k_m2,
                    x_a: sec.x_a,
                    shapes: (0..n).map(|k| self.basis.shape(k, r)).collect(),
                    foreshortening: g,
                });
            }
            for (s, ws) in x3.iter().zip(&w3) {
                slope_product(a + s * h, &mut g_left, ws * h);
            }
        }
        self.points = points;
    }

    pub fn n_modes(&self) -> usize {
        self.basis.n_modes()
    }

    pub fn points(&self) -> &[SpanPoint] {
        &self.points
    }

    /// The basis's linear modal stiffness Φᵀ K_el Φ (EI, GJ at zero pitch). The
    /// residual uses the strain energy of the pitched, deformed blade instead
    /// ([`elastic`](super::elastic)), whose linearization at θ = 0 is this.
    pub fn elastic_stiffness(&self) -> &DMatrix<f64> {
        &self.basis.elastic_stiffness
    }

    /// Section stiffness at each of [`points`](Self::points).
    pub fn section_stiffness(&self) -> &[SectionStiffness] {
        &self.stiffness
    }

    /// K_spring = elastic_stiffness − ∂²U/∂q²(0; θ = 0): linear springs not carried
    /// by the sections (hinge springs of a rigid-blade basis; ~round-off for
    /// finite-element modes of the same sections).
    pub fn spring_stiffness(&self) -> &DMatrix<f64> {
        &self.spring
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_rules_integrate_their_degree_exactly() {
        for n in 1..=5 {
            let (x, w) = gauss_legendre(n);
            let deg = 2 * n - 1;
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
            assert!((q - 1.0 / (deg as f64 + 1.0)).abs() < 1e-15, "n = {n}");
        }
    }
}
