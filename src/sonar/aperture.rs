//! The fan's vertical aperture: a forward-looking sonar's beams are only
//! 10-20 degrees tall (M450 class 10, M900 / Oculus class 20), and the fan is
//! mounted tilted a few degrees down. A target is seen only when its elevation
//! lies inside the fan:
//!
//! ```text
//! e = atan2(up, h)            elevation of the target, up = z_own - z_target, h its horizontal range
//! a = theta - tilt            elevation of the fan's axis (pitch nose up, tilt down)
//! seen  <=>  |e - a| <= beta / 2
//! ```
//!
//! evaluated without the arctangent, for beta under 180 degrees, from the
//! target's offset along and across the fan's axis:
//! `along = h cos a + up sin a > 0` and `|up cos a - h sin a| <= tan(beta / 2) along`.
//!
//! The elevation is taken in the vertical plane through the target (exact on
//! the fan's axis; off the axis a pitched fan's edge tilts with the bearing,
//! which this leaves out, as it leaves out roll). Ranges are slant ranges,
//! `sqrt(h^2 + up^2)`, against the fan's limits.

use crate::angle::deg_to_rad;

use super::SonarParams;

/// A fan's vertical aperture and tilt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aperture {
    /// Half the vertical beam width, rad.
    pub half_rad: f64,
    /// Tilt of the fan's axis below the vehicle's, rad (positive down).
    pub tilt_rad: f64,
    /// Whether a target level with a level sonar is inside (`|tilt| <= beta/2`).
    level_sees: bool,
    /// tan(beta / 2).
    tan_half: f64,
    /// (cos, sin) of the tilt.
    tilt_trig: (f64, f64),
}

impl Aperture {
    /// The aperture of these parameters.
    pub fn new(p: &SonarParams) -> Aperture {
        let half_rad = deg_to_rad(p.vertical_fov_deg) / 2.0;
        let tilt_rad = deg_to_rad(p.tilt_deg);
        Aperture {
            half_rad,
            tilt_rad,
            level_sees: tilt_rad.abs() <= half_rad,
            tan_half: half_rad.tan(),
            tilt_trig: crate::angle::cos_sin(tilt_rad),
        }
    }

    /// Whether a level target is inside a level sonar's aperture.
    #[inline]
    pub fn level_sees(&self) -> bool {
        self.level_sees
    }

    /// Whether a target `up_m` above the sonar (negative: below) at horizontal
    /// range `h_m` is inside the aperture of a sonar pitched `pitch_rad` (nose
    /// up). A level target from a level sonar (both zero, every step of a
    /// horizontal-plane run) takes no trigonometry.
    /// The pitch is given by its (cos, sin) ([`Pose::pitch_trig`](crate::model::Pose::pitch_trig)).
    #[inline]
    pub fn sees(&self, h_m: f64, up_m: f64, (cos_p, sin_p): (f64, f64)) -> bool {
        if up_m == 0.0 && sin_p == 0.0 && cos_p > 0.0 {
            return self.level_sees;
        }
        if self.half_rad >= std::f64::consts::FRAC_PI_2 {
            // A fan at least 180 degrees tall: by the angles themselves.
            let e = crate::angle::atan2(up_m, h_m);
            let a = crate::angle::atan2(sin_p, cos_p) - self.tilt_rad;
            return (e - a).abs() <= self.half_rad;
        }
        // The fan's axis, at a = pitch - tilt.
        let (ct, st) = self.tilt_trig;
        let (ca, sa) = (cos_p * ct + sin_p * st, sin_p * ct - cos_p * st);
        let along = h_m * ca + up_m * sa;
        let across = up_m * ca - h_m * sa;
        along > 0.0 && across.abs() <= self.tan_half * along
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LEVEL: (f64, f64) = (1.0, 0.0);

    fn pitch(rad: f64) -> (f64, f64) {
        (rad.cos(), rad.sin())
    }

    fn aperture(beta: f64, tilt: f64) -> Aperture {
        Aperture::new(&SonarParams {
            vertical_fov_deg: beta,
            tilt_deg: tilt,
            ..SonarParams::default()
        })
    }

    /// A target 5 m above at 30 m is at atan(5/30) = 9.46 degrees: inside a
    /// level 20 degree fan (half 10), outside a 10 degree one (half 5).
    #[test]
    fn elevation_against_the_half_aperture() {
        assert!(aperture(20.0, 0.0).sees(30.0, 5.0, LEVEL));
        assert!(!aperture(10.0, 0.0).sees(30.0, 5.0, LEVEL));
        // Tilted 3 degrees down, the 20 degree fan spans -13 to +7 degrees.
        let a = aperture(20.0, 3.0);
        assert!(!a.sees(30.0, 5.0, LEVEL));
        assert!(a.sees(30.0, -5.0, LEVEL));
        // Pitched 3 degrees nose up, it is level again.
        assert!(a.sees(30.0, 5.0, pitch(3f64.to_radians())));
        // Edges: 10 degrees exactly up, a hair beyond.
        let h = 30.0;
        let up = h * 9.999f64.to_radians().tan();
        assert!(aperture(20.0, 0.0).sees(h, up, LEVEL));
        let up = h * 10.001f64.to_radians().tan();
        assert!(!aperture(20.0, 0.0).sees(h, up, LEVEL));
    }

    #[test]
    fn a_level_target_is_seen_unless_the_tilt_puts_it_out() {
        assert!(aperture(20.0, 3.0).sees(10.0, 0.0, LEVEL));
        assert!(aperture(10.0, 5.0).sees(10.0, 0.0, LEVEL));
        assert!(!aperture(10.0, 5.01).sees(10.0, 0.0, LEVEL));
        // The fast path agrees with the general test.
        let a = aperture(10.0, 4.0);
        assert_eq!(a.sees(10.0, 0.0, LEVEL), a.sees(10.0, 1e-300, LEVEL));
    }

    /// The test without the arctangent agrees with the angles' own,
    /// `|atan2(up, h) - (pitch - tilt)| <= beta / 2`, over fans, tilts,
    /// pitches and targets (away from the edge by 1e-9 rad, where rounding
    /// may decide either way); and a fan 180 degrees tall or more takes
    /// the angles themselves.
    #[test]
    fn the_test_without_the_arctangent_is_the_angles() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut u = |lo: f64, hi: f64| rng.random_range(lo..hi);
        let mut checked = 0;
        for _ in 0..20_000 {
            let (beta, tilt) = (u(1.0, 200.0), u(-10.0, 30.0));
            let a = aperture(beta, tilt);
            let (h, up, th) = (u(0.0, 100.0), u(-60.0, 60.0), u(-1.5, 1.5));
            let off = (up.atan2(h) - (th - a.tilt_rad)).abs() - a.half_rad;
            if off.abs() < 1e-9 {
                continue;
            }
            assert_eq!(
                a.sees(h, up, pitch(th)),
                off < 0.0,
                "{beta} {tilt} {h} {up} {th}"
            );
            checked += 1;
        }
        assert!(checked > 19_000);
    }
}
