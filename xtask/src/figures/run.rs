//! Running the points: every sweep point of both gait sets on the worker threads with a
//! progress bar, and the default walk and its animation beside them.

use std::time::Instant;

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use walkspec_pipeline::{Inputs, PointOutcome, Results, SweepPoint, run, run_sweep};

use super::Options;
use crate::anim::{self, Motion};
use crate::plots;

/// What [`run_points`] computed, and how long it took.
pub(super) struct Ran {
    /// The default walk's run (the animation's and the time series' source).
    pub(super) default: Results,
    /// One outcome per point of [`all_points`], in its order.
    pub(super) outcomes: Vec<PointOutcome>,
    /// [s] Wall times of the default walk, the sweep points and the animation.
    pub(super) default_seconds: f64,
    pub(super) sweep_seconds: f64,
    pub(super) gif_seconds: f64,
}

/// Runs the default walk and every sweep point on `threads` workers with a progress bar, and
/// writes the animation of the default walk (`walk.gif`, `walk_still.png`). With two or more
/// workers the default walk and its animation run on a thread of their own beside the sweep
/// (so they cost no wall time); with one, after it.
pub(super) fn run_points(
    base: &Inputs,
    all: &[SweepPoint],
    opts: &Options,
    threads: usize,
) -> anyhow::Result<Ran> {
    let bar = if opts.progress {
        ProgressBar::with_draw_target(Some(all.len() as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} points {elapsed}")
            .map_err(|e| anyhow!("{e}"))?
            .progress_chars("=> "),
    );
    bar.set_prefix("sweeps");
    plots::register_font()?;
    let gif = opts.out.join("walk.gif");
    let still = opts.out.join("walk_still.png");
    // The default walk and then its animation, each timed; the still at mid single support
    // of the first steady step.
    let beside = || -> anyhow::Result<(Results, f64, f64)> {
        let t0 = Instant::now();
        let default = run(base).map_err(|e| anyhow!("the default walk failed: {e}"))?;
        let default_seconds = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let still_at =
            default.steady_window.0 + 0.5 * (base.walk.step_period + base.walk.double_support);
        let motion = Motion {
            t: default.simulation.t.clone(),
            q: default.simulation.q.clone(),
            force: default.simulation.contact_force.clone(),
        };
        anim::write_gif(&gif, &still, still_at, &base.robot, &motion)?;
        Ok((default, default_seconds, t1.elapsed().as_secs_f64()))
    };
    let sweep = || {
        let t0 = Instant::now();
        let outcomes = run_sweep(all, base, Some(threads), &|n| bar.set_position(n as u64));
        (outcomes, t0.elapsed().as_secs_f64())
    };
    let ((outcomes, sweep_seconds), side) = if threads < 2 {
        let swept = sweep();
        (swept, beside())
    } else {
        std::thread::scope(|scope| {
            let side = scope.spawn(beside);
            let swept = sweep();
            let side = side
                .join()
                .map_err(|_| anyhow!("the default walk's thread panicked"))
                .and_then(|r| r);
            (swept, side)
        })
    };
    bar.finish_and_clear();
    let (default, default_seconds, gif_seconds) = side?;
    Ok(Ran {
        default,
        outcomes,
        default_seconds,
        sweep_seconds,
        gif_seconds,
    })
}

#[cfg(test)]
mod tests {
    use walkspec_pipeline::PipelineError;

    #[test]
    fn error_type_of_the_pipeline_crosses_threads() {
        fn check<T: Send + Sync + 'static>() {}
        check::<PipelineError>();
        check::<anyhow::Error>();
    }
}
