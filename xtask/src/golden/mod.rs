//! The golden gate: `cargo xtask reproduce-figures --check` compares a fresh run with the
//! reference files committed in `fixtures/golden/`, `--bless` rewrites them (and the
//! generated tables of `docs/results.md`). `fixtures/golden/README.md` says what is kept and
//! how it is compared.
//!
//! - Figure CSVs: cell by cell. Two cells that both parse as numbers agree when they differ
//!   by at most [`ABS_TOL`] or [`REL_TOL`] times the larger magnitude ([`close`]); any other
//!   cell (series label, hip mode, status, error text) must be equal.
//! - `report.md` and `specs.txt` (stdout of `walkspec specs` on the default walk): line by
//!   line, exactly. They print rounded numbers, for which a tolerance means nothing: a
//!   difference there is a changed result.
//! - `docs/results.md`: every block between `<!-- golden:NAME -->` and `<!-- /golden -->` must
//!   be what [`results_blocks`] renders from the golden `report.md`.
//!
//! Here: the gate's files and the check and bless runs; the comparison rules are
//! `compare`, the generated blocks of `docs/results.md` are `results`.

mod compare;
mod results;

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};

use compare::compare_text;
pub(crate) use compare::{ABS_TOL, REL_TOL, compare_csv};
use results::{fill_results, results_blocks, results_in_sync};

/// The golden files' folder, from the workspace root.
pub(crate) const DIR: &str = "fixtures/golden";
/// The page whose tables come from the golden report, from the workspace root.
pub(crate) const RESULTS: &str = "docs/results.md";

/// stdout of `walkspec specs` on the default walk, run in-process with its result files in
/// `scratch/walkspec-out` (removed afterwards), the paths printed relative to `scratch` (as
/// a run from that folder prints them).
pub(crate) fn specs_text(scratch: &Path) -> anyhow::Result<String> {
    let out_dir = scratch.join("walkspec-out");
    let out_arg = out_dir
        .to_str()
        .ok_or_else(|| anyhow!("{} is not UTF-8", out_dir.display()))?
        .to_string();
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = walkspec::run(
        ["walkspec", "specs", "--out", out_arg.as_str()],
        &mut stdout,
        &mut stderr,
    );
    let _ = fs::remove_dir_all(&out_dir);
    if code != walkspec::EXIT_OK {
        bail!(
            "`walkspec specs` on the default walk exited with status {code}: {}",
            String::from_utf8_lossy(&stderr)
        );
    }
    let text = String::from_utf8(stdout).context("`walkspec specs` printed non-UTF-8")?;
    let prefix = format!("{}{}", scratch.display(), std::path::MAIN_SEPARATOR);
    Ok(text.replace(&prefix, ""))
}

/// The golden CSV files, in order: every figure of every gait set that runs it, then the
/// dense ones (of the figures that have a dense sweep).
pub(crate) fn csv_names() -> Vec<String> {
    let mut names = Vec::new();
    for dense in [false, true] {
        for set in crate::figures::SETS {
            for fig in crate::figures::FIGURES
                .iter()
                .filter(|f| f.runs_in(&set) && (f.dense || !dense))
            {
                let tail = if dense { "_dense" } else { "" };
                names.push(format!("{}{}{tail}.csv", fig.name, set.suffix));
            }
        }
    }
    names
}

fn read(path: &Path) -> anyhow::Result<String> {
    fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// Compares the run that wrote `files` (and `report`, report.md as a run without `--dense`
/// writes it, when `full`: every figure ran) with the golden files; returns the
/// differences and the number of files compared.
pub(crate) fn check(
    root: &Path,
    files: &[PathBuf],
    report: Option<&str>,
) -> anyhow::Result<(Vec<String>, usize)> {
    let dir = root.join(DIR);
    let mut problems = Vec::new();
    let mut compared = 0;
    for file in files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "csv"))
    {
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let golden = dir.join(&name);
        if !golden.is_file() {
            problems.push(format!("{DIR}/{name}: no such golden file"));
            continue;
        }
        problems.extend(compare_csv(
            &format!("{DIR}/{name}"),
            &read(&golden)?,
            &read(file)?,
            None,
        )?);
        compared += 1;
    }
    let golden_report = read(&dir.join("report.md"))?;
    if let Some(report) = report {
        problems.extend(compare_text(
            &format!("{DIR}/report.md"),
            &golden_report,
            report,
        ));
        compared += 1;
    }
    let scratch = scratch(root)?;
    let specs = specs_text(&scratch)?;
    problems.extend(compare_text(
        &format!("{DIR}/specs.txt"),
        &read(&dir.join("specs.txt"))?,
        &specs,
    ));
    compared += 1;
    problems.extend(results_in_sync(root, &golden_report)?);
    compared += 1;
    Ok((problems, compared))
}

/// Rewrites the golden files from a full run (every figure, dense included) that wrote
/// `files`, and docs/results.md's generated blocks; returns the golden files that changed.
pub(crate) fn bless(root: &Path, files: &[PathBuf], report: &str) -> anyhow::Result<Vec<String>> {
    let dir = root.join(DIR);
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut new: Vec<(String, String)> = Vec::new();
    for name in csv_names() {
        let file = files
            .iter()
            .find(|f| f.file_name().is_some_and(|n| n.to_string_lossy() == name))
            .ok_or_else(|| anyhow!("the run wrote no {name}: bless needs a full run"))?;
        new.push((name, read(file)?));
    }
    new.push(("report.md".into(), report.to_string()));
    new.push(("specs.txt".into(), specs_text(&scratch(root)?)?));
    let mut changed = Vec::new();
    for (name, text) in &new {
        let path = dir.join(name);
        if fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
            changed.push(format!("{DIR}/{name}"));
        }
    }
    let doc_path = root.join(RESULTS);
    let doc = read(&doc_path)?;
    let filled = fill_results(&doc, &results_blocks(report)?)?;
    if filled != doc {
        fs::write(&doc_path, &filled)
            .with_context(|| format!("cannot write {}", doc_path.display()))?;
        changed.push(RESULTS.to_string());
    }
    Ok(changed)
}

/// A scratch folder under the workspace's `target/` for the `walkspec specs` run.
fn scratch(root: &Path) -> anyhow::Result<PathBuf> {
    let dir = root.join("target").join("golden-specs");
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    Ok(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        crate::project_root()
    }

    #[test]
    fn golden_csvs_are_every_figures_of_every_set_that_runs_it() {
        let names = csv_names();
        assert_eq!(names.len(), 13, "{names:?}");
        assert_eq!(
            names[..4],
            ["fig7.csv", "fig8.csv", "fig9.csv", "terrain.csv"]
        );
        assert!(names.contains(&"fig9_paper_dense.csv".to_string()));
        assert!(
            !names.iter().any(|n| n.starts_with("terrain_")),
            "{names:?}"
        );
    }

    /// Every golden file is there, and the default walk's specs match (a few seconds).
    #[test]
    fn golden_files_exist_and_specs_match() {
        let dir = root().join(DIR);
        for name in csv_names()
            .into_iter()
            .chain(["report.md", "specs.txt", "README.md"].map(String::from))
        {
            assert!(dir.join(&name).is_file(), "{DIR}/{name} is missing");
        }
        let scratch = root()
            .join("target")
            .join(format!("golden-specs-test-{}", std::process::id()));
        fs::create_dir_all(&scratch).unwrap();
        let specs = specs_text(&scratch).unwrap();
        let _ = fs::remove_dir_all(&scratch);
        let d = compare_text("specs.txt", &read(&dir.join("specs.txt")).unwrap(), &specs);
        assert!(d.is_empty(), "{}", d.join("\n"));
        assert!(specs.contains("wrote walkspec-out/specs.ron"), "{specs}");
    }
}
