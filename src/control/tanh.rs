//! `tanh` without a library call in its central range, for the depth
//! autopilot, whose boundary-layer argument `sigma / phi` lies below 0.55 in
//! 99.8 % of thesis-depth's steps, where glibc's `tanh` goes through `expm1`
//! (`cargo bench --bench depth`: the depth loop is 9 % faster with this).
//!
//! The approximation is S. L. Moshier's, Cephes Math Library `tanh.c`
//! (peak relative error 2.5e-16 in IEEE double over its range):
//!
//! ```text
//! |x| <  0.625:   tanh x = x + x^3 P(x^2) / Q(x^2)
//!                 P(s) = -0.964399179425052238628 s^2 - 99.2877231001918586564 s - 1614.68768441708447952
//!                 Q(s) = s^3 + 112.811678491632931402 s^2 + 2235.48839060100448583 s + 4844.06305325125486048
//! |x| >= 0.625:   tanh |x| = 1 - 2 / (e^(2|x|) + 1)
//! |x| >= 19.1:    tanh x = sign(x)  (1 - tanh|x| < half an ulp of 1)
//! ```
//!
//! Pure arithmetic and the libm crate's `exp`: the same bits on every
//! platform. The heading autopilot keeps std's `tanh`, which the appendix's
//! reproduced traces depend on.

#[allow(
    clippy::excessive_precision,
    reason = "the coefficients as Cephes publishes them"
)]
const P: [f64; 3] = [
    -9.643_991_794_250_522_386_28e-1,
    -9.928_772_310_019_185_865_64e1,
    -1.614_687_684_417_084_479_52e3,
];
#[allow(
    clippy::excessive_precision,
    reason = "the coefficients as Cephes publishes them"
)]
const Q: [f64; 3] = [
    1.128_116_784_916_329_314_02e2,
    2.235_488_390_601_004_485_83e3,
    4.844_063_053_251_254_860_48e3,
];

/// `tanh(x)`, within 2.5e-16 relative of the exact value (see the module).
#[inline]
pub fn tanh(x: f64) -> f64 {
    let z = x.abs();
    if z < 0.625 {
        if x == 0.0 {
            return x; // keeps the sign of a zero
        }
        let s = x * x;
        let p = (P[0] * s + P[1]) * s + P[2];
        let q = ((s + Q[0]) * s + Q[1]) * s + Q[2];
        x + x * s * (p / q)
    } else if z < 19.1 {
        (1.0 - 2.0 / (libm::exp(2.0 * z) + 1.0)).copysign(x)
    } else if z.is_nan() {
        x
    } else {
        1.0f64.copysign(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against std's (glibc's, within an ulp of exact) over 2,000,001 points
    /// of [-20, 20] and a dense sweep of the central range: within 4.5e-16
    /// relative (two ulps, the approximation's 2.5e-16 and std's own error),
    /// odd, and monotone.
    #[test]
    fn it_is_std_tanh_to_two_ulps() {
        let mut worst: f64 = 0.0;
        let mut last = f64::NEG_INFINITY;
        for i in 0..=2_000_000 {
            let x = -20.0 + 40.0 * i as f64 / 2e6;
            let (t, want) = (tanh(x), x.tanh());
            if want != 0.0 {
                worst = worst.max(((t - want) / want).abs());
            }
            assert_eq!(tanh(-x), -t, "odd at {x}");
            assert!(t >= last, "monotone at {x}");
            last = t;
        }
        for i in 1..=1_000_000 {
            let x = 0.7 * i as f64 / 1e6;
            worst = worst.max(((tanh(x) - x.tanh()) / x.tanh()).abs());
        }
        assert!(worst < 4.5e-16, "worst relative error {worst:e}");
    }

    #[test]
    fn its_edges() {
        assert_eq!(tanh(0.0), 0.0);
        assert!(tanh(-0.0).is_sign_negative());
        assert_eq!(tanh(1e-300), 1e-300);
        assert_eq!(tanh(19.1), 1.0);
        assert_eq!(tanh(-700.0), -1.0);
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert!(tanh(f64::NAN).is_nan());
        // Either side of the switch at 0.625, as std has it to an ulp.
        for x in [0.625f64.next_down(), 0.625] {
            assert!((tanh(x) - x.tanh()).abs() <= f64::EPSILON * x.tanh(), "{x}");
        }
    }
}
