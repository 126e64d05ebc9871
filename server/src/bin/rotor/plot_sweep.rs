//! `rotor plot` on a sweep study: one SVG per swept parameter, `sweep_<name>.svg`
//! (dots of the path become `_`), with the objective (top) and every constraint g
//! (bottom) of each evaluated design against the parameter's value; filled
//! markers are infeasible designs.

use plotters::prelude::*;
use rotor_api::StudySpec;
use rotor_api::views::DesignView;
use std::path::{Path, PathBuf};

use crate::plot::{COLORS, range};

/// The file name of parameter `name`'s figure.
pub fn file_name(name: &str) -> String {
    let safe: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("sweep_{safe}.svg")
}

/// The value of sweep parameter `name` in design `d` (a design variable or a
/// study-file parameter).
fn value_of(d: &DesignView, name: &str) -> Option<f64> {
    d.variables
        .get(name)
        .or_else(|| d.parameters.get(name))
        .copied()
}

/// Writes one figure per sweep parameter into `out`; returns their paths.
pub fn figures(
    spec: &StudySpec,
    designs: &[&DesignView],
    out: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let Some(sweep) = &spec.sweep else {
        return Ok(Vec::new());
    };
    let mut written = Vec::new();
    for name in sweep.parameter_names() {
        let path = out.join(file_name(name));
        figure(&path, spec, name, designs)?;
        written.push(path);
    }
    Ok(written)
}

/// (parameter value, y, feasible) of every design with both.
type Series = Vec<(f64, f64, bool)>;

fn series(designs: &[&DesignView], name: &str, y: impl Fn(&DesignView) -> Option<f64>) -> Series {
    designs
        .iter()
        .filter_map(|d| {
            let x = value_of(d, name)?;
            let v = y(d).filter(|v| v.is_finite())?;
            Some((x, v, d.feasible == Some(true)))
        })
        .collect()
}

fn figure(
    path: &Path,
    spec: &StudySpec,
    name: &str,
    designs: &[&DesignView],
) -> anyhow::Result<()> {
    let objective = series(designs, name, |d| d.objective);
    let cnames: Vec<String> = designs
        .iter()
        .find_map(|d| d.constraints.as_ref())
        .map(|c| c.keys().cloned().collect())
        .unwrap_or_default();
    let constraints: Vec<(String, Series)> = cnames
        .iter()
        .map(|c| {
            let s = series(designs, name, |d| d.constraints.as_ref()?.get(c).copied());
            (c.clone(), s)
        })
        .collect();
    let (x0, x1) = range(objective.iter().map(|p| p.0));
    let root = SVGBackend::new(path, (900, 820)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(380);
    let y_name = match spec.analysis {
        rotor_api::study::AnalysisChoice::Builtin => "ζ_P (1/s)",
        _ => "objective",
    };
    let panels = [
        (
            &top,
            format!(
                "{} — objective against {name} (filled: infeasible)",
                spec.name
            ),
            y_name,
            vec![("objective".to_string(), objective)],
        ),
        (
            &bottom,
            format!("constraints (g ≤ 0) against {name}"),
            "g",
            constraints,
        ),
    ];
    for (area, title, y_desc, lines) in panels {
        let refs: &[f64] = if y_desc == "g" { &[0.0] } else { &[] };
        let (y0, y1) = range(
            lines
                .iter()
                .flat_map(|(_, s)| s.iter().map(|p| p.1))
                .chain(refs.iter().copied()),
        );
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart.configure_mesh().x_desc(name).y_desc(y_desc).draw()?;
        for r in refs {
            chart.draw_series(LineSeries::new(vec![(x0, *r), (x1, *r)], BLACK.mix(0.5)))?;
        }
        for (k, (label, s)) in lines.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            chart
                .draw_series(s.iter().map(|&(x, y, feasible)| {
                    let style = if feasible {
                        color.stroke_width(1)
                    } else {
                        color.filled()
                    };
                    Circle::new((x, y), 4, style)
                }))?
                .label(label.clone())
                .legend(move |(x, y)| Circle::new((x + 9, y), 4, color.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn file_names_are_safe() {
        assert_eq!(super::file_name("gj"), "sweep_gj.svg");
        assert_eq!(
            super::file_name("rotor.sections.distribution.gj[2]"),
            "sweep_rotor_sections_distribution_gj_2_.svg"
        );
    }
}
