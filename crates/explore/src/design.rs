//! Space-filling designs in the unit cube: the explorer's first, screening stage.

use crate::rng::SplitMix64;

/// A Latin hypercube of `n` points in `[0, 1)^dims`: along every axis each of the `n` equal
/// strata holds exactly one point (at a uniform position inside it), the strata paired across
/// axes by independent random permutations (McKay, Beckman and Conover 1979). Every
/// one-dimensional projection is then evenly covered whatever `n`, unlike a random sample.
///
/// Deterministic for a given generator state; `n = 0` or `dims = 0` give no coordinates.
pub fn latin_hypercube(n: usize, dims: usize, rng: &mut SplitMix64) -> Vec<Vec<f64>> {
    let mut points = vec![vec![0.0; dims]; n];
    let mut perm: Vec<usize> = (0..n).collect();
    for d in 0..dims {
        // Fisher-Yates.
        for i in (1..n).rev() {
            let j = rng.below(i + 1);
            perm.swap(i, j);
        }
        for (i, p) in points.iter_mut().enumerate() {
            p[d] = (perm[i] as f64 + rng.uniform()) / n as f64;
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stratum_of_every_axis_holds_one_point() {
        let mut g = SplitMix64::new(3);
        let (n, dims) = (50, 4);
        let pts = latin_hypercube(n, dims, &mut g);
        assert_eq!(pts.len(), n);
        for d in 0..dims {
            let mut seen = vec![false; n];
            for p in &pts {
                assert!((0.0..1.0).contains(&p[d]));
                let s = (p[d] * n as f64).floor() as usize;
                assert!(!seen[s], "stratum {s} of axis {d} holds two points");
                seen[s] = true;
            }
            assert!(seen.iter().all(|&s| s));
        }
    }

    #[test]
    fn same_seed_same_design() {
        let a = latin_hypercube(20, 3, &mut SplitMix64::new(11));
        let b = latin_hypercube(20, 3, &mut SplitMix64::new(11));
        let c = latin_hypercube(20, 3, &mut SplitMix64::new(12));
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
