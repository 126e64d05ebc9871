//! The airframe of the longitudinal model ("the rotor's contributions to the
//! derivatives are then added to the airframe contributions", Celi 1991): fuselage
//! flat-plate drag at the CG, optional fuselage lift, drag and pitching moment as
//! polynomials in the fuselage incidence, and a horizontal tail with its own angle
//! of attack, including the pitch-rate term, its height and setting angle, and the
//! rotor's downwash; and the rigid-body kinematics that carry the aircraft motion
//! to the hub.
//!
//! Body axes here are the hub axes H (x aft, y starboard, z up; no shaft tilt),
//! origin at the CG. Forces / ρA(ΩR)², moments / ρA(ΩR)²R, speeds / ΩR, rates / Ω.
//! The downwash at the tail is K_λT λ_i ΩR along −z, the rotor's uniform induced
//! inflow scaled by a factor (Padfield, *Helicopter Flight Dynamics*, 2nd ed.
//! 2007, §3.2.4): its quasi-static change with the rotor's inflow enters every
//! derivative through the re-solved λ_i; its lag l_t/V is the M_ẇ of
//! [`downwash_lag_m_wdot`]. Not modelled: tail drag, downwash on the fuselage.

use serde::{Deserialize, Serialize};

use super::jet::cross;
use super::params::{AircraftParams, FuselagePolynomials, RotorParams, polynomial};
use super::residual::HubMotion;

/// Rigid-body motion of the aircraft, body axes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BodyMotion {
    /// CG velocity relative to the air, V/(ΩR).
    pub velocity: [f64; 3],
    /// Angular velocity ω/Ω (ω_y = q, nose-up pitch rate).
    pub angular_velocity: [f64; 3],
}

impl BodyMotion {
    /// Straight level flight at speed μ with pitch attitude θ_F (nose up, rad):
    /// V = R_y(θ_F)ᵀ(−μ, 0, 0).
    pub fn level(advance_ratio: f64, pitch_attitude: f64) -> Self {
        let (s, c) = pitch_attitude.sin_cos();
        Self {
            velocity: [-advance_ratio * c, 0.0, -advance_ratio * s],
            angular_velocity: [0.0; 3],
        }
    }
}

/// Hub position relative to the CG, body axes (R): the CG is ahead of the mast
/// and below the hub.
pub fn hub_position(ac: &AircraftParams) -> [f64; 3] {
    [ac.cg_ahead_of_mast, 0.0, ac.cg_below_hub]
}

/// Tail position relative to the CG (R): `tail_arm` aft, `tail_height` above.
pub fn tail_position(ac: &AircraftParams) -> [f64; 3] {
    [ac.tail_arm, 0.0, ac.tail_height]
}

/// The hub's motion when the aircraft rotates at ω about its CG:
/// V_hub = V + ω×r_h, A_hub = ω×(ω×r_h).
pub fn hub_motion(ac: &AircraftParams, body: &BodyMotion) -> HubMotion {
    let rh = hub_position(ac);
    let w = body.angular_velocity;
    let wr = cross(&w, &rh);
    HubMotion {
        velocity: std::array::from_fn(|i| body.velocity[i] + wr[i]),
        angular_velocity: w,
        acceleration: cross(&w, &wr),
    }
}

/// Forces and moments about the CG, body axes, coefficient units.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Loads {
    pub force: [f64; 3],
    pub moment: [f64; 3],
}

impl Loads {
    pub fn add(&self, o: &Loads) -> Loads {
        Loads {
            force: std::array::from_fn(|i| self.force[i] + o.force[i]),
            moment: std::array::from_fn(|i| self.moment[i] + o.moment[i]),
        }
    }
}

/// Airframe loads about the CG with the rotor's induced inflow λ_i (ΩR):
/// - fuselage drag ½(f/A)|V|² against the CG velocity V;
/// - fuselage lift ½|U|² P_L(α_f) normal to the relative wind U = −V in the x–z
///   plane, extra drag ½|U|² P_D(α_f) along it and the pitching moment
///   ½|U|² P_M(α_f) (nose up), α_f = atan2(U_z, U_x) (skipped when no coefficient
///   is set);
/// - tail lift ½|U_t|²·(S_t a_t/A)·α_t normal to the tail's relative wind
///   U_t = −(V + ω×r_t) − K_λT λ_i e_z in the x–z plane, α_t = atan2(U_z, U_x) + i_t
///   (the ω×r_t term is the pitch-rate contribution: a nose-up rate moves the
///   tail down and raises α_t; the downwash lowers it), acting at r_t.
pub fn airframe_loads(
    ac: &AircraftParams,
    rotor: &RotorParams,
    body: &BodyMotion,
    induced_inflow: f64,
) -> Loads {
    let v = body.velocity;
    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let mut force: [f64; 3] = std::array::from_fn(|i| -0.5 * ac.flat_plate_ratio * speed * v[i]);
    let mut moment = [0.0; 3];
    if !ac.fuselage.is_empty() {
        let f = fuselage_loads(&ac.fuselage, &v);
        for i in 0..3 {
            force[i] += f.force[i];
            moment[i] += f.moment[i];
        }
    }
    let rt = tail_position(ac);
    let wr = cross(&body.angular_velocity, &rt);
    let mut u: [f64; 3] = std::array::from_fn(|i| -(v[i] + wr[i]));
    if ac.tail_downwash_factor != 0.0 {
        u[2] -= ac.tail_downwash_factor * induced_inflow;
    }
    let uxz = (u[0] * u[0] + u[2] * u[2]).sqrt();
    let tail = if uxz > 0.0 {
        let alpha = u[2].atan2(u[0]) + ac.tail_incidence;
        let k = ac.tail_volume * rotor.solidity * rotor.lift_slope;
        let lift = 0.5 * uxz * uxz * k * alpha;
        [-lift * u[2] / uxz, 0.0, lift * u[0] / uxz]
    } else {
        [0.0; 3]
    };
    let tail_moment = cross(&rt, &tail);
    Loads {
        force: std::array::from_fn(|i| force[i] + tail[i]),
        moment: std::array::from_fn(|i| moment[i] + tail_moment[i]),
    }
}

/// Fuselage lift, extra drag and pitching moment at CG velocity `v` (no flat-plate
/// drag): coefficient polynomials in α_f times ½|U|², U = −v.
pub fn fuselage_loads(p: &FuselagePolynomials, v: &[f64; 3]) -> Loads {
    let u = [-v[0], -v[1], -v[2]];
    let uxz = (u[0] * u[0] + u[2] * u[2]).sqrt();
    if uxz == 0.0 {
        return Loads::default();
    }
    let q = 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    let alpha = u[2].atan2(u[0]);
    let lift = q * polynomial(&p.lift, alpha);
    let drag = q * polynomial(&p.drag, alpha);
    let (ex, ez) = (u[0] / uxz, u[2] / uxz);
    Loads {
        force: [-lift * ez + drag * ex, 0.0, lift * ex + drag * ez],
        moment: [0.0, q * polynomial(&p.pitch_moment, alpha), 0.0],
    }
}

/// M_ẇ from the lag of the downwash at the tail (coefficient units per ẇ/(Ω²R)):
/// the tail sees the rotor's inflow change Δλ_i = (∂λ_i/∂w) w after the transport
/// time τ = l_t/U_x, so M = … + M_λ (∂λ_i/∂w) w(t − τ) ≈ … − τ M_λ (∂λ_i/∂w) ẇ, with
/// M_λ = ∂M_tail/∂λ_i at trim (central difference). Zero without downwash.
pub fn downwash_lag_m_wdot(
    ac: &AircraftParams,
    rotor: &RotorParams,
    trim_body: &BodyMotion,
    induced_inflow: f64,
    d_inflow_dw: f64,
) -> f64 {
    if ac.tail_downwash_factor == 0.0 {
        return 0.0;
    }
    let h = 1e-6;
    let mp = airframe_loads(ac, rotor, trim_body, induced_inflow + h).moment[1];
    let mm = airframe_loads(ac, rotor, trim_body, induced_inflow - h).moment[1];
    let m_lambda = (mp - mm) / (2.0 * h);
    let ux = -trim_body.velocity[0];
    if ux <= 0.0 {
        return 0.0;
    }
    let tau = ac.tail_arm / ux;
    -tau * m_lambda * d_inflow_dw
}

/// Weight −C_W in the vertical, in body axes at pitch attitude θ_F (no bank).
pub fn weight(ac: &AircraftParams, pitch_attitude: f64) -> [f64; 3] {
    let (s, c) = pitch_attitude.sin_cos();
    [ac.weight_coefficient * s, 0.0, -ac.weight_coefficient * c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pitch_rate_raises_tail_angle_of_attack_and_damps_pitch() {
        let ac = AircraftParams::baseline();
        let rp = RotorParams::baseline();
        let level = BodyMotion::level(0.3, 0.0);
        let l0 = airframe_loads(&ac, &rp, &level, 0.01);
        assert!(l0.force[2].abs() < 1e-15);
        // Drag: ½ f/A μ² aft.
        assert!((l0.force[0] - 0.5 * 0.01 * 0.09).abs() < 1e-15);
        let q = 0.01;
        let pitching = BodyMotion {
            angular_velocity: [0.0, q, 0.0],
            ..level
        };
        let l = airframe_loads(&ac, &rp, &pitching, 0.01);
        // Tail wind U = (μ, 0, q l_t): α_t = atan(q l_t/μ), lift ½|U|²kα_t normal
        // to U, so its vertical part is ½kα_t·μ|U|; the moment is −l_t times it.
        let k = 0.05 * 0.07 * rp.lift_slope;
        let umag = (0.09_f64 + q * q).sqrt();
        let expected = 0.5 * k * (q / 0.3).atan() * 0.3 * umag;
        assert!((l.force[2] - expected).abs() < 1e-12 * expected);
        assert!((l.moment[1] + expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn hub_moves_with_body_rotation() {
        let ac = AircraftParams::baseline();
        let b = BodyMotion {
            velocity: [0.0; 3],
            angular_velocity: [0.0, 0.1, 0.0],
        };
        let h = hub_motion(&ac, &b);
        // ω×r_h with r_h = (0.02, 0, 0.25): (0.1·0.25, 0, −0.1·0.02).
        assert!((h.velocity[0] - 0.025).abs() < 1e-15);
        assert!((h.velocity[2] + 0.002).abs() < 1e-15);
        // Centripetal acceleration toward the CG: −ω²r_h in x–z.
        assert!((h.acceleration[0] + 0.01 * 0.02).abs() < 1e-15);
        assert!((h.acceleration[2] + 0.01 * 0.25).abs() < 1e-15);
    }

    /// Tail lift slope of a tail at α_t = 0 in level flight at μ, by hand:
    /// ∂L/∂w = ½kμ (Δα = w/μ, q = ½μ²), so Z_w = −½kμ and M_w = −½kμ l_t; a pitch
    /// rate gives Δα = q l_t/μ, so M_q = −½kμ l_t² (coefficient units). The height
    /// adds h_t × (drag-wise tilt of the lift): zero at α_t = 0 to first order.
    #[test]
    fn tail_derivatives_match_the_hand_derivation() {
        let mut ac = AircraftParams::baseline();
        ac.flat_plate_ratio = 0.0;
        ac.tail_height = 0.1;
        let rp = RotorParams::baseline();
        // The tail set at i_t = 0.05 rad against a body at θ_F = −0.05 rad: α_t = 0.
        let (mu, theta) = (0.3, -0.05);
        ac.tail_incidence = -theta;
        let c2 = theta.cos() * theta.cos();
        let k = ac.tail_volume * rp.solidity * rp.lift_slope;
        let at = |w: f64, q: f64| {
            let mut b = BodyMotion::level(mu, theta);
            b.velocity[2] -= w;
            b.angular_velocity[1] += q;
            airframe_loads(&ac, &rp, &b, 0.0)
        };
        let h = 1e-6;
        let zw = -((at(h, 0.0).force[2] - at(-h, 0.0).force[2]) / (2.0 * h));
        let mw = (at(h, 0.0).moment[1] - at(-h, 0.0).moment[1]) / (2.0 * h);
        let mq = (at(0.0, h).moment[1] - at(0.0, -h).moment[1]) / (2.0 * h);
        // The body is pitched by θ_F and w runs along body z: ∂α_t/∂w = cos θ_F/μ;
        // the lift's direction is (−sin θ_F, 0, cos θ_F), so Z_w = −½kμ cos² θ_F
        // and its moment arm about y is e = l_t cos θ_F + h_t sin θ_F:
        // M_w = −½kμ cos θ_F·e. The pitch rate moves the tail by ω×r_t =
        // (q h_t, 0, −q l_t): ∂α_t/∂q = e/μ, so M_q = −½kμ e².
        let (l, ht) = (ac.tail_arm, ac.tail_height);
        let e = l * theta.cos() + ht * theta.sin();
        let expect_zw = -0.5 * k * mu * c2;
        assert!(
            (zw - expect_zw).abs() < 1e-7 * expect_zw.abs(),
            "{zw} {expect_zw}"
        );
        let expect_mw = -0.5 * k * mu * theta.cos() * e;
        assert!(
            (mw - expect_mw).abs() < 1e-7 * expect_mw.abs(),
            "{mw} {expect_mw}"
        );
        let expect_mq = -0.5 * k * mu * e * e;
        assert!(
            (mq - expect_mq).abs() < 1e-7 * expect_mq.abs(),
            "{mq} {expect_mq}"
        );
    }

    /// A fuselage moment M/(qAR) = m_0 + m_1 α_f alone, by hand: at α_f = 0 in
    /// level flight, ∂M/∂w = ½μ² m_1/μ = ½μ m_1, and lift c_1 α_f gives
    /// Z_w = −½μ c_1 (no pitch-rate term: the fuselage sits at the CG).
    #[test]
    fn fuselage_polynomial_derivatives_match_the_hand_derivation() {
        let mut ac = AircraftParams::baseline();
        ac.flat_plate_ratio = 0.0;
        ac.tail_volume = 0.0;
        ac.fuselage.pitch_moment = [0.002, 0.03, 0.0, 0.0, 0.0, 0.0];
        ac.fuselage.lift = [0.0, 0.05, 0.0, 0.0, 0.0, 0.0];
        let rp = RotorParams::baseline();
        let mu = 0.3;
        let at = |w: f64, q: f64| {
            let mut b = BodyMotion::level(mu, 0.0);
            b.velocity[2] -= w;
            b.angular_velocity[1] += q;
            airframe_loads(&ac, &rp, &b, 0.01)
        };
        let l0 = at(0.0, 0.0);
        assert!((l0.moment[1] - 0.5 * mu * mu * 0.002).abs() < 1e-15);
        let h = 1e-6;
        let mw = (at(h, 0.0).moment[1] - at(-h, 0.0).moment[1]) / (2.0 * h);
        let zw = -((at(h, 0.0).force[2] - at(-h, 0.0).force[2]) / (2.0 * h));
        let mq = (at(0.0, h).moment[1] - at(0.0, -h).moment[1]) / (2.0 * h);
        assert!((mw - 0.5 * mu * 0.03).abs() < 1e-8, "{mw}");
        assert!((zw + 0.5 * mu * 0.05).abs() < 1e-8, "{zw}");
        assert!(mq.abs() < 1e-12);
    }

    /// Downwash K λ_i lowers the tail's angle of attack by K λ_i/μ (small angles),
    /// and the lag term is −(l_t/μ)·∂M/∂λ_i·∂λ_i/∂w.
    #[test]
    fn downwash_lowers_tail_incidence_and_lags() {
        let mut ac = AircraftParams::baseline();
        ac.flat_plate_ratio = 0.0;
        ac.tail_downwash_factor = 1.5;
        let rp = RotorParams::baseline();
        let mu = 0.3;
        let b = BodyMotion::level(mu, 0.0);
        let k = ac.tail_volume * rp.solidity * rp.lift_slope;
        let lam = 0.01;
        let l = airframe_loads(&ac, &rp, &b, lam);
        let alpha = -(1.5 * lam / mu).atan();
        let u2 = mu * mu + (1.5 * lam) * (1.5 * lam);
        let lift = 0.5 * u2 * k * alpha;
        // Lift normal to U = (μ, 0, −Kλ): vertical part lift·μ/|U|.
        let expect_fz = lift * mu / u2.sqrt();
        assert!(
            (l.force[2] - expect_fz).abs() < 1e-14,
            "{} {expect_fz}",
            l.force[2]
        );
        let d_inflow_dw = 0.2;
        let mwdot = downwash_lag_m_wdot(&ac, &rp, &b, lam, d_inflow_dw);
        let m_lambda = {
            let h = 1e-7;
            (airframe_loads(&ac, &rp, &b, lam + h).moment[1]
                - airframe_loads(&ac, &rp, &b, lam - h).moment[1])
                / (2.0 * h)
        };
        // M_λ ≈ +l_t·½kμ·K (less downwash lift, less nose-down moment... sign by hand:
        // ∂α/∂λ = −K/μ, ∂L/∂λ = −½kμK, M = −l_t L, so M_λ = +½kμK l_t).
        assert!((m_lambda - 0.5 * k * mu * 1.5 * ac.tail_arm).abs() < 2e-3 * m_lambda);
        assert!((mwdot + ac.tail_arm / mu * m_lambda * d_inflow_dw).abs() < 1e-6 * mwdot.abs());
        ac.tail_downwash_factor = 0.0;
        assert_eq!(downwash_lag_m_wdot(&ac, &rp, &b, lam, d_inflow_dw), 0.0);
    }
}
