//! `rotor-worker evaluate STUDY.toml [--set NAME=VALUE ...] [--json]`: the complete
//! design evaluation (trim, stability, ten perturbations, assemble).

use std::fmt::Write as _;

use super::{StudyArgs, print_json, print_text};
use rotor_physics::flight::{InflexionResult, ModePair};
use rotor_physics::recipe::{Diagnostics, evaluate};

fn pair(name: &str, p: &ModePair) -> String {
    let [a, b] = p.roots;
    let mut s = format!(
        "  {name:<13} {:>10.5} {:+10.5}i   {:>10.5} {:+10.5}i",
        a.re, a.im, b.re, b.im
    );
    if let Some(z) = p.damping_ratio {
        let _ = write!(
            s,
            "   ω_n {:.4} rad/s, damping {z:.4}",
            p.natural_frequency_rad_s
        );
    }
    s.push('\n');
    s
}

fn inflexion(name: &str, r: &InflexionResult) -> String {
    let crossing = match r.first_zero_crossing_s {
        Some(t) => format!("first n̈ zero at {t:.4} s"),
        None => "no inflexion".to_string(),
    };
    format!(
        "  {name:<28} T_F = {:.4} s   ({crossing}; n̈(limit) = {:.5} 1/s² per rad)\n",
        r.t_f_s, r.n_ddot_at_limit_per_s2
    )
}

/// Evaluates the design and prints the derivatives, both eigen pairs, T_F both
/// ways, root loads, exponents, objective, constraints and feasibility.
///
/// A study with several flight conditions: each condition's report, then the
/// objective over them and every constraint `name@condition`.
pub fn run(args: &StudyArgs) -> anyhow::Result<()> {
    let (spec, values) = args.load()?;
    let e = evaluate(&spec, &values)?;
    if args.json {
        return print_json(&e);
    }
    if !spec.has_conditions() {
        let title = format!("{}  ({})", spec.name, args.study.display());
        return print_text(&condition_text(
            &title,
            &e,
            spec.optimizer.feasibility_tolerance,
        )?);
    }
    let mut t = String::new();
    let tol = spec.optimizer.feasibility_tolerance;
    for (i, c) in spec.conditions.iter().enumerate() {
        let one = rotor_api::conditions::condition_evaluation(&spec, &e, i)
            .ok_or_else(|| anyhow::anyhow!("no evaluation of condition {}", c.name))?;
        let title = format!("{} at {}  ({})", spec.name, c.name, args.study.display());
        t += &condition_text(&title, &one, tol)?;
        t += "\n";
    }
    let kind = spec
        .objective_over_conditions()
        .map_or("", |o| o.kind_name());
    let _ = writeln!(
        t,
        "Over the conditions ({kind}): objective {:.6} 1/s",
        e.objective
    );
    for o in &e.condition_objectives {
        let _ = writeln!(t, "  ζ_P at {:<10} {:>12.6} 1/s", o.name, o.value);
    }
    let _ = writeln!(
        t,
        "Feasible at every condition: {}",
        if e.feasible { "yes" } else { "no" }
    );
    print_text(&t)
}

/// The report of one condition's evaluation.
fn condition_text(title: &str, e: &rotor_api::Evaluation, tol: f64) -> anyhow::Result<String> {
    let d = Diagnostics::of(e)?;
    let f = &d.flight;
    let mut t = format!("{title}, μ = {}\n", d.advance_ratio);
    for (name, v) in &d.values {
        let _ = writeln!(t, "  {name} = {v}");
    }
    let tr = &d.trim;
    let _ = writeln!(
        t,
        "\nTrim: θ0 {:.4}°, θ1c {:.4}°, θ1s {:.4}°, θ_F {:.4}°, λ_i {:.6}, C_T {:.6} ({} iterations, residual {:.2e})",
        tr.theta_0_deg,
        tr.theta_1c_deg,
        tr.theta_1s_deg,
        tr.pitch_attitude_deg,
        tr.induced_inflow,
        tr.thrust_coefficient,
        tr.iterations,
        tr.residual_norm
    );
    let p = &f.derivatives_paper;
    let si = &f.derivatives;
    t += "\nDerivatives (body axes; paper units / SI per unit mass or inertia)\n";
    for (name, a, b) in [
        ("X_u", p.x_u, si.x_u),
        ("X_w", p.x_w, si.x_w),
        ("X_q", p.x_q, si.x_q),
        ("Z_u", p.z_u, si.z_u),
        ("Z_w", p.z_w, si.z_w),
        ("Z_q", p.z_q, si.z_q),
        ("M_u", p.m_u, si.m_u),
        ("M_w", p.m_w, si.m_w),
        ("M_q", p.m_q, si.m_q),
        ("X_θ1s", p.x_theta_1s, si.x_theta_1s),
        ("Z_θ1s", p.z_theta_1s, si.z_theta_1s),
        ("M_θ1s", p.m_theta_1s, si.m_theta_1s),
        ("X_θ0", p.x_theta_0, si.x_theta_0),
        ("Z_θ0", p.z_theta_0, si.z_theta_0),
        ("M_θ0", p.m_theta_0, si.m_theta_0),
    ] {
        let _ = writeln!(t, "  {name:<6} {a:>14.6e} {b:>14.6e}");
    }
    t += "\nEigen pairs (1/s)\n";
    t += &pair("phugoid", &f.modes.phugoid);
    t += &pair("short period", &f.modes.short_period);
    t += "\nCyclic pitch response\n";
    t += &inflexion("short period (Eqs. 9-12)", &f.closed_form.inflexion);
    t += &inflexion("four-state step response", &f.full_response);
    let l = &d.root_loads;
    let _ = writeln!(
        t,
        "\nRoot loads, peak to peak (m0Ω²R³): M_yR {:.6e} (baseline {:.6e}, ratio {:.4}), M_xR {:.6e} (baseline {:.6e}, ratio {:.4})",
        l.design.flap_bending,
        l.baseline.peak_to_peak.flap_bending,
        l.flap_bending_ratio,
        l.design.torsion,
        l.baseline.peak_to_peak.torsion,
        l.torsion_ratio
    );
    t += "\n";
    t += &d.stability.to_text();
    let _ = writeln!(t, "\nObjective ζ_P = {:.6} 1/s", e.objective);
    if let Some(r) = e.restoration_objective {
        let _ = writeln!(t, "Restoration objective n̈(limit) = {r:.6} 1/s² per rad");
    }
    t += "Constraints g ≤ 0\n";
    for c in &e.constraints {
        let flag = if c.value > tol { "  VIOLATED" } else { "" };
        let _ = writeln!(t, "  {:<18} {:>12.6}{flag}", c.name, c.value);
    }
    let _ = writeln!(
        t,
        "Feasible: {}{}",
        if e.feasible { "yes" } else { "no" },
        if d.needs_restoration {
            " (no inflexion: needs restoration)"
        } else {
            ""
        }
    );
    Ok(t)
}
