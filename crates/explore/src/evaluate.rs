//! One candidate walk's figures: screened (plan + inverse-dynamics estimate) or simulated
//! (the whole pipeline), and whether its joints fit the motor catalogue.

use walkspec_actuator::{JointSpec, Motor, Regeneration};
use walkspec_gait::{Pattern, WalkParams};
use walkspec_model::{Biped, JointKind};
use walkspec_pipeline::{
    FALL_PITCH, Inputs, KindFit, PipelineError, SpecWindow, Specs, WALKED, Workspace,
    estimate_window, fits_of_estimate, fits_of_results, least_electrical_energy_per_m, run_with,
    walk_energy, walked_values,
};

use crate::space::N_FIGURES;

/// How a candidate was evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fidelity {
    /// The steady steps' plan (`walkspec_gait::plan_for_screening`: the start and stop not
    /// searched) + inverse-dynamics estimate (no simulation): a few milliseconds.
    Screen,
    /// Plan + simulation + specs (`walkspec specs`): about ten times longer.
    Simulate,
}

/// A candidate's figures ([`crate::FIGURES`] order), or why it has none.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The figures; all NaN when `failure` is set.
    pub figures: [f64; N_FIGURES],
    /// [-] Joint kinds (of hip, knee, ankle) that no motor of the catalogue fits in both legs
    /// (0 without a catalogue).
    pub unfit_kinds: usize,
    /// Why the walk could not be evaluated (invalid, no plan, fell, diverged), if so.
    pub failure: Option<String>,
    /// Simulated walks only: the consistent-walking figures it broke
    /// (`walkspec_pipeline::WALKED`: the simulated robot did not walk the plan as closely
    /// as a credible spec needs), e.g. `contact event time, seen - planned 38.0 ms (<= 10.0 ms)`.
    pub not_walked: Option<String>,
}

impl Outcome {
    /// A failed evaluation.
    pub fn failed(why: impl Into<String>) -> Outcome {
        Outcome {
            figures: [f64::NAN; N_FIGURES],
            unfit_kinds: 0,
            failure: Some(why.into()),
            not_walked: None,
        }
    }
}

/// The figures of a walk from its pattern and specifications: the planned margin (walk's
/// rule, steady steps), then per kind the larger leg's steady peak torque, speed, power and RMS
/// torque, then the mechanical energy per metre and cost of transport; the electrical energy
/// is NaN here (see [`electrical`]). Errors: the energy's (a walk whose hip does not advance).
pub fn figures(
    pattern: &Pattern,
    specs: &Specs,
    robot: &Biped,
) -> Result<[f64; N_FIGURES], PipelineError> {
    let mut f = [f64::NAN; N_FIGURES];
    f[0] = pattern.search().steady.overall;
    let s = &specs.steady;
    let worst = |kind: JointKind, get: &dyn Fn(&JointSpec) -> f64| {
        let [r, l] = kind.joints().map(|j| get(&s[j.index()]));
        r.max(l)
    };
    for (k, kind) in JointKind::ALL.into_iter().enumerate() {
        f[1 + k] = worst(kind, &|j| j.peak_torque.value);
        f[4 + k] = worst(kind, &|j| j.peak_speed.value);
        f[7 + k] = worst(kind, &|j| j.peak_power.value);
        f[10 + k] = worst(kind, &|j| j.rms_torque);
    }
    let e = walk_energy(specs, SpecWindow::Steady, pattern, robot)?;
    f[13] = e.energy_per_m;
    f[14] = e.cost_of_transport;
    Ok(f)
}

/// From a motor fit: the joint kinds no motor fits and the least electrical energy per metre
/// [J/m] (NaN when undefined).
fn electrical(fits: &[KindFit; 3]) -> (usize, f64) {
    let unfit = fits.iter().filter(|k| k.fitting.is_empty()).count();
    (
        unfit,
        least_electrical_energy_per_m(fits).unwrap_or(f64::NAN),
    )
}

/// Evaluates `walk` with `base`'s robot, ground and settings at the given fidelity; with
/// `motors` (non-empty) also counts the joints no motor fits. Never fails: a walk that cannot
/// be evaluated is an [`Outcome::failed`] with the reason.
pub fn evaluate(
    ws: &mut Workspace,
    base: &Inputs,
    walk: &WalkParams,
    fidelity: Fidelity,
    motors: &[Motor],
) -> Outcome {
    let inputs = Inputs {
        walk: walk.clone(),
        ..base.clone()
    };
    match fidelity {
        Fidelity::Screen => {
            // The steady steps' plan only (the start and stop not searched): the figures are
            // the steady steps', the same as the full plan's to rounding (a test checks).
            let pattern = match walkspec_gait::plan_for_screening(&inputs.robot, walk) {
                Ok(p) => p,
                Err(e) => return Outcome::failed(format!("plan: {e}")),
            };
            let est = match estimate_window(ws, &inputs, &pattern, pattern.steady_window()) {
                Ok(e) => e,
                Err(e) => return Outcome::failed(e.to_string()),
            };
            let mut figures = match figures(&pattern, &est.specs, &inputs.robot) {
                Ok(f) => f,
                Err(e) => return Outcome::failed(e.to_string()),
            };
            let mut unfit = 0;
            if !motors.is_empty() {
                match fits_of_estimate(motors, &pattern, &est, Regeneration::Off) {
                    Ok(fits) => (unfit, figures[15]) = electrical(&fits),
                    Err(e) => return Outcome::failed(format!("motor fit: {e}")),
                }
            }
            Outcome {
                figures,
                unfit_kinds: unfit,
                failure: None,
                not_walked: None,
            }
        }
        Fidelity::Simulate => {
            let r = match run_with(ws, &inputs) {
                Ok(r) => r,
                Err(e) => return Outcome::failed(e.to_string()),
            };
            let d = r.base_deviation;
            if d.pitch > FALL_PITCH {
                return Outcome::failed(format!(
                    "fell: the trunk pitched {:.3} rad away from the plan at t = {:.3} s (limit {FALL_PITCH} rad)",
                    d.pitch, d.pitch_time
                ));
            }
            let mut figures = match figures(&r.pattern, &r.specs, &inputs.robot) {
                Ok(f) => f,
                Err(e) => return Outcome::failed(e.to_string()),
            };
            let mut unfit = 0;
            if !motors.is_empty() {
                match fits_of_results(motors, &r, Regeneration::Off) {
                    Ok(fits) => (unfit, figures[15]) = electrical(&fits),
                    Err(e) => return Outcome::failed(format!("motor fit: {e}")),
                }
            }
            let values = walked_values(&r.base_deviation, &r.tracking);
            let broken: Vec<String> = WALKED
                .iter()
                .zip(values)
                .filter(|(w, v)| !w.holds(*v))
                .map(|(w, v)| {
                    let side = if w.at_least { ">=" } else { "<=" };
                    format!("{} {} ({side} {})", w.name, w.show(v), w.show(w.bound))
                })
                .collect();
            Outcome {
                figures,
                unfit_kinds: unfit,
                failure: None,
                not_walked: (!broken.is_empty()).then(|| broken.join(", ")),
            }
        }
    }
}
