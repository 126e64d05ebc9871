//! The paper's findings (Celi 1991, Results and Conclusions) judged on the designs
//! of the three case studies, as `docs/paper-reproduction.md` lists them. Each
//! finding is a test of the designs a `rotor run` produced: whether it holds, and
//! the numbers it was judged on. The thresholds turn the paper's words into numbers
//! ("about 2.5 % of the chord" → 1 to 4 %c); they are stated in the doc's table.

use rotor_api::views::DesignView;

/// One finding: holds or not, and the numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub id: &'static str,
    pub holds: bool,
    pub ours: String,
}

/// What the judge needs besides the designs: the mode of each `zeta_k` constraint
/// (basis order, e.g. `["lag1", "flap1", ...]`) and the studies' ΔM_y, ΔM_x.
pub struct CaseInfo<'a> {
    pub designs: &'a [DesignView],
    pub modes: &'a [String],
    pub delta_m_y: f64,
    pub delta_m_x: f64,
}

fn g(d: &DesignView, name: &str) -> f64 {
    d.constraints
        .as_ref()
        .and_then(|c| c.get(name).copied())
        .unwrap_or(f64::NAN)
}

/// T_F (s) from the constraint g = T_F/T_F,limit − 1 with the paper's 2 s limit.
pub fn t_f(d: &DesignView) -> f64 {
    (g(d, "t_f") + 1.0) * 2.0
}

fn no_inflexion(d: &DesignView) -> bool {
    (t_f(d) - 5.0).abs() < 1e-9
}

fn zeta(c: &CaseInfo, d: &DesignView, mode: &str) -> f64 {
    c.modes
        .iter()
        .position(|m| m == mode)
        .map_or(f64::NAN, |k| g(d, &format!("zeta_{}", k + 1)))
}

fn evaluated(designs: &[DesignView]) -> Vec<&DesignView> {
    designs
        .iter()
        .filter(|d| d.state == rotor_api::DesignState::Evaluated)
        .collect()
}

fn obj(d: &DesignView) -> f64 {
    d.objective.unwrap_or(f64::NAN)
}

fn feasible(d: &DesignView) -> bool {
    d.feasible == Some(true)
}

/// The best feasible design (the study's answer).
pub fn best_feasible<'a>(designs: &[&'a DesignView]) -> Option<&'a DesignView> {
    designs
        .iter()
        .copied()
        .filter(|d| feasible(d))
        .min_by(|a, b| obj(a).total_cmp(&obj(b)))
}

fn f(id: &'static str, holds: bool, ours: String) -> Finding {
    Finding { id, holds, ours }
}

fn var(d: &DesignView, n: &str) -> f64 {
    d.variables.get(n).copied().unwrap_or(f64::NAN)
}

/// Case 1 (soft in-plane): C1.1-C1.6.
pub fn case1(c: &CaseInfo) -> Vec<Finding> {
    let ds = evaluated(c.designs);
    let b = ds[0];
    let mut out = vec![f(
        "C1.1",
        obj(b) > 0.0 && no_inflexion(b) && !feasible(b),
        format!("ζ_P {:+.3} 1/s, T_F {:.2} s", obj(b), t_f(b)),
    )];
    let res: Vec<_> = ds
        .iter()
        .filter(|d| d.phase == rotor_api::DesignPhase::Restoration)
        .collect();
    let feas: Vec<i64> = ds.iter().filter(|d| feasible(d)).map(|d| d.index).collect();
    out.push(f(
        "C1.2",
        !res.is_empty() && !feas.is_empty(),
        format!(
            "{} restoration designs (first {}), {} of {} feasible (first {})",
            res.len(),
            res.first().map_or(-1, |d| d.index),
            feas.len(),
            ds.len(),
            feas.first().copied().unwrap_or(-1)
        ),
    ));
    let Some(fin) = best_feasible(&ds) else {
        for id in ["C1.3", "C1.4", "C1.5", "C1.6"] {
            out.push(f(id, false, "no feasible design".into()));
        }
        return out;
    };
    let (gj, xi, xa) = (var(fin, "gj"), var(fin, "x_i"), var(fin, "x_a"));
    out.push(f(
        "C1.3",
        (0.01..=0.04).contains(&xi) && (-0.035..=-0.005).contains(&xa) && (0.8..=1.0).contains(&gj),
        format!(
            "design {}: GJ {gj:.3}, x_I {xi:+.4}c, x_A {xa:+.4}c",
            fin.index
        ),
    ));
    let gtf = g(fin, "t_f");
    out.push(f(
        "C1.4",
        (-0.1..=1e-9).contains(&gtf),
        format!("T_F {:.2} s (g {gtf:+.3})", t_f(fin)),
    ));
    let (l1b, l1f) = (zeta(c, b, "lag1"), zeta(c, fin, "lag1"));
    let (l2b, l2f) = (zeta(c, b, "lag2"), zeta(c, fin, "lag2"));
    out.push(f(
        "C1.5",
        l1f > l1b && l1f - l1b > 0.2 * l1b.abs() && l1f < 0.0 && l2f < 0.0,
        format!("lag 1 {l1b:+.4} → {l1f:+.4}, lag 2 {l2b:+.4} → {l2f:+.4} 1/rev"),
    ));
    let my = (g(fin, "root_flap_bending") + 1.0) * (1.0 + c.delta_m_y);
    let gmax = ds
        .iter()
        .map(|d| g(d, "root_flap_bending"))
        .fold(f64::NEG_INFINITY, f64::max);
    out.push(f(
        "C1.6",
        (1.05..=1.35).contains(&my) && gmax < -0.01,
        format!("M_yR/M_yRB {my:.2}, largest bending g {gmax:+.3}"),
    ));
    out
}

/// Case 2 (stiff in-plane): C2.1-C2.5.
pub fn case2(c: &CaseInfo) -> Vec<Finding> {
    let ds = evaluated(c.designs);
    let b = ds[0];
    let l2: Vec<f64> = ds.iter().map(|d| zeta(c, d, "lag2")).collect();
    let first_stable = l2.iter().position(|z| *z <= 0.0);
    let stays = first_stable.is_some_and(|i| l2[i..].iter().all(|z| *z <= 1e-4));
    let mut out = vec![f(
        "C2.1",
        l2[0] > 0.0 && first_stable.is_some_and(|i| i >= 4) && stays,
        format!(
            "lag 2 at the baseline {:+.4} 1/rev, first stable design {}",
            l2[0],
            first_stable.map_or(-1, |i| ds[i].index)
        ),
    )];
    let gj: Vec<f64> = ds.iter().map(|d| var(d, "gj")).collect();
    let gmax = gj.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let fin = best_feasible(&ds);
    out.push(match fin {
        Some(fd) => {
            let (gjf, xi) = (var(fd, "gj"), var(fd, "x_i"));
            f(
                "C2.2",
                gmax > 1.05 * gj[0] && (gjf - gj[0]).abs() < (gmax - gj[0]) && xi.abs() < 0.01,
                format!(
                    "largest GJ {gmax:.2}, final (design {}) GJ {gjf:.3}, x_I {xi:+.4}c, x_A {:+.4}c",
                    fd.index,
                    var(fd, "x_a")
                ),
            )
        }
        None => f("C2.2", false, format!("no feasible design (largest GJ {gmax:.2})")),
    });
    let n5 = ds.iter().filter(|d| no_inflexion(d)).count();
    let frac = n5 as f64 / ds.len() as f64;
    out.push(f(
        "C2.3",
        (0.2..=0.5).contains(&frac),
        format!("{n5} of {} designs without inflexion", ds.len()),
    ));
    match fin {
        Some(fd) => {
            let (l1b, l1f) = (zeta(c, b, "lag1"), zeta(c, fd, "lag1"));
            out.push(f(
                "C2.4",
                l1f < l1b && l1b < 0.0,
                format!("lag 1 {l1b:+.4} → {l1f:+.4} 1/rev"),
            ));
            let my = (g(fd, "root_flap_bending") + 1.0) * (1.0 + c.delta_m_y);
            let mx = (g(fd, "root_torsion") + 1.0) * (1.0 + c.delta_m_x);
            out.push(f(
                "C2.5",
                (0.7..=0.9).contains(&my) && (1.3..=1.6).contains(&mx),
                format!("M_yR/M_yRB {my:.2}, M_xR/M_xRB {mx:.2}"),
            ));
        }
        None => {
            out.push(f("C2.4", false, "no feasible design".into()));
            out.push(f("C2.5", false, "no feasible design".into()));
        }
    }
    out
}

/// Case 3 (the starting set of ten designs): C3.1-C3.2.
pub fn case3(c: &CaseInfo) -> Vec<Finding> {
    let ds: Vec<_> = evaluated(c.designs).into_iter().take(10).collect();
    let d1 = ds[0];
    let nf = ds.iter().filter(|d| feasible(d)).count();
    let better = ds[1..].iter().filter(|d| obj(d) < obj(d1)).count();
    let four = ds
        .iter()
        .filter(|d| obj(d1) < 0.0 && obj(d) <= 4.0 * obj(d1))
        .count();
    let inf: Vec<_> = ds.iter().filter(|d| !feasible(d)).collect();
    let only_tf = inf.iter().all(|d| {
        d.constraints
            .iter()
            .flatten()
            .all(|(k, v)| k == "t_f" || *v <= 0.0)
    });
    let aero = ds.iter().all(|d| {
        d.constraints
            .iter()
            .flatten()
            .all(|(k, v)| !k.starts_with("zeta") || *v <= 0.0)
    });
    vec![
        f(
            "C3.1",
            nf >= 7 && better == ds.len() - 1 && four >= 5,
            format!(
                "{nf} of {} feasible, {better} of {} better than D1 (ζ_P {:+.3} 1/s), {four} with at least 4× D1's damping",
                ds.len(),
                ds.len() - 1,
                obj(d1)
            ),
        ),
        f(
            "C3.2",
            only_tf && aero,
            format!(
                "{} infeasible, all by T_F alone: {only_tf}; aeroelastic constraints met by all: {aero}",
                inf.len()
            ),
        ),
    ]
}

/// The conclusions that compare cases 1 and 2.
pub fn conclusions(c1: &CaseInfo, c2: &CaseInfo) -> Vec<Finding> {
    let (d1, d2) = (evaluated(c1.designs), evaluated(c2.designs));
    let (f1, f2) = (best_feasible(&d1), best_feasible(&d2));
    let (Some(f1), Some(f2)) = (f1, f2) else {
        return vec![
            f("Concl.3", false, "a case without feasible design".into()),
            f("Concl.4", false, "a case without feasible design".into()),
        ];
    };
    vec![
        f(
            "Concl.3",
            var(f1, "x_i") > 0.0
                && var(f1, "x_a") < 0.0
                && var(f2, "x_i") > -0.005
                && var(f2, "x_a") < 0.0,
            format!(
                "case 1: x_I {:+.3}c, x_A {:+.3}c; case 2: x_I {:+.3}c, x_A {:+.3}c",
                var(f1, "x_i"),
                var(f1, "x_a"),
                var(f2, "x_i"),
                var(f2, "x_a")
            ),
        ),
        f(
            "Concl.4",
            g(f1, "t_f") > -0.1 && g(f2, "t_f") > -0.1,
            format!(
                "T_F constraint at the finals: case 1 g {:+.3}, case 2 g {:+.3}",
                g(f1, "t_f"),
                g(f2, "t_f")
            ),
        ),
    ]
}
