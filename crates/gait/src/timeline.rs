//! The walk's clock: when each step, swing and phase happens, and where each foot rests.
//!
//! Absolute time `t` [s] from the pattern's start:
//! - `[0, t_a]`: standing still (`stand` seconds);
//! - `[t_a, t0]`: the hip starts moving (both feet flat, one step period `T_c` long);
//! - step k in `0..N` runs over `[t0 + k T_c, t0 + (k+1) T_c]`; its swing foot (right for
//!   even k, left for odd k) pivots on its toe during `[t0 + k T_c + T_s, t0 + k T_c + T_d]`,
//!   flies until `t0 + (k+1) T_c`, pivots on its heel until `t0 + (k+1) T_c + T_e` and stays
//!   flat, with `(T_s, T_e) = (0, T_d)` for the paper's simultaneous pivots and `(T_f, T_f)`
//!   for the sequential heel-toe timing ([`crate::HeelToe`]);
//! - `[t_f, t_b]`: the last step has landed (`t_f = t0 + N T_c + T_d`), the hip comes to rest
//!   (`T_c` long);
//! - `[t_b, t_b + stand]`: standing still.

use walkspec_model::Side;
use walkspec_zmp::FootContact;

use crate::WalkParams;

/// The phase of the walk at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Phase {
    /// No step in progress (before the first toe-off or after the last foot is flat): both
    /// feet flat; the hip may be starting or stopping.
    Stand,
    /// Double support during a step: both feet touch, at least one of them pivoting
    /// (or both flat when q_b = q_f = 0).
    Double,
    /// Single support on the right foot (the left foot swings).
    SingleRight,
    /// Single support on the left foot (the right foot swings).
    SingleLeft,
}

impl Phase {
    /// Short name for files: `stand`, `double`, `single_r`, `single_l`.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Stand => "stand",
            Phase::Double => "double",
            Phase::SingleRight => "single_r",
            Phase::SingleLeft => "single_l",
        }
    }
}

/// Where one foot is in its cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum FootPhase {
    /// Flat and still with its ankle at world x [m].
    Still(f64),
    /// In swing (pivots included): local time `tau` [s] since its toe pivot began, swing
    /// starting from ankle x `x0` [m].
    Swing { tau: f64, x0: f64 },
}

/// [s] Tolerance for classifying a time at an event (1e-9 s: far below any sample step,
/// far above the rounding of sums of a few times of order 10 s).
const SNAP: f64 = 1e-9;

/// Length of the hip's start and stop ramps, in step periods.
pub(crate) const RAMP: f64 = 1.0;

/// Event times of the walk [s] and its step geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Timeline {
    pub(crate) steps: usize,
    pub(crate) ds: f64,
    pub(crate) tc: f64,
    pub(crate) td: f64,
    /// End of the initial standing, start of the hip's motion.
    pub(crate) t_a: f64,
    /// Start of step 0 (first toe pivot).
    pub(crate) t0: f64,
    /// The last foot is flat again.
    pub(crate) t_f: f64,
    /// The hip is at rest again.
    pub(crate) t_b: f64,
    /// Whole pattern, final standing included.
    pub(crate) duration: f64,
    /// Whether the toe/heel pivots really rotate the foot (false when q_b = q_f = 0).
    pub(crate) pivots: bool,
    /// [s] Local swing time when the toe pivot starts (0, or T_f in sequence).
    pub(crate) toe_start: f64,
    /// [s] Local swing time when the heel pivot ends (T_c + T_d, or T_c + T_f in sequence).
    pub(crate) heel_end: f64,
}

impl Timeline {
    pub(crate) fn new(p: &WalkParams) -> Self {
        let tc = p.step_period;
        let td = p.double_support;
        let n = p.steps as f64;
        let t_a = p.stand;
        let t0 = t_a + RAMP * tc;
        let t_f = t0 + n * tc + td;
        let t_b = t_f + RAMP * tc;
        let (toe_start, heel_end) = p.heel_toe().pivot_times(tc, td);
        Timeline {
            steps: p.steps,
            ds: p.step_length,
            tc,
            td,
            t_a,
            t0,
            t_f,
            t_b,
            duration: t_b + p.stand,
            pivots: p.lift_off_slope != 0.0 || p.landing_slope != 0.0,
            toe_start,
            heel_end,
        }
    }

    /// Where `side`'s foot is at time `t` [s]. The right foot starts at x = 0, the left at
    /// x = D_s; each swing moves a foot by `2 D_s`.
    pub(crate) fn foot(&self, side: Side, t: f64) -> FootPhase {
        let parity = match side {
            Side::Right => 0usize,
            Side::Left => 1usize,
        };
        let start = parity as f64 * self.ds;
        let u = t - self.t0;
        if u < 0.0 || self.steps <= parity {
            return FootPhase::Still(start);
        }
        let kk = ((u / self.tc).floor() as usize).min(self.steps - 1);
        // Largest k <= kk with k = parity (mod 2).
        let k = if kk % 2 == parity {
            kk
        } else if kk == 0 {
            return FootPhase::Still(start);
        } else {
            kk - 1
        };
        let tau = t - (self.t0 + k as f64 * self.tc);
        let x0 = k as f64 * self.ds;
        if tau < self.tc + self.td {
            FootPhase::Swing { tau, x0 }
        } else {
            FootPhase::Still(x0 + 2.0 * self.ds)
        }
    }

    /// Contact of one foot at local swing time `tau` [s].
    pub(crate) fn swing_contact(&self, tau: f64) -> FootContact {
        if tau < self.toe_start {
            FootContact::Flat
        } else if tau < self.td {
            if self.pivots {
                FootContact::ToePivot
            } else {
                FootContact::Flat
            }
        } else if tau < self.tc {
            FootContact::Air
        } else if tau < self.heel_end {
            if self.pivots {
                FootContact::HeelPivot
            } else {
                FootContact::Flat
            }
        } else {
            FootContact::Flat
        }
    }

    /// The foot place (`0..=steps + 1`: the right foot starts on 0, the left on 1, step k
    /// swings from place k to place k + 2) that `side`'s foot touches at time `t` [s], with
    /// the same snapping as [`Timeline::contacts`]; `None` in the air.
    pub(crate) fn place(&self, side: Side, t: f64) -> Option<usize> {
        let t = t + SNAP;
        let idx = |x: f64| (x / self.ds).round() as usize;
        match self.foot(side, t) {
            FootPhase::Still(x) => Some(idx(x)),
            FootPhase::Swing { tau, x0 } => {
                if !self.swing_contact(tau).touches() {
                    None
                } else if tau < self.td {
                    Some(idx(x0))
                } else {
                    Some(idx(x0) + 2)
                }
            }
        }
    }

    /// Contacts `[right, left]` and the phase at time `t` [s]. The time is advanced by
    /// `SNAP` so that a sample computed as `i / rate` and an event computed as
    /// `t0 + k T_c + T_d` that agree to rounding fall in the same (the later) phase.
    pub(crate) fn contacts(&self, t: f64) -> ([FootContact; 2], Phase) {
        let t = t + SNAP;
        let c = |side| match self.foot(side, t) {
            FootPhase::Still(_) => FootContact::Flat,
            FootPhase::Swing { tau, .. } => self.swing_contact(tau),
        };
        let contacts = [c(Side::Right), c(Side::Left)];
        let phase = match contacts {
            [FootContact::Air, _] => Phase::SingleLeft,
            [_, FootContact::Air] => Phase::SingleRight,
            _ if t < self.t0 || t >= self.t_f => Phase::Stand,
            _ => Phase::Double,
        };
        (contacts, phase)
    }

    /// The steady steps: steps 1 to `1 + 2m` (m = floor((N - 2) / 2) two-step cycles),
    /// excluding the first and the last step: `(start, end)` [s].
    pub(crate) fn steady_window(&self) -> (f64, f64) {
        let cycles = (self.steps - 2) / 2;
        (
            self.t0 + self.tc,
            self.t0 + (1 + 2 * cycles) as f64 * self.tc,
        )
    }
}

/// What happens to one contact point at a planned contact event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum EventKind {
    /// The heel touches down (heel strike; with flat feet the whole sole, with a
    /// [`EventKind::FootFlat`] at the same time).
    HeelStrike,
    /// The toe comes down: the landing foot is flat.
    FootFlat,
    /// The heel leaves the ground (the rear foot starts its toe pivot).
    HeelLift,
    /// The toe leaves the ground: lift-off.
    ToeOff,
}

impl EventKind {
    /// Short name for files and tables: `heel_strike`, `foot_flat`, `heel_lift`, `toe_off`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::HeelStrike => "heel_strike",
            EventKind::FootFlat => "foot_flat",
            EventKind::HeelLift => "heel_lift",
            EventKind::ToeOff => "toe_off",
        }
    }

    /// Whether the event starts the point's contact (else it ends it).
    pub fn starts_contact(self) -> bool {
        matches!(self, EventKind::HeelStrike | EventKind::FootFlat)
    }

    /// Whether the event concerns the heel point (else the toe).
    pub fn is_heel(self) -> bool {
        matches!(self, EventKind::HeelStrike | EventKind::HeelLift)
    }
}

/// A planned contact event: one point of one foot starts or ends its contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    /// [s] When, on the pattern's clock.
    pub time: f64,
    /// Which foot.
    pub side: Side,
    /// What happens.
    pub kind: EventKind,
    /// The step (0-based) whose swing this event belongs to.
    pub step: usize,
}

impl Timeline {
    /// Every planned contact event, in time order (ties: right foot first, then kind order).
    pub(crate) fn events(&self) -> Vec<ContactEvent> {
        let mut out = Vec::with_capacity(4 * self.steps);
        let (lift, land_flat) = if self.pivots {
            (self.toe_start, self.heel_end)
        } else {
            (self.td, self.tc)
        };
        for k in 0..self.steps {
            let side = if k % 2 == 0 { Side::Right } else { Side::Left };
            let s = self.t0 + k as f64 * self.tc;
            for (dt, kind) in [
                (lift, EventKind::HeelLift),
                (self.td, EventKind::ToeOff),
                (self.tc, EventKind::HeelStrike),
                (land_flat, EventKind::FootFlat),
            ] {
                out.push(ContactEvent {
                    time: s + dt,
                    side,
                    kind,
                    step: k,
                });
            }
        }
        out.sort_by(|a, b| {
            a.time
                .total_cmp(&b.time)
                .then((a.side as u8).cmp(&(b.side as u8)))
                .then((a.kind as u8).cmp(&(b.kind as u8)))
        });
        out
    }
}
