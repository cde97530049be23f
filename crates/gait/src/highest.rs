//! The highest hip a walk allows (for the paper's Fig. 9).

use walkspec_model::Biped;

use crate::{GaitError, WalkParams, plan};

/// [m] Bisection stops when the bracket is narrower than this: well below the hip-height
/// steps of the paper's sweeps (centimetres).
const HEIGHT_TOL: f64 = 1e-4;

/// [m] The margin [`highest_hip`] requires of the walk (under the walk's rule, every
/// sample): a walk planned to the very edge of its support cannot be walked.
pub const HIGHEST_HIP_MARGIN: f64 = 0.01;

/// Whether the walk with hip heights raised by `delta` [m] is planned with a margin of at
/// least [`HIGHEST_HIP_MARGIN`] and every knee bent by at least `min_knee_bend` [rad] at
/// every sample.
fn feasible(
    biped: &Biped,
    params: &WalkParams,
    delta: f64,
    min_knee_bend: f64,
) -> Result<(), String> {
    let mut p = params.clone();
    p.hip_height_min += delta;
    p.hip_height_max += delta;
    let pattern = plan(biped, &p).map_err(|e| e.to_string())?;
    let m = pattern.search().margin.overall;
    if m.is_nan() || m < HIGHEST_HIP_MARGIN {
        return Err(format!(
            "the best margin is {m:.5} m, less than {HIGHEST_HIP_MARGIN} m"
        ));
    }
    let (t0, t1) = (0.0, pattern.duration());
    let n = ((t1 - t0) * p.sample_rate).floor() as usize;
    for i in 0..=n {
        let t = i as f64 / p.sample_rate;
        let s = pattern.eval(t);
        let knee = s.q[4].min(s.q[7]);
        if knee < min_knee_bend {
            return Err(format!(
                "at t = {t:.4} s a knee is bent {knee:.5} rad, less than min_knee_bend = {min_knee_bend} rad"
            ));
        }
    }
    Ok(())
}

/// The same walk with the highest hip the legs reach: `H_hmin` and `H_hmax` raised together
/// (their difference kept) by bisection, while every knee stays bent at least
/// `min_knee_bend` [rad] at every sample and the planned margin (under the walk's rule, start
/// and stop included) stays at least [`HIGHEST_HIP_MARGIN`].
///
/// If `params` itself fails these conditions, the hip is first lowered in 1 cm steps until
/// they hold (down to `H_hmin` = `l_an` + 0.1 m). Feasibility is assumed monotone in the
/// height (a higher hip stretches the legs more). Result to within 1e-4 m.
///
/// Errors: `min_knee_bend` not finite or outside `[0, 1]` rad; no height works.
pub fn highest_hip(
    biped: &Biped,
    params: &WalkParams,
    min_knee_bend: f64,
) -> Result<WalkParams, GaitError> {
    if !(min_knee_bend.is_finite() && (0.0..=1.0).contains(&min_knee_bend)) {
        return Err(GaitError::invalid(
            "min_knee_bend",
            min_knee_bend,
            "finite and in [0, 1] rad",
        ));
    }
    params.validate_fields(biped)?;
    let floor = biped.foot.ankle_height + 0.1;
    let mut lo = 0.0;
    let mut why = feasible(biped, params, lo, min_knee_bend).err();
    while let Some(w) = &why {
        lo -= 0.01;
        if params.hip_height_min + lo < floor {
            return Err(GaitError::NoHipHeight {
                reason: format!(
                    "no hip height down to H_hmin = {floor:.3} m works; at H_hmin = {:.4} m: {w}",
                    params.hip_height_min + lo + 0.01
                ),
            });
        }
        why = feasible(biped, params, lo, min_knee_bend).err();
    }
    let mut hi = biped.standing_hip_height() - params.hip_height_max;
    if feasible(biped, params, hi, min_knee_bend).is_ok() {
        lo = hi;
    }
    while hi - lo > HEIGHT_TOL {
        let mid = 0.5 * (lo + hi);
        if feasible(biped, params, mid, min_knee_bend).is_ok() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut p = params.clone();
    p.hip_height_min += lo;
    p.hip_height_max += lo;
    Ok(p)
}
