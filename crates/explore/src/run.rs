//! The exploration itself: screening (Latin hypercube, then NSGA-II) on the estimate, then
//! full simulation of the screened front, batch by batch through a [`Journal`].

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use walkspec_actuator::Motor;
use walkspec_gait::WalkParams;
use walkspec_pipeline::{Inputs, Workspace};

use crate::ExploreError;
use crate::design::latin_hypercube;
use crate::evaluate::{Fidelity, Outcome, evaluate};
use crate::front::pareto_front;
use crate::journal::Journal;
use crate::nsga2::{Evaluation, Nsga2, Settings, crowding_distance};
use crate::rng::SplitMix64;
use crate::space::{FIGURES, Limits, N_FIGURES, Objective, Space};

/// Candidates per journal batch of the space-filling design (what a stop can lose).
pub const DESIGN_BATCH: usize = 256;
/// Walks per journal batch of the simulated front.
pub const FRONT_BATCH: usize = 8;
/// The violation of a candidate that could not be evaluated: worse than any constraint's.
const FAILED: f64 = 1e9;

/// Which stage evaluated a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The space-filling design.
    Design,
    /// NSGA-II generation `g` (1-based).
    Generation(usize),
    /// The full simulation of a screened-front walk.
    Simulated,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stage::Design => f.write_str("design"),
            Stage::Generation(g) => write!(f, "generation {g}"),
            Stage::Simulated => f.write_str("simulated"),
        }
    }
}

/// One evaluated candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The island it belongs to (0-based).
    pub island: usize,
    /// The stage that evaluated it.
    pub stage: Stage,
    /// The explored parameters' values (order of [`Space::parameter_names`]), in their units.
    pub values: Vec<f64>,
    /// Its figures.
    pub outcome: Outcome,
    /// Sum of its constraint violations (0: feasible; see [`Limits::violations`]).
    pub violation: f64,
    /// What became of it, in words (`ok`, `infeasible: ...`, `failed: ...`, ...).
    pub status: String,
}

/// What [`explore`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Exploration {
    /// The explored parameters, sorted.
    pub names: Vec<String>,
    /// The objectives.
    pub objectives: Vec<Objective>,
    /// The constraints, resolved.
    pub limits: Limits,
    /// The base walk's estimated figures (when a constraint refers to them).
    pub base_figures: Option<[f64; N_FIGURES]>,
    /// Every evaluation, screening first (island by island, in evaluation order), then the
    /// simulated front walks.
    pub records: Vec<Record>,
    /// Indices into `records` of the final front: simulated walks that meet the constraints
    /// and that no other such walk dominates, sorted by the objectives (first objective
    /// first, best first).
    pub front: Vec<usize>,
}

/// Run options that are not part of the space (they do not change the result).
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Worker threads (`None`: one per core). Results are identical for any number.
    pub jobs: Option<usize>,
    /// Run only these islands' screening and stop (a cluster shard); `None`: everything.
    pub islands: Option<Vec<usize>>,
    /// Stop with [`ExploreError::Stopped`] after evaluating this many new batches (tests and
    /// time-boxed runs; journalled batches are free). `None`: run to the end.
    pub max_new_batches: Option<usize>,
}

/// Progress: evaluations done and the total expected (the front's size is an upper bound).
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

struct Runner<'a> {
    base: &'a Inputs,
    motors: &'a [Motor],
    journal: &'a mut dyn Journal,
    pool: Option<rayon::ThreadPool>,
    new_batches: usize,
    max_new_batches: Option<usize>,
    done: AtomicUsize,
    total: usize,
    progress: Progress<'a>,
}

impl Runner<'_> {
    /// Evaluates one batch (or reads it from the journal).
    fn batch(
        &mut self,
        key: &str,
        walks: &[Result<WalkParams, String>],
        fidelity: Fidelity,
    ) -> Result<Vec<Outcome>, ExploreError> {
        if let Some(o) = self.journal.load(key, walks.len())? {
            let d = self.done.fetch_add(walks.len(), Ordering::Relaxed) + walks.len();
            (self.progress)(d, self.total);
            return Ok(o);
        }
        if self.max_new_batches.is_some_and(|m| self.new_batches >= m) {
            return Err(ExploreError::Stopped {
                batches: self.new_batches,
            });
        }
        let (base, motors, done, total, progress) = (
            self.base,
            self.motors,
            &self.done,
            self.total,
            self.progress,
        );
        let work = |ws: &mut Workspace, w: &Result<WalkParams, String>| {
            let o = match w {
                Ok(walk) => evaluate(ws, base, walk, fidelity, motors),
                Err(e) => Outcome::failed(e.clone()),
            };
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            o
        };
        let outcomes: Vec<Outcome> = match &self.pool {
            Some(pool) => pool.install(|| {
                walks
                    .par_iter()
                    .map_init(|| Workspace::new(base), work)
                    .collect()
            }),
            None => {
                let mut ws = Workspace::new(base);
                walks.iter().map(|w| work(&mut ws, w)).collect()
            }
        };
        self.journal.store(key, &outcomes)?;
        self.new_batches += 1;
        Ok(outcomes)
    }
}

/// The base walk with the explored parameters `names` set to `values` (in their units).
pub(crate) fn walk_with(
    base: &WalkParams,
    names: &[String],
    values: &[f64],
) -> Result<WalkParams, String> {
    let mut walk = base.clone();
    for (name, &v) in names.iter().zip(values) {
        walk.set(name, v).map_err(|e| e.to_string())?;
    }
    Ok(walk)
}

/// The explored parameters' values at unit-cube point `x`: `min + x (max - min)` each (the
/// range's `max` exactly at `x >= 1`).
fn values_at(space: &Space, x: &[f64]) -> Vec<f64> {
    space
        .parameters
        .values()
        .zip(x)
        .map(|(&(lo, hi), &u)| if u >= 1.0 { hi } else { lo + u * (hi - lo) })
        .collect()
}

/// What judging a screened batch needs besides the runner.
struct Screening<'a> {
    space: &'a Space,
    base_walk: &'a WalkParams,
    names: &'a [String],
    objectives: &'a [Objective],
    limits: &'a Limits,
}

impl Screening<'_> {
    /// Screens the walks at unit-cube points `xs` as batch `key` of `island`'s `stage`,
    /// appends their records and returns the optimiser's view of them.
    fn batch(
        &self,
        runner: &mut Runner<'_>,
        key: &str,
        xs: &[Vec<f64>],
        (island, stage): (usize, Stage),
        records: &mut Vec<Record>,
    ) -> Result<Vec<Evaluation>, ExploreError> {
        let values: Vec<Vec<f64>> = xs.iter().map(|x| values_at(self.space, x)).collect();
        let walks: Vec<_> = values
            .iter()
            .map(|v| walk_with(self.base_walk, self.names, v))
            .collect();
        let outcomes = runner.batch(key, &walks, Fidelity::Screen)?;
        let mut evals = Vec::with_capacity(xs.len());
        for (values, o) in values.into_iter().zip(outcomes) {
            let e = judge(&o, self.objectives, self.limits);
            records.push(Record {
                island,
                stage,
                values,
                status: status_of(&o, self.limits, self.objectives),
                violation: e.violation,
                outcome: o,
            });
            evals.push(e);
        }
        Ok(evals)
    }
}

/// The objectives of record `i` as NSGA-II minimises them.
fn minimised(objectives: &[Objective], records: &[Record], i: usize) -> Vec<f64> {
    objectives
        .iter()
        .map(|o| o.minimised(records[i].outcome.figures[o.figure]))
        .collect()
}

/// The records among `candidates` that no other of them dominates (ascending).
fn front_of(objectives: &[Objective], records: &[Record], candidates: &[usize]) -> Vec<usize> {
    let objs: Vec<Vec<f64>> = candidates
        .iter()
        .map(|&i| minimised(objectives, records, i))
        .collect();
    let refs: Vec<&[f64]> = objs.iter().map(|v| v.as_slice()).collect();
    pareto_front(&refs)
        .into_iter()
        .map(|k| candidates[k])
        .collect()
}

/// The optimiser's view of an outcome.
fn judge(o: &Outcome, objectives: &[Objective], limits: &Limits) -> Evaluation {
    if o.failure.is_some() {
        return Evaluation {
            objectives: vec![0.0; objectives.len()],
            violation: FAILED,
        };
    }
    // An objective without a value (the electrical energy when no motor fits) counts as a
    // violation: the walk cannot be ranked on it.
    let undefined = objectives
        .iter()
        .filter(|ob| o.figures[ob.figure].is_nan())
        .count();
    Evaluation {
        objectives: objectives
            .iter()
            .map(|ob| ob.minimised(o.figures[ob.figure]))
            .collect(),
        violation: limits
            .violations(&o.figures, o.unfit_kinds)
            .iter()
            .sum::<f64>()
            + undefined as f64,
    }
}

fn status_of(o: &Outcome, limits: &Limits, objectives: &[Objective]) -> String {
    if let Some(f) = &o.failure {
        return format!("failed: {f}");
    }
    let names = limits.names();
    let undefined: Vec<String> = objectives
        .iter()
        .filter(|ob| o.figures[ob.figure].is_nan())
        .map(|ob| {
            format!(
                "{} undefined (no fitting motor with electrical data)",
                ob.name()
            )
        })
        .collect();
    let broken: Vec<&str> = limits
        .violations(&o.figures, o.unfit_kinds)
        .iter()
        .zip(&names)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, n)| n.as_str())
        .chain(undefined.iter().map(String::as_str))
        .collect();
    if broken.is_empty() {
        "ok".into()
    } else {
        format!("infeasible: {}", broken.join(", "))
    }
}

/// Runs the exploration of `space` with `base`'s robot, ground and settings (its walk is
/// replaced by the space's), judging motor fit against `motors`, through `journal`.
///
/// Errors: the base walk unusable, or an [`ExploreError::NothingFeasible`] when no screened
/// (or no simulated) walk meets the constraints, naming the constraint that removed the most.
pub fn explore(
    space: &Space,
    base: &Inputs,
    motors: &[Motor],
    journal: &mut dyn Journal,
    options: &Options,
    progress: Progress<'_>,
) -> Result<Exploration, ExploreError> {
    space.validate()?;
    let objectives = space.objectives()?;
    let base_walk = space.base_walk()?;
    let names = space.parameter_names();
    let s = space.screen;
    let islands: Vec<usize> = match &options.islands {
        Some(list) => list.clone(),
        None => (0..s.islands).collect(),
    };
    let population = Settings::with_population(s.population).population;
    let per_island = s.initial + s.generations * population;
    let total = islands.len() * per_island
        + if options.islands.is_some() {
            0
        } else {
            space.front.simulate
        };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.unwrap_or(0))
        .build()
        .ok();
    let mut runner = Runner {
        base,
        motors,
        journal,
        pool,
        new_batches: 0,
        max_new_batches: options.max_new_batches,
        done: AtomicUsize::new(0),
        total,
        progress,
    };

    // The base walk's figures, for OfBase limits.
    let base_figures = if Limits::needs_base(&space.constraints) {
        let o = runner.batch("base", &[Ok(base_walk.clone())], Fidelity::Screen)?;
        match &o[0].failure {
            Some(f) => {
                return Err(ExploreError::Inputs(format!(
                    "the base walk (needed by an OfBase constraint) cannot be evaluated: {f}"
                )));
            }
            None => Some(o[0].figures),
        }
    } else {
        None
    };
    let limits = Limits::resolve(&space.constraints, base_figures.as_ref())?;

    let mut records: Vec<Record> = Vec::new();
    let dims = names.len();
    let screening = Screening {
        space,
        base_walk: &base_walk,
        names: &names,
        objectives: &objectives,
        limits: &limits,
    };
    for &island in &islands {
        let mut rng = SplitMix64::stream(space.seed, island as u64);
        let design = latin_hypercube(s.initial, dims, &mut rng);
        let mut evals = Vec::with_capacity(design.len());
        for (c, chunk) in design.chunks(DESIGN_BATCH).enumerate() {
            evals.extend(screening.batch(
                &mut runner,
                &format!("i{island}-design-{c}"),
                chunk,
                (island, Stage::Design),
                &mut records,
            )?);
        }
        let mut opt = Nsga2::new(Settings::with_population(s.population), dims, rng);
        opt.seed(design, evals);
        for g in 1..=s.generations {
            let xs = opt.offspring();
            let evals = screening.batch(
                &mut runner,
                &format!("i{island}-g{g}"),
                &xs,
                (island, Stage::Generation(g)),
                &mut records,
            )?;
            opt.advance(xs, evals);
        }
    }
    if options.islands.is_some() {
        // A shard: its islands are screened and journalled; the front is the merge's.
        return Ok(Exploration {
            names,
            objectives,
            limits,
            base_figures,
            records,
            front: Vec::new(),
        });
    }

    // The screened front: feasible, non-dominated, one record per distinct walk.
    let screened = records.len();
    let mut seen = std::collections::HashSet::new();
    let feasible: Vec<usize> = (0..screened)
        .filter(|&i| records[i].outcome.failure.is_none() && records[i].violation <= 0.0)
        .filter(|&i| {
            seen.insert(
                records[i]
                    .values
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    if feasible.is_empty() {
        return Err(nothing_feasible(&records, &limits, false));
    }
    let mut chosen = front_of(&objectives, &records, &feasible);
    if chosen.len() > space.front.simulate {
        let evals: Vec<Evaluation> = chosen
            .iter()
            .map(|&i| Evaluation {
                objectives: minimised(&objectives, &records, i),
                violation: 0.0,
            })
            .collect();
        let erefs: Vec<&Evaluation> = evals.iter().collect();
        let order: Vec<usize> = (0..chosen.len()).collect();
        let crowd = crowding_distance(&order, &erefs);
        let mut by_crowd: Vec<usize> = order;
        by_crowd.sort_by(|&a, &b| crowd[b].total_cmp(&crowd[a]).then(a.cmp(&b)));
        by_crowd.truncate(space.front.simulate);
        by_crowd.sort_unstable();
        chosen = by_crowd.into_iter().map(|k| chosen[k]).collect();
    }

    // Simulate them.
    let walks: Vec<Result<WalkParams, String>> = chosen
        .iter()
        .map(|&i| walk_with(&base_walk, &names, &records[i].values))
        .collect();
    for (c, chunk) in walks.chunks(FRONT_BATCH).enumerate() {
        let outcomes = runner.batch(&format!("front-{c}"), chunk, Fidelity::Simulate)?;
        for (k, o) in outcomes.into_iter().enumerate() {
            let screened_of = chosen[c * FRONT_BATCH + k];
            let not_walked = space.front.require_walked && o.not_walked.is_some();
            let violation =
                judge(&o, &objectives, &limits).violation + if not_walked { 1.0 } else { 0.0 };
            let mut status = status_of(&o, &limits, &objectives);
            if o.failure.is_none() {
                let est = &records[screened_of].outcome.figures;
                let off: Vec<String> = objectives
                    .iter()
                    .filter_map(|ob| {
                        let (a, b) = (o.figures[ob.figure], est[ob.figure]);
                        let rel = (b - a) / a.abs().max(1e-12);
                        (rel.abs() > space.front.tolerance)
                            .then(|| format!("{} {:+.0} %", FIGURES[ob.figure], 100.0 * rel))
                    })
                    .collect();
                if !off.is_empty() {
                    status = format!(
                        "{status}; estimate off by more than {:.0} %: {}",
                        100.0 * space.front.tolerance,
                        off.join(", ")
                    );
                }
            }
            if let Some(n) = &o.not_walked {
                status = format!("{status}; did not walk the plan: {n}");
            }
            records.push(Record {
                island: records[screened_of].island,
                stage: Stage::Simulated,
                values: records[screened_of].values.clone(),
                outcome: o,
                violation,
                status,
            });
        }
    }

    // The final front, among the simulated walks that meet the constraints.
    let simulated: Vec<usize> = (screened..records.len())
        .filter(|&i| records[i].outcome.failure.is_none() && records[i].violation <= 0.0)
        .collect();
    if simulated.is_empty() {
        return Err(nothing_feasible(
            &records[screened..],
            &limits,
            space.front.require_walked,
        ));
    }
    let mut front = front_of(&objectives, &records, &simulated);
    for &i in &simulated {
        if !front.contains(&i) {
            records[i].status = format!("dominated when simulated ({})", records[i].status);
        }
    }
    front.sort_by(|&a, &b| {
        let (x, y) = (
            minimised(&objectives, &records, a),
            minimised(&objectives, &records, b),
        );
        x.iter()
            .zip(&y)
            .map(|(p, q)| p.total_cmp(q))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    Ok(Exploration {
        names,
        objectives,
        limits,
        base_figures,
        records,
        front,
    })
}

/// The error for a set of records none of which is feasible: which constraint removed most.
fn nothing_feasible(records: &[Record], limits: &Limits, require_walked: bool) -> ExploreError {
    let names = limits.names();
    let mut counts = vec![0usize; names.len()];
    let mut failed = 0;
    let mut not_walked = 0;
    for r in records {
        if r.outcome.failure.is_some() {
            failed += 1;
            continue;
        }
        if require_walked && r.outcome.not_walked.is_some() {
            not_walked += 1;
        }
        for (c, v) in counts
            .iter_mut()
            .zip(limits.violations(&r.outcome.figures, r.outcome.unfit_kinds))
        {
            if v > 0.0 {
                *c += 1;
            }
        }
    }
    let mut all: Vec<(String, usize)> = names.into_iter().zip(counts).collect();
    all.push((
        "the walk plans and evaluates (invalid, no plan, fell)".into(),
        failed,
    ));
    if require_walked {
        all.push((
            "front.require_walked (the simulated robot walks the plan)".into(),
            not_walked,
        ));
    }
    all.sort_by_key(|c| std::cmp::Reverse(c.1));
    let (constraint, removed) = all[0].clone();
    let others: Vec<String> = all[1..]
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(c, n)| format!("`{c}` {n}"))
        .collect();
    ExploreError::NothingFeasible {
        evaluated: records.len(),
        constraint,
        removed,
        others: if others.is_empty() {
            String::new()
        } else {
            format!("; then {}", others.join(", "))
        },
    }
}
