//! Offset coupling (x_I ≠ 0) against an independent method: a Rayleigh–Ritz
//! solution with global admissible functions (clamped-free beam eigenfunctions for
//! flap, clamped-free shaft eigenfunctions sin((2k−1)πr/2) for twist), its own
//! quadrature and its own tension integral, from the continuum energies
//!
//! ```text
//! T* = ½∫ [m ẇ² + m k_m1² ẇ'² + m k_m² φ̇² + 2 m x_I ẇ φ̇]
//! V  = ½∫ [EI_flap w''² + GJ φ'² + (T − m k_m1²) w'² + m (k_m2² − k_m1²) φ²
//!          + 2 m x_I r w' φ]
//! ```
//!
//! (lag is uncoupled from flap and twist at zero pitch and left out).

use crate::blade::{BladeProperties, ModeKind, ModesOptions, Section, rotating_modes};
use nalgebra::{DMatrix, SymmetricEigen};

const N_FLAP: usize = 6;
const N_TWIST: usize = 6;

/// Root of cos β cosh β = −1 near (2k − 1)π/2 (k from 1).
fn beam_root(k: usize) -> f64 {
    let mut b = (2 * k - 1) as f64 * std::f64::consts::FRAC_PI_2;
    if k == 1 {
        b = 1.875;
    }
    for _ in 0..50 {
        let f = b.cos() * b.cosh() + 1.0;
        let df = -b.sin() * b.cosh() + b.cos() * b.sinh();
        b -= f / df;
    }
    b
}

/// Clamped-free beam mode k: (W, W', W'').
fn beam_mode(beta: f64, x: f64) -> (f64, f64, f64) {
    let s = (beta.cosh() + beta.cos()) / (beta.sinh() + beta.sin());
    let (bx_ch, bx_c, bx_sh, bx_s) = (
        (beta * x).cosh(),
        (beta * x).cos(),
        (beta * x).sinh(),
        (beta * x).sin(),
    );
    (
        bx_ch - bx_c - s * (bx_sh - bx_s),
        beta * (bx_sh + bx_s - s * (bx_ch - bx_c)),
        beta * beta * (bx_ch + bx_c - s * (bx_sh + bx_s)),
    )
}

/// Frequencies (per rev) of the coupled flap–twist Ritz model, ascending.
fn ritz_frequencies(props: &BladeProperties) -> Vec<f64> {
    let n = N_FLAP + N_TWIST;
    let betas: Vec<f64> = (1..=N_FLAP).map(beam_root).collect();
    let (gx, gw) = gauss_legendre_8();
    // Composite rule on 200 equal intervals: every property station (0.5, 0.75)
    // is an interval end.
    let n_int = 200;
    let tension = |r: f64| -> f64 {
        // ∫_r^1 m ρ dρ by the 8-point rule on 400 pieces (pieces straddling a
        // property station are not exact, hence many of them).
        let pieces = 400;
        let h = (1.0 - r) / pieces as f64;
        (0..pieces)
            .map(|p| {
                let a = r + p as f64 * h;
                gx.iter()
                    .zip(&gw)
                    .map(|(x, w)| {
                        let rho = a + x * h;
                        w * h * props.at(rho).mass * rho
                    })
                    .sum::<f64>()
            })
            .sum()
    };
    let mut m = DMatrix::<f64>::zeros(n, n);
    let mut k = DMatrix::<f64>::zeros(n, n);
    for i in 0..n_int {
        let a = i as f64 / n_int as f64;
        let h = 1.0 / n_int as f64;
        for (x, w) in gx.iter().zip(&gw) {
            let r = a + x * h;
            let wt = w * h;
            let s = props.at(r);
            let t = tension(r);
            let (k1, k2) = (s.k_m1 * s.k_m1, s.k_m2 * s.k_m2);
            let mut f = [0.0; N_FLAP + N_TWIST];
            let mut df = [0.0; N_FLAP + N_TWIST];
            let mut ddf = [0.0; N_FLAP + N_TWIST];
            for (j, b) in betas.iter().enumerate() {
                (f[j], df[j], ddf[j]) = beam_mode(*b, r);
            }
            for j in 0..N_TWIST {
                let c = (2 * j + 1) as f64 * std::f64::consts::FRAC_PI_2;
                f[N_FLAP + j] = (c * r).sin();
                df[N_FLAP + j] = c * (c * r).cos();
            }
            for p in 0..n {
                for q in 0..n {
                    let (pf, qf) = (p < N_FLAP, q < N_FLAP);
                    let (mm, kk) = match (pf, qf) {
                        (true, true) => (
                            s.mass * (f[p] * f[q] + k1 * df[p] * df[q]),
                            s.ei_flap * ddf[p] * ddf[q] + (t - s.mass * k1) * df[p] * df[q],
                        ),
                        (false, false) => (
                            s.mass * (k1 + k2) * f[p] * f[q],
                            s.gj * df[p] * df[q] + s.mass * (k2 - k1) * f[p] * f[q],
                        ),
                        (true, false) => (
                            s.mass * s.x_i * f[p] * f[q],
                            s.mass * s.x_i * r * df[p] * f[q],
                        ),
                        (false, true) => (
                            s.mass * s.x_i * f[p] * f[q],
                            s.mass * s.x_i * r * f[p] * df[q],
                        ),
                    };
                    m[(p, q)] += wt * mm;
                    k[(p, q)] += wt * kk;
                }
            }
        }
    }
    let l = m.cholesky().expect("Ritz mass positive definite").l();
    let x = l.solve_lower_triangular(&k).unwrap();
    let a = l.solve_lower_triangular(&x.transpose()).unwrap();
    let a = (&a + a.transpose()) * 0.5;
    let mut ev: Vec<f64> = SymmetricEigen::new(a)
        .eigenvalues
        .iter()
        .map(|l| l.sqrt())
        .collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// 8-point Gauss–Legendre on [0, 1] (Newton on the Legendre polynomial P₈).
pub(super) fn gauss_legendre_8() -> (Vec<f64>, Vec<f64>) {
    let n = 8;
    let mut xs = Vec::new();
    let mut ws = Vec::new();
    for i in 1..=n {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            x -= p1 / dp;
        }
        xs.push(0.5 * (1.0 + x));
        ws.push(1.0 / ((1.0 - x * x) * dp * dp));
    }
    (xs, ws)
}

/// FE frequencies of the flap and torsion modes (lag left out), ascending.
fn fe_flap_torsion(props: &BladeProperties) -> Vec<f64> {
    let opts = ModesOptions {
        n_modes: 20,
        ..ModesOptions::default()
    };
    let m = rotating_modes(props, &opts).unwrap();
    m.basis
        .labels
        .iter()
        .zip(&m.basis.frequency_per_rev)
        .filter(|(l, _)| l.0 != ModeKind::Lag)
        .map(|(_, f)| *f)
        .collect()
}

fn section(x_i: f64) -> Section {
    Section {
        mass: 1.0,
        ei_flap: 0.01,
        ei_lag: 0.03,
        gj: 0.003,
        x_i,
        x_a: 0.0,
        k_m1: 0.005,
        k_m2: 0.025,
    }
}

fn compare(coupled: &BladeProperties, uncoupled: &BladeProperties) {
    let fe = fe_flap_torsion(coupled);
    let ritz = ritz_frequencies(coupled);
    let plain = fe_flap_torsion(uncoupled);
    let mut worst: f64 = 0.0;
    let mut shift: f64 = 0.0;
    for k in 0..4 {
        worst = worst.max((fe[k] - ritz[k]).abs() / ritz[k]);
        shift = shift.max((fe[k] - plain[k]).abs() / plain[k]);
    }
    eprintln!(
        "FE {:?}\nRitz {:?}\nworst rel diff {worst:e}, coupling shift {shift:e}",
        &fe[..4],
        &ritz[..4]
    );
    // The offset must matter, or agreement would prove nothing about it.
    assert!(shift > 0.02, "coupling shift only {shift:e}");
    assert!(
        worst < 5e-3,
        "FE vs Ritz: worst relative difference {worst:e}"
    );
}

#[test]
fn uniform_offset_coupling_agrees_with_rayleigh_ritz() {
    compare(
        &BladeProperties::uniform(section(0.01)),
        &BladeProperties::uniform(section(0.0)),
    );
}

#[test]
fn nonuniform_offset_coupling_agrees_with_rayleigh_ritz() {
    // Case 3 style: GJ and x_I at 0, 50, 75, 100 % span, plus a mass taper.
    let mk = |x_scale: f64| BladeProperties {
        stations: vec![0.0, 0.5, 0.75, 1.0],
        sections: [
            (1.2, 1.4, 0.0),
            (1.0, 1.0, 0.012),
            (0.9, 0.7, 0.016),
            (0.8, 0.6, 0.01),
        ]
        .iter()
        .map(|&(m, gj, xi)| Section {
            mass: m,
            gj: 0.003 * gj,
            x_i: xi * x_scale,
            ..section(0.0)
        })
        .collect(),
    };
    compare(&mk(1.0), &mk(0.0));
}
