//! A small dense convex QP solver: maximise `lin . y - y^T Q y / 2` subject to linear
//! inequalities, by Mehrotra's predictor-corrector interior-point method (the transitions'
//! sequential linear programming solves one per iteration). Fixed-size, no allocation once
//! its buffers have grown.

use nalgebra::{SMatrix, SVector};

/// Buffers of [`solve_qp`]: the constraints `(a_i, b_i)` and per-constraint slacks,
/// multipliers and the steps of both (affine predictor and corrected).
#[derive(Default)]
pub(crate) struct QpWork<const N: usize> {
    pub(crate) cons: Vec<([f64; N], f64)>,
    s: Vec<f64>,
    lam: Vec<f64>,
    ds_aff: Vec<f64>,
    dlam_aff: Vec<f64>,
    ds: Vec<f64>,
    dlam: Vec<f64>,
}

/// [m] Interior-point stopping tolerance on the mean complementarity `s . lambda / m` and
/// on the dual residual: far below what a trust-region step needs.
const QP_TOL: f64 = 1e-12;
const QP_MAX_ITER: usize = 60;

/// Maximises `lin . y - y^T Q y / 2` subject to `b_i + a_i . y >= 0` (`qp.cons`) from the
/// strictly feasible `y0`, by Mehrotra's predictor-corrector primal-dual interior-point
/// method (Nocedal & Wright, Numerical Optimization, 2nd ed., Algorithm 16.4 for convex
/// QPs): each iteration solves the N x N normal equations `(Q + A^T S^-1 Lambda A) dy = r`
/// by one Cholesky factorisation, for the affine direction and for the centred, corrected
/// one, and takes one step length for primal and dual (fraction 0.99 to the boundary), so
/// the iterates stay feasible. `None` if `y0` is not strictly feasible or the normal
/// matrix at `y0` is not positive definite. If the normal matrix stops being positive
/// definite later, the iterate reached is returned: it is strictly feasible, and the
/// breakdown comes from the multipliers of degenerate active constraints growing without
/// bound near the optimum (`lambda_i / s_i` of 1e18-1e22 with `s . lambda / m` below 1e-18
/// was measured on the transitions' problems, where an absolute dual residual of
/// [`QP_TOL`] is out of reach). 10-25 iterations; no allocation once `qp` has grown to the
/// problem's size.
pub(crate) fn solve_qp<const N: usize>(
    q: &SMatrix<f64, N, N>,
    lin: &SVector<f64, N>,
    mut y: SVector<f64, N>,
    qp: &mut QpWork<N>,
) -> Option<SVector<f64, N>> {
    let QpWork {
        cons,
        s,
        lam,
        ds_aff,
        dlam_aff,
        ds,
        dlam,
    } = qp;
    let m = cons.len();
    s.clear();
    s.extend(cons.iter().map(|c| c.1 + dot(&c.0, &y)));
    if s.iter().any(|&x| x.is_nan() || x <= 0.0) {
        return None;
    }
    // Multipliers on the central path of mu0 [m], capped at 1 where a slack is below 0.1 mm
    // (the SLP starts each QP on its previous point, where the active margin rows' slacks
    // are tiny: `mu0 / s` there was a far-off-centre start; capped, the transitions' QPs
    // take 20 iterations on average instead of 27).
    let mu0 = 1e-4;
    lam.clear();
    lam.extend(s.iter().map(|&x| mu0 / x.max(1e-4)));
    for b in [&mut *ds_aff, &mut *dlam_aff, &mut *ds, &mut *dlam] {
        b.clear();
        b.resize(m, 0.0);
    }
    // The longest step in (0, 1] along (ds, dlam) keeping s, lambda >= (1 - frac) of theirs.
    let max_step = |s: &[f64], lam: &[f64], ds: &[f64], dlam: &[f64], frac: f64| {
        let mut alpha: f64 = 1.0;
        for (((&s, &lam), &ds), &dlam) in s.iter().zip(lam).zip(ds).zip(dlam) {
            if ds < 0.0 {
                alpha = alpha.min(-frac * s / ds);
            }
            if dlam < 0.0 {
                alpha = alpha.min(-frac * lam / dlam);
            }
        }
        alpha
    };
    for iter in 0..QP_MAX_ITER {
        // Minimise f = y^T Q y / 2 - lin . y: dual residual r_d = Q y - lin - A^T lambda.
        let mut rd = q * y - lin;
        let mut n = *q;
        for ((c, &l), &si) in cons.iter().zip(lam.iter()).zip(s.iter()) {
            let a = SVector::<f64, N>::from_row_slice(&c.0);
            rd -= l * a;
            add_outer_lower(&mut n, l / si, &c.0);
        }
        let mu = s.iter().zip(lam.iter()).map(|(a, b)| a * b).sum::<f64>() / m as f64;
        if mu < QP_TOL && rd.amax() < QP_TOL {
            break;
        }
        let Some(chol) = n.cholesky() else {
            return (iter > 0).then_some(y);
        };
        // Predictor (affine scaling): drive every s_i lambda_i to zero.
        direction(
            cons,
            s,
            lam,
            &rd,
            &chol,
            |i| -s[i] * lam[i],
            ds_aff,
            dlam_aff,
        );
        let alpha_aff = max_step(s, lam, ds_aff, dlam_aff, 1.0);
        let mu_aff = (0..m)
            .map(|i| (s[i] + alpha_aff * ds_aff[i]) * (lam[i] + alpha_aff * dlam_aff[i]))
            .sum::<f64>()
            / m as f64;
        let sigma = (mu_aff / mu).powi(3).min(1.0);
        // Corrector: centre on sigma mu and cancel the predictor's second-order term.
        let dy = direction(
            cons,
            s,
            lam,
            &rd,
            &chol,
            |i| sigma * mu - s[i] * lam[i] - ds_aff[i] * dlam_aff[i],
            ds,
            dlam,
        );
        let alpha = max_step(s, lam, ds, dlam, 0.99);
        y += alpha * dy;
        for (si, &d) in s.iter_mut().zip(ds.iter()) {
            *si += alpha * d;
        }
        for (li, &d) in lam.iter_mut().zip(dlam.iter()) {
            *li += alpha * d;
        }
    }
    Some(y)
}

/// The Newton direction of [`solve_qp`] for complementarity targets `s_i lambda_i + rc(i)`:
/// `dy` from the normal equations (`chol`, dual residual `rd`), then `ds = A dy` and
/// `dlambda = (rc - lambda ds) / s` into `ds`, `dlam`. Generic in `rc` so that it inlines.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn direction<const N: usize>(
    cons: &[([f64; N], f64)],
    s: &[f64],
    lam: &[f64],
    rd: &SVector<f64, N>,
    chol: &nalgebra::Cholesky<f64, nalgebra::Const<N>>,
    rc: impl Fn(usize) -> f64,
    ds: &mut [f64],
    dlam: &mut [f64],
) -> SVector<f64, N> {
    let mut r = -rd;
    for (i, c) in cons.iter().enumerate() {
        let a = SVector::<f64, N>::from_row_slice(&c.0);
        r += (rc(i) / s[i]) * a;
    }
    let dy = chol.solve(&r);
    for (i, c) in cons.iter().enumerate() {
        ds[i] = dot(&c.0, &dy);
        dlam[i] = (rc(i) - lam[i] * ds[i]) / s[i];
    }
    dy
}

/// `a . y`, summed in index order.
#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], y: &SVector<f64, N>) -> f64 {
    (0..N).map(|k| a[k] * y[k]).sum::<f64>()
}

/// `n += w a a^T` on the lower triangle and the diagonal only (the Cholesky factorisation
/// reads nothing else), each element as `(w a_j) a_k`: the same bits as the full outer
/// product `w * a * a^T` there, at 28 instead of 49 products for N = 7. Column by column
/// (nalgebra's storage order), so that each column's rows `k..N` are one contiguous run
/// the compiler vectorises.
#[inline(always)]
fn add_outer_lower<const N: usize>(n: &mut SMatrix<f64, N, N>, w: f64, a: &[f64; N]) {
    let wa: [f64; N] = std::array::from_fn(|j| w * a[j]);
    let data = n.as_mut_slice();
    for k in 0..N {
        let col = &mut data[k * N + k..(k + 1) * N];
        for (e, &waj) in col.iter_mut().zip(&wa[k..]) {
            *e += waj * a[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lower-triangle update equals nalgebra's full outer product there, bit for bit, and
    /// so does the Cholesky solve of the result.
    #[test]
    fn lower_outer_product_is_bit_identical() {
        let mut seed: u64 = 7;
        let mut next = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut full = SMatrix::<f64, 7, 7>::identity();
        let mut lower = full;
        for _ in 0..500 {
            let a: [f64; 7] = std::array::from_fn(|_| next());
            let w = (next() + 0.5) * 1e3;
            let v = SVector::<f64, 7>::from_row_slice(&a);
            full += w * v * v.transpose();
            add_outer_lower(&mut lower, w, &a);
        }
        for j in 0..7 {
            for k in 0..=j {
                assert_eq!(
                    full[(j, k)].to_bits(),
                    lower[(j, k)].to_bits(),
                    "({j}, {k})"
                );
            }
        }
        let b = SVector::<f64, 7>::from_fn(|i, _| i as f64 - 3.0);
        let x_full = full.cholesky().expect("positive definite").solve(&b);
        let x_lower = lower.cholesky().expect("positive definite").solve(&b);
        assert_eq!(x_full, x_lower);
    }

    const NV: usize = 6;
    const NY: usize = NV + 1;

    /// A separable QP with a known optimum: maximise `sum_k l_k y_k - q_k y_k^2 / 2` over
    /// the box `|y_k| <= 1`, the last unknown (q = 0, l = 1) capped at 0.5: `y_k =
    /// clamp(l_k / q_k, -1, 1)`, `y_m = 0.5`. The interior-point iterate approaches the
    /// optimum to ~sqrt(QP_TOL) on active bounds; 1e-6 tests it.
    #[test]
    fn solve_qp_finds_the_optimum_of_a_separable_qp() {
        let qk = [2.0, 1.0, 4.0, 0.5, 3.0, 1.0];
        let lk = [1.0, -3.0, 0.4, 2.0, -0.9, 0.0];
        let mut q = SMatrix::<f64, NY, NY>::zeros();
        let mut lin = SVector::<f64, NY>::zeros();
        for k in 0..NV {
            q[(k, k)] = qk[k];
            lin[k] = lk[k];
        }
        lin[NV] = 1.0;
        let mut qp = QpWork::default();
        for k in 0..NY {
            let mut a = [0.0; NY];
            a[k] = 1.0;
            qp.cons.push((a, 1.0));
            a[k] = -1.0;
            qp.cons.push((a, if k == NV { 0.5 } else { 1.0 }));
        }
        let y = solve_qp(&q, &lin, SVector::zeros(), &mut qp).expect("solves");
        for k in 0..NV {
            let want = (lk[k] / qk[k]).clamp(-1.0, 1.0);
            assert!((y[k] - want).abs() < 1e-6, "y[{k}] = {} vs {want}", y[k]);
        }
        assert!((y[NV] - 0.5).abs() < 1e-6, "m = {}", y[NV]);
        // Not strictly feasible at the start: refused.
        let mut y0 = SVector::<f64, NY>::zeros();
        y0[0] = 1.0;
        assert!(solve_qp(&q, &lin, y0, &mut qp).is_none());
    }

    /// A QP whose optimum leaves one direction to the small quadratic term alone (the
    /// transitions' shape: margins pinned by constraints, the rest by the smoothness
    /// weight): maximise `s (y0 + 1.0001 y1) - s 1e-3 (y0 - y1)^2 / 2` subject to
    /// `y0 + y1 <= 1` and `|y_k| <= 10`. On the line `y0 + y1 = 1` the optimum is
    /// `y0 = 0.475`, `y1 = 0.525` whatever the scale `s`. From `s = 1e2` on, the absolute
    /// dual residual cannot reach `QP_TOL` in rounding, the active multiplier's `lambda / s`
    /// grows until the normal matrix is no longer positive definite in floating point, and
    /// the solver must return its (feasible, converged) iterate instead of failing.
    #[test]
    fn solve_qp_survives_the_breakdown_of_degenerate_scaled_problems() {
        for scale in [1.0, 1e2, 1e4, 1e6, 1e8] {
            let mut q = SMatrix::<f64, 2, 2>::zeros();
            q[(0, 0)] = 1e-3 * scale;
            q[(1, 1)] = 1e-3 * scale;
            q[(0, 1)] = -1e-3 * scale;
            q[(1, 0)] = -1e-3 * scale;
            let lin = SVector::<f64, 2>::new(scale, 1.0001 * scale);
            let mut qp = QpWork::default();
            qp.cons.push(([-1.0, -1.0], 1.0));
            for k in 0..2 {
                let mut a = [0.0; 2];
                a[k] = 1.0;
                qp.cons.push((a, 10.0));
                a[k] = -1.0;
                qp.cons.push((a, 10.0));
            }
            let y = solve_qp(&q, &lin, SVector::zeros(), &mut qp)
                .unwrap_or_else(|| panic!("scale {scale:e}: no solution"));
            assert!(
                (y[0] - 0.475).abs() < 1e-8 && (y[1] - 0.525).abs() < 1e-8,
                "scale {scale:e}: y = {y:?}"
            );
        }
    }
}
