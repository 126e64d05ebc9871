//! Centrifugal tension along the span.

use super::quadrature::GAUSS4;
use super::section::BladeProperties;

/// Centrifugal tension per Ω², T(r) = ∫_r^1 m(ρ) ρ dρ (nondimensional, m0 Ω² R²
/// per unit rotation²), for the piecewise-linear mass distribution. It is the
/// factor of the axial foreshortening u = −½∫₀^r (v'² + w'²) in the centrifugal
/// potential −½Ω²∫ m·2ρu dρ = +½Ω²∫ T (v'² + w'²) dr (integration by parts).
#[derive(Debug, Clone)]
pub struct CentrifugalTension {
    stations: Vec<f64>,
    mass: Vec<f64>,
    /// T at each station.
    at_station: Vec<f64>,
}

impl CentrifugalTension {
    /// Tension distribution of a blade.
    pub fn new(props: &BladeProperties) -> Self {
        let stations = props.stations.clone();
        let mass: Vec<f64> = props.sections.iter().map(|s| s.mass).collect();
        let n = stations.len();
        let mut at_station = vec![0.0; n];
        for j in (0..n - 1).rev() {
            at_station[j] = at_station[j + 1] + Self::piece(&stations, &mass, j, stations[j]);
        }
        Self {
            stations,
            mass,
            at_station,
        }
    }

    /// ∫_r^{s_{j+1}} m ρ dρ with r inside interval j (the integrand is quadratic).
    fn piece(s: &[f64], m: &[f64], j: usize, r: f64) -> f64 {
        let (a, b) = (s[j], s[j + 1]);
        let h = b - r;
        GAUSS4
            .iter()
            .map(|&(x, w)| {
                let rho = r + x * h;
                let t = (rho - a) / (b - a);
                w * h * (m[j] + t * (m[j + 1] - m[j])) * rho
            })
            .sum()
    }

    /// T(r) per rotation² (r by R, clamped to [0, 1]).
    pub fn at(&self, r: f64) -> f64 {
        let s = &self.stations;
        let n = s.len();
        let r = r.clamp(s[0], s[n - 1]);
        let j = (s.partition_point(|&x| x <= r).max(1) - 1).min(n - 2);
        self.at_station[j + 1] + Self::piece(s, &self.mass, j, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blade::section::Section;

    fn section(mass: f64) -> Section {
        Section {
            mass,
            ei_flap: 0.0,
            ei_lag: 0.0,
            gj: 0.0,
            x_i: 0.0,
            x_a: 0.0,
            k_m1: 0.0,
            k_m2: 0.0,
        }
    }

    #[test]
    fn uniform_tension_is_half_of_one_minus_r_squared() {
        let t = CentrifugalTension::new(&BladeProperties::uniform(section(2.0)));
        for &r in &[0.0, 0.3, 0.77, 1.0] {
            assert!((t.at(r) - (1.0 - r * r)).abs() < 1e-14);
        }
    }

    #[test]
    fn linearly_tapered_mass_matches_closed_form() {
        // m = 1 + ρ: T = ∫_r^1 (ρ + ρ²) dρ = (1 − r²)/2 + (1 − r³)/3.
        let props = BladeProperties {
            stations: vec![0.0, 0.25, 1.0],
            sections: vec![section(1.0), section(1.25), section(2.0)],
        };
        let t = CentrifugalTension::new(&props);
        for &r in &[0.0, 0.1, 0.25, 0.6, 1.0] {
            let exact = 0.5 * (1.0 - r * r) + (1.0 - r * r * r) / 3.0;
            assert!((t.at(r) - exact).abs() < 1e-14, "r = {r}");
        }
    }
}
