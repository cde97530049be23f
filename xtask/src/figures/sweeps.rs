//! The sweeps: `fixtures/sweeps/<name>.ron` read, parsed (errors naming file, line and
//! column) and expanded, the terrain figure's points built from the stairs and ramp fixtures
//! ([`terrain_sweep`]), and the ones `--only` selects.

use std::fs;
use std::path::Path;

use anyhow::{Context, anyhow, bail};
use walkspec_gait::WalkParams;
use walkspec_pipeline::{HipMode, PipelineError, SweepPoint, SweepSpec, expand};

use super::Options;
use super::sets::{FIGURES, Figure, Source};
use crate::rows::short;

/// One figure's sweep, loaded and expanded.
#[derive(Debug, Clone)]
pub(super) struct Sweep {
    /// The figure it makes.
    pub(super) figure: Figure,
    /// The figure's name (the stem of its files).
    pub(super) name: String,
    /// Where its points come from, for report.md's settings (Markdown): the sweep file, or
    /// how the terrain figure's walks are made.
    pub(super) source: String,
    pub(super) points: Vec<SweepPoint>,
    pub(super) dense: Vec<SweepPoint>,
}

/// Reads and expands `fixtures/sweeps/<name>.ron` of `figure`; errors name the file, line
/// and column.
pub(super) fn load_sweep(root: &Path, figure: &Figure, opts: &Options) -> anyhow::Result<Sweep> {
    let name = figure.name;
    let path = root
        .join("fixtures")
        .join("sweeps")
        .join(format!("{name}.ron"));
    let text = fs::read_to_string(&path)
        .with_context(|| format!("cannot read the sweep file {}", path.display()))?;
    let spec = parse_sweep(&path, &text)?;
    if figure.dense != (spec.dense > 0) {
        bail!(
            "{}: dense is {}, but the figure table (FIGURES in xtask/src/figures/sets.rs) says \
             {name} {} a dense sweep",
            path.display(),
            spec.dense,
            if figure.dense { "has" } else { "has no" }
        );
    }
    let mut points = expand(&spec, false).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut dense = if opts.dense && spec.dense > 0 {
        expand(&spec, true).map_err(|e| anyhow!("{}: {e}", path.display()))?
    } else {
        Vec::new()
    };
    if let Some(n) = opts.limit {
        points.truncate(n);
        dense.truncate(n);
    }
    Ok(Sweep {
        figure: *figure,
        name: name.to_string(),
        source: format!("`fixtures/sweeps/{name}.ron`"),
        points,
        dense,
    })
}

/// Parses a sweep document, naming the file (and line and column for syntax errors).
pub(super) fn parse_sweep(path: &Path, text: &str) -> anyhow::Result<SweepSpec> {
    SweepSpec::from_ron_str(text).map_err(|e| match e {
        PipelineError::Parse {
            line,
            column,
            message,
        } => anyhow!(
            "{}:{line}:{column}: invalid sweep file: {message}",
            path.display()
        ),
        other => anyhow!("{}: invalid sweep: {other}", path.display()),
    })
}

/// The stairs fixture of the terrain figure, from the workspace root.
pub(crate) const STAIRS_WALK: &str = "fixtures/walks/stairs_up.ron";
/// The ramp fixture of the terrain figure, from the workspace root.
pub(crate) const RAMP_WALK: &str = "fixtures/walks/ramp_10deg.ron";
/// [m] The terrain figure's stair rises (series `stairs`, swept name `rise`): riser k of
/// [`STAIRS_WALK`] at k times the rise. 0 is that walk on level ground, 0.15 m the fixture.
pub(crate) const STAIR_RISES: [f64; 7] = [0.0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18];
/// The descending stairs fixture of the terrain figure, from the workspace root.
pub(crate) const STAIRS_DOWN_WALK: &str = "fixtures/walks/stairs_down.ron";
/// [m] The terrain figure's stair drops (series `stairs down`, swept name `drop`): riser k of
/// [`STAIRS_DOWN_WALK`] at k times the drop below the start. 0 is that walk on level ground,
/// 0.15 m the fixture (at 0.18 m its plan's ZMP leaves the support).
pub(crate) const STAIR_DROPS: [f64; 6] = [0.0, 0.03, 0.06, 0.09, 0.12, 0.15];
/// [deg] The terrain figure's ramp slopes (series `ramp`, swept name `slope`, in rad): the
/// slope of [`RAMP_WALK`]'s one piece. 0 is that walk on level ground, 10 degrees the fixture.
pub(crate) const RAMP_DEGREES: [f64; 6] = [0.0, 2.5, 5.0, 7.5, 10.0, 12.5];

/// A walk file, parsed; errors name the file.
fn read_walk(root: &Path, rel: &str) -> anyhow::Result<WalkParams> {
    let path = root.join(rel);
    let text = fs::read_to_string(&path)
        .with_context(|| format!("cannot read the walk file {}", path.display()))?;
    WalkParams::from_ron_str(&text).map_err(|e| anyhow!("{}: {e}", path.display()))
}

/// The stairs walk `file` (for the messages) with riser k at k `rise` [m]: its pieces'
/// heights scaled by `rise` over its first riser's height (`rise` equal to that height gives
/// the walk itself, bit for bit); at `rise` = 0 the walk on level ground (no terrain, not
/// pieces of zero height). The walk must be a uniform staircase: level treads, piece k at
/// k + 1 times the first riser's height (to 1e-12 m), which is not 0 (positive going up,
/// negative going down); `rise` has its sign, or is 0.
pub(super) fn stairs_at(stairs: &WalkParams, file: &str, rise: f64) -> anyhow::Result<WalkParams> {
    let pieces = &stairs.terrain.pieces;
    let Some(first) = pieces.first() else {
        bail!("{file}: terrain is empty: the stairs need at least one riser");
    };
    let h1 = first.height;
    if !(h1.is_finite() && h1 != 0.0) {
        bail!("{file}: terrain[0].height is {h1} m: the first riser must be finite and not 0 m");
    }
    for (k, p) in pieces.iter().enumerate() {
        if p.slope != 0.0 {
            bail!(
                "{file}: terrain[{k}].slope is {} rad: the stairs' treads must be level (0)",
                p.slope
            );
        }
        let want = (k + 1) as f64 * h1;
        if (p.height - want).abs() > 1e-12 {
            bail!(
                "{file}: terrain[{k}].height is {} m: a uniform staircase has it at {} m \
                 ({} times the first riser's {} m)",
                p.height,
                short(want),
                k + 1,
                short(h1)
            );
        }
    }
    let (up, range) = if h1 > 0.0 {
        (rise >= 0.0, "at least 0 m (the stairs go up)")
    } else {
        (rise <= 0.0, "at most 0 m (the stairs go down)")
    };
    if !(rise.is_finite() && up) {
        bail!("the stairs' rise is {rise} m: must be finite and {range}");
    }
    let mut walk = stairs.clone();
    if rise == 0.0 {
        walk.terrain = Default::default();
    } else {
        let scale = rise / h1;
        for p in &mut walk.terrain.pieces {
            p.height *= scale;
        }
    }
    Ok(walk)
}

/// The ramp walk with its one piece's slope set to `slope` [rad]; at 0 the walk on level
/// ground (no terrain). The walk must have exactly one piece.
pub(super) fn ramp_at(ramp: &WalkParams, slope: f64) -> anyhow::Result<WalkParams> {
    let n = ramp.terrain.pieces.len();
    if n != 1 {
        bail!("{RAMP_WALK}: terrain has {n} pieces: the ramp must have exactly 1");
    }
    if !slope.is_finite() {
        bail!("the ramp's slope is {slope} rad: must be finite");
    }
    let mut walk = ramp.clone();
    if slope == 0.0 {
        walk.terrain = Default::default();
    } else {
        walk.terrain.pieces[0].slope = slope;
    }
    Ok(walk)
}

/// The terrain figure's points (default gait only, fixed hip, no dense sweep): series
/// `stairs`, [`STAIRS_WALK`] at each rise of [`STAIR_RISES`] ([`stairs_at`], swept name
/// `rise` [m]), series `stairs down`, [`STAIRS_DOWN_WALK`] at each drop of [`STAIR_DROPS`]
/// (its rise the negative drop, swept name `drop` [m]), then series `ramp`, [`RAMP_WALK`] at each slope of [`RAMP_DEGREES`]
/// ([`ramp_at`], swept name `slope` [rad]). The walks are validated when they run: an invalid
/// one is its point's failure.
pub(super) fn terrain_sweep(root: &Path, figure: &Figure, opts: &Options) -> anyhow::Result<Sweep> {
    let stairs = read_walk(root, STAIRS_WALK)?;
    let down = read_walk(root, STAIRS_DOWN_WALK)?;
    let ramp = read_walk(root, RAMP_WALK)?;
    let mut built: Vec<(&str, &str, f64, WalkParams)> = Vec::new();
    for rise in STAIR_RISES {
        built.push((
            "stairs",
            "rise",
            rise,
            stairs_at(&stairs, STAIRS_WALK, rise)?,
        ));
    }
    for drop in STAIR_DROPS {
        let walk = stairs_at(&down, STAIRS_DOWN_WALK, -drop)?;
        built.push(("stairs down", "drop", drop, walk));
    }
    for degrees in RAMP_DEGREES {
        let slope = degrees.to_radians();
        built.push(("ramp", "slope", slope, ramp_at(&ramp, slope)?));
    }
    let mut points: Vec<SweepPoint> = Vec::new();
    for (series, swept, value, walk) in built {
        let point = points.iter().filter(|p| p.series == series).count();
        points.push(SweepPoint {
            index: points.len(),
            series: series.to_string(),
            point,
            hip: HipMode::Fixed,
            overrides: vec![(swept.to_string(), value)],
            walk,
        });
    }
    if let Some(n) = opts.limit {
        points.truncate(n);
    }
    let list = |values: &[f64]| {
        values
            .iter()
            .map(|&v| short(v))
            .collect::<Vec<_>>()
            .join(", ")
    };
    Ok(Sweep {
        figure: *figure,
        name: figure.name.to_string(),
        source: format!(
            "`{STAIRS_WALK}` with riser k at k rise, rise = {} m (series `stairs`), \
             `{STAIRS_DOWN_WALK}` with riser k at k drop below the start, drop = {} m \
             (series `stairs down`), and \
             `{RAMP_WALK}` with its one piece's slope at {} degrees (series `ramp`, swept as \
             `slope` [rad]); 0 is the walk with its terrain removed (level ground); built by \
             `terrain_sweep` in `xtask/src/figures/sweeps.rs`",
            list(&STAIR_RISES),
            list(&STAIR_DROPS),
            list(&RAMP_DEGREES)
        ),
        points,
        dense: Vec::new(),
    })
}

/// The sweeps `--only` selects (all by default), loaded and expanded.
pub(super) fn select_sweeps(root: &Path, opts: &Options) -> anyhow::Result<Vec<Sweep>> {
    let figures: Vec<&Figure> = match &opts.only {
        Some(only) => {
            let Some(figure) = FIGURES.iter().find(|f| f.name == only.as_str()) else {
                let names: Vec<&str> = FIGURES.iter().map(|f| f.name).collect();
                bail!(
                    "--only {only} is not a figure: expected one of {}",
                    names.join(", ")
                );
            };
            vec![figure]
        }
        None => FIGURES.iter().collect(),
    };
    figures
        .iter()
        .map(|f| match f.source {
            Source::SweepFile => load_sweep(root, f, opts),
            Source::Terrain => terrain_sweep(root, f, opts),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> std::path::PathBuf {
        crate::project_root()
    }

    fn terrain_figure() -> Figure {
        *FIGURES
            .iter()
            .find(|f| f.source == Source::Terrain)
            .unwrap()
    }

    #[test]
    fn stairs_scale_every_riser_and_level_ground_has_no_terrain() {
        let stairs = read_walk(&root(), STAIRS_WALK).unwrap();
        // The fixture's rise gives the fixture itself, bit for bit.
        assert_eq!(stairs_at(&stairs, STAIRS_WALK, 0.15).unwrap(), stairs);
        let low = stairs_at(&stairs, STAIRS_WALK, 0.03).unwrap();
        assert_eq!(low.terrain.pieces.len(), 4);
        for (k, (p, q)) in low
            .terrain
            .pieces
            .iter()
            .zip(&stairs.terrain.pieces)
            .enumerate()
        {
            assert!(
                (p.height - 0.03 * (k + 1) as f64).abs() < 1e-15,
                "{k}: {}",
                p.height
            );
            assert_eq!((p.from, p.slope), (q.from, q.slope));
        }
        let mut rest_low = low.clone();
        rest_low.terrain = stairs.terrain.clone();
        assert_eq!(rest_low, stairs, "only the heights change");
        let level = stairs_at(&stairs, STAIRS_WALK, 0.0).unwrap();
        assert!(level.terrain.pieces.is_empty() && level.terrain.is_level());
        let mut want = stairs.clone();
        want.terrain = Default::default();
        assert_eq!(level, want);
        // Not a uniform staircase: the field, the value and the rule.
        let mut odd = stairs.clone();
        odd.terrain.pieces[2].height = 0.5;
        let msg = format!("{:#}", stairs_at(&odd, STAIRS_WALK, 0.03).unwrap_err());
        assert!(
            msg.contains("terrain[2].height is 0.5 m") && msg.contains("0.45"),
            "{msg}"
        );
        let msg = format!("{:#}", stairs_at(&stairs, STAIRS_WALK, -0.1).unwrap_err());
        assert!(
            msg.contains("-0.1 m") && msg.contains("at least 0"),
            "{msg}"
        );
        // Going down: the fixture at its own rise, scaled the same way; a rise up is refused.
        let down = read_walk(&root(), STAIRS_DOWN_WALK).unwrap();
        assert_eq!(stairs_at(&down, STAIRS_DOWN_WALK, -0.15).unwrap(), down);
        let shallow = stairs_at(&down, STAIRS_DOWN_WALK, -0.06).unwrap();
        assert!((shallow.terrain.pieces[3].height + 0.24).abs() < 1e-15);
        let msg = format!("{:#}", stairs_at(&down, STAIRS_DOWN_WALK, 0.1).unwrap_err());
        assert!(msg.contains("at most 0"), "{msg}");
    }

    #[test]
    fn ramp_sets_the_one_slope_and_level_ground_has_no_terrain() {
        let ramp = read_walk(&root(), RAMP_WALK).unwrap();
        assert_eq!(ramp_at(&ramp, 10f64.to_radians()).unwrap(), ramp);
        let gentle = ramp_at(&ramp, 0.05).unwrap();
        assert_eq!(gentle.terrain.pieces[0].slope, 0.05);
        assert_eq!(gentle.terrain.pieces[0].from, ramp.terrain.pieces[0].from);
        assert!(ramp_at(&ramp, 0.0).unwrap().terrain.pieces.is_empty());
        let mut two = ramp.clone();
        two.terrain.pieces.push(two.terrain.pieces[0]);
        two.terrain.pieces[1].from += 1.0;
        let msg = format!("{:#}", ramp_at(&two, 0.1).unwrap_err());
        assert!(msg.contains("2 pieces"), "{msg}");
    }

    #[test]
    fn the_terrain_claims_points_are_in_the_sweep() {
        assert!(STAIR_RISES.contains(&crate::report::STAIRS_RISE));
        assert!(
            RAMP_DEGREES
                .iter()
                .any(|d| d.to_radians() == crate::report::RAMP_SLOPE)
        );
        assert!(STAIR_RISES.contains(&0.0) && RAMP_DEGREES.contains(&0.0));
    }

    #[test]
    fn terrain_sweep_has_both_series_in_order() {
        let opts = Options {
            only: None,
            out: std::env::temp_dir(),
            jobs: Some(1),
            dense: true,
            limit: None,
            progress: false,
        };
        let sw = terrain_sweep(&root(), &terrain_figure(), &opts).unwrap();
        assert_eq!(sw.points.len(), 19);
        assert!(sw.dense.is_empty(), "no dense sweep, even with --dense");
        for (i, p) in sw.points.iter().enumerate() {
            assert_eq!(p.index, i);
            let (series, name, value, k) = if i < 7 {
                ("stairs", "rise", STAIR_RISES[i], i)
            } else if i < 13 {
                ("stairs down", "drop", STAIR_DROPS[i - 7], i - 7)
            } else {
                ("ramp", "slope", RAMP_DEGREES[i - 13].to_radians(), i - 13)
            };
            assert_eq!(p.series, series);
            assert_eq!(p.point, k);
            assert_eq!(p.overrides, vec![(name.to_string(), value)]);
            assert_eq!(p.hip, HipMode::Fixed);
            assert_eq!(p.walk.terrain.pieces.is_empty(), value == 0.0);
        }
        assert!(
            sw.source
                .contains("0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18 m")
        );
        assert!(
            sw.source
                .contains("drop = 0, 0.03, 0.06, 0.09, 0.12, 0.15 m")
        );
        assert!(sw.source.contains("0, 2.5, 5, 7.5, 10, 12.5 degrees"));
        let limited = terrain_sweep(
            &root(),
            &terrain_figure(),
            &Options {
                limit: Some(2),
                ..opts
            },
        )
        .unwrap();
        assert_eq!(limited.points.len(), 2);
    }
}
