//! The single-analysis commands of `rotor-worker`: each runs one physics module
//! on a study file and prints a table (or JSON with `--json`), like OpenFAST's
//! module drivers.

mod evaluate;
mod modes;
mod stability;
mod trim;

pub use trim::TrimArgs;

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use rotor_api::StudySpec;

use rotor_physics::setup::{
    DesignValues, SetupError, design_values, split_assignments, values::parse_assignments,
};

/// A single analysis on a study file.
#[derive(Debug, Subcommand)]
pub enum AnalysisCommand {
    /// Coupled rotating blade modes: frequencies (per rev, Hz), labels, energy shares.
    Modes(StudyArgs),
    /// Coupled propulsive trim: controls, attitude, inflow, harmonics, root and hub loads.
    Trim(TrimArgs),
    /// Floquet stability of the trimmed rotor: characteristic exponents per mode.
    Stability(TrimArgs),
    /// The complete design evaluation: derivatives, eigen pairs, T_F, root loads,
    /// exponents, objective, constraints, feasibility.
    Evaluate(StudyArgs),
}

/// The arguments every analysis takes.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study file (TOML).
    pub study: PathBuf,
    /// Set a design variable by name, e.g. `--set gj=0.9`, or a number of the study
    /// file by its dotted path, e.g. `--set rotor.lock_number=7.1` or
    /// `--set rotor.sections.tuned.torsion_frequency=3.6` (repeatable); the rest
    /// stays as the study file gives it.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// With several flight conditions (`[[conditions]]`): analyse this one alone
    /// (`evaluate` without it evaluates all of them).
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
}

impl StudyArgs {
    /// The study (with the `--set` study-file parameters applied) and the design
    /// values the arguments select.
    pub fn load(&self) -> anyhow::Result<(StudySpec, DesignValues)> {
        let text = std::fs::read_to_string(&self.study)
            .with_context(|| format!("reading {}", self.study.display()))?;
        let spec = StudySpec::from_toml_str(&text)
            .map_err(|e| anyhow::anyhow!("{}: {e}", self.study.display()))?;
        let (variables, parameters) = split_assignments(parse_assignments(&self.set)?);
        let mut spec = spec
            .with_parameters(&parameters)
            .map_err(SetupError::Parameter)?;
        if let Some(name) = &self.condition {
            let names: Vec<&str> = spec.conditions.iter().map(|c| c.name.as_str()).collect();
            let i = spec.condition_index(name).ok_or_else(|| {
                if names.is_empty() {
                    anyhow::anyhow!("--condition {name}: the study has one [flight] condition")
                } else {
                    anyhow::anyhow!(
                        "--condition {name}: no such condition; the study has {}",
                        names.join(", ")
                    )
                }
            })?;
            spec = spec
                .at_condition(i)
                .ok_or_else(|| anyhow::anyhow!("--condition {name}: no such condition"))?;
        }
        let values = design_values(&spec, &variables)?;
        Ok((spec, values))
    }
}

/// Runs one analysis command, printing to standard output.
pub fn run(command: &AnalysisCommand) -> anyhow::Result<()> {
    match command {
        AnalysisCommand::Modes(args) => modes::run(args),
        AnalysisCommand::Trim(args) => trim::run(args),
        AnalysisCommand::Stability(args) => stability::run(args),
        AnalysisCommand::Evaluate(args) => evaluate::run(args),
    }
}

/// Prints `value` as pretty JSON.
pub(crate) fn print_json<T: serde::Serialize>(value: &T) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    print_text(&text)
}

/// Writes `text` to standard output; a closed pipe (`| head`) is not an error.
pub(crate) fn print_text(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// The process exit code for a command's result; errors go to standard error as
/// one line with their causes (`error: reading x.toml: No such file ...`).
pub fn exit_code(result: anyhow::Result<()>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
