//! The figures (what each is made of, which gait sets run it, its CSV columns), the gait sets
//! (the default gait, the paper's timing), and the figures they make of the sweeps'
//! outcomes: one [`Fig`] per set and sweep, its rows, the report's parts and their claims.

use walkspec_pipeline::{PointOutcome, SweepPoint};

use super::outcome::{locate_peak, to_row};
use super::sweeps::Sweep;
use crate::report::{self, FigureRows};
use crate::rows::Row;

/// Which gait sets run a figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Sets {
    /// Every set of [`SETS`]: the paper's figures, under both timings.
    Every,
    /// The default gait alone (the first of [`SETS`]): the figure has its own part of the
    /// report, after the sets' parts.
    DefaultOnly,
}

/// Where a figure's points come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Source {
    /// `fixtures/sweeps/<name>.ron`.
    SweepFile,
    /// The stairs and ramp fixtures, varied in code (`sweeps::terrain_sweep`).
    Terrain,
}

/// A figure of `cargo xtask reproduce-figures`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Figure {
    /// The stem of its files (`fig7` + the set's suffix), the `--only` name.
    pub(crate) name: &'static str,
    /// The title of its plots and of its line in report.md's settings.
    pub(crate) title: &'static str,
    /// Where its points come from.
    pub(crate) source: Source,
    /// Which gait sets run it.
    pub(crate) sets: Sets,
    /// Whether it has a dense sweep (its sweep file's `dense`, run with `--dense`): the golden
    /// files keep its `_dense` CSVs.
    pub(crate) dense: bool,
    /// Whether its CSV has the `hip` column (the hip mode; fig9 runs two).
    pub(crate) hip_column: bool,
    /// Swept names written as CSV columns after `series` (and `hip`): those that are not walk
    /// parameters of [`crate::rows::PARAMS`] (a row without one leaves its cell empty).
    pub(crate) swept_columns: &'static [&'static str],
}

impl Figure {
    /// Whether `set` runs this figure.
    pub(crate) fn runs_in(&self, set: &GaitSet) -> bool {
        match self.sets {
            Sets::Every => true,
            Sets::DefaultOnly => *set == SETS[0],
        }
    }

    /// The title of the report's part of a [`Sets::DefaultOnly`] figure.
    pub(crate) fn part_title(&self) -> String {
        format!("{}, default gait", self.title)
    }
}

/// The figures, in order: the paper's Figs. 7-9 from their sweep files, then the terrain
/// figure (issue 16: peak specifications against stair rise, stair drop and ramp slope, default gait only,
/// no dense sweep).
pub(crate) const FIGURES: [Figure; 4] = [
    Figure {
        name: "fig7",
        title: "Fig. 7: foot clearance H_ao",
        source: Source::SweepFile,
        sets: Sets::Every,
        dense: true,
        hip_column: false,
        swept_columns: &[],
    },
    Figure {
        name: "fig8",
        title: "Fig. 8: hip height (H_hmax, H_hmin)",
        source: Source::SweepFile,
        sets: Sets::Every,
        dense: true,
        hip_column: false,
        swept_columns: &[],
    },
    Figure {
        name: "fig9",
        title: "Fig. 9: foot slopes q_b, q_f",
        source: Source::SweepFile,
        sets: Sets::Every,
        dense: true,
        hip_column: true,
        swept_columns: &[],
    },
    Figure {
        name: "terrain",
        title: "Terrain: stair rise, stair drop, ramp slope",
        source: Source::Terrain,
        sets: Sets::DefaultOnly,
        dense: false,
        hip_column: false,
        swept_columns: &["rise", "drop", "slope"],
    },
];

/// A gait set: how the sweep points' walks are read, and the suffix of its files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GaitSet {
    /// Appended to the figure's name in file names (`fig7` + `_paper`).
    pub(crate) suffix: &'static str,
    /// Heading in the report.
    pub(crate) title: &'static str,
    /// The paper's timing ([`WalkParams::paper_timing`]) instead of the walk's own.
    paper: bool,
}

/// The default (consistent) gait, then the paper's simultaneous timing.
pub(crate) const SETS: [GaitSet; 2] = [
    GaitSet {
        suffix: "",
        title: "Default gait: sequential heel-toe, pivot-aware margin",
        paper: false,
    },
    GaitSet {
        suffix: "_paper",
        title: "The paper's timing: simultaneous pivots, sole-hull margin",
        paper: true,
    },
];

impl GaitSet {
    /// The point as this set runs it.
    fn apply(&self, p: &SweepPoint) -> SweepPoint {
        let mut p = p.clone();
        if self.paper {
            p.walk = p.walk.paper_timing();
        }
        p
    }
}

/// Every point of every figure of the gait sets that run it ([`Figure::runs_in`]), set by
/// set, figure by figure, the dense points after the figure's own: one parallel run balances
/// the load best.
pub(super) fn all_points(sweeps: &[Sweep]) -> Vec<SweepPoint> {
    SETS.iter()
        .flat_map(|set| {
            sweeps
                .iter()
                .filter(|s| s.figure.runs_in(set))
                .flat_map(move |s| s.points.iter().chain(&s.dense).map(move |p| set.apply(p)))
        })
        .collect()
}

/// The outcomes of [`all_points`] as rows, one [`Fig`] per gait set and figure it runs.
pub(super) fn figures_of<'a>(
    sweeps: &'a [Sweep],
    outcomes: &[PointOutcome],
) -> anyhow::Result<Vec<Fig<'a>>> {
    let rows_of = |outcomes: &[PointOutcome]| -> anyhow::Result<Vec<Row>> {
        outcomes.iter().map(to_row).collect()
    };
    let mut figs = Vec::new();
    let mut offset = 0;
    for set in &SETS {
        for sw in sweeps.iter().filter(|s| s.figure.runs_in(set)) {
            let (n, m) = (sw.points.len(), sw.dense.len());
            figs.push(Fig {
                set: *set,
                sweep: sw,
                rows: rows_of(&outcomes[offset..offset + n])?,
                dense: rows_of(&outcomes[offset + n..offset + n + m])?,
            });
            offset += n + m;
        }
    }
    Ok(figs)
}

/// A part of report.md: its heading, the suffix of its files, the heading of its claims and
/// its figures' rows.
pub(super) struct Part<'f> {
    pub(super) title: String,
    pub(super) suffix: &'static str,
    pub(super) claims_heading: &'static str,
    pub(super) figures: Vec<FigureRows<'f>>,
}

/// The heading of the claims of a gait set's part.
pub(crate) const SET_CLAIMS: &str = "The paper's claims";
/// The heading of the claims of a default-only figure's part.
pub(crate) const OWN_CLAIMS: &str = "The claims";

/// The report's parts: per gait set (in [`SETS`] order) the figures every set runs, so the
/// two timings' parts compare like with like; then one part per figure that only the
/// default gait runs ([`Sets::DefaultOnly`]).
pub(super) fn parts<'f>(figs: &'f [Fig<'_>]) -> Vec<Part<'f>> {
    let mut parts: Vec<Part<'f>> = SETS
        .iter()
        .map(|set| Part {
            title: set.title.to_string(),
            suffix: set.suffix,
            claims_heading: SET_CLAIMS,
            figures: figs
                .iter()
                .filter(|f| f.set == *set && f.sweep.figure.sets == Sets::Every)
                .map(Fig::figure_rows)
                .collect(),
        })
        .collect();
    parts.extend(
        figs.iter()
            .filter(|f| f.sweep.figure.sets == Sets::DefaultOnly)
            .map(|f| Part {
                title: f.sweep.figure.part_title(),
                suffix: f.set.suffix,
                claims_heading: OWN_CLAIMS,
                figures: vec![f.figure_rows()],
            }),
    );
    parts
}

/// The claims of each part (in [`parts`] order), with the peaks located from the points'
/// details.
pub(super) fn claims_of(parts: &[Part<'_>]) -> Vec<Vec<report::Claim>> {
    let locate = |row: &Row, quantity: usize, joint: usize| locate_peak(row, quantity, joint);
    parts
        .iter()
        .map(|part| report::claims(&part.figures, &locate))
        .collect()
}

/// One figure of one gait set: its sweep and rows.
pub(super) struct Fig<'a> {
    pub(super) set: GaitSet,
    pub(super) sweep: &'a Sweep,
    pub(super) rows: Vec<Row>,
    pub(super) dense: Vec<Row>,
}

impl Fig<'_> {
    /// `fig7`, `fig7_paper`, ...: the stem of its files.
    pub(super) fn name(&self) -> String {
        format!("{}{}", self.sweep.name, self.set.suffix)
    }

    /// The plot title: the figure's, with the paper's timing named.
    pub(super) fn title(&self) -> String {
        if self.set.paper {
            format!("{} (paper timing)", self.sweep.figure.title)
        } else {
            self.sweep.figure.title.to_string()
        }
    }

    fn figure_rows(&self) -> FigureRows<'_> {
        FigureRows {
            name: &self.sweep.name,
            rows: &self.rows,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_terrain_figure_runs_in_the_default_gait_alone() {
        let terrain = FIGURES.iter().find(|f| f.name == "terrain").unwrap();
        assert!(terrain.runs_in(&SETS[0]) && !terrain.runs_in(&SETS[1]));
        assert!(!terrain.dense);
        for f in FIGURES.iter().filter(|f| f.name != "terrain") {
            assert!(SETS.iter().all(|s| f.runs_in(s)), "{}", f.name);
        }
    }
}
