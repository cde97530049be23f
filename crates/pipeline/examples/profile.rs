//! A driver for profiling (callgrind) and quick timings of the pipeline's stages:
//! `cargo run --release -p walkspec-pipeline --example profile -- WHAT [STEPS] [REPEATS] [TABLE_STEP] [TABLE_TOL]`
//! with WHAT one of `plan`, `report` (the search's report), `screen` (plan + inverse-dynamics estimate), `full`.
//! `TABLE_STEP` [s] and `TABLE_TOL` [rad/s^2] are the reference's `table_step` and
//! `table_accel_tol` (default: the settings' defaults; a step of 0 is the exact reference).
//! Prints the median wall time per repeat [ms] on the current thread pool.

use std::time::Instant;

use walkspec_pipeline::{Inputs, Workspace, estimate, run_with};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("plan");
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(4);
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5);
    let mut inputs = Inputs::huang1999();
    inputs.walk.steps = steps;
    if let Some(h) = args.get(4).and_then(|s| s.parse().ok()) {
        inputs.reference.table_step = h;
    }
    if let Some(tol) = args.get(5).and_then(|s| s.parse().ok()) {
        inputs.reference.table_accel_tol = tol;
    }
    let mut ws = Workspace::new(&inputs);
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let t0 = Instant::now();
        match what {
            "plan" => {
                walkspec_gait::plan(&inputs.robot, &inputs.walk).expect("plans");
            }
            "report" => {
                let p = walkspec_gait::plan(&inputs.robot, &inputs.walk).expect("plans");
                println!("{:?}", p.search());
                return;
            }
            "screen" => {
                let p = walkspec_gait::plan(&inputs.robot, &inputs.walk).expect("plans");
                estimate(&mut ws, &inputs, &p).expect("estimates");
            }
            "estimate" => {
                let p = walkspec_gait::plan(&inputs.robot, &inputs.walk).expect("plans");
                let t1 = Instant::now();
                estimate(&mut ws, &inputs, &p).expect("estimates");
                times.push(t1.elapsed().as_secs_f64() * 1e3);
                continue;
            }
            "full" => {
                run_with(&mut ws, &inputs).expect("runs");
            }
            other => panic!("unknown stage {other}: plan, screen, estimate, full"),
        }
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{what} steps={steps} median {:.3} ms (min {:.3}, max {:.3}) over {repeats}",
        times[times.len() / 2],
        times[0],
        times[times.len() - 1]
    );
}
