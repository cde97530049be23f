//! Fast, deterministic `sin_cos` for the links' kinematics and the multibody recursions.
//!
//! Cody-Waite reduction by pi/2 (three-part constant, exact products for |n| < 2^20) and the
//! fdlibm minimax kernels `__kernel_sin` / `__kernel_cos` on [-pi/4, pi/4]. About 1 ulp,
//! branch-free apart from the range guard; pure arithmetic, so the same bits on every thread
//! and machine. Arguments with |x| >= 1e5 [rad] and non-finite ones fall back to `f64::sin_cos`.

// The seven-lane version walks index-parallel arrays; the kernel coefficients are quoted
// digit for digit from fdlibm (k_sin.c, k_cos.c) so they can be checked against the source.
#![allow(clippy::needless_range_loop, clippy::excessive_precision)]

const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5 * 2^52: adding and subtracting it rounds to the nearest integer (ties to even).
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// First 33 bits of pi/2.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// Next 33 bits of pi/2.
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// pi/2 - PIO2_1 - PIO2_2.
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// fdlibm's `__kernel_sin(y, 0, 0)` and `__kernel_cos(y, 0)` of `y = x - n pi/2` (the
/// Cody-Waite reduction of `x` [rad] by `n` quarter turns, `n` an integer-valued float):
/// `(sin y, cos y)`, shared by the scalar and the seven-lane forms (inlined into each, so
/// the lanes still vectorise).
#[inline(always)]
fn kernels(x: f64, n: f64) -> (f64, f64) {
    let y = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_2T;
    let z = y * y;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    let ks = y + z * y * (S1 + z * r);
    let rc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let kc = w + (((1.0 - w) - hz) + z * rc);
    (ks, kc)
}

/// `(sin x, cos x)` [1] of an angle `x` [rad]: the scalar form of [`sin_cos7`] (its tests
/// check the two agree bit for bit).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Also true for NaN.
    if x.is_nan() || x.abs() >= 1.0e5 {
        return x.sin_cos();
    }
    let n = (x * TWO_OVER_PI + ROUNDER) - ROUNDER;
    let (ks, kc) = kernels(x, n);
    let quadrant = (n as i64) & 3;
    let (s, c) = if quadrant & 1 == 0 {
        (ks, kc)
    } else {
        (kc, ks)
    };
    let s = if quadrant & 2 == 0 { s } else { -s };
    let c = if (quadrant + 1) & 2 == 0 { c } else { -c };
    (s, c)
}

/// `(sin, cos)` of seven angles [rad] at once: the same arithmetic as the scalar `sin_cos` written
/// lane by lane over fixed arrays with integer-mask selects, so the optimiser vectorises it.
/// If any angle is non-finite or |x| >= 1e5, all seven go through `f64::sin_cos`.
#[inline(always)]
pub fn sin_cos7(th: &[f64; 7]) -> [[f64; 2]; 7] {
    let mut out = [[0.0; 2]; 7];
    if !th.iter().all(|x| x.abs() < 1.0e5) {
        for i in 0..7 {
            let (s, c) = th[i].sin_cos();
            out[i] = [s, c];
        }
        return out;
    }
    let mut x = [0.0; 8];
    x[..7].copy_from_slice(th);
    let mut s = [0.0; 8];
    let mut c = [0.0; 8];
    for i in 0..8 {
        let t = x[i] * TWO_OVER_PI + ROUNDER;
        // t lies in [2^52, 2^53): its low mantissa bits are n + 2^51, so n mod 4.
        let quadrant = t.to_bits() & 3;
        let n = t - ROUNDER;
        let (ks, kc) = kernels(x[i], n);
        let swap = (quadrant & 1).wrapping_neg();
        let (ksb, kcb) = (ks.to_bits(), kc.to_bits());
        let sb = (ksb & !swap) | (kcb & swap);
        let cb = (kcb & !swap) | (ksb & swap);
        let s_sign = (quadrant & 2) << 62;
        let c_sign = ((quadrant + 1) & 2) << 62;
        s[i] = f64::from_bits(sb ^ s_sign);
        c[i] = f64::from_bits(cb ^ c_sign);
    }
    for i in 0..7 {
        out[i] = [s[i], c[i]];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, sin_cos7};

    /// A fixed-seed linear congruential sequence (Knuth's MMIX constants): the same numbers
    /// on every machine.
    struct Lcg(u64);

    impl Lcg {
        /// [-] The next number, uniform in `[0, 1)` (its top 53 bits).
        fn unit(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Both std and this are within ~1 ulp of the true value, so they differ by at most ~2 ulp
    /// of 1: 4.5e-16 absolute.
    const TOL: f64 = 4.5e-16;

    #[test]
    fn matches_std_sin_cos() {
        let mut rng = Lcg(12345);
        for i in 0..200_000 {
            let u = rng.unit();
            // Mostly joint-sized angles, some large ones up to the guard.
            let x = if i % 10 == 0 {
                (u - 0.5) * 2.0e5
            } else {
                (u - 0.5) * 20.0
            };
            let (a, b) = sin_cos(x);
            let (c, d) = x.sin_cos();
            assert!(
                (a - c).abs() <= TOL && (b - d).abs() <= TOL,
                "x = {x}: {a} {b} vs {c} {d}"
            );
        }
        for x in [
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_4,
            std::f64::consts::PI,
        ] {
            let (a, b) = sin_cos(x);
            let (c, d) = x.sin_cos();
            assert!((a - c).abs() <= TOL && (b - d).abs() <= TOL, "x = {x}");
        }
    }

    #[test]
    fn seven_at_once_equals_one_at_a_time() {
        let mut rng = Lcg(777);
        for _ in 0..20_000 {
            let th: [f64; 7] = std::array::from_fn(|_| (rng.unit() - 0.5) * 40.0);
            let all = sin_cos7(&th);
            for i in 0..7 {
                let (a, b) = sin_cos(th[i]);
                assert_eq!(all[i], [a, b], "th = {}", th[i]);
            }
        }
        let mut th = [0.3; 7];
        th[4] = f64::NAN;
        let all = sin_cos7(&th);
        assert!(all[4][0].is_nan());
        assert_eq!(all[0], [0.3f64.sin(), 0.3f64.cos()]);
    }

    #[test]
    fn non_finite_and_huge_fall_back_to_std() {
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
        let x = 3.0e7;
        assert_eq!(sin_cos(x), x.sin_cos());
    }
}
