//! The plots, drawn in parallel: the default walk's torque and ZMP time series over one
//! steady cycle, and every figure's grid.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use rayon::prelude::*;
use walkspec_pipeline::{Inputs, Results};

use super::sets::Fig;
use crate::plots::{self, Cycle};

/// One steady cycle (2 T_c from the steady window's start) of a run.
fn cycle_of(results: &Results, step: f64) -> Cycle {
    let start = results.steady_window.0;
    let end = (start + 2.0 * step).min(results.steady_window.1.max(start + 2.0 * step));
    let inside = |t: f64| t >= start - 1e-9 && t <= end + 1e-9;
    let sim = &results.simulation;
    let mut c = Cycle {
        start,
        t: Vec::new(),
        tau: Vec::new(),
        cop: Vec::new(),
        t_plan: Vec::new(),
        zmp: Vec::new(),
        support: Vec::new(),
    };
    for (k, &t) in sim.t.iter().enumerate() {
        if inside(t) {
            c.t.push(t);
            c.tau.push(sim.tau[k]);
            c.cop.push(sim.cop_x[k]);
        }
    }
    for s in &results.trajectory.samples {
        if inside(s.t) {
            c.t_plan.push(s.t);
            c.zmp.push(s.zmp_x);
            c.support.push(s.support);
        }
    }
    c
}

/// [s] The time of each named task.
type Timings = Vec<(String, f64)>;

/// Draws the plots in parallel on `threads` workers, one task per file group: the default
/// walk's torque and ZMP time series over one steady cycle, and every figure's grid. Returns
/// the files written and each task's time.
pub(super) fn draw(
    out: &Path,
    default: &Results,
    base: &Inputs,
    figs: &[Fig<'_>],
    threads: usize,
) -> anyhow::Result<(Vec<PathBuf>, Timings)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| anyhow!("cannot start {threads} worker threads: {e}"))?;
    let cycle = cycle_of(default, base.walk.step_period);
    let torque_stem = out.join("torques_cycle");
    let zmp_stem = out.join("zmp_cycle");
    type Task<'t> = (String, Box<dyn Fn() -> anyhow::Result<()> + Sync + 't>);
    let mut tasks: Vec<Task<'_>> = Vec::new();
    tasks.push((
        "torques_cycle".into(),
        Box::new(|| plots::torque_series(&torque_stem, &cycle)),
    ));
    tasks.push((
        "zmp_cycle".into(),
        Box::new(|| plots::zmp_series(&zmp_stem, &cycle)),
    ));
    for fig in figs {
        let stem = out.join(fig.name());
        let title = fig.title();
        tasks.push((
            fig.name(),
            Box::new(move || plots::bar_grid(&stem, &title, &fig.rows)),
        ));
        if !fig.dense.is_empty() {
            let dstem = out.join(format!("{}_dense", fig.name()));
            let title = format!("{} (dense)", fig.title());
            tasks.push((
                format!("{}_dense", fig.name()),
                Box::new(move || plots::curve_grid(&dstem, &title, &fig.dense)),
            ));
        }
    }
    let drawn = pool.install(|| {
        tasks
            .par_iter()
            .map(|(name, task)| {
                let t0 = Instant::now();
                task().map(|()| (name.clone(), t0.elapsed().as_secs_f64()))
            })
            .collect::<anyhow::Result<Vec<(String, f64)>>>()
    })?;
    drop(tasks);
    let files = vec![
        torque_stem.with_extension("png"),
        torque_stem.with_extension("svg"),
        zmp_stem.with_extension("png"),
        zmp_stem.with_extension("svg"),
    ];
    Ok((files, drawn))
}
