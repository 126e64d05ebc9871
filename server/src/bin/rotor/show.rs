//! `rotor show DB [--study ID] [--json | --csv]`: what a database holds, read
//! through an in-process coordinator (no workers start, nothing is evaluated);
//! `rotor show --server URL ...`: the same from a running coordinator. Without
//! `--study`, the list of studies and the designs of the newest.

use anyhow::Context;
use rotor_api::client::Client;
use rotor_api::views::{ExportView, StudySummary};

use crate::local::Source;
use crate::table::print_table;

#[derive(clap::Args)]
pub struct ShowArgs {
    #[command(flatten)]
    source: Source,
    /// The study to show (default: the newest).
    #[arg(long)]
    study: Option<String>,
    /// The study's export as JSON (study, spec, designs with their evaluations).
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// The study's designs as CSV (one row per design, every constraint).
    #[arg(long)]
    csv: bool,
}

pub fn show(a: ShowArgs) -> anyhow::Result<()> {
    a.source.read(|client, source| print(&a, client, source))
}

fn print(a: &ShowArgs, client: &Client, source: &str) -> anyhow::Result<()> {
    let studies: Vec<StudySummary> = client
        .get_json("/v1/studies")
        .map_err(|e| anyhow::anyhow!("listing the studies: {e}"))?;
    let Some(newest) = studies.last() else {
        println!("{source} holds no study");
        return Ok(());
    };
    let id = a.study.clone().unwrap_or_else(|| newest.id.clone());
    let export = |format: &str| format!("/v1/studies/{id}/export?format={format}");
    if a.csv {
        let text = client
            .get_text(&export("csv"))
            .map_err(|e| anyhow::anyhow!("study {id}: {e}"))?;
        print!("{text}");
        return Ok(());
    }
    let v: serde_json::Value = client
        .get_json(&export("json"))
        .map_err(|e| anyhow::anyhow!("study {id}: {e}"))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "{:<32}  {:<24} {:<10} {:>9}  best feasible",
        "study", "name", "state", "designs"
    );
    for s in &studies {
        println!(
            "{:<32}  {:<24} {:<10} {:>9}  {}",
            s.id,
            s.name,
            s.state,
            format!(
                "{}/{}",
                s.designs_evaluated + s.designs_failed,
                s.designs_total
            ),
            s.best_feasible
                .as_ref()
                .map(|b| format!("design {} ({:.6e})", b.index, b.objective))
                .unwrap_or_else(|| "-".into())
        );
    }
    let export: ExportView =
        serde_json::from_value(v).context("the study's export does not parse")?;
    println!("\nstudy {id} ({}):", export.spec.name);
    print_table(&export.spec, &export.designs);
    Ok(())
}
