//! The exploration's files: `front.csv`, `all.csv` and one walk file per front row.

use walkspec_gait::WalkParams;

use crate::ExploreError;
use crate::run::{Exploration, Record};
use crate::space::{FIGURES, Space};

/// One output file: its path relative to the output directory and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// Relative path (`front.csv`, `walks/0001.ron`).
    pub path: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// A number as written in the CSVs: the shortest text that reads back to the same `f64`;
/// empty for NaN.
fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

/// The walk file's path of front row `k` (0-based).
pub fn walk_path(k: usize) -> String {
    format!("walks/{:04}.ron", k + 1)
}

/// The files of `ex` (explored with `space`): `front.csv` (one row per front walk: `walk`,
/// the explored parameters, the [`FIGURES`] of its simulation, `status`), `all.csv` (every
/// evaluation: `island`, `stage`, parameters, figures, `unfit_kinds`, `violation`,
/// `status`) and `walks/NNNN.ron`, a walk file per front row that `walkspec specs --walk`
/// turns back into the row's figures (with the exploration's robot, ground and settings).
pub fn files(ex: &Exploration, space: &Space) -> Result<Vec<OutputFile>, ExploreError> {
    let base = space.base_walk()?;
    let mut out = Vec::with_capacity(ex.front.len() + 2);
    let csv_err = |e: csv::Error| ExploreError::Io {
        path: "csv".into(),
        message: e.to_string(),
    };

    let mut front = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["walk".into()];
    header.extend(ex.names.iter().cloned());
    header.extend(FIGURES.iter().map(|f| f.to_string()));
    header.push("status".into());
    front.write_record(&header).map_err(csv_err)?;
    let mut walks = Vec::with_capacity(ex.front.len());
    for (k, &i) in ex.front.iter().enumerate() {
        let r = &ex.records[i];
        let mut row = vec![walk_path(k)];
        row.extend(r.values.iter().map(|&v| num(v)));
        row.extend(r.outcome.figures.iter().map(|&v| num(v)));
        row.push(r.status.clone());
        front.write_record(&row).map_err(csv_err)?;
        walks.push(OutputFile {
            path: walk_path(k),
            bytes: walk_file(space, &base, &ex.names, r, k)?.into_bytes(),
        });
    }
    out.push(OutputFile {
        path: "front.csv".into(),
        bytes: front
            .into_inner()
            .map_err(|e| csv_err(e.into_error().into()))?,
    });

    let mut all = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["island".into(), "stage".into()];
    header.extend(ex.names.iter().cloned());
    header.extend(FIGURES.iter().map(|f| f.to_string()));
    header.extend(["unfit_kinds", "violation", "status"].map(String::from));
    all.write_record(&header).map_err(csv_err)?;
    for r in &ex.records {
        let mut row = vec![r.island.to_string(), r.stage.to_string()];
        row.extend(r.values.iter().map(|&v| num(v)));
        row.extend(r.outcome.figures.iter().map(|&v| num(v)));
        row.push(r.outcome.unfit_kinds.to_string());
        row.push(num(r.violation));
        row.push(r.status.clone());
        all.write_record(&row).map_err(csv_err)?;
    }
    out.push(OutputFile {
        path: "all.csv".into(),
        bytes: all
            .into_inner()
            .map_err(|e| csv_err(e.into_error().into()))?,
    });
    out.extend(walks);
    Ok(out)
}

fn walk_file(
    space: &Space,
    base: &WalkParams,
    names: &[String],
    r: &Record,
    k: usize,
) -> Result<String, ExploreError> {
    let walk = crate::run::walk_with(base, names, &r.values)
        .map_err(|e| ExploreError::Inputs(format!("front row {}: {e}", k + 1)))?;
    let set: Vec<String> = names
        .iter()
        .zip(&r.values)
        .map(|(name, v)| format!("{name} = {v}"))
        .collect();
    Ok(format!(
        "// Walk {} of the front of exploration `{}` (row {} of front.csv): the space's base\n\
         // walk with {}.\n\
         // Its figures: `walkspec specs --walk {}` with the exploration's --robot, --ground and\n\
         // simulation options.\n{}\n",
        k + 1,
        space.name,
        k + 1,
        set.join(", "),
        walk_path(k),
        walk.to_ron_string()
    ))
}
