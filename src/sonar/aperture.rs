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
    #[inline]
    pub fn sees(&self, h_m: f64, up_m: f64, pitch_rad: f64) -> bool {
        if up_m == 0.0 && pitch_rad == 0.0 {
            return self.level_sees;
        }
        let e = up_m.atan2(h_m);
        (e - (pitch_rad - self.tilt_rad)).abs() <= self.half_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert!(aperture(20.0, 0.0).sees(30.0, 5.0, 0.0));
        assert!(!aperture(10.0, 0.0).sees(30.0, 5.0, 0.0));
        // Tilted 3 degrees down, the 20 degree fan spans -13 to +7 degrees.
        let a = aperture(20.0, 3.0);
        assert!(!a.sees(30.0, 5.0, 0.0));
        assert!(a.sees(30.0, -5.0, 0.0));
        // Pitched 3 degrees nose up, it is level again.
        assert!(a.sees(30.0, 5.0, 3f64.to_radians()));
        // Edges: 10 degrees exactly up, a hair beyond.
        let h = 30.0;
        let up = h * 9.999f64.to_radians().tan();
        assert!(aperture(20.0, 0.0).sees(h, up, 0.0));
        let up = h * 10.001f64.to_radians().tan();
        assert!(!aperture(20.0, 0.0).sees(h, up, 0.0));
    }

    #[test]
    fn a_level_target_is_seen_unless_the_tilt_puts_it_out() {
        assert!(aperture(20.0, 3.0).sees(10.0, 0.0, 0.0));
        assert!(aperture(10.0, 5.0).sees(10.0, 0.0, 0.0));
        assert!(!aperture(10.0, 5.01).sees(10.0, 0.0, 0.0));
        // The fast path agrees with the general test.
        let a = aperture(10.0, 4.0);
        assert_eq!(a.sees(10.0, 0.0, 0.0), a.sees(10.0, 1e-300, 0.0));
    }
}
