//! `walkspec plan`: the walking pattern and its x_h search.

use std::io::Write;

use walkspec_gait::{Pattern, Trajectory, plan};

use crate::args::PlanArgs;
use crate::error::{CliError, CliResult};
use crate::output::{Csv, OutFile, num, write_all};
use crate::tables::{sig, trajectory_header};

/// `trajectory.csv`: one row per sample of the planned walk.
pub(crate) fn trajectory_csv(traj: &Trajectory) -> Vec<u8> {
    let header = trajectory_header();
    let mut csv = Csv::new(&header);
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for s in &traj.samples {
        row.clear();
        row.push(num(s.t));
        row.push(s.phase.name().to_string());
        row.extend(s.q.iter().map(|&x| num(x)));
        row.extend(s.v.iter().map(|&x| num(x)));
        row.extend(s.a.iter().map(|&x| num(x)));
        row.push(num(s.zmp_x));
        row.push(num(s.support.0));
        row.push(num(s.support.1));
        csv.row(&row);
    }
    csv.finish()
}

/// Prints the search result and the margins.
pub(crate) fn print_plan(out: &mut dyn Write, pattern: &Pattern) {
    let (steps, d_s, t_c) = super::walk_numbers(pattern.params());
    let r = pattern.search();
    let (s0, s1) = pattern.steady_window();
    let _ = writeln!(
        out,
        "walk: {} steps of {} m every {} s ({} km/h), {} s in all; steady steps {} .. {} s",
        steps,
        sig(d_s),
        sig(t_c),
        sig(3.6 * d_s / t_c),
        sig(pattern.duration()),
        sig(s0),
        sig(s1)
    );
    let _ = writeln!(
        out,
        "x_h search: optimum x_sd = {} m, x_ed = {} m ({} candidates tried: {} on the coarse grid, {} infeasible)",
        sig(r.x_sd),
        sig(r.x_ed),
        r.candidates,
        r.grid_candidates,
        r.infeasible
    );
    let _ = writeln!(
        out,
        "ZMP stability margin [m] (distance to the nearer edge of the support interval, negative outside):"
    );
    let rows = [
        ("sole hull, steady steps", &r.steady),
        ("sole hull, whole walk", &r.margin),
        (
            "pivot-aware, steady steps (diagnostic)",
            &r.pivot_aware_steady,
        ),
        ("pivot-aware, whole walk (diagnostic)", &r.pivot_aware),
    ];
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|(name, m)| {
            vec![
                (*name).to_string(),
                sig(m.overall),
                sig(m.single),
                sig(m.double),
                sig(m.time_of_min),
            ]
        })
        .collect();
    let table = crate::tables::console_table(
        &[
            "",
            "overall",
            "single support",
            "double support",
            "at t [s]",
        ],
        &cells,
    );
    for line in table.lines() {
        let _ = writeln!(out, "  {line}");
    }
}

/// Runs the command.
pub(crate) fn run(args: &PlanArgs, out: &mut dyn Write) -> CliResult<()> {
    let robot = super::robot(args.files.robot.as_deref())?;
    let walk = super::walk(
        args.files.walk.as_deref(),
        &robot,
        args.files.robot.as_deref(),
    )?;
    let pattern = plan(&robot, &walk)
        .map_err(|e| CliError::failed(format!("planning the walk failed: {e}")))?;
    let traj = pattern.sample(&robot);
    print_plan(out, &pattern);
    let written = write_all(
        &args.out.out,
        vec![OutFile {
            name: "trajectory.csv",
            bytes: trajectory_csv(&traj),
        }],
    )?;
    super::print_written(out, &written);
    Ok(())
}
