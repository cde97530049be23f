//! What a sweep keeps of a run: per joint kind the peaks with where they sit in the walk
//! ([`PeakContext`], [`PeakSite`], [`KindSummary`]) and the point's [`PointSummary`].

use walkspec_actuator::JointSpec;
use walkspec_gait::{ContactEvent, Pattern, Phase, WalkParams};
use walkspec_model::{JointKind, JointName};

use crate::error::PipelineError;
use crate::estimate::estimate_into;
use crate::run::Results;
use crate::tracking::{BaseDeviation, Tracking};
use crate::workspace::{Inputs, Workspace};

/// Where in the walk a peak sits: the planned phase and the nearest planned contact event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakContext {
    /// [s] The peak's time.
    pub time: f64,
    /// The planned phase at that time.
    pub phase: Phase,
    /// The planned contact event nearest in time (`None` for a walk without events).
    pub event: Option<ContactEvent>,
}

impl PeakContext {
    /// The context of a peak at `time` [s] in `pattern`.
    pub fn at(pattern: &Pattern, time: f64) -> PeakContext {
        PeakContext {
            time,
            phase: pattern.eval(time).phase,
            event: pattern
                .contact_events()
                .into_iter()
                .min_by(|a, b| (a.time - time).abs().total_cmp(&(b.time - time).abs())),
        }
    }

    /// [s] The peak's time minus the nearest event's (> 0: after it); 0 without events.
    pub fn since_event(&self) -> f64 {
        self.event.map_or(0.0, |e| self.time - e.time)
    }
}

/// Where one kind's peak of one quantity sits, for a sweep point (what a report needs to
/// explain a trend without rerunning the point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakSite {
    /// The joint (right or left) that sets the peak (the right one on a tie).
    pub joint: JointName,
    /// The peak |x| [N m, rad/s or W].
    pub value: f64,
    /// The signed value there [N m, rad/s or W].
    pub signed: f64,
    /// [s] When.
    pub time: f64,
    /// [s] How long |x| stays above 90 % of the peak.
    pub duration: f64,
    /// The planned phase then.
    pub phase: Phase,
    /// [-] How far into its step, in `[0, 1)` (from the steady window's start, in steps).
    pub into_step: f64,
    /// [N] The simulated vertical ground force on the right and the left foot then.
    pub feet_force: [f64; 2],
}

/// [-] Relative difference under which the two legs' peaks count as equal.
const LEG_TIE: f64 = 1e-9;

impl PeakSite {
    /// `[quantity][kind]` sites of the steady window: quantity 0 torque, 1 speed, 2 power;
    /// kind hip, knee, ankle.
    pub fn of(results: &Results, step_period: f64) -> [[PeakSite; 3]; 3] {
        let sim = &results.simulation;
        let steady = &results.specs.steady;
        std::array::from_fn(|quantity| {
            JointKind::ALL.map(|kind| {
                let pick = |j: JointName| {
                    let s = &steady[j.index()];
                    match quantity {
                        0 => s.peak_torque,
                        1 => s.peak_speed,
                        _ => s.peak_power,
                    }
                };
                let [jr, jl] = kind.joints();
                let (r, l) = (pick(jr), pick(jl));
                // The larger leg's peak; when both legs peak alike (within LEG_TIE, as in a
                // symmetric gait) the earlier one, so that round-off cannot flip the site.
                let tie = (r.value - l.value).abs() <= LEG_TIE * r.value.abs().max(l.value.abs());
                let right = if tie {
                    r.time <= l.time
                } else {
                    r.value > l.value
                };
                let (joint, p) = if right { (jr, r) } else { (jl, l) };
                let k = sim
                    .t
                    .partition_point(|&t| t < p.time)
                    .min(sim.t.len().saturating_sub(1));
                let feet_force = sim
                    .contact_force
                    .get(k)
                    .map_or([0.0; 2], |f| [f[0][1] + f[1][1], f[2][1] + f[3][1]]);
                PeakSite {
                    joint,
                    value: p.value,
                    signed: p.signed,
                    time: p.time,
                    duration: p.duration,
                    phase: results.pattern.eval(p.time).phase,
                    into_step: ((p.time - results.steady_window.0) / step_period).rem_euclid(1.0),
                    feet_force,
                }
            })
        })
    }
}

/// Per joint kind, the larger-of-the-two-legs figures of one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindSummary {
    /// Hip, knee or ankle.
    pub kind: JointKind,
    /// [N m] Peak |torque|, max over the two legs.
    pub peak_torque: f64,
    /// [s] When that peak torque occurs.
    pub peak_torque_time: f64,
    /// The joint (right or left) that sets the peak torque.
    pub peak_torque_joint: JointName,
    /// The planned phase at the peak torque (a simulated heel strike can come before the
    /// planned landing, so a single-support phase here may hold an impact).
    pub peak_torque_phase: Phase,
    /// [s] How long the torque stays above 90 % of that peak ([`walkspec_actuator::Peak`]).
    pub peak_torque_duration: f64,
    /// The planned contact event nearest the peak torque.
    pub peak_torque_event: Option<ContactEvent>,
    /// [rad/s] Peak |speed|, max over the two legs.
    pub peak_speed: f64,
    /// [s] When that peak speed occurs.
    pub peak_speed_time: f64,
    /// [W] Peak |power|, max over the two legs.
    pub peak_power: f64,
    /// [N m] RMS torque, max over the two legs.
    pub rms_torque: f64,
    /// [J] Energy per step (positive plus returned work, per step), max over the two legs.
    pub energy_per_step: f64,
}

impl KindSummary {
    /// Hip, knee and ankle of six joint specifications (larger of the two legs each), with
    /// the phases of the peaks from `pattern`.
    pub fn of(specs: &[JointSpec; 6], pattern: &Pattern) -> [KindSummary; 3] {
        JointKind::ALL.map(|kind| {
            let [jr, jl] = kind.joints();
            let (r, l) = (&specs[jr.index()], &specs[jl.index()]);
            let (tq, tq_joint) = if l.peak_torque.value > r.peak_torque.value {
                (l.peak_torque, jl)
            } else {
                (r.peak_torque, jr)
            };
            let at = PeakContext::at(pattern, tq.time);
            let sp = if l.peak_speed.value > r.peak_speed.value {
                l.peak_speed
            } else {
                r.peak_speed
            };
            KindSummary {
                kind,
                peak_torque: tq.value,
                peak_torque_time: tq.time,
                peak_torque_joint: tq_joint,
                peak_torque_phase: at.phase,
                peak_torque_duration: tq.duration,
                peak_torque_event: at.event,
                peak_speed: sp.value,
                peak_speed_time: sp.time,
                peak_power: r.peak_power.value.max(l.peak_power.value),
                rms_torque: r.rms_torque.max(l.rms_torque),
                energy_per_step: r.energy_per_step.max(l.energy_per_step),
            }
        })
    }
}

/// What a sweep keeps of one run: the walk used, the planner's choices and the per-kind
/// specifications over the steady steps, from the simulation and from the estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSummary {
    /// The swept parameter values, sorted by name (units of each parameter).
    pub parameters: Vec<(String, f64)>,
    /// The walk actually run (after a `Highest` adjustment): read `H_ao`, `q_b`, ... here.
    pub walk: WalkParams,
    /// [m] The hip heights used, `(H_hmax, H_hmin)` (after a `Highest` adjustment).
    pub hip_height: (f64, f64),
    /// [m] The searched x_sd (hip behind the stance ankle at the start of single support).
    pub x_sd: f64,
    /// [m] The searched x_ed (hip ahead of the stance ankle at its end).
    pub x_ed: f64,
    /// [m] ZMP stability margin under the walk's rule (`search.rule`: pivot-aware by
    /// default, sole hull for the paper's timing) over the steady steps.
    pub margin_steady: f64,
    /// [m] The same over the whole walk, standing to standing.
    pub margin_whole: f64,
    /// Hip, knee, ankle over the steady window, from the simulated torques.
    pub steady: [KindSummary; 3],
    /// Hip, knee, ankle over the steady window, from the inverse-dynamics estimate.
    pub estimate_steady: [KindSummary; 3],
    /// How far the simulated base strayed from the planned hip.
    pub base_deviation: BaseDeviation,
    /// Whether the simulated robot walked the plan (events, centre of pressure, torques).
    pub tracking: Tracking,
    /// `[quantity][kind]`: where the steady peaks of torque, speed and power sit.
    pub peak_sites: [[PeakSite; 3]; 3],
}

impl PointSummary {
    /// Summarizes a run of `inputs` with the swept `parameters`. The estimate figures are
    /// those of `results.estimate`, or computed here when it is `None`.
    pub fn new(
        ws: &mut Workspace,
        inputs: &Inputs,
        results: &Results,
        parameters: &[(String, f64)],
    ) -> Result<PointSummary, PipelineError> {
        let estimate_steady = match &results.estimate {
            Some(e) => KindSummary::of(&e.specs.steady, &results.pattern),
            None => KindSummary::of(
                &estimate_into(ws, inputs, &results.reference)?.specs.steady,
                &results.pattern,
            ),
        };
        let report = results.pattern.search();
        Ok(PointSummary {
            parameters: parameters.to_vec(),
            walk: inputs.walk.clone(),
            hip_height: (inputs.walk.hip_height_max, inputs.walk.hip_height_min),
            x_sd: report.x_sd,
            x_ed: report.x_ed,
            margin_steady: report.steady.overall,
            margin_whole: report.margin.overall,
            steady: KindSummary::of(&results.specs.steady, &results.pattern),
            estimate_steady,
            base_deviation: results.base_deviation,
            tracking: results.tracking.clone(),
            peak_sites: PeakSite::of(results, inputs.walk.step_period),
        })
    }
}
