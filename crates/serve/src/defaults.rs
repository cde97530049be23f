//! `GET /api/defaults`: the bundled walk, a slider range for every numeric walk parameter
//! (`WalkParams::PARAMETERS`), and the motors' names.
//!
//! Each range lies within what `WalkParams::validate` (crates/gait/src/params.rs) accepts
//! for the server's robot, narrowed to what is sensible on a slider; `rule` quotes the
//! validation rule it comes from. Relations between fields (`T_d < T_o < T_c`,
//! `H_hmin <= H_hmax`, `L_ao < 2 D_s`) cannot be a fixed range: a value inside its range may
//! still be rejected with the relation's message.

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::{Map, Value};
use walkspec_gait::WalkParams;
use walkspec_model::Biped;

use crate::config::Shared;
use crate::request::default_walk_json;

/// One slider: `[min, max]` in the field's unit, with `step`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Range {
    pub(crate) min: f64,
    pub(crate) max: f64,
    pub(crate) step: f64,
    /// The validation rule the range comes from, in words.
    pub(crate) rule: String,
}

/// The answer of `/api/defaults`.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Defaults {
    walk: Map<String, Value>,
    ranges: BTreeMap<&'static str, Range>,
    motors: Vec<String>,
}

fn range(min: f64, max: f64, step: f64, rule: impl Into<String>) -> Range {
    Range {
        min,
        max,
        step,
        rule: rule.into(),
    }
}

/// The slider range of the numeric walk parameter `name` for `robot`.
pub(crate) fn range_of(name: &str, robot: &Biped) -> Option<Range> {
    let l_an = robot.foot.ankle_height;
    let top = robot.standing_hip_height();
    Some(match name {
        "steps" => range(4.0, 20.0, 1.0, "integer in [4, 1000]; slider to 20"),
        "D_s" => range(0.05, 1.0, 0.01, "(0, 2] m; slider to 1 m"),
        "T_c" => range(0.3, 2.0, 0.01, "(0, 10] s; slider 0.3 to 2 s"),
        "T_d" => range(0.02, 0.8, 0.01, "(0, T_c) s"),
        "T_o" => range(0.05, 1.9, 0.001, "T_d < T_o < T_c"),
        "L_ao" => range(0.02, 1.5, 0.01, "(0, 2 D_s) m"),
        "H_ao" => range(
            round_up(l_an + 0.005, 0.005),
            round_up(l_an + 0.3, 0.005),
            0.005,
            format!("(l_an = {l_an}, 2] m; slider to l_an + 0.3 m"),
        ),
        "q_b" => range(0.0, 1.2, 0.01, "[0, pi/2) rad; slider to 1.2 rad"),
        "q_f" => range(0.0, 1.2, 0.01, "[0, pi/2) rad; slider to 1.2 rad"),
        "H_hmin" => range(
            round_up(0.6 * top, 0.005),
            top,
            0.005,
            format!(
                "(0, H_hmax] m, H_hmax <= l_an + l_th + l_sh = {top} m; slider from 0.6 of that"
            ),
        ),
        "H_hmax" => range(
            round_up(0.6 * top, 0.005),
            top,
            0.005,
            format!("[H_hmin, l_an + l_th + l_sh = {top}] m"),
        ),
        "sample_rate" => range(50.0, 1000.0, 10.0, "[10, 100000] Hz; slider 50 to 1000 Hz"),
        "stand" => range(0.0, 2.0, 0.05, "[0, 100] s; slider to 2 s"),
        "T_f" => range(0.01, 0.79, 0.01, "(0, T_d) s: heel_toe Sequential(T_f)"),
        "trunk_pitch" => range(-0.5, 0.5, 0.01, "[-0.5, 0.5] rad, forward positive"),
        "trunk_sway" => range(
            -0.2,
            0.2,
            0.01,
            "[-0.2, 0.2] rad, |trunk_pitch| + |trunk_sway| <= 0.5",
        ),
        _ => return None,
    })
}

/// `x` rounded up to a multiple of `step` (slider ends on the step grid).
fn round_up(x: f64, step: f64) -> f64 {
    let k = (x / step - 1e-9).ceil();
    (k * step * 1e9).round() / 1e9
}

/// The answer of `/api/defaults` for the server's robot and motors.
pub(crate) fn defaults(shared: &Shared) -> Defaults {
    let ranges = WalkParams::PARAMETERS
        .iter()
        .filter_map(|&name| range_of(name, &shared.robot).map(|r| (name, r)))
        .collect();
    Defaults {
        walk: default_walk_json(),
        ranges,
        motors: shared.motors.iter().map(|m| m.name.clone()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every parameter has a range, on its step grid, holding the bundled walk's value.
    #[test]
    fn every_parameter_has_a_range_holding_the_default() {
        let robot = Biped::huang1999();
        let walk = WalkParams::huang1999();
        for name in WalkParams::PARAMETERS {
            let r = range_of(name, &robot).unwrap_or_else(|| panic!("{name}"));
            let v = walk.get(name).unwrap();
            assert!(r.min < r.max && r.step > 0.0, "{name}: {r:?}");
            assert!(r.min <= v && v <= r.max, "{name} = {v} outside {r:?}");
        }
    }
}
