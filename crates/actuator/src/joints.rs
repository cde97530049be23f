//! The six joints: names, the two windows' specifications, the figures' per-kind maxima and
//! CSV rows.

use serde::{Deserialize, Serialize};

use crate::ActuatorError;
use crate::series::JointColumns;
use crate::spec::{JointSpec, joint_spec};

/// One of the six actuated joints, in the project's fixed order
/// [hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum JointName {
    /// Right hip (thigh relative to trunk).
    HipR,
    /// Right knee (shin relative to thigh).
    KneeR,
    /// Right ankle (foot relative to shin).
    AnkleR,
    /// Left hip.
    HipL,
    /// Left knee.
    KneeL,
    /// Left ankle.
    AnkleL,
}

impl JointName {
    /// The six joints in order.
    pub const ALL: [JointName; 6] = [
        JointName::HipR,
        JointName::KneeR,
        JointName::AnkleR,
        JointName::HipL,
        JointName::KneeL,
        JointName::AnkleL,
    ];

    /// Lower-case label: `hip_r`, `knee_r`, `ankle_r`, `hip_l`, `knee_l`, `ankle_l`.
    pub fn name(self) -> &'static str {
        match self {
            JointName::HipR => "hip_r",
            JointName::KneeR => "knee_r",
            JointName::AnkleR => "ankle_r",
            JointName::HipL => "hip_l",
            JointName::KneeL => "knee_l",
            JointName::AnkleL => "ankle_l",
        }
    }

    /// Position in [`JointName::ALL`] (0..6).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Hip, knee or ankle.
    pub fn kind(self) -> JointKind {
        JointKind::ALL[self.index() % 3]
    }
}

/// A joint regardless of the leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum JointKind {
    /// Hip.
    Hip,
    /// Knee.
    Knee,
    /// Ankle.
    Ankle,
}

impl JointKind {
    /// The three kinds in order.
    pub const ALL: [JointKind; 3] = [JointKind::Hip, JointKind::Knee, JointKind::Ankle];

    /// Lower-case label: `hip`, `knee`, `ankle`.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Hip => "hip",
            JointKind::Knee => "knee",
            JointKind::Ankle => "ankle",
        }
    }

    /// The right and left joint of this kind.
    pub fn joints(self) -> [JointName; 2] {
        let i = self as usize;
        [JointName::ALL[i], JointName::ALL[i + 3]]
    }
}

/// Which of the two windows of [`Specs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpecWindow {
    /// The steady window (typically one or more steady steps).
    Steady,
    /// The whole walk, start and stop included.
    Whole,
}

/// The header of `specs.csv`, matching the fields of [`SpecRow`] in order.
pub const SPECS_CSV_HEADER: &str =
    "joint,peak_torque,peak_speed,peak_power,rms_torque,positive_work,negative_work";

/// One row of `specs.csv` (serde field names are the column names of [`SPECS_CSV_HEADER`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecRow {
    /// Joint label, e.g. `knee_r`.
    pub joint: String,
    /// [N m] Peak |torque|.
    pub peak_torque: f64,
    /// [rad/s] Peak |speed|.
    pub peak_speed: f64,
    /// [W] Peak |power|.
    pub peak_power: f64,
    /// [N m] RMS torque.
    pub rms_torque: f64,
    /// [J] Positive work (>= 0).
    pub positive_work: f64,
    /// [J] Negative work (<= 0).
    pub negative_work: f64,
}

impl SpecRow {
    /// The row of one joint's specification.
    pub fn new(joint: JointName, spec: &JointSpec) -> SpecRow {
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
    pub fn values(&self) -> [f64; 6] {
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

/// Per joint kind, the larger of the two legs' peaks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KindPeaks {
    /// Hip, knee or ankle.
    pub kind: JointKind,
    /// [N m] max over legs of peak |torque|.
    pub peak_torque: f64,
    /// [rad/s] max over legs of peak |speed|.
    pub peak_speed: f64,
    /// [W] max over legs of peak |power|.
    pub peak_power: f64,
}

/// Per-kind maxima over the legs, for both windows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaxOverLegs {
    /// Over the steady window, in order hip, knee, ankle.
    pub steady: [KindPeaks; 3],
    /// Over the whole walk, in order hip, knee, ankle.
    pub whole: [KindPeaks; 3],
}

/// The six joints' specifications over the steady window and over the whole walk, in the
/// order of [`JointName::ALL`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Specs {
    /// Over the steady window.
    pub steady: [JointSpec; 6],
    /// Over the whole walk.
    pub whole: [JointSpec; 6],
}

impl Specs {
    /// The six specifications of one window.
    pub fn window(&self, which: SpecWindow) -> &[JointSpec; 6] {
        match which {
            SpecWindow::Steady => &self.steady,
            SpecWindow::Whole => &self.whole,
        }
    }

    /// One joint's specification in one window.
    pub fn joint(&self, which: SpecWindow, joint: JointName) -> &JointSpec {
        &self.window(which)[joint.index()]
    }

    /// Per joint kind, the larger of the two legs' peak torque, speed and power (each
    /// maximised separately), for both windows.
    pub fn max_over_legs(&self) -> MaxOverLegs {
        MaxOverLegs {
            steady: max_over_legs(&self.steady),
            whole: max_over_legs(&self.whole),
        }
    }

    /// The six `specs.csv` rows of one window, in joint order.
    pub fn csv_rows(&self, which: SpecWindow) -> [SpecRow; 6] {
        let specs = self.window(which);
        JointName::ALL.map(|j| SpecRow::new(j, &specs[j.index()]))
    }
}

/// Per joint kind (hip, knee, ankle), the larger of the right and left joint's peak torque,
/// speed and power, each maximised separately.
pub fn max_over_legs(specs: &[JointSpec; 6]) -> [KindPeaks; 3] {
    JointKind::ALL.map(|kind| {
        let [r, l] = kind.joints().map(|j| &specs[j.index()]);
        KindPeaks {
            kind,
            peak_torque: r.peak_torque.value.max(l.peak_torque.value),
            peak_speed: r.peak_speed.value.max(l.peak_speed.value),
            peak_power: r.peak_power.value.max(l.peak_power.value),
        }
    })
}

/// The six joints' specifications from six-joint rows (the simulation output's shape: one
/// `[f64; 6]` row per sample, joints in [`JointName::ALL`] order), over `steady_window`
/// and `whole_window` [s] (time spans), with `step_period` [s] for the energy per step.
///
/// `t` [s] strictly increasing; `angle` [rad], `speed` [rad/s], `accel` [rad/s^2],
/// `torque` [N m]. Errors as [`JointColumns::from_rows`] and [`joint_spec`].
#[allow(clippy::too_many_arguments)]
pub fn specs_from_series(
    t: &[f64],
    angle: &[[f64; 6]],
    speed: &[[f64; 6]],
    accel: &[[f64; 6]],
    torque: &[[f64; 6]],
    steady_window: (f64, f64),
    whole_window: (f64, f64),
    step_period: f64,
) -> Result<Specs, ActuatorError> {
    let columns = JointColumns::from_rows(t, angle, speed, accel, torque)?;
    let specs = |window: (f64, f64)| -> Result<[JointSpec; 6], ActuatorError> {
        let mut out = Vec::with_capacity(6);
        for joint in JointName::ALL {
            out.push(joint_spec(&columns.series(joint), window, step_period)?);
        }
        Ok(out
            .try_into()
            .unwrap_or_else(|_| unreachable!("six joints give six specs")))
    };
    Ok(Specs {
        steady: specs(steady_window)?,
        whole: specs(whole_window)?,
    })
}
