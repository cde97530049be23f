//! `specs.csv`, `specs.ron` and the console tables of the specifications: per joint, against
//! the estimate, and where each peak sits in the walk.

use walkspec_model::JointName;
use walkspec_pipeline::{SpecWindow, Specs};

use crate::specs_csv::{SPECS_CSV_HEADER, csv_rows};
use walkspec_gait::Pattern;
use walkspec_model::Side;
use walkspec_pipeline::PeakContext;

use crate::output::{Csv, num};

use super::console::{aligned_table, console_table, sig};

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
