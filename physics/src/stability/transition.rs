//! The Floquet transition matrix Φ(2π) of ẋ = A(ψ)x over one revolution, by a
//! Magnus integrator.
//!
//! Why Magnus. Each step advances by the exponential of an approximation Ω_n of
//! the logarithm of the step's propagator, built from A at the Gauss points of
//! the step (4th order: 2 points, one commutator; 6th order: 3 points, three
//! commutators; Blanes, Casas & Ros, BIT 40, 2000; Iserles & Nørsett 1999):
//! - its error comes from the commutators of A(ψ) at different azimuths, i.e.
//!   from the periodic part of the coefficients. It is exact for constant A, so in
//!   hover (and with small periodic terms at low μ) the result is exact to
//!   round-off however few steps are taken. A Runge–Kutta method instead has to
//!   resolve the oscillation itself, with an error growing like (ωh)⁴ for RK4,
//!   and the blade's third flap mode sits near 7.5/rev; on the baseline blade the
//!   6th-order Magnus method is converged to 1e-6 per rev with 18 steps;
//! - det exp(Ω) = exp(tr Ω) and the commutators are traceless, so Liouville's
//!   formula det Φ = exp(∮ tr A) holds to the Gauss quadrature of ∮ tr A;
//! - A is evaluated only at Gauss points, which is free because A(ψ) is the
//!   Fourier interpolant of its samples ([`PeriodicSystem`]).
//!
//! The cost per step is one 2N×2N matrix exponential (Padé with scaling and
//! squaring) and a product; for N = 6 that is tens of microseconds, far below the
//! linearization. Hsu's method (piecewise-constant A) is the Magnus method of order
//! 2, and needs many more steps for the same accuracy.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::error::StabilityError;
use super::linear::PeriodicSystem;

/// Order of the Magnus integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MagnusOrder {
    /// 2 Gauss points per step, one commutator.
    Fourth,
    /// 3 Gauss points per step, three commutators.
    #[default]
    Sixth,
}

/// Φ(2π), the transition matrix over one revolution (x(2π) = Φ x(0)), with
/// `steps` equal steps.
pub fn transition_matrix(
    system: &PeriodicSystem,
    steps: usize,
    order: MagnusOrder,
) -> Result<DMatrix<f64>, StabilityError> {
    if steps == 0 {
        return Err(StabilityError::InvalidInput(
            "steps_per_rev must be at least 1".into(),
        ));
    }
    let h = 2.0 * std::f64::consts::PI / steps as f64;
    let mut phi = DMatrix::identity(system.dim(), system.dim());
    for n in 0..steps {
        let psi0 = n as f64 * h;
        let omega = match order {
            MagnusOrder::Fourth => magnus4(system, psi0, h),
            MagnusOrder::Sixth => magnus6(system, psi0, h),
        };
        phi = omega.exp() * phi;
    }
    if phi.iter().all(|x| x.is_finite()) {
        Ok(phi)
    } else {
        Err(StabilityError::NonFinite("the transition matrix".into()))
    }
}

fn commutator(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    a * b - b * a
}

/// Ω = h/2 (A₁ + A₂) − (√3/12) h² [A₁, A₂], Gauss nodes ½ ∓ √3/6.
fn magnus4(system: &PeriodicSystem, psi0: f64, h: f64) -> DMatrix<f64> {
    let d = 3f64.sqrt() / 6.0;
    let a1 = system.state_matrix(psi0 + (0.5 - d) * h);
    let a2 = system.state_matrix(psi0 + (0.5 + d) * h);
    let c = commutator(&a1, &a2);
    (&a1 + &a2) * (0.5 * h) - c * (3f64.sqrt() / 12.0 * h * h)
}

/// With the Gauss nodes ½ − √15/10, ½, ½ + √15/10:
/// α₁ = hA₂, α₂ = (√15/3)h(A₃ − A₁), α₃ = (10/3)h(A₃ − 2A₂ + A₁),
/// C₁ = [α₁, α₂], C₂ = −(1/60)[α₁, 2α₃ + C₁],
/// Ω = α₁ + α₃/12 + (1/240)[−20α₁ − α₃ + C₁, α₂ + C₂].
fn magnus6(system: &PeriodicSystem, psi0: f64, h: f64) -> DMatrix<f64> {
    let d = 15f64.sqrt() / 10.0;
    let a1 = system.state_matrix(psi0 + (0.5 - d) * h);
    let a2 = system.state_matrix(psi0 + 0.5 * h);
    let a3 = system.state_matrix(psi0 + (0.5 + d) * h);
    let al1 = &a2 * h;
    let al2 = (&a3 - &a1) * (15f64.sqrt() / 3.0 * h);
    let al3 = (&a3 - &a2 * 2.0 + &a1) * (10.0 / 3.0 * h);
    let c1 = commutator(&al1, &al2);
    let c2 = commutator(&al1, &(&al3 * 2.0 + &c1)) * (-1.0 / 60.0);
    let left = &al1 * (-20.0) - &al3 + &c1;
    let right = &al2 + &c2;
    &al1 + &al3 / 12.0 + commutator(&left, &right) / 240.0
}
