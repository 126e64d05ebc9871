//! Cross-section properties of the blade and their spanwise interpolation.

use serde::{Deserialize, Serialize};

/// Properties of one cross-section, nondimensional (lengths by R, mass by m0,
/// stiffness by m0·Ω²·R⁴).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Mass per unit length m/m0.
    pub mass: f64,
    /// Flapwise (out-of-plane) bending stiffness EI_y/(m0 Ω² R⁴).
    pub ei_flap: f64,
    /// Chordwise (in-plane, lag) bending stiffness EI_z/(m0 Ω² R⁴).
    pub ei_lag: f64,
    /// Torsional stiffness GJ/(m0 Ω² R⁴).
    pub gj: f64,
    /// x_I/R: offset of the section centre of mass from the elastic axis, positive ahead.
    pub x_i: f64,
    /// x_A/R: offset of the aerodynamic centre from the elastic axis, positive ahead.
    pub x_a: f64,
    /// k_m1/R: mass radius of gyration about the chord line (flapwise thickness
    /// distribution; ≈ 0 for a thin section).
    pub k_m1: f64,
    /// k_m2/R: mass radius of gyration about the axis normal to the chord (chordwise
    /// distribution). Torsional inertia per length is m·(k_m1² + k_m2²); the
    /// propeller moment stiffness is m·(k_m2² − k_m1²)·Ω².
    pub k_m2: f64,
}

impl Section {
    /// Polar mass radius of gyration squared, k_m² = k_m1² + k_m2² (R²).
    pub fn k_m_squared(&self) -> f64 {
        self.k_m1 * self.k_m1 + self.k_m2 * self.k_m2
    }

    fn lerp(a: &Section, b: &Section, t: f64) -> Section {
        let l = |x: f64, y: f64| x + t * (y - x);
        Section {
            mass: l(a.mass, b.mass),
            ei_flap: l(a.ei_flap, b.ei_flap),
            ei_lag: l(a.ei_lag, b.ei_lag),
            gj: l(a.gj, b.gj),
            x_i: l(a.x_i, b.x_i),
            x_a: l(a.x_a, b.x_a),
            k_m1: l(a.k_m1, b.k_m1),
            k_m2: l(a.k_m2, b.k_m2),
        }
    }
}

/// Spanwise distribution of section properties: values at stations r_j (by R,
/// strictly increasing, first 0 and last 1), linearly interpolated between them
/// (the paper's case 3 gives GJ and x_I at 0, 0.5, 0.75 and 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BladeProperties {
    /// Stations r/R, strictly increasing from 0 to 1.
    pub stations: Vec<f64>,
    /// Section properties at each station.
    pub sections: Vec<Section>,
}

impl BladeProperties {
    /// A blade with the same section everywhere.
    pub fn uniform(section: Section) -> Self {
        Self {
            stations: vec![0.0, 1.0],
            sections: vec![section, section],
        }
    }

    /// Section properties at r (by R), linearly interpolated; clamped outside [0, 1].
    pub fn at(&self, r: f64) -> Section {
        let s = &self.stations;
        let n = s.len();
        if r <= s[0] {
            return self.sections[0];
        }
        if r >= s[n - 1] {
            return self.sections[n - 1];
        }
        let j = s.partition_point(|&x| x <= r).min(n - 1);
        let t = (r - s[j - 1]) / (s[j] - s[j - 1]);
        Section::lerp(&self.sections[j - 1], &self.sections[j], t)
    }
}
