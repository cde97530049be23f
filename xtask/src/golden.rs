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

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};

/// Relative tolerance of a numeric CSV cell (see [`close`]).
pub(crate) const REL_TOL: f64 = 1e-9;
/// Absolute floor of the tolerance of a numeric CSV cell (see [`close`]).
pub(crate) const ABS_TOL: f64 = 1e-12;

/// The golden files' folder, from the workspace root.
pub(crate) const DIR: &str = "fixtures/golden";
/// The page whose tables come from the golden report, from the workspace root.
pub(crate) const RESULTS: &str = "docs/results.md";

/// Whether two numbers agree: equal (both NaN counts as equal), or both finite and within
/// `max(ABS_TOL, REL_TOL * max(|a|, |b|))` of each other.
pub(crate) fn close(a: f64, b: f64) -> bool {
    if a == b || (a.is_nan() && b.is_nan()) {
        return true;
    }
    if !(a.is_finite() && b.is_finite()) {
        return false;
    }
    (a - b).abs() <= ABS_TOL.max(REL_TOL * a.abs().max(b.abs()))
}

fn records(name: &str, text: &str) -> anyhow::Result<Vec<csv::StringRecord>> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes())
        .records()
        .collect::<Result<_, _>>()
        .with_context(|| format!("{name}: not a valid CSV file"))
}

/// The differences of a fresh CSV from its golden one, one line each (file, line, column,
/// golden and fresh value). `rows`: compare only the first `rows` data rows of the golden
/// file, for a fresh run that kept only those (tests).
pub(crate) fn compare_csv(
    name: &str,
    golden: &str,
    fresh: &str,
    rows: Option<usize>,
) -> anyhow::Result<Vec<String>> {
    let mut golden = records(name, golden)?;
    let fresh = records(name, fresh)?;
    if let Some(n) = rows {
        golden.truncate(n + 1);
    }
    let mut out = Vec::new();
    if golden.len() != fresh.len() {
        out.push(format!(
            "{name}: {} data rows in the golden file, {} in the fresh run",
            golden.len().saturating_sub(1),
            fresh.len().saturating_sub(1)
        ));
    }
    let header = golden.first().cloned().unwrap_or_default();
    for (i, (g, f)) in golden.iter().zip(&fresh).enumerate() {
        if g.len() != f.len() {
            out.push(format!(
                "{name}: line {}: {} cells in the golden file, {} in the fresh run",
                i + 1,
                g.len(),
                f.len()
            ));
        }
        for (c, (gc, fc)) in g.iter().zip(f.iter()).enumerate() {
            let same = match (gc.parse::<f64>(), fc.parse::<f64>()) {
                (Ok(a), Ok(b)) => close(a, b),
                _ => gc == fc,
            };
            if !same {
                out.push(format!(
                    "{name}: line {}, column {} `{}`: golden {gc}, fresh {fc}",
                    i + 1,
                    c + 1,
                    header.get(c).unwrap_or("?")
                ));
            }
        }
    }
    Ok(out)
}

/// The differences of a fresh text file from its golden one, line by line, exactly: each
/// differing line with both versions around its first differing character (at most 20
/// lines, then a count).
pub(crate) fn compare_text(name: &str, golden: &str, fresh: &str) -> Vec<String> {
    let g: Vec<&str> = golden.lines().collect();
    let f: Vec<&str> = fresh.lines().collect();
    let mut out = Vec::new();
    if g.len() != f.len() {
        out.push(format!(
            "{name}: {} lines in the golden file, {} in the fresh run",
            g.len(),
            f.len()
        ));
    }
    let mut differing = 0;
    for i in 0..g.len().max(f.len()) {
        let (a, b) = (
            g.get(i).copied().unwrap_or(""),
            f.get(i).copied().unwrap_or(""),
        );
        if a == b {
            continue;
        }
        differing += 1;
        if differing > 20 {
            continue;
        }
        let at = a
            .char_indices()
            .zip(b.chars())
            .find(|((_, x), y)| x != y)
            .map_or(a.len().min(b.len()), |((k, _), _)| k);
        out.push(format!(
            "{name}: line {}, from character {}:\n    golden: {}\n    fresh:  {}",
            i + 1,
            a[..at].chars().count() + 1,
            excerpt(a, at),
            excerpt(b, at)
        ));
    }
    if differing > 20 {
        out.push(format!(
            "{name}: ... and {} more differing lines",
            differing - 20
        ));
    }
    out
}

/// Up to 60 characters of `line` around byte `at` (clamped to a character boundary).
fn excerpt(line: &str, at: usize) -> String {
    let mut at = at.min(line.len());
    while !line.is_char_boundary(at) {
        at -= 1;
    }
    let start = line[..at]
        .char_indices()
        .rev()
        .nth(19)
        .map_or(0, |(k, _)| k);
    let text: String = line[start..].chars().take(60).collect();
    let pre = if start > 0 { "..." } else { "" };
    let post = if line[start..].chars().count() > 60 {
        "..."
    } else {
        ""
    };
    format!("{pre}{text}{post}")
}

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

/// A markdown table's rows after the line `heading` of `text` (the first table below it),
/// the separator row left out, each as its cells.
fn table_after(text: &str, heading: &str) -> anyhow::Result<Vec<Vec<String>>> {
    let at = text
        .lines()
        .position(|l| l == heading)
        .ok_or_else(|| anyhow!("no line `{heading}`"))?;
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(at + 1)
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter(|l| !l.starts_with("|---"))
        .map(|l| {
            let inner = l.trim().strip_prefix('|').unwrap_or(l);
            let inner = inner.strip_suffix('|').unwrap_or(inner);
            inner.split('|').map(|c| c.trim().to_string()).collect()
        })
        .collect();
    if rows.len() < 2 {
        bail!("no table below `{heading}`");
    }
    Ok(rows)
}

/// The part of the report from the heading `## {title}` to the next `## ` heading.
fn section<'a>(report: &'a str, title: &str) -> anyhow::Result<&'a str> {
    let start = report
        .find(&format!("\n## {title}"))
        .ok_or_else(|| anyhow!("report.md has no section `## {title}`"))?
        + 1;
    let end = report[start + 3..]
        .find("\n## ")
        .map_or(report.len(), |k| start + 3 + k);
    Ok(&report[start..end])
}

/// The generated blocks of `docs/results.md`, by name, rendered from a report.md:
///
/// - `tracking`: the worst tracking figures of both gait sets side by side;
/// - `claims`: each claim, the default gait's measurement and verdict, the paper timing's
///   verdict.
pub(crate) fn results_blocks(report: &str) -> anyhow::Result<Vec<(&'static str, String)>> {
    let [default, paper] = crate::figures::SETS.map(|s| section(report, s.title));
    let (default, paper) = (default?, paper?);
    let walked = "### Did the simulated robot walk the plan?";
    let (td, tp) = (table_after(default, walked)?, table_after(paper, walked)?);
    let mut tracking = String::from(
        "| figure | bound | default gait: worst (points within the bound) | paper's timing: worst (points within) |\n|---|---|---|---|\n",
    );
    // Columns: figure, worst, at, bound, within.
    for d in &td[1..] {
        let p = tp[1..]
            .iter()
            .find(|p| p[0] == d[0])
            .ok_or_else(|| anyhow!("the paper timing's tracking table has no row `{}`", d[0]))?;
        let _ = writeln!(
            tracking,
            "| {} | {} | {} ({}) | {} ({}) |",
            d[0], d[3], d[1], d[4], p[1], p[4]
        );
    }
    let claimed = "### The paper's claims";
    let (cd, cp) = (table_after(default, claimed)?, table_after(paper, claimed)?);
    let mut claims = String::from(
        "| figure | claim | default gait: measured | verdict | paper's timing: verdict |\n|---|---|---|---|---|\n",
    );
    // Columns: figure, claim, rule, measured, verdict.
    for d in &cd[1..] {
        let p = cp[1..]
            .iter()
            .find(|p| p[0] == d[0] && p[1] == d[1])
            .ok_or_else(|| anyhow!("the paper timing's claims have no `{}: {}`", d[0], d[1]))?;
        let _ = writeln!(
            claims,
            "| {} | {} | {} | {} | {} |",
            d[0], d[1], d[3], d[4], p[4]
        );
    }
    Ok(vec![("tracking", tracking), ("claims", claims)])
}

/// `doc` with each block `<!-- golden:NAME -->` ... `<!-- /golden -->` replaced by the
/// block of that name; every block must have its markers.
pub(crate) fn fill_results(doc: &str, blocks: &[(&str, String)]) -> anyhow::Result<String> {
    let mut doc = doc.to_string();
    for (name, body) in blocks {
        let open = format!("<!-- golden:{name} -->\n");
        let start = doc
            .find(&open)
            .ok_or_else(|| anyhow!("{RESULTS} has no marker `<!-- golden:{name} -->`"))?
            + open.len();
        let end = doc[start..]
            .find("<!-- /golden -->")
            .ok_or_else(|| anyhow!("{RESULTS}: the block `{name}` has no `<!-- /golden -->`"))?
            + start;
        doc.replace_range(start..end, body);
    }
    Ok(doc)
}

/// The golden CSV files, in order: every figure of both gait sets, then the dense ones.
pub(crate) fn csv_names() -> Vec<String> {
    let mut names = Vec::new();
    for dense in ["", "_dense"] {
        for set in crate::figures::SETS {
            for fig in crate::figures::FIGURES {
                names.push(format!("{fig}{}{dense}.csv", set.suffix));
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

/// The differences of `docs/results.md`'s generated blocks from those of `report`.
pub(crate) fn results_in_sync(root: &Path, report: &str) -> anyhow::Result<Vec<String>> {
    let doc = read(&root.join(RESULTS))?;
    let filled = fill_results(&doc, &results_blocks(report)?)?;
    Ok(compare_text(RESULTS, &filled, &doc)
        .into_iter()
        .map(|d| {
            d.replace("golden:", "from the golden report:")
                .replace("fresh: ", "page:  ")
        })
        .collect())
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
    fn tolerance_is_relative_with_an_absolute_floor() {
        assert!(close(1.0, 1.0 + 5e-10));
        assert!(!close(1.0, 1.0 + 2e-9));
        assert!(close(1e6, 1e6 + 1e-4));
        assert!(close(0.0, 5e-13));
        assert!(!close(0.0, 2e-12));
        assert!(close(f64::NAN, f64::NAN));
        assert!(close(f64::INFINITY, f64::INFINITY));
        assert!(!close(f64::INFINITY, f64::NEG_INFINITY));
    }

    #[test]
    fn csv_differences_name_the_line_column_and_both_values() {
        let golden = "series,x,status\nH_ao,1.0,ok\nH_ao,2.0,ok\n";
        assert!(
            compare_csv("a.csv", golden, golden, None)
                .unwrap()
                .is_empty()
        );
        let near = "series,x,status\nH_ao,1.0000000001,ok\nH_ao,2,ok\n";
        assert!(compare_csv("a.csv", golden, near, None).unwrap().is_empty());
        let far = "series,x,status\nH_ao,1.001,ok\nH_ao,2.0,failed\n";
        let d = compare_csv("a.csv", golden, far, None).unwrap();
        assert_eq!(d.len(), 2, "{d:?}");
        assert_eq!(d[0], "a.csv: line 2, column 2 `x`: golden 1.0, fresh 1.001");
        assert_eq!(
            d[1],
            "a.csv: line 3, column 3 `status`: golden ok, fresh failed"
        );
        let short = "series,x,status\nH_ao,1.0,ok\n";
        assert_eq!(compare_csv("a.csv", golden, short, None).unwrap().len(), 1);
        assert!(
            compare_csv("a.csv", golden, short, Some(1))
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn text_differences_show_both_lines() {
        assert!(compare_text("r.md", "a\nb\n", "a\nb\n").is_empty());
        let d = compare_text("r.md", "a\nknee 1.5 N m\n", "a\nknee 1.6 N m\n");
        assert_eq!(d.len(), 1);
        assert!(
            d[0].starts_with("r.md: line 2, from character 8:"),
            "{}",
            d[0]
        );
        assert!(d[0].contains("golden: knee 1.5 N m") && d[0].contains("fresh:  knee 1.6"));
        assert_eq!(compare_text("r.md", "a\n", "a\nb\n").len(), 2);
    }

    #[test]
    fn blocks_are_filled_between_their_markers() {
        let doc = "# R\n\ntext\n<!-- golden:x -->\nold\n<!-- /golden -->\nmore\n";
        let new = fill_results(doc, &[("x", "| a |\n".into())]).unwrap();
        assert_eq!(
            new,
            "# R\n\ntext\n<!-- golden:x -->\n| a |\n<!-- /golden -->\nmore\n"
        );
        assert!(fill_results(doc, &[("y", String::new())]).is_err());
    }

    /// docs/results.md's tables are those of the golden report (no run needed).
    #[test]
    fn results_page_matches_the_golden_report() {
        let report = read(&root().join(DIR).join("report.md")).unwrap();
        let blocks = results_blocks(&report).unwrap();
        assert!(
            blocks[0].1.contains("| base x deviation |"),
            "{}",
            blocks[0].1
        );
        let problems = results_in_sync(&root(), &report).unwrap();
        assert!(
            problems.is_empty(),
            "{RESULTS} is out of date (run `cargo xtask reproduce-figures --bless`):\n{}",
            problems.join("\n")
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
