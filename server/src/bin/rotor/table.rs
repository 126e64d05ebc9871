//! The table of designs that `rotor run` and `rotor show` print.

use rotor_api::StudySpec;
use rotor_api::study::is_parameter_path;
use rotor_api::views::DesignView;

/// One line per design: index, phase, state, feasibility, objective, the design
/// variables (and a sweep's study-file parameters) and the largest constraint with
/// its name. With several flight conditions, the objective at each condition
/// (ζ_P, `obj@NAME`) follows the objective, side by side.
pub fn print_table(spec: &StudySpec, designs: &[DesignView]) {
    let names: Vec<&str> = spec
        .design_variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    let paths: Vec<&str> = spec
        .sweep
        .iter()
        .flat_map(|s| s.parameter_names())
        .filter(|n| is_parameter_path(n))
        .collect();
    let mut head = format!(
        "{:>4} {:<13} {:<9} {:>5} {:>14}",
        "k", "phase", "state", "feas", "objective"
    );
    let conditions: Vec<&str> = spec.conditions.iter().map(|c| c.name.as_str()).collect();
    for c in &conditions {
        head.push_str(&format!(" {:>14}", format!("obj@{c}")));
    }
    for n in &names {
        head.push_str(&format!(" {n:>12}"));
    }
    for p in &paths {
        head.push_str(&format!(" {p:>12}"));
    }
    head.push_str(&format!(" {:>11}  {}", "max g", "of"));
    println!("{head}");
    for d in designs {
        let mut line = format!(
            "{:>4} {:<13} {:<9} {:>5} {:>14}",
            d.index,
            d.phase,
            d.state,
            d.feasible
                .map(|f| if f { "yes" } else { "no" })
                .unwrap_or("-"),
            d.objective
                .map(|f| format!("{f:.6e}"))
                .unwrap_or_else(|| "-".into())
        );
        for c in &conditions {
            match d.condition_objectives.as_ref().and_then(|m| m.get(*c)) {
                Some(z) => line.push_str(&format!(" {z:>14.6e}")),
                None => line.push_str(&format!(" {:>14}", "-")),
            }
        }
        for n in &names {
            line.push_str(&format!(
                " {:>12.6}",
                d.variables.get(*n).copied().unwrap_or(f64::NAN)
            ));
        }
        for p in &paths {
            let w = p.len().max(12);
            let v = d.parameters.get(*p).copied().unwrap_or(f64::NAN);
            line.push_str(&format!(" {v:>w$.6}"));
        }
        // The most violated (or least satisfied) constraint, by name.
        let worst = d
            .constraints
            .as_ref()
            .and_then(|c| c.iter().max_by(|a, b| a.1.total_cmp(b.1)));
        match worst {
            Some((name, g)) => line.push_str(&format!(" {g:>11.3e}  {name}")),
            None => line.push_str(&format!(" {:>11}", "-")),
        }
        println!("{line}");
        if let Some(f) = &d.failure {
            println!("       failed: {f}");
        }
    }
}
