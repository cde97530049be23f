//! The start's and the stop's own hip knots, chosen for their own margin.
//!
//! A transition (the start-up from rest to the periodic steps, or the stop) has
//! `NV = TRANSITION_KNOTS + 2` parameters: the hip x at rest, the hip x at the ramp's inner
//! knots and the standing hip height. They maximise
//!
//! `J(v) = min(min_i margin_i(v), cap) - RHO sum_i |qdd_i|^2 dt - CROUCH_COST (H_hmin - z_rest)`
//!
//! over the transition's samples, subject to every knee staying bent at least
//! `search.min_knee_bend`: the largest margin up to `cap` (the steady steps' margin, at most
//! `search.transition_margin`), then the gentlest motion (hip and joint accelerations
//! `qdd`) and the least crouch.
//!
//! Sequential linear programming: at the current parameters the margins and knee angles are
//! linearised by forward differences (the ZMP is close to linear in the hip knots); the
//! linearised max-min problem with the quadratic smoothness term, inside a trust region, is
//! a convex QP, solved by Mehrotra's primal-dual interior-point method; the step is kept
//! if the true objective improves, and the trust region grows or shrinks accordingly (a
//! rejected step keeps the linearisation). The iteration stops when an accepted step gains
//! less than `CONVERGED`, the trust region falls below `TRUST_MIN`, or after `MAX_ITER`. Everything is sequential arithmetic
//! in a fixed order (the difference columns are evaluated in parallel but combined in
//! order), so the result does not depend on the thread count.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;
use walkspec_zmp::signed_margin;

use crate::evaluator::Evaluator;
use crate::plan::{HipCoefficients, HipParams, TRANSITION_KNOTS, Transition, ramp_knots};
use crate::qp::{QpWork, solve_qp};

/// Parameters of one transition: rest x, inner knots x, rest z.
pub(crate) const NV: usize = TRANSITION_KNOTS + 2;
/// Unknowns of the linearised problem: the parameter changes and the margin.
const NY: usize = NV + 1;

/// Accelerations in the smoothness term: the hip's x and z [m/s^2] and the six joints'
/// [rad/s^2] (a knee near straight turns hip motion into large joint accelerations, so the
/// term keeps the legs away from the stretched singularity).
const NACC: usize = 8;
/// [m per (unit^2 s^-3)] Weight of the squared accelerations: a gentle start-up has
/// `sum a^2 dt` of order 100-300, i.e. 0.2-0.6 mm of margin, so the margin dominates until it
/// reaches the cap; then the gentlest motion wins.
const RHO: f64 = 2e-6;
/// [-] Margin [m] given up per metre of crouch: 1 cm of crouch costs 0.5 mm of margin.
const CROUCH_COST: f64 = 0.05;
/// [m] Forward-difference step of the parameters (the ZMP's curvature in them is ~1 /m:
/// truncation ~1e-4 mm; rounding ~1e-16 / 1e-5 m relative).
const FD_STEP: f64 = 1e-5;
/// [m] Initial and largest trust-region half-widths.
const TRUST_START: f64 = 0.03;
const TRUST_MAX: f64 = 0.1;
/// [m] The iteration stops below this trust region, or after `MAX_ITER` linearisations.
const TRUST_MIN: f64 = 2e-4;
const MAX_ITER: usize = 30;
/// [m] Reach constraints (the hip-ankle distance at which the knee is bent exactly
/// `search.min_knee_bend`; nearly linear in the hip knots, unlike the knee angle near a
/// straight leg) are linearised only within this of their bound: farther legs cannot reach
/// it inside the largest trust region.
const REACH_BAND: f64 = 0.25;
/// [rad] The linearised reach bound is the distance of a knee bent this much more than
/// `search.min_knee_bend` (0.02 rad: about 0.4 mm of distance for this robot's legs).
const REACH_INSIDE: f64 = 0.02;

/// The SLP works on every `STRIDE`-th sample of the window (100 Hz at the default 200 Hz):
/// the margins, knees and accelerations change little over 10 ms, and the transition's
/// reported margin is computed afterwards over every sample. Halves the search's cost.
/// The samples on either side of a change of the support interval (a heel strike, a toe
/// or heel pivot, a lift-off) are taken as well, for their margins and knees: the support
/// jumps there, so a margin a sample off the stride can be centimetres smaller (the Fig. 9
/// stop at H_hmax = 0.841 m: 26.6 mm on the stride, 17.7 mm on every sample). The
/// accelerations (the smoothness term) stay on the stride.
pub(crate) const STRIDE: usize = 2;

/// Which transition, and how its parameters map to the hip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Which {
    Start,
    Stop,
}

/// The problem of one transition.
pub(crate) struct Problem<'e, 'a> {
    pub(crate) ev: &'e Evaluator<'a>,
    pub(crate) which: Which,
    /// The hip with the steady parameters (and the other transition) fixed.
    pub(crate) base: HipParams,
    /// [m] Margin cap.
    pub(crate) cap: f64,
    /// [m] H_hmin: the standing height without crouch.
    pub(crate) height: f64,
    /// Bounds of the parameters: `(lo, hi)` [m].
    pub(crate) bounds: [(f64, f64); NV],
    /// [s] Sample spacing (for the smoothness term).
    pub(crate) dt: f64,
}

/// Where a transition meets the periodic steps: time [s], hip x [m] (in the parameters'
/// frame: from the rear ankle) and hip speed [m/s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Join {
    pub(crate) t: f64,
    pub(crate) x: f64,
    pub(crate) v: f64,
}

/// Per-sample quantities of one candidate over the window.
#[derive(Clone, Debug, Default)]
struct Sampled {
    /// [m] ZMP minus the support's lower end, and upper end minus ZMP.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// [m] Right and left hip-ankle distances below the largest the knee bound allows.
    reach: Vec<[f64; 2]>,
    /// [m/s^2, rad/s^2] Hip x and z and the six joints' accelerations.
    acc: Vec<[f64; NACC]>,
}

impl Sampled {
    fn margin(&self) -> f64 {
        self.lo
            .iter()
            .chain(&self.hi)
            .fold(f64::INFINITY, |m, &x| m.min(x))
    }

    fn roughness(&self, dt: f64) -> f64 {
        self.acc
            .iter()
            .map(|a| a.iter().map(|x| x * x).sum::<f64>())
            .sum::<f64>()
            * dt
    }
}

/// What one transition search found.
pub(crate) struct Solution {
    pub(crate) transition: Transition,
    /// Candidates evaluated (each a full pass over the window).
    pub(crate) evaluations: usize,
}

impl Problem<'_, '_> {
    fn transition(&self, v: &[f64; NV]) -> Transition {
        let mut knots_x = [0.0; TRANSITION_KNOTS];
        knots_x.copy_from_slice(&v[1..1 + TRANSITION_KNOTS]);
        Transition {
            rest_x: v[0],
            knots_x,
            rest_z: v[NV - 1],
        }
    }

    fn coefficients(&self, v: &[f64; NV]) -> HipCoefficients {
        let mut h = self.base;
        match self.which {
            Which::Start => h.start = self.transition(v),
            Which::Stop => h.stop = self.transition(v),
        }
        h.coefficients()
    }

    /// Samples `v` over the window; the first infeasibility (time [s], reason) otherwise.
    fn sample(&self, v: &[f64; NV], out: &mut Sampled) -> Result<(), (f64, String)> {
        let c = self.coefficients(v);
        let ev = self.ev;
        let b = &ev.plan.biped;
        out.lo.clear();
        out.hi.clear();
        out.reach.clear();
        out.acc.clear();
        // At most one of each per frame of the window (kept between calls).
        let n = self.ev.window.len();
        out.lo.reserve(n);
        out.hi.reserve(n);
        out.reach.reserve(n);
        out.acc.reserve(n);
        let (l1, l2) = (b.thigh.length, b.shin.length);
        // The linearised bound is kept a little inside the true one (REACH_INSIDE), so that
        // steps ending on it stay feasible despite the curvature.
        let bend = ev.knee.min + REACH_INSIDE;
        let d_max = (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * bend.cos()).sqrt();
        let w0 = ev.window.start;
        for i in ev.window.clone() {
            let on_stride = (i - w0).is_multiple_of(STRIDE);
            if !(on_stride || ev.support_changes_at(i)) {
                continue;
            }
            let f = &ev.frames[i];
            let (x, hip, [r, l]) = ev.slp_state(i, &c).map_err(|why| (f.t, why))?;
            let (lo, hi) = ev.support[i];
            debug_assert!(signed_margin(x, (lo, hi)) == (x - lo).min(hi - x));
            let dist =
                |a: &walkspec_model::Motion2| (hip.pos.x - a.pos.x).hypot(hip.pos.z - a.pos.z);
            out.lo.push(x - lo);
            out.hi.push(hi - x);
            out.reach
                .push([d_max - dist(&f.right), d_max - dist(&f.left)]);
            if !on_stride {
                continue;
            }
            let a = &hip.acc;
            out.acc.push([a.x, a.z, r[0], r[1], r[2], l[0], l[1], l[2]]);
        }
        Ok(())
    }

    /// The objective `J` of a sampled candidate with parameters `v`.
    fn objective(&self, s: &Sampled, v: &[f64; NV]) -> f64 {
        s.margin().min(self.cap)
            - RHO * s.roughness(self.dt)
            - CROUCH_COST * (self.height - v[NV - 1])
    }

    /// Initial guesses, most natural first. The first is the run-up of a linear inverted
    /// pendulum (height `H_hmin`): the hip stands still, then moves with the ZMP held a
    /// third of the way from the support's rear (start) or front (stop) end to the join, so
    /// that it arrives at (leaves) the periodic steps' hip position and speed at the join;
    /// the rest x follows. The others stand in the middle or nearer either foot, with the
    /// inner knots on the straight line to the join; each of them also crouched.
    fn guesses(&self, join: Join) -> Vec<[f64; NV]> {
        let (lo, hi) = self.bounds[0];
        let mid = 0.5 * (lo + hi);
        let knot_times = self.knot_times();
        let mut shapes: Vec<(f64, [f64; TRANSITION_KNOTS])> = Vec::new();
        if let Some(g) = self.pendulum_guess(join, &knot_times) {
            shapes.push(g);
        }
        for rest in [mid, 0.5 * (lo + mid), 0.5 * (mid + hi)] {
            let mut k = [0.0; TRANSITION_KNOTS];
            for (j, kj) in k.iter_mut().enumerate() {
                let f = (1 + j) as f64 / (TRANSITION_KNOTS + 1) as f64;
                let f = match self.which {
                    Which::Start => f,
                    Which::Stop => 1.0 - f,
                };
                *kj = rest + f * (join.x - rest);
            }
            shapes.push((rest, k));
        }
        let (zlo, zhi) = self.bounds[NV - 1];
        let mut out = Vec::new();
        for crouch in [0.0, 0.5, 1.0] {
            for (rest, k) in &shapes {
                let mut v = [0.0; NV];
                v[0] = rest.clamp(lo, hi);
                for j in 0..TRANSITION_KNOTS {
                    v[1 + j] = k[j].clamp(self.bounds[1 + j].0, self.bounds[1 + j].1);
                }
                v[NV - 1] = zhi - crouch * (zhi - zlo);
                out.push(v);
            }
        }
        out
    }

    /// [s] Times of the inner knots.
    fn knot_times(&self) -> [f64; TRANSITION_KNOTS] {
        let r = ramp_knots(&self.ev.plan.timeline, self.which == Which::Start);
        std::array::from_fn(|j| r[2 + j])
    }

    /// The linear-inverted-pendulum guess `(rest x, inner knots)`, if the join's speed
    /// allows one.
    fn pendulum_guess(
        &self,
        join: Join,
        knot_times: &[f64; TRANSITION_KNOTS],
    ) -> Option<(f64, [f64; TRANSITION_KNOTS])> {
        let b = &self.ev.plan.biped;
        let omega = (b.gravity / self.height).sqrt();
        // Distance the pendulum needs between the ZMP and the hip at the join.
        let c = join.v.abs() / omega;
        // The ZMP a third of the way from the support's far end to the join, or farther
        // back if the speed needs it.
        let (end, sign) = match self.which {
            Which::Start => (-b.foot.heel_length, 1.0),
            Which::Stop => (self.ev.plan.timeline.ds + b.foot.toe_length, -1.0),
        };
        let mut p = end + (join.x - end) / 3.0;
        if sign * (join.x - p) <= 1.2 * c {
            p = join.x - sign * 1.2 * c;
        }
        let d = sign * (join.x - p);
        let a = (d * d - c * c).sqrt();
        let rest = p + sign * a;
        // tanh(omega T) = c / d: the pendulum's swing time from rest to the join.
        let swing = (c / d).atanh() / omega;
        if !(rest.is_finite() && swing.is_finite()) {
            return None;
        }
        let mut k = [0.0; TRANSITION_KNOTS];
        for (j, kj) in k.iter_mut().enumerate() {
            // Time from the pendulum's rest (start) or to it (stop).
            let u = match self.which {
                Which::Start => knot_times[j] - (join.t - swing),
                Which::Stop => (join.t + swing) - knot_times[j],
            };
            *kj = if u <= 0.0 {
                rest
            } else {
                p + sign * a * (omega * u).cosh()
            };
        }
        Some((rest, k))
    }

    /// Maximises `J` from the first feasible guess; `join` is where the transition meets the
    /// periodic steps.
    pub(crate) fn solve(&self, join: Join) -> Result<Solution, (usize, String)> {
        let mut evaluations = 0;
        let mut w = Work::default();
        let mut first_failure = None;
        let mut v = None;
        for g in self.guesses(join) {
            evaluations += 1;
            match self.sample(&g, &mut w.cur) {
                Ok(()) => {
                    v = Some(g);
                    break;
                }
                Err((t, r)) => {
                    first_failure.get_or_insert(format!(
                        "the first guess ({}) fails at t = {t:.4} s: {r}",
                        describe(&g)
                    ));
                }
            }
        }
        let Some(mut v) = v else {
            return Err((
                evaluations,
                first_failure.unwrap_or_else(|| "no guess".into()),
            ));
        };
        let mut j = self.objective(&w.cur, &v);
        let mut trust = TRUST_START;
        // Whether `w.jac` holds the linearisation at `v` (a rejected step keeps it).
        let mut linearised = false;
        for _ in 0..MAX_ITER {
            if trust < TRUST_MIN {
                break;
            }
            if !linearised {
                evaluations += NV;
                linearised = self.linearise(&v, &w.cur, &mut w.jac);
                if !linearised {
                    // Linearising again at `v` would fail the same way.
                    break;
                }
            }
            let Some(step) = self.step(&v, &w.cur, &w.jac, trust, &mut w.qp) else {
                trust *= 0.25;
                continue;
            };
            let mut u = v;
            for k in 0..NV {
                u[k] = (v[k] + step[k]).clamp(self.bounds[k].0, self.bounds[k].1);
            }
            evaluations += 1;
            let ju = match self.sample(&u, &mut w.trial) {
                Ok(()) => self.objective(&w.trial, &u),
                Err(_) => f64::NEG_INFINITY,
            };
            if ju > j + 1e-9 {
                let gain = ju - j;
                v = u;
                j = ju;
                std::mem::swap(&mut w.cur, &mut w.trial);
                linearised = false;
                if gain < CONVERGED {
                    break;
                }
                trust = (2.0 * trust).min(TRUST_MAX);
            } else {
                trust *= 0.25;
            }
        }
        Ok(Solution {
            transition: self.transition(&v),
            evaluations,
        })
    }

    /// Forward-difference Jacobian columns of the ZMP margins, reach and accelerations at
    /// `v` into `jac` (its buffers reused), a backward difference for a column whose forward
    /// candidate is infeasible; `false` if both are (the search then stops at `v`).
    fn linearise(&self, v: &[f64; NV], at: &Sampled, jac: &mut [Sampled; NV]) -> bool {
        let column = |(k, s): (usize, &mut Sampled)| {
            // Step away from an upper bound; where that candidate is infeasible (a knee
            // within the step of its bound: the SLP's point may lie between the reach
            // constraints' conservative bound and the true one), the other way.
            let forward = if v[k] + FD_STEP > self.bounds[k].1 {
                -FD_STEP
            } else {
                FD_STEP
            };
            // (A difference point outside the box is only a point of evaluation: with
            // `search.crouch = 0` the rest height's box is a single value.)
            let Some(h) = [forward, -forward].into_iter().find(|&h| {
                let mut w = *v;
                w[k] += h;
                self.sample(&w, s).is_ok()
            }) else {
                return false;
            };
            // Store the derivative in place of the values.
            for (d, a) in s.lo.iter_mut().zip(&at.lo) {
                *d = (*d - a) / h;
            }
            for (d, a) in s.hi.iter_mut().zip(&at.hi) {
                *d = (*d - a) / h;
            }
            for (d, a) in s.reach.iter_mut().zip(&at.reach) {
                d[0] = (d[0] - a[0]) / h;
                d[1] = (d[1] - a[1]) / h;
            }
            for (d, a) in s.acc.iter_mut().zip(&at.acc) {
                for c in 0..NACC {
                    d[c] = (d[c] - a[c]) / h;
                }
            }
            true
        };
        // The columns are independent: in parallel when called from outside a thread pool
        // (one plan), in turn inside one (a sweep's worker, whose siblings keep the cores
        // busy: nesting would only add wake-ups). The same numbers either way.
        let mut ok = [false; NV];
        if rayon::current_thread_index().is_some() {
            for (o, c) in ok.iter_mut().zip(jac.iter_mut().enumerate()) {
                *o = column(c);
            }
        } else {
            ok.par_iter_mut()
                .zip(jac.par_iter_mut().enumerate())
                .for_each(|(o, c)| *o = column(c));
        }
        ok.iter().all(|&x| x)
    }

    /// The step of the linearised problem inside the trust region: the convex QP
    /// `max m - Q(delta) + CROUCH_COST delta_z` over `y = (delta, m)` subject to the
    /// linearised margins `>= m`, `m <= cap`, the reach bounds and the box, solved by
    /// [`solve_qp`] from the strictly feasible `(0, margin - 1 mm)`.
    fn step(
        &self,
        v: &[f64; NV],
        at: &Sampled,
        jac: &[Sampled; NV],
        trust: f64,
        qp: &mut QpWork<NY>,
    ) -> Option<[f64; NV]> {
        // Constraints s = b + a . y >= 0 with y = (delta, m), over the box
        // -down_k <= delta_k <= up_k and m <= cap. A constraint whose smallest slack over
        // the box is positive can never be active: it is left out (the box and the cap are
        // constraints themselves, so the QP's optimum is unchanged).
        let box_: [(f64, f64); NV] = std::array::from_fn(|k| {
            let (lo, hi) = self.bounds[k];
            (
                trust.min(v[k] - lo).max(0.0) + 1e-12,
                trust.min(hi - v[k]).max(0.0) + 1e-12,
            )
        });
        let cons = &mut qp.cons;
        cons.clear();
        let cap = self.cap;
        let mut push = |a: [f64; NY], b: f64| {
            // The least of a[NV] m over m <= cap (a[NV] is -1 or 0 here).
            let mut least = b + if a[NV] < 0.0 {
                a[NV] * cap
            } else if a[NV] > 0.0 {
                f64::NEG_INFINITY
            } else {
                0.0
            };
            for k in 0..NV {
                least += (-a[k] * box_[k].0).min(a[k] * box_[k].1);
            }
            if least <= 0.0 {
                cons.push((a, b));
            }
        };
        let m0 = at.margin().min(self.cap) - 1e-3;
        for i in 0..at.lo.len() {
            let mut a = [0.0; NY];
            for k in 0..NV {
                a[k] = jac[k].lo[i];
            }
            a[NV] = -1.0;
            push(a, at.lo[i]);
            let mut a = [0.0; NY];
            for k in 0..NV {
                a[k] = jac[k].hi[i];
            }
            a[NV] = -1.0;
            push(a, at.hi[i]);
            for side in 0..2 {
                let slack = at.reach[i][side];
                if slack < REACH_BAND {
                    let mut a = [0.0; NY];
                    for k in 0..NV {
                        a[k] = jac[k].reach[i][side];
                    }
                    // Inside the true bound but past the conservative one: do not go
                    // farther past it.
                    push(a, slack.max(1e-9));
                }
            }
        }
        let mut a = [0.0; NY];
        a[NV] = -1.0;
        cons.push((a, self.cap));
        for k in 0..NV {
            let mut a = [0.0; NY];
            a[k] = -1.0;
            cons.push((a, box_[k].1));
            let mut a = [0.0; NY];
            a[k] = 1.0;
            cons.push((a, box_[k].0));
        }
        // Quadratic smoothness: RHO dt sum_i |acc_i + A_i delta|^2, and the crouch cost
        // (linear in delta_z): maximise m - Q(delta) + CROUCH_COST delta_z.
        // Accumulated over the upper triangle of the parameters' block only (the margin's
        // row and column are zero), then mirrored.
        let mut qh = SMatrix::<f64, NY, NY>::zeros();
        let mut qg = SVector::<f64, NY>::zeros();
        let w = 2.0 * RHO * self.dt;
        for i in 0..at.acc.len() {
            for c in 0..NACC {
                let row: [f64; NV] = std::array::from_fn(|k| jac[k].acc[i][c]);
                let r0 = at.acc[i][c];
                for j in 0..NV {
                    qg[j] += r0 * row[j];
                    for k in j..NV {
                        qh[(j, k)] += row[j] * row[k];
                    }
                }
            }
        }
        for j in 0..NV {
            qg[j] *= w;
            for k in j..NV {
                qh[(j, k)] *= w;
                qh[(k, j)] = qh[(j, k)];
            }
        }
        let mut lin = SVector::<f64, NY>::zeros();
        lin[NV] = 1.0;
        lin[NV - 1] += CROUCH_COST;
        lin -= qg;
        let mut y = SVector::<f64, NY>::zeros();
        y[NV] = m0;
        let y = solve_qp(&qh, &lin, y, qp)?;
        let mut out = [0.0; NV];
        out.copy_from_slice(&y.as_slice()[..NV]);
        Some(out)
    }
}

/// [-] The SLP stops once an accepted step gains less than this in `J` [m]: a hundredth of
/// a millimetre of margin (or its worth in smoothness).
const CONVERGED: f64 = 1e-4;

/// Buffers of one transition search, allocated once and reused by every iteration.
#[derive(Default)]
struct Work {
    cur: Sampled,
    trial: Sampled,
    jac: [Sampled; NV],
    qp: QpWork<NY>,
}

fn describe(v: &[f64; NV]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("rest_x, knots_x, rest_z = {} m", parts.join(", "))
}
