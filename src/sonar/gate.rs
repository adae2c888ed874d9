//! The thesis's sonar as its appendix uses it: the true range and bearing of
//! the target, reported when the target is inside the fan (120 degrees, 110 m),
//! nothing outside; or, ideal, always (an acoustic-modem oracle). With a
//! vertical plane the fan also has a vertical aperture ([`Aperture`]) and its
//! range limits are on the slant range; the fix reports the horizontal
//! geometry, which the follow laws use.

use crate::angle::deg_to_rad;
use crate::model::Pose;
use crate::sensor::{Contact, Fix, Look, Measurements, Sensor};

use super::aperture::Aperture;
use super::{SonarKind, SonarParams};

/// A geometric sonar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gate {
    /// True range and bearing always, with no field of view.
    Ideal,
    /// True range and bearing inside the fan; angles in radians.
    Fan {
        /// Cosine of half the field of view.
        cos_half_fov: f64,
        /// Minimum range, m.
        min_range_m: f64,
        /// Maximum range, m.
        max_range_m: f64,
        /// The vertical aperture.
        aperture: Aperture,
    },
}

impl Gate {
    /// The sensor of these parameters (`kind` ideal, or the fan of any other).
    pub fn new(p: &SonarParams) -> Gate {
        match p.kind {
            SonarKind::Ideal => Gate::Ideal,
            SonarKind::Gate | SonarKind::Fls | SonarKind::Modem | SonarKind::Fused => Gate::Fan {
                cos_half_fov: (deg_to_rad(p.fov_deg) / 2.0).cos(),
                min_range_m: p.min_range_m,
                max_range_m: p.max_range_m,
                aperture: Aperture::new(p),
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
            Gate::Ideal => true,
            Gate::Fan {
                cos_half_fov,
                min_range_m,
                max_range_m,
                ..
            } => {
                range_m >= min_range_m
                    && range_m <= max_range_m
                    && ahead_m >= cos_half_fov * range_m
            }
        }
    }
}

impl Sensor for Gate {
    /// Reads the true geometry to the target every step and reports it as a
    /// fix when the target is in the fan.
    #[inline]
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        out.delivered = true;
        out.t_s = look.scene.t_s;
        if let Some(t) = look.target
            && t.in_view
        {
            out.fixes.push(Fix {
                target: t.id,
                contact: t.contact,
            });
        }
    }

    /// One fix at most.
    fn prepare(&mut self, _others: usize, out: &mut Measurements) {
        out.fixes.reserve(1);
    }

    /// It reads its target's pose directly, no neighbours.
    fn reach_m(&self) -> f64 {
        0.0
    }

    #[inline]
    fn in_view(&self, truth: &Contact, own: &Pose) -> bool {
        let ahead = truth.dx_m * own.cos_psi + truth.dy_m * own.sin_psi;
        match self {
            Gate::Ideal => true,
            Gate::Fan {
                cos_half_fov,
                min_range_m,
                max_range_m,
                aperture,
            } => {
                let (h, dz) = (truth.range_m, truth.dz_m);
                let inside = if dz == 0.0 {
                    self.sees_ahead(h, ahead)
                } else {
                    // The slant range against the limits, the horizontal cone.
                    let slant = (h * h + dz * dz).sqrt();
                    slant >= *min_range_m && slant <= *max_range_m && ahead >= cos_half_fov * h
                };
                inside && aperture.sees(h, -dz, own.pitch_trig())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{State, VehicleState};
    use proptest::prelude::*;

    fn at(x: f64, y: f64, psi: f64) -> Pose {
        VehicleState {
            x_m: x,
            y_m: y,
            psi_rad: psi,
            ..Default::default()
        }
        .pose()
    }

    #[test]
    fn thesis_initial_geometry() {
        let own = at(-25.0, 125.0, 0.0);
        let c = Contact::between(&own, &at(0.0, 100.0, 0.0));
        assert!((c.range_m - 35.355_339_059_327_38).abs() < 1e-12);
        assert!((c.bearing_rad.to_degrees() + 45.0).abs() < 1e-12);
        assert!(Gate::new(&SonarParams::default()).in_view(&c, &own));
    }

    #[test]
    fn gate_edges() {
        let s = Gate::new(&SonarParams::default());
        assert!(s.sees(110.0, deg_to_rad(60.0)));
        assert!(!s.sees(110.001, 0.0));
        assert!(!s.sees(50.0, deg_to_rad(60.01)));
        assert!(!s.sees(50.0, deg_to_rad(180.0)));
        // Bearings are wrapped before the gate: -300 degrees is +60.
        assert!(s.sees(50.0, deg_to_rad(-300.0)));
        assert!(Gate::Ideal.sees(1e6, 3.0));
    }

    proptest! {
        #[test]
        fn gate_reports_exactly_the_targets_in_the_fan(
            dx in -200.0f64..200.0, dy in -200.0f64..200.0, psi in -10.0f64..10.0
        ) {
            let own = at(0.0, 0.0, psi);
            let truth = Contact::between(&own, &at(dx, dy, 0.0));
            let seen = Gate::new(&SonarParams::default()).in_view(&truth, &own);
            // Independent test of the fan: angle between heading vector and target vector.
            let (h, t) = ((psi.cos(), psi.sin()), (dx, dy));
            let r = (dx * dx + dy * dy).sqrt();
            let cosang = (h.0 * t.0 + h.1 * t.1) / r;
            let inside = r <= 110.0 && cosang >= (60.0f64).to_radians().cos();
            // Skip the knife edge where rounding decides.
            prop_assume!((cosang - 0.5).abs() > 1e-9 && (r - 110.0).abs() > 1e-9);
            prop_assert_eq!(seen, inside);
        }
    }
}
