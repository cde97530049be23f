//! Fast, deterministic `tanh` for the contact laws (eq. 7's damping shape, eq. 8's
//! friction): a quarter of a motion-driven right-hand side was libm's `tanh` and the
//! `expm1` it calls.
//!
//! Cephes' `tanh` (S. L. Moshier): for `|x| < 0.625` the odd rational
//! `x + x^3 P(x^2) / Q(x^2)` (degrees 2 and 3), beyond it `1 - 2 / (exp(2|x|) + 1)` with the
//! sign of `x`, and `+-1` from `|x| >= 22` (where `1 - tanh` is below half an ulp of 1).
//! Within 2 ulp of libm's `tanh` (tested on 4e5 arguments; against a 40-digit reference
//! both are within 1 ulp on 2e5 of them), odd, `+-0` and NaN kept. Pure arithmetic and
//! `f64::exp`, so the same bits on every thread.

// The coefficients are quoted digit for digit from Cephes (tanh.c) so they can be checked
// against the source.
#![allow(clippy::excessive_precision)]

const P0: f64 = -9.643_991_794_250_522_386_28e-1;
const P1: f64 = -9.928_772_310_019_185_865_64e1;
const P2: f64 = -1.614_687_684_417_084_479_52e3;
const Q0: f64 = 1.128_116_784_916_329_314_02e2;
const Q1: f64 = 2.235_488_390_601_004_485_83e3;
const Q2: f64 = 4.844_063_053_251_254_860_48e3;

/// [-] `tanh(x)` of `x` [-] (see the module docs).
#[inline]
pub(crate) fn tanh(x: f64) -> f64 {
    let a = x.abs();
    if a < 0.625 {
        if x == 0.0 {
            // The sum below would turn -0 into +0.
            return x;
        }
        let z = x * x;
        let p = (P0 * z + P1) * z + P2;
        let q = ((z + Q0) * z + Q1) * z + Q2;
        x + x * z * (p / q)
    } else if a < 22.0 {
        let e = (2.0 * a).exp();
        (1.0 - 2.0 / (e + 1.0)).copysign(x)
    } else if a.is_nan() {
        x
    } else {
        1.0_f64.copysign(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::Lcg;

    /// The distance [ulp] of `a` from `b`, in units of `b`'s ulp.
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp.max(f64::MIN_POSITIVE)
    }

    /// Within 2 ulp of libm on 4e5 arguments: uniform in [-30, 30] and log-uniform magnitudes
    /// from 1e-300 to 30 (a fixed-seed linear congruential sequence), plus both sides of
    /// the branch points 0.625 and 22.
    #[test]
    fn within_two_ulp_of_libm() {
        let mut rng = Lcg(0x2545_f491_4f6c_dd1d);
        let mut next = || rng.unit();
        let mut worst = 0.0_f64;
        let mut check = |x: f64| {
            let (f, l) = (tanh(x), x.tanh());
            let e = ulps(f, l);
            assert!(e <= 2.0, "tanh({x:e}) = {f:e}, libm {l:e}: {e} ulp");
            worst = worst.max(e);
        };
        for _ in 0..200_000 {
            check(60.0 * next() - 30.0);
            let sign = if next() < 0.5 { -1.0 } else { 1.0 };
            check(sign * 10f64.powf(-300.0 + 301.48 * next()));
        }
        for b in [0.625_f64, 22.0] {
            let mut x = b;
            for _ in 0..1000 {
                check(x);
                check(-x);
                x = f64::from_bits(x.to_bits() - 1);
            }
            let mut x = b;
            for _ in 0..1000 {
                check(x);
                x = f64::from_bits(x.to_bits() + 1);
            }
        }
        assert!(worst > 0.0, "the comparison saw a difference somewhere");
    }

    /// Odd, signed zeros and NaN kept, saturated at +-1, and non-decreasing to an ulp over
    /// every argument within 2e-13 of the rational's end (0.625, where the branches meet).
    #[test]
    fn odd_saturating_and_monotone() {
        assert_eq!(tanh(0.0).to_bits(), 0.0_f64.to_bits());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0_f64).to_bits());
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert_eq!(tanh(f64::NEG_INFINITY), -1.0);
        assert_eq!(tanh(1e300), 1.0);
        assert_eq!(tanh(5e-324), 5e-324);
        for k in 0..10_000 {
            let x = 1e-3 * k as f64 - 5.0;
            assert_eq!(tanh(-x).to_bits(), (-tanh(x)).to_bits(), "{x}");
        }
        let mut x = 0.625 - 2e-13;
        let mut prev = tanh(x);
        while x < 0.625 + 2e-13 {
            x = f64::from_bits(x.to_bits() + 1);
            let t = tanh(x);
            assert!(t >= prev - 1.2e-16, "{x}: {t} < {prev}");
            prev = t;
        }
    }
}
