//! A reference state tabulated on a time grid and interpolated by quintic Hermite
//! polynomials: the cheap stand-in for [`crate::GroundReference`]'s exact evaluation (the
//! pattern's splines, the ankle corrections and the legs' inverse kinematics) at every
//! integrator stage.
//!
//! The table is built from the exact reference `(q, v, a)` at every node `t_k`; on a cell
//! `[t_k, t_{k+1}]` (width `h`) each coordinate is the quintic that matches the value, the
//! first and the second derivative at both ends (C2 across nodes, exact at them), and its
//! rate and acceleration are that quintic's first and second derivatives (so they are
//! consistent with the position, as the exact reference's are). The table keeps each
//! cell's quintic in monomial form with the start node's rate and acceleration
//! (`CellPoly`, eight numbers per coordinate): an evaluation is three Horner schemes per
//! coordinate. Where the reference is
//! smooth over a cell the error is `O(h^6)` in the position, `O(h^5)` in the rate and
//! `O(h^4)` in the acceleration; a jump of the jerk `J` inside a cell (a cubic spline's
//! knot) leaves an acceleration error up to `J h / 16` there, and one on a node none. So the
//! nodes are a uniform grid with the known knots ([`KnotGrid`], the ankle corrections'
//! B-spline knots) added, and the cells with a jump inside are found at build time and left
//! to the exact reference ([`ReferenceTable::build_with_knots`]).

use walkspec_dynamics::JointTarget;
use walkspec_model::{NQ, NV};

use crate::ReactionError;
use crate::reference::ReferenceState;

/// The most nodes a table may have (about 2 GB of states; a 100 s walk at the smallest
/// step, 1e-5 s, has 1e7).
pub const MAX_NODES: usize = 10_000_000;

/// Checks a table's `table_accel_tol` [rad/s^2]: positive, `inf` for no exact cells.
pub(crate) fn check_accel_tol(accel_tol: f64) -> Result<(), ReactionError> {
    if accel_tol.is_nan() || accel_tol <= 0.0 {
        return Err(ReactionError::invalid(
            "table_accel_tol",
            accel_tol,
            "positive (inf: no exact cells) rad/s^2",
        ));
    }
    Ok(())
}

/// A uniform knot grid `origin + j spacing` [s] (`j` any integer): times where the
/// reference's jerk may jump by construction (the ankle corrections' B-spline knots). A
/// table built with it ([`ReferenceTable::build_with_knots`]) has these knots as nodes, so
/// their jumps cost the interpolation nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnotGrid {
    /// [s] One knot's time.
    pub origin: f64,
    /// [s] Knot spacing, finite and positive.
    pub spacing: f64,
}

/// The tabulated reference (see the module docs). Built once per reference; evaluating it
/// does not allocate.
#[derive(Debug, Clone)]
pub struct ReferenceTable {
    /// [s] Step `h` of the uniform grid (the bins of the cell lookup).
    step: f64,
    /// [1/s] `1 / h`.
    inv_step: f64,
    /// [s] The node times `t_k`, increasing from 0 to at or just beyond the span.
    times: Vec<f64>,
    /// Per cell `[t_k, t_{k+1}]`: its width [s] and the inverse [1/s] (`h` and `1 / h`
    /// exactly on a cell of two grid nodes).
    widths: Vec<(f64, f64)>,
    /// Per bin `[b h, (b + 1) h)`: the cell containing `b h`.
    bins: Vec<u32>,
    /// Per cell: its quintics in the cell's position `u` (see [`CellPoly`]).
    polys: Vec<CellPoly>,
    /// Per cell: whether it is left to the exact reference (a jerk jump inside it, see
    /// [`ReferenceTable::build_with_knots`]).
    exact: Vec<bool>,
}

/// [-] The one-sided difference step at a node, as a share of the grid step (see
/// [`ReferenceTable::build_with_knots`]).
const ONE_SIDED_STEP: f64 = 1e-4;

/// [-] A cell narrower than this share of the step (a knot next to a grid node) is left to
/// the exact reference: the quintic's acceleration amplifies the nodes' rounding by
/// `60 / h^2` (1.5e-5 rad/s^2 for a radian's rounding at 0.02 ms).
const NARROW: f64 = 0.02;

impl ReferenceTable {
    /// The table of `exact` on the nodes `k step` [s], `k = 0..=ceil(span / step)`, so the
    /// nodes cover `[0, span]` [s]: [`ReferenceTable::build_with_knots`] without knots.
    pub fn build(
        step: f64,
        span: f64,
        accel_tol: f64,
        exact: impl FnMut(f64) -> ReferenceState,
    ) -> Result<Self, ReactionError> {
        Self::build_with_knots(step, None, span, accel_tol, exact)
    }

    /// The table of `exact` over `[0, span]` [s] on the nodes `k step` [s], `k =
    /// 0..=ceil(span / step)`, and the `knots` strictly between the first and the last (a
    /// knot on a grid node to `1e-12 step` is that node). A cell narrower than `0.02 step`
    /// (a knot next to a grid node) is left to the exact reference.
    ///
    /// Errors (named field, value, range): `step` not finite and positive, a knot grid
    /// with a non-finite origin or a spacing not finite and positive, `span` not finite and
    /// positive, more than [`MAX_NODES`] nodes, `accel_tol` not positive.
    ///
    /// Cells where the interpolation would miss a jerk jump are left to `exact`. At every
    /// inner node the two neighbouring quintics' jerks are compared (for a smooth reference
    /// they agree to `O(h^3)`). A jump `J` of the reference's jerk at `s h` inside a cell
    /// leaves an acceleration error of at most `J h / 16` (at `s = 1/2`; it vanishes as the
    /// jump nears a node) and distorts the cell's quintic's end jerks, against the
    /// reference's own jerks there, by mismatches `m_0`, `m_1` with that error at most
    /// `h max(m_0, m_1) / 4` (over every `s`). Where the neighbours' jerks differ by more
    /// than `4 accel_tol / h` (either cell's `h`) at a node, the reference's one-sided jerks
    /// there are taken from two more exact evaluations (differences over `1e-4 step`): each
    /// neighbouring cell whose quintic's jerk differs from its side's by more than `4
    /// accel_tol / h` is left to the exact reference. So an interpolated cell's acceleration
    /// error from one jump is at most `accel_tol` [m/s^2 or rad/s^2], and a jump on a node (a
    /// knot) leaves both its cells interpolated. `accel_tol = inf` keeps every cell
    /// interpolated.
    pub fn build_with_knots(
        step: f64,
        knots: Option<KnotGrid>,
        span: f64,
        accel_tol: f64,
        mut exact: impl FnMut(f64) -> ReferenceState,
    ) -> Result<Self, ReactionError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(ReactionError::invalid(
                "table_step",
                step,
                "finite and positive s",
            ));
        }
        if !(span.is_finite() && span > 0.0) {
            return Err(ReactionError::invalid(
                "span",
                span,
                "finite and positive s",
            ));
        }
        check_accel_tol(accel_tol)?;
        let cells = ((span / step) * (1.0 - 1e-12)).ceil().max(1.0);
        if cells >= MAX_NODES as f64 {
            return Err(ReactionError::invalid(
                "table_step",
                step,
                format!(
                    "at least span / {MAX_NODES} = {} s for a span of {span} s",
                    span / MAX_NODES as f64
                ),
            ));
        }
        let n = cells as usize;
        let end = n as f64 * step;
        // The knots between the grid's ends that are not grid nodes.
        let mut added = Vec::new();
        if let Some(g) = knots {
            if !g.origin.is_finite() {
                return Err(ReactionError::invalid("knot origin", g.origin, "finite s"));
            }
            if !(g.spacing.is_finite() && g.spacing > 0.0) {
                return Err(ReactionError::invalid(
                    "knot spacing",
                    g.spacing,
                    "finite and positive s",
                ));
            }
            let (first, last) = (
                ((0.0 - g.origin) / g.spacing).floor(),
                ((end - g.origin) / g.spacing).ceil(),
            );
            if last - first >= MAX_NODES as f64 {
                return Err(ReactionError::invalid(
                    "knot spacing",
                    g.spacing,
                    format!("at least span / {MAX_NODES} s"),
                ));
            }
            let mut j = first;
            while j <= last {
                let t = g.origin + j * g.spacing;
                j += 1.0;
                if !(t > 0.0 && t < end) {
                    continue;
                }
                let nearest = (t / step).round();
                if (t - nearest * step).abs() > 1e-12 * step {
                    added.push(t);
                }
            }
            if n + added.len() >= MAX_NODES {
                return Err(ReactionError::invalid(
                    "knot spacing",
                    g.spacing,
                    format!("at most {MAX_NODES} nodes with the grid"),
                ));
            }
        }
        // Merge with the grid `k step` (both increasing); a cell of two grid nodes has the
        // width `step`.
        let mut times = Vec::with_capacity(n + 1 + added.len());
        let mut grid_node = Vec::with_capacity(n + 1 + added.len());
        let (mut a, mut b) = (0, 0);
        while a <= n || b < added.len() {
            let grid_t = a as f64 * step;
            if b >= added.len() || (a <= n && grid_t <= added[b]) {
                times.push(grid_t);
                grid_node.push(true);
                a += 1;
            } else {
                times.push(added[b]);
                grid_node.push(false);
                b += 1;
            }
        }
        let widths: Vec<(f64, f64)> = (0..times.len() - 1)
            .map(|k| {
                if grid_node[k] && grid_node[k + 1] {
                    (step, 1.0 / step)
                } else {
                    let w = times[k + 1] - times[k];
                    (w, 1.0 / w)
                }
            })
            .collect();
        let mut bins = Vec::with_capacity(n);
        let mut k = 0usize;
        for bin in 0..n {
            let t = bin as f64 * step;
            while k + 1 < times.len() - 1 && times[k + 1] <= t {
                k += 1;
            }
            bins.push(k as u32);
        }
        let nodes: Vec<ReferenceState> = times.iter().map(|&t| exact(t)).collect();
        let cells = times.len() - 1;
        let mut flags: Vec<bool> = widths.iter().map(|w| w.0 < NARROW * step).collect();
        let delta = ONE_SIDED_STEP * step;
        // Each cell's quintics' end jerks, once: `left` the previous cell's.
        let jerks = |k: usize| -> [(f64, f64); NQ] {
            std::array::from_fn(|i| end_jerks(&nodes[k], &nodes[k + 1], i, widths[k].1))
        };
        let limit = |k: usize| 4.0 * accel_tol * widths[k].1;
        let mut left = jerks(0);
        for m in 1..cells {
            let right = jerks(m);
            let (lim_l, lim_r) = (limit(m - 1), limit(m));
            let lim = lim_l.min(lim_r);
            if (0..NQ).any(|i| (left[i].1 - right[i].0).abs() > lim) {
                // The reference's own jerks on either side of the node, against each
                // quintic's.
                let t = times[m];
                let (before, after) = (exact(t - delta), exact(t + delta));
                let a = &nodes[m].a;
                for i in 0..NQ {
                    if (left[i].1 - (a[i] - before.a[i]) / delta).abs() > lim_l {
                        flags[m - 1] = true;
                    }
                    if (right[i].0 - (after.a[i] - a[i]) / delta).abs() > lim_r {
                        flags[m] = true;
                    }
                }
            }
            left = right;
        }
        let polys = (0..cells)
            .map(|k| CellPoly::new(&nodes[k], &nodes[k + 1], widths[k].0))
            .collect();
        Ok(ReferenceTable {
            step,
            inv_step: 1.0 / step,
            times,
            widths,
            bins,
            polys,
            exact: flags,
        })
    }

    /// [s] The step of the uniform grid.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// [s] The node times, increasing from 0 to [`ReferenceTable::end`].
    pub fn node_times(&self) -> &[f64] {
        &self.times
    }

    /// [s] The last node's time (the table covers `[0, end]`).
    pub fn end(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// [-] The share of the cells left to the exact reference.
    pub fn exact_share(&self) -> f64 {
        self.exact.iter().filter(|&&e| e).count() as f64 / self.exact.len() as f64
    }

    /// The cell of `t` [s] and the position `u` in it [-], or `None` outside `[0, end]` or in
    /// a cell left to the exact reference.
    #[inline]
    fn cell(&self, t: f64) -> Option<(usize, f64)> {
        let cells = self.times.len() - 1;
        if !(t >= 0.0 && t <= self.end()) {
            return None;
        }
        let b = ((t * self.inv_step) as usize).min(self.bins.len() - 1);
        let mut k = self.bins[b] as usize;
        // `t / h` may round across a bin's start, and a bin may hold a knot's node: the
        // cell is the last whose start is at or before `t` (so a node's state is returned
        // bit for bit).
        while k > 0 && self.times[k] > t {
            k -= 1;
        }
        while k + 1 < cells && self.times[k + 1] <= t {
            k += 1;
        }
        if self.exact[k] {
            return None;
        }
        Some((k, (t - self.times[k]) * self.widths[k].1))
    }

    /// The interpolated state at `t` [s], or `None` outside `[0, end]` or in a cell left to
    /// the exact reference (the caller evaluates the exact reference there).
    #[inline]
    pub fn eval(&self, t: f64) -> Option<ReferenceState> {
        let (k, u) = self.cell(t)?;
        let mut s = ReferenceState {
            q: [0.0; NQ],
            v: [0.0; NV],
            a: [0.0; NV],
        };
        self.interpolate(k, u, 0, NQ, |i, q, v, a| {
            s.q[i] = q;
            s.v[i] = v;
            s.a[i] = a;
        });
        Some(s)
    }

    /// The joints' part of [`ReferenceTable::eval`] (coordinates 3 to 8) [rad, rad/s,
    /// rad/s^2], as a motion driver's target.
    #[inline]
    pub fn eval_joints(&self, t: f64) -> Option<JointTarget> {
        let (k, u) = self.cell(t)?;
        let mut j = JointTarget::default();
        self.interpolate(k, u, 3, NQ, |i, q, v, a| {
            j.q[i - 3] = q;
            j.v[i - 3] = v;
            j.a[i - 3] = a;
        });
        Some(j)
    }

    /// The quintic of cell `k` at `u` for the coordinates `lo..hi`, handed to `out(i, q, v,
    /// a)`.
    #[inline]
    fn interpolate(
        &self,
        k: usize,
        u: f64,
        lo: usize,
        hi: usize,
        mut out: impl FnMut(usize, f64, f64, f64),
    ) {
        let c = &self.polys[k];
        let ih = self.widths[k].1;
        let ih2 = ih * ih;
        for i in lo..hi {
            let p = |j: usize| c.q[j][i];
            let q = p(0) + u * (p(1) + u * (p(2) + u * (p(3) + u * (p(4) + u * p(5)))));
            let v = c.v0[i]
                + u * ih * (2.0 * p(2) + u * (3.0 * p(3) + u * (4.0 * p(4) + u * (5.0 * p(5)))));
            let a = c.a0[i] + u * ih2 * (6.0 * p(3) + u * (12.0 * p(4) + u * (20.0 * p(5))));
            out(i, q, v, a);
        }
    }
}

/// One cell's quintic Hermite interpolants (value, first and second derivative matched at
/// both nodes), per coordinate, as polynomials in the cell's position `u = (t - t_k) / h` in
/// `[0, 1]`, coefficient-major so that a coefficient of every coordinate is one contiguous
/// row: `q(u) = sum q[j] u^j` [unit]; the rate and the acceleration are its derivatives
/// (`dq/du / h`, `d2q/du2 / h^2`) with the start node's own rate `v0` and acceleration `a0`
/// as their constant terms, so a node's state is returned bit for bit. Eight numbers per
/// coordinate (576 bytes a cell).
#[derive(Debug, Clone)]
struct CellPoly {
    q: [[f64; NQ]; 6],
    v0: [f64; NQ],
    a0: [f64; NQ],
}

impl CellPoly {
    /// The cell from `n0` to `n1`, width `h` [s].
    fn new(n0: &ReferenceState, n1: &ReferenceState, h: f64) -> CellPoly {
        let mut c = CellPoly {
            q: [[0.0; NQ]; 6],
            v0: n0.v,
            a0: n0.a,
        };
        for i in 0..NQ {
            let (y0, d0, c0) = (n0.q[i], n0.v[i], n0.a[i]);
            let (y1, d1, c1) = (n1.q[i], n1.v[i], n1.a[i]);
            // In `u`: the difference of the values, the slopes times `h`, the curvatures
            // times `h^2` (the monomial form of the quintic Hermite basis).
            let y = y1 - y0;
            let (s0, s1) = (h * d0, h * d1);
            let (k0, k1) = (h * h * c0, h * h * c1);
            c.q[0][i] = y0;
            c.q[1][i] = s0;
            c.q[2][i] = 0.5 * k0;
            c.q[3][i] = 10.0 * y - 6.0 * s0 - 4.0 * s1 - 1.5 * k0 + 0.5 * k1;
            c.q[4][i] = -15.0 * y + 8.0 * s0 + 7.0 * s1 + 1.5 * k0 - k1;
            c.q[5][i] = 6.0 * y - 3.0 * s0 - 3.0 * s1 - 0.5 * k0 + 0.5 * k1;
        }
        c
    }
}

/// The jerks [unit/s^3] at the start and the end of the quintic of coordinate `i` on the cell
/// from `n0` to `n1` (`ih = 1 / h`, `h` the step [s]): `d3/dt3` of the basis at `u = 0` and
/// `u = 1`.
#[inline]
fn end_jerks(n0: &ReferenceState, n1: &ReferenceState, i: usize, ih: f64) -> (f64, f64) {
    let (y0, d0, c0) = (n0.q[i], n0.v[i], n0.a[i]);
    let (y1, d1, c1) = (n1.q[i], n1.v[i], n1.a[i]);
    let ih2 = ih * ih;
    let dy = 60.0 * (y1 - y0) * ih2 * ih;
    let start = dy - (36.0 * d0 + 24.0 * d1) * ih2 + (-9.0 * c0 + 3.0 * c1) * ih;
    let end = dy - (24.0 * d0 + 36.0 * d1) * ih2 + (-3.0 * c0 + 9.0 * c1) * ih;
    (start, end)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state whose every coordinate is the polynomial `poly` (coefficients of `t^0..`)
    /// scaled by `i + 1`, with its exact derivatives.
    fn poly_state(coef: &[f64], t: f64) -> ReferenceState {
        let (mut y, mut d, mut c) = (0.0, 0.0, 0.0);
        for (p, &a) in coef.iter().enumerate() {
            let pf = p as f64;
            y += a * t.powi(p as i32);
            if p >= 1 {
                d += a * pf * t.powi(p as i32 - 1);
            }
            if p >= 2 {
                c += a * pf * (pf - 1.0) * t.powi(p as i32 - 2);
            }
        }
        let s = |x: f64| std::array::from_fn(|i| x * (i + 1) as f64);
        ReferenceState {
            q: s(y),
            v: s(d),
            a: s(c),
        }
    }

    /// A quintic is reproduced exactly (to rounding) with its rate and acceleration: the
    /// interpolant is the unique quintic with the six end conditions. Nodes at `k h` give the
    /// exact state (bit for bit at the start of a cell); outside `[0, end]` there is none.
    #[test]
    fn a_quintic_is_reproduced_and_nodes_are_exact() {
        let coef = [0.3, -1.2, 2.0, 5.0, -4.0, 1.5];
        let h = 1e-3;
        let table = ReferenceTable::build(h, 0.1, f64::INFINITY, |t| poly_state(&coef, t)).unwrap();
        assert!((table.end() - 0.1).abs() < 1e-15, "{}", table.end());
        for j in 0..=1000 {
            let t = j as f64 * 1e-4 + 3.7e-6 * ((j % 7) as f64);
            let Some(s) = table.eval(t) else {
                assert!(t > table.end(), "{t}");
                continue;
            };
            let e = poly_state(&coef, t);
            for i in 0..NQ {
                assert!((s.q[i] - e.q[i]).abs() < 1e-13, "q {t} {i}");
                assert!((s.v[i] - e.v[i]).abs() < 1e-10, "v {t} {i}");
                assert!((s.a[i] - e.a[i]).abs() < 1e-6, "a {t} {i}");
            }
        }
        for k in 0..100 {
            let t = k as f64 * h;
            assert_eq!(table.eval(t), Some(poly_state(&coef, t)), "node {k}");
        }
        assert_eq!(table.eval(-1e-12), None);
        assert_eq!(table.eval(0.1 + 1e-9), None);
        assert_eq!(table.eval(f64::NAN), None);
    }

    /// A smooth non-polynomial (`sin(w t)`, w = 40 rad/s, h = 1 ms): the errors follow the
    /// Hermite remainder `f^(6)(xi) h^6 u^3 (1 - u)^3 / 720` and its derivatives in `t`:
    /// position `w^6 h^6 / 46080` (9e-14), rate `0.048 w^6 h^5 / 720` (3e-10), acceleration
    /// `0.375 w^6 h^4 / 720` (2e-6); asserted with a factor 1.5.
    #[test]
    fn a_smooth_function_is_interpolated_to_the_hermite_bound() {
        let (w, h) = (40.0_f64, 1e-3_f64);
        let f = |t: f64| {
            let (s, c) = (w * t).sin_cos();
            ReferenceState {
                q: [s; NQ],
                v: [w * c; NV],
                a: [-w * w * s; NV],
            }
        };
        let w6 = w.powi(6);
        let bound_q = 1.5 * w6 * h.powi(6) / 46080.0;
        let bound_v = 1.5 * 0.048 * w6 * h.powi(5) / 720.0;
        let bound_a = 1.5 * 0.375 * w6 * h.powi(4) / 720.0;
        let table = ReferenceTable::build(h, 1.0, 5e-3, f).unwrap();
        assert_eq!(table.exact_share(), 0.0);
        let (mut eq, mut ev, mut ea) = (0.0_f64, 0.0_f64, 0.0_f64);
        for j in 0..100_000 {
            let t = (j as f64 + 0.37) * 1e-5;
            let (s, e) = (table.eval(t).expect("inside"), f(t));
            eq = eq.max((s.q[0] - e.q[0]).abs());
            ev = ev.max((s.v[0] - e.v[0]).abs());
            ea = ea.max((s.a[0] - e.a[0]).abs());
        }
        assert!(eq < bound_q, "{eq} vs {bound_q}");
        assert!(ev < bound_v, "{ev} vs {bound_v}");
        assert!(ea < bound_a, "{ea} vs {bound_a}");
        // And the bounds are not loose: the measured errors are within a factor 3 of them.
        assert!(eq > bound_q / 4.5 && ev > bound_v / 4.5 && ea > bound_a / 4.5);
    }

    /// A jerk jump `J` inside a cell (`J max(0, t - s)^3 / 6`, the knot of a cubic spline, at
    /// 0.3 of its cell): interpolated through, the acceleration misses by at most `J h / 16`
    /// there (0.042 J h at this position: asserted within [1/2, 1] of the bound) and nowhere
    /// else; with a tolerance, the jump's cells fall back to the exact function (`None`) and
    /// the rest stays exact to rounding.
    #[test]
    fn a_jerk_jump_is_found_and_left_to_the_exact_reference() {
        let (jump, knot, h) = (1e4_f64, 0.0503_f64, 1e-3_f64);
        let f = |t: f64| {
            let d = (t - knot).max(0.0);
            ReferenceState {
                q: [jump * d * d * d / 6.0; NQ],
                v: [jump * d * d / 2.0; NV],
                a: [jump * d; NV],
            }
        };
        let through = ReferenceTable::build(h, 0.1, f64::INFINITY, f).unwrap();
        assert_eq!(through.exact_share(), 0.0);
        let mut worst = 0.0_f64;
        for j in 0..10_000 {
            let t = (j as f64 + 0.5) * 1e-5;
            let e = (through.eval(t).expect("inside").a[4] - f(t).a[4]).abs();
            if (t - knot).abs() > h {
                assert!(e < 1e-9, "{t}: {e}");
            }
            worst = worst.max(e);
        }
        let bound = jump * h / 16.0;
        assert!(worst < bound && worst > bound / 2.0, "{worst} vs {bound}");
        // The detector's bound for this cell, `h max(m_0, m_1) / 4` with the larger mismatch
        // 0.35 J (at the cell's start; python over s: 0.35 at s = 0.3), is 0.875 rad/s^2:
        // a tolerance above it keeps the cell (whose error is within it), one below leaves it
        // to the exact function.
        let kept = ReferenceTable::build(h, 0.1, 0.9, f).unwrap();
        assert_eq!(kept.exact_share(), 0.0);
        assert!(worst < 0.9);
        let left = ReferenceTable::build(h, 0.1, 0.85, f).unwrap();
        assert!(left.exact_share() > 0.0);
        let table = ReferenceTable::build(h, 0.1, 0.05, f).unwrap();
        // The knot's cell alone: the mismatch shows at both its nodes, and the function's
        // one-sided jerks there clear the neighbours.
        assert!(
            (table.exact_share() - 1.0 / 100.0).abs() < 1e-12,
            "{}",
            table.exact_share()
        );
        for j in 0..10_000 {
            let t = (j as f64 + 0.5) * 1e-5;
            match table.eval(t) {
                Some(s) => assert!((s.a[4] - f(t).a[4]).abs() < 1e-9, "{t}"),
                None => assert!((t - knot).abs() < h, "{t}"),
            }
        }
    }

    /// Jerk jumps on a uniform knot grid (a cubic B-spline's: `sum_j c_j max(0, t - t_j)^3`,
    /// knots `t_j = -0.01231 + j 0.0047`, jumps of 1e4 in alternating sign): with the knots,
    /// every knot inside the span is a node, every cell but those under 0.02 ms (a knot next
    /// to a grid node) is interpolated (no mismatch survives the one-sided check) and the
    /// acceleration error is that of a smooth function; the plain 1 ms grid leaves the knots' cells to the exact function, and
    /// interpolated through it misses by `~J h / 16`.
    #[test]
    fn jumps_on_a_knot_grid_are_nodes() {
        let grid = KnotGrid {
            origin: -0.01231,
            spacing: 0.0047,
        };
        let f = |t: f64| {
            let (mut y, mut d, mut c) = (0.0, 0.0, 0.0);
            for j in 0..40 {
                let x = (t - (grid.origin + j as f64 * grid.spacing)).max(0.0);
                let jump = if j % 2 == 0 { 1e4 } else { -1e4 };
                y += jump * x * x * x / 6.0;
                d += jump * x * x / 2.0;
                c += jump * x;
            }
            ReferenceState {
                q: [y; NQ],
                v: [d; NV],
                a: [c; NV],
            }
        };
        let with = ReferenceTable::build_with_knots(1e-3, Some(grid), 0.1, 0.05, f).unwrap();
        assert_eq!(with.step(), 1e-3);
        let times = with.node_times();
        assert_eq!((times[0], with.end()), (0.0, 0.1));
        for j in 0..40 {
            let knot = grid.origin + j as f64 * grid.spacing;
            if knot > 0.0 && knot < 0.1 {
                assert!(times.contains(&knot), "knot {j} at {knot}");
            }
        }
        // 0.1 s of 1 ms cells and 21 knots, none on a grid node, two 0.01 ms from one (at
        // 0.02999 and 0.07699 s): their narrow cells are left to the exact function.
        assert_eq!(times.len(), 101 + 21, "{times:?}");
        let narrow = times.windows(2).filter(|w| w[1] - w[0] < 0.02e-3).count();
        assert_eq!(narrow, 2);
        assert_eq!(with.exact_share(), 2.0 / 121.0);
        let plain = ReferenceTable::build(1e-3, 0.1, 0.05, f).unwrap();
        assert!(plain.exact_share() > 0.15, "{}", plain.exact_share());
        let through = ReferenceTable::build(1e-3, 0.1, f64::INFINITY, f).unwrap();
        let (mut worst_with, mut worst_through) = (0.0_f64, 0.0_f64);
        for j in 0..10_000 {
            let t = (j as f64 + 0.5) * 1e-5;
            let e = f(t).a[4];
            match with.eval(t) {
                Some(s) => worst_with = worst_with.max((s.a[4] - e).abs()),
                None => assert!((t - 0.02999).abs() < 2e-5 || (t - 0.07699).abs() < 2e-5),
            }
            worst_through = worst_through.max((through.eval(t).expect("inside").a[4] - e).abs());
        }
        // Rounding of the positions, amplified by `60 / h^2` in the narrowest interpolated
        // cell (0.09 ms).
        assert!(worst_with < 1e-6, "{worst_with}");
        assert!(worst_through > 1e4 * 1e-3 / 40.0, "{worst_through}");
    }

    /// Bad input is an error naming the field, never a panic or a huge allocation.
    #[test]
    fn bad_input_is_an_error() {
        let f = |_t: f64| ReferenceState {
            q: [0.0; NQ],
            v: [0.0; NV],
            a: [0.0; NV],
        };
        for (step, span, tol, field) in [
            (0.0, 1.0, 1.0, "table_step"),
            (-1e-3, 1.0, 1.0, "table_step"),
            (f64::NAN, 1.0, 1.0, "table_step"),
            (1e-3, f64::INFINITY, 1.0, "span"),
            (1e-3, 0.0, 1.0, "span"),
            (1e-3, 1.0, 0.0, "table_accel_tol"),
            (1e-3, 1.0, f64::NAN, "table_accel_tol"),
            (1e-9, 1e3, 1.0, "table_step"),
        ] {
            let e = ReferenceTable::build(step, span, tol, f)
                .unwrap_err()
                .to_string();
            assert!(e.contains(field), "{step} {span} {tol}: {e}");
        }
        let t = ReferenceTable::build(1e-3, 1e-4, 1.0, f).unwrap();
        assert_eq!(t.end(), 1e-3);
    }
}
