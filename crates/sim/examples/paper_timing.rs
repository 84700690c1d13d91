//! Wall time of the paper's comparison: all methods of `scenarios/paper.json`, simulated and
//! summarised, without writing files (the files and figures are timed separately).
//!
//! `cargo run --release -p rbd-sim --example paper_timing [SCENARIO]`

use std::time::Instant;

use rbd_sim::{Prepared, Scenario, run};

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| format!("{}/../../scenarios/paper.json", env!("CARGO_MANIFEST_DIR")));
    let scenario = match Scenario::from_file(&path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let methods = scenario.methods.clone();
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        let prepared = match Prepared::new(scenario.clone(), &path) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("error: {e}");
                std::process::exit(1);
            }
        };
        let mut steps = 0;
        for &m in &methods {
            match run(&prepared, m, None, None) {
                Ok(r) => steps += r.summary.steps,
                Err(e) => {
                    eprintln!("error: {e}");
                    std::process::exit(1);
                }
            }
        }
        let elapsed = start.elapsed().as_secs_f64();
        best = best.min(elapsed);
        println!(
            "{} methods, {steps} steps: {:.1} ms ({:.2} µs per step)",
            methods.len(),
            elapsed * 1e3,
            elapsed * 1e6 / steps as f64
        );
    }
    println!("best of 5: {:.1} ms", best * 1e3);
}
