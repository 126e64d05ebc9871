//! Coupled propulsive trim in straight level flight (`docs/physics.md` §4.2) and the
//! response re-solve about it.
//!
//! Unknowns: the blade harmonics, θ₀, θ_1c, θ_1s, the fuselage pitch attitude θ_F
//! and the induced inflow λ_i, solved together (Newton) with
//! - the harmonic balance of the blade equations,
//! - the aircraft force balance along body x and z and the pitching-moment balance
//!   about the CG (rotor hub loads of N_b blades, fuselage drag, tail lift, weight),
//! - the lateral balance, simplified: zero roll moment about the CG with zero bank
//!   angle. The rotor side force is then not balanced (no tail rotor, no bank); it
//!   is reported as `side_force`. Yaw (rotor torque) is not balanced either.
//! - Glauert's momentum inflow 2λ_i √(μ_x² + λ²) = C_T, with λ = λ_i + V_hub,z the
//!   total inflow through the shaft-normal disk and μ_x the in-plane hub speed.
//!
//! The steady rotor loads are N_b times the revolution-mean of one blade's hub
//! loads (the N_b/rev harmonics cancel in the sum over the blades).

use std::cell::RefCell;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::airframe::{self, BodyMotion, Loads};
use super::error::RotorError;
use super::harmonic::{PeriodicState, balance};
use super::jet::cross;
use super::model::RotorModel;
use super::newton;
use super::params::{AircraftParams, Numerics};

mod equations;
#[cfg(test)]
mod jacobian_tests;
use super::residual::{Conditions, Controls, LinearizeMethod};
pub(super) use equations::First;

/// The trim variables besides the blade harmonics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimState {
    pub controls: Controls,
    /// θ_F, fuselage (and shaft) pitch attitude, nose up positive (rad).
    pub pitch_attitude: f64,
    /// λ_i, induced inflow (ΩR), positive down.
    pub inflow: f64,
    /// Fourier coefficients of the modal coordinates.
    pub response: PeriodicState,
}

/// A perturbation of the trimmed flight (flight-mechanics axes: u forward,
/// w down, q nose up), all other trim variables held.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    /// Δu, forward speed (ΩR).
    pub u: f64,
    /// Δw, downward speed (ΩR).
    pub w: f64,
    /// Δq, nose-up pitch rate (Ω).
    pub q: f64,
    /// Δθ_1s (rad).
    pub theta_1s: f64,
    /// Δθ₀ (rad).
    pub theta_0: f64,
}

impl Perturbation {
    /// Body motion: level flight at θ_F plus the velocity and rate perturbation.
    pub fn body(&self, advance_ratio: f64, pitch_attitude: f64) -> BodyMotion {
        let mut b = BodyMotion::level(advance_ratio, pitch_attitude);
        b.velocity[0] -= self.u;
        b.velocity[2] -= self.w;
        b.angular_velocity[1] += self.q;
        b
    }
}

/// Aircraft-level results at a converged state, body axes H (x aft, y starboard,
/// z up), about the CG, coefficient units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AircraftBalance {
    /// Rotor hub force (N_b blades).
    pub rotor_force: [f64; 3],
    /// Rotor hub moment about the hub centre.
    pub rotor_hub_moment: [f64; 3],
    /// Fuselage and tail.
    pub airframe: Loads,
    /// Rotor plus airframe about the CG, without weight.
    pub total: Loads,
    /// Weight in body axes.
    pub weight: [f64; 3],
    /// C_T, rotor thrust along the shaft.
    pub thrust_coefficient: f64,
    /// Residual of Glauert's equation, 2λ_i√(μ_x² + λ²) − C_T.
    pub inflow_residual: f64,
    /// λ = λ_i + V_hub,z, total inflow.
    pub total_inflow: f64,
}

/// The blade's [`Conditions`] (controls, hub motion, inflow) at a trim state with
/// a perturbation applied: what the Floquet linearization and the loads need.
pub fn conditions_at(
    ac: &AircraftParams,
    state: &TrimState,
    perturbation: &Perturbation,
) -> Conditions {
    let body = perturbation.body(ac.advance_ratio, state.pitch_attitude);
    Conditions {
        controls: Controls {
            theta_0: state.controls.theta_0 + perturbation.theta_0,
            theta_1c: state.controls.theta_1c,
            theta_1s: state.controls.theta_1s + perturbation.theta_1s,
        },
        hub: airframe::hub_motion(ac, &body),
        inflow: state.inflow,
    }
}

/// Which trim variables are unknowns: θ₀, θ_1c, θ_1s, θ_F, λ_i.
pub(super) type Free = [bool; 5];
const TRIM: Free = [true; 5];
pub(super) const INFLOW_ONLY: Free = [false, false, false, false, true];

/// A converged solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solved {
    pub state: TrimState,
    pub balance: AircraftBalance,
    pub iterations: usize,
    pub residual_norm: f64,
}

pub(super) struct Problem<'a> {
    pub(super) model: &'a RotorModel,
    pub(super) ac: &'a AircraftParams,
    pub(super) numerics: &'a Numerics,
    pub(super) perturbation: Perturbation,
    pub(super) template: PeriodicState,
    /// How the per-azimuth linearizations of the Newton Jacobian are taken.
    pub(super) method: LinearizeMethod,
}

impl Problem<'_> {
    fn conditions(&self, s: &[f64; 5]) -> Conditions {
        let body = self.perturbation.body(self.ac.advance_ratio, s[3]);
        Conditions {
            controls: Controls {
                theta_0: s[0] + self.perturbation.theta_0,
                theta_1c: s[1],
                theta_1s: s[2] + self.perturbation.theta_1s,
            },
            hub: airframe::hub_motion(self.ac, &body),
            inflow: s[4],
        }
    }

    /// Aircraft equations [F_x, F_z, M_y, M_x, Glauert] (with weight) from the
    /// mean per-blade hub loads `l` (blade units) and the scalars.
    fn aircraft(&self, l: &[f64; 6], s: &[f64; 5]) -> (AircraftBalance, [f64; 5]) {
        let cf = self.model.rotor.coefficient_factor();
        let f: [f64; 3] = std::array::from_fn(|i| cf * l[i]);
        let m: [f64; 3] = std::array::from_fn(|i| cf * l[3 + i]);
        let body = self.perturbation.body(self.ac.advance_ratio, s[3]);
        let af = airframe::airframe_loads(self.ac, &self.model.rotor, &body, s[4]);
        let rh = airframe::hub_position(self.ac);
        let arm = cross(&rh, &f);
        let rotor = Loads {
            force: f,
            moment: std::array::from_fn(|i| m[i] + arm[i]),
        };
        let total = rotor.add(&af);
        let w = airframe::weight(self.ac, s[3]);
        let hub = airframe::hub_motion(self.ac, &body);
        let v = hub.velocity;
        let lambda = s[4] + v[2];
        let mu2 = v[0] * v[0] + v[1] * v[1];
        let glauert = 2.0 * s[4] * (mu2 + lambda * lambda).sqrt() - f[2];
        let eq = [
            total.force[0] + w[0],
            total.force[2] + w[2],
            total.moment[1],
            total.moment[0],
            glauert,
        ];
        let bal = AircraftBalance {
            rotor_force: f,
            rotor_hub_moment: m,
            airframe: af,
            total,
            weight: w,
            thrust_coefficient: f[2],
            inflow_residual: glauert,
            total_inflow: lambda,
        };
        (bal, eq)
    }

    /// ∂(aircraft equations)/∂(rotor mean loads), a constant 5×6 map.
    fn loads_map(&self) -> DMatrix<f64> {
        let cf = self.model.rotor.coefficient_factor();
        let [xh, _, zh] = airframe::hub_position(self.ac);
        let mut s = DMatrix::zeros(5, 6);
        s[(0, 0)] = cf;
        s[(1, 2)] = cf;
        // M_y = m_y + z_h F_x − x_h F_z ; M_x = m_x − z_h F_y.
        s[(2, 4)] = cf;
        s[(2, 0)] = cf * zh;
        s[(2, 2)] = -cf * xh;
        s[(3, 3)] = cf;
        s[(3, 1)] = -cf * zh;
        s[(4, 2)] = -cf;
        s
    }

    fn split(&self, y: &DVector<f64>, base: &[f64; 5], free: &Free) -> (PeriodicState, [f64; 5]) {
        let nx = self.template.coefficients.len();
        let mut st = self.template.clone();
        st.coefficients.copy_from_slice(&y.as_slice()[..nx]);
        let mut s = *base;
        let mut j = nx;
        for i in 0..5 {
            if free[i] {
                s[i] = y[j];
                j += 1;
            }
        }
        (st, s)
    }

    pub(super) fn solve(
        &self,
        what: &str,
        start: &TrimState,
        free: Free,
    ) -> Result<Solved, RotorError> {
        self.solve_from(what, start, free, None)
    }

    /// The unknowns at `start`: response coefficients, then the free scalars.
    pub(super) fn unknowns(start: &TrimState, free: &Free) -> DVector<f64> {
        let base = scalars(start);
        let mut y0: Vec<f64> = start.response.coefficients.clone();
        y0.extend((0..5).filter(|&i| free[i]).map(|i| base[i]));
        DVector::from_vec(y0)
    }

    /// [`solve`](Self::solve) given the evaluation with the Jacobian at the start
    /// (`first`, from [`evaluate_many`](Self::evaluate_many) at
    /// [`unknowns`](Self::unknowns)`(start)`), which is then not formed again.
    pub(super) fn solve_from(
        &self,
        what: &str,
        start: &TrimState,
        free: Free,
        first: Option<First>,
    ) -> Result<Solved, RotorError> {
        let base = scalars(start);
        let y0 = Self::unknowns(start, &free);
        let nx = self.template.coefficients.len();
        let names = [
            "theta_0",
            "theta_1c",
            "theta_1s",
            "pitch_attitude",
            "inflow",
        ];
        let cols: Vec<usize> = (0..5).filter(|&i| free[i]).collect();
        // The mean hub loads at the last point evaluated, which is where Newton
        // stops: the report needs them, not another balance.
        let last = RefCell::new((DVector::zeros(0), [0.0; 6]));
        let first = first.map(|(r, j, l)| {
            *last.borrow_mut() = (y0.clone(), l);
            (r, j)
        });
        let r = newton::solve_from(
            what,
            y0,
            first,
            self.numerics.tolerance,
            self.numerics.max_iterations,
            |y| {
                let (r, j, l) = self.evaluate(y, &base, &free, true);
                *last.borrow_mut() = (y.clone(), l);
                (r, j)
            },
            |y| {
                let (r, _, l) = self.evaluate(y, &base, &free, false);
                *last.borrow_mut() = (y.clone(), l);
                r
            },
            |i| {
                if i < nx {
                    self.template.name(i)
                } else {
                    names[cols[i - nx]].to_string()
                }
            },
        )?;
        let (st, s) = self.split(&r.x, &base, &free);
        let loads = match last.into_inner() {
            (y, l) if y == r.x => l,
            _ => {
                let cond = self.conditions(&s);
                balance(self.model, &st, &cond, self.numerics, false).mean_loads
            }
        };
        let (bal, _) = self.aircraft(&loads, &s);
        Ok(Solved {
            state: TrimState {
                controls: Controls {
                    theta_0: s[0],
                    theta_1c: s[1],
                    theta_1s: s[2],
                },
                pitch_attitude: s[3],
                inflow: s[4],
                response: st,
            },
            balance: bal,
            iterations: r.iterations,
            residual_norm: r.residual_norm,
        })
    }
}

/// Equations used for a set of free scalars: trim uses all five aircraft
/// equations; the re-solve only Glauert's.
fn free_rows(free: &Free) -> Free {
    if free == &TRIM { TRIM } else { INFLOW_ONLY }
}

pub(super) fn scalars(s: &TrimState) -> [f64; 5] {
    [
        s.controls.theta_0,
        s.controls.theta_1c,
        s.controls.theta_1s,
        s.pitch_attitude,
        s.inflow,
    ]
}

/// A first guess from uniform-inflow rigid-blade theory: level-flight momentum
/// inflow, the attitude that tilts the thrust against the drag, and the
/// collective and cyclic of the articulated blade (Johnson §5.4).
pub fn initial_guess(model: &RotorModel, ac: &AircraftParams, numerics: &Numerics) -> TrimState {
    let mu = ac.advance_ratio;
    let ct = ac.weight_coefficient;
    let drag = 0.5 * ac.flat_plate_ratio * mu * mu;
    let tilt = -(drag / ct).atan();
    let mut li = (0.5 * ct).sqrt();
    for _ in 0..50 {
        let lam = li - mu * tilt.sin();
        li = ct / (2.0 * (mu * mu + lam * lam).sqrt());
    }
    let lam = li - mu * tilt.sin();
    let sa = model.rotor.solidity * model.rotor.lift_slope;
    let theta_0 = (6.0 * ct / sa + 1.5 * lam) / (1.0 + 1.5 * mu * mu);
    TrimState {
        controls: Controls {
            theta_0,
            theta_1c: 0.0,
            theta_1s: -(8.0 / 3.0 * mu * theta_0 - 2.0 * mu * lam) / (1.0 + 1.5 * mu * mu),
        },
        pitch_attitude: tilt,
        inflow: li,
        response: PeriodicState::zeros(model.n_modes(), numerics.harmonics),
    }
}

/// Coupled trim. `guess` (e.g. a neighbouring trim) speeds it up; without it the
/// rigid-blade estimate starts a coarse solve (3 harmonics, 12 azimuths: response
/// and inflow first, then the full trim), whose result starts the trim at the
/// requested resolution, which then needs about one Jacobian.
pub fn trim(
    model: &RotorModel,
    ac: &AircraftParams,
    numerics: &Numerics,
    guess: Option<&TrimState>,
) -> Result<Solved, RotorError> {
    trim_using(model, ac, numerics, guess, LinearizeMethod::default())
}

/// [`trim`] with the Newton Jacobians' per-azimuth linearizations taken by
/// `method` (the converged state does not depend on it beyond the tolerance).
pub fn trim_using(
    model: &RotorModel,
    ac: &AircraftParams,
    numerics: &Numerics,
    guess: Option<&TrimState>,
    method: LinearizeMethod,
) -> Result<Solved, RotorError> {
    validate(ac, numerics)?;
    let resized = |g: &TrimState, h| TrimState {
        response: g.response.resized(h),
        ..g.clone()
    };
    let start = match guess {
        Some(g) => resized(g, numerics.harmonics),
        None => {
            let h = numerics.harmonics.min(3);
            let coarse = Numerics {
                harmonics: h,
                azimuth_points: numerics.azimuth_points.min(4 * h).max(2 * h + 1),
                ..*numerics
            };
            let p = trim_problem(model, ac, &coarse, method);
            let g = initial_guess(model, ac, &coarse);
            let g = p.solve("trim start (response and inflow)", &g, INFLOW_ONLY)?;
            let g = p.solve("trim start (coarse)", &g.state, TRIM)?;
            resized(&g.state, numerics.harmonics)
        }
    };
    trim_problem(model, ac, numerics, method).solve("trim", &start, TRIM)
}

fn trim_problem<'a>(
    model: &'a RotorModel,
    ac: &'a AircraftParams,
    numerics: &'a Numerics,
    method: LinearizeMethod,
) -> Problem<'a> {
    Problem {
        model,
        ac,
        numerics,
        perturbation: Perturbation::default(),
        template: PeriodicState::zeros(model.n_modes(), numerics.harmonics),
        method,
    }
}

pub(super) fn validate(ac: &AircraftParams, numerics: &Numerics) -> Result<(), RotorError> {
    let positive = ac.weight_coefficient.is_finite() && ac.weight_coefficient > 0.0;
    let forward = ac.advance_ratio.is_finite() && ac.advance_ratio >= 0.0;
    if !positive || !forward {
        return Err(RotorError::InvalidInput(
            "weight coefficient must be positive and advance ratio non-negative".into(),
        ));
    }
    if numerics.azimuth_points < 2 * numerics.harmonics + 1 {
        return Err(RotorError::InvalidInput(format!(
            "{} azimuth points cannot resolve {} harmonics",
            numerics.azimuth_points, numerics.harmonics
        )));
    }
    Ok(())
}
