//! `walkspec explore`: which walks the robot and its motors can do, and the front of
//! stability against actuator demand (walkspec-explore), with a progress bar, resumable.

use std::io::Write;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use walkspec_explore::{DirJournal, ExploreError, Options, Space, explore, files};
use walkspec_pipeline::Inputs;

use super::absolute;
use crate::args::{ExploreArgs, ExploreInputs};
use crate::commands::sweep::SHARDS;
use crate::error::{CliError, CliResult};
use crate::input::load;
use crate::output::{OutFile, write_all};
use crate::tables::{aligned_table, sig};

mod pictures;

/// The inputs of a sharded exploration, recorded in DIR by every shard (absolute paths) so
/// that `walkspec merge DIR` reruns the exploration from the journal with the same inputs.
pub(crate) const INPUTS_FILE: &str = "explore.inputs.ron";

/// The marker a finished shard writes: `DIR/shards/explore.K-of-N.done`.
pub(crate) fn done_marker(k: usize, n: usize) -> String {
    format!("explore.{k}-of-{n}.done")
}

/// [`done_marker`] for shell scripts, with `$k` for the shard number.
pub(crate) fn done_marker_pattern(n: usize) -> String {
    format!("explore.$k-of-{n}.done")
}

/// `walkspec merge DIR` of a sharded exploration: every shard's marker must be there (else
/// exit 1 naming the missing ones); then the exploration runs again with the recorded inputs,
/// reads every screened batch from DIR/journal, simulates the front and writes the files of
/// the one-machine run.
pub(crate) fn merge(dir: &Path, stdout: &mut dyn Write) -> CliResult<()> {
    let inputs_path = dir.join(INPUTS_FILE);
    let recorded: ExploreInputs = load("exploration inputs", &inputs_path, |t| {
        ron::from_str::<ExploreInputs>(t).map_err(|e| e.to_string())
    })?;
    let shards = dir.join(SHARDS);
    let mut counts = std::collections::BTreeMap::<usize, Vec<usize>>::new();
    for entry in std::fs::read_dir(&shards)
        .map_err(|e| CliError::failed(format!("cannot read `{}`: {e}", shards.display())))?
        .flatten()
    {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some((k, n)) = crate::commands::merge::shard_of(&name, "explore.", ".done") {
            counts.entry(n).or_default().push(k);
        }
    }
    let (count, found) = match counts.len() {
        0 => {
            return Err(CliError::failed(format!(
                "no finished explore shards (`explore.K-of-N.done`) in `{}`",
                shards.display()
            )));
        }
        1 => counts.into_iter().next().unwrap_or_default(),
        _ => {
            return Err(CliError::input(format!(
                "`{}` holds explore shards of runs with different shard counts: keep one run's files",
                shards.display()
            )));
        }
    };
    let missing: Vec<String> = (1..=count)
        .filter(|k| !found.contains(k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::failed(format!(
            "missing shards {} of {count} in `{}` (`bash {} --missing` reruns them)",
            missing.join(", "),
            shards.display(),
            dir.join("submit.sh").display()
        )));
    }
    let _ = writeln!(stdout, "merging {count} explore shards");
    let args = ExploreArgs {
        inputs: recorded,
        out: crate::args::OutDir {
            out: dir.to_path_buf(),
        },
        jobs: None,
        shard: None,
    };
    run(&args, stdout)
}

/// FNV-1a over the texts that make a run: a journal is only reused by the same run.
fn fingerprint(parts: &[&str]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain([0xff]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

fn explore_error(e: ExploreError) -> CliError {
    if e.is_input_error() {
        CliError::input(e.to_string())
    } else {
        CliError::failed(e.to_string())
    }
}

/// Runs the command.
pub(crate) fn run(args: &ExploreArgs, stdout: &mut dyn Write) -> CliResult<()> {
    let inputs = &args.inputs;
    let shown = inputs.space.display().to_string();
    let space = load("space", &inputs.space, |t| {
        Space::from_ron_str(t).map_err(|e| e.to_string())
    })?;
    let robot = super::robot(inputs.robot.as_deref())?;
    let ground = super::ground(inputs.ground.as_deref())?;
    let sim = super::sim_params(inputs.sim.as_deref())?;
    let motors = if space.needs_motors() {
        super::motors(inputs.motors.as_deref())?
    } else {
        Vec::new()
    };
    let walk = space.base_walk().map_err(explore_error)?;
    walk.validate(&robot).map_err(|e| {
        CliError::input(format!(
            "space file `{shown}`: the base walk is invalid: {e}"
        ))
    })?;
    let base = Inputs {
        robot,
        ground,
        walk,
        sim,
        reference: Default::default(),
    };
    let motors_text: Vec<String> = motors.iter().map(|m| m.to_ron_string()).collect();
    let fp = fingerprint(&[
        &space.to_ron_string(),
        &base.robot.to_ron_string(),
        &base.ground.to_ron_string(),
        &format!("{:?}", base.sim),
        &motors_text.join("\n"),
    ]);
    crate::output::prepare_dir(&args.out.out)?;
    let mut journal = DirJournal::new(&args.out.out, fp);
    if let Some(s) = args.shard
        && s.count > space.screen.islands
    {
        return Err(CliError::input(format!(
            "--shard {}/{}: the space has {} island(s) (screen.islands) and shards split islands: set screen.islands >= {}",
            s.index, s.count, space.screen.islands, s.count
        )));
    }
    let islands = args.shard.map(|s| {
        (0..space.screen.islands)
            .filter(|&i| s.holds(i))
            .collect::<Vec<_>>()
    });
    let bar = ProgressBar::with_draw_target(Some(1), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} explore {msg} [{bar:30}] {pos}/{len} walks, {elapsed} (eta {eta})",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(space.name.clone());
    let options = Options {
        jobs: args.jobs.map(usize::from),
        islands,
        max_new_batches: None,
    };
    let ex = explore(
        &space,
        &base,
        &motors,
        &mut journal,
        &options,
        &|done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    );
    bar.finish_and_clear();
    let ex = ex.map_err(explore_error)?;
    let screened = ex
        .records
        .iter()
        .filter(|r| r.stage != walkspec_explore::Stage::Simulated)
        .count();
    if let Some(shard) = args.shard {
        let abs = |p: &Option<PathBuf>, what: &str| -> CliResult<Option<PathBuf>> {
            p.as_deref().map(|p| absolute(p, what)).transpose()
        };
        let recorded = ExploreInputs {
            space: absolute(&inputs.space, "space file")?,
            robot: abs(&inputs.robot, "robot file")?,
            ground: abs(&inputs.ground, "ground file")?,
            sim: abs(&inputs.sim, "simulation settings")?,
            motors: abs(&inputs.motors, "motors file")?,
        };
        let text = ron::ser::to_string_pretty(&recorded, ron::ser::PrettyConfig::default())
            .map_err(|e| CliError::failed(format!("cannot record the inputs: {e}")))?;
        write_all(
            &args.out.out,
            vec![OutFile {
                name: INPUTS_FILE.into(),
                bytes: text.into_bytes(),
            }],
        )?;
        write_all(
            &args.out.out.join(SHARDS),
            vec![OutFile {
                name: done_marker(shard.index, shard.count),
                bytes: format!("{:?}\n", options.islands.as_deref().unwrap_or(&[])).into_bytes(),
            }],
        )?;
        let _ = writeln!(
            stdout,
            "shard {}/{}: screened {} islands ({screened} walks) into {}",
            shard.index,
            shard.count,
            options.islands.as_ref().map_or(0, Vec::len),
            args.out.out.join("journal").display()
        );
        return Ok(());
    }
    let mut top = Vec::new();
    let mut walks = Vec::new();
    for f in files(&ex, &space).map_err(explore_error)? {
        match f.path.strip_prefix("walks/") {
            Some(name) => walks.push(OutFile {
                name: name.to_string(),
                bytes: f.bytes,
            }),
            None => top.push(OutFile {
                name: f.path,
                bytes: f.bytes,
            }),
        }
    }
    top.extend(pictures::front_pictures(&ex).map_err(CliError::failed)?);
    let n_walks = walks.len();
    write_all(&args.out.out.join("walks"), walks)?;
    let written = write_all(&args.out.out, top)?;

    let simulated = ex.records.len() - screened;
    let _ = writeln!(
        stdout,
        "explore `{}`: {screened} walks screened (plan + inverse-dynamics estimate), {simulated} simulated, {} on the front",
        space.name,
        ex.front.len()
    );
    if let Some(b) = &ex.base_figures {
        let _ = writeln!(
            stdout,
            "base walk (estimate): {}",
            ex.limits
                .max
                .iter()
                .chain(&ex.limits.min)
                .map(|(i, _)| format!("{} = {}", walkspec_explore::FIGURES[*i], sig(b[*i])))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if !ex.limits.names().is_empty() {
        let _ = writeln!(stdout, "constraints: {}", ex.limits.names().join(", "));
    }
    let mut header: Vec<String> = vec!["walk".into()];
    header.extend(ex.names.iter().cloned());
    header.extend(ex.objectives.iter().map(|o| {
        format!(
            "{} {}",
            if o.goal == walkspec_explore::Goal::Max {
                "max"
            } else {
                "min"
            },
            o.name()
        )
    }));
    header.push("status".into());
    let rows: Vec<Vec<String>> = ex
        .front
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let r = &ex.records[i];
            let mut row = vec![walkspec_explore::walk_path(k)];
            row.extend(r.values.iter().map(|&v| sig(v)));
            row.extend(
                ex.objectives
                    .iter()
                    .map(|o| sig(r.outcome.figures[o.figure])),
            );
            row.push(r.status.clone());
            row
        })
        .collect();
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let _ = write!(
        stdout,
        "{}",
        aligned_table(&refs, &rows, &[0, header.len() - 1])
    );
    let _ = writeln!(
        stdout,
        "wrote {n_walks} walk files in {} (walkspec specs --walk FILE reproduces a row)",
        args.out.out.join("walks").display()
    );
    super::print_written(stdout, &written);
    Ok(())
}
