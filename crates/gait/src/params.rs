//! Walking parameters (the paper's symbols), their RON form and their validation.

use serde::{Deserialize, Serialize};
use walkspec_model::{Biped, Terrain};
use walkspec_zmp::SupportRule;

use crate::GaitError;

/// Settings of the `(x_sd, x_ed)` search for the largest stability margin.
///
/// Written in RON as `search: (x_sd: (min, max), x_ed: (min, max), grid: n, refine: k, tolerance: t)`;
/// every field may be omitted (defaults below).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSettings {
    /// [m] Range `(min, max)` searched for x_sd, the distance from the hip back to the stance
    /// ankle at the start of single support. Must satisfy `0 < min < max < D_s`.
    /// Default `(0.02, 0.30)`: the paper's range is `(0, D_s)`, but for D_s = 0.5 m hip
    /// positions beyond ~0.3 m from the stance ankle are out of the legs' reach.
    pub x_sd: (f64, f64),
    /// [m] Range `(min, max)` searched for x_ed, the distance from the stance ankle forward
    /// to the hip at the end of single support. Same rules and default as `x_sd`.
    pub x_ed: (f64, f64),
    /// [-] Points per axis of the coarse grid, in `[2, 101]`. Default 7.
    pub grid: usize,
    /// [-] Maximum number of refinement iterations (compass search around the best grid
    /// point, 8 neighbours, step halved when no neighbour improves), in `[0, 1000]`. Default 40.
    pub refine: usize,
    /// [m] The refinement stops when its step is below this, in `(0, 0.1]`. Default 1e-4 m.
    pub tolerance: f64,
    /// The support rule whose margin is maximised: `PivotAware` (default: only the points
    /// that touch support the robot, what the simulated contact really has) or `SoleHull`
    /// (the paper's classic criterion). Both margins are reported whatever the choice.
    pub rule: SupportRule,
    /// [m] Range `(min, max)` of the start's and the stop's standing hip x (measured from the
    /// rear ankle: the right ankle's standing place for the start, the final rear ankle for
    /// the stop); their four inner ramp knots range over `(-D_s / 2, 3 D_s / 2)` from the
    /// same ankle. Must satisfy `0 < min < max < D_s`. `None` (the default):
    /// `(0.05 D_s, 0.95 D_s)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transition: Option<(f64, f64)>,
    /// [rad] Every knee must stay bent at least this much at every sample, in `[0, 1]`
    /// (default 0.1): a stretched leg is the singularity of the leg's inverse kinematics
    /// (joint speeds and accelerations grow as `1 / sin(knee / 2)`), so candidates that come
    /// near it are infeasible.
    pub min_knee_bend: f64,
    /// [m] The start and the stop may stand up to this much below `H_hmin` (their standing
    /// height is one of the transition's searched parameters, in `[H_hmin - crouch,
    /// H_hmin]`), in `[0, 0.3)` and below `H_hmin - l_an` (default 0.1 m): standing lower
    /// widens the band of hip x both legs reach, which the run-up to walking speed needs
    /// when the hip is high. Each centimetre of crouch costs 0.5 mm of the transition's
    /// objective, so it is used only where it buys margin.
    pub crouch: f64,
    /// [m] Margin the start and the stop aim for (capped by the steady steps' margin), in
    /// `[0, 0.2]` (default 0.03). Up to it their search maximises the margin; beyond it the
    /// gentlest motion (least squared hip and joint accelerations) and the least crouch win:
    /// larger transition margins ask for deep crouches and a hip far over one foot, which
    /// only inflate the start's and stop's torques.
    pub transition_margin: f64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            x_sd: (0.02, 0.30),
            x_ed: (0.02, 0.30),
            grid: 7,
            refine: 40,
            tolerance: 1e-4,
            rule: SupportRule::PivotAware,
            transition: None,
            min_knee_bend: 0.1,
            crouch: 0.1,
            transition_margin: 0.03,
        }
    }
}

impl SearchSettings {
    /// [m] The search range of the start and stop knots for step length `ds` [m]: the
    /// `transition` field, or `(0.05 ds, 0.95 ds)` when it is `None`.
    pub fn transition_range(&self, ds: f64) -> (f64, f64) {
        self.transition.unwrap_or((0.05 * ds, 0.95 * ds))
    }
}

/// How the feet share the double support's pivots (eq. 1's slopes reached at the phase ends).
///
/// Written in RON as `heel_toe: Some(Sequential(T_f: 0.1))` or `heel_toe: Some(Simultaneous)`
/// (the field is optional: omitted, `Sequential` with `T_f = T_d / 2`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum HeelToe {
    /// The paper's timing: over the whole double support `[kT_c, kT_c + T_d]` the rear foot
    /// rotates about its toe and the front foot about its heel. The only points that touch
    /// are then the rear toe and the front heel, and a continuous ZMP must sit exactly on the
    /// stance toe at every single-to-double switch (see `docs/method/gait.md`).
    Simultaneous,
    /// Heel-toe in sequence, as in human gait: the landing foot rotates about its heel for
    /// `T_f` after heel strike and is then flat; only then does the rear heel lift, and the
    /// rear foot rotates about its toe until lift-off at `T_d`. The support is
    /// `[rear heel, front heel]` and then `[rear toe, front toe]`, each holding a flat foot.
    Sequential {
        /// [s] T_f: time from heel strike to the landing foot flat (= the rear heel's lift),
        /// in `(0, T_d)`.
        #[serde(rename = "T_f")]
        flat_time: f64,
    },
}

impl HeelToe {
    /// The sequential timing with `T_f = T_d / 2`, the default when a walk file omits
    /// `heel_toe`.
    pub fn default_for(double_support: f64) -> HeelToe {
        HeelToe::Sequential {
            flat_time: 0.5 * double_support,
        }
    }

    /// [s] `(toe pivot start, heel pivot end)` in a swing's local time from its step's start
    /// `kT_c`: `(0, T_c + T_d)` for the paper's timing, `(T_f, T_c + T_f)` in sequence.
    pub fn pivot_times(&self, step_period: f64, double_support: f64) -> (f64, f64) {
        match *self {
            HeelToe::Simultaneous => (0.0, step_period + double_support),
            HeelToe::Sequential { flat_time } => (flat_time, step_period + flat_time),
        }
    }
}

fn default_sample_rate() -> f64 {
    200.0
}

fn default_stand() -> f64 {
    0.5
}

/// Walking parameters of Huang et al. 1999, section 2, in SI units.
///
/// Field names in files (RON) and CSV headers are the paper's symbols (`D_s`, `T_c`, ...);
/// the Rust names say what they mean. Every value is checked by [`WalkParams::validate`].
///
/// The walk: the robot stands still with its feet `D_s` apart (right foot behind, ankle at
/// x = 0; left foot ahead at x = D_s), shifts its hip, takes `steps` steps of length `D_s`
/// (each foot in turn, the right first, each swing covering `2 D_s` except the first of
/// each foot which also covers `2 D_s` from its starting place: the right foot goes
/// 0 -> 2 D_s, the left D_s -> 3 D_s, ...), and stops with its feet again `D_s` apart.
/// See `docs/method/gait.md`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkParams {
    /// [-] Number of steps (foot swings), in `[4, 1000]`. At least 4 so that the steady
    /// window (steps 1 to N-2, a whole number of two-step cycles) holds one full cycle.
    pub steps: usize,
    /// [m] D_s: step length (distance between the feet in double support), in `(0, 2]`.
    #[serde(rename = "D_s")]
    pub step_length: f64,
    /// [s] T_c: step period (one step, from one heel strike to the next), in `(0, 10]`.
    #[serde(rename = "T_c")]
    pub step_period: f64,
    /// [s] T_d: double-support time, in `(0, T_c)`.
    #[serde(rename = "T_d")]
    pub double_support: f64,
    /// [s] T_o: time of the swing foot's highest point, from the step's start, in `(T_d, T_c)`.
    #[serde(rename = "T_o")]
    pub apex_time: f64,
    /// [m] L_ao: forward distance of the swing ankle's highest point from where the swing
    /// started (`k D_s`), in `(0, 2 D_s)`.
    #[serde(rename = "L_ao")]
    pub apex_forward: f64,
    /// [m] H_ao: ankle height at the swing foot's highest point, in `(l_an, 2]`; the sole
    /// clears the ground by about `H_ao - l_an`.
    #[serde(rename = "H_ao")]
    pub apex_height: f64,
    /// [rad] q_b: foot slope at lift-off (a positive magnitude; the foot pitch is `+q_b`,
    /// toe down), in `[0, pi/2)`.
    #[serde(rename = "q_b")]
    pub lift_off_slope: f64,
    /// [rad] q_f: foot slope at landing (a positive magnitude; the foot pitch is `-q_f`,
    /// toe up), in `[0, pi/2)`.
    #[serde(rename = "q_f")]
    pub landing_slope: f64,
    /// [m] H_hmin: hip height at the middle of double support, in `(0, H_hmax]`.
    #[serde(rename = "H_hmin")]
    pub hip_height_min: f64,
    /// [m] H_hmax: hip height at the middle of single support, in `[H_hmin, l_an + l_th + l_sh]`.
    #[serde(rename = "H_hmax")]
    pub hip_height_max: f64,
    /// [rad] Ground slopes `(q_s(k), q_e(k))` under the foot at the start and the end of
    /// swing k (eq. 1), as the foot's pitch flat on the ground (positive toe-down: minus the
    /// terrain's grade). Empty (the default): taken from `terrain`. A non-empty list must
    /// have one entry per step, each `(0.0, 0.0)` on level ground, or equal to the
    /// terrain's under places k and k + 2 (a check of the terrain).
    #[serde(default)]
    pub ground_slopes: Vec<(f64, f64)>,
    /// Heel-toe timing in double support. `None` (the default when omitted):
    /// `Sequential` with `T_f = T_d / 2` (see [`WalkParams::heel_toe`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heel_toe: Option<HeelToe>,
    /// The `(x_sd, x_ed)` search settings.
    #[serde(default)]
    pub search: SearchSettings,
    /// [Hz] Rate at which the ZMP is evaluated in the search and trajectories are sampled,
    /// in `[10, 100000]`. Default 200 Hz.
    #[serde(default = "default_sample_rate")]
    pub sample_rate: f64,
    /// [s] Standing time before and after the walk (the pattern holds the standing pose at
    /// rest; a simulation settles on the ground during it), in `[0, 100]`. Default 0.5 s.
    #[serde(default = "default_stand")]
    pub stand: f64,
    /// [rad] Constant trunk pitch (positive: leaning forward, the sign convention of the
    /// joint angles), in `[-0.5, 0.5]`; default 0 (upright, omitted from files when 0). The
    /// hip joint angles are relative to the inclined trunk; leaning moves the trunk's centre
    /// of mass and with it the ZMP, which the hip search compensates.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub trunk_pitch: f64,
    /// [rad] Amplitude of a per-step trunk oscillation about `trunk_pitch`:
    /// `trunk_sway sin(2 pi (t - t0) / T_c)` (`t0` the first step's start; negative: the
    /// opposite phase), faded in and out with the hip's start and stop so the trunk is at
    /// rest while standing; in `[-0.2, 0.2]` with `|trunk_pitch| + |trunk_sway| <= 0.5`;
    /// default 0 (omitted from files when 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub trunk_sway: f64,
    // --- Terrain (slopes and stairs) ---
    /// The ground under the walk: piecewise planes along x (`walkspec_model::Terrain`, RON
    /// `[(from: x, height: z, slope: a), ...]`: level at z = 0 before the first piece; each
    /// piece from its `from` [m] with height `height` [m] there and slope `slope` [rad], a
    /// grade positive rising forward; a change of height at a `from` is a vertical riser).
    /// Empty (the default, not written): level ground, the paper's walk. On terrain each
    /// foot place `j D_s` is the foot flat on the plane under it, the hip heights are above
    /// the local ground and `H_ao` above the highest ground under each swing
    /// (`docs/method/terrain.md`).
    #[serde(default, skip_serializing_if = "Terrain::is_level")]
    pub terrain: Terrain,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The f64 fields of [`WalkParams`] by their walk-file names: one list for `get` and `set`.
macro_rules! float_fields {
    ($($symbol:literal => $field:ident),* $(,)?) => {
        impl WalkParams {
            fn float_field(&self, name: &str) -> Option<f64> {
                match name {
                    $($symbol => Some(self.$field),)*
                    _ => None,
                }
            }

            fn float_field_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $($symbol => Some(&mut self.$field),)*
                    _ => None,
                }
            }
        }
    };
}

float_fields! {
    "D_s" => step_length,
    "T_c" => step_period,
    "T_d" => double_support,
    "T_o" => apex_time,
    "L_ao" => apex_forward,
    "H_ao" => apex_height,
    "q_b" => lift_off_slope,
    "q_f" => landing_slope,
    "H_hmin" => hip_height_min,
    "H_hmax" => hip_height_max,
    "sample_rate" => sample_rate,
    "stand" => stand,
    "trunk_pitch" => trunk_pitch,
    "trunk_sway" => trunk_sway,
}

impl WalkParams {
    /// The project's walk for the paper's figures (2.0 km/h: D_s = 0.5 m, T_c = 0.9 s), equal
    /// to `fixtures/walks/huang1999.ron` (a test checks it). The paper does not print the
    /// other values; the fixture explains each choice.
    pub fn huang1999() -> WalkParams {
        WalkParams {
            steps: 4,
            step_length: 0.5,
            step_period: 0.9,
            double_support: 0.24,
            apex_time: 0.636,
            apex_forward: 0.5,
            apex_height: 0.15,
            lift_off_slope: 0.35,
            landing_slope: 0.35,
            hip_height_min: 0.74,
            hip_height_max: 0.78,
            ground_slopes: Vec::new(),
            heel_toe: None,
            search: SearchSettings::default(),
            sample_rate: 200.0,
            stand: 0.5,
            trunk_pitch: 0.0,
            trunk_sway: 0.0,
            terrain: Terrain::default(),
        }
    }

    /// The walk-file names of the numeric fields that [`WalkParams::get`] and
    /// [`WalkParams::set`] take (sweeps and explorations vary these), sorted.
    /// `T_f` is the sequential heel-toe split (`heel_toe: Some(Sequential(T_f: ..))`).
    pub const PARAMETERS: [&'static str; 16] = [
        "D_s",
        "H_ao",
        "H_hmax",
        "H_hmin",
        "L_ao",
        "T_c",
        "T_d",
        "T_f",
        "T_o",
        "q_b",
        "q_f",
        "sample_rate",
        "stand",
        "steps",
        "trunk_pitch",
        "trunk_sway",
    ];

    /// The value of the numeric field named `name` as in the walk file (`D_s`, `H_ao`,
    /// `steps`, ...; see [`WalkParams::PARAMETERS`]), in its unit; `None` for another name.
    /// `T_f` [s] is the effective sequential split ([`WalkParams::heel_toe`]: `T_d / 2`
    /// when `heel_toe` is omitted); `None` for the simultaneous timing, which has none.
    pub fn get(&self, name: &str) -> Option<f64> {
        match name {
            "steps" => Some(self.steps as f64),
            "T_f" => match self.heel_toe() {
                HeelToe::Sequential { flat_time } => Some(flat_time),
                HeelToe::Simultaneous => None,
            },
            _ => self.float_field(name),
        }
    }

    /// Sets the numeric field named `name` as in the walk file to `value` (in the field's
    /// unit). Errors: [`GaitError::UnknownParameter`] for a name not in
    /// [`WalkParams::PARAMETERS`] (the message lists them), [`GaitError::InvalidField`] for a
    /// non-finite value or, for `steps`, a value that is not a non-negative integer. Does not
    /// validate the walk: call [`WalkParams::validate`] once all fields are set.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), GaitError> {
        if !Self::PARAMETERS.contains(&name) {
            return Err(GaitError::UnknownParameter {
                name: name.to_string(),
                allowed: Self::PARAMETERS.join(", "),
            });
        }
        if !value.is_finite() {
            return Err(GaitError::invalid(name, value, "finite"));
        }
        if name == "steps" {
            // Exact: an integral f64 below 2^53 converts to usize without loss.
            if value.fract() != 0.0 || !(0.0..=9.0e15).contains(&value) {
                return Err(GaitError::invalid(name, value, "a non-negative integer"));
            }
            self.steps = value as usize;
        } else if name == "T_f" {
            self.heel_toe = Some(HeelToe::Sequential { flat_time: value });
        } else if let Some(field) = self.float_field_mut(name) {
            *field = value;
        }
        Ok(())
    }

    /// The heel-toe timing in effect: the `heel_toe` field, or `Sequential` with
    /// `T_f = T_d / 2` when it is `None`.
    pub fn heel_toe(&self) -> HeelToe {
        self.heel_toe
            .unwrap_or_else(|| HeelToe::default_for(self.double_support))
    }

    /// The paper's own reading of the walk: simultaneous pivots over the whole double
    /// support, searched for the sole-hull margin (the classic criterion). Everything
    /// else is unchanged.
    pub fn paper_timing(&self) -> WalkParams {
        let mut p = self.clone();
        p.heel_toe = Some(HeelToe::Simultaneous);
        p.search.rule = SupportRule::SoleHull;
        p
    }

    /// Parses a RON document (unknown fields are errors, with line and column). Does not
    /// validate: call [`WalkParams::validate`] with the robot.
    pub fn from_ron_str(text: &str) -> Result<WalkParams, GaitError> {
        ron::from_str(text).map_err(|e| GaitError::Parse {
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
    }

    /// Serializes to pretty RON (the inverse of [`WalkParams::from_ron_str`]).
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("walk parameters of plain numbers always serialize")
    }

    /// Checks every field and the relations between them, then that the legs of `biped`
    /// can reach the hip height at every sampled time (whatever the hip x).
    ///
    /// The error names the field (as written in files), its value and the allowed range,
    /// or the relation broken, or the time and the hip-ankle distance against the leg length.
    pub fn validate(&self, biped: &Biped) -> Result<(), GaitError> {
        self.validate_fields(biped)?;
        crate::feasible::check_reach(biped, self)
    }

    /// Field and relation checks only (no trajectories).
    pub(crate) fn validate_fields(&self, biped: &Biped) -> Result<(), GaitError> {
        let p = self;
        if !(4..=1000).contains(&p.steps) {
            return Err(GaitError::invalid(
                "steps",
                p.steps as f64,
                "an integer in [4, 1000] (4 = start step, one steady two-step cycle, stop step)",
            ));
        }
        in_range("D_s", p.step_length, 0.0, false, 2.0, true, "m")?;
        in_range("T_c", p.step_period, 0.0, false, 10.0, true, "s")?;
        in_range(
            "T_d",
            p.double_support,
            0.0,
            false,
            p.step_period,
            false,
            "s (T_c)",
        )?;
        finite("T_o", p.apex_time)?;
        if !(p.double_support < p.apex_time && p.apex_time < p.step_period) {
            return Err(GaitError::Relation {
                fields: "T_d, T_o, T_c".into(),
                relation: "T_d < T_o < T_c".into(),
                detail: format!(
                    "T_d = {} s, T_o = {} s, T_c = {} s",
                    p.double_support, p.apex_time, p.step_period
                ),
            });
        }
        if let Some(HeelToe::Sequential { flat_time }) = p.heel_toe {
            in_range(
                "heel_toe.T_f",
                flat_time,
                0.0,
                false,
                p.double_support,
                false,
                "s (T_d)",
            )?;
        }
        in_range(
            "L_ao",
            p.apex_forward,
            0.0,
            false,
            2.0 * p.step_length,
            false,
            "m (2 D_s)",
        )?;
        in_range(
            "H_ao",
            p.apex_height,
            biped.foot.ankle_height,
            false,
            2.0,
            true,
            "m (the lower end is l_an: the sole must clear the ground)",
        )?;
        let half_pi = std::f64::consts::FRAC_PI_2;
        in_range("q_b", p.lift_off_slope, 0.0, true, half_pi, false, "rad")?;
        in_range("q_f", p.landing_slope, 0.0, true, half_pi, false, "rad")?;
        in_range("H_hmin", p.hip_height_min, 0.0, false, 10.0, true, "m")?;
        finite("H_hmax", p.hip_height_max)?;
        if p.hip_height_min > p.hip_height_max {
            return Err(GaitError::Relation {
                fields: "H_hmin, H_hmax".into(),
                relation: "H_hmin <= H_hmax".into(),
                detail: format!(
                    "H_hmin = {} m, H_hmax = {} m",
                    p.hip_height_min, p.hip_height_max
                ),
            });
        }
        let top = biped.standing_hip_height();
        in_range(
            "H_hmax",
            p.hip_height_max,
            p.hip_height_min,
            true,
            top,
            true,
            "m (H_hmin, l_an + l_th + l_sh: legs straight)",
        )?;
        if !p.ground_slopes.is_empty() && p.ground_slopes.len() != p.steps {
            return Err(GaitError::Relation {
                fields: "ground_slopes, steps".into(),
                relation: "ground_slopes is empty or has one entry per step".into(),
                detail: format!("{} entries for steps = {}", p.ground_slopes.len(), p.steps),
            });
        }
        if !p.terrain.is_level() {
            crate::terrain::validate(biped, p)?;
        }
        for (k, &(qs, qe)) in p.ground_slopes.iter().enumerate() {
            for (which, v) in [(0, qs), (1, qe)] {
                if v != 0.0 && p.terrain.is_level() {
                    return Err(GaitError::invalid(
                        format!("ground_slopes[{k}].{which}"),
                        v,
                        "0 rad on level ground (slopes come with a `terrain`)",
                    ));
                }
            }
        }
        let s = &p.search;
        for (name, (lo, hi)) in [("x_sd", s.x_sd), ("x_ed", s.x_ed)] {
            let allowed = format!("m in (0, D_s = {})", p.step_length);
            in_range(
                &format!("search.{name}.0"),
                lo,
                0.0,
                false,
                p.step_length,
                false,
                &allowed,
            )?;
            in_range(
                &format!("search.{name}.1"),
                hi,
                0.0,
                false,
                p.step_length,
                false,
                &allowed,
            )?;
            if lo >= hi {
                return Err(GaitError::Relation {
                    fields: format!("search.{name}"),
                    relation: "min < max".into(),
                    detail: format!("search.{name} = ({lo}, {hi}) m"),
                });
            }
        }
        if let Some((lo, hi)) = s.transition {
            let allowed = format!("m in (0, D_s = {})", p.step_length);
            in_range(
                "search.transition.0",
                lo,
                0.0,
                false,
                p.step_length,
                false,
                &allowed,
            )?;
            in_range(
                "search.transition.1",
                hi,
                0.0,
                false,
                p.step_length,
                false,
                &allowed,
            )?;
            if lo >= hi {
                return Err(GaitError::Relation {
                    fields: "search.transition".into(),
                    relation: "min < max".into(),
                    detail: format!("search.transition = ({lo}, {hi}) m"),
                });
            }
        }
        if !(2..=101).contains(&s.grid) {
            return Err(GaitError::invalid(
                "search.grid",
                s.grid as f64,
                "an integer in [2, 101]",
            ));
        }
        if s.refine > 1000 {
            return Err(GaitError::invalid(
                "search.refine",
                s.refine as f64,
                "an integer in [0, 1000]",
            ));
        }
        in_range("search.tolerance", s.tolerance, 0.0, false, 0.1, true, "m")?;
        in_range(
            "search.min_knee_bend",
            s.min_knee_bend,
            0.0,
            true,
            1.0,
            true,
            "rad",
        )?;
        let lan = biped.foot.ankle_height;
        in_range(
            "search.crouch",
            s.crouch,
            0.0,
            true,
            0.3_f64.min(p.hip_height_min - lan),
            false,
            "m (the upper end is the smaller of 0.3 m and H_hmin - l_an)",
        )?;
        in_range(
            "search.transition_margin",
            s.transition_margin,
            0.0,
            true,
            0.2,
            true,
            "m",
        )?;
        in_range("sample_rate", p.sample_rate, 10.0, true, 1e5, true, "Hz")?;
        in_range("stand", p.stand, 0.0, true, 100.0, true, "s")?;
        in_range("trunk_pitch", p.trunk_pitch, -0.5, true, 0.5, true, "rad")?;
        in_range("trunk_sway", p.trunk_sway, -0.2, true, 0.2, true, "rad")?;
        if p.trunk_pitch.abs() + p.trunk_sway.abs() > 0.5 {
            return Err(GaitError::Relation {
                fields: "trunk_pitch, trunk_sway".into(),
                relation: "|trunk_pitch| + |trunk_sway| <= 0.5 rad".into(),
                detail: format!(
                    "trunk_pitch = {} rad, trunk_sway = {} rad",
                    p.trunk_pitch, p.trunk_sway
                ),
            });
        }
        Ok(())
    }
}

fn finite(field: &str, value: f64) -> Result<(), GaitError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GaitError::invalid(field, value, "a finite number"))
    }
}

/// Checks `lo <(=) value <(=) hi`, naming the field and the range.
fn in_range(
    field: &str,
    value: f64,
    lo: f64,
    lo_closed: bool,
    hi: f64,
    hi_closed: bool,
    unit: &str,
) -> Result<(), GaitError> {
    let above = if lo_closed { value >= lo } else { value > lo };
    let below = if hi_closed { value <= hi } else { value < hi };
    if value.is_finite() && above && below {
        Ok(())
    } else {
        let (l, r) = (
            if lo_closed { "[" } else { "(" },
            if hi_closed { "]" } else { ")" },
        );
        Err(GaitError::invalid(
            field,
            value,
            format!("finite and in {l}{lo}, {hi}{r} {unit}"),
        ))
    }
}
