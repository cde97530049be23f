//! Parameter sweeps: the RON sweep format, its expansion into walks, and the parallel run.
//!
//! A [`SweepSpec`] names the walk parameters to vary by their paper symbols (`H_ao`, `q_b`,
//! ...), exactly as `walkspec_gait::WalkParams` serializes them; overrides are applied
//! generically on the serialized form, so any numeric `WalkParams` field can be swept.

use std::collections::BTreeMap;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};
use walkspec_gait::{GaitError, WalkParams};
use walkspec_model::Biped;

use crate::error::{PipelineError, Stage};
use crate::run::{run_pattern, run_with};
use crate::summary::PointSummary;
use crate::workspace::{Inputs, Workspace};

/// How the hip height of each sweep point is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum HipMode {
    /// Use `H_hmax` and `H_hmin` of the point's walk as they are.
    Fixed,
    /// Replace `H_hmax` and `H_hmin` by the highest hip the legs reach with at least
    /// `min_knee_bend` [rad] of knee flexion (`walkspec_gait::highest_hip`), per point.
    Highest {
        /// [rad] Smallest knee flexion allowed anywhere in the walk.
        min_knee_bend: f64,
    },
}

impl std::fmt::Display for HipMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HipMode::Fixed => f.write_str("fixed"),
            HipMode::Highest { min_knee_bend } => write!(f, "highest({min_knee_bend})"),
        }
    }
}

fn default_hip() -> Vec<HipMode> {
    vec![HipMode::Fixed]
}

/// One curve of a sweep: a label and the parameter values of each point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSeries {
    /// Label of the curve (the `series` column of the outputs, the plots' legend).
    pub label: String,
    /// Each point maps walk-parameter names (paper symbols, e.g. `"H_ao"`) to values in the
    /// parameter's unit ([m], [s], [rad]).
    pub points: Vec<BTreeMap<String, f64>>,
}

/// A sweep file (`fixtures/sweeps/*.ron`): which walks to run and how to group them.
///
/// ```
/// use walkspec_pipeline::{SweepSpec, expand};
/// let spec = SweepSpec::from_ron_str(r#"(
///     name: "clearance",
///     series: [(label: "H_ao", points: [{"H_ao": 0.12}, {"H_ao": 0.16}])],
///     dense: 5,
/// )"#).unwrap();
/// assert_eq!(expand(&spec, false).unwrap().len(), 2);
/// assert_eq!(expand(&spec, true).unwrap().len(), 5);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Short name (file stem, output directory).
    pub name: String,
    /// Base walk; `None` (the default) means `WalkParams::huang1999()`. In RON write
    /// `walk: Some((...))`, or enable `#![enable(implicit_some)]`.
    #[serde(default)]
    pub walk: Option<WalkParams>,
    /// Overrides applied to the base walk before each point's own (same names and units as
    /// the points), e.g. `{"D_s": 0.5, "T_c": 0.9}`. Default: none.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Hip modes; every point runs once per mode. Default: `[Fixed]`.
    #[serde(default = "default_hip")]
    pub hip: Vec<HipMode>,
    /// The curves.
    pub series: Vec<SweepSeries>,
    /// Dense variant: 0 = none; otherwise each series becomes `dense` (>= 2) points evenly
    /// spaced by linear interpolation between its first and last point. Default 0.
    #[serde(default)]
    pub dense: usize,
}

impl SweepSpec {
    /// Parses a RON document and validates it (see [`SweepSpec::validate`]).
    ///
    /// Unknown fields, missing fields and wrong types are parse errors with line and column.
    pub fn from_ron_str(text: &str) -> Result<SweepSpec, PipelineError> {
        let spec: SweepSpec = ron::from_str(text).map_err(|e| PipelineError::from_ron(&e))?;
        spec.validate()?;
        Ok(spec)
    }

    /// Serializes to pretty RON (the inverse of [`SweepSpec::from_ron_str`]).
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a SweepSpec of plain data always serializes")
    }

    /// Checks the sweep without running it and without a robot: at least one series and hip
    /// mode, no empty series, `dense` 0 or >= 2, knee bends in [0, 1] rad, known parameter
    /// names, finite values, integers where the walk has integers. Errors name the series,
    /// point and parameter. [`expand_for`] also validates each walk against a robot.
    pub fn validate(&self) -> Result<(), PipelineError> {
        expand(self, false)?;
        if self.dense > 0 {
            expand(self, true)?;
        }
        Ok(())
    }

    /// The base walk of every point: `walk` (or `WalkParams::huang1999()`) with `set` applied.
    pub fn base_walk(&self) -> Result<WalkParams, PipelineError> {
        let base = self.walk.clone().unwrap_or_else(WalkParams::huang1999);
        let set: Vec<(String, f64)> = self.set.iter().map(|(k, v)| (k.clone(), *v)).collect();
        apply_overrides(&base, &set, &self.name, "set", 0, None)
    }
}

/// One expanded sweep point: where it comes from and the walk it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// 0-based position in the expanded list (the output order).
    pub index: usize,
    /// Label of the series it belongs to.
    pub series: String,
    /// 0-based index within its series (after densification).
    pub point: usize,
    /// The hip mode it runs with.
    pub hip: HipMode,
    /// The swept parameter values, sorted by name ([m], [s], [rad] per parameter).
    pub overrides: Vec<(String, f64)>,
    /// The resulting walk (before a [`HipMode::Highest`] adjustment, which needs the robot
    /// and happens in [`run_sweep`]).
    pub walk: WalkParams,
}

/// The outcome of one sweep point: its summary, or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct PointOutcome {
    /// The point.
    pub point: SweepPoint,
    /// The summary, or the failure's message (unreachable pose, no feasible search
    /// candidate, divergence, ...).
    pub result: Result<PointSummary, String>,
}

/// The names a sweep point may set: the numeric fields of `WalkParams`, sorted
/// ([`WalkParams::PARAMETERS`]).
pub fn sweep_parameters() -> Vec<String> {
    WalkParams::PARAMETERS.map(String::from).to_vec()
}

/// Applies `overrides` to `base` in order (`WalkParams::set`); with a robot, validates the
/// result against it (`WalkParams::validate`).
pub(crate) fn apply_overrides(
    base: &WalkParams,
    overrides: &[(String, f64)],
    sweep: &str,
    series: &str,
    point: usize,
    robot: Option<&Biped>,
) -> Result<WalkParams, PipelineError> {
    let invalid = |parameter: &str, value: f64, reason: String| PipelineError::InvalidParameter {
        sweep: sweep.to_string(),
        series: series.to_string(),
        point,
        parameter: parameter.to_string(),
        value,
        reason,
    };
    let mut walk = base.clone();
    for (name, value) in overrides {
        walk.set(name, *value).map_err(|e| match e {
            GaitError::UnknownParameter { allowed, .. } => PipelineError::UnknownParameter {
                sweep: sweep.to_string(),
                series: series.to_string(),
                point,
                parameter: name.clone(),
                allowed,
            },
            GaitError::InvalidField { allowed, .. } => {
                invalid(name, *value, format!("must be {allowed}"))
            }
            other => invalid(name, *value, other.to_string()),
        })?;
    }
    if let Some(robot) = robot
        && let Err(e) = walk.validate(robot)
    {
        // Reported against the last override, as the point's values made it invalid.
        let (name, value) = overrides
            .last()
            .map_or((String::new(), f64::NAN), |(n, v)| (n.clone(), *v));
        return Err(invalid(&name, value, e.to_string()));
    }
    Ok(walk)
}

/// Expands a sweep into its points: for each series, for each hip mode, each point (the
/// series' own points, or with `dense` and `spec.dense > 0` the densified ones).
///
/// Errors: no series or hip modes, an empty series, `dense` = 1, a knee bend outside
/// [0, 1] rad, an unknown parameter (the message lists the allowed ones), a non-finite
/// value, a fraction for an integer parameter, a dense series whose first and last points
/// set different parameters. The walks are not checked against a robot (see [`expand_for`]);
/// [`run_sweep`] reports an invalid walk as that point's failure.
pub fn expand(spec: &SweepSpec, dense: bool) -> Result<Vec<SweepPoint>, PipelineError> {
    expand_inner(spec, dense, None)
}

/// [`expand`], and every walk validated against `robot` (`WalkParams::validate`: ranges,
/// relations between the parameters, the legs' reach); the first invalid point is an error
/// naming its series, point and parameter.
pub fn expand_for(
    spec: &SweepSpec,
    dense: bool,
    robot: &Biped,
) -> Result<Vec<SweepPoint>, PipelineError> {
    expand_inner(spec, dense, Some(robot))
}

fn expand_inner(
    spec: &SweepSpec,
    dense: bool,
    robot: Option<&Biped>,
) -> Result<Vec<SweepPoint>, PipelineError> {
    if spec.series.is_empty() {
        return Err(PipelineError::EmptySweep {
            sweep: spec.name.clone(),
            field: "series",
        });
    }
    if spec.hip.is_empty() {
        return Err(PipelineError::EmptySweep {
            sweep: spec.name.clone(),
            field: "hip",
        });
    }
    if spec.dense == 1 {
        return Err(PipelineError::invalid("dense", 1.0, "0 (none) or >= 2"));
    }
    for (i, mode) in spec.hip.iter().enumerate() {
        if let HipMode::Highest { min_knee_bend } = mode
            && !(min_knee_bend.is_finite() && (0.0..=1.0).contains(min_knee_bend))
        {
            return Err(PipelineError::invalid(
                format!("hip[{i}].min_knee_bend"),
                *min_knee_bend,
                "finite and in [0, 1] rad",
            ));
        }
    }
    let base = spec.base_walk()?;
    let mut out = Vec::new();
    for series in &spec.series {
        let points = series_points(spec, series, dense)?;
        // Validate each point once, then emit it per hip mode.
        let mut walks = Vec::with_capacity(points.len());
        for (k, p) in points.iter().enumerate() {
            walks.push(apply_overrides(
                &base,
                p,
                &spec.name,
                &series.label,
                k,
                robot,
            )?);
        }
        for mode in &spec.hip {
            for (k, (p, walk)) in points.iter().zip(&walks).enumerate() {
                out.push(SweepPoint {
                    index: out.len(),
                    series: series.label.clone(),
                    point: k,
                    hip: *mode,
                    overrides: p.clone(),
                    walk: walk.clone(),
                });
            }
        }
    }
    Ok(out)
}

fn series_points(
    spec: &SweepSpec,
    series: &SweepSeries,
    dense: bool,
) -> Result<Vec<Vec<(String, f64)>>, PipelineError> {
    if series.points.is_empty() {
        return Err(PipelineError::EmptySeries {
            sweep: spec.name.clone(),
            series: series.label.clone(),
        });
    }
    let as_vec = |m: &BTreeMap<String, f64>| -> Vec<(String, f64)> {
        m.iter().map(|(k, v)| (k.clone(), *v)).collect()
    };
    if !dense || spec.dense == 0 {
        return Ok(series.points.iter().map(as_vec).collect());
    }
    let first = &series.points[0];
    let last = &series.points[series.points.len() - 1];
    if !first.keys().eq(last.keys()) {
        let names = |m: &BTreeMap<String, f64>| m.keys().cloned().collect::<Vec<_>>().join(", ");
        return Err(PipelineError::DenseMismatch {
            sweep: spec.name.clone(),
            series: series.label.clone(),
            first: names(first),
            last: names(last),
        });
    }
    let n = spec.dense;
    Ok((0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            first
                .iter()
                .map(|(k, a)| {
                    let b = last[k];
                    // Exact end points: s = 0 gives a, s = 1 gives b.
                    let v = if i == n - 1 { b } else { a + s * (b - a) };
                    (k.clone(), v)
                })
                .collect()
        })
        .collect())
}

/// [-] The expected cost of a [`HipMode::Highest`] point against a fixed-hip point of the
/// same walk: its search plans 13-18 walks (steady steps alone or whole) before the one it
/// simulates, about as much again as the point's own plan, simulation and specs (measured:
/// the default walk's search 75 ms on one thread, criterion `highest_hip_default_walk_1_thread`,
/// against about 60 ms for a fixed 4-step point's whole pipeline).
const HIGHEST_COST: f64 = 2.0;

/// [s] A point's expected cost, for the order the workers take the points in: the walking
/// time (what the simulation and the reference's build scale with), doubled for a
/// highest-hip point ([`HIGHEST_COST`]).
fn expected_cost(p: &SweepPoint) -> f64 {
    let walking = p.walk.steps as f64 * p.walk.step_period;
    match p.hip {
        HipMode::Fixed => walking,
        HipMode::Highest { .. } => HIGHEST_COST * walking,
    }
}

/// Runs sweep points in parallel on a local pool of `jobs` threads (`None`: one per core),
/// one preallocated [`Workspace`] per worker. `base` supplies the robot, ground and
/// simulation parameters (its `walk` is replaced by each point's).
///
/// The workers take the points from one shared queue, the most expensive first
/// ([`expected_cost`]: longest-processing-time-first), so that no worker is left with a
/// long highest-hip point while the others idle at the end. Results come back in input order
/// and are bitwise identical for any thread count and any order (each point is computed
/// independently from its inputs alone). A failing point records its reason and does not
/// stop the others. `progress` is called once per finished point with the number of points
/// finished so far (in completion order, from worker threads).
pub fn run_sweep(
    points: &[SweepPoint],
    base: &Inputs,
    jobs: Option<usize>,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<PointOutcome> {
    let done = AtomicUsize::new(0);
    let work = |ws: &mut Workspace, p: &SweepPoint| {
        let result = run_point(ws, base, p).map_err(|e| e.to_string());
        progress(done.fetch_add(1, Ordering::Relaxed) + 1);
        PointOutcome {
            point: p.clone(),
            result,
        }
    };
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        expected_cost(&points[b])
            .total_cmp(&expected_cost(&points[a]))
            .then(a.cmp(&b))
    });
    let slots: Vec<OnceLock<PointOutcome>> = points.iter().map(|_| OnceLock::new()).collect();
    let next = AtomicUsize::new(0);
    let worker = || {
        let mut ws = Workspace::new(base);
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(&i) = order.get(k) else { break };
            let filled = slots[i].set(work(&mut ws, &points[i]));
            debug_assert!(filled.is_ok(), "point {i} taken twice");
        }
    };
    match rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
    {
        Ok(pool) => {
            pool.broadcast(|_| worker());
        }
        // No threads available: run serially (same results by construction).
        Err(_) => worker(),
    }
    slots
        .into_iter()
        .map(|s| s.into_inner().expect("every point is taken by a worker"))
        .collect()
}

/// Runs one sweep point through the whole pipeline and summarizes it. A simulated robot
/// whose trunk pitch deviates from the plan by more than [`FALL_PITCH`] is an error
/// ([`PipelineError::Fell`]).
pub fn run_point(
    ws: &mut Workspace,
    base: &Inputs,
    point: &SweepPoint,
) -> Result<PointSummary, PipelineError> {
    let (inputs, results) = match point.hip {
        HipMode::Fixed => {
            let inputs = Inputs {
                walk: point.walk.clone(),
                ..base.clone()
            };
            let results = run_with(ws, &inputs)?;
            (inputs, results)
        }
        HipMode::Highest { min_knee_bend } => {
            // The search plans the walk at the height it settles on: run that plan.
            let pattern =
                walkspec_gait::highest_hip_pattern(&base.robot, &point.walk, min_knee_bend)
                    .map_err(PipelineError::gait(Stage::HighestHip))?;
            let inputs = Inputs {
                walk: pattern.params().clone(),
                ..base.clone()
            };
            let results = run_pattern(ws, &inputs, pattern)?;
            (inputs, results)
        }
    };
    let d = results.base_deviation;
    if d.pitch > FALL_PITCH {
        return Err(PipelineError::Fell {
            pitch: d.pitch,
            time: d.pitch_time,
            limit: FALL_PITCH,
        });
    }
    PointSummary::new(ws, &inputs, &results, &point.overrides)
}

/// [rad] A sweep point whose simulated trunk pitches away from the plan by more than this
/// has fallen: its torques are those of a falling robot, not of the walk. 0.5 rad (29 deg)
/// is far beyond the few hundredths of a radian of a walk that stays up, and well short of
/// the pi/2 of a trunk lying on the ground.
pub const FALL_PITCH: f64 = 0.5;
