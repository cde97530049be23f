//! The biped's six joints' specifications: both windows (steady steps, whole walk), the
//! figures' per-kind maxima over the legs, from the simulation's six-joint rows
//! (`walkspec_actuator` does the arithmetic of one joint).

use serde::{Deserialize, Serialize};
use walkspec_actuator::{ActuatorError, JointColumns, JointSpec, joint_spec};
use walkspec_model::NJ;
use walkspec_model::{JointKind, JointName};

/// Which of the two windows of [`Specs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpecWindow {
    /// The steady window (typically one or more steady steps).
    Steady,
    /// The whole walk, start and stop included.
    Whole,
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
/// `[f64; NJ]` row per sample, joints in [`JointName::ALL`] order), over `steady_window`
/// and `whole_window` [s] (time spans), with `step_period` [s] for the energy per step.
///
/// `t` [s] strictly increasing; `angle` [rad], `speed` [rad/s], `accel` [rad/s^2],
/// `torque` [N m]. Errors as [`JointColumns::from_rows`] and [`joint_spec`].
#[allow(clippy::too_many_arguments)]
pub fn specs_from_series(
    t: &[f64],
    angle: &[[f64; NJ]],
    speed: &[[f64; NJ]],
    accel: &[[f64; NJ]],
    torque: &[[f64; NJ]],
    steady_window: (f64, f64),
    whole_window: (f64, f64),
    step_period: f64,
) -> Result<Specs, ActuatorError> {
    let columns = JointColumns::from_rows(
        JointName::ALL.map(JointName::name),
        t,
        angle,
        speed,
        accel,
        torque,
    )?;
    let specs = |window: (f64, f64)| -> Result<[JointSpec; 6], ActuatorError> {
        let mut out = Vec::with_capacity(6);
        for joint in JointName::ALL {
            out.push(joint_spec(
                &columns.series(joint.index()),
                window,
                step_period,
            )?);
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

/// The simulation's six joints as columns (`walkspec_actuator::JointColumns`, labelled by
/// joint name): angle [rad], speed [rad/s], acceleration [rad/s^2] and drive torque [N m] per
/// sample, for per-joint analyses such as `walkspec_actuator::gear_range`.
pub fn simulated_joint_columns(
    sim: &walkspec_dynamics::SimOutput,
) -> Result<JointColumns<NJ>, ActuatorError> {
    let six = |rows: &[[f64; walkspec_model::NQ]]| -> Vec<[f64; NJ]> {
        rows.iter().map(walkspec_model::joint_part).collect()
    };
    JointColumns::from_rows(
        JointName::ALL.map(JointName::name),
        &sim.t,
        &six(&sim.q),
        &six(&sim.v),
        &six(&sim.a),
        &sim.tau,
    )
}
