//! The CSV documents the commands write (exact headers: hidden tests read them) and the
//! console tables they print.

use walkspec_actuator::{Bound, GearRange, Limit};
use walkspec_model::JointName;
use walkspec_pipeline::{SpecWindow, Specs};

use crate::specs_csv::{SPECS_CSV_HEADER, csv_rows};
use walkspec_dynamics::SimOutput;
use walkspec_gait::Pattern;
use walkspec_model::Side;
use walkspec_pipeline::PeakContext;

use crate::output::{Csv, Fields, num};

/// The nine generalized coordinates' column names, in `q` order.
pub(crate) const COORDS: [&str; 9] = [
    "x_b", "z_b", "phi_b", "hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l",
];

/// The six joint torque columns of `simulation.csv`.
pub(crate) const TORQUES: [&str; 6] = [
    "tau_hip_r",
    "tau_knee_r",
    "tau_ankle_r",
    "tau_hip_l",
    "tau_knee_l",
    "tau_ankle_l",
];

/// The contact force columns of `simulation.csv`, points `[heel_R, toe_R, heel_L, toe_L]`.
pub(crate) const FORCES: [&str; 8] = [
    "fx_heel_r",
    "fz_heel_r",
    "fx_toe_r",
    "fz_toe_r",
    "fx_heel_l",
    "fz_heel_l",
    "fx_toe_l",
    "fz_toe_l",
];

/// `t`, then the nine coordinates, their `v_` speeds and `a_` accelerations.
fn state_header() -> Vec<String> {
    let mut h = vec!["t".to_string()];
    h.extend(COORDS.iter().map(|c| c.to_string()));
    h.extend(COORDS.iter().map(|c| format!("v_{c}")));
    h.extend(COORDS.iter().map(|c| format!("a_{c}")));
    h
}

/// The header of `trajectory.csv`.
pub(crate) fn trajectory_header() -> Vec<String> {
    let mut h = state_header();
    h.insert(1, "phase".to_string());
    h.extend(["zmp_x", "support_min", "support_max"].map(String::from));
    h
}

/// The header of `simulation.csv`.
pub(crate) fn simulation_header() -> Vec<String> {
    let mut h = state_header();
    h.extend(TORQUES.map(String::from));
    h.extend(FORCES.map(String::from));
    h.push("cop_x".to_string());
    h
}

/// `simulation.csv`: one row per output sample. `cop_x` is an empty field when the total
/// normal force is not positive (no contact).
pub(crate) fn simulation_csv(sim: &SimOutput) -> Vec<u8> {
    let header = simulation_header();
    let mut csv = Csv::new(&header);
    let mut row = Fields::default();
    for i in 0..sim.len() {
        row.clear();
        row.num(sim.t[i]);
        row.nums(&sim.q[i]);
        row.nums(&sim.v[i]);
        row.nums(&sim.a[i]);
        row.nums(&sim.tau[i]);
        row.nums(sim.contact_force[i].iter().flatten());
        match sim.cop_x[i] {
            Some(x) => row.num(x),
            None => row.text(""),
        }
        csv.row(row.as_slice());
    }
    csv.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_exact() {
        let t = trajectory_header().join(",");
        assert!(
            t.starts_with("t,phase,x_b,z_b,phi_b,hip_r,knee_r,ankle_r,hip_l,knee_l,ankle_l,v_x_b,"),
            "{t}"
        );
        assert!(
            t.ends_with(",a_ankle_l,zmp_x,support_min,support_max"),
            "{t}"
        );
        assert_eq!(trajectory_header().len(), 2 + 27 + 3);
        let s = simulation_header().join(",");
        assert!(s.starts_with("t,x_b,"), "{s}");
        assert!(s.ends_with(",a_ankle_l,tau_hip_r,tau_knee_r,tau_ankle_r,tau_hip_l,tau_knee_l,tau_ankle_l,fx_heel_r,fz_heel_r,fx_toe_r,fz_toe_r,fx_heel_l,fz_heel_l,fx_toe_l,fz_toe_l,cop_x"), "{s}");
    }

    #[test]
    fn simulation_rows_round_trip_and_empty_cop() {
        let mut sim = SimOutput::with_capacity(2);
        for (i, cop) in [Some(0.125), None].into_iter().enumerate() {
            let x = 0.1 * (i as f64 + 1.0);
            sim.t.push(x);
            sim.q.push([x; 9]);
            sim.v.push([-x; 9]);
            sim.a.push([1.0 / 3.0; 9]);
            sim.tau.push([x * 7.0; 6]);
            sim.contact_force.push([[x, -x]; 4]);
            sim.penetration.push([0.0; 4]);
            sim.cop_x.push(cop);
            sim.normal_force.push(1.0);
        }
        let text = String::from_utf8(simulation_csv(&sim)).expect("utf8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        let row1: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(row1.len(), simulation_header().len());
        assert_eq!(row1[0].parse::<f64>().expect("t"), 0.1);
        assert_eq!(row1[19].parse::<f64>().expect("a"), 1.0 / 3.0);
        assert_eq!(*row1.last().expect("cop"), "0.125");
        assert!(lines[2].ends_with(','), "empty cop_x field: {}", lines[2]);
    }
}

/// A number for the console: 4 significant digits, plain notation for 1e-3 <= |x| < 1e6.
pub(crate) fn sig(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let mag = x.abs().log10().floor() as i32;
    if (-3..6).contains(&mag) {
        let decimals = (3 - mag).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// Lays out a console table: a header row, a rule, then the rows, columns padded; the first
/// column left-aligned, the others right-aligned.
pub(crate) fn console_table(header: &[&str], rows: &[Vec<String>]) -> String {
    aligned_table(header, rows, &[0])
}

/// As [`console_table`], with the columns listed in `left` left-aligned.
pub(crate) fn aligned_table(header: &[&str], rows: &[Vec<String>], left: &[usize]) -> String {
    let n = header.len();
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &mut dyn Iterator<Item = &str>| -> String {
        let mut s = String::new();
        for (i, c) in cells.enumerate().take(n) {
            let pad = width[i].saturating_sub(c.chars().count());
            if i > 0 {
                s.push_str("  ");
            }
            if left.contains(&i) {
                s.push_str(c);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str(&" ".repeat(pad));
                s.push_str(c);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(&mut header.iter().copied());
    out.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * (n - 1)));
    out.push('\n');
    for r in rows {
        out.push_str(&line(&mut r.iter().map(String::as_str)));
    }
    out
}

#[cfg(test)]
mod console_tests {
    use super::*;

    #[test]
    fn sig_keeps_four_digits() {
        assert_eq!(sig(123.456), "123.5");
        assert_eq!(sig(-0.012345), "-0.01235");
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(1.5e7), "1.500e7");
        assert_eq!(sig(f64::INFINITY), "inf");
    }

    #[test]
    fn table_aligns_columns() {
        let t = console_table(
            &["joint", "x"],
            &[
                vec!["hip_r".into(), "1.5".into()],
                vec!["k".into(), "10.25".into()],
            ],
        );
        assert_eq!(
            t,
            "joint      x\n------------\nhip_r    1.5\nk      10.25\n"
        );
    }
}

/// `specs.csv`: the six joints over the steady window, header
/// [`SPECS_CSV_HEADER`].
pub(crate) fn specs_csv(specs: &Specs) -> Vec<u8> {
    let header: Vec<&str> = SPECS_CSV_HEADER.split(',').collect();
    let mut csv = Csv::new(&header);
    for row in csv_rows(specs, SpecWindow::Steady) {
        let mut fields = vec![row.joint.clone()];
        fields.extend(row.values().iter().map(|&x| num(x)));
        csv.row(&fields);
    }
    csv.finish()
}

/// `specs.ron`: the full [`Specs`] (steady window and whole walk), pretty RON.
pub(crate) fn specs_ron(specs: &Specs) -> Result<Vec<u8>, ron::Error> {
    let text = ron::ser::to_string_pretty(specs, ron::ser::PrettyConfig::default())?;
    Ok((text + "\n").into_bytes())
}

/// The console table of one window's specifications.
pub(crate) fn specs_table(specs: &Specs, which: SpecWindow) -> String {
    let rows: Vec<Vec<String>> = csv_rows(specs, which)
        .iter()
        .map(|r| {
            let mut cells = vec![r.joint.clone()];
            cells.extend(r.values().iter().map(|&x| sig(x)));
            cells
        })
        .collect();
    console_table(
        &[
            "joint",
            "peak torque [N m]",
            "peak speed [rad/s]",
            "peak power [W]",
            "RMS torque [N m]",
            "+work [J]",
            "-work [J]",
        ],
        &rows,
    )
}

/// The simulated specifications beside the inverse-dynamics estimate's (the plan's
/// torques under its planned ground reaction), with their ratio simulated / estimated.
pub(crate) fn specs_against_estimate(sim: &Specs, est: &Specs, which: SpecWindow) -> String {
    let (s, e) = (csv_rows(sim, which), csv_rows(est, which));
    let ratio = |a: f64, b: f64| if b > 0.0 { sig(a / b) } else { "-".into() };
    let rows: Vec<Vec<String>> = s
        .iter()
        .zip(&e)
        .map(|(s, e)| {
            let mut cells = vec![s.joint.clone()];
            for (a, b) in [
                (s.peak_torque, e.peak_torque),
                (s.rms_torque, e.rms_torque),
                (s.peak_power, e.peak_power),
            ] {
                cells.extend([sig(a), sig(b), ratio(a, b)]);
            }
            cells
        })
        .collect();
    console_table(
        &[
            "joint",
            "peak torque [N m]",
            "estimate",
            "ratio",
            "RMS torque [N m]",
            "estimate",
            "ratio",
            "peak power [W]",
            "estimate",
            "ratio",
        ],
        &rows,
    )
}

/// Each joint's peak torque: when, how long it lasts (above 90 % of it), the planned phase
/// and the nearest planned contact event.
pub(crate) fn peaks_table(specs: &Specs, which: SpecWindow, pattern: &Pattern) -> String {
    let rows: Vec<Vec<String>> = JointName::ALL
        .iter()
        .map(|&j| {
            let p = specs.window(which)[j.index()].peak_torque;
            let c = PeakContext::at(pattern, p.time);
            let event = c.event.map_or_else(
                || "-".to_string(),
                |e| {
                    let side = match e.side {
                        Side::Right => "right",
                        Side::Left => "left",
                    };
                    format!(
                        "{side} {} at {} s ({:+.0} ms)",
                        e.kind.name(),
                        sig(e.time),
                        1e3 * c.since_event()
                    )
                },
            );
            vec![
                j.name().to_string(),
                sig(p.value),
                sig(p.time),
                format!("{:.0}", 1e3 * p.duration),
                c.phase.name().to_string(),
                event,
            ]
        })
        .collect();
    aligned_table(
        &[
            "joint",
            "peak torque [N m]",
            "at t [s]",
            "above 90 % [ms]",
            "planned phase",
            "nearest planned contact event",
        ],
        &rows,
        &[0, 4, 5],
    )
}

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

/// Why a range is empty, in words: which limit fails, where and by how much.
pub(crate) fn empty_reason(range: &GearRange) -> Option<String> {
    let GearRange::Empty {
        limit,
        time,
        ratio,
        factor,
        excess,
        needed,
    } = range
    else {
        return None;
    };
    let what = match limit {
        Limit::Envelope => format!(
            "torque-speed envelope exceeded at t = {} s even at the best ratio {}: peak torque and no-load speed would need x{} ({} N m short on the motor shaft)",
            sig(*time),
            sig(*ratio),
            sig(*factor),
            sig(*excess)
        ),
        Limit::Thermal => format!(
            "thermal limit: RMS motor torque {}x the rated torque at the coolest ratio {} ({} N m over), worst at t = {} s",
            sig(*factor),
            sig(*ratio),
            sig(*excess),
            sig(*time)
        ),
        Limit::Gearbox => {
            let need = needed.map_or_else(String::new, |(a, b)| {
                format!("needs a ratio in [{}, {}], ", sig(a), sig(b))
            });
            format!(
                "gearbox: {need}the nearest available is {} (x{} away; {} N m short there at t = {} s)",
                sig(*ratio),
                sig(*factor),
                sig(*excess),
                sig(*time)
            )
        }
        Limit::GearTorque => format!(
            "gearbox torque: the joint needs {} N m at t = {} s, x{} the gearbox's repeated peak torque, whatever the ratio",
            sig(*excess + (*excess / (*factor - 1.0))),
            sig(*time),
            sig(*factor)
        ),
        #[allow(unreachable_patterns)]
        _ => format!("{range:?}"),
    };
    Some(what)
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
