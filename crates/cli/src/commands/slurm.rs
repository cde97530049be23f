//! `walkspec slurm sweep`: the Slurm job scripts of a sharded sweep. DIR/task.sh runs one shard
//! per array task (`walkspec sweep --shard $SLURM_ARRAY_TASK_ID/N`, its CPUs as worker
//! threads), DIR/merge.sh runs `walkspec merge`, DIR/submit.sh submits both (`sbatch --array`,
//! then `--dependency=afterok`) and prints their ids; `submit.sh --missing` submits only the
//! tasks whose shard file is absent. Paths are absolute: the nodes must share the file system.

use std::io::Write;
use std::path::{Path, PathBuf};

use walkspec_pipeline::{SweepSpec, expand};

use crate::args::{SlurmCommand, SlurmSweepArgs};
use crate::commands::sweep::SHARDS;
use crate::error::{CliError, CliResult};
use crate::input::load;
use crate::output::{OutFile, prepare_dir, write_all};

/// `text` quoted for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

fn absolute(path: &Path, what: &str) -> CliResult<PathBuf> {
    std::fs::canonicalize(path)
        .map_err(|e| CliError::input(format!("{what} `{}`: {e}", path.display())))
}

/// Runs the command.
pub(crate) fn run(command: &SlurmCommand, stdout: &mut dyn Write) -> CliResult<()> {
    match command {
        SlurmCommand::Sweep(args) => sweep(args, stdout),
    }
}

fn sweep(args: &SlurmSweepArgs, stdout: &mut dyn Write) -> CliResult<()> {
    // Check the sweep here, not on the cluster: a bad file fails before anything is queued.
    let spec = load("sweep", &args.inputs.sweep, SweepSpec::from_ron_str)?;
    let points = expand(&spec, args.inputs.dense).map_err(|e| {
        CliError::input(format!("sweep file `{}`: {e}", args.inputs.sweep.display()))
    })?;
    let tasks = args.tasks as usize;
    if tasks > points.len() {
        return Err(CliError::input(format!(
            "--tasks {tasks} is more than the sweep's {} points: every task must hold at least one",
            points.len()
        )));
    }
    for line in &args.sbatch {
        if !line.starts_with('-') || line.contains('\n') {
            return Err(CliError::input(format!(
                "--sbatch `{line}` is not an sbatch option (write it as on the command line, e.g. --account=lab)"
            )));
        }
    }
    prepare_dir(&args.out)?;
    prepare_dir(&args.out.join("logs"))?;
    prepare_dir(&args.out.join(SHARDS))?;
    let dir = absolute(&args.out, "output directory")?;
    let exe = std::env::current_exe()
        .map_err(|e| CliError::failed(format!("cannot find the walkspec binary: {e}")))?;
    let exe = quote(&exe.to_string_lossy());
    let d = quote(&dir.to_string_lossy());
    let mut inputs = format!(
        " --sweep {}",
        quote(&absolute(&args.inputs.sweep, "sweep file")?.to_string_lossy())
    );
    for (flag, path, what) in [
        ("--robot", &args.inputs.robot, "robot file"),
        ("--ground", &args.inputs.ground, "ground file"),
        ("--sim", &args.inputs.sim, "simulation settings"),
    ] {
        if let Some(p) = path {
            inputs.push_str(&format!(
                " {flag} {}",
                quote(&absolute(p, what)?.to_string_lossy())
            ));
        }
    }
    if args.inputs.dense {
        inputs.push_str(" --dense");
    }
    let mut common = String::new();
    if let Some(p) = &args.partition {
        common.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &args.time {
        common.push_str(&format!("#SBATCH --time={t}\n"));
    }
    for line in &args.sbatch {
        common.push_str(&format!("#SBATCH {line}\n"));
    }
    let name = &spec.name;
    let cpus = args.cpus_per_task;
    let logs = dir.join("logs");
    let logs = logs.to_string_lossy();
    let task = format!(
        "#!/bin/bash\n\
         # One shard of the sweep `{name}` per array task (written by `walkspec slurm sweep`).\n\
         #SBATCH --job-name=walkspec-{name}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --output={logs}/task-%A_%a.out\n\
         {common}\
         set -euo pipefail\n\
         exec {exe} sweep{inputs} --out {d} --shard \"${{SLURM_ARRAY_TASK_ID}}/{tasks}\" --jobs \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n"
    );
    let merge = format!(
        "#!/bin/bash\n\
         # Merges the shards of the sweep `{name}` into sweep.csv (written by `walkspec slurm sweep`).\n\
         #SBATCH --job-name=walkspec-{name}-merge\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output={logs}/merge-%j.out\n\
         {common}\
         set -euo pipefail\n\
         exec {exe} merge {d}\n"
    );
    let submit = format!(
        "#!/bin/bash\n\
         # Submits the sweep `{name}` ({points} points) as a Slurm job array of {tasks} tasks and a\n\
         # merge job that runs when every task succeeded (written by `walkspec slurm sweep`).\n\
         # Usage: bash submit.sh [--missing]   (--missing: only the tasks without a shard file)\n\
         set -euo pipefail\n\
         dir={d}\n\
         array=1-{tasks}\n\
         count={tasks}\n\
         if [ \"${{1:-}}\" = --missing ]; then\n\
         \x20 missing=()\n\
         \x20 for k in $(seq 1 {tasks}); do\n\
         \x20   [ -e \"$dir/{SHARDS}/sweep.$k-of-{tasks}.csv\" ] || missing+=(\"$k\")\n\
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
         echo \"array job $array_id ($count tasks), merge job $merge_id\"\n",
        points = points.len()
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
        "sweep `{name}`: {} points in {tasks} array tasks of {cpus} CPU(s)",
        points.len()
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
