//! Running the points: the default walk, then every sweep point of both gait sets on the
//! worker threads with a progress bar, and the default walk's animation beside them.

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

/// Runs the default walk, then every sweep point on `threads` workers with a progress bar;
/// writes the animation of the default walk (`walk.gif`, `walk_still.png`), beside the
/// sweep on its own thread when there are two or more workers (so it costs no wall time).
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

    // The default walk first: the animation needs it.
    let default_start = Instant::now();
    let default = run(base).map_err(|e| anyhow!("the default walk failed: {e}"))?;
    let default_seconds = default_start.elapsed().as_secs_f64();
    let gif = opts.out.join("walk.gif");
    let still = opts.out.join("walk_still.png");
    // The still: mid single support of the first steady step.
    let still_at =
        default.steady_window.0 + 0.5 * (base.walk.step_period + base.walk.double_support);
    plots::register_font()?;
    let animate = || -> anyhow::Result<f64> {
        let t0 = Instant::now();
        let motion = Motion {
            t: default.simulation.t.clone(),
            q: default.simulation.q.clone(),
            force: default.simulation.contact_force.clone(),
        };
        anim::write_gif(&gif, &still, still_at, &base.robot, &motion)?;
        Ok(t0.elapsed().as_secs_f64())
    };

    let sweep_start = Instant::now();
    let (outcomes, gif_seconds) = std::thread::scope(|scope| {
        let side = (threads >= 2).then(|| scope.spawn(animate));
        let outcomes = run_sweep(all, base, Some(threads), &|n| bar.set_position(n as u64));
        let gif_seconds = match side {
            Some(handle) => handle
                .join()
                .map_err(|_| anyhow!("the animation thread panicked"))
                .and_then(|r| r),
            None => Err(anyhow!("not run yet")),
        };
        (outcomes, gif_seconds)
    });
    let sweep_seconds = sweep_start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let gif_seconds = match gif_seconds {
        Ok(secs) => secs,
        Err(_) if threads < 2 => animate()?,
        Err(e) => return Err(e),
    };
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
