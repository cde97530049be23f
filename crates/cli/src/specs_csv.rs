//! The rows of `specs.csv`: one per joint, the specification figures in header order.

use serde::{Deserialize, Serialize};
use walkspec_actuator::JointSpec;
use walkspec_model::JointName;
use walkspec_pipeline::{SpecWindow, Specs};

/// The header of `specs.csv`, matching the fields of [`SpecRow`] in order.
pub(crate) const SPECS_CSV_HEADER: &str =
    "joint,peak_torque,peak_speed,peak_power,rms_torque,positive_work,negative_work";

/// One row of `specs.csv` (serde field names are the column names of [`SPECS_CSV_HEADER`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpecRow {
    /// Joint label, e.g. `knee_r`.
    pub(crate) joint: String,
    /// [N m] Peak |torque|.
    pub(crate) peak_torque: f64,
    /// [rad/s] Peak |speed|.
    pub(crate) peak_speed: f64,
    /// [W] Peak |power|.
    pub(crate) peak_power: f64,
    /// [N m] RMS torque.
    pub(crate) rms_torque: f64,
    /// [J] Positive work (>= 0).
    pub(crate) positive_work: f64,
    /// [J] Negative work (<= 0).
    pub(crate) negative_work: f64,
}

impl SpecRow {
    /// The row of one joint's specification.
    pub(crate) fn new(joint: JointName, spec: &JointSpec) -> SpecRow {
        SpecRow {
            joint: joint.name().to_string(),
            peak_torque: spec.peak_torque.value,
            peak_speed: spec.peak_speed.value,
            peak_power: spec.peak_power.value,
            rms_torque: spec.rms_torque,
            positive_work: spec.positive_work,
            negative_work: spec.negative_work,
        }
    }

    /// The six numbers after `joint`, in header order.
    pub(crate) fn values(&self) -> [f64; 6] {
        [
            self.peak_torque,
            self.peak_speed,
            self.peak_power,
            self.rms_torque,
            self.positive_work,
            self.negative_work,
        ]
    }
}

/// The six `specs.csv` rows of one window of `specs`, in joint order.
pub(crate) fn csv_rows(specs: &Specs, which: SpecWindow) -> [SpecRow; 6] {
    let window = specs.window(which);
    JointName::ALL.map(|j| SpecRow::new(j, &window[j.index()]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows are in joint order, their values in header order, and their serde field names
    /// are the header's columns.
    #[test]
    fn rows_follow_the_header() {
        let specs = walkspec_pipeline::run(&walkspec_pipeline::Inputs::huang1999())
            .unwrap()
            .specs;
        let rows = csv_rows(&specs, SpecWindow::Steady);
        assert_eq!(
            rows.each_ref().map(|r| r.joint.as_str()),
            ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"]
        );
        assert_eq!(rows[1].values()[0], specs.steady[1].peak_torque.value);
        assert_eq!(rows[1].values()[5], specs.steady[1].negative_work);
        let ron = ron::to_string(&rows[0]).unwrap();
        let mut at = 0;
        for column in SPECS_CSV_HEADER.split(',') {
            let found = ron[at..].find(&format!("{column}:")).expect(column);
            at += found + column.len();
        }
    }
}
