//! `rotor-worker stability STUDY.toml [--set NAME=VALUE ...] [--advance-ratio MU] [--json]`.

use serde::Serialize;

use super::{TrimArgs, print_json, print_text};
use rotor_physics::rotor::trim;
use rotor_physics::setup::analysis::{rotor_speed, stability_options};
use rotor_physics::stability::{StabilityReport, stability_at_trim};

/// What `stability --json` prints: the flight condition, the trim's convergence
/// and the report (`exponents[]` with `real_per_rev`, `imag_per_rev`, `kind`,
/// `ordinal`, ...).
#[derive(Debug, Serialize)]
struct StabilityOutput<'a> {
    advance_ratio: f64,
    trim_iterations: usize,
    trim_residual_norm: f64,
    #[serde(flatten)]
    report: &'a StabilityReport,
}

/// Trims the designed rotor and prints the Floquet exponents of its modes.
pub fn run(args: &TrimArgs) -> anyhow::Result<()> {
    let (spec, _) = args.study.load()?;
    let s = args.setup()?;
    let t = trim(&s.model, &s.aircraft, &s.numerics, None)?;
    let report = stability_at_trim(
        &s.model,
        &s.aircraft,
        &t.state,
        rotor_speed(&spec),
        &stability_options(&spec),
    )?;
    if args.study.json {
        return print_json(&StabilityOutput {
            advance_ratio: s.aircraft.advance_ratio,
            trim_iterations: t.iterations,
            trim_residual_norm: t.residual_norm,
            report: &report,
        });
    }
    let text = format!(
        "{}  ({}), μ = {}\n{}",
        spec.name,
        args.study.study.display(),
        s.aircraft.advance_ratio,
        report.to_text()
    );
    print_text(&text)
}
