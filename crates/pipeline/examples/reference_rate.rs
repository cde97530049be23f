//! How far the figures are from converged in the reference's build rate (the table of
//! `docs/method/reaction.md`, "How far the figures are from converged"):
//! `cargo run --release -p walkspec-pipeline --example reference_rate -- [RATE...]`
//! (default 500 1000 2000 4000 8000 Hz; the last is the reference the others are compared
//! with).
//!
//! The points: every third dense point of `fixtures/sweeps/fig7.ron` and `fig8.ron` and
//! every sixth of `fig9.ron`, at the default and at the paper's timing (43 each). Per rate
//! and gait set: the median, 90th and 99th percentile and the largest relative difference
//! of the steady window's peak torques and powers (three joints) from the last rate's, over
//! the points that ran at both; then the five largest, named. A point that fails at a rate is
//! listed with its error.

use std::collections::BTreeMap;

use walkspec_pipeline::{Inputs, SweepSpec, Workspace, expand, run_point};

/// (sweep, step between the points taken).
const SWEEPS: [(&str, usize); 3] = [("fig7", 3), ("fig8", 3), ("fig9", 6)];
const FIGURES: [&str; 6] = ["T_hip", "T_knee", "T_ankle", "P_hip", "P_knee", "P_ankle"];

/// (sweep, gait set, point index) -> the six steady peaks [N m, W].
type Peaks = BTreeMap<(&'static str, &'static str, usize), [f64; 6]>;

fn peaks_at(rate: f64) -> Peaks {
    let mut base = Inputs::huang1999();
    base.reference.rate = rate;
    let mut ws = Workspace::new(&base);
    let mut out = Peaks::new();
    for (name, every) in SWEEPS {
        let path = format!("fixtures/sweeps/{name}.ron");
        let text = std::fs::read_to_string(&path).expect("run from the workspace root");
        let spec = SweepSpec::from_ron_str(&text).expect("a valid sweep");
        let points = expand(&spec, true).expect("expands");
        for set in ["default", "paper"] {
            for i in (0..points.len()).step_by(every) {
                let mut p = points[i].clone();
                if set == "paper" {
                    p.walk = p.walk.paper_timing();
                }
                match run_point(&mut ws, &base, &p) {
                    Ok(s) => {
                        let k = &s.steady;
                        let v = [
                            k[0].peak_torque,
                            k[1].peak_torque,
                            k[2].peak_torque,
                            k[0].peak_power,
                            k[1].peak_power,
                            k[2].peak_power,
                        ];
                        out.insert((name, set, i), v);
                    }
                    Err(e) => println!("{rate} Hz: {name} {set} {i}: {e}"),
                }
            }
        }
    }
    out
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("RATE is a number [Hz]"))
        .collect();
    let rates = if args.is_empty() {
        vec![500.0, 1000.0, 2000.0, 4000.0, 8000.0]
    } else {
        args
    };
    let runs: Vec<Peaks> = rates.iter().map(|&r| peaks_at(r)).collect();
    let reference = runs.last().expect("at least one rate");
    for (rate, run) in rates.iter().zip(&runs).take(rates.len() - 1) {
        for set in ["default", "paper"] {
            let mut diffs: Vec<(f64, String)> = Vec::new();
            for (key, want) in reference.iter().filter(|(k, _)| k.1 == set) {
                if let Some(got) = run.get(key) {
                    for (j, (g, w)) in got.iter().zip(want).enumerate() {
                        let label = format!("{} {} {} {}", key.0, key.1, key.2, FIGURES[j]);
                        diffs.push(((g - w).abs() / w.abs(), label));
                    }
                }
            }
            diffs.sort_by(|a, b| a.0.total_cmp(&b.0));
            let n = diffs.len();
            if n == 0 {
                continue;
            }
            let q = |p: f64| diffs[((p * n as f64) as usize).min(n - 1)].0;
            println!(
                "{rate} Hz against {} Hz, {set} timing ({n} peaks): median {:.1e}, p90 {:.1e}, p99 {:.1e}, max {:.1e}",
                rates[rates.len() - 1],
                q(0.5),
                q(0.9),
                q(0.99),
                diffs[n - 1].0
            );
            for (d, label) in diffs.iter().rev().take(5) {
                println!("    {d:.2e} {label}");
            }
        }
    }
}
