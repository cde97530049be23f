//! How far the figures are from converged, in the reference's build rate and in the
//! integrator's tolerance:
//!
//! - `cargo run --release -p walkspec-pipeline --example convergence -- rate [RATE...]`:
//!   the table of `docs/method/reaction.md`, "How far the figures are from converged"
//!   (default 500 1000 2000 4000 8000 Hz, `reference.rate`; the last is the reference the
//!   others are compared with; about 50 s).
//! - `cargo run --release -p walkspec-pipeline --example convergence -- integrator [RTOL ATOL]`:
//!   the integrator's error the issue-14 sittings of `docs/performance.md` report, before and
//!   after: the run at `sim.rtol`, `sim.atol` (default: the settings' defaults, 1e-5 and
//!   1e-7) against the tight exact reference (rtol 1e-10, atol 1e-12, the reference
//!   untabulated, `table_step` 0; about 90 s).
//!
//! The points: every third dense point of `fixtures/sweeps/fig7.ron` and `fig8.ron` and
//! every sixth of `fig9.ron`, at the default and at the paper's timing (43 each). Per run
//! and gait set: the median, 90th and 99th percentile and the largest relative difference
//! of the steady window's peak torques and powers (three joints) from the reference's, over
//! the points that ran in both; then the five largest, named. A point that fails in a run is
//! listed with its error.

use std::collections::BTreeMap;

use walkspec_pipeline::{Inputs, SweepPoint, SweepSpec, Workspace, expand, run_point};

/// (sweep, step between the points taken).
const SWEEPS: [(&str, usize); 3] = [("fig7", 3), ("fig8", 3), ("fig9", 6)];
const FIGURES: [&str; 6] = ["T_hip", "T_knee", "T_ankle", "P_hip", "P_knee", "P_ankle"];

/// (sweep, gait set, point index) -> the six steady peaks [N m, W].
type Peaks = BTreeMap<(&'static str, &'static str, usize), [f64; 6]>;

/// A sweep of [`SWEEPS`]: its name, the step between the points taken and its dense points.
type Sweep = (&'static str, usize, Vec<SweepPoint>);

/// The sweeps of [`SWEEPS`], read once for every run. Errors: a sweep file that cannot be
/// read or expanded.
fn sweeps() -> Result<Vec<Sweep>, String> {
    SWEEPS
        .iter()
        .map(|&(name, every)| {
            let path = format!("fixtures/sweeps/{name}.ron");
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("{path}: {e} (run from the workspace root)"))?;
            let spec = SweepSpec::from_ron_str(&text).map_err(|e| format!("{path}: {e}"))?;
            let points = expand(&spec, true).map_err(|e| format!("{path}: {e}"))?;
            Ok((name, every, points))
        })
        .collect()
}

/// The steady peaks of the points taken from `sweeps` under `base`'s settings; `label`
/// names the run in the failures printed.
fn peaks(sweeps: &[Sweep], base: &Inputs, label: &str) -> Peaks {
    let mut ws = Workspace::new(base);
    let mut out = Peaks::new();
    for &(name, every, ref points) in sweeps {
        for set in ["default", "paper"] {
            for i in (0..points.len()).step_by(every) {
                let mut p = points[i].clone();
                if set == "paper" {
                    p.walk = p.walk.paper_timing();
                }
                match run_point(&mut ws, base, &p) {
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
                    Err(e) => println!("{label}: {name} {set} {i}: {e}"),
                }
            }
        }
    }
    out
}

/// Prints, per gait set, the statistics of `run`'s relative differences from `reference`.
fn compare(run: &Peaks, reference: &Peaks, what: &str) {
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
            "{what}, {set} timing ({n} peaks): median {:.2e}, p90 {:.2e}, p99 {:.2e}, max {:.2e}",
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

/// The numbers of `args`, or a message naming the one that is not (`what`: its meaning).
fn numbers(args: &[String], what: &str) -> Result<Vec<f64>, String> {
    args.iter()
        .map(|a| {
            a.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("{what}: {a:?} is not a positive number"))
        })
        .collect()
}

const USAGE: &str = "usage: convergence rate [RATE [Hz]...] | convergence integrator [RTOL ATOL]";

fn main() {
    if let Err(e) = run() {
        eprintln!("convergence: {e}\n{USAGE}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("rate") => {
            let mut rates = numbers(&args[1..], "RATE [Hz]")?;
            if rates.is_empty() {
                rates = vec![500.0, 1000.0, 2000.0, 4000.0, 8000.0];
            }
            let sweeps = sweeps()?;
            let runs: Vec<Peaks> = rates
                .iter()
                .map(|&r| {
                    let mut base = Inputs::huang1999();
                    base.reference.rate = r;
                    peaks(&sweeps, &base, &format!("{r} Hz"))
                })
                .collect();
            let (last, reference) = (rates[rates.len() - 1], &runs[runs.len() - 1]);
            for (rate, run) in rates.iter().zip(&runs).take(rates.len() - 1) {
                compare(run, reference, &format!("{rate} Hz against {last} Hz"));
            }
        }
        Some("integrator") => {
            let mut base = Inputs::huang1999();
            match numbers(&args[1..], "RTOL ATOL")?[..] {
                [] => {}
                [rtol, atol] => (base.sim.rtol, base.sim.atol) = (rtol, atol),
                _ => return Err("integrator takes RTOL and ATOL, or neither".into()),
            }
            let mut tight = Inputs::huang1999();
            (tight.sim.rtol, tight.sim.atol, tight.reference.table_step) = (1e-10, 1e-12, 0.0);
            let (rtol, atol) = (base.sim.rtol, base.sim.atol);
            let sweeps = sweeps()?;
            let run = peaks(&sweeps, &base, &format!("rtol {rtol:e}, atol {atol:e}"));
            let reference = peaks(&sweeps, &tight, "the tight exact reference");
            compare(
                &run,
                &reference,
                &format!("rtol {rtol:e}, atol {atol:e} against the tight exact reference"),
            );
        }
        Some(other) => return Err(format!("unknown mode {other:?}")),
        None => return Err("no mode".into()),
    }
    Ok(())
}
