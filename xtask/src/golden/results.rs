//! The generated blocks of `docs/results.md`: rendered from the golden report.md's tracking,
//! claims and default-walk tables (and the claims of each default-only figure's part), filled in between their markers, and checked to be in sync.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{anyhow, bail};

use super::compare::compare_text;
use super::{RESULTS, read};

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
///   verdict;
/// - `default`: the default walk's "did it walk the plan" figures against their bounds;
/// - one block per figure that only the default gait runs (`terrain`), named after it: its
///   part's claims, rules, measurements and verdicts.
pub(super) fn results_blocks(report: &str) -> anyhow::Result<Vec<(&'static str, String)>> {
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
    let claimed = format!("### {}", crate::figures::SET_CLAIMS);
    let claimed = claimed.as_str();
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
    let own = table_after(
        report,
        "## The default walk: did the simulated robot walk the plan?",
    )?;
    let mut default_walk = String::new();
    for (i, row) in own.iter().enumerate() {
        let _ = writeln!(default_walk, "| {} |", row.join(" | "));
        if i == 0 {
            let _ = writeln!(default_walk, "|{}", "---|".repeat(row.len()));
        }
    }
    let mut blocks = vec![
        ("tracking", tracking),
        ("claims", claims),
        ("default", default_walk),
    ];
    let own = format!("### {}", crate::figures::OWN_CLAIMS);
    for fig in crate::figures::FIGURES
        .iter()
        .filter(|f| f.sets == crate::figures::Sets::DefaultOnly)
    {
        let part = section(report, &fig.part_title())?;
        let rows = table_after(part, &own)?;
        let mut block = String::from("| claim | rule | measured | verdict |\n|---|---|---|---|\n");
        // Columns: figure, claim, rule, measured, verdict.
        for r in &rows[1..] {
            let _ = writeln!(block, "| {} | {} | {} | {} |", r[1], r[2], r[3], r[4]);
        }
        blocks.push((fig.name, block));
    }
    Ok(blocks)
}

/// `doc` with each block `<!-- golden:NAME -->` ... `<!-- /golden -->` replaced by the
/// block of that name; every block must have its markers.
pub(super) fn fill_results(doc: &str, blocks: &[(&str, String)]) -> anyhow::Result<String> {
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

/// The differences of `docs/results.md`'s generated blocks from those of `report`.
pub(super) fn results_in_sync(root: &Path, report: &str) -> anyhow::Result<Vec<String>> {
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

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::super::DIR;
    use super::*;

    fn root() -> PathBuf {
        crate::project_root()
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
}
