//! Fast, deterministic `atan2` for the legs' inverse kinematics.
//!
//! Cephes' `atan` (S. L. Moshier, `atan.c`): reduction by `tan(3 pi / 8)` and 0.66 to
//! `|x| <= 0.66`, a rational approximation of degree 4/5 in `x^2` there, the reduction's
//! constant carried in two parts. About 1 ulp for `atan`, 2 for `atan2` (the quotient's
//! rounding, and the half-turn added in the left half-plane); pure arithmetic, so the same
//! bits on every thread and machine, about a third of glibc's cost. Zero, infinite and NaN
//! arguments, and quotients beyond `1e300` or below `1e-300`, are left to `f64::atan2`.

// The coefficients are quoted digit for digit from Cephes so they can be checked against it.
#![allow(clippy::excessive_precision)]

/// tan(3 pi / 8).
const T3P8: f64 = 2.414_213_562_373_095_048_80;
/// pi/2 - PIO2 in double precision: the reduction's constant to twice the precision.
const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17;
const PIO2: f64 = std::f64::consts::FRAC_PI_2;
const PIO4: f64 = std::f64::consts::FRAC_PI_4;
const PI: f64 = std::f64::consts::PI;
/// pi - PI in double precision.
const PI_LO: f64 = 1.224_646_799_147_353_207_2e-16;

const P0: f64 = -8.750_608_600_031_904_122_785e-1;
const P1: f64 = -1.615_753_718_733_365_076_637e1;
const P2: f64 = -7.500_855_792_314_704_667_340e1;
const P3: f64 = -1.228_866_684_490_136_173_410e2;
const P4: f64 = -6.485_021_904_942_025_371_773e1;

const Q0: f64 = 2.485_846_490_142_306_297_962e1;
const Q1: f64 = 1.650_270_098_316_988_542_046e2;
const Q2: f64 = 4.328_810_604_912_902_668_951e2;
const Q3: f64 = 4.853_903_996_359_136_964_868e2;
const Q4: f64 = 1.945_506_571_482_613_964_425e2;

/// `atan(x)` [rad] for `x >= 0` (finite), as two parts `(hi, lo)` whose sum is the value:
/// the reduction's constant `hi` and the reduced argument's arctangent `lo` (plus the
/// constant's low part), so that a caller adding a half-turn can add the small part last.
#[inline]
fn atan_parts(x: f64) -> (f64, f64) {
    let (base, extra, r) = if x > T3P8 {
        (PIO2, MOREBITS, -1.0 / x)
    } else if x <= 0.66 {
        (0.0, 0.0, x)
    } else {
        (PIO4, 0.5 * MOREBITS, (x - 1.0) / (x + 1.0))
    };
    let z = r * r;
    let p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
    let q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
    let small = r + r * (z * p / q) + extra;
    (base, small)
}

/// The four-quadrant arctangent of `y / x` [rad] in `[-pi, pi]`, as `y.atan2(x)` (the
/// same signs and special values; within 2 ulp of it for finite nonzero arguments).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ay, ax) = (y.abs(), x.abs());
    // Zeros, infinities and NaN (the comparisons are false for NaN), and quotients whose
    // reduction would overflow or underflow: the library's.
    if !(ay > 0.0 && ax > 0.0 && ay < f64::INFINITY && ax < f64::INFINITY) {
        return y.atan2(x);
    }
    let ratio = ay / ax;
    if !(1e-300..=1e300).contains(&ratio) {
        return y.atan2(x);
    }
    let (hi, lo) = atan_parts(ratio);
    // The first quadrant's angle, then its reflections: pi - a for x < 0, the sign of y.
    let a = if x > 0.0 {
        hi + lo
    } else {
        (PI - hi) + (PI_LO - lo)
    };
    a.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} vs {b}");
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Within 2 ulp of the library over 1.7e6 arguments: every quadrant, magnitudes from 1e-8
    /// to 1e8 and each branch of the reduction (ratios about 0.66 and tan(3 pi / 8)), plus
    /// the legs' case (the hip angle's cosine near 1, the knee's sine near 0).
    #[test]
    fn within_two_ulp_of_the_library() {
        let mut worst = 0;
        // A 650 x 650 grid of magnitudes 1e-8..1e8 (steps incommensurate between the axes),
        // each in all four quadrants.
        let mag = |k: usize, step: f64| 10f64.powf(-8.0 + (k as f64 * step) % 16.0);
        for i in 0..650 {
            for j in 0..650 {
                let (ay, ax) = (mag(i, 0.024_621_9), mag(j, 0.024_813_7));
                for (y, x) in [(ay, ax), (-ay, ax), (ay, -ax), (-ay, -ax)] {
                    worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
                }
            }
        }
        for k in 0..=20_000 {
            let r = k as f64 / 10_000.0;
            for ratio in [
                0.66 * (0.99 + 0.02 * r / 2.0),
                T3P8 * (0.99 + 0.02 * r / 2.0),
                r,
            ] {
                for (y, x) in [(ratio, 1.0), (-ratio, 1.0), (ratio, -1.0), (-ratio, -1.0)] {
                    worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
                    worst = worst.max(ulps(atan2(x, y), x.atan2(y)));
                }
            }
        }
        assert!(worst <= 2, "worst {worst} ulp");
    }

    #[test]
    fn signs_and_special_values_are_the_librarys() {
        let specials = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-310,
            -1e-310,
            1e308,
            -1e308,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for &y in &specials {
            for &x in &specials {
                let (a, b) = (atan2(y, x), y.atan2(x));
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()) || ulps(a, b) <= 2,
                    "atan2({y}, {x}) = {a} vs {b}"
                );
            }
        }
        // Exact quadrant boundaries and odd symmetry.
        assert_eq!(atan2(1.0, 1.0), PIO4);
        for (y, x) in [(0.3, 0.7), (0.3, -0.7), (5.0, 0.1), (1e-3, -2.0)] {
            assert_eq!(atan2(-y, x), -atan2(y, x));
            assert!(atan2(y, x) > 0.0 && atan2(y, x) < PI);
        }
    }
}
