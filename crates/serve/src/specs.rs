//! `POST /api/specs`: the actuator specifications of a walk, from the inverse-dynamics
//! estimate (`walkspec_pipeline::estimate`, fast) or the full pipeline
//! (`walkspec_pipeline::run`, exactly what `walkspec specs` runs: default simulation
//! settings, the server's ground), with the series behind them, the ground forces and the
//! gear range of each motor for each joint (`walkspec_actuator::gear_range`, as
//! `walkspec gears` computes them).

use serde::Serialize;
use serde_json::Value;
use walkspec_actuator::{Bound, GearRange, JointColumns, JointSpec, gear_range};
use walkspec_dynamics::SimParams;
use walkspec_gait::WalkParams;
use walkspec_model::{JointName, NJ, joint_part};
use walkspec_pipeline::{Inputs, WALKED, Workspace, estimate, walked_values};

use crate::config::Shared;
use crate::error::ApiError;
use crate::plan::{FRAME_RATE, plan, times, walk_json};

/// One joint's specification over the steady window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct SpecRow {
    pub(crate) joint: &'static str,
    pub(crate) peak_torque: f64,
    pub(crate) peak_speed: f64,
    pub(crate) peak_power: f64,
    pub(crate) rms_torque: f64,
    pub(crate) positive_work: f64,
    pub(crate) negative_work: f64,
}

/// One figure of "did the simulated robot walk the plan?" (`walkspec_pipeline::WALKED`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Walked {
    pub(crate) name: &'static str,
    pub(crate) value: f64,
    pub(crate) bound: f64,
    pub(crate) at_least: bool,
    pub(crate) holds: bool,
    /// The value and the bound in the figure's unit, three significant digits.
    pub(crate) shown: String,
    pub(crate) bound_shown: String,
}

/// Torque [N m], prescribed speed [rad/s] and power [W] of the six joints per sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Series {
    pub(crate) t: Vec<f64>,
    pub(crate) torque: Vec<[f64; NJ]>,
    pub(crate) speed: Vec<[f64; NJ]>,
    pub(crate) power: Vec<[f64; NJ]>,
}

/// Ground force `[fx, fz]` [N] on heel_r, toe_r, heel_l, toe_l per sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Forces {
    pub(crate) t: Vec<f64>,
    pub(crate) f: Vec<[[f64; 2]; 4]>,
}

/// One motor's gear range for one joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct MotorFit {
    pub(crate) name: String,
    pub(crate) feasible: bool,
    pub(crate) min_ratio: Option<f64>,
    pub(crate) max_ratio: Option<f64>,
    pub(crate) best_ratio: Option<f64>,
    pub(crate) reason: String,
}

/// Every motor's fit for one joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct JointFit {
    pub(crate) joint: &'static str,
    pub(crate) motors: Vec<MotorFit>,
}

/// The answer of `/api/specs`.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SpecsAnswer {
    pub(crate) walk: Value,
    pub(crate) margin: f64,
    pub(crate) simulated: bool,
    pub(crate) steady_window: [f64; 2],
    pub(crate) specs: Vec<SpecRow>,
    pub(crate) estimate: Vec<SpecRow>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) walked: Option<Vec<Walked>>,
    pub(crate) series: Series,
    pub(crate) forces: Forces,
    pub(crate) fit: Vec<JointFit>,
}

fn rows(specs: &[JointSpec; 6]) -> Vec<SpecRow> {
    JointName::ALL
        .iter()
        .map(|j| {
            let s = &specs[j.index()];
            SpecRow {
                joint: j.name(),
                peak_torque: s.peak_torque.value,
                peak_speed: s.peak_speed.value,
                peak_power: s.peak_power.value,
                rms_torque: s.rms_torque,
                positive_work: s.positive_work,
                negative_work: s.negative_work,
            }
        })
        .collect()
}

/// Whether `t` [s] lies in `window` (edges widened by a relative 1e-9, as
/// `walkspec_actuator::joint_spec` takes its samples).
fn inside(t: f64, window: (f64, f64)) -> bool {
    let tol = 1e-9 * window.0.abs().max(window.1.abs()).max(1.0);
    t >= window.0 - tol && t <= window.1 + tol
}

/// The index of the sample of `ts` (increasing) nearest `t`.
fn nearest(ts: &[f64], t: f64) -> usize {
    let k = ts.partition_point(|&x| x < t);
    if k == 0 {
        0
    } else if k >= ts.len() {
        ts.len() - 1
    } else if t - ts[k - 1] <= ts[k] - t {
        k - 1
    } else {
        k
    }
}

/// The indices of `ts` nearest `k / rate` over `[0, duration]`, each once.
fn subsample(ts: &[f64], duration: f64, rate: f64) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    if ts.is_empty() {
        return out;
    }
    for t in times(duration, rate) {
        let i = nearest(ts, t);
        if out.last() != Some(&i) {
            out.push(i);
        }
    }
    out
}

fn forces(ts: &[f64], f: &[[[f64; 2]; 4]], duration: f64) -> Forces {
    let idx = subsample(ts, duration, FRAME_RATE);
    Forces {
        t: idx.iter().map(|&i| ts[i]).collect(),
        f: idx.iter().map(|&i| f[i]).collect(),
    }
}

/// The series at indices `idx` of `ts`, torques from `tau`, speeds from `speed_at(t)`.
fn series(
    ts: &[f64],
    tau: &[[f64; NJ]],
    idx: &[usize],
    speed_at: impl Fn(f64) -> [f64; NJ],
) -> Series {
    let mut s = Series {
        t: Vec::with_capacity(idx.len()),
        torque: Vec::with_capacity(idx.len()),
        speed: Vec::with_capacity(idx.len()),
        power: Vec::with_capacity(idx.len()),
    };
    for &i in idx {
        let (t, torque) = (ts[i], tau[i]);
        let speed = speed_at(t);
        s.t.push(t);
        s.torque.push(torque);
        s.speed.push(speed);
        s.power.push(std::array::from_fn(|j| torque[j] * speed[j]));
    }
    s
}

fn bound_name(b: &Bound) -> String {
    match b {
        Bound::Envelope { time } => format!("the envelope at t = {time:.4} s"),
        Bound::Thermal => "the thermal limit".to_string(),
        Bound::Gearbox => "the gearbox".to_string(),
        Bound::Unbounded => "nothing".to_string(),
        #[allow(unreachable_patterns)]
        _ => "another limit".to_string(),
    }
}

/// A motor's fit from its gear range, with the reason in words.
fn motor_fit(name: &str, range: &GearRange) -> MotorFit {
    match range {
        GearRange::Feasible {
            min,
            max,
            min_set_by,
            max_set_by,
            best,
            ..
        } => MotorFit {
            name: name.to_string(),
            feasible: true,
            min_ratio: Some(*min),
            max_ratio: Some(*max),
            best_ratio: Some(*best),
            reason: format!(
                "min set by {}, max by {}",
                bound_name(min_set_by),
                bound_name(max_set_by)
            ),
        },
        GearRange::Empty { .. } => MotorFit {
            name: name.to_string(),
            feasible: false,
            min_ratio: None,
            max_ratio: None,
            best_ratio: None,
            reason: range.empty_reason().unwrap_or_default(),
        },
        #[allow(unreachable_patterns)]
        other => MotorFit {
            name: name.to_string(),
            feasible: false,
            min_ratio: None,
            max_ratio: None,
            best_ratio: None,
            reason: format!("{other:?}"),
        },
    }
}

/// Every motor's gear range for every joint over `window`.
fn fit(
    shared: &Shared,
    columns: &JointColumns<NJ>,
    window: (f64, f64),
) -> Result<Vec<JointFit>, ApiError> {
    JointName::ALL
        .iter()
        .map(|j| {
            let motors = shared
                .motors
                .iter()
                .map(|m| {
                    gear_range(m, &columns.series(j.index()), window)
                        .map(|r| motor_fit(&m.name, &r))
                        .map_err(|e| {
                            ApiError::internal(format!(
                                "gear range of motor `{}` for {}: {e}",
                                m.name,
                                j.name()
                            ))
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(JointFit {
                joint: j.name(),
                motors,
            })
        })
        .collect()
}

/// What `walkspec specs` runs for `walk`: the server's robot and ground, default
/// simulation and reference settings.
pub(crate) fn inputs(shared: &Shared, walk: WalkParams) -> Inputs {
    Inputs {
        robot: shared.robot,
        ground: shared.ground,
        walk,
        sim: SimParams::default(),
        reference: Default::default(),
    }
}

fn failed(e: impl std::fmt::Display) -> ApiError {
    ApiError::bad(format!("the run failed: {e}"), None)
}

fn unusable(e: impl std::fmt::Display) -> ApiError {
    ApiError::internal(format!("the joint series are unusable: {e}"))
}

/// The answer of `/api/specs` for `walk` (validated), simulated or estimated.
pub(crate) fn answer(
    shared: &Shared,
    walk: WalkParams,
    simulate: bool,
) -> Result<SpecsAnswer, ApiError> {
    let inputs = inputs(shared, walk);
    if simulate {
        simulated(shared, &inputs)
    } else {
        estimated(shared, &inputs)
    }
}

fn estimated(shared: &Shared, inputs: &Inputs) -> Result<SpecsAnswer, ApiError> {
    let pattern = plan(&inputs.robot, &inputs.walk)?;
    let mut ws = Workspace::new(inputs);
    let est = estimate(&mut ws, inputs, &pattern).map_err(failed)?;
    let window = pattern.steady_window();
    let duration = pattern.duration();
    let states: Vec<_> = est.t.iter().map(|&t| pattern.eval(t)).collect();
    let part = |f: fn(&walkspec_gait::PatternState) -> &[f64; 9]| -> Vec<[f64; NJ]> {
        states.iter().map(|s| joint_part(f(s))).collect()
    };
    let (angle, speed, accel) = (part(|s| &s.q), part(|s| &s.v), part(|s| &s.a));
    let columns = JointColumns::from_rows(
        JointName::ALL.map(JointName::name),
        &est.t,
        &angle,
        &speed,
        &accel,
        &est.tau,
    )
    .map_err(unusable)?;
    let idx: Vec<usize> = (0..est.t.len())
        .filter(|&i| inside(est.t[i], window))
        .collect();
    let series = series(&est.t, &est.tau, &idx, |t| joint_part(&pattern.eval(t).v));
    Ok(SpecsAnswer {
        walk: walk_json(&inputs.walk),
        margin: pattern.search().steady.overall,
        simulated: false,
        steady_window: [window.0, window.1],
        specs: rows(&est.specs.steady),
        estimate: rows(&est.specs.steady),
        walked: None,
        series,
        forces: forces(&est.t, &est.forces, duration),
        fit: fit(shared, &columns, window)?,
    })
}

fn simulated(shared: &Shared, inputs: &Inputs) -> Result<SpecsAnswer, ApiError> {
    // Planned first, so that a walk the planner rejects is answered as by /api/plan.
    let pattern = plan(&inputs.robot, &inputs.walk)?;
    let mut ws = Workspace::new(inputs);
    let r = walkspec_pipeline::run_pattern(&mut ws, inputs, pattern).map_err(failed)?;
    let sim = &r.simulation;
    let est = r
        .estimate
        .as_ref()
        .ok_or_else(|| ApiError::internal("the run kept no estimate"))?;
    let columns = walkspec_pipeline::simulated_joint_columns(sim).map_err(unusable)?;
    let window = r.steady_window;
    let duration = r.whole_window.1;
    let idx: Vec<usize> = subsample(&sim.t, duration, inputs.walk.sample_rate)
        .into_iter()
        .filter(|&i| inside(sim.t[i], window))
        .collect();
    let series = series(&sim.t, &sim.tau, &idx, |t| {
        joint_part(&r.reference.eval(t).v)
    });
    let walked = WALKED
        .iter()
        .zip(walked_values(&r.base_deviation, &r.tracking))
        .map(|(f, v)| Walked {
            name: f.name,
            value: v,
            bound: f.bound,
            at_least: f.at_least,
            holds: f.holds(v),
            shown: f.show(v),
            bound_shown: f.show(f.bound),
        })
        .collect();
    Ok(SpecsAnswer {
        walk: walk_json(&inputs.walk),
        margin: r.pattern.search().steady.overall,
        simulated: true,
        steady_window: [window.0, window.1],
        specs: rows(&r.specs.steady),
        estimate: rows(&est.specs.steady),
        walked: Some(walked),
        series,
        forces: forces(&sim.t, &sim.contact_force, duration),
        fit: fit(shared, &columns, window)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_and_subsample() {
        let ts = [0.0, 0.1, 0.2, 0.3];
        assert_eq!(nearest(&ts, -1.0), 0);
        assert_eq!(nearest(&ts, 0.14), 1);
        assert_eq!(nearest(&ts, 0.16), 2);
        assert_eq!(nearest(&ts, 9.0), 3);
        assert_eq!(subsample(&ts, 0.3, 5.0), vec![0, 2]);
        assert_eq!(subsample(&ts, 0.3, 20.0), vec![0, 1, 2, 3]);
    }
}
