//! Second-order Taylor jets in time: a value with its first and second derivative
//! with respect to the nondimensional time ψ = Ωt.
//!
//! The implicit formulation writes the position of a blade point once and
//! evaluates it on jets, so the inertial velocity and acceleration come out exact
//! (no hand-expanded equations of motion, no ordering scheme).

use std::ops::{Add, Mul, Neg, Sub};

use super::lanes::Lane;

/// f(ψ) near ψ₀: value `v`, df/dψ `d`, d²f/dψ² `dd`, over a [`Lane`] type
/// (`f64`, or two evaluations side by side).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JetOf<S> {
    pub v: S,
    pub d: S,
    pub dd: S,
}

/// A jet of `f64`.
pub type Jet = JetOf<f64>;

impl<S: Lane> JetOf<S> {
    #[inline(always)]
    pub fn new(v: S, d: S, dd: S) -> Self {
        Self { v, d, dd }
    }

    #[inline(always)]
    pub fn constant(v: S) -> Self {
        let z = S::splat(0.0);
        Self { v, d: z, dd: z }
    }

    /// (sin f, cos f) by the chain rule.
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        self.sin_cos_from(s, c)
    }

    /// [`sin_cos`](Self::sin_cos) given s = sin f and c = cos f of the value
    /// (known from elsewhere, e.g. by the angle-addition formulas).
    #[inline(always)]
    pub fn sin_cos_from(self, s: S, c: S) -> (Self, Self) {
        let d2 = self.d * self.d;
        (
            Self::new(s, c * self.d, c * self.dd - s * d2),
            Self::new(c, -s * self.d, -s * self.dd - c * d2),
        )
    }

    /// k·f for a scalar k.
    #[inline(always)]
    pub fn scale(self, k: f64) -> Self {
        Self::new(self.v * k, self.d * k, self.dd * k)
    }

    /// k·f for k of the lane type.
    #[inline(always)]
    pub fn scale_by(self, k: S) -> Self {
        Self::new(k * self.v, k * self.d, k * self.dd)
    }
}

impl<S: Lane> Add for JetOf<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.v + o.v, self.d + o.d, self.dd + o.dd)
    }
}

impl<S: Lane> Sub for JetOf<S> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.v - o.v, self.d - o.d, self.dd - o.dd)
    }
}

impl<S: Lane> Neg for JetOf<S> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.v, -self.d, -self.dd)
    }
}

impl<S: Lane> Mul for JetOf<S> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.v * o.v,
            self.d * o.v + self.v * o.d,
            self.dd * o.v + self.d * 2.0 * o.d + self.v * o.dd,
        )
    }
}

/// A 3-vector of jets.
pub type JVec3 = [Jet; 3];

/// Values of a jet vector.
#[inline(always)]
pub fn value<S: Lane>(x: &[JetOf<S>; 3]) -> [S; 3] {
    [x[0].v, x[1].v, x[2].v]
}

/// First derivatives of a jet vector.
#[inline(always)]
pub fn first<S: Lane>(x: &[JetOf<S>; 3]) -> [S; 3] {
    [x[0].d, x[1].d, x[2].d]
}

/// Second derivatives of a jet vector.
#[inline(always)]
pub fn second<S: Lane>(x: &[JetOf<S>; 3]) -> [S; 3] {
    [x[0].dd, x[1].dd, x[2].dd]
}

/// Rotation about z by the angle whose (sin, cos) are the jets `s`, `c`.
#[inline(always)]
pub fn rot_z<S: Lane>(c: JetOf<S>, s: JetOf<S>, x: &[JetOf<S>; 3]) -> [JetOf<S>; 3] {
    [c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]]
}

/// A vector carried by a frame that rotates at the constant angular velocity ω
/// (expressed in the frame, coinciding with the inertial axes at ψ₀): the
/// inertial-frame jet of R(τ)·x(τ) with R = exp([ω×]τ), exact to second order.
#[inline(always)]
pub fn carried<S: Lane>(omega: &[S; 3], x: &[JetOf<S>; 3]) -> [JetOf<S>; 3] {
    let x0 = value(x);
    let x1 = first(x);
    let wx0 = cross(omega, &x0);
    let wx1 = cross(omega, &x1);
    let wwx0 = cross(omega, &wx0);
    [
        JetOf::new(x[0].v, x[0].d + wx0[0], x[0].dd + wx1[0] * 2.0 + wwx0[0]),
        JetOf::new(x[1].v, x[1].d + wx0[1], x[1].dd + wx1[1] * 2.0 + wwx0[1]),
        JetOf::new(x[2].v, x[2].d + wx0[2], x[2].dd + wx1[2] * 2.0 + wwx0[2]),
    ]
}

#[inline(always)]
pub fn cross<S: Lane>(a: &[S; 3], b: &[S; 3]) -> [S; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub fn dot<S: Lane>(a: &[S; 3], b: &[S; 3]) -> S {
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
