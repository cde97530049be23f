//! `walkspec init DIR`: editable copies of the bundled input files (`--from-urdf FILE`: the
//! robot file read from a URDF instead).

use std::io::Write;
use std::path::Path;

use crate::args::InitArgs;
use crate::error::{CliError, CliResult};
use crate::output::prepare_dir;

/// The bundled files, as written by `init`: (file name, contents).
const FILES: &[(&str, &str)] = &[
    (
        "robot.ron",
        include_str!("../../../../fixtures/robots/huang1999.ron"),
    ),
    (
        "ground.ron",
        include_str!("../../../../fixtures/ground/huang1999.ron"),
    ),
    (
        "walk.ron",
        include_str!("../../../../fixtures/walks/huang1999.ron"),
    ),
    ("motors.ron", super::BUNDLED_MOTORS),
    (
        "sweep.ron",
        include_str!("../../../../fixtures/sweeps/fig7.ron"),
    ),
    (
        "explore.ron",
        include_str!("../../../../fixtures/spaces/explore.ron"),
    ),
];

/// Every file `init` writes: [`FILES`] and `sim.ron`; `robot.ron` from the URDF file when
/// given.
fn files(from_urdf: Option<&Path>) -> CliResult<Vec<(&'static str, String)>> {
    let robot = match from_urdf {
        Some(p) => {
            let shown = p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            Some(crate::input::load("URDF robot", p, |t| {
                walkspec_model::biped_from_urdf_str(t).map(|r| r.to_commented_ron(&shown))
            })?)
        }
        None => None,
    };
    let mut all: Vec<(&'static str, String)> = FILES
        .iter()
        .map(|(n, t)| match (*n, &robot) {
            ("robot.ron", Some(r)) => (*n, r.clone()),
            _ => (*n, (*t).to_string()),
        })
        .collect();
    all.push(("sim.ron", sim_ron()));
    Ok(all)
}

/// The simulation settings file written by `init`: every field at its default
/// (`SimParams::default()`), with a comment on each field's unit.
fn sim_ron() -> String {
    let body = ron::ser::to_string_pretty(
        &walkspec_dynamics::SimParams::default(),
        ron::ser::PrettyConfig::default(),
    )
    .unwrap_or_else(|_| "()".to_string());
    format!(
        "// Simulation settings for `walkspec simulate/specs/gears/sweep --sim sim.ron`.
// Every field is optional; the values below are the defaults.
// integrator: Rk4, SemiImplicitEuler or DormandPrince (adaptive);
// dt [s]: fixed step (first trial step of DormandPrince); output_interval [s]: sample interval;
// rtol [-], atol [m, m/s, rad, rad/s]: DormandPrince tolerances; dt_min, dt_max [s]: its step
// bounds; max_penetration [m], max_base_speed [m/s], max_angular_speed [rad/s]: divergence
// guards (a run exceeding one stops with exit status 1).
{body}
"
    )
}

/// Writes [`files`] into the directory; refuses to overwrite any existing file (before writing
/// anything) unless `--force`.
pub(crate) fn run(args: &InitArgs, stdout: &mut dyn Write) -> CliResult<()> {
    let files = files(args.from_urdf.as_deref())?;
    prepare_dir(&args.dir)?;
    if !args.force {
        let existing: Vec<String> = files
            .iter()
            .map(|(name, _)| args.dir.join(name))
            .filter(|p| p.exists())
            .map(|p| format!("`{}`", p.display()))
            .collect();
        if !existing.is_empty() {
            return Err(CliError::input(format!(
                "refusing to overwrite existing {}: use --force to replace them",
                existing.join(", ")
            )));
        }
    }
    let files = files
        .into_iter()
        .map(|(name, text)| crate::output::OutFile {
            name: name.to_string(),
            bytes: text.into_bytes(),
        })
        .collect();
    let written = crate::output::write_all(&args.dir, files)
        .map_err(|e| CliError::failed(format!("init failed: {e}")))?;
    for path in written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}
