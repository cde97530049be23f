//! The non-dominated subset of many objective vectors, fast enough for every candidate an
//! exploration evaluated (10^5 and more), where the O(N^2) sort of NSGA-II is too slow.

use crate::nsga2::dominates;

/// Indices (ascending) of the vectors of `objectives` (all minimised) that no other vector
/// Pareto-dominates. Equal vectors are all kept.
///
/// Sorted lexicographically first, a vector can only be dominated by one before it, and if it
/// is dominated at all then by a non-dominated one (domination is transitive): so each vector
/// is checked against the front found so far only. O(N log N + N F) for a front of F.
/// Vectors with a NaN are never on the front.
pub fn pareto_front(objectives: &[&[f64]]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..objectives.len())
        .filter(|&i| objectives[i].iter().all(|v| !v.is_nan()))
        .collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (objectives[a], objectives[b]);
        x.iter()
            .zip(y)
            .map(|(p, q)| p.total_cmp(q))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    let mut front: Vec<usize> = Vec::new();
    for i in order {
        if !front
            .iter()
            .any(|&j| dominates(objectives[j], objectives[i]))
        {
            front.push(i);
        }
    }
    front.sort_unstable();
    front
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use proptest::prelude::*;

    #[test]
    fn a_hand_made_front() {
        let v: Vec<Vec<f64>> = vec![
            vec![4.0, 4.0],
            vec![1.0, 4.0],
            vec![3.0, 3.0],
            vec![2.0, 2.0],
            vec![4.0, 1.0],
            vec![2.0, 2.0],
            vec![f64::NAN, 0.0],
        ];
        let refs: Vec<&[f64]> = v.iter().map(|x| x.as_slice()).collect();
        assert_eq!(pareto_front(&refs), vec![1, 3, 4, 5]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Equal to the brute-force definition on random sets (with ties from a coarse grid).
        #[test]
        fn equals_brute_force(seed in any::<u64>(), n in 0usize..80, m in 1usize..5) {
            let mut g = SplitMix64::new(seed);
            let v: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..m).map(|_| (g.uniform() * 6.0).floor()).collect())
                .collect();
            let refs: Vec<&[f64]> = v.iter().map(|x| x.as_slice()).collect();
            let brute: Vec<usize> = (0..n)
                .filter(|&i| !(0..n).any(|j| dominates(refs[j], refs[i])))
                .collect();
            prop_assert_eq!(pareto_front(&refs), brute);
        }
    }
}
