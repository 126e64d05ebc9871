//! `rotor plot DB [--study ID] [--out DIR]` (or `--server URL`): the iteration
//! histories of a study as SVG figures, in the form of Celi's Figs. 2-8: the
//! objective (filled markers: infeasible designs, as in the paper), the design
//! variables, every constraint g, and, when the built-in analysis produced them,
//! T_F (Fig. 5), the lag-mode exponents (Fig. 6), the root-load ratios (Fig. 7)
//! and the short-period and phugoid poles of all designs (Fig. 8). A sweep study
//! also gets one figure per swept parameter (`plot_sweep.rs`).

use plotters::prelude::*;
use rotor_api::Evaluation;
use rotor_api::StudySpec;
use rotor_api::client::Client;
use rotor_api::diagnostics::{Diagnostics, ModeKind};
use rotor_api::views::{DesignView, ExportView, StudySummary};
use std::path::{Path, PathBuf};

use crate::local::Source;

#[derive(clap::Args)]
pub struct PlotArgs {
    #[command(flatten)]
    source: Source,
    /// The study to plot (default: the newest).
    #[arg(long)]
    study: Option<String>,
    /// Directory for the figures (default: `<db stem>-plots`, or `plots`).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn plot(a: PlotArgs) -> anyhow::Result<()> {
    let out = a.out.clone().unwrap_or_else(|| match &a.source.db {
        Some(db) => PathBuf::from(format!(
            "{}-plots",
            db.file_stem().and_then(|s| s.to_str()).unwrap_or("study")
        )),
        None => PathBuf::from("plots"),
    });
    a.source
        .read(|client, _| plot_study(client, a.study.as_deref(), &out))
}

/// One design's numbers for the figures.
struct Point {
    index: f64,
    feasible: bool,
    design: DesignView,
    /// The built-in analysis's diagnostics, typed (sections it lacks are None).
    diagnostics: Diagnostics,
    /// With several flight conditions: each condition's diagnostics, by name.
    conditions: Vec<(String, Diagnostics)>,
}

impl Point {
    /// The diagnostics of condition `c` (`None`: the study's only one).
    fn at(&self, c: Option<&str>) -> Option<&Diagnostics> {
        match c {
            None => Some(&self.diagnostics),
            Some(c) => self.conditions.iter().find(|(n, _)| n == c).map(|(_, d)| d),
        }
    }
}

/// The sections a history figure draws: the one condition (`None`, no suffix), or
/// each of several (`Some(name)`, series named `… at name`).
fn sections(spec: &StudySpec) -> Vec<(Option<String>, String)> {
    if spec.has_conditions() {
        spec.conditions
            .iter()
            .map(|c| (Some(c.name.clone()), format!(" at {}", c.name)))
            .collect()
    } else {
        vec![(None, String::new())]
    }
}

fn plot_study(client: &Client, study: Option<&str>, out: &Path) -> anyhow::Result<()> {
    let studies: Vec<StudySummary> = client
        .get_json("/v1/studies")
        .map_err(|e| anyhow::anyhow!("listing the studies: {e}"))?;
    let id = match study {
        Some(s) => s.to_string(),
        None => studies
            .last()
            .map(|s| s.id.clone())
            .ok_or_else(|| anyhow::anyhow!("the database holds no study"))?,
    };
    let export: ExportView = client
        .get_json(&format!("/v1/studies/{id}/export?format=json"))
        .map_err(|e| anyhow::anyhow!("study {id}: {e}"))?;
    let spec: StudySpec = export.spec;
    let designs = client
        .designs(&id)
        .map_err(|e| anyhow::anyhow!("designs: {e}"))?;
    let mut points = Vec::new();
    for d in designs.into_iter().filter(|d| d.objective.is_some()) {
        let full: DesignView = client
            .get_json(&format!("/v1/studies/{id}/designs/{}", d.index))
            .map_err(|e| anyhow::anyhow!("design {}: {e}", d.index))?;
        let evaluation: Option<Evaluation> = full
            .evaluation
            .map(serde_json::from_value)
            .transpose()
            .map_err(|e| anyhow::anyhow!("design {}: its evaluation: {e}", d.index))?;
        let mut conditions = Vec::new();
        let diagnostics = match &evaluation {
            Some(e) if spec.has_conditions() => {
                for c in e.diagnostics["conditions"].as_array().into_iter().flatten() {
                    let name = c["name"].as_str().unwrap_or("?").to_string();
                    conditions.push((name, Diagnostics::read(&c["diagnostics"])));
                }
                Diagnostics::default()
            }
            Some(e) => Diagnostics::read(&e.diagnostics),
            None => Diagnostics::default(),
        };
        for (at, dg) in std::iter::once(("", &diagnostics))
            .chain(conditions.iter().map(|(n, d)| (n.as_str(), d)))
        {
            for (section, why) in &dg.unparsed {
                eprintln!(
                    "design {}{at}: diagnostics `{section}` not plotted: {why}",
                    d.index
                );
            }
        }
        points.push(Point {
            index: d.index as f64,
            feasible: d.feasible == Some(true),
            diagnostics,
            conditions,
            design: d,
        });
    }
    anyhow::ensure!(!points.is_empty(), "study {id} has no evaluated design yet");
    std::fs::create_dir_all(out)?;
    let mut written = Vec::new();
    let mut figure = |name: &str, f: &dyn Fn(&Path) -> anyhow::Result<()>| -> anyhow::Result<()> {
        let path = out.join(name);
        f(&path)?;
        written.push(path);
        Ok(())
    };
    let title = |what: &str| format!("{} — {what}", spec.name);

    let objective = match spec.analysis {
        rotor_api::study::AnalysisChoice::Builtin => "phugoid real part ζ_P (1/s)",
        _ => "objective",
    };
    let sections = sections(&spec);
    figure("objective.svg", &|p| {
        let mut lines = vec![Line::of(&points, "objective", |q| q.design.objective)];
        // Several flight conditions: ζ_P at each, side by side.
        for c in &spec.conditions {
            lines.push(Line::of(&points, &format!("at {}", c.name), |q| {
                q.design
                    .condition_objectives
                    .as_ref()
                    .and_then(|m| m.get(&c.name).copied())
            }));
        }
        history(
            p,
            &title("objective (Fig. 2; filled: infeasible)"),
            objective,
            &lines,
            &[],
            true,
        )
    })?;
    let has = |f: &dyn Fn(&Diagnostics) -> bool| {
        points.iter().any(|q| {
            sections
                .iter()
                .any(|(c, _)| q.at(c.as_deref()).is_some_and(f))
        })
    };
    figure("variables.svg", &|p| {
        // Figs. 3-4 (offsets, GJ) in one.
        let lines: Vec<Line> = spec
            .design_variables
            .iter()
            .map(|v| {
                Line::of(&points, &v.name, |q| {
                    q.design.variables.get(&v.name).copied()
                })
            })
            .collect();
        history(p, &title("design variables"), "value", &lines, &[], false)
    })?;
    figure("constraints.svg", &|p| {
        let names: Vec<String> = points[0]
            .design
            .constraints
            .iter()
            .flat_map(|c| c.keys().cloned())
            .collect();
        let lines: Vec<Line> = names
            .iter()
            .map(|n| {
                Line::of(&points, n, |q| {
                    q.design
                        .constraints
                        .as_ref()
                        .and_then(|c| c.get(n).copied())
                })
            })
            .collect();
        history(
            p,
            &title("constraints (g ≤ 0)"),
            "g",
            &lines,
            &[(0.0, "g = 0")],
            false,
        )
    })?;
    if has(&|d| d.t_f_s.is_some()) {
        figure("t_f.svg", &|p| {
            let limit = spec.constraints.t_f_limit_s;
            let lines: Vec<Line> = sections
                .iter()
                .map(|(c, at)| {
                    Line::of(&points, &format!("T_F{at}"), |q| {
                        q.at(c.as_deref()).and_then(|d| d.t_f_s)
                    })
                })
                .collect();
            history(
                p,
                &title("time to the inflexion point (Fig. 5)"),
                "T_F (s)",
                &lines,
                &[(limit, "limit")],
                true,
            )
        })?;
    }
    if has(&|d| d.stability.is_some()) {
        figure("lag_modes.svg", &|p| {
            let mut lines = Vec::new();
            for (c, at) in &sections {
                for ordinal in [1, 2] {
                    lines.push(Line::of(&points, &format!("lag {ordinal}{at}"), |q| {
                        q.at(c.as_deref())
                            .and_then(|d| d.exponent(ModeKind::Lag, ordinal))
                            .map(|e| e.real_per_rev)
                    }));
                }
            }
            history(
                p,
                &title("lag-mode exponents (Fig. 6)"),
                "real part (1/rev)",
                &lines,
                &[(0.0, "neutral")],
                true,
            )
        })?;
    }
    if has(&|d| d.root_loads.is_some()) {
        figure("root_loads.svg", &|p| {
            let limits = match points.iter().find_map(|q| {
                sections
                    .iter()
                    .find_map(|(c, _)| q.at(c.as_deref()).and_then(|d| d.root_loads.as_ref()))
            }) {
                Some(r) => vec![
                    (1.0 + r.delta_m_y, "1 + ΔM_y"),
                    (1.0 + r.delta_m_x, "1 + ΔM_x"),
                ],
                None => Vec::new(),
            };
            history(
                p,
                &title("peak-to-peak root loads / baseline (Fig. 7)"),
                "ratio",
                &sections
                    .iter()
                    .flat_map(|(c, at)| {
                        [
                            Line::of(&points, &format!("flap bending M_yR{at}"), |q| {
                                q.at(c.as_deref())
                                    .and_then(|d| d.root_loads.as_ref())
                                    .map(|r| r.flap_bending_ratio)
                            }),
                            Line::of(&points, &format!("torsion M_xR{at}"), |q| {
                                q.at(c.as_deref())
                                    .and_then(|d| d.root_loads.as_ref())
                                    .map(|r| r.torsion_ratio)
                            }),
                        ]
                    })
                    .collect::<Vec<_>>(),
                &limits,
                true,
            )
        })?;
    }
    if points.iter().any(|q| q.diagnostics.flight.is_some()) {
        figure("poles.svg", &|p| {
            poles(p, &title("flight-mechanics poles (Fig. 8)"), &points)
        })?;
    }
    let records: Vec<&DesignView> = points.iter().map(|q| &q.design).collect();
    written.extend(crate::plot_sweep::figures(&spec, &records, out)?);
    for w in &written {
        println!("{}", w.display());
    }
    Ok(())
}

/// One line of a history plot: (design index, value, feasible).
struct Line {
    name: String,
    points: Vec<(f64, f64, bool)>,
}

impl Line {
    fn of(points: &[Point], name: &str, value: impl Fn(&Point) -> Option<f64>) -> Line {
        Line {
            name: name.to_string(),
            points: points
                .iter()
                .filter_map(|q| {
                    value(q)
                        .filter(|v| v.is_finite())
                        .map(|v| (q.index, v, q.feasible))
                })
                .collect(),
        }
    }
}

/// The series colours, in order (shared with the sweep figures).
pub(crate) const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The padded axis range of the finite `values` ((−1, 1) if there are none).
pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo {
        0.08 * (hi - lo)
    } else {
        0.1 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

/// A history plot: each line against the design index, markers filled for
/// infeasible designs when `mark_feasibility`, horizontal reference lines.
fn history(
    path: &Path,
    title: &str,
    y_desc: &str,
    lines: &[Line],
    refs: &[(f64, &str)],
    mark_feasibility: bool,
) -> anyhow::Result<()> {
    let root = SVGBackend::new(path, (900, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let x_max = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let (y0, y1) = range(
        lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.1))
            .chain(refs.iter().map(|r| r.0)),
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..x_max + 0.5, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("design")
        .y_desc(y_desc)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .draw()?;
    for (k, (value, label)) in refs.iter().enumerate() {
        let style = ShapeStyle::from(&BLACK.mix(0.5)).stroke_width(1);
        chart
            .draw_series(LineSeries::new(
                vec![(-0.5, *value), (x_max + 0.5, *value)],
                style,
            ))?
            .label(format!("{label} ({value})"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], BLACK.mix(0.5 - 0.1 * k as f64))
            });
    }
    for (k, line) in lines.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                line.points.iter().map(|p| (p.0, p.1)),
                color.stroke_width(2),
            ))?
            .label(line.name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        chart.draw_series(line.points.iter().map(|&(x, y, feasible)| {
            let filled = mark_feasibility && !feasible;
            Circle::new(
                (x, y),
                4,
                if filled {
                    color.filled()
                } else {
                    color.stroke_width(1)
                },
            )
        }))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()?;
    Ok(())
}

/// The two identified flight modes.
#[derive(Clone, Copy)]
enum FlightModeName {
    ShortPeriod,
    Phugoid,
}

/// The short-period and phugoid roots of every design in the s plane.
fn poles(path: &Path, title: &str, points: &[Point]) -> anyhow::Result<()> {
    let roots = |q: &Point, mode: FlightModeName| -> Vec<(f64, f64)> {
        q.diagnostics
            .flight
            .as_ref()
            .map(|f| {
                let m = match mode {
                    FlightModeName::ShortPeriod => &f.modes.short_period,
                    FlightModeName::Phugoid => &f.modes.phugoid,
                };
                m.roots.iter().map(|r| (r.re, r.im)).collect()
            })
            .unwrap_or_default()
    };
    let all: Vec<(f64, f64)> = points
        .iter()
        .flat_map(|q| {
            roots(q, FlightModeName::ShortPeriod)
                .into_iter()
                .chain(roots(q, FlightModeName::Phugoid))
        })
        .collect();
    let (x0, x1) = range(all.iter().map(|p| p.0).chain([0.0]));
    let (y0, y1) = range(all.iter().map(|p| p.1));
    let root = SVGBackend::new(path, (900, 620)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("real part (1/s)")
        .y_desc("imaginary part (rad/s)")
        .draw()?;
    chart.draw_series(LineSeries::new(vec![(0.0, y0), (0.0, y1)], BLACK.mix(0.5)))?;
    for (k, (mode, label)) in [
        (FlightModeName::ShortPeriod, "short period"),
        (FlightModeName::Phugoid, "phugoid"),
    ]
    .into_iter()
    .enumerate()
    {
        let color = COLORS[k];
        let of = |feasible: bool| {
            points
                .iter()
                .filter(move |q| q.feasible == feasible)
                .flat_map(move |q| roots(q, mode))
        };
        chart
            .draw_series(of(true).map(|p| Circle::new(p, 4, color.stroke_width(1))))?
            .label(format!("{label}, feasible"))
            .legend(move |(x, y)| Circle::new((x + 9, y), 4, color.stroke_width(1)));
        chart
            .draw_series(of(false).map(|p| Cross::new(p, 4, color.stroke_width(1))))?
            .label(format!("{label}, infeasible"))
            .legend(move |(x, y)| Cross::new((x + 9, y), 4, color.stroke_width(1)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    root.present()?;
    Ok(())
}
