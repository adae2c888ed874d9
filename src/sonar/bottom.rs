//! Bottom echoes: where a forward-looking sonar's fan meets the seabed, the
//! bottom returns echoes, clutter that grows with the footprint.
//!
//! Over a locally flat bottom at altitude `h` under the sonar, the fan's rays
//! leave at depressions from `tilt - theta - beta/2` (its top edge) to
//! `tilt - theta + beta/2` (its bottom edge) below the horizontal. A ray at
//! depression `d > 0` meets the bottom at slant range `h / sin(d)`, so the
//! bottom is lit from
//!
//! ```text
//! r1 = h / sin(tilt - theta + beta/2)       (none when that is <= 0: the fan looks up)
//! r2 = h / sin(tilt - theta - beta/2)       (the fan's maximum range when that is <= 0)
//! ```
//!
//! both clipped to the fan's range limits. The footprint is the annular sector
//! `A = (fov / 2) (r2^2 - r1^2)` (its horizontal projection, the slant ranges
//! taken for horizontal ones: exact at grazing, where the band lies), and a
//! ping returns a Poisson number of echoes of mean `n A` (`n` echoes per
//! square metre of lit bottom and ping), uniform over the footprint's area:
//! a range `sqrt(r1^2 + u (r2^2 - r1^2))` and a beam uniform across the fan.

use crate::ocean::Seabed;

/// The lit band of a ping, slant ranges, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Nearest lit range.
    pub near_m: f64,
    /// Farthest lit range.
    pub far_m: f64,
}

/// The seabed a sonar looks at, and how strongly it returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Bottom {
    /// The seabed.
    pub seabed: Seabed,
    /// Echoes per square metre of lit bottom and ping.
    pub echoes_per_m2: f64,
}

impl Bottom {
    /// The band lit by a fan of half aperture `half_rad`, tilted `tilt_rad`
    /// down, on a vehicle pitched `pitch_rad` (nose up) at `altitude_m` over
    /// the bottom, between ranges `min_m` and `max_m`; None when no ray meets
    /// the bottom within them.
    pub fn band(
        altitude_m: f64,
        pitch_rad: f64,
        half_rad: f64,
        tilt_rad: f64,
        (min_m, max_m): (f64, f64),
    ) -> Option<Band> {
        if altitude_m <= 0.0 {
            // On or below the bottom: every range is bottom.
            return Some(Band {
                near_m: min_m,
                far_m: max_m,
            });
        }
        let low = tilt_rad - pitch_rad + half_rad;
        if low <= 0.0 {
            return None;
        }
        let high = tilt_rad - pitch_rad - half_rad;
        let near = (altitude_m / low.sin()).max(min_m);
        let far = if high > 0.0 {
            (altitude_m / high.sin()).min(max_m)
        } else {
            max_m
        };
        (near < far).then_some(Band {
            near_m: near,
            far_m: far,
        })
    }

    /// The mean number of echoes from `band` across a fan `fov_rad` wide.
    pub fn mean_echoes(&self, band: &Band, fov_rad: f64) -> f64 {
        self.echoes_per_m2 * 0.5 * fov_rad * (band.far_m * band.far_m - band.near_m * band.near_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = std::f64::consts::PI / 180.0;

    /// At 10 m altitude, a level 20 degree fan tilted 3 degrees down: its
    /// bottom edge (13 degrees down) meets the bottom at 10 / sin 13 = 44.45 m,
    /// its top edge looks 7 degrees up and never does.
    #[test]
    fn the_lit_band_is_where_the_fan_edges_meet_the_bottom() {
        let b = Bottom::band(10.0, 0.0, 10.0 * DEG, 3.0 * DEG, (1.0, 110.0)).unwrap();
        assert!((b.near_m - 10.0 / (13.0 * DEG).sin()).abs() < 1e-12);
        assert_eq!(b.far_m, 110.0);
        // Pitched 15 degrees nose down, the top edge is 8 degrees down:
        // lit from 10 / sin 28 = 21.3 m to 10 / sin 8 = 71.9 m.
        let b = Bottom::band(10.0, -15.0 * DEG, 10.0 * DEG, 3.0 * DEG, (1.0, 110.0)).unwrap();
        assert!((b.near_m - 21.300).abs() < 1e-3, "{b:?}");
        assert!((b.far_m - 71.853).abs() < 1e-3, "{b:?}");
        // Nose up 14 degrees: the whole fan looks up.
        assert!(Bottom::band(10.0, 14.0 * DEG, 10.0 * DEG, 3.0 * DEG, (1.0, 110.0)).is_none());
        // High over the bottom: it is out of range.
        assert!(Bottom::band(50.0, 0.0, 10.0 * DEG, 3.0 * DEG, (1.0, 110.0)).is_none());
    }

    /// The footprint's area against the annulus by hand.
    #[test]
    fn mean_echoes_scale_with_the_footprint() {
        let bottom = Bottom {
            seabed: Seabed::Flat(30.0),
            echoes_per_m2: 1e-3,
        };
        let band = Band {
            near_m: 40.0,
            far_m: 100.0,
        };
        let fov = 120.0 * DEG;
        let area = std::f64::consts::PI / 3.0 * (100.0f64.powi(2) - 40.0f64.powi(2));
        assert!((bottom.mean_echoes(&band, fov) - 1e-3 * area).abs() < 1e-9);
    }
}
