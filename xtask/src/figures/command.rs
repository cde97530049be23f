//! The `reproduce-figures` command: runs the reproduction, prints the summary table and
//! where everything went, and wires `--check` and `--bless` to the golden files.

use std::path::Path;
use std::time::Instant;

use anyhow::bail;

use super::{Options, reproduce};
use crate::golden;

/// The command: runs [`reproduce`] and prints the summary table and where everything went.
pub(crate) fn command(root: &Path, flags: &crate::flags::ReproduceFigures) -> anyhow::Result<()> {
    let out = if flags.out.is_absolute() {
        flags.out.clone()
    } else {
        root.join(&flags.out)
    };
    let opts = Options {
        only: flags.only.clone(),
        out,
        jobs: flags.jobs,
        dense: flags.dense || flags.bless,
        limit: None,
        progress: true,
    };
    let s = reproduce(root, &opts)?;
    println!("figure  points  failed");
    for (name, points, failed) in &s.figures {
        println!("{name:<6}  {points:>6}  {failed:>6}");
    }
    println!();
    println!("claim                                                              verdict");
    for (set, c) in &s.claims {
        let tag = if set.starts_with("The paper") {
            " (paper)"
        } else {
            ""
        };
        let mut text = format!("{}{tag} {}", c.figure, c.claim);
        if text.len() > 66 {
            text.truncate(63);
            text.push_str("...");
        }
        println!("{text:<66} {}", c.verdict.text());
    }
    println!();
    println!("wrote {} files to {}:", s.files.len(), opts.out.display());
    for f in &s.files {
        println!("  {}", f.strip_prefix(&opts.out).unwrap_or(f).display());
    }
    println!(
        "{} sweep points in {:.2} s on {} thread(s) ({:.1} points/s); total wall time {:.2} s",
        s.points,
        s.sweep_seconds,
        s.threads,
        s.points as f64 / s.sweep_seconds.max(1e-9),
        s.total_seconds
    );
    let stages: Vec<String> = s
        .stages
        .iter()
        .map(|(name, secs)| format!("{name} {secs:.2} s"))
        .collect();
    println!("stages: {}", stages.join(", "));
    let drawn: Vec<String> = s
        .drawn
        .iter()
        .map(|(name, secs)| format!("{name} {secs:.2} s"))
        .collect();
    println!("drawing: {}", drawn.join(", "));
    if flags.bless {
        let changed = golden::bless(root, &s.files, &s.report_plain)?;
        if changed.is_empty() {
            println!(
                "bless: the golden files and {} were already up to date",
                golden::RESULTS
            );
        } else {
            println!("bless: rewrote {}", changed.join(", "));
        }
    } else if flags.check {
        let t0 = Instant::now();
        let report = opts.only.is_none().then_some(s.report_plain.as_str());
        let (problems, compared) = golden::check(root, &s.files, report)?;
        if !problems.is_empty() {
            for p in &problems {
                eprintln!("{p}");
            }
            bail!(
                "golden check failed: {} difference(s) from {} (tolerance: relative {:e}, \
                 absolute {:e}); if the change is intended, run `cargo xtask reproduce-figures \
                 --bless` and commit the files with the reason",
                problems.len(),
                golden::DIR,
                golden::REL_TOL,
                golden::ABS_TOL
            );
        }
        println!(
            "check: {compared} files agree with {}{} ({:.2} s)",
            golden::DIR,
            if opts.dense {
                ""
            } else {
                " (dense CSVs not run: add --dense)"
            },
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
