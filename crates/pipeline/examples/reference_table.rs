//! The tabulated joint reference against the exact one and a tight-tolerance simulation
//! (the tables of docs/performance.md, section "Tabulated joint reference"):
//! `cargo run --release -p walkspec-pipeline --example reference_table`.
//!
//! For the default walk, the paper-timing walk and the terrain fixtures (stairs up and down,
//! a 10-degree ramp): the tight reference (exact reference,
//! Dormand-Prince rtol 1e-10, atol 1e-12, dt_min 1e-13, as `crates/dynamics/tests/
//! sim_accuracy.rs`), the exact reference at the default tolerance against it (the
//! integrator's own error), and per table setting (grid step [s], tolerance of the exact
//! fallback [rad/s^2]) the table against the exact run at the default tolerance, against
//! the tight reference, and at the tight tolerance against the tight reference (the table's
//! own effect without the default tolerance's step-sequence noise). Each row: the largest
//! relative change of a spec figure (peak torque, speed, power and RMS torque of every joint,
//! steady and whole walk) and of a WALKED figure, with its name, the largest and the RMS
//! joint-torque difference [N m], the right-hand sides and the wall time [ms]. Then the
//! table's interpolation error against the exact reference on 2e5 times.

use std::time::Instant;

use walkspec_dynamics::SimParams;
use walkspec_pipeline::{Inputs, Results, WALKED, run, walked_values};
#[path = "../tests/common/table.rs"]
mod table;

use table::{reference_with, table_error};

/// (grid step [s], acceleration tolerance of the exact fallback [rad/s^2]) measured.
const CONFIGS: [(f64, f64); 8] = [
    (1e-3, f64::INFINITY),
    (5e-4, f64::INFINITY),
    (2.5e-4, f64::INFINITY),
    (1e-3, 0.05),
    (5e-4, 0.05),
    (2.5e-4, 0.05),
    (1e-3, 5e-3),
    (5e-4, 5e-3),
];

/// The walks measured: the default, the paper timing, and the terrain fixtures of
/// `fixtures/walks/` that load (a missing or unreadable one is skipped with a note).
fn walks() -> Vec<(String, Inputs)> {
    let mut paper = Inputs::huang1999();
    paper.walk = paper.walk.paper_timing();
    let mut out = vec![
        ("default".to_string(), Inputs::huang1999()),
        ("paper timing".to_string(), paper),
    ];
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let path = format!(
            "{}/../../fixtures/walks/{name}.ron",
            env!("CARGO_MANIFEST_DIR")
        );
        match std::fs::read_to_string(&path)
            .map_err(|e| e.to_string())
            .and_then(|t| walkspec_gait::WalkParams::from_ron_str(&t).map_err(|e| e.to_string()))
        {
            Ok(walk) => out.push((
                name.to_string(),
                Inputs {
                    walk,
                    ..Inputs::huang1999()
                },
            )),
            Err(e) => eprintln!("skipped {path}: {e}"),
        }
    }
    out
}

fn figures(r: &Results) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (w, specs) in [("steady", &r.specs.steady), ("whole", &r.specs.whole)] {
        for (j, s) in specs.iter().enumerate() {
            out.push((format!("{w} j{j} peak torque"), s.peak_torque.value));
            out.push((format!("{w} j{j} peak speed"), s.peak_speed.value));
            out.push((format!("{w} j{j} peak power"), s.peak_power.value));
            out.push((format!("{w} j{j} rms torque"), s.rms_torque));
        }
    }
    for (f, v) in WALKED
        .iter()
        .zip(walked_values(&r.base_deviation, &r.tracking))
    {
        out.push((format!("WALKED {}", f.name), v));
    }
    out
}

/// (largest relative change of a spec figure and its name, of a WALKED figure and its name,
/// largest and rms torque difference [N m]) between two runs.
fn compare(a: &Results, b: &Results) -> (f64, String, f64, String, f64, f64) {
    let (fa, fb) = (figures(a), figures(b));
    let (mut spec, mut sname, mut walked, mut wname) = (0.0_f64, String::new(), 0.0, String::new());
    for ((name, x), (_, y)) in fa.iter().zip(&fb) {
        let rel = (x - y).abs() / x.abs().max(1e-300);
        if name.starts_with("WALKED") {
            if rel > walked {
                (walked, wname) = (rel, name.clone());
            }
        } else if rel > spec {
            (spec, sname) = (rel, name.clone());
        }
    }
    let (ta, tb) = (&a.simulation.tau, &b.simulation.tau);
    let n = ta.len().min(tb.len());
    let (mut max, mut sum) = (0.0_f64, 0.0);
    for k in 0..n {
        for j in 0..6 {
            let e = ta[k][j] - tb[k][j];
            max = max.max(e.abs());
            sum += e * e;
        }
    }
    (
        spec,
        sname,
        walked,
        wname,
        max,
        (sum / (6 * n) as f64).sqrt(),
    )
}

fn timed_run(inputs: &Inputs) -> (Results, f64) {
    let t0 = Instant::now();
    let r = run(inputs).expect("runs");
    (r, t0.elapsed().as_secs_f64() * 1e3)
}

fn main() {
    figures_against_exact_and_tight();
    table_error_per_step_and_tolerance();
}

fn figures_against_exact_and_tight() {
    println!(
        "| walk | reference | against | spec figure | WALKED figure | max tau [N m] | rms tau [N m] | RHS | ms |"
    );
    for (walk, mut inputs) in walks() {
        // The exact reference (the default is the table).
        inputs.reference.table_step = 0.0;
        let mut tight = inputs.clone();
        tight.sim = SimParams {
            rtol: 1e-10,
            atol: 1e-12,
            dt_min: 1e-13,
            ..inputs.sim
        };
        let (reference, ms) = timed_run(&tight);
        println!(
            "{walk}: tight reference (exact reference, rtol 1e-10): {} RHS, {ms:.0} ms",
            reference.simulation.stats.rhs_evals
        );
        let (exact, ms) = timed_run(&inputs);
        let (s, sn, w, wn, max, rms) = compare(&exact, &reference);
        println!(
            "| {walk} | exact | vs tight | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | {} | {ms:.0} |",
            exact.simulation.stats.rhs_evals
        );
        for (step, tol) in CONFIGS {
            let mut tab = inputs.clone();
            tab.reference.table_step = step;
            tab.reference.table_accel_tol = tol;
            let (r, ms) = timed_run(&tab);
            let (s, sn, w, wn, max, rms) = compare(&r, &exact);
            println!(
                "| {walk} | table {step:.2e} tol {tol:e} | vs exact | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | {} | {ms:.0} |",
                r.simulation.stats.rhs_evals
            );
            let (s, sn, w, wn, max, rms) = compare(&r, &reference);
            println!(
                "| {walk} | table {step:.2e} tol {tol:e} | vs tight | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | | |"
            );
            // Both at the tight tolerance: the table's own effect, without the default
            // tolerance's step-sequence noise.
            let mut tight_tab = tight.clone();
            tight_tab.reference.table_step = step;
            tight_tab.reference.table_accel_tol = tol;
            let (rt, _) = timed_run(&tight_tab);
            let (s, sn, w, wn, max, rms) = compare(&rt, &reference);
            println!(
                "| {walk} | table {step:.2e} tol {tol:e} at rtol 1e-10 | vs tight | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | {} | |",
                rt.simulation.stats.rhs_evals
            );
            let e = table_error(&r.reference, 50_021);
            println!(
                "  table error (q, v, a) joints: {:.3e} {:.3e} {:.3e}",
                e[0], e[1], e[2]
            );
        }
    }
}

fn table_error_per_step_and_tolerance() {
    println!(
        "| walk | step [s] | tolerance [rad/s^2] | exact cells | q [rad] | v [rad/s] | a [rad/s^2] |"
    );
    for (walk, mut inputs) in walks() {
        for tol in [f64::INFINITY, 0.5, 0.05, 0.005] {
            inputs.reference.table_accel_tol = tol;
            for step in [1e-3, 5e-4, 2.5e-4] {
                let r = reference_with(&inputs, step, tol);
                let e = table_error(&r, 200_003);
                let share = r.table().expect("table").exact_share();
                println!(
                    "| {walk} | {step:.2e} | {tol:e} | {:.1} % | {:.2e} | {:.2e} | {:.2e} |",
                    100.0 * share,
                    e[0],
                    e[1],
                    e[2]
                );
            }
        }
    }
}
