//! A sweep point's outcome as a CSV row: the walk's paper parameters read by name, the
//! measured peaks, and where each peak sits (leg, time, phase).

use anyhow::bail;
use walkspec_gait::{Phase, WalkParams};
use walkspec_pipeline::{HipMode, PointOutcome};

use crate::rows::{Detail, JOINTS, Measured, PARAMS, Row, short};

/// The five paper parameters of a walk, read by their serialized (paper) names so this
/// stays right whatever the Rust field names are.
pub(super) fn walk_params(walk: &WalkParams) -> anyhow::Result<[f64; 5]> {
    let text = ron::to_string(walk)?;
    let value: ron::Value = ron::from_str(&text)?;
    let ron::Value::Map(map) = value else {
        bail!("a walk does not serialize to a RON map");
    };
    let mut out = [f64::NAN; 5];
    for (k, v) in map.iter() {
        if let (ron::Value::String(name), ron::Value::Number(n)) = (k, v)
            && let Some(i) = PARAMS.iter().position(|p| p == name)
        {
            out[i] = n.into_f64();
        }
    }
    if let Some(i) = out.iter().position(|x| x.is_nan()) {
        bail!("the walk has no field `{}`", PARAMS[i]);
    }
    Ok(out)
}

fn hip_name(mode: HipMode) -> &'static str {
    match mode {
        HipMode::Fixed => "fixed",
        HipMode::Highest { .. } => "highest",
    }
}

/// A sweep outcome as a row (the hip heights are the ones actually used).
pub(super) fn to_row(outcome: &PointOutcome) -> anyhow::Result<Row> {
    let p = &outcome.point;
    let mut params = walk_params(&p.walk)?;
    let outcome = match &outcome.result {
        Ok(s) => {
            params[1] = s.hip_height.0;
            params[2] = s.hip_height.1;
            let mut peaks = [[0.0; 3]; 3];
            for (j, k) in s.steady.iter().enumerate() {
                peaks[0][j] = k.peak_torque;
                peaks[1][j] = k.peak_speed;
                peaks[2][j] = k.peak_power;
            }
            Ok(Measured {
                x_sd: s.x_sd,
                x_ed: s.x_ed,
                margin: s.margin_steady,
                peaks,
                detail: Some(Detail {
                    sites: s.peak_sites,
                    walked: walkspec_pipeline::walked_values(&s.base_deviation, &s.tracking),
                }),
            })
        }
        Err(reason) => {
            if matches!(p.hip, HipMode::Highest { .. }) {
                // The hip height was never decided.
                params[1] = f64::NAN;
                params[2] = f64::NAN;
            }
            Err(reason.clone())
        }
    };
    Ok(Row {
        series: p.series.clone(),
        hip: hip_name(p.hip).to_string(),
        point: p.point,
        swept: p.overrides.clone(),
        params,
        outcome,
    })
}

/// Which legs the plan has on the ground in `phase`.
fn phase_text(phase: Phase) -> &'static str {
    match phase {
        Phase::Stand => "standing",
        Phase::Double => "double support",
        Phase::SingleRight => "single support on the right foot",
        Phase::SingleLeft => "single support on the left foot",
    }
}

/// Where the peak of `quantity` at `joint` sits (from the point's [`Detail`]): which leg,
/// when, in which phase, whether that leg stands or swings, and the simulated ground force
/// on each foot then (a swing foot touching the ground shows).
pub(super) fn locate_peak(row: &Row, quantity: usize, joint: usize) -> Option<String> {
    let site = row.outcome.as_ref().ok()?.detail.as_ref()?.sites[quantity][joint];
    let side = if site.joint.index() < 3 {
        "right"
    } else {
        "left"
    };
    let role = match (site.phase, side) {
        (Phase::SingleRight, "right") | (Phase::SingleLeft, "left") => "its stance leg",
        (Phase::SingleRight, _) | (Phase::SingleLeft, _) => "its swing leg",
        (Phase::Double, _) => "both feet down",
        (Phase::Stand, _) => "standing",
    };
    Some(format!(
        "{side} {} at t = {} s, {:.0} % into its step, {}, {role}, above 90 % for {:.0} ms; \
         signed value {}; simulated ground force on the feet R {:.0} N, L {:.0} N",
        JOINTS[joint],
        short(site.time),
        100.0 * site.into_step,
        phase_text(site.phase),
        1e3 * site.duration,
        short(site.signed),
        site.feet_force[0],
        site.feet_force[1]
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walk_params_read_by_paper_name() {
        let w = WalkParams::huang1999();
        let p = walk_params(&w).unwrap();
        assert_eq!(p[0], w.apex_height);
        assert_eq!(p[1], w.hip_height_max);
        assert_eq!(p[2], w.hip_height_min);
        assert_eq!(p[3], w.lift_off_slope);
        assert_eq!(p[4], w.landing_slope);
    }
}
