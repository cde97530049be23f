//! The sweeps: `fixtures/sweeps/<name>.ron` read, parsed (errors naming file, line and
//! column) and expanded, the ones `--only` selects, and each figure's title (the
//! sweep-title table).

use std::fs;
use std::path::Path;

use anyhow::{Context, anyhow, bail};
use walkspec_pipeline::{PipelineError, SweepPoint, SweepSpec, expand};

use super::{FIGURES, Options};

/// The title of each figure's plots and of its line in report.md's settings, by sweep name.
/// Presentation lives here, not in the sweep files (`fixtures/sweeps/*.ron` say what to run).
const TITLES: [(&str, &str); 3] = [
    ("fig7", "Fig. 7: foot clearance H_ao"),
    ("fig8", "Fig. 8: hip height (H_hmax, H_hmin)"),
    ("fig9", "Fig. 9: foot slopes q_b, q_f"),
];

/// The title of the figure whose sweep is `name` ([`TITLES`]).
fn title_of(name: &str) -> anyhow::Result<&'static str> {
    TITLES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            anyhow!("no plot title for the sweep `{name}` (see TITLES in figures/sweeps.rs)")
        })
}

/// One figure's sweep, loaded and expanded.
#[derive(Debug, Clone)]
pub(super) struct Sweep {
    pub(super) name: String,
    pub(super) title: String,
    pub(super) points: Vec<SweepPoint>,
    pub(super) dense: Vec<SweepPoint>,
}

/// Reads and expands `fixtures/sweeps/<name>.ron`; errors name the file, line and column.
pub(super) fn load_sweep(root: &Path, name: &str, opts: &Options) -> anyhow::Result<Sweep> {
    let path = root
        .join("fixtures")
        .join("sweeps")
        .join(format!("{name}.ron"));
    let text = fs::read_to_string(&path)
        .with_context(|| format!("cannot read the sweep file {}", path.display()))?;
    let spec = parse_sweep(&path, &text)?;
    let mut points = expand(&spec, false).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut dense = if opts.dense && spec.dense > 0 {
        expand(&spec, true).map_err(|e| anyhow!("{}: {e}", path.display()))?
    } else {
        Vec::new()
    };
    if let Some(n) = opts.limit {
        points.truncate(n);
        dense.truncate(n);
    }
    Ok(Sweep {
        name: name.to_string(),
        title: title_of(name)?.to_string(),
        points,
        dense,
    })
}

/// Parses a sweep document, naming the file (and line and column for syntax errors).
pub(super) fn parse_sweep(path: &Path, text: &str) -> anyhow::Result<SweepSpec> {
    SweepSpec::from_ron_str(text).map_err(|e| match e {
        PipelineError::Parse {
            line,
            column,
            message,
        } => anyhow!(
            "{}:{line}:{column}: invalid sweep file: {message}",
            path.display()
        ),
        other => anyhow!("{}: invalid sweep: {other}", path.display()),
    })
}

/// The sweeps `--only` selects (all by default), loaded and expanded.
pub(super) fn select_sweeps(root: &Path, opts: &Options) -> anyhow::Result<Vec<Sweep>> {
    let names: Vec<&str> = match &opts.only {
        Some(only) => {
            let Some(name) = FIGURES.iter().find(|f| **f == only.as_str()) else {
                bail!("--only {only} is not a figure: expected one of fig7, fig8, fig9");
            };
            vec![*name]
        }
        None => FIGURES.to_vec(),
    };
    names.iter().map(|n| load_sweep(root, n, opts)).collect()
}
