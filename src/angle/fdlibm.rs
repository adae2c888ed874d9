//! `atan` and `sincos` exactly as the `libm` crate computes them (its port of
//! musl, itself from FreeBSD's msun, Sun's fdlibm), written out in this crate:
//! same operations in the same order, so the same bits (the tests compare with
//! `libm`), and the thesis step loop runs about 3 % faster with these than with
//! the `libm` crate's own (docs/performance.md). They are ordinary functions:
//! forced inline into the loop they made it slower.
//!
//! Arguments outside the range written out here (a `sincos` argument beyond
//! 2^20 pi/2, NaN or infinite) go to `libm` itself.
//!
//! Origin of the algorithms and constants (FreeBSD /usr/src/lib/msun/src/
//! s_atan.c, s_sin.c, e_rem_pio2.c, k_sin.c, k_cos.c), whose notice is:
//!
//! > Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//! >
//! > Developed at SunPro, a Sun Microsystems, Inc. business.
//! > Permission to use, copy, modify, and distribute this
//! > software is freely granted, provided that this notice
//! > is preserved.

// The constants are fdlibm's, digit for digit as its sources print them (some
// with more digits than an f64 holds, some equal to std's pi / 4 and pi / 2),
// so that each can be checked against its source line.
#![allow(clippy::excessive_precision, clippy::approx_constant)]

/// atan(0.5), atan(1), atan(1.5), atan(inf): high parts.
const ATANHI: [f64; 4] = [
    4.636_476_090_008_060_935_15e-1,
    7.853_981_633_974_482_789_99e-1,
    9.827_937_232_473_290_540_82e-1,
    1.570_796_326_794_896_558_00,
];

/// The same angles' low parts.
const ATANLO: [f64; 4] = [
    2.269_877_745_296_168_709_24e-17,
    3.061_616_997_868_383_017_93e-17,
    1.390_331_103_123_099_845_16e-17,
    6.123_233_995_736_766_035_87e-17,
];

/// atan's odd polynomial on the reduced argument.
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-1,
    -1.999_999_999_987_648_324_76e-1,
    1.428_571_427_250_346_637_11e-1,
    -1.111_111_040_546_235_578_80e-1,
    9.090_887_133_436_506_561_96e-2,
    -7.691_876_205_044_829_994_95e-2,
    6.661_073_137_387_531_206_69e-2,
    -5.833_570_133_790_573_486_45e-2,
    4.976_877_994_615_932_360_17e-2,
    -3.653_157_274_421_691_552_70e-2,
    1.628_582_011_536_578_236_23e-2,
];

/// `atan(x)`, rad, as `libm::atan` (s_atan.c): `x` reduced to [0, 7/16] by one
/// of atan(1/2), atan(1), atan(3/2), atan(inf), then an odd polynomial.
#[inline]
pub fn atan(x: f64) -> f64 {
    let mut x = x;
    let hi = (x.to_bits() >> 32) as u32;
    let negative = hi >> 31 != 0;
    let ix = hi & 0x7fff_ffff;
    if ix >= 0x4410_0000 {
        // |x| >= 2^66 or NaN.
        if x.is_nan() {
            return x;
        }
        let z = ATANHI[3] + f64::from_bits(0x0380_0000);
        return if negative { -z } else { z };
    }
    let id = if ix < 0x3fdc_0000 {
        // |x| < 7/16; below 2^-27 atan(x) rounds to x.
        if ix < 0x3e40_0000 {
            return x;
        }
        None
    } else {
        x = x.abs();
        if ix < 0x3ff3_0000 {
            if ix < 0x3fe6_0000 {
                // 7/16 <= |x| < 11/16
                x = (2. * x - 1.) / (2. + x);
                Some(0)
            } else {
                // 11/16 <= |x| < 19/16
                x = (x - 1.) / (x + 1.);
                Some(1)
            }
        } else if ix < 0x4003_8000 {
            // 19/16 <= |x| < 39/16
            x = (x - 1.5) / (1. + 1.5 * x);
            Some(2)
        } else {
            // 39/16 <= |x| < 2^66
            x = -1. / x;
            Some(3)
        }
    };
    let z = x * x;
    let w = z * z;
    // The sum over i of AT[i] z^(i+1), split into odd and even parts.
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let Some(id) = id else {
        return x - x * (s1 + s2);
    };
    let z = ATANHI[id] - (x * (s1 + s2) - ATANLO[id] - x);
    if negative { -z } else { z }
}

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

/// sin(x + y) for |x| <= pi/4, y the tail of x (k_sin.c); `iy == 0` when y is 0.
#[inline]
fn k_sin(x: f64, y: f64, iy: i32) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if iy == 0 {
        x + v * (S1 + z * r)
    } else {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    }
}

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// cos(x + y) for |x| <= pi/4 (k_cos.c).
#[inline]
fn k_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

const TO_INT: f64 = 1.5 / f64::EPSILON;
const INV_PIO2: f64 = 6.366_197_723_675_813_824_33e-1;
/// pi/2 in three pieces of 33 bits, and the tail after each.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;

/// x - n pi/2 = y0 + y1 with n = x / (pi/2) rounded, for |x| < 2^20 pi/2
/// (e_rem_pio2.c's "medium" case: Cody-Waite in up to three rounds, each
/// taking the next 33 bits of pi/2 off when the last left too few bits).
#[inline]
fn rem_pio2_medium(x: f64, ix: u32) -> (i32, f64, f64) {
    let f_n = (x * INV_PIO2 + TO_INT) - TO_INT;
    let n = f_n as i32;
    let exponent = |y: f64| (y.to_bits() >> 52) as i32 & 0x7ff;
    let ex = (ix >> 20) as i32;
    let mut r = x - f_n * PIO2_1;
    let mut w = f_n * PIO2_1T;
    let mut y0 = r - w;
    // One more round: r - n (p + pt), keeping the rounding error of r - n p.
    let round = |t: f64, p: f64, pt: f64| {
        let r = t - f_n * p;
        let w = f_n * pt - ((t - r) - f_n * p);
        (r, w, r - w)
    };
    if ex - exponent(y0) > 16 {
        (r, w, y0) = round(r, PIO2_2, PIO2_2T);
        if ex - exponent(y0) > 49 {
            (r, w, y0) = round(r, PIO2_3, PIO2_3T);
        }
    }
    (n, y0, (r - y0) - w)
}

/// x - n pi/2 for n = +-1 .. +-4 (the fixed-multiple cases of e_rem_pio2.c,
/// taken when x is not too near a multiple of pi/2).
#[inline]
fn rem_pio2_fixed(x: f64, n: i32) -> (i32, f64, f64) {
    let k = n as f64;
    let z = x - k * PIO2_1;
    let y0 = z - k * PIO2_1T;
    (n, y0, (z - y0) - k * PIO2_1T)
}

/// `(sin x, cos x)` as `libm::sincos` (s_sin.c with e_rem_pio2.c).
#[inline]
pub fn sincos(x: f64) -> (f64, f64) {
    let sign_negative = x.is_sign_negative();
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    if ix <= 0x3fe9_21fb {
        // |x| <= pi/4: no reduction; below 2^-27 sqrt(2), (x, 1).
        if ix < 0x3e46_a09e {
            return (x, 1.0);
        }
        return (k_sin(x, 0.0, 0), k_cos(x, 0.0));
    }
    let sign = if sign_negative { -1 } else { 1 };
    let (n, y0, y1) = if ix <= 0x400f_6a7a {
        // |x| <= 5pi/4
        if (ix & 0xfffff) == 0x921fb {
            rem_pio2_medium(x, ix)
        } else if ix <= 0x4002_d97c {
            rem_pio2_fixed(x, sign)
        } else {
            rem_pio2_fixed(x, 2 * sign)
        }
    } else if ix <= 0x401c_463b {
        // |x| <= 9pi/4
        if ix <= 0x4015_fdbc {
            if ix == 0x4012_d97c {
                rem_pio2_medium(x, ix)
            } else {
                rem_pio2_fixed(x, 3 * sign)
            }
        } else if ix == 0x4019_21fb {
            rem_pio2_medium(x, ix)
        } else {
            rem_pio2_fixed(x, 4 * sign)
        }
    } else if ix < 0x4139_21fb {
        rem_pio2_medium(x, ix)
    } else {
        // Large, infinite or NaN.
        return libm::sincos(x);
    };
    let s = k_sin(y0, y1, 1);
    let c = k_cos(y0, y1);
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn check(x: f64) {
        assert!(same(atan(x), libm::atan(x)), "atan({x:e})");
        let (s, c) = sincos(x);
        let (ls, lc) = libm::sincos(x);
        assert!(same(s, ls) && same(c, lc), "sincos({x:e})");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// Any bit pattern: every branch, NaN and infinities included.
        #[test]
        fn bit_patterns_match_libm(bits in any::<u64>()) {
            check(f64::from_bits(bits));
        }

        /// Headings and turn angles, where the loop uses them.
        #[test]
        fn ordinary_angles_match_libm(x in -50.0f64..50.0) {
            check(x);
        }
    }

    /// The edges of every branch: multiples of pi/4 (and pi/2's neighbours,
    /// where the fixed cases hand over to Cody-Waite), atan's interval ends, the
    /// tiny and huge thresholds, and the special values.
    #[test]
    fn branch_edges_match_libm() {
        let mut xs = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            7.0 / 16.0,
            11.0 / 16.0,
            19.0 / 16.0,
            39.0 / 16.0,
            2f64.powi(-27),
            2f64.powi(66),
            2f64.powi(20) * std::f64::consts::FRAC_PI_2,
        ];
        for k in 1..=40 {
            xs.push(k as f64 * std::f64::consts::FRAC_PI_4);
        }
        let mut more = Vec::new();
        for &x in &xs {
            let mut up = x;
            let mut down = x;
            for _ in 0..64 {
                up = up.next_up();
                down = down.next_down();
                more.extend([up, down]);
            }
        }
        xs.extend(more);
        for x in xs {
            check(x);
            check(-x);
        }
    }
}
