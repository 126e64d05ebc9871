//! Second-order Taylor jets in time: a value with its first and second derivative
//! with respect to the nondimensional time ψ = Ωt.
//!
//! The implicit formulation writes the position of a blade point once and
//! evaluates it on jets, so the inertial velocity and acceleration come out exact
//! (no hand-expanded equations of motion, no ordering scheme).

use std::ops::{Add, Mul, Neg, Sub};

/// f(ψ) near ψ₀: value `v`, df/dψ `d`, d²f/dψ² `dd`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Jet {
    pub v: f64,
    pub d: f64,
    pub dd: f64,
}

impl Jet {
    pub const fn new(v: f64, d: f64, dd: f64) -> Self {
        Self { v, d, dd }
    }

    pub const fn constant(v: f64) -> Self {
        Self { v, d: 0.0, dd: 0.0 }
    }

    /// (sin f, cos f) by the chain rule.
    pub fn sin_cos(self) -> (Jet, Jet) {
        let (s, c) = self.v.sin_cos();
        self.sin_cos_from(s, c)
    }

    /// [`sin_cos`](Self::sin_cos) given s = sin f and c = cos f of the value
    /// (known from elsewhere, e.g. by the angle-addition formulas).
    pub fn sin_cos_from(self, s: f64, c: f64) -> (Jet, Jet) {
        let d2 = self.d * self.d;
        (
            Jet::new(s, c * self.d, c * self.dd - s * d2),
            Jet::new(c, -s * self.d, -s * self.dd - c * d2),
        )
    }

    pub fn scale(self, k: f64) -> Jet {
        Jet::new(k * self.v, k * self.d, k * self.dd)
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet::new(self.v + o.v, self.d + o.d, self.dd + o.dd)
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet::new(self.v - o.v, self.d - o.d, self.dd - o.dd)
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d, -self.dd)
    }
}

impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet::new(
            self.v * o.v,
            self.d * o.v + self.v * o.d,
            self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        )
    }
}

/// A 3-vector of jets.
pub type JVec3 = [Jet; 3];

/// Values of a jet vector.
#[inline]
pub fn value(x: &JVec3) -> [f64; 3] {
    [x[0].v, x[1].v, x[2].v]
}

/// First derivatives of a jet vector.
#[inline]
pub fn first(x: &JVec3) -> [f64; 3] {
    [x[0].d, x[1].d, x[2].d]
}

/// Second derivatives of a jet vector.
#[inline]
pub fn second(x: &JVec3) -> [f64; 3] {
    [x[0].dd, x[1].dd, x[2].dd]
}

/// Rotation about z by the angle whose (sin, cos) are the jets `s`, `c`.
#[inline]
pub fn rot_z(c: Jet, s: Jet, x: &JVec3) -> JVec3 {
    [c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]]
}

/// A vector carried by a frame that rotates at the constant angular velocity ω
/// (expressed in the frame, coinciding with the inertial axes at ψ₀): the
/// inertial-frame jet of R(τ)·x(τ) with R = exp([ω×]τ), exact to second order.
#[inline]
pub fn carried(omega: &[f64; 3], x: &JVec3) -> JVec3 {
    let x0 = value(x);
    let x1 = first(x);
    let wx0 = cross(omega, &x0);
    let wx1 = cross(omega, &x1);
    let wwx0 = cross(omega, &wx0);
    std::array::from_fn(|i| Jet::new(x[i].v, x[i].d + wx0[i], x[i].dd + 2.0 * wx1[i] + wwx0[i]))
}

#[inline]
pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jets of a composite function against its analytic derivatives.
    #[test]
    fn chain_rule_of_sin_of_product() {
        let t0 = 0.7_f64;
        let x = Jet::new(t0, 1.0, 0.0);
        let y = x * x; // t²
        let (s, c) = y.sin_cos();
        let f = s * x + c; // t sin t² + cos t²
        let v = t0 * (t0 * t0).sin() + (t0 * t0).cos();
        let d = (t0 * t0).sin() + 2.0 * t0 * t0 * (t0 * t0).cos() - 2.0 * t0 * (t0 * t0).sin();
        let h = 1e-4;
        let g = |t: f64| t * (t * t).sin() + (t * t).cos();
        let dd = (g(t0 + h) - 2.0 * g(t0) + g(t0 - h)) / (h * h);
        assert!((f.v - v).abs() < 1e-14);
        assert!((f.d - d).abs() < 1e-13);
        assert!((f.dd - dd).abs() < 1e-6);
    }

    /// A point fixed in a frame spinning at ω about z: centripetal acceleration −ω²r.
    #[test]
    fn carried_vector_has_centripetal_acceleration() {
        let x = [Jet::constant(2.0), Jet::constant(0.0), Jet::constant(0.0)];
        let y = carried(&[0.0, 0.0, 3.0], &x);
        assert!((y[1].d - 6.0).abs() < 1e-15);
        assert!((y[0].dd + 18.0).abs() < 1e-15);
    }
}
