//! `walkspec sweep`: a user's parameter sweep, in parallel, with a progress bar.

use std::io::Write;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use walkspec_gait::GaitError;
use walkspec_pipeline::{Inputs, PointOutcome, SweepPoint, SweepSpec, expand, run_sweep};

use crate::args::SweepArgs;
use crate::error::{CliError, CliResult};
use crate::input::load;
use crate::output::{Csv, OutFile, num, write_all};
use crate::tables::{aligned_table, sig};

/// The folder of a sharded run's shard files, inside its output directory.
pub(crate) const SHARDS: &str = "shards";

/// The summary of a sweep whose points failed (`sweep` and `merge` exit 1 with it).
pub(crate) fn failed_points(failed: usize, total: usize) -> String {
    format!(
        "{failed} of {total} sweep points failed (rows marked `failed` in sweep.csv, with the reason in `error`)"
    )
}

/// The result columns of `sweep.csv` after the parameters, `status` and `error`.
fn result_columns() -> Vec<String> {
    let mut h: Vec<String> = [
        "H_hmax",
        "H_hmin",
        "x_sd",
        "x_ed",
        "margin_steady",
        "margin_whole",
    ]
    .map(String::from)
    .to_vec();
    for kind in ["hip", "knee", "ankle"] {
        for what in [
            "peak_torque",
            "peak_speed",
            "peak_power",
            "rms_torque",
            "energy_per_step",
        ] {
            h.push(format!("{kind}_{what}"));
        }
    }
    h.extend(["base_dev_x", "base_dev_z", "base_dev_pitch", "base_final_x"].map(String::from));
    h
}

/// The parameter columns of `sweep.csv`: every name any point sets, sorted.
fn parameter_columns(points: &[SweepPoint]) -> Vec<String> {
    let mut params: Vec<String> = Vec::new();
    for p in points {
        for (name, _) in &p.overrides {
            if !params.contains(name) {
                params.push(name.clone());
            }
        }
    }
    params.sort();
    params
}

/// `sweep.csv`: one row per point, in input order.
pub(crate) fn sweep_csv(outcomes: &[PointOutcome]) -> Vec<u8> {
    let points: Vec<SweepPoint> = outcomes.iter().map(|o| o.point.clone()).collect();
    sweep_csv_of(&points, outcomes)
}

/// The `sweep.csv` of `outcomes` with the columns of all `points` of the sweep (a shard's
/// file has the header of the whole sweep, so that merging its rows gives the one-machine
/// file).
fn sweep_csv_of(points: &[SweepPoint], outcomes: &[PointOutcome]) -> Vec<u8> {
    let params = parameter_columns(points);
    let results = result_columns();
    let mut header: Vec<String> = ["index", "series", "point", "hip"]
        .map(String::from)
        .to_vec();
    header.extend(params.iter().cloned());
    header.extend(["status", "error"].map(String::from));
    header.extend(results.iter().cloned());
    let mut csv = Csv::new(&header);
    for o in outcomes {
        let p = &o.point;
        let mut row = vec![
            p.index.to_string(),
            p.series.clone(),
            p.point.to_string(),
            p.hip.to_string(),
        ];
        for name in &params {
            row.push(
                p.overrides
                    .iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, v)| num(*v))
                    .unwrap_or_default(),
            );
        }
        match &o.result {
            Ok(s) => {
                row.extend(["ok".to_string(), String::new()]);
                row.extend(
                    [
                        s.hip_height.0,
                        s.hip_height.1,
                        s.x_sd,
                        s.x_ed,
                        s.margin_steady,
                        s.margin_whole,
                    ]
                    .map(num),
                );
                for k in &s.steady {
                    row.extend(
                        [
                            k.peak_torque,
                            k.peak_speed,
                            k.peak_power,
                            k.rms_torque,
                            k.energy_per_step,
                        ]
                        .map(num),
                    );
                }
                let d = s.base_deviation;
                row.extend([d.x, d.z, d.pitch, d.final_x].map(num));
            }
            Err(reason) => {
                row.extend(["failed".to_string(), reason.clone()]);
                row.extend(std::iter::repeat_n(String::new(), results.len()));
            }
        }
        csv.row(&row);
    }
    csv.finish()
}

/// The console summary: one line per point with its parameters, status, whole-walk margin
/// and the peak torques over the steady steps.
fn sweep_table(outcomes: &[PointOutcome]) -> String {
    let rows: Vec<Vec<String>> = outcomes
        .iter()
        .map(|o| {
            let p = &o.point;
            let params = p
                .overrides
                .iter()
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let mut row = vec![
                p.index.to_string(),
                p.series.clone(),
                p.hip.to_string(),
                params,
            ];
            match &o.result {
                Ok(s) => {
                    row.push("ok".to_string());
                    row.push(sig(s.margin_whole));
                    row.extend(s.steady.iter().map(|k| sig(k.peak_torque)));
                }
                Err(_) => {
                    row.push("failed".to_string());
                    row.extend(std::iter::repeat_n("-".to_string(), 4));
                }
            }
            row
        })
        .collect();
    aligned_table(
        &[
            "row",
            "series",
            "hip",
            "parameters",
            "status",
            "margin [m]",
            "hip [N m]",
            "knee [N m]",
            "ankle [N m]",
        ],
        &rows,
        &[1, 2, 3, 4],
    )
}

/// Runs the command.
pub(crate) fn run(args: &SweepArgs, stdout: &mut dyn Write) -> CliResult<()> {
    let spec = load("sweep", &args.inputs.sweep, SweepSpec::from_ron_str)?;
    let robot = super::robot(args.inputs.robot.as_deref())?;
    let ground = super::ground(args.inputs.ground.as_deref())?;
    let sim = super::sim_params(args.inputs.sim.as_deref())?;
    let shown = args.inputs.sweep.display();
    if args.inputs.dense && spec.dense == 0 {
        return Err(CliError::input(format!(
            "sweep file `{shown}` has no dense variant (`dense` is 0): set `dense` to the number of points per series (>= 2) or drop --dense"
        )));
    }
    let points = expand(&spec, args.inputs.dense)
        .map_err(|e| CliError::input(format!("sweep file `{shown}`: {e}")))?;
    if points.is_empty() {
        return Err(CliError::input(format!(
            "sweep file `{shown}` has no points: give at least one series with one point"
        )));
    }
    // A walk the legs cannot reach is that point's failure (the others still run); any other
    // invalid walk (a value out of range, an ordering broken) is a mistake in the file.
    for p in &points {
        match p.walk.validate(&robot) {
            Ok(()) | Err(GaitError::Unreachable { .. }) => {}
            Err(e) => {
                return Err(CliError::input(format!(
                    "sweep file `{shown}`, series `{}`, point {}: the walk is invalid: {e}",
                    p.series, p.point
                )));
            }
        }
    }
    let base = Inputs {
        robot,
        ground,
        walk: points[0].walk.clone(),
        sim,
        reference: Default::default(),
    };
    // A shard runs its own points only; its file carries the whole sweep's columns.
    let selected: Vec<SweepPoint> = match args.shard {
        Some(shard) => points
            .iter()
            .filter(|p| shard.holds(p.index))
            .cloned()
            .collect(),
        None => points.clone(),
    };
    let bar =
        ProgressBar::with_draw_target(Some(selected.len() as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} sweep {msg} [{bar:30}] {pos}/{len} points, {elapsed} (eta {eta})",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(spec.name.clone());
    let outcomes = run_sweep(&selected, &base, args.jobs.map(usize::from), &|done| {
        bar.set_position(done as u64)
    });
    bar.finish_and_clear();

    let failed: Vec<&PointOutcome> = outcomes.iter().filter(|o| o.result.is_err()).collect();
    if let Some(shard) = args.shard {
        // Atomic: a task killed before the rename leaves no shard file, only its temporary.
        let written = write_all(
            &args.out.out.join(SHARDS),
            vec![OutFile {
                name: shard.file_name(),
                bytes: sweep_csv_of(&points, &outcomes),
            }],
        )?;
        let _ = writeln!(
            stdout,
            "sweep `{}`, shard {}/{}: {} of {} points, {} ok, {} failed",
            spec.name,
            shard.index,
            shard.count,
            outcomes.len(),
            points.len(),
            outcomes.len() - failed.len(),
            failed.len()
        );
        for path in &written {
            let _ = writeln!(stdout, "wrote {}", path.display());
        }
        for o in &failed {
            let reason = o.result.as_ref().err().map_or("", String::as_str);
            eprintln!("walkspec: row {} failed: {reason}", o.point.index);
        }
        return Ok(());
    }
    let written = write_all(
        &args.out.out,
        vec![OutFile {
            name: "sweep.csv".into(),
            bytes: sweep_csv(&outcomes),
        }],
    )?;
    let _ = writeln!(
        stdout,
        "sweep `{}`: {} points, {} ok, {} failed",
        spec.name,
        outcomes.len(),
        outcomes.len() - failed.len(),
        failed.len()
    );
    let _ = write!(stdout, "{}", sweep_table(&outcomes));
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    if failed.is_empty() {
        return Ok(());
    }
    let mut msg = failed_points(failed.len(), outcomes.len());
    for o in failed.iter().take(10) {
        let reason = o.result.as_ref().err().map_or("", String::as_str);
        msg.push_str(&format!(
            "\n  row {} (series `{}`, point {}, hip {}): {reason}",
            o.point.index, o.point.series, o.point.point, o.point.hip
        ));
    }
    if failed.len() > 10 {
        msg.push_str(&format!("\n  ... and {} more", failed.len() - 10));
    }
    Err(CliError::failed(msg))
}
