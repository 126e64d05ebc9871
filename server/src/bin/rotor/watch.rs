//! Following a study to its end: the progress bar, then the table of designs (or
//! JSON), shared by `rotor run` and `rotor submit --wait`.

use indicatif::{ProgressBar, ProgressStyle};
use rotor_api::StudySpec;
use rotor_api::client::Client;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use crate::table::print_table;

/// How a watch ended.
pub enum Watched {
    /// The study is over; the process exit code (0 finished, 1 failed or cancelled).
    Over(i32),
    /// Ctrl-C: the study goes on (or waits in its database).
    Interrupted,
}

/// Polls study `id` until it is over or `interrupted` is set, showing a progress
/// bar unless `quiet`; then prints the designs (a table and a summary ending with
/// `footer`, or JSON `{"study", "designs"}` with `json`).
pub fn watch(
    client: &Client,
    id: &str,
    spec: &StudySpec,
    quiet: bool,
    json: bool,
    interrupted: &AtomicBool,
    footer: &str,
) -> anyhow::Result<Watched> {
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(spec.design_budget() as u64)
    };
    bar.set_style(ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} designs  {msg}",
    )?);
    let status = loop {
        let s = client
            .study(id)
            .map_err(|e| anyhow::anyhow!("study status: {e}"))?;
        bar.set_position((s.designs_evaluated + s.designs_failed) as u64);
        let best = match &s.best_feasible {
            Some(b) => format!("best {:.6e} (design {}, feasible)", b.objective, b.index),
            None => "no feasible design yet".to_string(),
        };
        bar.set_message(format!(
            "{}  {}  in flight {}",
            s.phase, best, s.designs_in_flight
        ));
        if s.is_over() {
            break s;
        }
        if interrupted.load(Ordering::SeqCst) {
            bar.abandon();
            return Ok(Watched::Interrupted);
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    bar.finish();
    let designs = client
        .designs(id)
        .map_err(|e| anyhow::anyhow!("designs: {e}"))?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({"study": status, "designs": designs})
            )?
        );
    } else {
        print_table(spec, &designs);
        println!();
        println!(
            "study {} {}: {}",
            id,
            status.state,
            status
                .finish_reason
                .as_deref()
                .or(status.error.as_deref())
                .unwrap_or("")
        );
        match &status.best_feasible {
            Some(b) => println!(
                "best feasible design: {} objective {:.9e}",
                b.index, b.objective
            ),
            None => println!("no feasible design"),
        }
        println!("{footer}");
    }
    Ok(Watched::Over(
        if status.state == rotor_api::StudyState::Finished {
            0
        } else {
            1
        },
    ))
}

/// A flag set by Ctrl-C (SIGINT), from a small signal thread of its own.
pub fn interrupt_flag() -> std::sync::Arc<AtomicBool> {
    let flag = std::sync::Arc::new(AtomicBool::new(false));
    let set = flag.clone();
    std::thread::spawn(move || {
        let Ok(rt) = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
        else {
            return;
        };
        if rt.block_on(tokio::signal::ctrl_c()).is_ok() {
            set.store(true, Ordering::SeqCst);
        }
    });
    flag
}
