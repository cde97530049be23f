//! `report.md`: each of the paper's claims about Figs. 7-9 beside the measured numbers, with a
//! stated rule for whether it holds, an explanation from the data where it does not, and the
//! trend of every specification across every series.
//!
//! The report is a function of the rows alone (no times, no thread counts), so it is as
//! deterministic as the data files.

use std::fmt::Write as _;

use crate::rows::{JOINTS, QUANTITIES, Row, UNITS, short};

/// [%] A specification "increases" ("decreases") across a sweep when its last value exceeds
/// (falls below) its first by more than this.
pub(crate) const CHANGE_PCT: f64 = 5.0;
/// [%] A specification "stays almost the same" when it changes by at most this.
pub(crate) const SAME_PCT: f64 = 10.0;
/// [m] The hip "cannot be held high" when the highest reachable H_hmax at the smallest slope is
/// lower than at the largest slope by more than this.
pub(crate) const HIP_DROP: f64 = 0.01;
/// How many of the six torque and speed specifications must increase for "almost all".
pub(crate) const ALMOST_ALL: usize = 5;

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

/// Where a peak sits, found by rerunning a point in full: supplied by the caller so the
/// report stays a function of data.
pub(crate) type Locate<'a> = dyn Fn(&Row, usize, usize) -> Option<String> + 'a;

/// One figure's rows, as the report needs them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FigureRows<'a> {
    /// `fig7`, `fig8` or `fig9`.
    pub(crate) name: &'a str,
    /// The sweep's rows (not the dense ones).
    pub(crate) rows: &'a [Row],
}

/// A claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Verdict {
    /// The rule is met.
    Holds,
    /// The rule is not met.
    Fails,
    /// Not enough successful points to judge.
    Undetermined,
}

impl Verdict {
    /// "holds", "does not hold" or "undetermined".
    pub(crate) fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "does not hold",
            Verdict::Undetermined => "undetermined",
        }
    }
}

/// One row of the claims table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Claim {
    /// `Fig. 7` ...
    pub(crate) figure: String,
    /// The paper's claim.
    pub(crate) claim: String,
    /// The rule it is judged by.
    pub(crate) rule: String,
    /// The measured numbers.
    pub(crate) measured: String,
    /// The verdict.
    pub(crate) verdict: Verdict,
    /// Why it does not hold (from the data), or empty.
    pub(crate) why: String,
}

fn sorted_by<'a>(rows: impl Iterator<Item = &'a Row>, key: &str) -> Vec<&'a Row> {
    let mut v: Vec<&Row> = rows.collect();
    v.sort_by(|a, b| a.param(key).total_cmp(&b.param(key)));
    v
}

/// The first group (series, hip) of a figure in order of appearance.
fn first_group(rows: &[Row]) -> Vec<&Row> {
    let Some(first) = rows.first() else {
        return Vec::new();
    };
    rows.iter()
        .filter(|r| r.series == first.series && r.hip == first.hip)
        .collect()
}

/// The swept parameters of a row, "name = value, ...".
fn swept_text(row: &Row) -> String {
    row.swept
        .iter()
        .map(|(n, v)| format!("{n} = {}", short(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn spec_name(quantity: usize, joint: usize) -> String {
    format!("{} {}", JOINTS[joint], QUANTITIES[quantity])
}

/// Explains a trend from where the peaks sit at the sweep's two ends.
fn peak_story(ends: [&Row; 2], quantity: usize, joint: usize, locate: &Locate<'_>) -> String {
    let mut s = String::new();
    for (i, row) in ends.iter().enumerate() {
        let value = row.peak(quantity, joint);
        let at = swept_text(row);
        let where_ = locate(row, quantity, joint).unwrap_or_else(|| "location unknown".into());
        if i > 0 {
            s.push_str("; ");
        }
        let _ = write!(
            s,
            "at {at} the {} peak is {} {} ({where_})",
            spec_name(quantity, joint),
            short(value),
            UNITS[quantity]
        );
    }
    s
}

fn fig7_claims(rows: &[Row], locate: &Locate<'_>) -> Vec<Claim> {
    let group = sorted_by(first_group(rows).into_iter(), "H_ao");
    let mut measured = Vec::new();
    let mut rising = 0;
    let mut judged = 0;
    let mut not_rising = Vec::new();
    for quantity in 0..2 {
        for joint in 0..3 {
            if let Some(t) = Trend::of(&group, |r| r.peak(quantity, joint)) {
                judged += 1;
                if t.change_pct > CHANGE_PCT {
                    rising += 1;
                } else {
                    not_rising.push((quantity, joint, t));
                }
                measured.push(format!("{}: {}", spec_name(quantity, joint), t.text()));
            }
        }
    }
    let verdict = if judged < 6 {
        Verdict::Undetermined
    } else if rising >= ALMOST_ALL {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut why = String::new();
    if verdict == Verdict::Fails && group.len() >= 2 {
        let ends = [group[0], group[group.len() - 1]];
        for (quantity, joint, t) in &not_rising {
            let _ = write!(
                why,
                "{} changes by {:+.1} % only: {}. ",
                spec_name(*quantity, *joint),
                t.change_pct,
                peak_story(ends, *quantity, *joint, locate)
            );
        }
    }
    vec![Claim {
        figure: "Fig. 7".into(),
        claim:
            "higher foot clearance H_ao needs larger maximal torque and speed at almost all joints"
                .into(),
        rule: format!(
            "from the lowest to the highest H_ao, at least {ALMOST_ALL} of the 6 peak torques and speeds rise by more than {CHANGE_PCT} % ({rising} of {judged} do)"
        ),
        measured: measured.join("; "),
        verdict,
        why: why.trim_end().to_string(),
    }]
}

fn fig8_claims(rows: &[Row], locate: &Locate<'_>) -> Vec<Claim> {
    let group = sorted_by(first_group(rows).into_iter(), "H_hmax");
    let knee = Trend::of(&group, |r| r.peak(0, 1));
    let ends = (group.len() >= 2).then(|| [group[0], group[group.len() - 1]]);
    let (verdict, measured) = match knee {
        None => (
            Verdict::Undetermined,
            "too few successful points".to_string(),
        ),
        Some(t) => (
            if t.change_pct < -CHANGE_PCT {
                Verdict::Holds
            } else {
                Verdict::Fails
            },
            format!("knee torque: {}", t.text()),
        ),
    };
    let why = match (verdict, ends) {
        (Verdict::Fails, Some(ends)) => peak_story(ends, 0, 1, locate),
        _ => String::new(),
    };
    let mut claims = vec![Claim {
        figure: "Fig. 8".into(),
        claim: "a higher hip (H_hmax, H_hmin) lowers the knee's maximal torque".into(),
        rule: format!(
            "the knee's peak torque falls by more than {CHANGE_PCT} % from the lowest to the highest hip"
        ),
        measured,
        verdict,
        why,
    }];
    let mut measured = Vec::new();
    let mut same = 0;
    let mut judged = 0;
    let mut moved = Vec::new();
    for quantity in 0..2 {
        for joint in 0..3 {
            if (quantity, joint) == (0, 1) {
                continue;
            }
            if let Some(t) = Trend::of(&group, |r| r.peak(quantity, joint)) {
                judged += 1;
                if t.change_pct.abs() <= SAME_PCT {
                    same += 1;
                } else {
                    moved.push((quantity, joint, t));
                }
                measured.push(format!("{}: {}", spec_name(quantity, joint), t.text()));
            }
        }
    }
    let verdict = if judged < 5 {
        Verdict::Undetermined
    } else if same == judged {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut why = String::new();
    if let (Verdict::Fails, Some(ends)) = (verdict, ends) {
        for (quantity, joint, t) in &moved {
            let _ = write!(
                why,
                "{} changes by {:+.1} %: {}. ",
                spec_name(*quantity, *joint),
                t.change_pct,
                peak_story(ends, *quantity, *joint, locate)
            );
        }
    }
    claims.push(Claim {
        figure: "Fig. 8".into(),
        claim: "the other specifications (hip and ankle torque, all speeds) stay almost the same".into(),
        rule: format!(
            "each of the other 5 peak torques and speeds changes by at most {SAME_PCT} % ({same} of {judged} do)"
        ),
        measured: measured.join("; "),
        verdict,
        why: why.trim_end().to_string(),
    });
    claims
}

/// The rows of fig9's equal-slope series (q_b = q_f on every point) in `hip` mode, by slope.
fn equal_slopes<'a>(rows: &'a [Row], hip: &str) -> Vec<&'a Row> {
    let mut labels: Vec<&str> = Vec::new();
    for r in rows {
        if !labels.contains(&r.series.as_str()) {
            labels.push(&r.series);
        }
    }
    let label = labels.into_iter().find(|l| {
        let members: Vec<&Row> = rows.iter().filter(|r| r.series == *l).collect();
        members.len() >= 2
            && members.iter().all(|r| r.param("q_b") == r.param("q_f"))
            && members
                .iter()
                .any(|r| r.param("q_b") != members[0].param("q_b"))
    });
    match label {
        Some(l) => sorted_by(rows.iter().filter(|r| r.series == l && r.hip == hip), "q_b"),
        None => Vec::new(),
    }
}

fn fig9_claims(rows: &[Row], locate: &Locate<'_>) -> Vec<Claim> {
    let mut claims = Vec::new();
    let high = equal_slopes(rows, "highest");
    let smallest = high.first().map_or(f64::NAN, |r| r.param("q_b"));
    let flat_note = if smallest == 0.0 {
        String::new()
    } else {
        format!(
            " (q_b = q_f = 0 is not in the sweep: its smallest slope, {} rad, stands in for flat feet)",
            short(smallest)
        )
    };
    // (a) the hip cannot be held high with flat feet.
    let hip = Trend::of(&high, |r| r.param("H_hmax"));
    let by_slope = high
        .iter()
        .filter(|r| r.outcome.is_ok())
        .map(|r| format!("{}: {}", short(r.param("q_b")), short(r.param("H_hmax"))))
        .collect::<Vec<_>>()
        .join(", ");
    let (verdict, measured) = match hip {
        Some(t) => (
            if t.last - t.first > HIP_DROP {
                Verdict::Holds
            } else {
                Verdict::Fails
            },
            format!(
                "highest reachable H_hmax [m]: {}; by slope [rad]: {by_slope}{flat_note}",
                t.text()
            ),
        ),
        None => (Verdict::Undetermined, "too few successful points".into()),
    };
    let why = match (verdict, hip) {
        (Verdict::Fails, Some(t)) => format!(
            "the highest hip the legs reach rises by only {} cm from the smallest to the largest slope ({by_slope})",
            short(100.0 * (t.last - t.first))
        ),
        _ => String::new(),
    };
    claims.push(Claim {
        figure: "Fig. 9".into(),
        claim: "with q_b = q_f = 0 the hip cannot be held high (large slopes let it stay high)".into(),
        rule: format!(
            "with the highest hip the legs reach, H_hmax at the smallest slope is more than {} cm below H_hmax at the largest slope",
            short(HIP_DROP * 100.0)
        ),
        measured,
        verdict,
        why,
    });
    // (b) flat feet need a large knee torque; (c) large slopes raise knee speed and power.
    let judge = |quantity: usize, rising: bool, claim: &str, hip_mode: &str, rows_: &[&Row]| {
        let trend = Trend::of(rows_, |r| r.peak(quantity, 1));
        let ends = (rows_.len() >= 2).then(|| [rows_[0], rows_[rows_.len() - 1]]);
        let (verdict, measured) = match trend {
            None => (
                Verdict::Undetermined,
                "too few successful points".to_string(),
            ),
            Some(t) => {
                let ok = if rising {
                    t.change_pct > CHANGE_PCT
                } else {
                    t.change_pct < -CHANGE_PCT
                };
                (
                    if ok { Verdict::Holds } else { Verdict::Fails },
                    format!(
                        "knee {} [{}]: {}",
                        QUANTITIES[quantity],
                        UNITS[quantity],
                        t.text()
                    ),
                )
            }
        };
        let why = match (verdict, ends) {
            (Verdict::Fails, Some(ends)) => peak_story(ends, quantity, 1, locate),
            _ => String::new(),
        };
        Claim {
            figure: "Fig. 9".into(),
            claim: format!("{claim} ({hip_mode} hip)"),
            rule: format!(
                "the knee's peak {} {} by more than {CHANGE_PCT} % from the smallest equal slope q_b = q_f to the largest",
                QUANTITIES[quantity],
                if rising { "rises" } else { "falls" }
            ),
            measured,
            verdict,
            why,
        }
    };
    let fixed = equal_slopes(rows, "fixed");
    for (mode, set) in [("highest", &high), ("fixed", &fixed)] {
        if set.is_empty() {
            continue;
        }
        claims.push(judge(
            0,
            false,
            "with q_b = q_f = 0 the knee needs a large maximal torque",
            mode,
            set,
        ));
        claims.push(judge(
            1,
            true,
            "large q_b, q_f raise the knee's maximal speed",
            mode,
            set,
        ));
        claims.push(judge(
            2,
            true,
            "large q_b, q_f raise the knee's maximal power",
            mode,
            set,
        ));
    }
    claims
}

/// The claims of the figures present.
pub(crate) fn claims(figures: &[FigureRows<'_>], locate: &Locate<'_>) -> Vec<Claim> {
    let mut out = Vec::new();
    for f in figures {
        out.extend(match f.name {
            "fig7" => fig7_claims(f.rows, locate),
            "fig8" => fig8_claims(f.rows, locate),
            "fig9" => fig9_claims(f.rows, locate),
            _ => Vec::new(),
        });
    }
    out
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

/// One gait set's part of the report: its rows per figure and its claims.
#[derive(Debug, Clone)]
pub(crate) struct SetReport<'a> {
    /// Heading, e.g. "default gait (sequential heel-toe, pivot-aware margin)".
    pub(crate) title: &'a str,
    /// The suffix of its files (`""`, `"_paper"`).
    pub(crate) suffix: &'a str,
    /// Its figures' rows.
    pub(crate) figures: Vec<FigureRows<'a>>,
    /// Its claims.
    pub(crate) claims: &'a [Claim],
}

/// The bounds the default walk meets (the acceptance figures of `docs/results.md`), for the
/// "walked the plan" table: base x and z [m], pitch [rad], event time [s], CoP fraction [-],
/// torque disagreement single-support peak, whole-walk peak, steady RMS [-].
pub(crate) const WALKED_BOUNDS: [f64; 8] = [0.01, 0.01, 0.01, 0.01, 0.95, 0.10, 0.30, 0.05];

/// The "did the simulated robot walk the plan" table of one set: per figure, the worst
/// value over the successful points and where, and how many points are within the bound.
fn walked_table(s: &mut String, set: &SetReport<'_>) {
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

/// The claims table of one set, and why the failing ones fail.
fn claims_table(s: &mut String, claims: &[Claim]) {
    let _ = writeln!(s, "| figure | claim | rule | measured | verdict |");
    let _ = writeln!(s, "|---|---|---|---|---|");
    for c in claims {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | **{}** |",
            c.figure,
            c.claim,
            c.rule,
            c.measured,
            c.verdict.text()
        );
    }
    let failing: Vec<&Claim> = claims
        .iter()
        .filter(|c| c.verdict != Verdict::Holds)
        .collect();
    if !failing.is_empty() {
        let _ = writeln!(s, "\nWhere a claim does not hold:\n");
        for c in failing {
            let why = if c.why.is_empty() {
                "no explanation could be derived from the data".to_string()
            } else {
                c.why.clone()
            };
            let _ = writeln!(
                s,
                "- {} ({}): {}: {}",
                c.figure,
                c.verdict.text(),
                c.claim,
                why
            );
        }
    }
    let _ = writeln!(s);
}

/// The trends of every specification of one set's figures.
fn trends(s: &mut String, figures: &[FigureRows<'_>], suffix: &str) {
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

/// The Markdown report: per gait set the claims, whether the simulation walked the plan
/// and the trends of every specification.
pub(crate) fn markdown(sets: &[SetReport<'_>], settings: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Reproduction of Huang, Kajita et al. 1999, Figs. 7-9\n"
    );
    let _ = writeln!(
        s,
        "Generated by `cargo xtask reproduce-figures`. Every number below is read from the CSV \
         files next to this report (steady steps only, larger of the two legs, SI units).\n"
    );
    let _ = writeln!(s, "## Settings\n\n{settings}\n");
    let _ = writeln!(
        s,
        "Rules: a specification rises (falls) when its value at the highest swept value exceeds \
         (is below) its value at the lowest by more than {CHANGE_PCT} %; it stays almost the \
         same when it changes by at most {SAME_PCT} %. Ranges are those of the sweep files, \
         not tuned to the claims.\n"
    );
    for set in sets {
        let files: Vec<String> = set
            .figures
            .iter()
            .map(|f| format!("`{}{}.csv`", f.name, set.suffix))
            .collect();
        let _ = writeln!(s, "## {} ({})\n", set.title, files.join(", "));
        let _ = writeln!(s, "### The paper's claims\n");
        claims_table(&mut s, set.claims);
        let _ = writeln!(s, "### Did the simulated robot walk the plan?\n");
        walked_table(&mut s, set);
        let _ = writeln!(s, "### Trends of every specification\n");
        let _ = writeln!(
            s,
            "Per series and hip mode, from the lowest to the highest swept value: first -> last \
             (change, monotone or not).\n"
        );
        trends(&mut s, &set.figures, set.suffix);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rows::Measured;

    fn row(series: &str, hip: &str, swept: &[(&str, f64)], params: [f64; 5], k: f64) -> Row {
        Row {
            series: series.into(),
            hip: hip.into(),
            point: 0,
            swept: swept.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
            params,
            outcome: Ok(Measured {
                x_sd: 0.1,
                x_ed: 0.05,
                margin: 0.02,
                peaks: [
                    [10.0 * k, 20.0, 30.0 * k],
                    [1.0 * k, 2.0 * k, 3.0 * k],
                    [5.0, 6.0, 7.0],
                ],
                detail: None,
            }),
        }
    }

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

    #[test]
    fn fig7_rule_counts_rising_specs() {
        // Knee torque is flat (20 at both ends): 5 of 6 rise, the claim holds.
        let rows = [
            row(
                "a",
                "fixed",
                &[("H_ao", 0.3)],
                [0.3, 0.8, 0.78, 0.2, 0.2],
                2.0,
            ),
            row(
                "a",
                "fixed",
                &[("H_ao", 0.1)],
                [0.1, 0.8, 0.78, 0.2, 0.2],
                1.0,
            ),
        ];
        let none = |_: &Row, _: usize, _: usize| None;
        let c = fig7_claims(&rows, &none);
        assert_eq!(c[0].verdict, Verdict::Holds, "{c:?}");
        // Reversed effect: everything falls, the claim fails and the report says why.
        let rows = [
            row(
                "a",
                "fixed",
                &[("H_ao", 0.1)],
                [0.1, 0.8, 0.78, 0.2, 0.2],
                2.0,
            ),
            row(
                "a",
                "fixed",
                &[("H_ao", 0.3)],
                [0.3, 0.8, 0.78, 0.2, 0.2],
                1.0,
            ),
        ];
        let at = |_: &Row, _: usize, _: usize| Some("knee_L, stance".to_string());
        let c = fig7_claims(&rows, &at);
        assert_eq!(c[0].verdict, Verdict::Fails);
        assert!(c[0].why.contains("knee_L, stance"), "{}", c[0].why);
        let md = markdown(
            &[SetReport {
                title: "default gait",
                suffix: "",
                figures: vec![FigureRows {
                    name: "fig7",
                    rows: &rows,
                }],
                claims: &c,
            }],
            "x",
        );
        assert!(md.contains("does not hold") && md.contains("#### fig7 a (fixed hip)"));
        assert!(md.contains("## default gait (`fig7.csv`)"), "{md}");
    }

    #[test]
    fn fig9_finds_the_equal_slope_series() {
        let rows = [
            row(
                "q_b = q_f",
                "highest",
                &[("q_b", 0.0), ("q_f", 0.0)],
                [0.2, 0.7, 0.68, 0.0, 0.0],
                2.0,
            ),
            row(
                "q_b = q_f",
                "highest",
                &[("q_b", 0.3), ("q_f", 0.3)],
                [0.2, 0.8, 0.78, 0.3, 0.3],
                1.0,
            ),
            row(
                "q_b",
                "highest",
                &[("q_b", 0.3)],
                [0.2, 0.8, 0.78, 0.3, 0.25],
                1.0,
            ),
        ];
        let none = |_: &Row, _: usize, _: usize| None;
        let c = fig9_claims(&rows, &none);
        assert_eq!(c[0].verdict, Verdict::Holds, "{c:?}");
        // Knee torque is flat (fails), knee speed falls 4 -> 2 (fails), power is flat.
        assert_eq!(c[1].verdict, Verdict::Fails);
        assert_eq!(c[2].verdict, Verdict::Fails);
        assert!(
            c[2].why.contains("knee speed peak is 4 rad/s"),
            "{}",
            c[2].why
        );
        assert_eq!(equal_slopes(&rows, "fixed").len(), 0);
    }
}
