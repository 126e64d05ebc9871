//! Property tests over random helicopter-like derivative sets: the pipeline never fails
//! or panics on finite inputs, the eigenvalues satisfy the hand-expanded characteristic
//! polynomial, and every eigenvalue lands in exactly one identified pair.

use nalgebra::Complex;
use proptest::prelude::*;

use crate::flight::fixtures::baseline_scales as scales;
use crate::flight::*;

prop_compose! {
    fn derivatives()(
        x_u in -0.2..0.0f64, x_w in -0.1..0.1f64, x_q in -1.0..1.0f64,
        z_u in -0.3..0.1f64, z_w in -2.0..-0.2f64, z_q in -2.0..2.0f64,
        m_u in -0.02..0.06f64, m_w in -0.05..0.06f64, m_q in -5.0..-0.5f64,
        x_1s in -12.0..0.0f64, z_1s in -10.0..10.0f64, m_1s in -40.0..-5.0f64,
    ) -> LongitudinalDerivatives {
        LongitudinalDerivatives {
            x_u, x_w, x_q, z_u, z_w, z_q, m_u, m_w, m_q, m_wdot: 0.0,
            x_theta_1s: x_1s, z_theta_1s: z_1s, m_theta_1s: m_1s,
            x_theta_0: 2.0, z_theta_0: -90.0, m_theta_0: 1.0,
        }
    }
}

fn characteristic(d: &LongitudinalDerivatives, u: f64, s: Complex<f64>) -> Complex<f64> {
    // det(sI − F) in stability axes, Θe = 0, M_ẇ = 0 (see tests/modes.rs).
    let a = [
        [d.x_u, d.x_w, d.x_q],
        [d.z_u, d.z_w, d.z_q + u],
        [d.m_u, d.m_w, d.m_q],
    ];
    let m = |i: usize, j: usize| {
        if i == j {
            s - a[i][j]
        } else {
            Complex::new(-a[i][j], 0.0)
        }
    };
    let det3 = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
    let g = STANDARD_GRAVITY;
    s * det3 + g * (d.m_u * s - d.m_u * d.z_w + d.z_u * d.m_w)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn assembly_is_total_and_consistent(d in derivatives(), v in 0.0..90.0f64) {
        let trim = FlightTrim {
            condition: TrimCondition { flight_speed_m_s: v, pitch_attitude_rad: 0.0 },
            scales: scales(),
            weight_coefficient: 0.005,
        };
        let e = assemble(&d, &trim, &FlightSettings::default()).unwrap();
        // Each eigenvalue is a root of the hand-expanded det(sI − F), relative to the
        // size of the polynomial's terms at that s.
        for r in e.eigenvalues {
            let s = r.complex();
            let scale = (1.0 + s.norm()).powi(4) * (1.0 + v) * 10.0;
            prop_assert!(characteristic(&d, v, s).norm() < 1e-9 * scale, "{r:?}");
        }
        // The two pairs partition the four eigenvalues.
        let mut used = [false; 4];
        for p in e.modes.phugoid.roots.iter().chain(&e.modes.short_period.roots) {
            let k = e.eigenvalues.iter().enumerate().position(|(i, r)| !used[i] && r == p);
            prop_assert!(k.is_some(), "{p:?} not among {:?}", e.eigenvalues);
            used[k.unwrap()] = true;
        }
        prop_assert!(e.t_f_s > 0.0 && e.t_f_s.is_finite());
        for r in [e.closed_form.inflexion, e.full_response] {
            if let Some(t) = r.first_zero_crossing_s {
                prop_assert!(t > 0.0);
            }
            prop_assert!(r.n_ddot_initial_per_s2 >= 0.0);
        }
    }
}
