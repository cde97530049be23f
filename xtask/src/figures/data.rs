//! The data files: one CSV per figure and gait set that runs it (and per dense sweep), and
//! report.md with its settings list.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::Context;
use walkspec_pipeline::Inputs;

use super::outcome::walk_params;
use super::sets::{Fig, Part, Source};
use super::sweeps::Sweep;
use crate::report::{self, SetReport};
use crate::rows::{self, short};

fn write(path: &Path, text: &str, files: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    files.push(path.to_path_buf());
    Ok(())
}

/// The report's settings list; `dense`: name the dense sweeps' sizes (when they ran).
fn settings_text(base: &Inputs, sweeps: &[Sweep], dense: bool) -> anyhow::Result<String> {
    let w = &base.walk;
    let p = walk_params(w)?;
    let mut s = format!(
        "- Robot: `Biped::huang1999()` (Table 1); ground: `Ground::huang1999()`; simulation: \
         `SimParams::default()` ({:?}).\n- Default walk `WalkParams::huang1999()`: \
         H_ao = {} m, H_hmax = {} m, H_hmin = {} m, q_b = {} rad, q_f = {} rad \
         (full walk: `{}`).\n- Specifications over the steady steps (start and stop steps \
         excluded), larger of the two legs.\n",
        base.sim,
        short(p[0]),
        short(p[1]),
        short(p[2]),
        short(p[3]),
        short(p[4]),
        ron::to_string(w)?
    );
    for sw in sweeps {
        let line = match sw.figure.source {
            Source::SweepFile => format!(
                "- {} ({}): {} points{}.\n",
                sw.source,
                sw.figure.title,
                sw.points.len(),
                if !dense || sw.dense.is_empty() {
                    String::new()
                } else {
                    format!(", dense {} points", sw.dense.len())
                }
            ),
            Source::Terrain => format!(
                "- {} ({} points, default gait only): {}.\n",
                sw.figure.title,
                sw.points.len(),
                sw.source
            ),
        };
        s.push_str(&line);
    }
    Ok(s)
}

/// What [`write_data`] wrote.
pub(super) struct Data {
    /// The files written, and the plots' files to come (in the listing's order).
    pub(super) files: Vec<PathBuf>,
    /// Per figure: name, points, failed points.
    pub(super) figures: Vec<(String, usize, usize)>,
    /// report.md as a run without `--dense` writes it (what `fixtures/golden/` keeps).
    pub(super) report_plain: String,
}

/// Writes the data files (one CSV per figure and set, and per dense sweep) and report.md
/// (its `parts`, each with its claims; cheap, serial).
pub(super) fn write_data(
    out: &Path,
    base: &Inputs,
    sweeps: &[Sweep],
    figs: &[Fig<'_>],
    parts: &[Part<'_>],
    part_claims: &[Vec<report::Claim>],
    default_walked: &[f64; 8],
) -> anyhow::Result<Data> {
    let mut files = Vec::new();
    let mut figures = Vec::new();
    for fig in figs {
        let name = &fig.name();
        let (with_hip, swept) = (fig.sweep.figure.hip_column, fig.sweep.figure.swept_columns);
        let stem = out.join(name);
        write(
            &stem.with_extension("csv"),
            &rows::to_csv(&fig.rows, with_hip, swept)?,
            &mut files,
        )?;
        files.extend([stem.with_extension("png"), stem.with_extension("svg")]);
        if !fig.dense.is_empty() {
            let dstem = out.join(format!("{name}_dense"));
            write(
                &dstem.with_extension("csv"),
                &rows::to_csv(&fig.dense, with_hip, swept)?,
                &mut files,
            )?;
            files.extend([dstem.with_extension("png"), dstem.with_extension("svg")]);
        }
        let failed = fig
            .rows
            .iter()
            .chain(&fig.dense)
            .filter(|r| r.outcome.is_err())
            .count();
        figures.push((name.clone(), fig.rows.len() + fig.dense.len(), failed));
    }
    let set_reports: Vec<SetReport<'_>> = parts
        .iter()
        .zip(part_claims)
        .map(|(part, claims)| SetReport {
            title: &part.title,
            suffix: part.suffix,
            claims_heading: part.claims_heading,
            figures: part.figures.clone(),
            claims,
        })
        .collect();
    let md = report::markdown(
        &set_reports,
        &settings_text(base, sweeps, true)?,
        default_walked,
    );
    write(&out.join("report.md"), &md, &mut files)?;
    let report_plain = report::markdown(
        &set_reports,
        &settings_text(base, sweeps, false)?,
        default_walked,
    );
    Ok(Data {
        files,
        figures,
        report_plain,
    })
}
