//! `cargo xtask reproduce-figures`: reruns the paper's sweeps (Figs. 7-9) through the whole
//! pipeline in parallel and writes, per figure, the CSV data, the 2x3 plot (PNG and SVG) and,
//! for the default walk, torque and ZMP time series and a stick-figure animation, then
//! `report.md` with the paper's claims beside the measured numbers.
//!
//! Everything written to files is a function of the inputs alone (no times, no thread
//! counts): the data files are byte-identical whatever `--jobs` is. Timing goes to stdout.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, anyhow, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use walkspec_gait::{Phase, WalkParams};
use walkspec_pipeline::{
    HipMode, Inputs, PipelineError, PointOutcome, Results, SweepPoint, SweepSpec, expand, run,
    run_sweep,
};

use crate::anim::{self, Motion};
use crate::golden;
use crate::plots::{self, Cycle};
use crate::report::{self, FigureRows, SetReport};
use crate::rows::{self, Detail, JOINTS, Measured, PARAMS, Row, short};

/// The figures, in order.
pub(crate) const FIGURES: [&str; 3] = ["fig7", "fig8", "fig9"];

/// The title of each figure's plots and of its line in report.md's settings, by sweep name.
/// Presentation lives here, not in the sweep files (`fixtures/sweeps/*.ron` say what to run).
const TITLES: [(&str, &str); 3] = [
    ("fig7", "Fig. 7: foot clearance H_ao"),
    ("fig8", "Fig. 8: hip height (H_hmax, H_hmin)"),
    ("fig9", "Fig. 9: foot slopes q_b, q_f"),
];

/// The title of the figure whose sweep is `name` ([`TITLES`]).
fn title_of(name: &str) -> anyhow::Result<&'static str> {
    TITLES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| anyhow!("no plot title for the sweep `{name}` (see TITLES in figures.rs)"))
}

/// A gait set: how the sweep points' walks are read, and the suffix of its files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GaitSet {
    /// Appended to the figure's name in file names (`fig7` + `_paper`).
    pub(crate) suffix: &'static str,
    /// Heading in the report.
    pub(crate) title: &'static str,
    /// The paper's timing ([`WalkParams::paper_timing`]) instead of the walk's own.
    paper: bool,
}

/// The default (consistent) gait, then the paper's simultaneous timing.
pub(crate) const SETS: [GaitSet; 2] = [
    GaitSet {
        suffix: "",
        title: "Default gait: sequential heel-toe, pivot-aware margin",
        paper: false,
    },
    GaitSet {
        suffix: "_paper",
        title: "The paper's timing: simultaneous pivots, sole-hull margin",
        paper: true,
    },
];

impl GaitSet {
    /// The point as this set runs it.
    fn apply(&self, p: &SweepPoint) -> SweepPoint {
        let mut p = p.clone();
        if self.paper {
            p.walk = p.walk.paper_timing();
        }
        p
    }
}

/// What to run and where to write it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Options {
    /// Only this figure (`fig7`, `fig8`, `fig9`), or all.
    pub(crate) only: Option<String>,
    /// Output folder (created if missing).
    pub(crate) out: PathBuf,
    /// Worker threads (None: one per core).
    pub(crate) jobs: Option<usize>,
    /// Also run the dense sweeps.
    pub(crate) dense: bool,
    /// Keep only the first `n` points of each expanded sweep (tests).
    pub(crate) limit: Option<usize>,
    /// Show the progress bar on stderr.
    pub(crate) progress: bool,
}

/// One figure's sweep, loaded and expanded.
#[derive(Debug, Clone)]
struct Sweep {
    name: String,
    title: String,
    points: Vec<SweepPoint>,
    dense: Vec<SweepPoint>,
}

/// What a run wrote and how long it took.
#[derive(Debug, Clone)]
pub(crate) struct Summary {
    /// Files written, in order.
    pub(crate) files: Vec<PathBuf>,
    /// Per figure: name, points, failed points (sweep and dense together).
    pub(crate) figures: Vec<(String, usize, usize)>,
    /// The claims of each gait set (in [`SETS`] order), with the set's title.
    pub(crate) claims: Vec<(&'static str, report::Claim)>,
    /// report.md as a run without `--dense` writes it (the golden report).
    pub(crate) report_plain: String,
    /// Sweep points run.
    pub(crate) points: usize,
    /// [s] Wall time of the sweep points alone.
    pub(crate) sweep_seconds: f64,
    /// [s] Wall time of everything.
    pub(crate) total_seconds: f64,
    /// Worker threads used.
    pub(crate) threads: usize,
    /// [s] Wall time per stage.
    pub(crate) stages: Vec<(&'static str, f64)>,
    /// [s] Time of each drawing task.
    pub(crate) drawn: Vec<(String, f64)>,
}

/// Reads and expands `fixtures/sweeps/<name>.ron`; errors name the file, line and column.
fn load_sweep(root: &Path, name: &str, opts: &Options) -> anyhow::Result<Sweep> {
    let path = root
        .join("fixtures")
        .join("sweeps")
        .join(format!("{name}.ron"));
    let text = fs::read_to_string(&path)
        .with_context(|| format!("cannot read the sweep file {}", path.display()))?;
    let spec = parse_sweep(&path, &text)?;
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
        name: name.to_string(),
        title: title_of(name)?.to_string(),
        points,
        dense,
    })
}

/// Parses a sweep document, naming the file (and line and column for syntax errors).
pub(crate) fn parse_sweep(path: &Path, text: &str) -> anyhow::Result<SweepSpec> {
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

/// The five paper parameters of a walk, read by their serialized (paper) names so this
/// stays right whatever the Rust field names are.
pub(crate) fn walk_params(walk: &WalkParams) -> anyhow::Result<[f64; 5]> {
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
fn to_row(outcome: &PointOutcome) -> anyhow::Result<Row> {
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
                    base: s.base_deviation,
                    events: s.tracking.worst_event_offset(),
                    cop: s.tracking.cop.fraction(),
                    torque: s.tracking.worst_torque_disagreement(),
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
pub(crate) fn locate_peak(row: &Row, quantity: usize, joint: usize) -> Option<String> {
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

/// One steady cycle (2 T_c from the steady window's start) of a run.
fn cycle_of(results: &Results, step: f64) -> Cycle {
    let start = results.steady_window.0;
    let end = (start + 2.0 * step).min(results.steady_window.1.max(start + 2.0 * step));
    let inside = |t: f64| t >= start - 1e-9 && t <= end + 1e-9;
    let sim = &results.simulation;
    let mut c = Cycle {
        start,
        t: Vec::new(),
        tau: Vec::new(),
        cop: Vec::new(),
        t_plan: Vec::new(),
        zmp: Vec::new(),
        support: Vec::new(),
    };
    for (k, &t) in sim.t.iter().enumerate() {
        if inside(t) {
            c.t.push(t);
            c.tau.push(sim.tau[k]);
            c.cop.push(sim.cop_x[k]);
        }
    }
    for s in &results.trajectory.samples {
        if inside(s.t) {
            c.t_plan.push(s.t);
            c.zmp.push(s.zmp_x);
            c.support.push(s.support);
        }
    }
    c
}

fn write(path: &Path, text: &str, files: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    files.push(path.to_path_buf());
    Ok(())
}

/// The report's settings list; `dense`: name the dense sweeps' sizes (when they ran).
fn settings_text(base: &Inputs, sweeps: &[Sweep], dense: bool) -> anyhow::Result<String> {
    let w = &base.walk;
    let p = walk_params(w)?;
    let mut s = format!(
        "- Robot: `Biped::huang1999()` (Table 1); ground: `Ground::huang1999()`; simulation: \
         `SimParams::default()` ({:?}).\n- Default walk `WalkParams::huang1999()`: \
         H_ao = {} m, H_hmax = {} m, H_hmin = {} m, q_b = {} rad, q_f = {} rad \
         (full walk: `{}`).\n- Specifications over the steady steps (start and stop steps \
         excluded), larger of the two legs.\n",
        base.sim,
        short(p[0]),
        short(p[1]),
        short(p[2]),
        short(p[3]),
        short(p[4]),
        ron::to_string(w)?
    );
    for sw in sweeps {
        s.push_str(&format!(
            "- `fixtures/sweeps/{}.ron` ({}): {} points{}.\n",
            sw.name,
            sw.title,
            sw.points.len(),
            if !dense || sw.dense.is_empty() {
                String::new()
            } else {
                format!(", dense {} points", sw.dense.len())
            }
        ));
    }
    Ok(s)
}

/// Runs the reproduction: see the module docs. The stages, in order: [`select_sweeps`],
/// [`run_points`] (the default walk, every sweep point and the animation), [`figures_of`],
/// [`claims_of`], [`write_data`] (CSVs and report.md), [`draw`] (the plots).
pub(crate) fn reproduce(root: &Path, opts: &Options) -> anyhow::Result<Summary> {
    let started = Instant::now();
    if opts.jobs == Some(0) {
        bail!("--jobs 0 is invalid: must be at least 1");
    }
    let sweeps = select_sweeps(root, opts)?;
    fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create the output folder {}", opts.out.display()))?;
    let base = Inputs::huang1999();
    let threads = opts.jobs.unwrap_or_else(rayon::current_num_threads);
    let all = all_points(&sweeps);
    let ran = run_points(&base, &all, opts, threads)?;

    let mut stages = vec![
        ("default walk", ran.default_seconds),
        ("sweep points", ran.sweep_seconds),
    ];
    if threads < 2 {
        stages.push(("animation", ran.gif_seconds));
    }
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, stages: &mut Vec<(&'static str, f64)>| {
        stages.push((name, clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };

    let figs = figures_of(&sweeps, &ran.outcomes)?;
    let set_claims = claims_of(&figs);
    let claims: Vec<(&'static str, report::Claim)> = SETS
        .iter()
        .zip(&set_claims)
        .flat_map(|(set, cs)| cs.iter().map(|c| (set.title, c.clone())))
        .collect();
    lap("claims", &mut stages);

    let data = write_data(&opts.out, &base, &sweeps, &figs, &set_claims)?;
    let mut files = data.files;
    let mut drawn = vec![("walk.gif".to_string(), ran.gif_seconds)];
    let (drawings, timings) = draw(&opts.out, &ran.default, &base, &figs, threads)?;
    drawn.extend(timings);
    files.extend(drawings);
    files.extend([opts.out.join("walk.gif"), opts.out.join("walk_still.png")]);
    lap("plots", &mut stages);
    Ok(Summary {
        files,
        figures: data.figures,
        claims,
        report_plain: data.report_plain,
        points: all.len(),
        sweep_seconds: ran.sweep_seconds,
        total_seconds: started.elapsed().as_secs_f64(),
        threads,
        stages,
        drawn,
    })
}

/// The sweeps `--only` selects (all by default), loaded and expanded.
fn select_sweeps(root: &Path, opts: &Options) -> anyhow::Result<Vec<Sweep>> {
    let names: Vec<&str> = match &opts.only {
        Some(only) => {
            let Some(name) = FIGURES.iter().find(|f| **f == only.as_str()) else {
                bail!("--only {only} is not a figure: expected one of fig7, fig8, fig9");
            };
            vec![*name]
        }
        None => FIGURES.to_vec(),
    };
    names.iter().map(|n| load_sweep(root, n, opts)).collect()
}

/// Every point of every figure of both gait sets, set by set, figure by figure, the dense
/// points after the figure's own: one parallel run balances the load best.
fn all_points(sweeps: &[Sweep]) -> Vec<SweepPoint> {
    SETS.iter()
        .flat_map(|set| {
            sweeps
                .iter()
                .flat_map(move |s| s.points.iter().chain(&s.dense).map(move |p| set.apply(p)))
        })
        .collect()
}

/// What [`run_points`] computed, and how long it took.
struct Ran {
    /// The default walk's run (the animation's and the time series' source).
    default: Results,
    /// One outcome per point of [`all_points`], in its order.
    outcomes: Vec<PointOutcome>,
    /// [s] Wall times of the default walk, the sweep points and the animation.
    default_seconds: f64,
    sweep_seconds: f64,
    gif_seconds: f64,
}

/// Runs the default walk, then every sweep point on `threads` workers with a progress bar;
/// writes the animation of the default walk (`walk.gif`, `walk_still.png`), beside the
/// sweep on its own thread when there are two or more workers (so it costs no wall time).
fn run_points(
    base: &Inputs,
    all: &[SweepPoint],
    opts: &Options,
    threads: usize,
) -> anyhow::Result<Ran> {
    let bar = if opts.progress {
        ProgressBar::with_draw_target(Some(all.len() as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} points {elapsed}")
            .map_err(|e| anyhow!("{e}"))?
            .progress_chars("=> "),
    );
    bar.set_prefix("sweeps");

    // The default walk first: the animation needs it.
    let default_start = Instant::now();
    let default = run(base).map_err(|e| anyhow!("the default walk failed: {e}"))?;
    let default_seconds = default_start.elapsed().as_secs_f64();
    let gif = opts.out.join("walk.gif");
    let still = opts.out.join("walk_still.png");
    // The still: mid single support of the first steady step.
    let still_at =
        default.steady_window.0 + 0.5 * (base.walk.step_period + base.walk.double_support);
    plots::register_font()?;
    let animate = || -> anyhow::Result<f64> {
        let t0 = Instant::now();
        let motion = Motion {
            t: default.simulation.t.clone(),
            q: default.simulation.q.clone(),
            force: default.simulation.contact_force.clone(),
        };
        anim::write_gif(&gif, &still, still_at, &base.robot, &motion)?;
        Ok(t0.elapsed().as_secs_f64())
    };

    let sweep_start = Instant::now();
    let (outcomes, gif_seconds) = std::thread::scope(|scope| {
        let side = (threads >= 2).then(|| scope.spawn(animate));
        let outcomes = run_sweep(all, base, Some(threads), &|n| bar.set_position(n as u64));
        let gif_seconds = match side {
            Some(handle) => handle
                .join()
                .map_err(|_| anyhow!("the animation thread panicked"))
                .and_then(|r| r),
            None => Err(anyhow!("not run yet")),
        };
        (outcomes, gif_seconds)
    });
    let sweep_seconds = sweep_start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let gif_seconds = match gif_seconds {
        Ok(secs) => secs,
        Err(_) if threads < 2 => animate()?,
        Err(e) => return Err(e),
    };
    Ok(Ran {
        default,
        outcomes,
        default_seconds,
        sweep_seconds,
        gif_seconds,
    })
}

/// The outcomes of [`all_points`] as rows, one [`Fig`] per gait set and figure.
fn figures_of<'a>(sweeps: &'a [Sweep], outcomes: &[PointOutcome]) -> anyhow::Result<Vec<Fig<'a>>> {
    let rows_of = |outcomes: &[PointOutcome]| -> anyhow::Result<Vec<Row>> {
        outcomes.iter().map(to_row).collect()
    };
    let mut figs = Vec::new();
    let mut offset = 0;
    for set in &SETS {
        for sw in sweeps {
            let (n, m) = (sw.points.len(), sw.dense.len());
            figs.push(Fig {
                set: *set,
                sweep: sw,
                rows: rows_of(&outcomes[offset..offset + n])?,
                dense: rows_of(&outcomes[offset + n..offset + n + m])?,
            });
            offset += n + m;
        }
    }
    Ok(figs)
}

/// The claims of each gait set (in [`SETS`] order), with the peaks located from the points'
/// details.
fn claims_of(figs: &[Fig<'_>]) -> Vec<Vec<report::Claim>> {
    let locate = |row: &Row, quantity: usize, joint: usize| locate_peak(row, quantity, joint);
    SETS.iter()
        .map(|set| report::claims(&set_rows(figs, set), &locate))
        .collect()
}

/// The figures of one gait set, as the report reads them.
fn set_rows<'f>(figs: &'f [Fig<'_>], set: &GaitSet) -> Vec<FigureRows<'f>> {
    figs.iter()
        .filter(|f| f.set == *set)
        .map(Fig::figure_rows)
        .collect()
}

/// What [`write_data`] wrote.
struct Data {
    /// The files written, and the plots' files to come (in the listing's order).
    files: Vec<PathBuf>,
    /// Per figure: name, points, failed points.
    figures: Vec<(String, usize, usize)>,
    /// report.md as a run without `--dense` writes it (what `fixtures/golden/` keeps).
    report_plain: String,
}

/// Writes the data files (one CSV per figure and set, and per dense sweep) and report.md
/// (cheap, serial).
fn write_data(
    out: &Path,
    base: &Inputs,
    sweeps: &[Sweep],
    figs: &[Fig<'_>],
    set_claims: &[Vec<report::Claim>],
) -> anyhow::Result<Data> {
    let mut files = Vec::new();
    let mut figures = Vec::new();
    for fig in figs {
        let name = &fig.name();
        let with_hip = fig.sweep.name == "fig9";
        let stem = out.join(name);
        write(
            &stem.with_extension("csv"),
            &rows::to_csv(&fig.rows, with_hip)?,
            &mut files,
        )?;
        files.extend([stem.with_extension("png"), stem.with_extension("svg")]);
        if !fig.dense.is_empty() {
            let dstem = out.join(format!("{name}_dense"));
            write(
                &dstem.with_extension("csv"),
                &rows::to_csv(&fig.dense, with_hip)?,
                &mut files,
            )?;
            files.extend([dstem.with_extension("png"), dstem.with_extension("svg")]);
        }
        let failed = fig
            .rows
            .iter()
            .chain(&fig.dense)
            .filter(|r| r.outcome.is_err())
            .count();
        figures.push((name.clone(), fig.rows.len() + fig.dense.len(), failed));
    }
    let set_reports: Vec<SetReport<'_>> = SETS
        .iter()
        .zip(set_claims)
        .map(|(set, claims)| SetReport {
            title: set.title,
            suffix: set.suffix,
            figures: set_rows(figs, set),
            claims,
        })
        .collect();
    let md = report::markdown(&set_reports, &settings_text(base, sweeps, true)?);
    write(&out.join("report.md"), &md, &mut files)?;
    let report_plain = report::markdown(&set_reports, &settings_text(base, sweeps, false)?);
    Ok(Data {
        files,
        figures,
        report_plain,
    })
}

/// [s] The time of each named task.
type Timings = Vec<(String, f64)>;

/// Draws the plots in parallel on `threads` workers, one task per file group: the default
/// walk's torque and ZMP time series over one steady cycle, and every figure's grid. Returns
/// the files written and each task's time.
fn draw(
    out: &Path,
    default: &Results,
    base: &Inputs,
    figs: &[Fig<'_>],
    threads: usize,
) -> anyhow::Result<(Vec<PathBuf>, Timings)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| anyhow!("cannot start {threads} worker threads: {e}"))?;
    let cycle = cycle_of(default, base.walk.step_period);
    let torque_stem = out.join("torques_cycle");
    let zmp_stem = out.join("zmp_cycle");
    type Task<'t> = (String, Box<dyn Fn() -> anyhow::Result<()> + Sync + 't>);
    let mut tasks: Vec<Task<'_>> = Vec::new();
    tasks.push((
        "torques_cycle".into(),
        Box::new(|| plots::torque_series(&torque_stem, &cycle)),
    ));
    tasks.push((
        "zmp_cycle".into(),
        Box::new(|| plots::zmp_series(&zmp_stem, &cycle)),
    ));
    for fig in figs {
        let stem = out.join(fig.name());
        let title = fig.title();
        tasks.push((
            fig.name(),
            Box::new(move || plots::bar_grid(&stem, &title, &fig.rows)),
        ));
        if !fig.dense.is_empty() {
            let dstem = out.join(format!("{}_dense", fig.name()));
            let title = format!("{} (dense)", fig.title());
            tasks.push((
                format!("{}_dense", fig.name()),
                Box::new(move || plots::curve_grid(&dstem, &title, &fig.dense)),
            ));
        }
    }
    let drawn = pool.install(|| {
        tasks
            .par_iter()
            .map(|(name, task)| {
                let t0 = Instant::now();
                task().map(|()| (name.clone(), t0.elapsed().as_secs_f64()))
            })
            .collect::<anyhow::Result<Vec<(String, f64)>>>()
    })?;
    drop(tasks);
    let files = vec![
        torque_stem.with_extension("png"),
        torque_stem.with_extension("svg"),
        zmp_stem.with_extension("png"),
        zmp_stem.with_extension("svg"),
    ];
    Ok((files, drawn))
}

/// One figure of one gait set: its sweep and rows.
struct Fig<'a> {
    set: GaitSet,
    sweep: &'a Sweep,
    rows: Vec<Row>,
    dense: Vec<Row>,
}

impl Fig<'_> {
    /// `fig7`, `fig7_paper`, ...: the stem of its files.
    fn name(&self) -> String {
        format!("{}{}", self.sweep.name, self.set.suffix)
    }

    /// The plot title: the sweep's, with the paper's timing named.
    fn title(&self) -> String {
        if self.set.paper {
            format!("{} (paper timing)", self.sweep.title)
        } else {
            self.sweep.title.clone()
        }
    }

    fn figure_rows(&self) -> FigureRows<'_> {
        FigureRows {
            name: &self.sweep.name,
            rows: &self.rows,
        }
    }
}

/// The command: runs [`reproduce`] and prints the summary table and where everything went.
pub(crate) fn command(root: &Path, flags: &crate::flags::ReproduceFigures) -> anyhow::Result<()> {
    let out = if flags.out.is_absolute() {
        flags.out.clone()
    } else {
        root.join(&flags.out)
    };
    let opts = Options {
        only: flags.only.clone(),
        out,
        jobs: flags.jobs,
        dense: flags.dense || flags.bless,
        limit: None,
        progress: true,
    };
    let s = reproduce(root, &opts)?;
    println!("figure  points  failed");
    for (name, points, failed) in &s.figures {
        println!("{name:<6}  {points:>6}  {failed:>6}");
    }
    println!();
    println!("claim                                                              verdict");
    for (set, c) in &s.claims {
        let tag = if set.starts_with("The paper") {
            " (paper)"
        } else {
            ""
        };
        let mut text = format!("{}{tag} {}", c.figure, c.claim);
        if text.len() > 66 {
            text.truncate(63);
            text.push_str("...");
        }
        println!("{text:<66} {}", c.verdict.text());
    }
    println!();
    println!("wrote {} files to {}:", s.files.len(), opts.out.display());
    for f in &s.files {
        println!("  {}", f.strip_prefix(&opts.out).unwrap_or(f).display());
    }
    println!(
        "{} sweep points in {:.2} s on {} thread(s) ({:.1} points/s); total wall time {:.2} s",
        s.points,
        s.sweep_seconds,
        s.threads,
        s.points as f64 / s.sweep_seconds.max(1e-9),
        s.total_seconds
    );
    let stages: Vec<String> = s
        .stages
        .iter()
        .map(|(name, secs)| format!("{name} {secs:.2} s"))
        .collect();
    println!("stages: {}", stages.join(", "));
    let drawn: Vec<String> = s
        .drawn
        .iter()
        .map(|(name, secs)| format!("{name} {secs:.2} s"))
        .collect();
    println!("drawing: {}", drawn.join(", "));
    if flags.bless {
        let changed = golden::bless(root, &s.files, &s.report_plain)?;
        if changed.is_empty() {
            println!(
                "bless: the golden files and {} were already up to date",
                golden::RESULTS
            );
        } else {
            println!("bless: rewrote {}", changed.join(", "));
        }
    } else if flags.check {
        let t0 = Instant::now();
        let report = opts.only.is_none().then_some(s.report_plain.as_str());
        let (problems, compared) = golden::check(root, &s.files, report)?;
        if !problems.is_empty() {
            for p in &problems {
                eprintln!("{p}");
            }
            bail!(
                "golden check failed: {} difference(s) from {} (tolerance: relative {:e}, \
                 absolute {:e}); if the change is intended, run `cargo xtask reproduce-figures \
                 --bless` and commit the files with the reason",
                problems.len(),
                golden::DIR,
                golden::REL_TOL,
                golden::ABS_TOL
            );
        }
        println!(
            "check: {compared} files agree with {}{} ({:.2} s)",
            golden::DIR,
            if opts.dense {
                ""
            } else {
                " (dense CSVs not run: add --dense)"
            },
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder under the system temp dir, unique to this process and `tag`.
    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    fn root() -> PathBuf {
        crate::project_root()
    }

    fn options(out: PathBuf, jobs: usize) -> Options {
        Options {
            only: None,
            out,
            jobs: Some(jobs),
            dense: true,
            limit: Some(2),
            progress: false,
        }
    }

    fn starts_with(path: &Path, magic: &[u8]) -> bool {
        fs::read(path).is_ok_and(|b| b.starts_with(magic))
    }

    /// Two points of every sweep (and of every dense sweep), end to end through the command's
    /// own code path, with 1 and then 2 worker threads.
    #[test]
    fn reduced_reproduction_writes_everything_and_is_thread_count_independent() {
        let one = scratch("figures-1");
        let two = scratch("figures-2");
        let s1 = reproduce(&root(), &options(one.clone(), 1)).unwrap();
        let s2 = reproduce(&root(), &options(two.clone(), 2)).unwrap();
        assert_eq!(
            s1.points, 24,
            "2 points x (sweep + dense) x 3 figures x 2 gait sets"
        );
        assert_eq!(s1.files.len(), s2.files.len());
        for name in FIGURES
            .iter()
            .flat_map(|f| SETS.map(|set| format!("{f}{}", set.suffix)))
        {
            let fig9 = name.starts_with("fig9");
            for stem in [name.to_string(), format!("{name}_dense")] {
                let csv = one.join(format!("{stem}.csv"));
                let text = fs::read_to_string(&csv).unwrap();
                let mut reader = csv::Reader::from_reader(text.as_bytes());
                let head: Vec<String> =
                    reader.headers().unwrap().iter().map(String::from).collect();
                assert_eq!(head, rows::header(fig9), "{stem}");
                let records: Vec<csv::StringRecord> =
                    reader.records().collect::<Result<_, _>>().unwrap();
                assert_eq!(records.len(), 2, "{stem}: one row per point");
                let status = head.len() - 1;
                for r in &records {
                    assert_eq!(r.len(), head.len());
                    if &r[status] == "ok" {
                        // Every number of a successful row parses and is finite.
                        for field in r.iter().skip(if fig9 { 2 } else { 1 }).take(status - 2) {
                            assert!(field.parse::<f64>().unwrap().is_finite(), "{stem}: {field}");
                        }
                    }
                }
                // The same values as the golden files' first two points.
                let golden =
                    fs::read_to_string(root().join(golden::DIR).join(format!("{stem}.csv")))
                        .unwrap();
                let d =
                    golden::compare_csv(&format!("{stem}.csv"), &golden, &text, Some(2)).unwrap();
                assert!(
                    d.is_empty(),
                    "differs from {}:\n{}",
                    golden::DIR,
                    d.join("\n")
                );
                // Byte-identical data whatever the thread count.
                let other = fs::read(two.join(format!("{stem}.csv"))).unwrap();
                assert_eq!(
                    text.as_bytes(),
                    &other[..],
                    "{stem}.csv differs between 1 and 2 jobs"
                );
                assert!(starts_with(
                    &one.join(format!("{stem}.png")),
                    b"\x89PNG\r\n\x1a\n"
                ));
                assert!(starts_with(&one.join(format!("{stem}.svg")), b"<svg"));
            }
        }
        for stem in ["torques_cycle", "zmp_cycle"] {
            assert!(starts_with(
                &one.join(format!("{stem}.png")),
                b"\x89PNG\r\n\x1a\n"
            ));
            assert!(starts_with(&one.join(format!("{stem}.svg")), b"<svg"));
        }
        assert!(starts_with(&one.join("walk.gif"), b"GIF89a"));
        assert!(starts_with(&one.join("walk_still.png"), b"\x89PNG"));
        let report = fs::read_to_string(one.join("report.md")).unwrap();
        assert_eq!(
            report.as_bytes(),
            &fs::read(two.join("report.md")).unwrap()[..]
        );
        assert!(report.contains("| figure | claim | rule | measured | verdict |"));
        for set in SETS {
            assert!(
                report.contains(&format!("## {}", set.title)),
                "{}",
                set.title
            );
        }
        assert!(report.contains("### Did the simulated robot walk the plan?"));
        for f in &s1.files {
            assert!(f.is_file(), "{} listed but missing", f.display());
        }
        let _ = fs::remove_dir_all(&one);
        let _ = fs::remove_dir_all(&two);
    }

    #[test]
    fn bad_sweep_files_are_clear_errors() {
        let path = Path::new("fixtures/sweeps/bad.ron");
        let err = parse_sweep(path, "(\n  name: \"x\",\n  set: 3,\n)").unwrap_err();
        let msg = format!("{err:#}");
        assert!(msg.starts_with("fixtures/sweeps/bad.ron:3:"), "{msg}");
        let err = parse_sweep(
            path,
            "(name: \"x\", series: [(label: \"a\", points: [{\"H_zz\": 1.0}])])",
        )
        .unwrap_err();
        let msg = format!("{err:#}");
        assert!(msg.contains("bad.ron") && msg.contains("H_zz"), "{msg}");
        // A missing file names the path.
        let missing = scratch("no-root");
        let opts = options(scratch("unused"), 1);
        let err = load_sweep(&missing, "fig7", &opts).unwrap_err();
        let msg = format!("{err:#}");
        assert!(
            msg.contains("fixtures/sweeps/fig7.ron") && msg.contains("cannot read"),
            "{msg}"
        );
        let mut opts = options(scratch("unused"), 1);
        opts.only = Some("fig6".into());
        assert!(format!("{:#}", reproduce(&root(), &opts).unwrap_err()).contains("fig6"));
        opts.only = None;
        opts.jobs = Some(0);
        assert!(format!("{:#}", reproduce(&root(), &opts).unwrap_err()).contains("--jobs 0"));
    }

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

    #[test]
    fn error_type_of_the_pipeline_crosses_threads() {
        fn check<T: Send + Sync + 'static>() {}
        check::<PipelineError>();
        check::<anyhow::Error>();
    }
}
