//! `rotor-worker modes STUDY.toml [--set NAME=VALUE ...] [--json]`.

use super::{StudyArgs, print_json, print_text};
use rotor_physics::blade::{ModesReport, rotating_modes};
use rotor_physics::setup::{blade::modes_options, designed_blade};

/// Solves the designed blade's coupled rotating modes and prints them.
pub fn run(args: &StudyArgs) -> anyhow::Result<()> {
    let (spec, values) = args.load()?;
    let blade = designed_blade(&spec, &values)?;
    let modes = rotating_modes(&blade.designed, &modes_options(&spec))?;
    let omega = spec.aircraft.tip_speed_m_s / spec.aircraft.radius_m;
    let mut report = ModesReport::new(&modes, &blade.designed, omega);
    if let Some(t) = &blade.tuning {
        report = report.with_tuning(t);
    }
    if args.json {
        return print_json(&report);
    }
    let mut text = format!("{}  ({})\n", spec.name, args.study.display());
    for (name, v) in &values {
        text += &format!("  {name} = {v}\n");
    }
    text += &report.table();
    print_text(&text)
}
