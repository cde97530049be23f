//! The gait sets (the default gait, the paper's timing) and the figures they make of the
//! sweeps' outcomes: one [`Fig`] per set and sweep, its rows, and each set's claims.

use walkspec_pipeline::{PointOutcome, SweepPoint};

use super::outcome::{locate_peak, to_row};
use super::sweeps::Sweep;
use crate::report::{self, FigureRows};
use crate::rows::Row;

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

/// Every point of every figure of both gait sets, set by set, figure by figure, the dense
/// points after the figure's own: one parallel run balances the load best.
pub(super) fn all_points(sweeps: &[Sweep]) -> Vec<SweepPoint> {
    SETS.iter()
        .flat_map(|set| {
            sweeps
                .iter()
                .flat_map(move |s| s.points.iter().chain(&s.dense).map(move |p| set.apply(p)))
        })
        .collect()
}

/// The outcomes of [`all_points`] as rows, one [`Fig`] per gait set and figure.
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
        for sw in sweeps {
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

/// The claims of each gait set (in [`SETS`] order), with the peaks located from the points'
/// details.
pub(super) fn claims_of(figs: &[Fig<'_>]) -> Vec<Vec<report::Claim>> {
    let locate = |row: &Row, quantity: usize, joint: usize| locate_peak(row, quantity, joint);
    SETS.iter()
        .map(|set| report::claims(&set_rows(figs, set), &locate))
        .collect()
}

/// The figures of one gait set, as the report reads them.
pub(super) fn set_rows<'f>(figs: &'f [Fig<'_>], set: &GaitSet) -> Vec<FigureRows<'f>> {
    figs.iter()
        .filter(|f| f.set == *set)
        .map(Fig::figure_rows)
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

    /// The plot title: the sweep's, with the paper's timing named.
    pub(super) fn title(&self) -> String {
        if self.set.paper {
            format!("{} (paper timing)", self.sweep.title)
        } else {
            self.sweep.title.clone()
        }
    }

    fn figure_rows(&self) -> FigureRows<'_> {
        FigureRows {
            name: &self.sweep.name,
            rows: &self.rows,
        }
    }
}
