//! The curated set of a golden file: the baseline design of a study evaluated once
//! (the path of `rotor-worker evaluate`) and the results kept, by `family.name`.

use std::collections::BTreeMap;

use rotor_api::{Evaluation, StudySpec};
use rotor_physics::recipe::{Diagnostics, evaluate};
use rotor_physics::setup::design_values;
use serde::Serialize;

use super::{BLESS_COMMAND, Case, Comparison, Golden, relative_to_repo};

fn object_fields(
    values: &mut BTreeMap<String, f64>,
    prefix: &str,
    at: &str,
    value: &impl Serialize,
) -> Result<(), String> {
    let json = serde_json::to_value(value).map_err(|e| format!("{prefix}: {e}"))?;
    let map = json
        .as_object()
        .ok_or_else(|| format!("{prefix}: not an object"))?;
    for (k, v) in map {
        let x = v
            .as_f64()
            .ok_or_else(|| format!("{prefix}.{k}: {v} is not a number"))?;
        values.insert(format!("{prefix}.{k}{at}"), x);
    }
    Ok(())
}

/// One (one-condition) evaluation's results into `v` and `l`, each key followed by
/// `at` (`""`, or `@condition` for a condition of a multi-condition study).
fn curate_evaluation(
    e: &Evaluation,
    at: &str,
    v: &mut BTreeMap<String, f64>,
    l: &mut BTreeMap<String, String>,
) -> Result<(), String> {
    let d = Diagnostics::of(e).map_err(|e| e.to_string())?;

    let mut put = |k: &str, x: f64| v.insert(format!("{k}{at}"), x);

    let t = &d.trim;
    put("trim.theta_0_deg", t.theta_0_deg);
    put("trim.theta_1c_deg", t.theta_1c_deg);
    put("trim.theta_1s_deg", t.theta_1s_deg);
    put("trim.pitch_attitude_deg", t.pitch_attitude_deg);
    put("trim.induced_inflow", t.induced_inflow);
    put("trim.thrust_coefficient", t.thrust_coefficient);

    let f = &d.flight;
    for (name, pair) in [
        ("phugoid", &f.modes.phugoid),
        ("short_period", &f.modes.short_period),
    ] {
        for (i, r) in pair.roots.iter().enumerate() {
            put(&format!("flight.{name}_root_{}_re_per_s", i + 1), r.re);
            put(&format!("flight.{name}_root_{}_im_rad_s", i + 1), r.im);
        }
        l.insert(
            format!("flight.{name}{at}"),
            if pair.oscillatory {
                "oscillatory pair"
            } else {
                "two real roots"
            }
            .to_string(),
        );
    }
    put("flight.zeta_p_per_s", e.objective);
    put("flight.t_f_closed_form_s", f.closed_form.inflexion.t_f_s);
    put("flight.t_f_full_response_s", f.full_response.t_f_s);
    put(
        "flight.n_ddot_at_limit_closed_form_per_s2",
        f.closed_form.inflexion.n_ddot_at_limit_per_s2,
    );
    put(
        "flight.n_ddot_at_limit_full_response_per_s2",
        f.full_response.n_ddot_at_limit_per_s2,
    );
    put("flight.t_f_limit_s", f.settings.t_f_limit_s);
    if let Some(r) = e.restoration_objective {
        put("flight.restoration_objective", r);
    }
    for (name, r) in [
        ("closed_form", &f.closed_form.inflexion),
        ("full_response", &f.full_response),
    ] {
        l.insert(
            format!("flight.{name}_inflexion{at}"),
            match r.first_zero_crossing_s {
                Some(_) => "inflexion",
                None => "no inflexion",
            }
            .to_string(),
        );
    }

    for (k, x) in d.stability.exponents.iter().enumerate() {
        put(&format!("exponents.{}.real_per_rev", k + 1), x.real_per_rev);
        put(&format!("exponents.{}.imag_per_rev", k + 1), x.imag_per_rev);
        l.insert(
            format!("exponents.{}{at}", k + 1),
            format!("{:?} {}", x.kind, x.ordinal).to_lowercase(),
        );
    }
    for (k, m) in d.modes.iter().enumerate() {
        put(
            &format!("blade_frequencies.{}.per_rev", k + 1),
            m.frequency_per_rev,
        );
        l.insert(
            format!("blade_frequencies.{}{at}", k + 1),
            format!("{:?} {}", m.kind, m.ordinal).to_lowercase(),
        );
    }
    for c in &e.constraints {
        put(&format!("constraints.{}", c.name), c.value);
    }
    object_fields(v, "derivatives_si", at, &f.derivatives)?;
    object_fields(v, "derivatives_paper", at, &f.derivatives_paper)?;
    object_fields(v, "root_loads", at, &d.root_loads.design)?;
    l.insert(format!("feasible{at}"), e.feasible.to_string());
    l.insert(
        format!("needs_restoration{at}"),
        d.needs_restoration.to_string(),
    );

    Ok(())
}

/// Evaluates the baseline design of the study file and curates its results.
pub(crate) fn curate(case: &Case) -> Result<Golden, String> {
    let text = std::fs::read_to_string(&case.study).map_err(|e| e.to_string())?;
    let spec = StudySpec::from_toml_str(&text).map_err(|e| e.to_string())?;
    // As `rotor-worker evaluate STUDY.toml` without `--set`.
    let design = design_values(&spec, &BTreeMap::new()).map_err(|e| e.to_string())?;
    let e = evaluate(&spec, &design).map_err(|e| e.to_string())?;
    let mut v = BTreeMap::new();
    let mut l = BTreeMap::new();
    if spec.has_conditions() {
        // Each condition's results, keyed `family.name@condition`.
        for (i, c) in spec.conditions.iter().enumerate() {
            let at = format!("@{}", c.name);
            let one = rotor_api::conditions::condition_evaluation(&spec, &e, i)
                .ok_or_else(|| format!("no evaluation of condition {}", c.name))?;
            curate_evaluation(&one, &at, &mut v, &mut l)?;
        }
    } else {
        curate_evaluation(&e, "", &mut v, &mut l)?;
    }

    if let Some((k, x)) = v.iter().find(|(_, x)| !x.is_finite()) {
        return Err(format!("{k} is {x}"));
    }
    let bits = match case.comparison {
        Comparison::Tolerance => BTreeMap::new(),
        Comparison::Bitwise => v
            .iter()
            .map(|(k, x)| (k.clone(), format!("{:#018x}", x.to_bits())))
            .collect(),
    };
    Ok(Golden {
        about: format!(
            "Golden results of the baseline design (physics/tests/golden.rs); rewrite with `{BLESS_COMMAND}`"
        ),
        study: relative_to_repo(&case.study),
        comparison: case.comparison,
        labels: l,
        values: v,
        bits,
    })
}
