//! `rotor-worker trim STUDY.toml [--set NAME=VALUE ...] [--advance-ratio MU] [--json]`.

use clap::Args;

use super::{StudyArgs, print_json, print_text};
use rotor_physics::rotor::{format_report, trim_report};
use rotor_physics::setup::rotor_setup;

/// Arguments of `trim` (and of the analyses that start from a trim).
#[derive(Debug, Args)]
pub struct TrimArgs {
    #[command(flatten)]
    pub study: StudyArgs,
    /// Advance ratio μ instead of the study's flight condition (0 to 0.5).
    #[arg(long)]
    pub advance_ratio: Option<f64>,
}

impl TrimArgs {
    /// The rotor set-up the arguments select.
    pub fn setup(&self) -> anyhow::Result<rotor_physics::setup::RotorSetup> {
        let (spec, values) = self.study.load()?;
        let mut setup = rotor_setup(&spec, &values)?;
        if let Some(mu) = self.advance_ratio {
            anyhow::ensure!(
                (0.0..=0.5).contains(&mu),
                "--advance-ratio {mu}: must be within 0 to 0.5"
            );
            setup.aircraft.advance_ratio = mu;
        }
        Ok(setup)
    }
}

/// Trims the designed rotor and prints the trim state, harmonics and loads.
pub fn run(args: &TrimArgs) -> anyhow::Result<()> {
    let s = args.setup()?;
    let report = trim_report(&s.model, &s.aircraft, &s.numerics)?;
    if args.study.json {
        return print_json(&report);
    }
    print_text(&format_report(&report))
}
