//! `walkspec simulate`, `walkspec specs` and `walkspec gears`: the whole pipeline (plan,
//! motion-driven simulation, specifications), then the outputs of each command.

use std::io::Write;
use walkspec_model::{JointLimit, NJ};

use walkspec_actuator::{Regeneration, gear_range};
use walkspec_model::JointName;
use walkspec_pipeline::SpecWindow;
use walkspec_pipeline::{
    Inputs, Results, WALKED, WalkEnergy, Workspace, estimate, fits_of_estimate, fits_of_results,
    run as run_pipeline, simulated_joint_columns, walk_energy, walked_distance, walked_values,
};

use crate::args::{FitArgs, GearsArgs, SimulateArgs};
use crate::error::{CliError, CliResult};
use crate::output::{OutFile, write_all};
use crate::tables::{
    GearRow, aligned_table, fit_csv, fit_table, gears_csv, gears_table, peaks_table, sig,
    simulation_csv, specs_against_estimate, specs_csv, specs_ron, specs_table,
};

/// What the command writes besides the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    /// `simulate`: trajectory.csv and simulation.csv.
    Simulate,
    /// `specs`: also specs.csv and specs.ron.
    Specs,
}

/// Loads the inputs of `simulate`/`specs`/`gears` and checks the walk against the robot;
/// also the joint limits of a URDF robot.
fn inputs(args: &SimulateArgs) -> CliResult<(Inputs, Option<[JointLimit; NJ]>)> {
    let (robot, limits) = super::robot_and_limits(args.files.robot.as_deref())?;
    let walk = super::walk(
        args.files.walk.as_deref(),
        &robot,
        args.files.robot.as_deref(),
    )?;
    let ground = super::ground(args.ground.as_deref())?;
    let sim = super::sim_params(args.sim.as_deref())?;
    Ok((
        Inputs {
            robot,
            ground,
            walk,
            sim,
            reference: Default::default(),
        },
        limits,
    ))
}

/// The URDF's joint limits against the simulated walk (whole walk): each joint's position
/// range, peak speed and peak torque beside its limit, and which limits the walk breaks.
fn limits_table(r: &Results, limits: &[JointLimit; NJ]) -> String {
    let sim = &r.simulation;
    let rows: Vec<Vec<String>> = JointName::ALL
        .iter()
        .zip(limits)
        .map(|(joint, l)| {
            let j = joint.index();
            let (lo, hi) = sim
                .q
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                    (a.min(q[3 + j]), b.max(q[3 + j]))
                });
            let spec = &r.specs.whole[j];
            let (speed, torque) = (spec.peak_speed.value, spec.peak_torque.value);
            let mut broken = Vec::new();
            if lo < l.lower || hi > l.upper {
                broken.push("position");
            }
            if speed > l.velocity {
                broken.push("velocity");
            }
            if torque > l.effort {
                broken.push("effort");
            }
            vec![
                joint.name().to_string(),
                format!("{} .. {}", sig(lo), sig(hi)),
                format!("{} .. {}", sig(l.lower), sig(l.upper)),
                sig(speed),
                sig(l.velocity),
                sig(torque),
                sig(l.effort),
                if broken.is_empty() {
                    "-".to_string()
                } else {
                    broken.join(", ")
                },
            ]
        })
        .collect();
    aligned_table(
        &[
            "joint",
            "position [rad]",
            "limit [rad]",
            "peak speed [rad/s]",
            "velocity limit",
            "peak torque [N m]",
            "effort limit",
            "breaks",
        ],
        &rows,
        &[0, 7],
    )
}

/// Runs the pipeline; its failure (e.g. the simulation diverged) is exit 1.
fn pipeline(inputs: &Inputs) -> CliResult<Results> {
    run_pipeline(inputs).map_err(|e| CliError::failed(format!("the run failed: {e}")))
}

/// Prints what the simulation did.
fn print_simulation(out: &mut dyn Write, r: &Results) {
    let sim = &r.simulation;
    let d = r.base_deviation;
    let t_end = sim.t.last().copied().unwrap_or(0.0);
    let _ = writeln!(
        out,
        "motion-driven simulation: {} samples over {} s (steady window {} .. {} s)",
        sim.len(),
        sig(t_end),
        sig(r.steady_window.0),
        sig(r.steady_window.1)
    );
    let _ = writeln!(
        out,
        "free base vs planned hip: max |dx| = {} m, max |dz| = {} m, max |dpitch| = {} rad, final dx = {} m",
        sig(d.x),
        sig(d.z),
        sig(d.pitch),
        sig(d.final_x)
    );
    // Whether the walk behind the specs is the planned one: the consistent-walking figures.
    let values = walked_values(&d, &r.tracking);
    let rows: Vec<Vec<String>> = WALKED
        .iter()
        .zip(values)
        .map(|(f, v)| {
            let cmp = if f.at_least { ">=" } else { "<=" };
            vec![
                f.name.to_string(),
                f.show(v),
                format!("{cmp} {}", f.show(f.bound)),
                if f.holds(v) { "yes" } else { "NO" }.to_string(),
            ]
        })
        .collect();
    let _ = write!(
        out,
        "\ndid the simulated robot walk the plan? (the bounds a consistent walk meets)\n{}",
        aligned_table(&["figure", "measured", "bound", "holds"], &rows, &[0])
    );
}

/// The six joints' mechanical energy per metre and cost of transport over one window.
fn print_energy(out: &mut dyn Write, r: &Results, inputs: &Inputs, which: SpecWindow) {
    match walk_energy(&r.specs, which, &r.pattern, &inputs.robot) {
        Ok(WalkEnergy {
            distance,
            energy_per_m,
            cost_of_transport,
            net_energy_per_m,
            net_cost_of_transport,
            ..
        }) => {
            let _ = writeln!(
                out,
                "mechanical energy (the hip advances {} m): positive work of the six joints {} J/m, cost of transport {}; net of the returned work {} J/m, {}",
                sig(distance),
                sig(energy_per_m),
                sig(cost_of_transport),
                sig(net_energy_per_m),
                sig(net_cost_of_transport)
            );
        }
        Err(e) => {
            let _ = writeln!(out, "mechanical energy: not available ({e})");
        }
    }
}

/// `simulate` and `specs`.
pub(crate) fn run(args: &SimulateArgs, stage: Stage, out: &mut dyn Write) -> CliResult<()> {
    let (inputs, limits) = inputs(args)?;
    let r = pipeline(&inputs)?;
    let mut files = vec![
        OutFile {
            name: "trajectory.csv".into(),
            bytes: super::plan::trajectory_csv(&r.trajectory),
        },
        OutFile {
            name: "simulation.csv".into(),
            bytes: simulation_csv(&r.simulation),
        },
    ];
    print_simulation(out, &r);
    if stage == Stage::Specs {
        let ron = specs_ron(&r.specs)
            .map_err(|e| CliError::failed(format!("cannot serialize the specifications: {e}")))?;
        files.push(OutFile {
            name: "specs.csv".into(),
            bytes: specs_csv(&r.specs),
        });
        files.push(OutFile {
            name: "specs.ron".into(),
            bytes: ron,
        });
        let _ = writeln!(
            out,
            "\nactuator specifications over the steady steps ({} .. {} s):",
            sig(r.steady_window.0),
            sig(r.steady_window.1)
        );
        let _ = write!(out, "{}", specs_table(&r.specs, SpecWindow::Steady));
        print_energy(out, &r, &inputs, SpecWindow::Steady);
        let _ = writeln!(
            out,
            "\nover the whole walk, start and stop included ({} .. {} s):",
            sig(r.whole_window.0),
            sig(r.whole_window.1)
        );
        let _ = write!(out, "{}", specs_table(&r.specs, SpecWindow::Whole));
        print_energy(out, &r, &inputs, SpecWindow::Whole);
        if let Some(limits) = &limits {
            let _ = writeln!(
                out,
                "\nagainst the URDF's joint limits, whole walk (position range simulated, peaks as above):"
            );
            let _ = write!(out, "{}", limits_table(&r, limits));
        }
        let _ = writeln!(
            out,
            "\npeak torques over the steady steps: when, how long (above 90 % of the peak), where in the planned walk:"
        );
        let _ = write!(
            out,
            "{}",
            peaks_table(&r.specs, SpecWindow::Steady, &r.pattern)
        );
        if let Some(e) = &r.estimate {
            let _ = writeln!(
                out,
                "\nsimulation against the inverse-dynamics estimate along the plan (its planned ground reaction), steady steps; ratio = simulated / estimated:"
            );
            let _ = write!(
                out,
                "{}",
                specs_against_estimate(&r.specs, &e.specs, SpecWindow::Steady)
            );
            let _ = writeln!(out, "\nthe same over the whole walk:");
            let _ = write!(
                out,
                "{}",
                specs_against_estimate(&r.specs, &e.specs, SpecWindow::Whole)
            );
        }
    }
    let written = write_all(&args.out.out, files)?;
    super::print_written(out, &written);
    Ok(())
}

/// `gears`.
pub(crate) fn gears(args: &GearsArgs, out: &mut dyn Write) -> CliResult<()> {
    let (inputs, _) = inputs(&args.sim)?;
    let motors = super::motors(args.motors.as_deref())?;
    let r = pipeline(&inputs)?;
    let sim = &r.simulation;
    let columns = simulated_joint_columns(sim)
        .map_err(|e| CliError::failed(format!("the simulated joint series are unusable: {e}")))?;
    let mut rows = Vec::with_capacity(motors.len() * 6);
    for motor in &motors {
        for joint in JointName::ALL {
            let range = gear_range(motor, &columns.series(joint.index()), r.steady_window)
                .map_err(|e| {
                    CliError::failed(format!(
                        "gear range of motor `{}` for {}: {e}",
                        motor.name,
                        joint.name()
                    ))
                })?;
            rows.push(GearRow {
                motor: motor.name.clone(),
                joint,
                range,
            });
        }
    }
    let _ = writeln!(
        out,
        "reduction-ratio ranges over the steady steps ({} .. {} s): envelope, thermal (RMS), gearbox ratio and gearbox torque limits",
        sig(r.steady_window.0),
        sig(r.steady_window.1)
    );
    let _ = write!(out, "{}", gears_table(&rows));
    let written = write_all(
        &args.sim.out.out,
        vec![OutFile {
            name: "gears.csv".into(),
            bytes: gears_csv(&rows),
        }],
    )?;
    super::print_written(out, &written);
    Ok(())
}

/// `fit`.
pub(crate) fn fit(args: &FitArgs, out: &mut dyn Write) -> CliResult<()> {
    let (inputs, _) = inputs(&args.sim)?;
    let motors = super::motors(args.motors.as_deref())?;
    let regeneration = match args.regeneration {
        None => Regeneration::Off,
        Some(efficiency) if (0.0..=1.0).contains(&efficiency) => Regeneration::On { efficiency },
        Some(efficiency) => {
            return Err(CliError::input(format!(
                "--regeneration = {efficiency} is invalid: must be an efficiency in [0, 1]"
            )));
        }
    };
    let failed =
        |e: walkspec_pipeline::PipelineError| CliError::failed(format!("the run failed: {e}"));
    let (fits, window, distance, source) = if args.estimate {
        let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk)
            .map_err(|e| CliError::failed(format!("the run failed: planning: {e}")))?;
        let mut ws = Workspace::new(&inputs);
        let e = estimate(&mut ws, &inputs, &pattern).map_err(failed)?;
        let window = pattern.steady_window();
        (
            fits_of_estimate(&motors, &pattern, &e, regeneration).map_err(failed)?,
            window,
            walked_distance(&pattern, window),
            "the inverse-dynamics estimate along the plan",
        )
    } else {
        let r = pipeline(&inputs)?;
        (
            fits_of_results(&motors, &r, regeneration).map_err(failed)?,
            r.steady_window,
            walked_distance(&r.pattern, r.steady_window),
            "the simulation",
        )
    };
    let regen = match regeneration {
        Regeneration::On { efficiency } => {
            format!("returned power recovered at {}", sig(efficiency))
        }
        _ => "no regeneration".to_string(),
    };
    let _ = writeln!(
        out,
        "motors that fit, over the steady steps of {source} ({} .. {} s, the hip advances {} m); electrical energy of the two drives at the coolest ratio, {regen}:",
        sig(window.0),
        sig(window.1),
        sig(distance)
    );
    let _ = write!(out, "{}", fit_table(&fits, &motors));
    let written = write_all(
        &args.sim.out.out,
        vec![OutFile {
            name: "fit.csv".into(),
            bytes: fit_csv(&fits, &motors),
        }],
    )?;
    super::print_written(out, &written);
    Ok(())
}
