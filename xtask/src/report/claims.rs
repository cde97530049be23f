//! The paper's claims about Figs. 7-9, and issue 16's about the terrain figure, each judged by
//! a stated rule on the rows, with an explanation from where the peaks sit when it does not
//! hold.

use std::fmt::Write as _;

use super::trends::{CHANGE_PCT, SAME_PCT, Trend};
use super::{FigureRows, sorted_by, swept_text};
use crate::rows::{JOINTS, QUANTITIES, Row, UNITS, short};

/// [m] The hip "cannot be held high" when the highest reachable H_hmax at the smallest slope is
/// lower than at the largest slope by more than this.
pub(crate) const HIP_DROP: f64 = 0.01;
/// How many of the six torque and speed specifications must increase for "almost all".
pub(crate) const ALMOST_ALL: usize = 5;

/// Where a peak sits, found by rerunning a point in full: supplied by the caller so the
/// report stays a function of data.
pub(crate) type Locate<'a> = dyn Fn(&Row, usize, usize) -> Option<String> + 'a;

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

/// The first group (series, hip) of a figure in order of appearance.
fn first_group(rows: &[Row]) -> Vec<&Row> {
    let Some(first) = rows.first() else {
        return Vec::new();
    };
    rows.iter()
        .filter(|r| r.series == first.series && r.hip == first.hip)
        .collect()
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

/// [m] The stair rise the terrain claims set against level ground: the stairs fixture's
/// (`fixtures/walks/stairs_up.ron`, one of the terrain figure's rises).
pub(crate) const STAIRS_RISE: f64 = 0.15;
/// [rad] The ramp slope the terrain claim sets against level ground: the ramp fixture's 10
/// degrees (`fixtures/walks/ramp_10deg.ron`, one of the terrain figure's slopes).
pub(crate) const RAMP_SLOPE: f64 = 10.0_f64.to_radians();

/// The row of `series` whose swept `name` is `value` (to 1e-12).
fn row_at<'a>(rows: &'a [Row], series: &str, name: &str, value: f64) -> Option<&'a Row> {
    rows.iter()
        .find(|r| r.series == series && (r.value(name) - value).abs() <= 1e-12)
}

/// A terrain claim: climbing (series `series` at `name` = `at`, `at_text` with its unit)
/// needs a larger knee peak
/// `quantity` than level walking (the same series at `name` = 0), by more than
/// [`CHANGE_PCT`]. Where it does not hold, `why` says by how much the knee's peak changes,
/// what rises instead between the same two points, and where the knee's peaks sit.
fn climb_claim(
    rows: &[Row],
    (series, name, at, at_text): (&str, &str, f64, &str),
    quantity: usize,
    claim: &str,
    locate: &Locate<'_>,
) -> Claim {
    let what = format!("{} {}", JOINTS[1], QUANTITIES[quantity]);
    let rule = format!(
        "the knee's peak {} at {name} = {at_text} exceeds level walking's ({name} = 0, the same walk with the terrain removed) by more than {CHANGE_PCT} %",
        QUANTITIES[quantity],
    );
    let (level, up) = (
        row_at(rows, series, name, 0.0),
        row_at(rows, series, name, at),
    );
    let trend = match (level, up) {
        (Some(l), Some(u)) => Trend::of(&[l, u], |r| r.peak(quantity, 1)),
        _ => None,
    };
    let (Some(t), Some(level), Some(up)) = (trend, level, up) else {
        let state = |r: Option<&Row>, v: f64| match r {
            None => format!("{name} = {} is not in the sweep", short(v)),
            Some(r) if r.outcome.is_err() => format!("{name} = {} failed", short(v)),
            Some(_) => format!("{name} = {} simulated", short(v)),
        };
        return Claim {
            figure: "Terrain".into(),
            claim: claim.into(),
            rule,
            measured: format!("{}; {}", state(level, 0.0), state(up, at)),
            verdict: Verdict::Undetermined,
            why: String::new(),
        };
    };
    let measured = format!(
        "{what} [{}]: level ({}) {} -> {} {} ({:+.1} %)",
        UNITS[quantity],
        swept_text(level),
        short(t.first),
        swept_text(up),
        short(t.last),
        t.change_pct
    );
    let verdict = if t.change_pct > CHANGE_PCT {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut why = String::new();
    if verdict == Verdict::Fails {
        let (a, b) = (short(t.last), short(t.first));
        let unit = UNITS[quantity];
        if t.change_pct.abs() <= CHANGE_PCT {
            let _ = write!(
                why,
                "at {} the knee's peak {} is level walking's within {:.1} % ({a} against {b} {unit})",
                swept_text(up),
                QUANTITIES[quantity],
                t.change_pct.abs()
            );
        } else {
            let _ = write!(
                why,
                "at {} the knee's peak {} is {:.1} % below level walking's ({a} against {b} {unit})",
                swept_text(up),
                QUANTITIES[quantity],
                -t.change_pct
            );
        }
        let rising: Vec<String> = [1, 0, 2]
            .into_iter()
            .flat_map(|joint| (0..3).map(move |q| (q, joint)))
            .filter(|&(q, joint)| (q, joint) != (quantity, 1))
            .filter_map(|(q, joint)| {
                let t = Trend::of(&[level, up], |r| r.peak(q, joint))?;
                (t.change_pct > CHANGE_PCT).then(|| {
                    format!(
                        "{} {} -> {} {} ({:+.1} %)",
                        spec_name(q, joint),
                        short(t.first),
                        short(t.last),
                        UNITS[q],
                        t.change_pct
                    )
                })
            })
            .collect();
        if rising.is_empty() {
            let _ = write!(
                why,
                "; no other peak rises by more than {CHANGE_PCT} % between the two"
            );
        } else {
            let _ = write!(
                why,
                "; what rises by more than {CHANGE_PCT} % instead: {}",
                rising.join(", ")
            );
        }
        let _ = write!(why, ". {}", peak_story([level, up], quantity, 1, locate));
    }
    Claim {
        figure: "Terrain".into(),
        claim: claim.into(),
        rule,
        measured,
        verdict,
        why,
    }
}

/// Issue 16's claim about the terrain figure, split into what can be judged apart: climbing
/// the stairs fixture needs more knee power, and more knee torque, than the same walk on
/// level ground; climbing the ramp fixture needs more knee power.
fn terrain_claims(rows: &[Row], locate: &Locate<'_>) -> Vec<Claim> {
    let rise = format!("{} m", short(STAIRS_RISE));
    let slope = format!(
        "{} rad ({} degrees)",
        short(RAMP_SLOPE),
        short(RAMP_SLOPE.to_degrees())
    );
    let stairs = ("stairs", "rise", STAIRS_RISE, rise.as_str());
    let ramp = ("ramp", "slope", RAMP_SLOPE, slope.as_str());
    vec![
        climb_claim(
            rows,
            stairs,
            2,
            &format!("climbing stairs ({rise} rise) needs more knee power than level walking"),
            locate,
        ),
        climb_claim(
            rows,
            stairs,
            0,
            &format!("climbing stairs ({rise} rise) needs more knee torque than level walking"),
            locate,
        ),
        climb_claim(
            rows,
            ramp,
            2,
            &format!(
                "climbing a {} degree ramp needs more knee power than level walking",
                short(RAMP_SLOPE.to_degrees())
            ),
            locate,
        ),
    ]
}

/// The claims of the figures present.
pub(crate) fn claims(figures: &[FigureRows<'_>], locate: &Locate<'_>) -> Vec<Claim> {
    let mut out = Vec::new();
    for f in figures {
        out.extend(match f.name {
            "fig7" => fig7_claims(f.rows, locate),
            "fig8" => fig8_claims(f.rows, locate),
            "fig9" => fig9_claims(f.rows, locate),
            "terrain" => terrain_claims(f.rows, locate),
            _ => Vec::new(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::tests::row;
    use super::super::{SetReport, markdown};
    use super::*;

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
                claims_heading: "The paper's claims",
                figures: vec![FigureRows {
                    name: "fig7",
                    rows: &rows,
                }],
                claims: &c,
            }],
            "x",
            &[0.0; 8],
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
    /// A terrain row: `series` at swept `name` = `value`, its knee's peak torque, speed and
    /// power and its hip's peak torque set (the other peaks as [`row`]'s with k = 1).
    fn climb_row(series: &str, name: &str, value: f64, knee: [f64; 3], hip_torque: f64) -> Row {
        let mut r = row(
            series,
            "fixed",
            &[(name, value)],
            [0.15, 0.78, 0.74, 0.2, 0.1],
            1.0,
        );
        if let Ok(m) = &mut r.outcome {
            for (q, v) in knee.into_iter().enumerate() {
                m.peaks[q][1] = v;
            }
            m.peaks[0][0] = hip_torque;
        }
        r
    }

    #[test]
    fn terrain_rules_set_the_fixtures_against_level_ground() {
        let rows = [
            climb_row("stairs", "rise", 0.0, [128.9, 2.2, 73.7], 64.0),
            // Between the two: not what the claims compare.
            climb_row("stairs", "rise", 0.03, [200.0, 9.0, 500.0], 90.0),
            climb_row("stairs", "rise", STAIRS_RISE, [129.1, 5.1, 141.9], 75.1),
            climb_row("ramp", "slope", 0.0, [122.6, 2.0, 66.7], 66.3),
            climb_row("ramp", "slope", RAMP_SLOPE, [116.5, 2.5, 80.7], 48.6),
        ];
        let at = |_: &Row, _: usize, _: usize| Some("right knee, its stance leg".to_string());
        let c = terrain_claims(&rows, &at);
        assert_eq!(c.len(), 3);
        assert_eq!(c[0].verdict, Verdict::Holds, "{c:?}");
        assert_eq!(
            c[0].measured,
            "knee power [W]: level (rise = 0) 73.7 -> rise = 0.15 141.9 (+92.5 %)"
        );
        assert!(c[0].why.is_empty());
        assert!(
            c[0].rule.starts_with(
                "the knee's peak power at rise = 0.15 m exceeds level walking's (rise = 0,"
            ),
            "{}",
            c[0].rule
        );
        // +0.2 %: the torque claim does not hold, and the data say why.
        assert_eq!(c[1].verdict, Verdict::Fails, "{c:?}");
        assert!(
            c[1].measured
                .contains("128.9 -> rise = 0.15 129.1 (+0.2 %)")
        );
        let why = &c[1].why;
        assert!(
            why.starts_with(
                "at rise = 0.15 the knee's peak torque is level walking's within 0.2 % \
                 (129.1 against 128.9 N m)"
            ),
            "{why}"
        );
        assert!(
            why.contains("knee speed 2.2 -> 5.1 rad/s (+131.8 %), knee power 73.7 -> 141.9 W")
                && why.contains("hip torque 64 -> 75.1 N m (+17.3 %)"),
            "{why}"
        );
        assert!(
            !why.contains("ankle"),
            "the ankle's peaks do not change: {why}"
        );
        assert!(why.contains("right knee, its stance leg"), "{why}");
        assert_eq!(c[2].verdict, Verdict::Holds, "{c:?}");
        assert_eq!(
            c[2].claim,
            "climbing a 10 degree ramp needs more knee power than level walking"
        );
        assert!(
            c[2].rule.contains("slope = 0.175 rad (10 degrees)"),
            "{}",
            c[2].rule
        );
        assert!(
            c[2].measured
                .contains("level (slope = 0) 66.7 -> slope = 0.175 80.7")
        );
    }

    #[test]
    fn terrain_rule_needs_more_than_the_change_threshold() {
        let judge = |torque: f64| {
            let rows = [
                climb_row("stairs", "rise", 0.0, [100.0, 2.0, 50.0], 60.0),
                climb_row("stairs", "rise", STAIRS_RISE, [torque, 2.0, 50.0], 60.0),
            ];
            terrain_claims(&rows, &|_: &Row, _: usize, _: usize| None)[1].clone()
        };
        assert_eq!(judge(105.1).verdict, Verdict::Holds);
        let c = judge(104.9);
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(c.why.contains("within 4.9 %"), "{}", c.why);
        assert!(c.why.contains("no other peak rises"), "{}", c.why);
        let c = judge(92.0);
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(
            c.why.contains("is 8.0 % below level walking's"),
            "{}",
            c.why
        );
    }

    #[test]
    fn terrain_claims_without_both_points_are_undetermined() {
        let none = |_: &Row, _: usize, _: usize| None;
        // A run limited to the first two rises: no 0.15 m, no ramp.
        let rows = [
            climb_row("stairs", "rise", 0.0, [100.0, 2.0, 50.0], 60.0),
            climb_row("stairs", "rise", 0.03, [100.0, 2.0, 50.0], 60.0),
        ];
        let c = terrain_claims(&rows, &none);
        assert!(
            c.iter().all(|c| c.verdict == Verdict::Undetermined),
            "{c:?}"
        );
        assert_eq!(
            c[0].measured,
            "rise = 0 simulated; rise = 0.15 is not in the sweep"
        );
        let mut failed = climb_row("stairs", "rise", STAIRS_RISE, [1.0; 3], 1.0);
        failed.outcome = Err("no feasible candidate".into());
        let rows = [rows[0].clone(), failed];
        let c = terrain_claims(&rows, &none);
        assert_eq!(c[1].verdict, Verdict::Undetermined);
        assert!(
            c[1].measured.ends_with("rise = 0.15 failed"),
            "{}",
            c[1].measured
        );
    }
}
