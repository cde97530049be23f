//! The "did the simulated robot walk the plan" table: per figure the worst tracking value
//! over the successful points, where, and how many points are within the default walk's
//! bounds.

use std::fmt::Write as _;

use super::{SetReport, swept_text};
use crate::rows::Row;

/// The bounds the default walk meets (the acceptance figures of `docs/results.md`), for the
/// "walked the plan" table: base x and z [m], pitch [rad], event time [s], CoP fraction [-],
/// torque disagreement single-support peak, whole-walk peak, steady RMS [-].
pub(crate) const WALKED_BOUNDS: [f64; 8] = [0.01, 0.01, 0.01, 0.01, 0.95, 0.10, 0.30, 0.05];

/// The "did the simulated robot walk the plan" table of one set: per figure, the worst
/// value over the successful points and where, and how many points are within the bound.
pub(super) fn walked_table(s: &mut String, set: &SetReport<'_>) {
    type Get = fn(&crate::rows::Detail) -> f64;
    // (name, unit, scale from SI to the unit, value, larger is better)
    let figures: [(&str, &str, f64, Get, bool); 8] = [
        ("base x deviation", "mm", 1e3, |d| d.base.x, false),
        ("base z deviation", "mm", 1e3, |d| d.base.z, false),
        (
            "trunk pitch deviation",
            "mrad",
            1e3,
            |d| d.base.pitch,
            false,
        ),
        (
            "contact event time, seen - planned",
            "ms",
            1e3,
            |d| d.events,
            false,
        ),
        (
            "single-support CoP within 1 cm of the ZMP",
            "%",
            1e2,
            |d| d.cop,
            true,
        ),
        (
            "single-support peak torque, sim / est - 1",
            "%",
            1e2,
            |d| d.torque[0],
            false,
        ),
        (
            "whole-walk peak torque, sim / est - 1",
            "%",
            1e2,
            |d| d.torque[1],
            false,
        ),
        (
            "steady RMS torque, sim / est - 1",
            "%",
            1e2,
            |d| d.torque[2],
            false,
        ),
    ];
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
    for (i, (name, unit, scale, get, larger_is_better)) in figures.iter().enumerate() {
        let bound = WALKED_BOUNDS[i];
        let worse = |a: f64, b: f64| if *larger_is_better { a < b } else { a > b };
        let mut worst: Option<(f64, &str, &Row)> = None;
        let mut within = 0;
        for &(fig, r, d) in &points {
            let v = get(d);
            let ok = if *larger_is_better {
                v >= bound
            } else {
                v <= bound
            };
            within += usize::from(ok);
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
        let cmp = if *larger_is_better { ">=" } else { "<=" };
        let _ = writeln!(
            s,
            "| {name} | {value} | {at} | {cmp} {} | {within}/{} |",
            number(bound, unit, *scale),
            points.len()
        );
    }
    let _ = writeln!(s);
}
