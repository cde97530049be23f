//! The ground reaction a planned motion needs, and its sharing over the contact points.
//!
//! `rnea(q, v, a)[0..3]` is the net external wrench `(F_x, F_z, M_y)` the ground must supply
//! at the hip point for the motion to happen (the base has no actuator). Every contact point
//! `i` with a positive weight `w_i` carries a share `s_i >= 0` (sum 1) of the total force
//! `F = (F_x, F_z)` (so every point slips alike under the tanh friction); its moment about
//! the hip point is `s_i m_i` with `m_i = r_z,i F_x - r_x,i F_z`, `r_i` the point relative to
//! the hip. The shares are those of a rigid body resting on springs that follow the
//! ground's law at rest, `F = w_i K delta^p` (`p` = 1.5 for eq. 7, 1 for eq. 6), with the
//! penetrations `delta_i` linear in the points' moment arms:
//! `s_i = w_i (alpha + beta m_i)_+^p`, `alpha`, `beta` such that `sum s_i = 1` and
//! `sum s_i m_i = M_y` (the centre of pressure on the ZMP). A point whose spring would
//! stretch carries nothing. The penetration a share needs, `(s_i |F| / (w_i K))^(1/p)`
//! times `w_i^(1/p)`, is linear in time where the point unloads by the body's tilt and
//! vanishes smoothly with its weight, so loads start and end smoothly at the contact events
//! of a [`crate::ContactSchedule`] and nowhere ask for an infinite penetration rate.
//! `alpha`, `beta` minimise the convex potential
//! `sum w_i (alpha + beta m_i)_+^(p+1) / (p+1) - alpha - beta M_y` (Newton's method).
//! When `M_y` lies outside every weighted point's range (the ZMP beyond the contact hull)
//! everything goes on the nearest extreme point and the unbalanced moment is left as a
//! residual.

use walkspec_dynamics::{Data, Model, rnea_and_contact_points};
use walkspec_model::{NQ, NV};

use crate::schedule::POINTS;

/// The shared ground reaction of one planned sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reaction {
    /// [N] World-frame force `(f_x, f_z)` on `[heel_R, toe_R, heel_L, toe_L]`.
    pub forces: [[f64; 2]; POINTS],
    /// [N, N, N m] The wrench `(F_x, F_z, M_y)` the ground must supply at the hip point.
    pub required: [f64; 3],
    /// [N m] The moment about the hip point the shared forces fail to supply (zero while the
    /// ZMP lies inside the weighted points' hull).
    pub residual_moment: f64,
    /// [N] The vertical load of each weighted point's spring if springs could pull: the
    /// vertical force where the point carries load, negative where the rigid body's tilt
    /// lifts it off (`-w_i |alpha + beta m_i|^p |F| / sum`), zero for an unweighted point.
    /// Its signed static depth is the point's smooth rigid-body penetration.
    pub spring_load: [f64; POINTS],
}

/// Newton iterations of the sharing rule: it converges quadratically from the linear
/// rule's solution in a handful; the cap only guards against a near-degenerate set.
const NEWTON_ITERATIONS: usize = 60;

/// Shares the wrench `rnea(q, v, a)[0..3]` over the points with positive `weights`
/// (`[heel_R, toe_R, heel_L, toe_L]`) as springs of exponent `exponent` (>= 1, the ground
/// law's at rest; see the module docs). With no weighted point or a total vertical force
/// `<= 0` (the ground cannot pull), all forces are zero.
///
/// `q` [m, m, rad x7], `v`, `a` their rates, nine each. No allocation.
pub fn distribute(
    model: &Model,
    data: &mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
    weights: [f64; POINTS],
    exponent: f64,
) -> Reaction {
    let (w, pts) = rnea_and_contact_points(model, data, q, v, a);
    let (w, pts) = (*w, *pts);
    let required = [w[0], w[1], w[2]];
    let (fx, fz, my) = (w[0], w[1], w[2]);
    let mut out = Reaction {
        forces: [[0.0; 2]; POINTS],
        required,
        residual_moment: my,
        spring_load: [0.0; POINTS],
    };
    if fz <= 0.0 || !weights.iter().any(|&x| x > 0.0) {
        return out;
    }
    // Moment arms [m]: the moments of the unit force at each point.
    let scale = fx.hypot(fz);
    let mut m = [0.0; POINTS];
    for k in 0..POINTS {
        let r = [pts[k].pos[0] - q[0], pts[k].pos[1] - q[1]];
        m[k] = (r[1] * fx - r[0] * fz) / scale;
    }
    let (shares, signed) = shares(&m, &weights, my / scale, exponent);
    let mut moment = 0.0;
    for k in 0..POINTS {
        out.forces[k] = [shares[k] * fx, shares[k] * fz];
        out.spring_load[k] = signed[k] * fz;
        moment += shares[k] * m[k] * scale;
    }
    out.residual_moment = my - moment;
    out
}

/// `d^p` for `d >= 0`, exact shortcuts for the exponents of linear (1), Hertz (1.5) and
/// quadratic (2) springs (`powf` costs several times a square root).
#[inline]
fn power(d: f64, p: f64) -> f64 {
    if p == 1.5 {
        d * d.sqrt()
    } else if p == 1.0 {
        d
    } else if p == 2.0 {
        d * d
    } else {
        d.powf(p)
    }
}

/// The shares `w_i (alpha + beta m_i)_+^p` for moment arms `m` [m], weights `w`, required
/// arm `target` [m] (see the module docs), and the signed shares (negative for a lifted
/// weighted point: `-w_i |alpha + beta m_i|^p`, same normalisation).
fn shares(
    m: &[f64; POINTS],
    w: &[f64; POINTS],
    target: f64,
    p: f64,
) -> ([f64; POINTS], [f64; POINTS]) {
    let mut idx = [0usize; POINTS];
    let mut count = 0;
    for (k, &wk) in w.iter().enumerate() {
        if wk > 0.0 {
            idx[count] = k;
            count += 1;
        }
    }
    let on = &idx[..count];
    let pow = |d: f64| power(d, p);
    let (lo, hi) = on
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &k| {
            (a.min(m[k]), b.max(m[k]))
        });
    let nearest = || {
        let k = on
            .iter()
            .copied()
            .min_by(|&a, &b| (m[a] - target).abs().total_cmp(&(m[b] - target).abs()))
            .expect("at least one weighted point");
        let s: [f64; POINTS] = std::array::from_fn(|j| if j == k { 1.0 } else { 0.0 });
        (s, s)
    };
    // One location, or the target outside the hull: everything on the nearest point.
    if hi - lo <= 1e-12 || target <= lo || target >= hi {
        return nearest();
    }
    // Centred arms for conditioning.
    let c = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo);
    let u: [f64; POINTS] = std::array::from_fn(|k| (m[k] - c) / half);
    let ut = (target - c) / half;
    // Start: the linear rule without positivity, made positive.
    let (mut sw, mut swu, mut swu2) = (0.0, 0.0, 0.0);
    for &k in on {
        sw += w[k];
        swu += w[k] * u[k];
        swu2 += w[k] * u[k] * u[k];
    }
    let spread = (swu2 * sw - swu * swu).max(1e-300);
    let mut alpha = ((swu2 - swu * ut) / spread).max(1e-3 / sw);
    let mut beta = (sw * ut - swu) / spread;
    let phi = |al: f64, be: f64| -> f64 {
        on.iter()
            .map(|&k| {
                let d = (al + be * u[k]).max(0.0);
                w[k] * d * pow(d) / (p + 1.0)
            })
            .sum::<f64>()
            - al
            - be * ut
    };
    for _ in 0..NEWTON_ITERATIONS {
        let (mut g0, mut g1) = (-1.0, -ut);
        let (mut h00, mut h01, mut h11) = (0.0, 0.0, 0.0);
        for &k in on {
            let d = alpha + beta * u[k];
            if d > 0.0 {
                let f = w[k] * pow(d);
                let df = p * f / d;
                g0 += f;
                g1 += f * u[k];
                h00 += df;
                h01 += df * u[k];
                h11 += df * u[k] * u[k];
            }
        }
        if g0.abs() < 1e-14 && g1.abs() < 1e-14 {
            break;
        }
        let det = h00 * h11 - h01 * h01;
        let (d0, d1) = if det > 1e-300 * (1.0 + h00 * h11) {
            ((h11 * g0 - h01 * g1) / det, (h00 * g1 - h01 * g0) / det)
        } else {
            (g0, g1)
        };
        // Backtracking on the convex potential; near the solution (gradient below 1e-8, where
        // Newton converges quadratically and the potential's decrease is below its rounding)
        // the full step.
        let f0 = phi(alpha, beta);
        let mut t = 1.0;
        let near = g0.abs().max(g1.abs()) < 1e-8;
        while !near
            && t > 1e-12
            && phi(alpha - t * d0, beta - t * d1) > f0 - 1e-4 * t * (g0 * d0 + g1 * d1)
        {
            t *= 0.5;
        }
        alpha -= t * d0;
        beta -= t * d1;
    }
    let signed: [f64; POINTS] = std::array::from_fn(|k| {
        if w[k] > 0.0 {
            let d = alpha + beta * u[k];
            d.signum() * w[k] * pow(d.abs())
        } else {
            0.0
        }
    });
    let s = signed.map(|x| x.max(0.0));
    let total: f64 = s.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return nearest();
    }
    // Normalise away the last rounding of the sum.
    (s.map(|x| x / total), signed.map(|x| x / total))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton stops at a gradient below 1e-14 or when the backtracking stalls at rounding
    /// (the 0.5 power of the Hertz springs' curvature near a lifting point): sums exact to
    /// rounding, moments to 1e-10 of the O(1) arms.
    const TOL: f64 = 1e-10;

    fn check_balance(s: &[f64; POINTS], m: &[f64; POINTS], target: f64) {
        let sum: f64 = s.iter().sum();
        let mom: f64 = s.iter().zip(m).map(|(a, b)| a * b).sum();
        assert!((sum - 1.0).abs() < TOL, "sum {sum}");
        assert!((mom - target).abs() < TOL, "moment {mom} vs {target}");
        assert!(s.iter().all(|&x| x >= 0.0), "{s:?}");
    }

    #[test]
    fn two_points_are_the_lever_rule_whatever_the_exponent() {
        let m = [-0.1, 0.13, 0.0, 0.0];
        for p in [1.0, 1.5] {
            for w in [[1.0, 1.0, 0.0, 0.0], [0.2, 5.0, 0.0, 0.0]] {
                let s = shares(&m, &w, 0.0, p).0;
                check_balance(&s, &m, 0.0);
                assert!((s[0] - 0.13 / 0.23).abs() < TOL, "{s:?}");
            }
        }
    }

    #[test]
    fn equal_linear_springs_share_linearly_and_hertz_springs_as_a_power() {
        let m = [-0.1, 0.13, 0.4, 0.63];
        let s = shares(&m, &[1.0; 4], 0.3, 1.0).0;
        check_balance(&s, &m, 0.3);
        // Linear springs under a rigid body: shares linear in the arm.
        let slope = |i: usize, j: usize| (s[j] - s[i]) / (m[j] - m[i]);
        assert!(
            (slope(0, 1) - slope(1, 2)).abs() < 1e-9 && (slope(1, 2) - slope(2, 3)).abs() < 1e-9
        );
        // Hertz springs: the 2/3 power of the shares is linear (the penetrations are).
        let s = shares(&m, &[1.0; 4], 0.3, 1.5).0;
        check_balance(&s, &m, 0.3);
        let d = s.map(|x| x.powf(1.0 / 1.5));
        let slope = |i: usize, j: usize| (d[j] - d[i]) / (m[j] - m[i]);
        assert!(
            (slope(0, 1) - slope(1, 2)).abs() < 1e-9 && (slope(1, 2) - slope(2, 3)).abs() < 1e-9
        );
    }

    #[test]
    fn a_point_unloads_smoothly_as_the_target_moves_toward_the_far_end() {
        // As the target moves forward, the rear heel's share falls to zero and stays there;
        // its signed penetration (signed share^(2/3)) goes through zero with a finite slope,
        // the same on both sides (no kink: the reference built from it needs no infinite
        // rate).
        let m = [-0.1, 0.13, 0.4, 0.63];
        let step = 0.001;
        let mut prev = f64::INFINITY;
        let mut depth = Vec::new();
        for i in 0..400 {
            let target = 0.2 + step * i as f64;
            let (s, signed) = shares(&m, &[1.0; 4], target, 1.5);
            check_balance(&s, &m, target);
            assert!(s[0] <= prev + TOL);
            prev = s[0];
            depth.push(signed[0].signum() * signed[0].abs().powf(2.0 / 3.0));
        }
        assert_eq!(prev, 0.0);
        let cross = depth.iter().position(|&d| d < 0.0).expect("the heel lifts");
        // Slopes just before and just after the crossing (located by bisection), over steps
        // of 1e-6: for a C1 signed penetration they agree to O(sqrt(1e-6)) (the springs'
        // stiffness d^0.5 makes the second derivative singular like d^-0.5, integrably).
        let d = |target: f64| {
            let (_, signed) = shares(&m, &[1.0; 4], target, 1.5);
            signed[0].signum() * signed[0].abs().powf(2.0 / 3.0)
        };
        let (mut lo, mut hi) = (0.2 + step * (cross - 1) as f64, 0.2 + step * cross as f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if d(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let h = 1e-6;
        let before = (d(lo) - d(lo - h)) / h;
        let after = (d(hi + h) - d(hi)) / h;
        assert!(before < 0.0 && before.abs() < 10.0, "{before}");
        assert!(
            (after - before).abs() < 0.05 * before.abs(),
            "{before} vs {after}"
        );
    }

    #[test]
    fn a_vanishing_weight_sheds_its_load() {
        let m = [-0.1, 0.13, 0.4, 0.63];
        let mut prev = 1.0;
        for w0 in [1.0, 0.5, 0.1, 1e-3, 1e-6] {
            let s = shares(&m, &[w0, 1.0, 1.0, 1.0], 0.2, 1.5).0;
            check_balance(&s, &m, 0.2);
            assert!(s[0] < prev);
            prev = s[0];
        }
        assert!(prev < 1e-5);
    }

    #[test]
    fn a_target_beyond_the_points_goes_on_the_nearest() {
        let m = [-0.1, 0.13, 0.4, 0.63];
        assert_eq!(shares(&m, &[1.0; 4], -0.2, 1.5).0, [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(
            shares(&m, &[1.0, 1.0, 0.0, 0.0], 0.3, 1.5).0,
            [0.0, 1.0, 0.0, 0.0]
        );
        assert_eq!(
            shares(&m, &[0.0, 0.0, 0.3, 0.0], 0.3, 1.5).0,
            [0.0, 0.0, 1.0, 0.0]
        );
    }
}
