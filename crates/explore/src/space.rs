//! The space file (`explore.ron`): which walk parameters vary over which ranges, what is
//! optimised, what must hold, and how hard to search.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use walkspec_gait::WalkParams;

use crate::ExploreError;

/// The figures a candidate walk is judged by, in the order of `front.csv`'s columns. Per joint
/// kind they are the larger of the two legs' figures over the steady steps (as
/// `walkspec specs` reports them).
pub const FIGURES: [&str; 16] = [
    // [m] The planned ZMP stability margin under the walk's rule over the steady steps (the
    // objective of the (x_sd, x_ed) search; `margin_steady` of sweep.csv).
    "margin",
    // [N m]
    "peak_torque_hip",
    "peak_torque_knee",
    "peak_torque_ankle",
    // [rad/s]
    "peak_speed_hip",
    "peak_speed_knee",
    "peak_speed_ankle",
    // [W]
    "peak_power_hip",
    "peak_power_knee",
    "peak_power_ankle",
    // [N m]
    "rms_torque_hip",
    "rms_torque_knee",
    "rms_torque_ankle",
    // [J/m] Mechanical energy per metre walked, steady steps: the six joints' positive work
    // per metre the hip advances (what drives that cannot regenerate supply at least;
    // `walkspec_pipeline::walk_energy`, as `walkspec specs` prints it).
    "energy_per_m",
    // [-] The mechanical cost of transport: energy_per_m / (m g).
    "cost_of_transport",
    // [J/m] Electrical energy per metre with, at each joint kind, the fitting catalogue motor
    // of least energy (copper losses and gear losses included, no regeneration;
    // `walkspec_pipeline::least_electrical_energy_per_m`). Needs the motor catalogue; NaN
    // when a kind has no fitting motor with electrical data.
    "electrical_energy_per_m",
];

/// Number of figures.
pub const N_FIGURES: usize = FIGURES.len();

/// Index of the figure named `name` in [`FIGURES`].
pub fn figure_index(name: &str) -> Option<usize> {
    FIGURES.iter().position(|f| *f == name)
}

/// Walk parameters that are not walk levers (the count of steps, the sampling, the standing
/// time): they are set in `set`, not explored.
pub const NOT_EXPLORED: [&str; 3] = ["steps", "sample_rate", "stand"];

/// The walk parameters a space may vary: [`WalkParams::PARAMETERS`] but [`NOT_EXPLORED`].
pub fn explorable() -> Vec<&'static str> {
    WalkParams::PARAMETERS
        .iter()
        .copied()
        .filter(|p| !NOT_EXPLORED.contains(p))
        .collect()
}

/// Whether an objective is maximised or minimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// Larger is better.
    Max,
    /// Smaller is better.
    Min,
}

/// A parsed objective: `"max margin"`, `"min energy_per_m"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Objective {
    /// Maximised or minimised.
    pub goal: Goal,
    /// Index into [`FIGURES`].
    pub figure: usize,
}

impl Objective {
    /// The value NSGA-II minimises for figure value `v`.
    pub fn minimised(&self, v: f64) -> f64 {
        match self.goal {
            Goal::Max => -v,
            Goal::Min => v,
        }
    }

    /// The figure's name.
    pub fn name(&self) -> &'static str {
        FIGURES[self.figure]
    }
}

/// A limit on a figure: a value in the figure's unit, or a fraction of the base walk's
/// estimated figure (`OfBase(0.6)`: 60 % of what the unexplored walk needs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Bound {
    /// In the figure's unit ([m], [N m], [rad/s], [W], [J/m]).
    Value(f64),
    /// [-] A multiple of the base walk's figure (its plan + inverse-dynamics estimate).
    OfBase(f64),
}

/// What every walk of the front must meet.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Constraints {
    /// Lower limits by figure name, e.g. `{"margin": Value(0.01)}`.
    pub min: BTreeMap<String, Bound>,
    /// Upper limits by figure name, e.g. `{"peak_torque_hip": OfBase(0.6)}`.
    pub max: BTreeMap<String, Bound>,
    /// Every joint kind (hip, knee, ankle) must fit a motor of the catalogue, the same motor
    /// and ratio in both legs (some ratio within its range meets the torque-speed envelope,
    /// the RMS torque and the gearbox's limits over the steady steps;
    /// `walkspec_pipeline::fits`, what `walkspec fit` prints).
    pub fits_motors: bool,
}

/// How many candidates the screening stage (plan + inverse-dynamics estimate) evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Screen {
    /// [-] Latin-hypercube candidates per island, in `[population, 10^7]`. Default 64.
    pub initial: usize,
    /// [-] NSGA-II population per island, in `[4, 10^5]` (rounded up to even). Default 32.
    pub population: usize,
    /// [-] NSGA-II generations per island (each evaluates `population` candidates), in
    /// `[0, 10^5]`. Default 8.
    pub generations: usize,
    /// [-] Independent islands (each its own design and population from its own stream of
    /// the seed), in `[1, 10^4]`. Default 1. Cluster runs shard the islands over tasks.
    pub islands: usize,
}

impl Default for Screen {
    fn default() -> Self {
        Screen {
            initial: 64,
            population: 32,
            generations: 8,
            islands: 1,
        }
    }
}

/// The final stage: full simulation of the screened front.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrontStage {
    /// [-] At most this many screened-front walks are simulated (the most spread ones by
    /// crowding distance when the front is larger), in `[1, 10^5]`. Default 32.
    pub simulate: usize,
    /// [-] A simulated walk whose objective figures differ from the estimate's by more than
    /// this fraction is marked in `status`, in `(0, 10]`. Default 0.2 (the default walk's
    /// steady torque peaks agree within 11 %).
    pub tolerance: f64,
    /// Only walks the simulated robot walks as planned may be on the front (every figure of
    /// `walkspec_pipeline::WALKED` within its bound: the specs of a walk the robot does not
    /// walk are not worth optimising). Default true; false keeps them, marked in `status`.
    pub require_walked: bool,
}

impl Default for FrontStage {
    fn default() -> Self {
        FrontStage {
            simulate: 32,
            tolerance: 0.2,
            require_walked: true,
        }
    }
}

fn default_objectives() -> Vec<String> {
    [
        "max margin",
        "min energy_per_m",
        "min peak_torque_hip",
        "min peak_torque_knee",
        "min peak_torque_ankle",
    ]
    .map(String::from)
    .to_vec()
}

/// A space file: see `docs/explore.md`.
///
/// ```
/// let space = walkspec_explore::Space::from_ron_str(r#"(
///     name: "speed",
///     seed: 1,
///     parameters: {"T_c": (0.8, 1.0), "H_hmax": (0.76, 0.80)},
/// )"#).unwrap();
/// assert_eq!(space.objectives().unwrap().len(), 5);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Space {
    /// Short name.
    pub name: String,
    /// Seed of every random choice: the same seed gives the same files.
    pub seed: u64,
    /// Base walk; `None` (the default) means `WalkParams::huang1999()`.
    #[serde(default)]
    pub walk: Option<WalkParams>,
    /// Fixed overrides of the base walk (walk-file names and units), e.g. `{"steps": 6}`.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// The explored parameters: walk-file name to `(min, max)` in its unit.
    pub parameters: BTreeMap<String, (f64, f64)>,
    /// `"max FIGURE"` or `"min FIGURE"` for figures of [`FIGURES`]. Default: max margin,
    /// min energy_per_m, min peak_torque_hip, _knee, _ankle.
    #[serde(default = "default_objectives")]
    pub objectives: Vec<String>,
    /// Constraints. Default: none.
    #[serde(default)]
    pub constraints: Constraints,
    /// The screening stage's sizes.
    #[serde(default)]
    pub screen: Screen,
    /// The simulated front stage.
    #[serde(default)]
    pub front: FrontStage,
}

impl Space {
    /// Whether the exploration needs the motor catalogue: `fits_motors`, or the electrical
    /// energy among the objectives or the constraints.
    pub fn needs_motors(&self) -> bool {
        let e = "electrical_energy_per_m";
        self.constraints.fits_motors
            || self.objectives.iter().any(|o| o.trim().ends_with(e))
            || self.constraints.min.contains_key(e)
            || self.constraints.max.contains_key(e)
    }

    /// Parses and validates a space file ([`Space::validate`]).
    pub fn from_ron_str(text: &str) -> Result<Space, ExploreError> {
        let space: Space = ron::from_str(text).map_err(|e| ExploreError::Parse {
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })?;
        space.validate()?;
        Ok(space)
    }

    /// Pretty RON (the inverse of [`Space::from_ron_str`]).
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a space of plain data always serializes")
    }

    /// The explored parameters' names, sorted (the column order of the outputs).
    pub fn parameter_names(&self) -> Vec<String> {
        self.parameters.keys().cloned().collect()
    }

    /// The parsed objectives.
    pub fn objectives(&self) -> Result<Vec<Objective>, ExploreError> {
        let mut out: Vec<Objective> = Vec::with_capacity(self.objectives.len());
        for (i, text) in self.objectives.iter().enumerate() {
            let field = format!("objectives[{i}]");
            let (goal, name) = match text.trim().split_once(' ') {
                Some(("max", n)) => (Goal::Max, n.trim()),
                Some(("min", n)) => (Goal::Min, n.trim()),
                _ => {
                    return Err(ExploreError::UnknownName {
                        field,
                        name: text.clone(),
                        allowed: "\"max FIGURE\" or \"min FIGURE\"".into(),
                    });
                }
            };
            let figure = figure_index(name).ok_or_else(|| ExploreError::UnknownName {
                field: field.clone(),
                name: name.to_string(),
                allowed: FIGURES.join(", "),
            })?;
            if out.iter().any(|o| o.figure == figure) {
                return Err(ExploreError::Contradiction {
                    field,
                    detail: format!("`{name}` is already an objective"),
                });
            }
            out.push(Objective { goal, figure });
        }
        Ok(out)
    }

    /// Checks everything that needs no robot: known parameter and figure names, finite
    /// non-empty ranges, sizes in range, no contradictory constraints. Errors name the field.
    pub fn validate(&self) -> Result<(), ExploreError> {
        if self.parameters.is_empty() {
            return Err(ExploreError::Contradiction {
                field: "parameters".into(),
                detail: "no parameter to explore: give at least one `name: (min, max)`".into(),
            });
        }
        let allowed = explorable();
        for (name, &(lo, hi)) in &self.parameters {
            let field = format!("parameters.{name}");
            if !allowed.contains(&name.as_str()) {
                let why = if NOT_EXPLORED.contains(&name.as_str()) {
                    format!(
                        "{} (`{name}` is not a walk lever: fix it in `set`)",
                        allowed.join(", ")
                    )
                } else {
                    allowed.join(", ")
                };
                return Err(ExploreError::UnknownName {
                    field: "parameters".into(),
                    name: name.clone(),
                    allowed: why,
                });
            }
            if !lo.is_finite() {
                return Err(ExploreError::invalid(format!("{field}.min"), lo, "finite"));
            }
            if !hi.is_finite() {
                return Err(ExploreError::invalid(format!("{field}.max"), hi, "finite"));
            }
            if lo >= hi {
                return Err(ExploreError::Contradiction {
                    field,
                    detail: format!("empty range ({lo}, {hi}): min must be below max"),
                });
            }
            if self.set.contains_key(name) {
                return Err(ExploreError::Contradiction {
                    field: format!("set.{name}"),
                    detail: format!("`{name}` is both fixed in `set` and explored"),
                });
            }
        }
        for (name, &v) in &self.set {
            if !WalkParams::PARAMETERS.contains(&name.as_str()) {
                return Err(ExploreError::UnknownName {
                    field: "set".into(),
                    name: name.clone(),
                    allowed: WalkParams::PARAMETERS.join(", "),
                });
            }
            if !v.is_finite() {
                return Err(ExploreError::invalid(format!("set.{name}"), v, "finite"));
            }
        }
        let objectives = self.objectives()?;
        if objectives.is_empty() {
            return Err(ExploreError::Contradiction {
                field: "objectives".into(),
                detail: "no objective: give at least one \"max FIGURE\" or \"min FIGURE\"".into(),
            });
        }
        self.validate_constraints()?;
        let s = &self.screen;
        let size = |field: &str, v: usize, lo: usize, hi: usize| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(ExploreError::invalid(
                    field,
                    v as f64,
                    format!("an integer in [{lo}, {hi}]"),
                ))
            }
        };
        size("screen.population", s.population, 4, 100_000)?;
        size("screen.initial", s.initial, s.population, 10_000_000)?;
        size("screen.generations", s.generations, 0, 100_000)?;
        size("screen.islands", s.islands, 1, 10_000)?;
        size("front.simulate", self.front.simulate, 1, 100_000)?;
        let tol = self.front.tolerance;
        if !(tol.is_finite() && tol > 0.0 && tol <= 10.0) {
            return Err(ExploreError::invalid("front.tolerance", tol, "in (0, 10]"));
        }
        Ok(())
    }

    fn validate_constraints(&self) -> Result<(), ExploreError> {
        let c = &self.constraints;
        for (side, map) in [("min", &c.min), ("max", &c.max)] {
            for (name, bound) in map {
                let field = format!("constraints.{side}.{name}");
                if figure_index(name).is_none() {
                    return Err(ExploreError::UnknownName {
                        field: format!("constraints.{side}"),
                        name: name.clone(),
                        allowed: FIGURES.join(", "),
                    });
                }
                match *bound {
                    Bound::Value(v) if !v.is_finite() => {
                        return Err(ExploreError::invalid(field, v, "finite"));
                    }
                    Bound::OfBase(f) if !(f.is_finite() && f > 0.0) => {
                        return Err(ExploreError::invalid(field, f, "finite and > 0"));
                    }
                    _ => {}
                }
            }
        }
        for (name, lo) in &c.min {
            if let Some(hi) = c.max.get(name) {
                let contradiction = match (lo, hi) {
                    (Bound::Value(a), Bound::Value(b)) | (Bound::OfBase(a), Bound::OfBase(b)) => {
                        a > b
                    }
                    _ => false,
                };
                if contradiction {
                    return Err(ExploreError::Contradiction {
                        field: format!("constraints.{name}"),
                        detail: format!("min {lo:?} is above max {hi:?}: no walk can meet both"),
                    });
                }
            }
        }
        Ok(())
    }

    /// The base walk: `walk` (or `WalkParams::huang1999()`) with `set` applied.
    pub fn base_walk(&self) -> Result<WalkParams, ExploreError> {
        let mut walk = self.walk.clone().unwrap_or_else(WalkParams::huang1999);
        for (name, &v) in &self.set {
            walk.set(name, v)
                .map_err(|e| ExploreError::Inputs(format!("space file: `set.{name}`: {e}")))?;
        }
        Ok(walk)
    }
}

/// The constraints with every [`Bound::OfBase`] resolved against the base walk's figures:
/// `(figure index, lower or upper, limit in the figure's unit, the name in the space file)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// `(figure, limit)` lower limits.
    pub min: Vec<(usize, f64)>,
    /// `(figure, limit)` upper limits.
    pub max: Vec<(usize, f64)>,
    /// Every joint must fit a motor of the catalogue.
    pub fits_motors: bool,
}

impl Limits {
    /// Resolves `constraints` with the base walk's figures `base` (needed only for
    /// [`Bound::OfBase`]). Errors: an `OfBase` bound without base figures, or resolved
    /// bounds that contradict each other.
    pub fn resolve(
        constraints: &Constraints,
        base: Option<&[f64; N_FIGURES]>,
    ) -> Result<Limits, ExploreError> {
        let value = |side: &str, name: &str, b: &Bound| -> Result<(usize, f64), ExploreError> {
            let i = figure_index(name).expect("validated");
            match *b {
                Bound::Value(v) => Ok((i, v)),
                Bound::OfBase(f) => {
                    let base = base.ok_or_else(|| {
                        ExploreError::Inputs(format!(
                            "constraints.{side}.{name}: OfBase needs the base walk's figures, which could not be computed"
                        ))
                    })?;
                    Ok((i, f * base[i]))
                }
            }
        };
        let min = constraints
            .min
            .iter()
            .map(|(n, b)| value("min", n, b))
            .collect::<Result<Vec<_>, _>>()?;
        let max = constraints
            .max
            .iter()
            .map(|(n, b)| value("max", n, b))
            .collect::<Result<Vec<_>, _>>()?;
        for &(i, lo) in &min {
            if let Some(&(_, hi)) = max.iter().find(|(j, _)| *j == i)
                && lo > hi
            {
                return Err(ExploreError::Contradiction {
                    field: format!("constraints.{}", FIGURES[i]),
                    detail: format!(
                        "min {lo} is above max {hi} once resolved: no walk can meet both"
                    ),
                });
            }
        }
        Ok(Limits {
            min,
            max,
            fits_motors: constraints.fits_motors,
        })
    }

    /// Whether any limit refers to the base walk.
    pub fn needs_base(constraints: &Constraints) -> bool {
        constraints
            .min
            .values()
            .chain(constraints.max.values())
            .any(|b| matches!(b, Bound::OfBase(_)))
    }

    /// The names of the constraints, in the order [`Limits::violations`] reports them.
    pub fn names(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        out.extend(
            self.min
                .iter()
                .map(|(i, v)| format!("{} >= {v}", FIGURES[*i])),
        );
        out.extend(
            self.max
                .iter()
                .map(|(i, v)| format!("{} <= {v}", FIGURES[*i])),
        );
        if self.fits_motors {
            out.push("fits_motors".into());
        }
        out
    }

    /// Per constraint (order of [`Limits::names`]) the violation of `figures` (0 when met):
    /// the relative shortfall `(limit - value) / |limit|` or excess `(value - limit) / |limit|`
    /// (absolute when the limit is 0), and for `fits_motors` the number of joint kinds without a
    /// fitting motor. A NaN figure under a limit violates it by 1.
    pub fn violations(&self, figures: &[f64; N_FIGURES], unfit_kinds: usize) -> Vec<f64> {
        let scale = |l: f64| if l == 0.0 { 1.0 } else { l.abs() };
        let mut out = Vec::with_capacity(self.min.len() + self.max.len() + 1);
        out.extend(
            self.min
                .iter()
                .map(|&(i, l)| ((l - figures[i]) / scale(l)).max(0.0)),
        );
        out.extend(
            self.max
                .iter()
                .map(|&(i, l)| ((figures[i] - l) / scale(l)).max(0.0)),
        );
        if self.fits_motors {
            out.push(unfit_kinds as f64);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space(extra: &str) -> Result<Space, ExploreError> {
        Space::from_ron_str(&format!(
            "(name: \"t\", seed: 1, parameters: {{\"T_c\": (0.8, 1.0)}}, {extra})"
        ))
    }

    #[test]
    fn defaults_and_objectives() {
        let s = space("").unwrap();
        assert_eq!(s.screen, Screen::default());
        let o = s.objectives().unwrap();
        assert_eq!(o[0].goal, Goal::Max);
        assert_eq!(o[0].name(), "margin");
        assert_eq!(o[0].minimised(2.0), -2.0);
        assert_eq!(o[1].name(), "energy_per_m");
        assert_eq!(o[1].minimised(2.0), 2.0);
    }

    fn message(r: Result<Space, ExploreError>) -> String {
        r.expect_err("must be rejected").to_string()
    }

    #[test]
    fn bad_space_files_name_the_field() {
        let e = message(Space::from_ron_str(
            "(name: \"t\", seed: 1, parameters: {\"H_xx\": (0.1, 0.2)})",
        ));
        assert!(
            e.contains("`parameters` names `H_xx`") && e.contains("T_c"),
            "{e}"
        );
        let e = message(Space::from_ron_str(
            "(name: \"t\", seed: 1, parameters: {\"steps\": (4, 8)})",
        ));
        assert!(e.contains("not a walk lever"), "{e}");
        let e = message(Space::from_ron_str(
            "(name: \"t\", seed: 1, parameters: {\"T_c\": (1.0, 0.8)})",
        ));
        assert!(
            e.contains("`parameters.T_c`") && e.contains("empty range"),
            "{e}"
        );
        let e = message(Space::from_ron_str(
            "(name: \"t\", seed: 1, parameters: {\"T_c\": (NaN, 0.8)})",
        ));
        assert!(e.contains("`parameters.T_c.min` = NaN"), "{e}");
        let e = message(space("objectives: [\"max speed\"]"));
        assert!(e.contains("`objectives[0]` names `speed`"), "{e}");
        let e = message(space("objectives: [\"most margin\"]"));
        assert!(e.contains("\"max FIGURE\""), "{e}");
        let e = message(space(
            "constraints: (min: {\"margin\": Value(0.02)}, max: {\"margin\": Value(0.01)})",
        ));
        assert!(
            e.contains("`constraints.margin` contradicts") && e.contains("above max"),
            "{e}"
        );
        let e = message(space("constraints: (max: {\"torque\": Value(1.0)})"));
        assert!(e.contains("`constraints.max` names `torque`"), "{e}");
        let e = message(space("screen: (population: 2)"));
        assert!(e.contains("`screen.population` = 2"), "{e}");
        let e = message(space("screen: (initial: 8, population: 16)"));
        assert!(
            e.contains("`screen.initial` = 8") && e.contains("[16, "),
            "{e}"
        );
        let e = message(space("front: (tolerance: 0.0)"));
        assert!(e.contains("`front.tolerance` = 0"), "{e}");
        let e = message(space("set: {\"T_c\": 0.9}"));
        assert!(e.contains("`set.T_c`") && e.contains("both fixed"), "{e}");
        let e = message(space("surprise: 1"));
        assert!(e.contains("line 1") && e.contains("surprise"), "{e}");
    }

    #[test]
    fn limits_resolve_against_the_base_and_measure_violation() {
        let s = space(
            "constraints: (min: {\"margin\": Value(0.01)}, max: {\"peak_torque_hip\": OfBase(0.5)}, fits_motors: true)",
        )
        .unwrap();
        assert!(Limits::needs_base(&s.constraints));
        assert!(Limits::resolve(&s.constraints, None).is_err());
        let mut base = [0.0; N_FIGURES];
        base[1] = 80.0;
        let l = Limits::resolve(&s.constraints, Some(&base)).unwrap();
        assert_eq!(l.max, vec![(1, 40.0)]);
        let mut f = [0.0; N_FIGURES];
        f[0] = 0.005;
        f[1] = 50.0;
        assert_eq!(l.violations(&f, 2), vec![0.5, 0.25, 2.0]);
        f[0] = 0.02;
        f[1] = 40.0;
        assert_eq!(l.violations(&f, 0), vec![0.0, 0.0, 0.0]);
        assert_eq!(
            l.names(),
            vec!["margin >= 0.01", "peak_torque_hip <= 40", "fits_motors"]
        );
    }

    #[test]
    fn round_trips_through_ron() {
        let s = space("constraints: (max: {\"peak_torque_hip\": OfBase(0.6)})").unwrap();
        assert_eq!(Space::from_ron_str(&s.to_ron_string()).unwrap(), s);
    }
}
