//! `gears.csv` and the console table of the gear ranges: per motor and joint, the ratios that
//! fit and what binds them, or the limit that fails.

use walkspec_actuator::{Bound, GearRange, Limit};
use walkspec_model::JointName;

use crate::output::{Csv, num};

use super::console::{aligned_table, sig};

/// One (motor, joint) gear range, for the table and `gears.csv`.
pub(crate) struct GearRow {
    /// The motor's name.
    pub(crate) motor: String,
    /// The joint.
    pub(crate) joint: JointName,
    /// The range.
    pub(crate) range: GearRange,
}

/// The header of `gears.csv`.
pub(crate) const GEARS_CSV_HEADER: &str = "motor,joint,feasible,min_ratio,max_ratio,best_ratio,min_set_by,max_set_by,failing_limit,fail_time,fail_ratio,fail_factor,fail_excess";

fn bound_name(b: &Bound) -> String {
    match b {
        Bound::Envelope { time } => format!("envelope at t = {} s", sig(*time)),
        Bound::Thermal => "thermal".to_string(),
        Bound::Gearbox => "gearbox".to_string(),
        Bound::Unbounded => "none".to_string(),
        #[allow(unreachable_patterns)]
        _ => "other".to_string(),
    }
}

fn limit_name(l: Limit) -> &'static str {
    match l {
        Limit::Envelope => "envelope",
        Limit::Thermal => "thermal",
        Limit::Gearbox => "gearbox",
        Limit::GearTorque => "gear-torque",
        #[allow(unreachable_patterns)]
        _ => "other",
    }
}

/// Why a range is empty, in words: which limit fails, where and by how much
/// ([`GearRange::empty_reason`], the wording `walkspec serve` shares).
pub(crate) fn empty_reason(range: &GearRange) -> Option<String> {
    range.empty_reason()
}

/// `gears.csv`: one row per (motor, joint); empty fields where not applicable.
pub(crate) fn gears_csv(rows: &[GearRow]) -> Vec<u8> {
    let header: Vec<&str> = GEARS_CSV_HEADER.split(',').collect();
    let mut csv = Csv::new(&header);
    for r in rows {
        let mut f = vec![r.motor.clone(), r.joint.name().to_string()];
        match &r.range {
            GearRange::Feasible {
                min,
                max,
                min_set_by,
                max_set_by,
                best,
                ..
            } => {
                f.extend([
                    "true".to_string(),
                    num(*min),
                    num(*max),
                    num(*best),
                    bound_name(min_set_by),
                    bound_name(max_set_by),
                ]);
                f.extend(std::iter::repeat_n(String::new(), 5));
            }
            GearRange::Empty {
                limit,
                time,
                ratio,
                factor,
                excess,
                ..
            } => {
                f.push("false".to_string());
                f.extend(std::iter::repeat_n(String::new(), 5));
                f.extend([
                    limit_name(*limit).to_string(),
                    num(*time),
                    num(*ratio),
                    num(*factor),
                    num(*excess),
                ]);
            }
            #[allow(unreachable_patterns)]
            _ => f.extend(std::iter::repeat_n(String::new(), 11)),
        }
        csv.row(&f);
    }
    csv.finish()
}

/// The console table of gear ranges: one row per (motor, joint).
pub(crate) fn gears_table(rows: &[GearRow]) -> String {
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let (range, best, note) = match &r.range {
                GearRange::Feasible {
                    min,
                    max,
                    min_set_by,
                    max_set_by,
                    best,
                    ..
                } => (
                    format!("{} .. {}", sig(*min), sig(*max)),
                    sig(*best),
                    format!(
                        "min set by {}, max by {}",
                        bound_name(min_set_by),
                        bound_name(max_set_by)
                    ),
                ),
                other => (
                    "empty".to_string(),
                    "-".to_string(),
                    empty_reason(other).unwrap_or_default(),
                ),
            };
            vec![
                r.motor.clone(),
                r.joint.name().to_string(),
                range,
                best,
                note,
            ]
        })
        .collect();
    aligned_table(
        &[
            "motor",
            "joint",
            "ratio range [-]",
            "best [-]",
            "what sets it",
        ],
        &cells,
        &[0, 1, 4],
    )
}

#[cfg(test)]
mod gear_tests {
    use super::*;

    fn rows() -> Vec<GearRow> {
        vec![
            GearRow {
                motor: "m1".into(),
                joint: JointName::KneeR,
                range: GearRange::Feasible {
                    min: 30.0,
                    max: f64::INFINITY,
                    min_set_by: Bound::Gearbox,
                    max_set_by: Bound::Unbounded,
                    best: 95.5,
                    best_thermal_use: 0.5,
                    best_envelope_use: 0.7,
                },
            },
            GearRow {
                motor: "m2".into(),
                joint: JointName::AnkleL,
                range: GearRange::Empty {
                    limit: Limit::Thermal,
                    time: 2.5,
                    ratio: 120.0,
                    factor: 1.25,
                    excess: 0.05,
                    needed: None,
                },
            },
        ]
    }

    #[test]
    fn gears_csv_fills_the_columns_of_each_case() {
        let text = String::from_utf8(gears_csv(&rows())).expect("utf8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], GEARS_CSV_HEADER);
        assert_eq!(lines[1], "m1,knee_r,true,30,inf,95.5,gearbox,none,,,,,");
        assert_eq!(lines[2], "m2,ankle_l,false,,,,,,thermal,2.5,120,1.25,0.05");
    }

    #[test]
    fn empty_ranges_say_which_limit_where_and_by_how_much() {
        let r = rows();
        assert_eq!(empty_reason(&r[0].range), None);
        let why = empty_reason(&r[1].range).expect("empty");
        assert!(why.starts_with("thermal limit"), "{why}");
        assert!(
            why.contains("1.250x") && why.contains("t = 2.500 s"),
            "{why}"
        );
        let table = gears_table(&r);
        assert!(table.contains("30.00 .. inf"), "{table}");
        let m2 = table.lines().find(|l| l.starts_with("m2")).expect("m2 row");
        assert!(
            m2.contains(" empty ") && m2.contains("thermal limit"),
            "{m2}"
        );
    }
}
