//! Response of the load factor to a step in longitudinal cyclic θ1s (paper Eqs. 8-12):
//! T_F, the first time t > 0 at which n̈ crosses zero, by the paper's short-period
//! closed form and by the exact four-state response.
//!
//! # The closed form, Eqs. (9)-(12), derived
//! Hold u = 0 and drop gravity (the short-period approximation), with Z_q = 0, M_ẇ = 0
//! and no cyclic moment (M_θ1s = 0):
//! ```text
//!   ẇ = Z_w w + U_e q + Z_θ1s θ1s,      q̇ = M_w w + M_q q.
//! ```
//! The load factor is Δn = −(Z_w w + Z_θ1s θ1s)/g. For a unit step, Laplace transform:
//! w(s) = Z_θ1s (s − M_q) / (s Δ(s)), Δ(s) = s² − (Z_w + M_q)s + Z_w M_q − U_e M_w =
//! (s − λ1)(s − λ2). Then s² Δn(s) = −(Z_θ1s/g)[Z_w s(s − M_q)/Δ(s) + s], whose part
//! regular for t > 0 has the residues Z_w λ_i(λ_i − M_q)/(λ_i − λ_j). With Γ = −M_q:
//! ```text
//!   n̈(t) = k1 Z_w (a1 e^{λ1 t} + a2 e^{λ2 t}),  a_i = λ_i(λ_i + Γ)/(λ_i − λ_j),  k1 = −Z_θ1s/g,
//! ```
//! which is Eq. (9)-(12) in SI. In the paper's units k1 = −Ẑ_θ1s/(C_W/σ) is the same
//! number (Ẑ_θ1s/(C_W/σ) = Z_θ1s,dimensional/W), and Z_w, λ, Γ = −M̂_q/i_y are rates
//! in the aerodynamic time t̂ = W/(gρσAΩR) (see `ReferenceScales::aerodynamic_time_s`):
//! λ_τ = λ t̂, n̈_τ = n̈ t̂². The zero crossing in seconds does not depend on the scale.
//! Eq. (9) is therefore the response to the control's Z force alone, carried through the
//! short-period dynamics; the cyclic's pitching moment, which in reality drives the
//! pull-up, is not in it. With two real roots a1 e^{λ1 t} + a2 e^{λ2 t} vanishes at most
//! once, at t = ln(−a2/a1)/(λ1 − λ2), and often never for t > 0: the paper's "no
//! inflexion" cases. With a complex pair λ1,2 = σ ± iω, a2 = ā1 and n̈ ∝ |a1| e^{σt}
//! cos(ωt + arg a1), which always crosses zero, first at the smallest
//! t = (π/2 + kπ − arg a1)/ω > 0. A double root λ gives n̈ ∝ (2λ + Γ + λ(λ + Γ)t) e^{λt}.
//!
//! # The four-state response
//! ẏ = F y + G θ1s with a unit step at t = 0 from trim gives ẏ(t) = e^{Ft} G and, for
//! t > 0, ÿ = F e^{Ft} G. The load factor Δn = C y + D θ1s (see
//! `LongitudinalModel::load_factor_output`) has, for t > 0,
//! ```text
//!   n̈(t) = C F e^{Ft} G       (exact; the step's impulses at t = 0 are excluded)
//! ```
//! evaluated with the matrix exponential, scanned on a grid and refined by bisection.
//! This includes the cyclic's moment, the speed degree of freedom, gravity, Z_q and M_ẇ,
//! so it can inflect early where Eq. (9) has no inflexion at all (`docs/physics.md` §9.4).
//! Beyond the short period the phugoid makes n̈ oscillate eventually, so the search stops
//! at a horizon (default 10 s): a later first crossing counts as "no inflexion".
//!
//! # Sign
//! The step's sign is irrelevant to T_F. For n̈ at the limit time (the restoration
//! phase's objective) the step is taken in the direction that starts the pull-up
//! concave upward, n̈(0⁺) > 0, so n̈(limit) < 0 means the load factor has turned concave
//! downward by then.

use nalgebra::{Complex, Matrix2, Matrix4, RowVector4, Vector4};
use serde::{Deserialize, Serialize};

use super::derivatives::{LongitudinalDerivatives, STANDARD_GRAVITY};
use super::longitudinal::{LongitudinalModel, TrimCondition};

/// Grid spacing of the four-state zero-crossing scan (s); far below any helicopter
/// period, so two crossings cannot hide in one interval.
pub const SCAN_STEP_S: f64 = 0.01;
const BISECTION_TOLERANCE_S: f64 = 1e-12;

/// Outcome of an inflexion search for one method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InflexionResult {
    /// First zero crossing of n̈ for t > 0 (s), if any (closed form: any time; four-state:
    /// within the search horizon).
    pub first_zero_crossing_s: Option<f64>,
    /// T_F (s): the crossing if it is within the horizon, else the no-inflexion value.
    pub t_f_s: f64,
    /// Sign (±1) of the θ1s step that makes n̈(0⁺) > 0 (the pull-up direction).
    pub pull_up_sign: f64,
    /// n̈(0⁺) for a unit (1 rad) step in the pull-up direction (1/s²), ≥ 0.
    pub n_ddot_initial_per_s2: f64,
    /// n̈ at the T_F limit time (2 s in the paper) for a unit step in the pull-up
    /// direction (1/s²); the restoration phase minimizes it.
    pub n_ddot_at_limit_per_s2: f64,
}

/// The model Eq. (9) solves exactly (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShortPeriodModel {
    /// Z_w (1/s).
    pub z_w: f64,
    /// M_w (rad/(m s)).
    pub m_w: f64,
    /// M_q (1/s).
    pub m_q: f64,
    /// Trim forward velocity U_e (m/s).
    pub u_e: f64,
    /// Z_θ1s (m/(s² rad)).
    pub z_theta_1s: f64,
}

impl ShortPeriodModel {
    /// The Eq. (9) model from the full derivatives (Z_q, M_ẇ, M_θ1s, u dropped).
    pub fn from_derivatives(d: &LongitudinalDerivatives, trim: &TrimCondition) -> Self {
        ShortPeriodModel {
            z_w: d.z_w,
            m_w: d.m_w,
            m_q: d.m_q,
            u_e: trim.u_e(),
            z_theta_1s: d.z_theta_1s,
        }
    }

    /// State matrix for (w, q).
    pub fn matrix(&self) -> Matrix2<f64> {
        Matrix2::new(self.z_w, self.u_e, self.m_w, self.m_q)
    }

    /// Roots of Δ(s) = s² − (Z_w + M_q)s + Z_w M_q − U_e M_w, the larger real part (or
    /// positive imaginary part) first.
    pub fn eigenvalues(&self) -> [Complex<f64>; 2] {
        let tr = self.z_w + self.m_q;
        let det = self.z_w * self.m_q - self.u_e * self.m_w;
        let disc = 0.25 * tr * tr - det;
        if disc >= 0.0 {
            // Citardauq form keeps the smaller root accurate.
            let big = 0.5 * tr + if tr >= 0.0 { disc.sqrt() } else { -disc.sqrt() };
            let other = if big != 0.0 { det / big } else { 0.0 };
            let (a, b) = if big >= other {
                (big, other)
            } else {
                (other, big)
            };
            [Complex::new(a, 0.0), Complex::new(b, 0.0)]
        } else {
            let w = (-disc).sqrt();
            [Complex::new(0.5 * tr, w), Complex::new(0.5 * tr, -w)]
        }
    }
}

/// Eq. (9)-(12): n̈(t) = k1 Z_w (a1 e^{λ1 t} + a2 e^{λ2 t}), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedFormResponse {
    /// Short-period roots λ1, λ2 (1/s): a conjugate pair or two real roots.
    pub lambda: [Complex<f64>; 2],
    /// Γ = −M_q (1/s), Eq. (12) in SI (= −M̂_q/(i_y t̂)).
    pub gamma_per_s: f64,
    /// k1 Z_w = −Z_θ1s Z_w / g (1/(s rad)).
    pub k1_z_w: f64,
}

impl ClosedFormResponse {
    /// From the derivatives, with the short-period roots supplied (from the full model's
    /// identified pair, or from [`ShortPeriodModel::eigenvalues`]).
    pub fn new(d: &LongitudinalDerivatives, lambda: [Complex<f64>; 2]) -> Self {
        ClosedFormResponse {
            lambda,
            gamma_per_s: -d.m_q,
            k1_z_w: -d.z_theta_1s / STANDARD_GRAVITY * d.z_w,
        }
    }

    fn is_double_root(&self) -> bool {
        let [l1, l2] = self.lambda;
        (l1 - l2).norm() <= 1e-7 * (l1.norm() + self.gamma_per_s.abs() + 1e-300)
    }

    /// a1, a2 of Eq. (10) (1/s); undefined (None) for a double root.
    pub fn coefficients(&self) -> Option<[Complex<f64>; 2]> {
        if self.is_double_root() {
            return None;
        }
        let [l1, l2] = self.lambda;
        let g = self.gamma_per_s;
        Some([l1 * (l1 + g) / (l1 - l2), l2 * (l2 + g) / (l2 - l1)])
    }

    /// a1 e^{λ1 t} + a2 e^{λ2 t} (1/s).
    fn shape(&self, t: f64) -> f64 {
        match self.coefficients() {
            Some([a1, a2]) => {
                (a1 * (self.lambda[0] * t).exp() + a2 * (self.lambda[1] * t).exp()).re
            }
            None => {
                let l = 0.5 * (self.lambda[0].re + self.lambda[1].re);
                let g = self.gamma_per_s;
                (2.0 * l + g + l * (l + g) * t) * (l * t).exp()
            }
        }
    }

    /// n̈(t) for a +1 rad step in θ1s (1/s²), t > 0.
    pub fn n_ddot(&self, t: f64) -> f64 {
        self.k1_z_w * self.shape(t)
    }

    /// First zero of n̈ for t > 0, in closed form (module doc).
    pub fn first_zero_crossing(&self) -> Option<f64> {
        if self.k1_z_w == 0.0 {
            return None;
        }
        let [l1, l2] = self.lambda;
        let Some([a1, a2]) = self.coefficients() else {
            let l = 0.5 * (l1.re + l2.re);
            let g = self.gamma_per_s;
            let slope = l * (l + g);
            if slope == 0.0 {
                return None;
            }
            let t = -(2.0 * l + g) / slope;
            return (t > 0.0).then_some(t);
        };
        if l1.im != 0.0 {
            // 2|a1| e^{σt} cos(ωt + φ), ω > 0 for the root taken.
            let (a, omega) = if l1.im > 0.0 {
                (a1, l1.im)
            } else {
                (a2, l2.im)
            };
            if a.norm() == 0.0 {
                return None;
            }
            let phi = a.arg();
            let half_pi = std::f64::consts::FRAC_PI_2;
            let pi = std::f64::consts::PI;
            let k = ((phi - half_pi) / pi).floor() + 1.0;
            let mut t = (half_pi + k * pi - phi) / omega;
            if t <= 0.0 {
                t += pi / omega;
            }
            return Some(t);
        }
        let (a1, a2) = (a1.re, a2.re);
        if a1 == 0.0 || a2 == 0.0 {
            return None;
        }
        let ratio = -a2 / a1;
        if ratio <= 0.0 {
            return None;
        }
        let t = ratio.ln() / (l1.re - l2.re);
        (t > 0.0).then_some(t)
    }

    /// T_F and n̈ at the limit by Eq. (9)-(12).
    pub fn inflexion(&self, limit_s: f64, horizon_s: f64, no_inflexion_s: f64) -> InflexionResult {
        let crossing = self.first_zero_crossing();
        let initial = self.k1_z_w * self.shape(0.0);
        finish(
            crossing,
            horizon_s,
            no_inflexion_s,
            initial,
            self.n_ddot(limit_s),
        )
    }
}

fn finish(
    crossing: Option<f64>,
    horizon_s: f64,
    no_inflexion_s: f64,
    initial: f64,
    at_limit: f64,
) -> InflexionResult {
    let sign = if initial < 0.0 { -1.0 } else { 1.0 };
    InflexionResult {
        first_zero_crossing_s: crossing,
        t_f_s: crossing
            .filter(|&t| t <= horizon_s)
            .unwrap_or(no_inflexion_s),
        pull_up_sign: sign,
        n_ddot_initial_per_s2: sign * initial,
        n_ddot_at_limit_per_s2: sign * at_limit,
    }
}

/// n̈(t) = C F e^{Ft} G of the four-state model for a unit step in θ1s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullStepResponse {
    f: Matrix4<f64>,
    g: Vector4<f64>,
    cf: RowVector4<f64>,
}

impl FullStepResponse {
    /// From the model and its load-factor output row.
    pub fn new(model: &LongitudinalModel, d: &LongitudinalDerivatives) -> Self {
        let (c, _) = model.load_factor_output(d);
        FullStepResponse {
            f: model.f,
            g: model.g_theta_1s(),
            cf: c * model.f,
        }
    }

    /// n̈(t) for a +1 rad step in θ1s (1/s²), t ≥ 0⁺.
    pub fn n_ddot(&self, t: f64) -> f64 {
        (self.cf * (self.f * t).exp() * self.g)[0]
    }

    /// First zero crossing of n̈ in (0, horizon], by a scan at [`SCAN_STEP_S`] with the
    /// exact transition matrix e^{F h}, refined by bisection on the exact n̈(t).
    pub fn first_zero_crossing(&self, horizon_s: f64) -> Option<f64> {
        let steps = (horizon_s / SCAN_STEP_S).ceil().max(1.0) as usize;
        let h = horizon_s / steps as f64;
        let phi = (self.f * h).exp();
        let mut x = self.g;
        let mut reference = (self.cf * x)[0];
        let mut t_prev = 0.0;
        for k in 1..=steps {
            x = phi * x;
            let t = k as f64 * h;
            let value = (self.cf * x)[0];
            if reference == 0.0 {
                reference = value;
                t_prev = t;
                continue;
            }
            if value == 0.0 {
                return Some(t);
            }
            if value.signum() != reference.signum() {
                return Some(self.bisect(t_prev, t, reference.signum()));
            }
            t_prev = t;
        }
        None
    }

    fn bisect(&self, mut lo: f64, mut hi: f64, sign_lo: f64) -> f64 {
        while hi - lo > BISECTION_TOLERANCE_S * hi.max(1.0) {
            let mid = 0.5 * (lo + hi);
            let v = self.n_ddot(mid);
            if v == 0.0 {
                return mid;
            }
            if v.signum() == sign_lo {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    }

    /// T_F and n̈ at the limit by the four-state response.
    pub fn inflexion(&self, limit_s: f64, horizon_s: f64, no_inflexion_s: f64) -> InflexionResult {
        let crossing = self.first_zero_crossing(horizon_s);
        finish(
            crossing,
            horizon_s,
            no_inflexion_s,
            self.n_ddot(0.0),
            self.n_ddot(limit_s),
        )
    }
}
