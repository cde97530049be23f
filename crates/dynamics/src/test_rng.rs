//! The unit tests' pseudo-random arguments: a fixed-seed linear congruential sequence
//! (Knuth's MMIX constants), the same numbers on every machine.

/// The sequence's state (its seed to start with).
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// [-] The next number, uniform in `[0, 1)` (its top 53 bits).
    pub(crate) fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}
