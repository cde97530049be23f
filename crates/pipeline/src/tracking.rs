//! Whether the simulated robot walked the plan: its contact events against the planned ones,
//! its centre of pressure against the planned ZMP, its drive torques against the inverse
//! dynamics of the plan.

use walkspec_dynamics::{SimOutput, rnea_with_contacts};
use walkspec_gait::{ContactEvent, Phase};
use walkspec_model::{Side, link_states};
use walkspec_reaction::GroundReference;
use walkspec_zmp::{zmp_on_line_from_states, zmp_x};

use crate::estimate::{KnownSample, sample_count, sample_time};
use crate::workspace::{Inputs, Workspace};

/// [-] A contact point is seen in contact while its normal force exceeds this fraction of
/// the robot's weight (0.3 %, 1.8 N for the 60 kg robot, below a force plate's usual
/// detection threshold of a few to 20 N: the planned loads ramp in from zero, so a higher
/// threshold is crossed later by design; below ~1 N the simulated force of a point a few
/// micrometres into the ground would count).
pub const CONTACT_THRESHOLD: f64 = 0.003;

/// [s] A simulated crossing is matched to a planned event only within this of it.
const EVENT_WINDOW: f64 = 0.15;

/// [s] Centre-of-pressure samples count only this far from a phase change.
const COP_CLEARANCE: f64 = 0.02;

/// [m] The centre of pressure counts as on the planned ZMP within this.
const COP_TOLERANCE: f64 = 0.01;

/// How one planned contact event was seen in the simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventSeen {
    /// The planned event.
    pub event: ContactEvent,
    /// The contact point, `[heel_R, toe_R, heel_L, toe_L]` index.
    pub point: usize,
    /// [s] When the simulated point's normal force crossed the threshold the event's way
    /// (rising for a touch-down, falling for a lift-off), nearest the planned time within
    /// 0.15 s; `None` if it did not.
    pub seen: Option<f64>,
}

impl EventSeen {
    /// [s] `seen - planned` (NaN when not seen).
    pub fn offset(&self) -> f64 {
        self.seen.map_or(f64::NAN, |s| s - self.event.time)
    }
}

/// The simulated centre of pressure against the planned ZMP in single support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CopTracking {
    /// Single-support output samples at least 20 ms from a phase change.
    pub samples: usize,
    /// Of them, those with the centre of pressure within 1 cm of the planned ZMP.
    pub within: usize,
    /// [m] The largest |CoP - ZMP| over them.
    pub worst: f64,
}

impl CopTracking {
    /// [-] `within / samples` (1 without samples).
    pub fn fraction(&self) -> f64 {
        if self.samples == 0 {
            1.0
        } else {
            self.within as f64 / self.samples as f64
        }
    }
}

/// One joint's simulated torques against the inverse dynamics of the plan (with the planned
/// reaction), both at the simulation's output times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueAgreement {
    /// [N m] `(simulated, estimated)` peak |torque| over the single-support samples.
    pub single_peak: (f64, f64),
    /// [N m] `(simulated, estimated)` peak |torque| over the whole walk.
    pub whole_peak: (f64, f64),
    /// [N m] `(simulated, estimated)` RMS torque over the steady window.
    pub steady_rms: (f64, f64),
}

impl TorqueAgreement {
    fn ratio(p: (f64, f64)) -> f64 {
        if p.1 == 0.0 {
            if p.0 == 0.0 { 1.0 } else { f64::INFINITY }
        } else {
            p.0 / p.1
        }
    }

    /// [-] Simulated over estimated single-support peak.
    pub fn single_ratio(&self) -> f64 {
        Self::ratio(self.single_peak)
    }

    /// [-] Simulated over estimated whole-walk peak.
    pub fn whole_ratio(&self) -> f64 {
        Self::ratio(self.whole_peak)
    }

    /// [-] Simulated over estimated steady RMS.
    pub fn rms_ratio(&self) -> f64 {
        Self::ratio(self.steady_rms)
    }
}

/// The largest deviation of the simulated (free) base from the planned hip, over the walk.
///
/// The base is not driven: only the six joints follow the pattern, so the hip goes where the
/// contact forces push it. A small deviation means the pattern is dynamically consistent
/// with the ground model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseDeviation {
    /// [m] max |x_b - x_h| (simulated base minus planned hip, along x).
    pub x: f64,
    /// [m] max |z_b - z_h|.
    pub z: f64,
    /// [rad] max |phi_b - phi_h| (phi_h the planned trunk pitch: 0 for an upright walk, else
    /// the walk's `trunk_pitch` and `trunk_sway`).
    pub pitch: f64,
    /// [m] x_b - x_h at the end of the walk (the distance gained or lost).
    pub final_x: f64,
    /// [s] When the largest |phi_b - phi_h| occurred.
    pub pitch_time: f64,
}

/// One figure of "did the simulated robot walk the plan?" with the bound the default walk meets
/// (the consistent-walking acceptance figures; [`WALKED`] lists them, [`walked_values`]
/// measures them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkedFigure {
    /// What it measures, in words.
    pub name: &'static str,
    /// The unit it is shown in, and `scale`, the factor from its SI value to that unit.
    pub unit: &'static str,
    /// [unit / SI unit] See `unit`.
    pub scale: f64,
    /// [SI] The bound.
    pub bound: f64,
    /// Whether the bound is a minimum (larger is better) rather than a maximum.
    pub at_least: bool,
}

impl WalkedFigure {
    /// Whether `value` [SI] meets the bound (NaN never does).
    pub fn holds(&self, value: f64) -> bool {
        if self.at_least {
            value >= self.bound
        } else {
            value <= self.bound
        }
    }

    /// `value` [SI] in the figure's unit with three significant digits (`0.0614 mm`,
    /// `97.6 %`), or `an event not seen` for an infinite event offset.
    pub fn show(&self, value: f64) -> String {
        if value.is_infinite() {
            return "an event not seen".to_string();
        }
        let x = value * self.scale;
        let digits = if x == 0.0 || !x.is_finite() {
            1
        } else {
            (2 - x.abs().log10().floor() as i32).clamp(0, 6) as usize
        };
        format!("{x:.digits$} {}", self.unit)
    }
}

/// The figures of "did the simulated robot walk the plan?", in the order of
/// [`walked_values`], with the bounds the default walk meets.
pub const WALKED: [WalkedFigure; 8] = [
    WalkedFigure {
        name: "base x deviation",
        unit: "mm",
        scale: 1e3,
        bound: 0.01,
        at_least: false,
    },
    WalkedFigure {
        name: "base z deviation",
        unit: "mm",
        scale: 1e3,
        bound: 0.01,
        at_least: false,
    },
    WalkedFigure {
        name: "trunk pitch deviation",
        unit: "mrad",
        scale: 1e3,
        bound: 0.01,
        at_least: false,
    },
    WalkedFigure {
        name: "contact event time, seen - planned",
        unit: "ms",
        scale: 1e3,
        bound: 0.01,
        at_least: false,
    },
    WalkedFigure {
        name: "single-support CoP within 1 cm of the ZMP",
        unit: "%",
        scale: 1e2,
        bound: 0.95,
        at_least: true,
    },
    WalkedFigure {
        name: "single-support peak torque, sim / est - 1",
        unit: "%",
        scale: 1e2,
        bound: 0.10,
        at_least: false,
    },
    WalkedFigure {
        name: "whole-walk peak torque, sim / est - 1",
        unit: "%",
        scale: 1e2,
        bound: 0.30,
        at_least: false,
    },
    WalkedFigure {
        name: "steady RMS torque, sim / est - 1",
        unit: "%",
        scale: 1e2,
        bound: 0.05,
        at_least: false,
    },
];

/// [SI] The values of the [`WALKED`] figures for a run: the base's largest deviations x, z
/// [m] and pitch [rad], the worst contact event offset [s], the fraction of single-support
/// samples with the centre of pressure within 1 cm of the planned ZMP [-], the largest
/// torque disagreements with the estimate (single-support peak, whole-walk peak, steady RMS)
/// [-].
pub fn walked_values(base: &BaseDeviation, tracking: &Tracking) -> [f64; 8] {
    let [single, whole, rms] = tracking.worst_torque_disagreement();
    [
        base.x,
        base.z,
        base.pitch,
        tracking.worst_event_offset(),
        tracking.cop.fraction(),
        single,
        whole,
        rms,
    ]
}

/// Whether the simulated robot walked the plan (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// [N] The contact threshold used for the events ([`CONTACT_THRESHOLD`] of the weight).
    pub contact_threshold: f64,
    /// Every planned contact event, as seen.
    pub events: Vec<EventSeen>,
    /// The centre of pressure against the planned ZMP.
    pub cop: CopTracking,
    /// Per joint `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    pub torques: [TorqueAgreement; 6],
}

impl Tracking {
    /// [s] The largest |seen - planned| over the events (infinite if one was not seen).
    pub fn worst_event_offset(&self) -> f64 {
        self.events.iter().fold(0.0, |m, e| {
            if e.seen.is_none() {
                f64::INFINITY
            } else {
                m.max(e.offset().abs())
            }
        })
    }

    /// [-] Over the six joints, the largest `|simulated / estimated - 1|` of the
    /// single-support peak, the whole-walk peak and the steady RMS torque.
    pub fn worst_torque_disagreement(&self) -> [f64; 3] {
        let worst = |f: fn(&TorqueAgreement) -> f64| {
            self.torques
                .iter()
                .fold(0.0f64, |m, t| m.max((f(t) - 1.0).abs()))
        };
        [
            worst(TorqueAgreement::single_ratio),
            worst(TorqueAgreement::whole_ratio),
            worst(TorqueAgreement::rms_ratio),
        ]
    }

    /// Measures the simulation `sim` of `reference` (see the module docs), with the base's
    /// deviation from the planned hip: one pass over the output samples, the pattern
    /// evaluated once per sample for the base, the centre of pressure and the torques.
    /// The torques' inverse dynamics are the estimate's: at an output time that is exactly
    /// one of the estimate's sample times, that sample is kept in `known` (by its index).
    pub(crate) fn measure(
        ws: &mut Workspace,
        inputs: &Inputs,
        reference: &GroundReference,
        sim: &SimOutput,
        known: &mut Vec<Option<KnownSample>>,
    ) -> (Tracking, BaseDeviation) {
        let pattern = reference.pattern();
        let biped = &inputs.robot;
        let threshold = CONTACT_THRESHOLD * biped.total_mass() * biped.gravity;
        let ground = ws.ground;
        let ds = inputs.walk.step_length;
        // The normal force of point i at sample k, on the ground's normal `n`.
        let normal = |k: usize, i: usize, n: [f64; 2]| {
            let f = sim.contact_force[k][i];
            f[0] * n[0] + f[1] * n[1]
        };
        let events = pattern
            .contact_events()
            .into_iter()
            .map(|event| {
                let point = match event.side {
                    Side::Right => 0,
                    Side::Left => 2,
                } + if event.kind.is_heel() { 0 } else { 1 };
                let starts = event.kind.starts_contact();
                // The ground under the foot's place: where the swing starts (lift-off) or
                // ends (touch-down).
                let place = event.step + if starts { 2 } else { 0 };
                let n = ground.normal_at(place as f64 * ds);
                // The samples within the window: `t - event.time` grows with `t` (the
                // output times increase), so they are one run.
                let first = sim.t.partition_point(|&t| t - event.time < -EVENT_WINDOW);
                let end = sim.t.partition_point(|&t| t - event.time <= EVENT_WINDOW);
                let mut seen: Option<f64> = None;
                for k in first.max(1)..end {
                    let t = sim.t[k];
                    let (was, is) = (
                        normal(k - 1, point, n) > threshold,
                        normal(k, point, n) > threshold,
                    );
                    if was != is
                        && is == starts
                        && seen.is_none_or(|s| (t - event.time).abs() < (s - event.time).abs())
                    {
                        seen = Some(t);
                    }
                }
                EventSeen { event, point, seen }
            })
            .collect();
        let mut base = BaseDeviation {
            x: 0.0,
            z: 0.0,
            pitch: 0.0,
            final_x: 0.0,
            pitch_time: 0.0,
        };
        // Centre of pressure in single support, away from phase changes.
        let mut cop = CopTracking {
            samples: 0,
            within: 0,
            worst: 0.0,
        };
        let single = |p: Phase| matches!(p, Phase::SingleLeft | Phase::SingleRight);
        let h = inputs.ground.height;
        // Torques against the plan's inverse dynamics at the same times.
        let (ws0, we) = pattern.steady_window();
        let mut acc = [[0.0f64; 6]; 6]; // single sim, single est, whole sim, whole est, rms sim, rms est
        let mut steady = 0usize;
        let (rate, duration) = (inputs.walk.sample_rate, pattern.duration());
        known.clear();
        known.resize(sample_count(rate, duration), None);
        for (k, &t) in sim.t.iter().enumerate() {
            let s = pattern.eval(t);
            // The simulated base against the planned hip.
            let q = &sim.q[k];
            let dx = q[0] - s.q[0];
            base.x = base.x.max(dx.abs());
            base.z = base.z.max((q[1] - s.q[1]).abs());
            let dp = (q[2] - s.q[2]).abs();
            if dp > base.pitch {
                base.pitch = dp;
                base.pitch_time = t;
            }
            base.final_x = dx;
            // The centre of pressure (the phases 20 ms away need only the pattern's
            // timeline).
            let in_single = single(s.phase);
            if in_single
                && pattern.phase(t - COP_CLEARANCE) == s.phase
                && pattern.phase(t + COP_CLEARANCE) == s.phase
            {
                let zmp = if ground.terrain.is_empty() {
                    zmp_x(biped, &s.q, &s.v, &s.a, h)
                } else {
                    // On terrain: on the plane under the stance foot (the centre of
                    // pressure of normal forces on one plane is where their resultant
                    // crosses it).
                    let stance = usize::from(s.phase == Phase::SingleLeft);
                    let ax = pattern.body(t).ankles[stance].pos.x;
                    let (p, slope) = ground.plane_at(ax);
                    let states = link_states(biped, &s.q, &s.v, &s.a);
                    zmp_on_line_from_states(biped, &states, p, [slope.cos(), slope.sin()])
                        .map(|c| c[0])
                };
                if let (Some(c), Ok(z)) = (sim.cop_x[k], zmp) {
                    let d = (c - z).abs();
                    cop.samples += 1;
                    cop.worst = cop.worst.max(d);
                    if d <= COP_TOLERANCE {
                        cop.within += 1;
                    }
                }
            }
            // The torques.
            let r = reference.reaction_at(&ws.model, &mut ws.data, t, &s);
            let tau = *rnea_with_contacts(&ws.model, &mut ws.data, &s.q, &s.v, &s.a, &r.forces);
            // The estimate's sample nearest `t`, if it is at `t` exactly.
            let i = (t * rate).round();
            if i >= 0.0 && (i as usize) < known.len() {
                let i = i as usize;
                if sample_time(i, rate, duration).to_bits() == t.to_bits() {
                    known[i] = Some(KnownSample {
                        t,
                        state: s,
                        forces: r.forces,
                        tau,
                    });
                }
            }
            let in_steady = t >= ws0 && t < we;
            if in_steady {
                steady += 1;
            }
            for j in 0..6 {
                let (a, e) = (sim.tau[k][j], tau[3 + j]);
                if in_single {
                    acc[0][j] = acc[0][j].max(a.abs());
                    acc[1][j] = acc[1][j].max(e.abs());
                }
                acc[2][j] = acc[2][j].max(a.abs());
                acc[3][j] = acc[3][j].max(e.abs());
                if in_steady {
                    acc[4][j] += a * a;
                    acc[5][j] += e * e;
                }
            }
        }
        let m = steady.max(1) as f64;
        let torques = std::array::from_fn(|j| TorqueAgreement {
            single_peak: (acc[0][j], acc[1][j]),
            whole_peak: (acc[2][j], acc[3][j]),
            steady_rms: ((acc[4][j] / m).sqrt(), (acc[5][j] / m).sqrt()),
        });
        let tracking = Tracking {
            contact_threshold: threshold,
            events,
            cop,
            torques,
        };
        (tracking, base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run's estimate reuses the tracking's inverse dynamics at the output times that
    /// are its sample times: it is the estimate computed alone, bit for bit, and most of its
    /// samples are reused (all but those where `k * 0.001` and `k / 5 / 200` round apart).
    #[test]
    fn the_runs_estimate_is_the_estimate_computed_alone() {
        let inputs = Inputs::huang1999();
        let mut ws = Workspace::new(&inputs);
        let r = crate::run_with(&mut ws, &inputs).expect("runs");
        let alone =
            crate::estimate::estimate_into(&mut ws, &inputs, &r.reference).expect("estimates");
        let run = r.estimate.as_ref().expect("filled by run");
        assert_eq!(run, &alone);
        let bits = |v: &[[f64; 6]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&run.tau), bits(&alone.tau));
        let mut known = Vec::new();
        Tracking::measure(&mut ws, &inputs, &r.reference, &r.simulation, &mut known);
        let reused = known.iter().filter(|k| k.is_some()).count();
        assert_eq!(known.len(), alone.t.len());
        assert!(
            reused * 10 >= known.len() * 8,
            "{reused} of {}",
            known.len()
        );
    }

    #[test]
    fn walked_figures_show_three_digits_and_hold_by_their_direction() {
        let [x, _, _, event, cop, ..] = WALKED;
        assert_eq!(x.show(0.001534), "1.53 mm");
        assert_eq!(x.show(6.3e-5), "0.0630 mm");
        assert_eq!(x.show(0.01), "10.0 mm");
        assert_eq!(cop.show(0.976), "97.6 %");
        assert_eq!(event.show(f64::INFINITY), "an event not seen");
        assert_eq!(x.show(0.0), "0.0 mm");
        assert!(x.holds(0.01) && !x.holds(0.0101) && !x.holds(f64::NAN));
        assert!(cop.holds(0.95) && !cop.holds(0.949) && !cop.holds(f64::NAN));
    }
}
