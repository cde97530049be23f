//! A reference state tabulated on a uniform time grid and interpolated by quintic Hermite
//! polynomials: the cheap stand-in for [`crate::GroundReference`]'s exact evaluation (the
//! pattern's splines, the ankle corrections and the legs' inverse kinematics) at every
//! integrator stage.
//!
//! At every node `t_k = k h` the table holds the exact reference `(q, v, a)`; on a cell
//! `[t_k, t_k + h]` each coordinate is the quintic that matches the value, the first and
//! the second derivative at both ends (C2 across nodes, exact at them), and its rate and
//! acceleration are that quintic's first and second derivatives (so they are consistent
//! with the position, as the exact reference's are). Where the reference is smooth over a
//! cell the error is `O(h^6)` in the position, `O(h^5)` in the rate and `O(h^4)` in the
//! acceleration; a jump of the jerk `J` inside a cell (a cubic spline's knot) leaves an
//! acceleration error up to `J h / 16` there, so such cells are found at build time and left
//! to the exact reference ([`ReferenceTable::build`]).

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

/// The tabulated reference (see the module docs). Built once per reference; evaluating it
/// does not allocate.
#[derive(Debug, Clone)]
pub struct ReferenceTable {
    /// [s] Grid step `h`.
    step: f64,
    /// [1/s] `1 / h`.
    inv_step: f64,
    /// The exact states at `t_k = k h`, `k = 0..=n` (`n h` at or just beyond the span).
    nodes: Vec<ReferenceState>,
    /// Per cell `[t_k, t_k + h]`: whether it is left to the exact reference (a jerk jump
    /// inside or next to it, see [`ReferenceTable::build`]).
    exact: Vec<bool>,
}

impl ReferenceTable {
    /// The table of `exact` on the nodes `k step` [s], `k = 0..=ceil(span / step)`, so the
    /// nodes cover `[0, span]` [s].
    ///
    /// Errors (named field, value, range): `step` not finite and positive, `span` not finite
    /// and positive, more than [`MAX_NODES`] nodes, `accel_tol` not positive.
    ///
    /// Cells where the interpolation would miss a jerk jump are left to `exact`: at every
    /// inner node the two neighbouring quintics' jerks are compared (for a smooth reference
    /// they agree to `O(h^3)`). A jump `J` of the reference's jerk at `s h` inside a cell
    /// leaves an acceleration error of at most `J h / 16` (at `s = 1/2`; it vanishes as the
    /// jump nears a node) and shows as mismatches `m_0`, `m_1` at the cell's two nodes with
    /// that error at most `h max(m_0, m_1) / 4` (over every `s`). So a cell is left to the
    /// exact reference where a coordinate's mismatch at either of its nodes exceeds
    /// `4 accel_tol / h`: an interpolated cell's acceleration error from one jump is at most
    /// `accel_tol` [m/s^2 or rad/s^2]. `accel_tol = inf` keeps every cell interpolated.
    pub fn build(
        step: f64,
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
        let nodes: Vec<ReferenceState> = (0..=n).map(|k| exact(k as f64 * step)).collect();
        let mut flags = vec![false; n];
        let limit = 4.0 * accel_tol / step;
        for m in 1..n {
            let jump = (0..NQ).any(|i| {
                let left = end_jerks(&nodes[m - 1], &nodes[m], i, step).1;
                let right = end_jerks(&nodes[m], &nodes[m + 1], i, step).0;
                (left - right).abs() > limit
            });
            if jump {
                flags[m - 1] = true;
                flags[m] = true;
            }
        }
        Ok(ReferenceTable {
            step,
            inv_step: 1.0 / step,
            nodes,
            exact: flags,
        })
    }

    /// [s] The grid step.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// [s] The last node's time (the table covers `[0, end]`).
    pub fn end(&self) -> f64 {
        (self.nodes.len() - 1) as f64 * self.step
    }

    /// [-] The share of the cells left to the exact reference.
    pub fn exact_share(&self) -> f64 {
        self.exact.iter().filter(|&&e| e).count() as f64 / self.exact.len() as f64
    }

    /// The cell of `t` [s] and the position `u` in it [-], or `None` outside `[0, end]` or in
    /// a cell left to the exact reference.
    #[inline]
    fn cell(&self, t: f64) -> Option<(usize, f64)> {
        let cells = self.nodes.len() - 1;
        let x = t * self.inv_step;
        if !(x >= 0.0 && x <= cells as f64) {
            return None;
        }
        let mut k = (x as usize).min(cells - 1);
        // `t / h` may round below a node's index: start the next cell exactly at its node
        // (so a node's state is returned bit for bit).
        if k + 1 < cells && t >= (k + 1) as f64 * self.step {
            k += 1;
        }
        if self.exact[k] {
            return None;
        }
        Some((k, (t - k as f64 * self.step) * self.inv_step))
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
        let h = self.step;
        let (n0, n1) = (&self.nodes[k], &self.nodes[k + 1]);
        let b = Basis::at(u);
        let (ih, ih2) = (self.inv_step, self.inv_step * self.inv_step);
        for i in lo..hi {
            let (y0, d0, c0) = (n0.q[i], n0.v[i], n0.a[i]);
            let (y1, d1, c1) = (n1.q[i], n1.v[i], n1.a[i]);
            let dy = y1 - y0;
            let q = y0
                + dy * b.p[3]
                + h * (d0 * b.p[1] + d1 * b.p[4])
                + h * h * (c0 * b.p[2] + c1 * b.p[5]);
            let v = d0 * b.d[1] + d1 * b.d[4] + dy * b.d[3] * ih + h * (c0 * b.d[2] + c1 * b.d[5]);
            let a =
                c0 * b.c[2] + c1 * b.c[5] + dy * b.c[3] * ih2 + (d0 * b.c[1] + d1 * b.c[4]) * ih;
            out(i, q, v, a);
        }
    }
}

/// The jerks [unit/s^3] at the start and the end of the quintic of coordinate `i` on the cell
/// from `n0` to `n1` (step `h` [s]): `d3/dt3` of the basis at `u = 0` and `u = 1`.
fn end_jerks(n0: &ReferenceState, n1: &ReferenceState, i: usize, h: f64) -> (f64, f64) {
    let (y0, d0, c0) = (n0.q[i], n0.v[i], n0.a[i]);
    let (y1, d1, c1) = (n1.q[i], n1.v[i], n1.a[i]);
    let dy = 60.0 * (y1 - y0) / (h * h * h);
    let start = dy - (36.0 * d0 + 24.0 * d1) / (h * h) + (-9.0 * c0 + 3.0 * c1) / h;
    let end = dy - (24.0 * d0 + 36.0 * d1) / (h * h) + (-3.0 * c0 + 9.0 * c1) / h;
    (start, end)
}

/// The quintic Hermite basis on `u` in `[0, 1]` and its first and second derivatives in `u`:
/// index 0 and 3 the values at the start and the end (`H0 = 1 - H3`, only `H3` is used with
/// the difference of the values), 1 and 4 the slopes (times `h`), 2 and 5 the curvatures
/// (times `h^2`).
struct Basis {
    p: [f64; 6],
    d: [f64; 6],
    c: [f64; 6],
}

impl Basis {
    #[inline]
    fn at(u: f64) -> Basis {
        let u2 = u * u;
        let u3 = u2 * u;
        let u4 = u3 * u;
        let u5 = u4 * u;
        let h3 = 10.0 * u3 - 15.0 * u4 + 6.0 * u5;
        let p = [
            1.0 - h3,
            u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5,
            0.5 * (u2 - 3.0 * u3 + 3.0 * u4 - u5),
            h3,
            -4.0 * u3 + 7.0 * u4 - 3.0 * u5,
            0.5 * (u3 - 2.0 * u4 + u5),
        ];
        let dh3 = 30.0 * u2 - 60.0 * u3 + 30.0 * u4;
        let d = [
            -dh3,
            1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4,
            0.5 * (2.0 * u - 9.0 * u2 + 12.0 * u3 - 5.0 * u4),
            dh3,
            -12.0 * u2 + 28.0 * u3 - 15.0 * u4,
            0.5 * (3.0 * u2 - 8.0 * u3 + 5.0 * u4),
        ];
        let ch3 = 60.0 * u - 180.0 * u2 + 120.0 * u3;
        let c = [
            -ch3,
            -36.0 * u + 96.0 * u2 - 60.0 * u3,
            0.5 * (2.0 - 18.0 * u + 36.0 * u2 - 20.0 * u3),
            ch3,
            -24.0 * u + 84.0 * u2 - 60.0 * u3,
            0.5 * (6.0 * u - 24.0 * u2 + 20.0 * u3),
        ];
        Basis { p, d, c }
    }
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
        // The knot's cell and its neighbours (the mismatch shows at both its nodes).
        assert!(
            (table.exact_share() - 3.0 / 100.0).abs() < 1e-12,
            "{}",
            table.exact_share()
        );
        for j in 0..10_000 {
            let t = (j as f64 + 0.5) * 1e-5;
            match table.eval(t) {
                Some(s) => assert!((s.a[4] - f(t).a[4]).abs() < 1e-9, "{t}"),
                None => assert!((t - knot).abs() < 2.0 * h, "{t}"),
            }
        }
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
