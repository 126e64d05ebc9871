//! An analytic external analysis for the service tests (reads the worker's JSON on
//! stdin, writes objective and constraints on stdout).
//!
//! f(x) = (x_1 − 1)² + (x_2 − 2)² + (x_3 + 0.5)², g_1(x) = |x|²/4 − 1 ≤ 0: the nearest
//! point of the ball |x| ≤ 2 to c = (1, 2, −0.5), i.e. x* = 2c/|c|,
//! f* = (|c| − 2)² = (√5.25 − 2)².
//!
//! `--sleep-ms N` waits N ms before answering (to kill workers mid-job);
//! `--noop` answers f = 0 with no constraints at once (the benchmark);
//! `--extreme-at K V` answers f = g = V (e.g. -1e308) for design K.

use std::io::Read;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut input = String::new();
    if std::io::stdin().read_to_string(&mut input).is_err() {
        std::process::exit(3);
    }
    if args.iter().any(|a| a == "--noop") {
        println!("{{\"objective\": 0.0, \"constraints\": []}}");
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--sleep-ms")
        && let Some(ms) = args.get(i + 1).and_then(|s| s.parse::<u64>().ok())
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
    let v: serde_json::Value = match serde_json::from_str(&input) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("bad input: {e}");
            std::process::exit(2);
        }
    };
    if let Some(i) = args.iter().position(|a| a == "--extreme-at")
        && let (Some(k), Some(value)) = (
            args.get(i + 1).and_then(|s| s.parse::<i64>().ok()),
            args.get(i + 2).and_then(|s| s.parse::<f64>().ok()),
        )
        && v["design_index"].as_i64() == Some(k)
    {
        println!(
            "{}",
            serde_json::json!({"objective": value, "constraints": [value]})
        );
        return;
    }
    let x = |n: &str| v["variables"][n].as_f64().unwrap_or(f64::NAN);
    let (x1, x2, x3) = (x("x1"), x("x2"), x("x3"));
    let f = (x1 - 1.0).powi(2) + (x2 - 2.0).powi(2) + (x3 + 0.5).powi(2);
    let g = (x1 * x1 + x2 * x2 + x3 * x3) / 4.0 - 1.0;
    println!(
        "{}",
        serde_json::json!({"objective": f, "constraints": [g], "diagnostics": {"radius": (4.0 * (g + 1.0)).sqrt()}})
    );
}
