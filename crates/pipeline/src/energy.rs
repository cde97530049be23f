//! Energy of a walk: the six joints' mechanical work per metre and the cost of transport
//! (no motor data needed), and which motors of a catalogue fit each joint kind with the
//! electrical energy per metre they draw (`walkspec_actuator` does the arithmetic).
//!
//! For the explorer: [`walk_energy`] gives the mechanical energy per metre of a run
//! (simulation: `walk_energy(&results.specs, SpecWindow::Steady, &results.pattern,
//! &inputs.robot)`; estimate: the same with `&estimate.specs`); [`fits`] gives, per joint
//! kind, the motors that fit and their electrical energy per metre, with
//! [`fits_every_joint`] (the constraint "fits a motor of the catalogue at every joint") and
//! [`least_electrical_energy_per_m`] (the walk's electrical energy per metre with the
//! least-energy fitting motor at each joint); [`fits_of_estimate`] and [`fits_of_results`]
//! call [`fits`] on the steady steps of an estimate or a full run. The joint series:
//! [`crate::simulated_joint_columns`] (what `walkspec gears` and `walkspec fit` use) or
//! [`estimated_joint_columns`].

use serde::{Deserialize, Serialize};
use walkspec_actuator::{ActuatorError, Fit, JointColumns, Motor, NoFit, Regeneration, fit_motor};
use walkspec_gait::Pattern;
use walkspec_model::{Biped, JointKind, NJ};

use crate::error::{PipelineError, Stage};
use crate::estimate::Estimate;
use crate::specs::{SpecWindow, Specs};

/// The six joints' mechanical energy over one window of a walk.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkEnergy {
    /// [s] The window's first and last sample times.
    pub window: (f64, f64),
    /// [m] How far the walk goes over the window: the planned hip's advance in x.
    pub distance: f64,
    /// [J] Sum over the six joints of the positive work (what drives that cannot
    /// regenerate must supply; [`walkspec_actuator::JointSpec::positive_work`]).
    pub positive_work: f64,
    /// [J] Sum over the six joints of positive plus negative work (what lossless drives
    /// that recover all returned work and share it between joints supply).
    pub net_work: f64,
    /// [J/m] `positive_work / distance`.
    pub energy_per_m: f64,
    /// [J/m] `net_work / distance`.
    pub net_energy_per_m: f64,
    /// [-] Mechanical cost of transport `positive_work / (m g distance)`, m the robot's
    /// total mass [kg], g its gravity [m/s^2].
    pub cost_of_transport: f64,
    /// [-] `net_work / (m g distance)`.
    pub net_cost_of_transport: f64,
}

/// [m] The planned hip's advance in x between times `window.0` and `window.1` [s].
pub fn walked_distance(pattern: &Pattern, window: (f64, f64)) -> f64 {
    pattern.eval(window.1).q[0] - pattern.eval(window.0).q[0]
}

/// The mechanical energy of `specs` (six joints, from a simulation or an estimate of
/// `pattern`) over window `which`, per metre the planned hip advances, and the cost of
/// transport for `robot`'s mass and gravity.
///
/// Errors: a window over which the hip does not advance (distance <= 0 or not finite), or
/// a robot without weight (`m g <= 0`).
pub fn walk_energy(
    specs: &Specs,
    which: SpecWindow,
    pattern: &Pattern,
    robot: &Biped,
) -> Result<WalkEnergy, PipelineError> {
    let joints = specs.window(which);
    let window = (joints[0].start, joints[0].end);
    let distance = walked_distance(pattern, window);
    if !(distance.is_finite() && distance > 0.0) {
        return Err(PipelineError::invalid(
            "energy window distance",
            distance,
            "> 0 m: the hip must advance over the window",
        ));
    }
    let weight = robot.total_mass() * robot.gravity;
    if !(weight.is_finite() && weight > 0.0) {
        return Err(PipelineError::invalid(
            "robot weight (total mass * gravity)",
            weight,
            "finite and > 0 N for a cost of transport",
        ));
    }
    let positive_work: f64 = joints.iter().map(|j| j.positive_work).sum();
    let net_work: f64 = joints
        .iter()
        .map(|j| j.positive_work + j.negative_work)
        .sum();
    Ok(WalkEnergy {
        window,
        distance,
        positive_work,
        net_work,
        energy_per_m: positive_work / distance,
        net_energy_per_m: net_work / distance,
        cost_of_transport: positive_work / (weight * distance),
        net_cost_of_transport: net_work / (weight * distance),
    })
}

/// The estimate's six joints as columns: the planned joint motion (angle [rad], speed
/// [rad/s], acceleration [rad/s^2] from `pattern.eval`) at the estimate's sample times and
/// the estimated torques [N m], for [`fits`] without a simulation.
pub fn estimated_joint_columns(
    pattern: &Pattern,
    estimate: &Estimate,
) -> Result<JointColumns<NJ>, ActuatorError> {
    let n = estimate.t.len();
    let (mut angle, mut speed, mut accel) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for &t in &estimate.t {
        let s = pattern.eval(t);
        angle.push(walkspec_model::joint_part(&s.q));
        speed.push(walkspec_model::joint_part(&s.v));
        accel.push(walkspec_model::joint_part(&s.a));
    }
    JointColumns::from_rows(
        walkspec_model::JointName::ALL.map(walkspec_model::JointName::name),
        &estimate.t,
        &angle,
        &speed,
        &accel,
        &estimate.tau,
    )
}

/// One motor that fits both joints of a kind.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorFit {
    /// Index of the motor in the catalogue.
    pub motor: usize,
    /// The ratio range both legs' joints accept, the coolest ratio in it and the electrical
    /// energy [J] of the two drives over the window there.
    pub fit: Fit,
    /// [J/m] The two drives' electrical energy per metre walked, or why not (the motor lacks
    /// `torque_constant` or `winding_resistance`).
    pub energy_per_m: Result<f64, ActuatorError>,
}

/// Per joint kind, the catalogue's motors that fit both legs' joints (one motor per joint,
/// both at one ratio) and those that do not.
#[derive(Debug, Clone, PartialEq)]
pub struct KindFit {
    /// Hip, knee or ankle.
    pub kind: JointKind,
    /// The motors that fit, lightest first (by [`Motor::mass`]; motors without a mass
    /// after those with one, then by name).
    pub fitting: Vec<MotorFit>,
    /// The motors that do not fit, in catalogue order: the motor's index and why (the
    /// binding limit and which leg).
    pub failing: Vec<(usize, NoFit)>,
}

/// For each joint kind (hip, knee, ankle: [`JointKind::ALL`] order), the motors of
/// `catalogue` whose ratio range for both legs' joints of `columns` over `window` [s] is
/// non-empty, lightest first, with the range and the electrical energy per metre (the
/// window's `distance` [m], > 0) at the range's coolest ratio (`regeneration` books the
/// returned power); then those that do not fit with the binding limit.
///
/// Errors: an invalid motor or window, a distance <= 0.
pub fn fits(
    catalogue: &[Motor],
    columns: &JointColumns<NJ>,
    window: (f64, f64),
    distance: f64,
    regeneration: Regeneration,
) -> Result<[KindFit; 3], PipelineError> {
    if !(distance.is_finite() && distance > 0.0) {
        return Err(PipelineError::invalid(
            "distance",
            distance,
            "finite and > 0 m",
        ));
    }
    let mut out = Vec::with_capacity(3);
    for kind in JointKind::ALL {
        let group = kind.joints().map(|j| columns.series(j.index()));
        let mut fitting = Vec::new();
        let mut failing = Vec::new();
        for (i, motor) in catalogue.iter().enumerate() {
            match fit_motor(motor, &group, window, regeneration)
                .map_err(PipelineError::actuator(Stage::Specs))?
            {
                Ok(fit) => {
                    let energy_per_m = fit.energy.clone().map(|e| e / distance);
                    fitting.push(MotorFit {
                        motor: i,
                        fit,
                        energy_per_m,
                    });
                }
                Err(why) => failing.push((i, why)),
            }
        }
        fitting.sort_by(|a, b| {
            let (ma, mb) = (&catalogue[a.motor], &catalogue[b.motor]);
            let key = |m: &Motor| m.mass.unwrap_or(f64::INFINITY);
            key(ma)
                .total_cmp(&key(mb))
                .then_with(|| ma.name.cmp(&mb.name))
        });
        out.push(KindFit {
            kind,
            fitting,
            failing,
        });
    }
    Ok(out
        .try_into()
        .unwrap_or_else(|_| unreachable!("three joint kinds")))
}

/// [`fits`] over the steady steps of a full run, from the simulated series (what
/// `walkspec fit` shows): `results` of a walk of `robot`'s.
pub fn fits_of_results(
    catalogue: &[Motor],
    results: &crate::Results,
    regeneration: Regeneration,
) -> Result<[KindFit; 3], PipelineError> {
    let columns = crate::simulated_joint_columns(&results.simulation)
        .map_err(PipelineError::actuator(Stage::Specs))?;
    let window = results.steady_window;
    let distance = walked_distance(&results.pattern, window);
    fits(catalogue, &columns, window, distance, regeneration)
}

/// [`fits`] over the steady steps of `pattern` from its inverse-dynamics `estimate` (no
/// simulation: what `walkspec fit --estimate` shows, and the explorer's screening).
pub fn fits_of_estimate(
    catalogue: &[Motor],
    pattern: &Pattern,
    estimate: &Estimate,
    regeneration: Regeneration,
) -> Result<[KindFit; 3], PipelineError> {
    let columns = estimated_joint_columns(pattern, estimate)
        .map_err(PipelineError::actuator(Stage::Specs))?;
    let window = pattern.steady_window();
    let distance = walked_distance(pattern, window);
    fits(catalogue, &columns, window, distance, regeneration)
}

/// Whether every joint kind has at least one fitting motor (the explorer's constraint
/// "fits a motor of the catalogue at every joint").
pub fn fits_every_joint(fits: &[KindFit; 3]) -> bool {
    fits.iter().all(|k| !k.fitting.is_empty())
}

/// [J/m] The walk's electrical energy per metre with, at each joint kind, the fitting motor
/// of least energy (both legs): the sum over the three kinds. `None` when a kind has no
/// fitting motor with electrical data.
pub fn least_electrical_energy_per_m(fits: &[KindFit; 3]) -> Option<f64> {
    fits.iter()
        .map(|k| {
            k.fitting
                .iter()
                .filter_map(|f| f.energy_per_m.as_ref().ok().copied())
                .min_by(f64::total_cmp)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Inputs, Workspace, estimate};

    /// The default walk: the energy is the specs' work over the hip's advance, and the hip
    /// advances D_s per step over the steady window.
    #[test]
    fn walk_energy_of_the_default_walk() {
        let inputs = Inputs::huang1999();
        let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
        let mut ws = Workspace::new(&inputs);
        let e = estimate(&mut ws, &inputs, &pattern).unwrap();
        let w = walk_energy(&e.specs, SpecWindow::Steady, &pattern, &inputs.robot).unwrap();
        let (t0, t1) = pattern.steady_window();
        let steps = ((t1 - t0) / inputs.walk.step_period).round();
        assert!(
            (w.distance - steps * inputs.walk.step_length).abs() < 1e-9,
            "{} vs {steps} steps",
            w.distance
        );
        let positive: f64 = e.specs.steady.iter().map(|j| j.positive_work).sum();
        let negative: f64 = e.specs.steady.iter().map(|j| j.negative_work).sum();
        assert_eq!(w.positive_work, positive);
        // Summed in another order: rounding of a few ulps of the positive work.
        assert!((w.net_work - (positive + negative)).abs() < 1e-12 * positive);
        // Along the plan with the planned (lossless spring) reaction, a steady step returns
        // to the same state: the net work is ~0 beside the positive work.
        assert!(
            w.net_work.abs() < 1e-3 * positive,
            "{} vs {positive}",
            w.net_work
        );
        assert!((w.energy_per_m - positive / w.distance).abs() < 1e-12 * w.energy_per_m);
        let mg = inputs.robot.total_mass() * inputs.robot.gravity;
        assert!((w.cost_of_transport - w.energy_per_m / mg).abs() < 1e-12 * w.cost_of_transport);
        assert!(w.net_energy_per_m < w.energy_per_m);
        // The whole walk goes (steps - 1) D_s + ... from rest to rest: farther than the
        // steady window.
        let whole = walk_energy(&e.specs, SpecWindow::Whole, &pattern, &inputs.robot).unwrap();
        assert!(whole.distance > w.distance);
    }

    /// The bundled catalogue on the estimated default walk: the fits are the pairs'
    /// intersections, ordered by mass, and the energy is the one of walkspec-actuator.
    #[test]
    fn fits_of_the_bundled_catalogue() {
        let catalogue = walkspec_actuator::load_motors_ron(include_str!(
            "../../../fixtures/motors/catalogue.ron"
        ))
        .unwrap();
        let inputs = Inputs::huang1999();
        let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
        let mut ws = Workspace::new(&inputs);
        let e = estimate(&mut ws, &inputs, &pattern).unwrap();
        let columns = estimated_joint_columns(&pattern, &e).unwrap();
        let window = pattern.steady_window();
        let d = walked_distance(&pattern, window);
        let f = fits(&catalogue, &columns, window, d, Regeneration::Off).unwrap();
        for k in &f {
            assert_eq!(k.fitting.len() + k.failing.len(), catalogue.len());
            for pair in k.fitting.windows(2) {
                let (a, b) = (&catalogue[pair[0].motor], &catalogue[pair[1].motor]);
                assert!(a.mass.unwrap() <= b.mass.unwrap());
            }
            for m in &k.fitting {
                let [r, l] = k.kind.joints().map(|j| columns.series(j.index()));
                let mut sum = 0.0;
                for s in [r, l] {
                    let range = walkspec_actuator::gear_range(&catalogue[m.motor], &s, window)
                        .unwrap()
                        .range()
                        .unwrap();
                    assert!(range.0 <= m.fit.min && m.fit.max <= range.1);
                    sum += walkspec_actuator::electrical_energy(
                        &catalogue[m.motor],
                        m.fit.ratio,
                        &s,
                        window,
                        Regeneration::Off,
                    )
                    .unwrap()
                    .energy;
                }
                let per_m = m.energy_per_m.clone().unwrap();
                assert!((per_m - sum / d).abs() < 1e-12 * per_m);
            }
        }
        assert_eq!(
            fits_of_estimate(&catalogue, &pattern, &e, Regeneration::Off).unwrap(),
            f
        );
        // The default walk's knee needs the big motors (the catalogue's comment says so);
        // the constraint and the sum agree with the lists.
        let every = f.iter().all(|k| !k.fitting.is_empty());
        assert_eq!(fits_every_joint(&f), every);
        assert_eq!(least_electrical_energy_per_m(&f).is_some(), every);
        assert!(
            fits(&catalogue, &columns, window, 0.0, Regeneration::Off)
                .unwrap_err()
                .to_string()
                .contains("distance")
        );
    }
}
