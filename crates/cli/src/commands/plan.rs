//! `walkspec plan`: the walking pattern and its x_h search.

use std::io::Write;

use walkspec_gait::{HeelToe, Pattern, SupportRule, Trajectory, plan};

use crate::args::PlanArgs;
use crate::error::{CliError, CliResult};
use crate::output::{Csv, Fields, OutFile, write_all};
use crate::tables::{sig, trajectory_header};

/// `trajectory.csv`: one row per sample of the planned walk.
pub(crate) fn trajectory_csv(traj: &Trajectory) -> Vec<u8> {
    let header = trajectory_header();
    let mut csv = Csv::new(&header);
    let mut row = Fields::default();
    for s in &traj.samples {
        row.clear();
        row.num(s.t);
        row.text(s.phase.name());
        row.nums(&s.q);
        row.nums(&s.v);
        row.nums(&s.a);
        row.num(s.zmp_x);
        row.num(s.support.0);
        row.num(s.support.1);
        csv.row(row.as_slice());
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
    let timing = match pattern.heel_toe() {
        HeelToe::Simultaneous => {
            "the paper's: both feet pivot over the whole double support".to_string()
        }
        HeelToe::Sequential { flat_time } => format!(
            "sequential: the landing foot is flat {} s after heel strike, then the rear heel lifts",
            sig(flat_time)
        ),
    };
    let _ = writeln!(out, "heel-toe timing: {timing}");
    let objective = r.rule;
    let _ = writeln!(
        out,
        "x_h search: optimum x_sd = {} m, x_ed = {} m for the steady steps' {} margin; start and stop shaped for their own ({} candidates tried: {} on the coarse grids, {} infeasible)",
        sig(r.x_sd),
        sig(r.x_ed),
        rule_name(objective),
        r.candidates,
        r.grid_candidates,
        r.infeasible
    );
    let (start, stop) = (&r.hip.start, &r.hip.stop);
    let _ = writeln!(
        out,
        "standing hip: x = {} m ahead of the rear ankle and z = {} m at the start, x = {} m and z = {} m at the stop",
        sig(start.rest_x),
        sig(start.rest_z),
        sig(stop.rest_x),
        sig(stop.rest_z)
    );
    let _ = writeln!(
        out,
        "ZMP stability margin [m] (distance to the nearer edge of the support interval, negative outside):"
    );
    let tag = |rule: SupportRule| {
        if rule == objective {
            "objective"
        } else {
            "reported"
        }
    };
    let (other, other_steady, other_whole) = match objective {
        SupportRule::PivotAware => (SupportRule::SoleHull, &r.sole_hull_steady, &r.sole_hull),
        _ => (
            SupportRule::PivotAware,
            &r.pivot_aware_steady,
            &r.pivot_aware,
        ),
    };
    let rows = [
        (
            format!(
                "{}, steady steps ({})",
                rule_name(objective),
                tag(objective)
            ),
            &r.steady,
        ),
        (format!("{}, start", rule_name(objective)), &r.start),
        (format!("{}, stop", rule_name(objective)), &r.stop),
        (
            format!("{}, whole walk ({})", rule_name(objective), tag(objective)),
            &r.margin,
        ),
        (
            format!("{}, steady steps ({})", rule_name(other), tag(other)),
            other_steady,
        ),
        (
            format!("{}, whole walk ({})", rule_name(other), tag(other)),
            other_whole,
        ),
    ];
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|(name, m)| {
            // A window without single (double) support has an infinite margin there.
            let cell = |x: f64| if x.is_finite() { sig(x) } else { "-".into() };
            vec![
                name.clone(),
                cell(m.overall),
                cell(m.single),
                cell(m.double),
                sig(m.time_of_min),
            ]
        })
        .collect();
    let table = crate::tables::aligned_table(
        &[
            "",
            "overall",
            "single support",
            "double support",
            "at t [s]",
        ],
        &cells,
        &[0],
    );
    for line in table.lines() {
        let _ = writeln!(out, "  {line}");
    }
    if !pattern.params().terrain.is_level() {
        print_clearance(out, pattern);
    }
}

/// On terrain: each swing's clearance over the ground and over the edges it passes (stair
/// noses), in mm.
fn print_clearance(out: &mut dyn Write, pattern: &Pattern) {
    let _ = writeln!(
        out,
        "swing clearance (smallest vertical gap of the sole over the ground's edges, scanned every 0.5 ms in the air):"
    );
    let cells: Vec<Vec<String>> = pattern
        .swing_clearance()
        .iter()
        .map(|c| {
            let side = match c.side {
                walkspec_model::Side::Right => "right",
                walkspec_model::Side::Left => "left",
            };
            vec![
                c.step.to_string(),
                side.to_string(),
                c.edge_gap.map_or("-".into(), |g| {
                    format!("{:.1} (x = {:.3} m)", 1e3 * g, c.edge_x)
                }),
            ]
        })
        .collect();
    let table =
        crate::tables::aligned_table(&["step", "foot", "over the edges [mm]"], &cells, &[0]);
    for line in table.lines() {
        let _ = writeln!(out, "  {line}");
    }
}

/// The rule's name in tables.
fn rule_name(rule: SupportRule) -> &'static str {
    match rule {
        SupportRule::SoleHull => "sole hull",
        SupportRule::PivotAware => "pivot-aware",
        #[allow(unreachable_patterns)]
        _ => "other rule",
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
            name: "trajectory.csv".into(),
            bytes: trajectory_csv(&traj),
        }],
    )?;
    super::print_written(out, &written);
    Ok(())
}
