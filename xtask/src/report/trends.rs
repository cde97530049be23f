//! How a specification moves across a sweep ([`Trend`], and the thresholds of "rises" and
//! "stays almost the same"), and the report's trends of every specification, failed points
//! listed.

use std::fmt::Write as _;

use super::{FigureRows, sorted_by, swept_text};
use crate::rows::{QUANTITIES, Row, UNITS, short};

/// [%] A specification "increases" ("decreases") across a sweep when its last value exceeds
/// (falls below) its first by more than this.
pub(crate) const CHANGE_PCT: f64 = 5.0;
/// [%] A specification "stays almost the same" when it changes by at most this.
pub(crate) const SAME_PCT: f64 = 10.0;

/// How a specification moves across a sweep (rows in increasing parameter order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Trend {
    /// Value at the lowest parameter value.
    pub(crate) first: f64,
    /// Value at the highest parameter value.
    pub(crate) last: f64,
    /// [%] (last - first) / |first| * 100.
    pub(crate) change_pct: f64,
    /// +1 non-decreasing, -1 non-increasing, 0 neither (over the successful points).
    pub(crate) monotone: i8,
    /// Successful points the trend is taken over.
    pub(crate) points: usize,
}

impl Trend {
    /// The trend of `value` over `rows` (in order), skipping failed points; None if fewer
    /// than two points succeeded.
    pub(crate) fn of(rows: &[&Row], value: impl Fn(&Row) -> f64) -> Option<Trend> {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.outcome.is_ok())
            .map(|r| value(r))
            .filter(|x| x.is_finite())
            .collect();
        if v.len() < 2 {
            return None;
        }
        let (first, last) = (v[0], v[v.len() - 1]);
        let up = v.windows(2).all(|w| w[1] >= w[0]);
        let down = v.windows(2).all(|w| w[1] <= w[0]);
        Some(Trend {
            first,
            last,
            change_pct: if first != 0.0 {
                100.0 * (last - first) / first.abs()
            } else {
                f64::NAN
            },
            monotone: if up && !down {
                1
            } else if down && !up {
                -1
            } else if up && down {
                1
            } else {
                0
            },
            points: v.len(),
        })
    }

    fn monotone_text(&self) -> &'static str {
        match self.monotone {
            1 => "rising",
            -1 => "falling",
            _ => "not monotone",
        }
    }

    /// "a -> b (+x %, rising)".
    pub(crate) fn text(&self) -> String {
        format!(
            "{} -> {} ({:+.1} %, {})",
            short(self.first),
            short(self.last),
            self.change_pct,
            self.monotone_text()
        )
    }
}

/// The parameter a group is ordered by: its first swept parameter that varies.
fn order_key(group: &[&Row]) -> String {
    crate::rows::varying_names(group)
        .into_iter()
        .next()
        .or_else(|| {
            group
                .first()
                .and_then(|r| r.swept.first())
                .map(|(n, _)| n.clone())
        })
        .unwrap_or_else(|| "H_ao".into())
}

/// The trends of every specification of one set's figures.
pub(super) fn trends(s: &mut String, figures: &[FigureRows<'_>], suffix: &str) {
    for f in figures {
        for (label, group) in crate::plots::groups(f.rows) {
            let key = order_key(&group);
            let group = sorted_by(group.into_iter(), &key);
            let failed = group.iter().filter(|r| r.outcome.is_err()).count();
            let _ = writeln!(
                s,
                "#### {}{suffix} {label}, by {key} ({} points, {failed} failed)\n",
                f.name,
                group.len()
            );
            let _ = writeln!(s, "| spec | hip | knee | ankle |");
            let _ = writeln!(s, "|---|---|---|---|");
            for (q, unit) in UNITS.iter().enumerate() {
                let cells: Vec<String> = (0..3)
                    .map(|j| {
                        Trend::of(&group, |r| r.peak(q, j))
                            .map_or_else(|| "-".to_string(), |t| t.text())
                    })
                    .collect();
                let _ = writeln!(
                    s,
                    "| peak {} [{unit}] | {} |",
                    QUANTITIES[q],
                    cells.join(" | ")
                );
            }
            for r in group.iter().filter(|r| r.outcome.is_err()) {
                let at = swept_text(r);
                let _ = writeln!(
                    s,
                    "\n- failed at {at}: {}",
                    r.outcome.as_ref().err().map_or("", |e| e.as_str())
                );
            }
            let _ = writeln!(s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::row;
    use super::*;

    #[test]
    fn trend_reads_first_last_and_monotony() {
        let rows = [
            row(
                "a",
                "fixed",
                &[("H_ao", 0.1)],
                [0.1, 0.8, 0.78, 0.2, 0.2],
                1.0,
            ),
            row(
                "a",
                "fixed",
                &[("H_ao", 0.2)],
                [0.2, 0.8, 0.78, 0.2, 0.2],
                1.5,
            ),
            row(
                "a",
                "fixed",
                &[("H_ao", 0.3)],
                [0.3, 0.8, 0.78, 0.2, 0.2],
                1.2,
            ),
        ];
        let refs: Vec<&Row> = rows.iter().collect();
        let t = Trend::of(&refs, |r| r.peak(0, 0)).unwrap();
        assert_eq!((t.first, t.last, t.monotone, t.points), (10.0, 12.0, 0, 3));
        assert!((t.change_pct - 20.0).abs() < 1e-9);
        let t = Trend::of(&refs[..2], |r| r.peak(0, 0)).unwrap();
        assert_eq!(t.monotone, 1);
        assert!(Trend::of(&refs[..1], |r| r.peak(0, 0)).is_none());
    }
}
