//! Forward-looking sonar (thesis Ch. III and V.C): what a vehicle's FLS reports
//! about a target.
//!
//! The thesis models a 2D FLS with a 120 degree horizontal scan and 110 m range
//! (400 kHz class). Its appendix comments the sonar out and feeds the follower the
//! true range and bearing; [`Sonar::Gate`] reproduces that inside the field of view
//! and reports nothing outside it.

use serde::{Deserialize, Serialize};

use crate::angle::deg_to_rad;
use crate::model::VehicleState;

/// Range and bearing from an observer to a target (thesis Eqs. 30-31).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    /// Range, m: `sqrt((Y - Yf)^2 + (X - Xf)^2)`.
    pub range_m: f64,
    /// Bearing relative to the observer's heading, rad, clockwise positive:
    /// `atan2(Y - Yf, X - Xf) - psi_f` (not wrapped, as in the appendix).
    pub bearing_rad: f64,
    /// Target minus observer, north, m.
    pub dx_m: f64,
    /// Target minus observer, east, m.
    pub dy_m: f64,
}

impl Contact {
    /// The true geometry from `own` to `target`.
    #[inline]
    pub fn between(own: &VehicleState, target: &VehicleState) -> Contact {
        let dx = target.x_m - own.x_m;
        let dy = target.y_m - own.y_m;
        Contact {
            range_m: (dy * dy + dx * dx).sqrt(),
            bearing_rad: dy.atan2(dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
        }
    }
}

/// Sonar parameters as a scenario gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SonarParams {
    /// What kind of sensor.
    pub kind: SonarKind,
    /// Full horizontal field of view, degrees (thesis: 120).
    pub fov_deg: f64,
    /// Maximum range, m (thesis: 110).
    pub max_range_m: f64,
    /// Minimum range, m (a blanking distance; thesis: none).
    pub min_range_m: f64,
}

impl Default for SonarParams {
    fn default() -> Self {
        SonarParams {
            kind: SonarKind::Gate,
            fov_deg: 120.0,
            max_range_m: 110.0,
            min_range_m: 0.0,
        }
    }
}

/// Which sensor model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SonarKind {
    /// True range and bearing inside the fan, nothing outside.
    #[default]
    Gate,
    /// True range and bearing always (no field of view): an acoustic-modem oracle.
    Ideal,
}

/// A built sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sonar {
    /// See [`SonarKind::Ideal`].
    Ideal,
    /// See [`SonarKind::Gate`]; angles in radians.
    Gate {
        /// Cosine of half the field of view.
        cos_half_fov: f64,
        /// Minimum range, m.
        min_range_m: f64,
        /// Maximum range, m.
        max_range_m: f64,
    },
}

impl Sonar {
    /// Builds the sensor from its parameters.
    pub fn new(p: &SonarParams) -> Sonar {
        match p.kind {
            SonarKind::Ideal => Sonar::Ideal,
            SonarKind::Gate => Sonar::Gate {
                cos_half_fov: (deg_to_rad(p.fov_deg) / 2.0).cos(),
                min_range_m: p.min_range_m,
                max_range_m: p.max_range_m,
            },
        }
    }

    /// True when a target at this range and relative bearing is in the fan.
    pub fn sees(&self, range_m: f64, bearing_rad: f64) -> bool {
        self.sees_ahead(range_m, range_m * bearing_rad.cos())
    }

    /// The fan test without trigonometry: a target at `range_m` whose offset
    /// projects `ahead_m` on the sonar's axis is inside when
    /// `ahead >= cos(fov / 2) range` and the range is within the limits.
    #[inline]
    fn sees_ahead(&self, range_m: f64, ahead_m: f64) -> bool {
        match *self {
            Sonar::Ideal => true,
            Sonar::Gate {
                cos_half_fov,
                min_range_m,
                max_range_m,
            } => {
                range_m >= min_range_m
                    && range_m <= max_range_m
                    && ahead_m >= cos_half_fov * range_m
            }
        }
    }

    /// What the sonar reports of the target whose true geometry is `truth`,
    /// seen by an observer whose heading has (cos, sin) `own_trig`.
    #[inline]
    pub fn sense(&self, truth: &Contact, own_trig: (f64, f64)) -> Option<Contact> {
        let ahead = truth.dx_m * own_trig.0 + truth.dy_m * own_trig.1;
        self.sees_ahead(truth.range_m, ahead).then_some(*truth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn at(x: f64, y: f64, psi: f64) -> VehicleState {
        VehicleState {
            x_m: x,
            y_m: y,
            psi_rad: psi,
            ..Default::default()
        }
    }

    #[test]
    fn thesis_initial_geometry() {
        let c = Contact::between(&at(-25.0, 125.0, 0.0), &at(0.0, 100.0, 0.0));
        assert!((c.range_m - 35.355_339_059_327_38).abs() < 1e-12);
        assert!((c.bearing_rad.to_degrees() + 45.0).abs() < 1e-12);
        assert!(
            Sonar::new(&SonarParams::default())
                .sense(&c, (1.0, 0.0))
                .is_some()
        );
    }

    #[test]
    fn gate_edges() {
        let s = Sonar::new(&SonarParams::default());
        assert!(s.sees(110.0, deg_to_rad(60.0)));
        assert!(!s.sees(110.001, 0.0));
        assert!(!s.sees(50.0, deg_to_rad(60.01)));
        assert!(!s.sees(50.0, deg_to_rad(180.0)));
        // Bearings are wrapped before the gate: -300 degrees is +60.
        assert!(s.sees(50.0, deg_to_rad(-300.0)));
        assert!(Sonar::Ideal.sees(1e6, 3.0));
    }

    proptest! {
        #[test]
        fn gate_reports_exactly_the_targets_in_the_fan(
            dx in -200.0f64..200.0, dy in -200.0f64..200.0, psi in -10.0f64..10.0
        ) {
            let own = at(0.0, 0.0, psi);
            let truth = Contact::between(&own, &at(dx, dy, 0.0));
            let seen = Sonar::new(&SonarParams::default()).sense(&truth, (psi.cos(), psi.sin()));
            // Independent test of the fan: angle between heading vector and target vector.
            let (h, t) = ((psi.cos(), psi.sin()), (dx, dy));
            let r = (dx * dx + dy * dy).sqrt();
            let cosang = (h.0 * t.0 + h.1 * t.1) / r;
            let inside = r <= 110.0 && cosang >= (60.0f64).to_radians().cos();
            // Skip the knife edge where rounding decides.
            prop_assume!((cosang - 0.5).abs() > 1e-9 && (r - 110.0).abs() > 1e-9);
            prop_assert_eq!(seen.is_some(), inside);
        }
    }
}
