//! Angles: conversions and the wrapping rules the thesis appendix uses.
//!
//! Inside shoal every angle is in radians; degrees appear only where people type
//! them (scenario files) or read them (plots, summaries). Headings are measured
//! clockwise from north (X north, Y east), as in the thesis.

use std::f64::consts::PI;

mod fdlibm;

/// Degrees to radians, evaluated as `deg * pi / 180` (the appendix's own order of
/// operations, so saturation limits match it bit for bit).
#[inline]
pub fn deg_to_rad(deg: f64) -> f64 {
    deg * PI / 180.0
}

/// Radians to degrees.
#[inline]
pub fn rad_to_deg(rad: f64) -> f64 {
    rad * 180.0 / PI
}

/// A heading's (cos, sin), as the kinematics and every frame change use them.
///
/// The `libm` crate's `sincos` (a port of musl's `sin`/`cos` kernels, error
/// under 1 ulp like the C library's), bit for bit, as written out in
/// `angle::fdlibm` (faster in the step loop than the crate's own);
/// it is faster than glibc's `sincos` too, which saves and restores the
/// floating-point environment on each call.
#[inline]
pub fn cos_sin(psi_rad: f64) -> (f64, f64) {
    let (s, c) = fdlibm::sincos(psi_rad);
    (c, s)
}

/// `atan2(y, x)`, rad: the `libm` crate's (musl's, error under 1 ulp), bit for
/// bit, for the same reason as [`cos_sin`], with its `atan` from `angle::fdlibm`.
///
/// musl's `atan2` is `z = atan(|y / x|)` placed in its quadrant, `z`, `-z`,
/// `pi - (z - pi_lo)` or `(z - pi_lo) - pi`, after a ladder of special cases
/// (zeros, infinities, NaN, ratios beyond 2^+-64) picked by a jump table. For
/// two normal numbers whose exponents differ by at most 62, none of those cases
/// can apply, so this computes the same `z` and the same quadrant arithmetic
/// (the last two as one value and its sign: `a - pi = -(pi - a)` exactly)
/// without the ladder; anything else goes to `libm::atan2`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    // musl's pi_lo (0x3CA1A626, 0x33145C07): pi less its nearest f64.
    const PI_LO: f64 = f64::from_bits(0x3ca1_a626_3314_5c07);
    let ex = (x.to_bits() >> 52) & 0x7ff;
    let ey = (y.to_bits() >> 52) & 0x7ff;
    // Normal (exponent field 1..=2046) and within 2^62 of each other.
    let normal = ex.wrapping_sub(1) < 0x7fe && ey.wrapping_sub(1) < 0x7fe;
    if !(normal && ex.abs_diff(ey) <= 62) {
        return libm::atan2(y, x);
    }
    let z = fdlibm::atan((y / x).abs());
    let a = if x < 0.0 { PI - (z - PI_LO) } else { z };
    a.copysign(y)
}

/// Smallest signed angle (Fossen's `ssa`): maps any finite angle into [-pi, pi).
///
/// Angles within three half-turns of zero (all the loop ever sees) take a
/// branch instead of the slower floating-point remainder.
#[inline]
pub fn ssa(angle: f64) -> f64 {
    if (-PI..PI).contains(&angle) {
        angle
    } else if (PI..3.0 * PI).contains(&angle) {
        angle - 2.0 * PI
    } else if (-3.0 * PI..-PI).contains(&angle) {
        angle + 2.0 * PI
    } else {
        (angle + PI).rem_euclid(2.0 * PI) - PI
    }
}

/// The appendix's single wrap: if `|a| > pi`, subtract `2 pi sign(a)` once.
///
/// Exact for |a| < 3 pi, which is all the appendix ever feeds it; larger angles
/// stay outside (-pi, pi]. Used for the LOS heading error and the bearing error.
#[inline]
pub fn wrap_once(angle: f64) -> f64 {
    if angle.abs() > PI {
        angle - 2.0 * PI * angle.signum()
    } else {
        angle
    }
}

/// The appendix's heading "de-wrap": subtract whole turns until `|psi| <= 2 pi`.
#[inline]
pub fn dewrap_2pi(mut psi: f64) -> f64 {
    while psi.abs() > 2.0 * PI {
        psi -= psi.signum() * 2.0 * PI;
    }
    psi
}

/// How heading and bearing errors are brought into (-pi, pi].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngleWrap {
    /// As the appendix: heading de-wrapped to within +/- 2 pi, the error wrapped once.
    #[default]
    Appendix,
    /// Smallest signed angle of the error, whatever the heading's winding.
    Ssa,
}

impl AngleWrap {
    /// Wraps a heading or bearing error under this rule.
    #[inline]
    pub fn error(self, angle: f64) -> f64 {
        match self {
            AngleWrap::Appendix => wrap_once(angle),
            AngleWrap::Ssa => ssa(angle),
        }
    }

    /// Prepares a heading for differencing under this rule.
    #[inline]
    pub fn heading(self, psi: f64) -> f64 {
        match self {
            AngleWrap::Appendix => dewrap_2pi(psi),
            AngleWrap::Ssa => psi,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn degree_round_trip() {
        assert_eq!(deg_to_rad(180.0), PI);
        assert!((rad_to_deg(deg_to_rad(37.5)) - 37.5).abs() < 1e-12);
    }

    #[test]
    fn wrap_once_matches_the_appendix_on_edges() {
        assert_eq!(wrap_once(PI), PI);
        assert!((wrap_once(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
        assert!((wrap_once(-1.5 * PI) - 0.5 * PI).abs() < 1e-15);
        // Only one wrap: 3.5 pi comes out at 1.5 pi, as in the MATLAB.
        assert!((wrap_once(3.5 * PI) - 1.5 * PI).abs() < 1e-12);
    }

    /// Values where `atan2`'s special cases and its fast path's bounds lie.
    fn atan2_edges() -> Vec<f64> {
        let mut v = vec![
            0.0,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            1.0,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
            PI,
        ];
        // Exponent gaps around the fast path's 62 and musl's 64 against 1.0.
        for e in 58..=70 {
            let p = 2f64.powi(e);
            v.extend([p, p * 1.5, p * (1.0 - f64::EPSILON), 1.0 / p, 1.5 / p]);
        }
        let neg: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(neg);
        v
    }

    #[test]
    fn atan2_is_libm_bit_for_bit_on_the_edges() {
        let e = atan2_edges();
        for &y in &e {
            for &x in &e {
                let (a, b) = (atan2(y, x), libm::atan2(y, x));
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                    "atan2({y:e}, {x:e}) = {a:e}, libm {b:e}"
                );
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn atan2_is_libm_bit_for_bit(yb in any::<u64>(), xb in any::<u64>()) {
            // Any bit patterns: every sign, exponent, NaN and subnormal.
            let (y, x) = (f64::from_bits(yb), f64::from_bits(xb));
            let (a, b) = (atan2(y, x), libm::atan2(y, x));
            prop_assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
        }

        #[test]
        fn atan2_is_libm_bit_for_bit_on_ordinary_values(y in -1e3f64..1e3, x in -1e3f64..1e3) {
            let (a, b) = (atan2(y, x), libm::atan2(y, x));
            prop_assert_eq!(a.to_bits(), b.to_bits());
        }
    }

    proptest! {
        #[test]
        fn ssa_lands_in_range_and_keeps_the_direction(a in -1.0e4f64..1.0e4) {
            let w = ssa(a);
            prop_assert!((-PI..PI).contains(&w));
            prop_assert!((w.sin() - a.sin()).abs() < 1e-9);
            prop_assert!((w.cos() - a.cos()).abs() < 1e-9);
        }

        #[test]
        fn wrap_once_agrees_with_ssa_below_three_pi(a in -2.999 * PI..2.999 * PI) {
            let w = wrap_once(a);
            prop_assert!(w.abs() <= PI + 1e-12);
            // Same direction; equal to ssa except at the +/- pi seam.
            let d = ssa(w - ssa(a));
            prop_assert!(d.abs() < 1e-9);
        }

        #[test]
        fn dewrap_keeps_direction_and_bound(a in -1.0e3f64..1.0e3) {
            let w = dewrap_2pi(a);
            prop_assert!(w.abs() <= 2.0 * PI);
            prop_assert!((w.sin() - a.sin()).abs() < 1e-9);
            prop_assert!((w.cos() - a.cos()).abs() < 1e-9);
        }
    }
}
