//! The "did the simulated robot walk the plan" table: per figure the worst tracking value
//! over the successful points, where, and how many points are within the default walk's
//! bounds.

use std::fmt::Write as _;

use super::{SetReport, swept_text};
use crate::rows::Row;
use walkspec_pipeline::WALKED;

/// The "did the simulated robot walk the plan" table of one set: per figure, the worst
/// value over the successful points and where, and how many points are within the bound.
pub(super) fn walked_table(s: &mut String, set: &SetReport<'_>) {
    let number = |x: f64, unit: &str, scale: f64| {
        if x.is_infinite() {
            "an event not seen".to_string()
        } else {
            format!("{:.1} {unit}", x * scale)
        }
    };
    let points: Vec<(&str, &Row, &crate::rows::Detail)> = set
        .figures
        .iter()
        .flat_map(|f| {
            f.rows.iter().filter_map(move |r| {
                let d = r.outcome.as_ref().ok()?.detail.as_ref()?;
                Some((f.name, r, d))
            })
        })
        .collect();
    let total: usize = set.figures.iter().map(|f| f.rows.len()).sum();
    let _ = writeln!(
        s,
        "{} of {total} points simulated (failed points are listed under the trends). Worst over \
         them, and how many are within the default walk's bound:\n",
        points.len()
    );
    let _ = writeln!(s, "| figure | worst | at | bound | within |");
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (i, f) in WALKED.iter().enumerate() {
        let (name, unit, scale) = (f.name, f.unit, &f.scale);
        let worse = |a: f64, b: f64| if f.at_least { a < b } else { a > b };
        let mut worst: Option<(f64, &str, &Row)> = None;
        let mut within = 0;
        for &(fig, r, d) in &points {
            let v = d.walked[i];
            within += usize::from(f.holds(v));
            if worst.is_none_or(|(w, _, _)| worse(v, w) || v.is_nan()) {
                worst = Some((v, fig, r));
            }
        }
        let (value, at) = worst.map_or(("-".to_string(), "-".to_string()), |(v, fig, r)| {
            let at = swept_text(r);
            (
                number(v, unit, *scale),
                format!("{fig} {} hip, {at}", r.hip),
            )
        });
        let cmp = if f.at_least { ">=" } else { "<=" };
        let _ = writeln!(
            s,
            "| {name} | {value} | {at} | {cmp} {} | {within}/{} |",
            number(f.bound, unit, *scale),
            points.len()
        );
    }
    let _ = writeln!(s);
}

/// The default walk's "did it walk the plan" table: each figure measured against its bound.
pub(super) fn default_walk_table(s: &mut String, walked: &[f64; 8]) {
    let _ = writeln!(s, "| figure | measured | bound | holds |");
    let _ = writeln!(s, "|---|---|---|---|");
    for (f, &v) in WALKED.iter().zip(walked) {
        let cmp = if f.at_least { ">=" } else { "<=" };
        let holds = if f.holds(v) { "yes" } else { "**no**" };
        let _ = writeln!(
            s,
            "| {} | {} | {cmp} {} | {holds} |",
            f.name,
            f.show(v),
            f.show(f.bound)
        );
    }
    let _ = writeln!(s);
}
