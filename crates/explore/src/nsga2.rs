//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002), the explorer's evolutionary stage, as an
//! ask-and-tell optimiser over the unit cube: [`Nsga2::offspring`] proposes a batch, the
//! caller evaluates it (in parallel, from a cache, on a cluster) and hands the evaluations to
//! [`Nsga2::advance`]. Everything is minimised; constraints enter through a violation measure
//! with Deb's constrained domination (a feasible candidate beats an infeasible one, two
//! infeasible ones compare by violation).
//!
//! Variation is the original's: binary tournaments on (rank, crowding distance), simulated
//! binary crossover and polynomial mutation, both in their bounded forms. No crate fitted:
//! the Rust multi-objective crates found (`moors`, `optirustic`) own the evaluation loop and
//! its threads, which would take away the cache, the resume and the deterministic batches.

use crate::front::pareto_front;
use crate::rng::SplitMix64;

/// One candidate's outcome as the optimiser sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The objectives, all minimised (negate what is maximised). Ignored while infeasible.
    pub objectives: Vec<f64>,
    /// How far the candidate is from feasible: 0 when it meets every constraint, > 0 (and
    /// finite) otherwise, larger for worse.
    pub violation: f64,
}

impl Evaluation {
    /// Whether every constraint is met.
    pub fn feasible(&self) -> bool {
        self.violation <= 0.0
    }
}

/// Whether objective vector `a` Pareto-dominates `b` (no worse in all, better in one).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}

/// Deb's constrained domination: feasible beats infeasible; two infeasible compare by
/// violation; two feasible by Pareto domination.
pub fn constrained_dominates(a: &Evaluation, b: &Evaluation) -> bool {
    match (a.feasible(), b.feasible()) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.violation < b.violation,
        (true, true) => dominates(&a.objectives, &b.objectives),
    }
}

/// The fronts of the fast non-dominated sort under constrained domination: `fronts[0]` the
/// non-dominated indices, `fronts[1]` those dominated only by `fronts[0]`, ... Each front's
/// indices are ascending. O(M N^2) for N evaluations of M objectives.
pub fn non_dominated_sort(evals: &[&Evaluation]) -> Vec<Vec<usize>> {
    let n = evals.len();
    let mut dominated_by_count = vec![0usize; n];
    let mut dominates_list: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in (i + 1)..n {
            if constrained_dominates(evals[i], evals[j]) {
                dominates_list[i].push(j);
                dominated_by_count[j] += 1;
            } else if constrained_dominates(evals[j], evals[i]) {
                dominates_list[j].push(i);
                dominated_by_count[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by_count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominates_list[i] {
                dominated_by_count[j] -= 1;
                if dominated_by_count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// Crowding distances of the members `front` (indices into `evals`), in `front`'s order:
/// infinite at each objective's extremes, else the sum over objectives of the normalised gap
/// between the two neighbours. Infeasible members get 0 (they are ordered by violation).
pub fn crowding_distance(front: &[usize], evals: &[&Evaluation]) -> Vec<f64> {
    let n = front.len();
    let mut d = vec![0.0; n];
    if n == 0 || !evals[front[0]].feasible() {
        return d;
    }
    let m = evals[front[0]].objectives.len();
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..m {
        let f = |i: usize| evals[front[i]].objectives[k];
        // Stable: ties keep the front's (ascending index) order.
        order.sort_by(|&a, &b| f(a).total_cmp(&f(b)));
        let (lo, hi) = (f(order[0]), f(order[n - 1]));
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        let range = hi - lo;
        if range > 0.0 {
            for w in 1..n.saturating_sub(1) {
                d[order[w]] += (f(order[w + 1]) - f(order[w - 1])) / range;
            }
        }
    }
    d
}

/// Rank and crowding of each member of a population.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Standing {
    rank: usize,
    crowding: f64,
}

/// The fronts of [`non_dominated_sort`], computed by peeling [`pareto_front`] off the feasible
/// candidates (fast for the large designs that seed a population: O(N F) per front instead
/// of O(N^2) once), then the infeasible ones grouped by equal violation, least first. Equal to
/// [`non_dominated_sort`] (a test checks it); feasible candidates with a NaN objective come
/// last, in one front.
pub fn fronts(evals: &[&Evaluation]) -> Vec<Vec<usize>> {
    fronts_until(evals, usize::MAX)
}

/// [`fronts`] until they hold at least `count` candidates (the rest is not sorted).
fn fronts_until(evals: &[&Evaluation], count: usize) -> Vec<Vec<usize>> {
    let mut taken = 0usize;
    let mut remaining: Vec<usize> = (0..evals.len()).filter(|&i| evals[i].feasible()).collect();
    let mut out = Vec::new();
    while !remaining.is_empty() && taken < count {
        let objs: Vec<&[f64]> = remaining
            .iter()
            .map(|&i| evals[i].objectives.as_slice())
            .collect();
        let local = pareto_front(&objs);
        if local.is_empty() {
            out.push(std::mem::take(&mut remaining));
            break;
        }
        let mut keep = Vec::with_capacity(remaining.len() - local.len());
        let mut front = Vec::with_capacity(local.len());
        let mut next = local.iter().peekable();
        for (k, &i) in remaining.iter().enumerate() {
            if next.peek() == Some(&&k) {
                next.next();
                front.push(i);
            } else {
                keep.push(i);
            }
        }
        taken += front.len();
        out.push(front);
        remaining = keep;
    }
    if taken >= count {
        return out;
    }
    let mut infeasible: Vec<usize> = (0..evals.len()).filter(|&i| !evals[i].feasible()).collect();
    infeasible.sort_by(|&a, &b| {
        evals[a]
            .violation
            .total_cmp(&evals[b].violation)
            .then(a.cmp(&b))
    });
    let mut k = 0;
    while k < infeasible.len() {
        let v = evals[infeasible[k]].violation;
        let group: Vec<usize> = infeasible[k..]
            .iter()
            .copied()
            .take_while(|&i| evals[i].violation == v)
            .collect();
        k += group.len();
        out.push(group);
    }
    out
}

/// The best `keep` of `evals` by (front, crowding distance descending), ties by index; with
/// their standings. The selection of NSGA-II's next population.
fn select(evals: &[&Evaluation], keep: usize) -> Vec<(usize, Standing)> {
    let mut chosen = Vec::with_capacity(keep);
    for (rank, front) in fronts_until(evals, keep).into_iter().enumerate() {
        if chosen.len() >= keep {
            break;
        }
        let crowd = crowding_distance(&front, evals);
        let mut members: Vec<(usize, Standing)> = front
            .iter()
            .zip(&crowd)
            .map(|(&i, &crowding)| (i, Standing { rank, crowding }))
            .collect();
        members.sort_by(|a, b| b.1.crowding.total_cmp(&a.1.crowding).then(a.0.cmp(&b.0)));
        let room = keep - chosen.len();
        chosen.extend(members.into_iter().take(room));
    }
    chosen
}

/// NSGA-II's settings (Deb et al.'s defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// [-] Population size, even and >= 4.
    pub population: usize,
    /// [-] Probability of crossing a pair (0.9).
    pub crossover_probability: f64,
    /// [-] Distribution index of simulated binary crossover (15: children near parents).
    pub crossover_eta: f64,
    /// [-] Distribution index of polynomial mutation (20).
    pub mutation_eta: f64,
    /// [-] Probability of mutating each variable; `None`: 1 / dimensions.
    pub mutation_probability: Option<f64>,
}

impl Settings {
    /// The published defaults with the given population.
    pub fn with_population(population: usize) -> Settings {
        Settings {
            population,
            crossover_probability: 0.9,
            crossover_eta: 15.0,
            mutation_eta: 20.0,
            mutation_probability: None,
        }
    }
}

/// A member of the current population.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Its coordinates in the unit cube.
    pub x: Vec<f64>,
    /// Its evaluation.
    pub eval: Evaluation,
    /// 0 for the first (non-dominated) front.
    pub rank: usize,
    /// Its crowding distance within its front.
    pub crowding: f64,
}

/// The optimiser's state between batches.
#[derive(Debug, Clone)]
pub struct Nsga2 {
    settings: Settings,
    dims: usize,
    rng: SplitMix64,
    population: Vec<Member>,
}

impl Nsga2 {
    /// An optimiser over `[0, 1]^dims` drawing from `rng`. `settings.population` is rounded
    /// up to even and to at least 4.
    pub fn new(settings: Settings, dims: usize, rng: SplitMix64) -> Nsga2 {
        let population = settings.population.max(4).next_multiple_of(2);
        Nsga2 {
            settings: Settings {
                population,
                ..settings
            },
            dims,
            rng,
            population: Vec::new(),
        }
    }

    /// The current population (after [`Nsga2::seed`] or [`Nsga2::advance`]).
    pub fn population(&self) -> &[Member] {
        &self.population
    }

    /// Sets the first population: the best `population` of the evaluated candidates `xs`
    /// (typically a space-filling design, which may be larger than the population).
    pub fn seed(&mut self, xs: Vec<Vec<f64>>, evals: Vec<Evaluation>) {
        self.population = Self::survivors(xs, evals, self.settings.population);
    }

    /// The next batch to evaluate: `population` children of tournament-selected parents by
    /// crossover and mutation. Empty when there is no population yet.
    pub fn offspring(&mut self) -> Vec<Vec<f64>> {
        let n = self.population.len();
        let mut out = Vec::with_capacity(self.settings.population);
        if n == 0 {
            return out;
        }
        while out.len() < self.settings.population {
            let a = self.tournament();
            let b = self.tournament();
            let (c1, c2) = self.crossover(a, b);
            out.push(self.mutate(c1));
            out.push(self.mutate(c2));
        }
        out
    }

    /// Environmental selection: the next population is the best `population` of the current
    /// one and the evaluated offspring `xs` (with `evals`, in the same order).
    pub fn advance(&mut self, xs: Vec<Vec<f64>>, evals: Vec<Evaluation>) {
        let mut all_x: Vec<Vec<f64>> = Vec::with_capacity(self.population.len() + xs.len());
        let mut all_e = Vec::with_capacity(all_x.capacity());
        for m in self.population.drain(..) {
            all_x.push(m.x);
            all_e.push(m.eval);
        }
        all_x.extend(xs);
        all_e.extend(evals);
        self.population = Self::survivors(all_x, all_e, self.settings.population);
    }

    fn survivors(xs: Vec<Vec<f64>>, evals: Vec<Evaluation>, keep: usize) -> Vec<Member> {
        let refs: Vec<&Evaluation> = evals.iter().collect();
        let chosen = select(&refs, keep);
        let mut xs: Vec<Option<Vec<f64>>> = xs.into_iter().map(Some).collect();
        chosen
            .into_iter()
            .map(|(i, s)| Member {
                x: xs[i].take().expect("each index is chosen once"),
                eval: evals[i].clone(),
                rank: s.rank,
                crowding: s.crowding,
            })
            .collect()
    }

    /// Binary tournament: lower rank wins, then larger crowding, then the first drawn.
    fn tournament(&mut self) -> usize {
        let n = self.population.len();
        let (i, j) = (self.rng.below(n), self.rng.below(n));
        let (a, b) = (&self.population[i], &self.population[j]);
        let a_better = (a.rank, std::cmp::Reverse(OrdF64(a.crowding)))
            <= (b.rank, std::cmp::Reverse(OrdF64(b.crowding)));
        if a_better { i } else { j }
    }

    /// Simulated binary crossover, bounded to [0, 1] (Deb and Agrawal 1995; the bounded form
    /// of Deb's reference code).
    fn crossover(&mut self, a: usize, b: usize) -> (Vec<f64>, Vec<f64>) {
        let mut c1 = self.population[a].x.clone();
        let mut c2 = self.population[b].x.clone();
        if self.rng.uniform() > self.settings.crossover_probability {
            return (c1, c2);
        }
        let eta = self.settings.crossover_eta;
        let betaq = |u: f64, beta: f64| {
            let alpha = 2.0 - beta.powf(-(eta + 1.0));
            if u <= 1.0 / alpha {
                (u * alpha).powf(1.0 / (eta + 1.0))
            } else {
                (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
            }
        };
        for k in 0..self.dims {
            if self.rng.uniform() > 0.5 {
                continue;
            }
            let (x1, x2) = (c1[k], c2[k]);
            if (x1 - x2).abs() <= 1e-14 {
                continue;
            }
            let (y1, y2) = if x1 < x2 { (x1, x2) } else { (x2, x1) };
            let u = self.rng.uniform();
            let q1 = betaq(u, 1.0 + 2.0 * y1 / (y2 - y1));
            let lo = (0.5 * ((y1 + y2) - q1 * (y2 - y1))).clamp(0.0, 1.0);
            let q2 = betaq(u, 1.0 + 2.0 * (1.0 - y2) / (y2 - y1));
            let hi = (0.5 * ((y1 + y2) + q2 * (y2 - y1))).clamp(0.0, 1.0);
            if self.rng.uniform() <= 0.5 {
                c1[k] = hi;
                c2[k] = lo;
            } else {
                c1[k] = lo;
                c2[k] = hi;
            }
        }
        (c1, c2)
    }

    /// Polynomial mutation, bounded to [0, 1] (Deb and Goyal 1996, bounded form).
    fn mutate(&mut self, mut x: Vec<f64>) -> Vec<f64> {
        let p = self
            .settings
            .mutation_probability
            .unwrap_or(1.0 / self.dims.max(1) as f64);
        let eta = self.settings.mutation_eta;
        let pow = 1.0 / (eta + 1.0);
        for y in x.iter_mut() {
            if self.rng.uniform() > p {
                continue;
            }
            let u = self.rng.uniform();
            let dq = if u <= 0.5 {
                let xy = 1.0 - *y;
                let val = 2.0 * u + (1.0 - 2.0 * u) * xy.powf(eta + 1.0);
                val.powf(pow) - 1.0
            } else {
                let xy = *y;
                let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy.powf(eta + 1.0);
                1.0 - val.powf(pow)
            };
            *y = (*y + dq).clamp(0.0, 1.0);
        }
        x
    }
}

/// `f64` ordered by `total_cmp` (crowding distances are never NaN; infinity is largest).
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrdF64(f64);
impl Eq for OrdF64 {}
impl PartialOrd for OrdF64 {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OrdF64 {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::latin_hypercube;
    use crate::front::pareto_front;

    fn eval(objectives: &[f64], violation: f64) -> Evaluation {
        Evaluation {
            objectives: objectives.to_vec(),
            violation,
        }
    }

    #[test]
    fn domination_cases() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[1.0, 4.0], &[2.0, 3.0]));
        let (f, g, i1, i2) = (
            eval(&[5.0], 0.0),
            eval(&[6.0], 0.0),
            eval(&[0.0], 1.0),
            eval(&[0.0], 2.0),
        );
        assert!(constrained_dominates(&f, &i1));
        assert!(!constrained_dominates(&i1, &f));
        assert!(constrained_dominates(&i1, &i2));
        assert!(constrained_dominates(&f, &g));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Peeling equals the fast non-dominated sort, feasible and infeasible alike.
        #[test]
        fn peeled_fronts_equal_the_sort(seed in 0u64..u64::MAX, n in 0usize..60, m in 1usize..4) {
            let mut g = SplitMix64::new(seed);
            let e: Vec<Evaluation> = (0..n)
                .map(|_| {
                    let o: Vec<f64> = (0..m).map(|_| (g.uniform() * 5.0).floor()).collect();
                    let v = if g.uniform() < 0.3 { (g.uniform() * 3.0).floor() + 1.0 } else { 0.0 };
                    eval(&o, v)
                })
                .collect();
            let refs: Vec<&Evaluation> = e.iter().collect();
            proptest::prop_assert_eq!(fronts(&refs), non_dominated_sort(&refs));
        }
    }

    #[test]
    fn fronts_of_a_hand_made_set() {
        // (1,4) (2,2) (4,1) non-dominated; (3,3) dominated by (2,2); (4,4) by (3,3);
        // the infeasible ones after, least violation first.
        let e = [
            eval(&[4.0, 4.0], 0.0),
            eval(&[1.0, 4.0], 0.0),
            eval(&[3.0, 3.0], 0.0),
            eval(&[0.0, 0.0], 2.0),
            eval(&[2.0, 2.0], 0.0),
            eval(&[4.0, 1.0], 0.0),
            eval(&[0.0, 0.0], 1.0),
        ];
        let refs: Vec<&Evaluation> = e.iter().collect();
        assert_eq!(
            non_dominated_sort(&refs),
            vec![vec![1, 4, 5], vec![2], vec![0], vec![6], vec![3]]
        );
        let d = crowding_distance(&[1, 4, 5], &refs);
        // Extremes infinite; the middle: (4 - 1)/3 + (4 - 1)/3 = 2.
        assert_eq!(d[0], f64::INFINITY);
        assert_eq!(d[2], f64::INFINITY);
        assert!((d[1] - 2.0).abs() < 1e-15);
    }

    /// ZDT1 (Zitzler, Deb and Thiele 2000): 30 variables in [0, 1]; the Pareto front is
    /// f2 = 1 - sqrt(f1), f1 in [0, 1], reached with x_2.. x_30 = 0.
    fn zdt1(x: &[f64]) -> Evaluation {
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
        let f1 = x[0];
        eval(&[f1, g * (1.0 - (f1 / g).sqrt())], 0.0)
    }

    /// Distance of (f1, f2) to ZDT1's front, by golden-section over the front's parameter.
    fn distance_to_zdt1_front(f: &[f64]) -> f64 {
        let d2 = |t: f64| (t - f[0]).powi(2) + (1.0 - t.sqrt() - f[1]).powi(2);
        // Dense scan, then refine: the squared distance is unimodal near its minimum.
        let mut best = (0..=10_000)
            .map(|i| i as f64 / 10_000.0)
            .min_by(|a, b| d2(*a).total_cmp(&d2(*b)))
            .unwrap();
        let (mut lo, mut hi) = ((best - 1e-4).max(0.0), (best + 1e-4).min(1.0));
        for _ in 0..100 {
            let m1 = lo + (hi - lo) / 3.0;
            let m2 = hi - (hi - lo) / 3.0;
            if d2(m1) < d2(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        best = 0.5 * (lo + hi);
        d2(best).sqrt()
    }

    #[test]
    fn recovers_the_zdt1_front() {
        let dims = 30;
        let mut rng = SplitMix64::new(20261215);
        let design = latin_hypercube(100, dims, &mut rng);
        let evals: Vec<Evaluation> = design.iter().map(|x| zdt1(x)).collect();
        let mut opt = Nsga2::new(Settings::with_population(100), dims, rng);
        opt.seed(design, evals);
        for _ in 0..250 {
            let xs = opt.offspring();
            let evals = xs.iter().map(|x| zdt1(x)).collect();
            opt.advance(xs, evals);
        }
        let pop = opt.population();
        let objs: Vec<&[f64]> = pop.iter().map(|m| m.eval.objectives.as_slice()).collect();
        let front = pareto_front(&objs);
        // Generational distance (mean exact distance of the obtained front to the true one):
        // measured 1.30e-3 with this seed. Deb et al. 2002 (Table II) report for real-coded
        // NSGA-II on ZDT1 after 250 generations of 100 a convergence metric of 0.0335 +-
        // 0.0048 (distance to the nearest of 500 front samples, which reads higher than the
        // exact distance). The bar, 3e-3, is ten times tighter than theirs. Spread: f1 covers
        // [0, 1].
        let gd = front
            .iter()
            .map(|&i| distance_to_zdt1_front(objs[i]))
            .sum::<f64>()
            / front.len() as f64;
        let (lo, hi) = front.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &i| {
            (lo.min(objs[i][0]), hi.max(objs[i][0]))
        });
        eprintln!(
            "ZDT1: {} front points, GD {gd:.3e}, f1 in [{lo:.4}, {hi:.4}]",
            front.len()
        );
        assert!(front.len() >= 90, "{} points on the front", front.len());
        assert!(gd < 3e-3, "generational distance {gd:e}");
        assert!(lo < 1e-3 && hi > 0.99, "f1 spans [{lo}, {hi}]");
    }

    #[test]
    fn infeasible_candidates_are_driven_to_feasibility() {
        // Minimise (x0, 1 - x0) subject to x1 >= 0.8 (violation 0.8 - x1): every survivor
        // ends feasible.
        let f = |x: &[f64]| eval(&[x[0], 1.0 - x[0]], (0.8 - x[1]).max(0.0));
        let mut rng = SplitMix64::new(5);
        let design = latin_hypercube(20, 2, &mut rng);
        let evals = design.iter().map(|x| f(x)).collect();
        let mut opt = Nsga2::new(Settings::with_population(20), 2, rng);
        opt.seed(design, evals);
        for _ in 0..30 {
            let xs = opt.offspring();
            let evals = xs.iter().map(|x| f(x)).collect();
            opt.advance(xs, evals);
        }
        assert!(opt.population().iter().all(|m| m.eval.feasible()));
    }

    #[test]
    fn same_seed_same_population() {
        let run = |seed| {
            let mut rng = SplitMix64::new(seed);
            let design = latin_hypercube(12, 30, &mut rng);
            let evals = design.iter().map(|x| zdt1(x)).collect();
            let mut opt = Nsga2::new(Settings::with_population(12), 30, rng);
            opt.seed(design, evals);
            for _ in 0..5 {
                let xs = opt.offspring();
                let evals = xs.iter().map(|x| zdt1(x)).collect();
                opt.advance(xs, evals);
            }
            opt.population().to_vec()
        };
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
    }
}
