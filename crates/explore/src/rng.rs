//! The explorer's random numbers: SplitMix64 (Steele, Lea and Flood 2014), written out so that
//! a space file's `seed` gives the same walks with every version of every dependency (the
//! `rand` crates do not promise a stable stream across versions, and a front that changes with
//! a dependency update would break `front.csv` reproducibility).

/// A SplitMix64 generator: 64 bits of state, period 2^64, passes BigCrush.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed` (any value, 0 included).
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform integer in `[0, n)` (`n >= 1`), by Lemire's multiply-shift (bias below
    /// `n / 2^64`, irrelevant for the population sizes used here).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// A generator for stream `k` derived from this seed (islands, shards): seeded by the
    /// SplitMix64 output of `seed ^ k`-mixed state, so streams do not overlap in practice.
    pub fn stream(seed: u64, k: u64) -> SplitMix64 {
        let mut g = SplitMix64::new(seed ^ k.wrapping_mul(0xD1B5_4A32_D192_ED03));
        SplitMix64::new(g.next_u64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_stream() {
        // Reference values of SplitMix64 seeded with 1234567 (Vigna's splitmix64.c).
        let mut g = SplitMix64::new(1234567);
        let expected = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for e in expected {
            assert_eq!(g.next_u64(), e);
        }
    }

    #[test]
    fn uniform_is_in_the_unit_interval_with_the_right_mean() {
        let mut g = SplitMix64::new(7);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = g.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        // Standard error of the mean: sqrt(1/12 / n) = 9.1e-4; 5 sigma.
        assert!((sum / n as f64 - 0.5).abs() < 4.6e-3);
    }

    #[test]
    fn below_covers_its_range_evenly() {
        let mut g = SplitMix64::new(99);
        let mut counts = [0usize; 5];
        for _ in 0..50_000 {
            counts[g.below(5)] += 1;
        }
        // Expected 10,000 each, standard deviation ~89; 6 sigma.
        for c in counts {
            assert!((c as f64 - 10_000.0).abs() < 540.0, "{counts:?}");
        }
    }
}
