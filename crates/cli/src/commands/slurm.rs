//! `walkspec slurm sweep` and `walkspec slurm explore`: the Slurm job scripts of a sharded
//! sweep or exploration. DIR/task.sh runs one shard per array task (`walkspec sweep|explore
//! --shard $SLURM_ARRAY_TASK_ID/N`, its CPUs as worker threads), DIR/merge.sh runs
//! `walkspec merge`, DIR/submit.sh submits both (`sbatch --array`, then
//! `--dependency=afterok`) and prints their ids; `submit.sh --missing` submits only the tasks
//! that left no shard file. Paths are absolute: the nodes must share the file system.

use std::io::Write;
use std::path::PathBuf;

use walkspec_pipeline::{SweepSpec, expand};

use super::absolute;
use crate::args::{SlurmCommand, SlurmExploreArgs, SlurmOptions, SlurmSweepArgs};
use crate::commands::sweep::SHARDS;
use crate::error::{CliError, CliResult};
use crate::input::load;
use crate::output::{OutFile, prepare_dir, write_all};

/// `text` quoted for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// Runs the command.
pub(crate) fn run(command: &SlurmCommand, stdout: &mut dyn Write) -> CliResult<()> {
    match command {
        SlurmCommand::Sweep(args) => sweep(args, stdout),
        SlurmCommand::Explore(args) => explore(args, stdout),
    }
}

/// ` --flag 'ABS'` for each given input file.
fn input_flags(files: &[(&str, &Option<PathBuf>, &str)]) -> CliResult<String> {
    let mut out = String::new();
    for (flag, path, what) in files {
        if let Some(p) = path {
            out.push_str(&format!(
                " {flag} {}",
                quote(&absolute(p, what)?.to_string_lossy())
            ));
        }
    }
    Ok(out)
}

/// What differs between the sweep's and the exploration's scripts.
struct Job<'a> {
    /// `sweep` or `explore`.
    kind: &'a str,
    /// The run's name.
    name: &'a str,
    /// Its size in words, for submit.sh's comment (`40 points`, `8 islands`).
    size: String,
    /// The walkspec subcommand and its input options (after the binary).
    command: String,
    /// The shard file a finished task leaves in DIR/shards, with `$k` for its number.
    marker: String,
}

/// Writes DIR/task.sh, merge.sh and submit.sh of `job` and prints how to submit.
fn write_scripts(job: &Job<'_>, o: &SlurmOptions, stdout: &mut dyn Write) -> CliResult<()> {
    for line in &o.sbatch {
        if !line.starts_with('-') || line.contains('\n') {
            return Err(CliError::input(format!(
                "--sbatch `{line}` is not an sbatch option (write it as on the command line, e.g. --account=lab)"
            )));
        }
    }
    prepare_dir(&o.out)?;
    prepare_dir(&o.out.join("logs"))?;
    prepare_dir(&o.out.join(SHARDS))?;
    let dir = absolute(&o.out, "output directory")?;
    let exe = std::env::current_exe()
        .map_err(|e| CliError::failed(format!("cannot find the walkspec binary: {e}")))?;
    let exe = quote(&exe.to_string_lossy());
    let d = quote(&dir.to_string_lossy());
    let mut common = String::new();
    if let Some(p) = &o.partition {
        common.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &o.time {
        common.push_str(&format!("#SBATCH --time={t}\n"));
    }
    for line in &o.sbatch {
        common.push_str(&format!("#SBATCH {line}\n"));
    }
    let Job {
        kind,
        name,
        size,
        command,
        marker,
    } = job;
    let tasks = o.tasks;
    let cpus = o.cpus_per_task;
    let merge_cpus = if *kind == "explore" { cpus } else { 1 };
    let logs = dir.join("logs");
    let logs = logs.to_string_lossy();
    let task = format!(
        "#!/bin/bash\n\
         # One shard of the {kind} `{name}` per array task (written by `walkspec slurm {kind}`).\n\
         #SBATCH --job-name=walkspec-{name}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --output={logs}/task-%A_%a.out\n\
         {common}\
         set -euo pipefail\n\
         exec {exe} {command} --out {d} --shard \"${{SLURM_ARRAY_TASK_ID}}/{tasks}\" --jobs \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n"
    );
    let merge = format!(
        "#!/bin/bash\n\
         # Merges the shards of the {kind} `{name}` (written by `walkspec slurm {kind}`).\n\
         #SBATCH --job-name=walkspec-{name}-merge\n\
         #SBATCH --cpus-per-task={merge_cpus}\n\
         #SBATCH --output={logs}/merge-%j.out\n\
         {common}\
         set -euo pipefail\n\
         exec {exe} merge {d}\n"
    );
    let submit = format!(
        "#!/bin/bash\n\
         # Submits the {kind} `{name}` ({size}) as a Slurm job array of {tasks} tasks and a\n\
         # merge job that runs when every task succeeded (written by `walkspec slurm {kind}`).\n\
         # Usage: bash submit.sh [--missing]   (--missing: only the tasks that left no {marker})\n\
         set -euo pipefail\n\
         dir={d}\n\
         array=1-{tasks}\n\
         count={tasks}\n\
         if [ \"${{1:-}}\" = --missing ]; then\n\
         \x20 missing=()\n\
         \x20 for k in $(seq 1 {tasks}); do\n\
         \x20   [ -e \"$dir/{SHARDS}/{marker}\" ] || missing+=(\"$k\")\n\
         \x20 done\n\
         \x20 if [ ${{#missing[@]}} -eq 0 ]; then\n\
         \x20   echo \"no shard is missing: run {exe} merge $dir\"\n\
         \x20   exit 0\n\
         \x20 fi\n\
         \x20 array=$(IFS=,; echo \"${{missing[*]}}\")\n\
         \x20 count=${{#missing[@]}}\n\
         \x20 # The merge job of the earlier submission waits on a task that will never succeed.\n\
         \x20 if [ -s \"$dir/merge.jobid\" ]; then scancel \"$(cat \"$dir/merge.jobid\")\" 2>/dev/null || true; fi\n\
         elif [ $# -gt 0 ]; then\n\
         \x20 echo \"usage: bash submit.sh [--missing]\" >&2\n\
         \x20 exit 2\n\
         fi\n\
         array_id=$(sbatch --parsable --array=\"$array\" \"$dir/task.sh\")\n\
         array_id=${{array_id%%;*}}\n\
         merge_id=$(sbatch --parsable --dependency=afterok:\"$array_id\" \"$dir/merge.sh\")\n\
         merge_id=${{merge_id%%;*}}\n\
         echo \"$merge_id\" > \"$dir/merge.jobid\"\n\
         echo \"array job $array_id ($count tasks), merge job $merge_id\"\n"
    );
    let written = write_all(
        &dir,
        vec![
            OutFile {
                name: "task.sh".into(),
                bytes: task.into_bytes(),
            },
            OutFile {
                name: "merge.sh".into(),
                bytes: merge.into_bytes(),
            },
            OutFile {
                name: "submit.sh".into(),
                bytes: submit.into_bytes(),
            },
        ],
    )?;
    let _ = writeln!(
        stdout,
        "{kind} `{name}`: {size} in {tasks} array tasks of {cpus} CPU(s)"
    );
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    let _ = writeln!(
        stdout,
        "submit with: bash {}/submit.sh   (later: bash {}/submit.sh --missing reruns the tasks without a shard)",
        dir.display(),
        dir.display()
    );
    Ok(())
}

fn sweep(args: &SlurmSweepArgs, stdout: &mut dyn Write) -> CliResult<()> {
    // Check the sweep here, not on the cluster: a bad file fails before anything is queued.
    let spec = load("sweep", &args.inputs.sweep, SweepSpec::from_ron_str)?;
    let points = expand(&spec, args.inputs.dense).map_err(|e| {
        CliError::input(format!("sweep file `{}`: {e}", args.inputs.sweep.display()))
    })?;
    let tasks = args.slurm.tasks as usize;
    if tasks > points.len() {
        return Err(CliError::input(format!(
            "--tasks {tasks} is more than the sweep's {} points: every task must hold at least one",
            points.len()
        )));
    }
    let mut command = format!(
        "sweep --sweep {}",
        quote(&absolute(&args.inputs.sweep, "sweep file")?.to_string_lossy())
    );
    command.push_str(&input_flags(&[
        ("--robot", &args.inputs.robot, "robot file"),
        ("--ground", &args.inputs.ground, "ground file"),
        ("--sim", &args.inputs.sim, "simulation settings"),
    ])?);
    if args.inputs.dense {
        command.push_str(" --dense");
    }
    write_scripts(
        &Job {
            kind: "sweep",
            name: &spec.name,
            size: format!("{} points", points.len()),
            command,
            marker: format!("sweep.$k-of-{tasks}.csv"),
        },
        &args.slurm,
        stdout,
    )
}

fn explore(args: &SlurmExploreArgs, stdout: &mut dyn Write) -> CliResult<()> {
    let inputs = &args.inputs;
    let space = load("space", &inputs.space, |t| {
        walkspec_explore::Space::from_ron_str(t).map_err(|e| e.to_string())
    })?;
    let tasks = args.slurm.tasks as usize;
    if tasks > space.screen.islands {
        return Err(CliError::input(format!(
            "--tasks {tasks} is more than the space's {} island(s) (screen.islands): every task screens at least one island",
            space.screen.islands
        )));
    }
    let mut command = format!(
        "explore --space {}",
        quote(&absolute(&inputs.space, "space file")?.to_string_lossy())
    );
    command.push_str(&input_flags(&[
        ("--robot", &inputs.robot, "robot file"),
        ("--ground", &inputs.ground, "ground file"),
        ("--sim", &inputs.sim, "simulation settings"),
        ("--motors", &inputs.motors, "motors file"),
    ])?);
    write_scripts(
        &Job {
            kind: "explore",
            name: &space.name,
            size: format!("{} islands", space.screen.islands),
            command,
            marker: super::explore::done_marker_pattern(tasks),
        },
        &args.slurm,
        stdout,
    )
}
