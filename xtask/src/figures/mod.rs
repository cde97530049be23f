//! `cargo xtask reproduce-figures`: reruns the paper's sweeps (Figs. 7-9) and the terrain
//! figure (the stairs and ramp fixtures at other rises and slopes, default gait only) through
//! the whole pipeline in one parallel run and writes, per figure, the CSV data, the 2x3 plot
//! (PNG and SVG) and, for the default walk, torque and ZMP time series and a stick-figure
//! animation, then `report.md` with the paper's (and issue 16's) claims beside the measured
//! numbers.
//!
//! Everything written to files is a function of the inputs alone (no times, no thread
//! counts): the data files are byte-identical whatever `--jobs` is. Timing goes to stdout.
//!
//! The stages of [`reproduce`] live one per file: `sweeps` (the sweep files, and the terrain
//! figure's points built from the walk fixtures), `run` (running every point), `sets` (the
//! figures, which gait sets run each, and the figures and report parts made of the outcomes),
//! `outcome` (an outcome as a CSV row), `data` (the CSVs and report.md), `draw` (the plots);
//! `command` prints the summary and wires the golden check and bless.

mod command;
mod data;
mod draw;
mod outcome;
mod run;
mod sets;
mod sweeps;

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use walkspec_pipeline::Inputs;

use crate::report;

pub(crate) use command::command;
use data::write_data;
use draw::draw;
use run::run_points;
pub(crate) use sets::{FIGURES, OWN_CLAIMS, SET_CLAIMS, SETS, Sets};
use sets::{all_points, claims_of, figures_of, parts};
use sweeps::select_sweeps;

/// What to run and where to write it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Options {
    /// Only this figure (`fig7`, `fig8`, `fig9`, `terrain`), or all.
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

/// What a run wrote and how long it took.
#[derive(Debug, Clone)]
pub(crate) struct Summary {
    /// Files written, in order.
    pub(crate) files: Vec<PathBuf>,
    /// Per figure: name, points, failed points (sweep and dense together).
    pub(crate) figures: Vec<(String, usize, usize)>,
    /// The claims of each part of the report (the gait sets in [`SETS`] order, then the
    /// default-only figures), with the part's title.
    pub(crate) claims: Vec<(String, report::Claim)>,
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

/// Runs the reproduction: see the module docs. The stages, in order: [`select_sweeps`],
/// [`run_points`] (the default walk, every sweep point and the animation), [`figures_of`],
/// [`parts`] and their [`claims_of`], [`write_data`] (CSVs and report.md), [`draw`] (the
/// plots).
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

    // The default walk and the animation ran after the sweep (one worker) or beside it.
    let mut stages = if threads < 2 {
        vec![
            ("sweep points", ran.sweep_seconds),
            ("default walk", ran.default_seconds),
            ("animation", ran.gif_seconds),
        ]
    } else {
        vec![
            ("sweep points", ran.sweep_seconds),
            ("default walk (beside the sweep)", ran.default_seconds),
        ]
    };
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, stages: &mut Vec<(&'static str, f64)>| {
        stages.push((name, clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };

    let figs = figures_of(&sweeps, &ran.outcomes)?;
    let parts = parts(&figs);
    let part_claims = claims_of(&parts);
    let claims: Vec<(String, report::Claim)> = parts
        .iter()
        .zip(&part_claims)
        .flat_map(|(part, cs)| cs.iter().map(|c| (part.title.clone(), c.clone())))
        .collect();
    lap("claims", &mut stages);

    let default_walked =
        walkspec_pipeline::walked_values(&ran.default.base_deviation, &ran.default.tracking);
    let data = write_data(
        &opts.out,
        &base,
        &sweeps,
        &figs,
        &parts,
        &part_claims,
        &default_walked,
    )?;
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

#[cfg(test)]
mod tests {
    use super::sweeps::{load_sweep, parse_sweep};
    use super::*;
    use crate::{golden, rows};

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

    /// One CSV of a reduced run in `one` (1 job): its header, its rows (every number of a
    /// successful row parses and is finite), the golden file's first two points, the same
    /// bytes as the run in `two` (2 jobs), and its plots.
    fn check_csv(one: &Path, two: &Path, stem: &str, fig: &sets::Figure) {
        let csv = one.join(format!("{stem}.csv"));
        let text = fs::read_to_string(&csv).unwrap();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let head: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(
            head,
            rows::header(fig.hip_column, fig.swept_columns),
            "{stem}"
        );
        let records: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>().unwrap();
        assert_eq!(records.len(), 2, "{stem}: one row per point");
        let status = head.len() - 1;
        let labels = 1 + usize::from(fig.hip_column);
        let swept = fig.swept_columns.len();
        for r in &records {
            assert_eq!(r.len(), head.len());
            // The swept columns: one value at least, each a finite number.
            let values: Vec<&str> = r
                .iter()
                .skip(labels)
                .take(swept)
                .filter(|f| !f.is_empty())
                .collect();
            assert!(swept == 0 || !values.is_empty(), "{stem}: {r:?}");
            for v in values {
                assert!(v.parse::<f64>().unwrap().is_finite(), "{stem}: {v}");
            }
            if &r[status] == "ok" {
                // Every number of a successful row parses and is finite.
                for field in r.iter().skip(labels + swept).take(status - labels - swept) {
                    assert!(field.parse::<f64>().unwrap().is_finite(), "{stem}: {field}");
                }
            }
        }
        // The same values as the golden files' first two points.
        let golden =
            fs::read_to_string(root().join(golden::DIR).join(format!("{stem}.csv"))).unwrap();
        let d = golden::compare_csv(&format!("{stem}.csv"), &golden, &text, Some(2)).unwrap();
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

    /// Two points of every sweep (and of every dense sweep), end to end through the command's
    /// own code path, with 1 and then 2 worker threads.
    #[test]
    fn reduced_reproduction_writes_everything_and_is_thread_count_independent() {
        let one = scratch("figures-1");
        let two = scratch("figures-2");
        let s1 = reproduce(&root(), &options(one.clone(), 1)).unwrap();
        let s2 = reproduce(&root(), &options(two.clone(), 2)).unwrap();
        assert_eq!(
            s1.points, 26,
            "2 points x (sweep + dense) x 3 figures x 2 gait sets, and 2 terrain points"
        );
        assert_eq!(s1.files.len(), s2.files.len());
        for fig in &FIGURES {
            for set in SETS.iter().filter(|set| fig.runs_in(set)) {
                let name = format!("{}{}", fig.name, set.suffix);
                let dense = [format!("{name}_dense")];
                let stems =
                    std::iter::once(name.clone()).chain(dense.into_iter().filter(|_| fig.dense));
                for stem in stems {
                    check_csv(&one, &two, &stem, fig);
                }
            }
            if !fig.dense {
                assert!(!one.join(format!("{}_dense.csv", fig.name)).exists());
            }
            for set in SETS.iter().filter(|set| !fig.runs_in(set)) {
                let name = format!("{}{}", fig.name, set.suffix);
                assert!(!one.join(format!("{name}.csv")).exists(), "{name}.csv");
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
        // The terrain figure's own part, after the sets' (its claims undetermined: the two
        // points are the first two rises).
        let terrain = FIGURES
            .iter()
            .find(|f| f.sets == Sets::DefaultOnly)
            .unwrap();
        let at = report
            .find(&format!("## {} (`terrain.csv`)", terrain.part_title()))
            .unwrap();
        assert!(at > report.find(&format!("## {}", SETS[1].title)).unwrap());
        assert!(report[at..].contains(&format!("### {OWN_CLAIMS}")));
        assert!(
            report[at..].contains("#### terrain stairs (fixed hip), by rise (2 points, 0 failed)")
        );
        assert!(report[at..].contains(
            "| Terrain | climbing stairs (0.15 m rise) needs more knee power than level walking |"
        ));
        assert!(
            s1.claims
                .iter()
                .any(|(part, c)| *part == terrain.part_title() && c.figure == "Terrain")
        );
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
        let err = load_sweep(&missing, &FIGURES[0], &opts).unwrap_err();
        let msg = format!("{err:#}");
        assert!(
            msg.contains("fixtures/sweeps/fig7.ron") && msg.contains("cannot read"),
            "{msg}"
        );
        let mut opts = options(scratch("unused"), 1);
        opts.only = Some("fig6".into());
        let msg = format!("{:#}", reproduce(&root(), &opts).unwrap_err());
        assert!(
            msg.contains("fig6") && msg.contains("fig9, terrain"),
            "{msg}"
        );
        opts.only = None;
        opts.jobs = Some(0);
        assert!(format!("{:#}", reproduce(&root(), &opts).unwrap_err()).contains("--jobs 0"));
    }
}
