//! Forward-looking sonar (thesis Ch. III and V.C): what a vehicle's FLS reports
//! about a target.
//!
//! The thesis models a 2D FLS with a 120 degree horizontal scan and 110 m range
//! (400 kHz class). Its appendix comments the sonar out and feeds the follower the
//! true range and bearing; [`Sonar::Gate`] reproduces that inside the field of view
//! and reports nothing outside it.
//!
//! [`Fls`] is the sensor as a real device behaves (docs/sonar.md): pings limited by
//! the two-way travel time ([`ping`]), a fan of beams and range cells ([`fan`]),
//! detection probability from the active sonar equation ([`equation`]), noise and
//! clutter ([`noise`]), occlusion, and unlabeled detections ([`fls`]).

pub mod equation;
pub mod fan;
pub mod fls;
pub mod noise;
pub mod ping;

pub use fls::{Detection, Fls, Origin, Ping};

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
            bearing_rad: crate::angle::atan2(dy, dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
        }
    }
}

/// Sonar parameters as a scenario gives them.
///
/// `kind`, `fov_deg`, `min_range_m` and `max_range_m` apply to every kind; the
/// rest only to `kind = "fls"` (defaults: a 400 kHz, 120 degree, 110 m, 1 degree
/// beam FLS after the thesis; docs/sonar.md gives each term's source).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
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
    /// Number of beams across the field of view (fls; 120 = 1 degree bins).
    pub beams: u32,
    /// Range cell, m (fls; 0.025, the cell of a 400 kHz FLS with ~30 kHz bandwidth).
    pub range_resolution_m: f64,
    /// Requested ping rate, Hz; 0 = as fast as the two-way travel time and the
    /// step allow (fls).
    pub ping_rate_hz: f64,
    /// Speed of sound, m/s (fls; 1500).
    pub sound_speed_mps: f64,
    /// Range noise (one standard deviation) before quantization, m (fls; 0.1).
    pub range_sigma_m: f64,
    /// Bearing noise (one standard deviation) before quantization, degrees (fls; 0.5).
    pub bearing_sigma_deg: f64,
    /// Centre frequency, kHz (fls; 400).
    pub frequency_khz: f64,
    /// Source level SL, dB re 1 uPa at 1 m (fls; 195).
    pub source_level_db: f64,
    /// Target strength TS of a vehicle, dB re 1 m^2 (fls; -25, a small AUV's stern aspect).
    pub target_strength_db: f64,
    /// Noise level NL in the receiver band, dB re 1 uPa (fls; 80: thermal noise
    /// at 400 kHz over a 20 kHz band).
    pub noise_level_db: f64,
    /// Receiver directivity index DI, dB (fls; 30 for a 1 x 20 degree beam).
    pub directivity_index_db: f64,
    /// Detection threshold DT, dB (fls; 10).
    pub detection_threshold_db: f64,
    /// Standard deviation of the echo level from ping to ping, dB (fls; 5.6, a
    /// Rayleigh-fading echo).
    pub fluctuation_db: f64,
    /// Absorption, dB/km; absent = Ainslie-McColm at 10 C, 35 psu, pH 8, 0 m (fls).
    pub absorption_db_per_km: Option<f64>,
    /// Mean number of false detections (clutter) per ping in the fan (fls; 2).
    pub clutter_per_ping: f64,
}

impl Default for SonarParams {
    fn default() -> Self {
        SonarParams {
            kind: SonarKind::Gate,
            fov_deg: 120.0,
            max_range_m: 110.0,
            min_range_m: 0.0,
            beams: 120,
            range_resolution_m: 0.025,
            ping_rate_hz: 0.0,
            sound_speed_mps: 1500.0,
            range_sigma_m: 0.1,
            bearing_sigma_deg: 0.5,
            frequency_khz: 400.0,
            source_level_db: 195.0,
            target_strength_db: -25.0,
            noise_level_db: 80.0,
            directivity_index_db: 30.0,
            detection_threshold_db: 10.0,
            fluctuation_db: 5.6,
            absorption_db_per_km: None,
            clutter_per_ping: 2.0,
        }
    }
}

/// Written out with the keys its kind reads: the fan for every kind, the rest
/// for an fls only (so a gate run's `scenario.toml` lists no unused terms).
impl Serialize for SonarParams {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let fls = self.kind == SonarKind::Fls;
        let mut st = ser.serialize_struct("SonarParams", if fls { 19 } else { 4 })?;
        st.serialize_field("kind", &self.kind)?;
        st.serialize_field("fov_deg", &self.fov_deg)?;
        st.serialize_field("max_range_m", &self.max_range_m)?;
        st.serialize_field("min_range_m", &self.min_range_m)?;
        if fls {
            st.serialize_field("beams", &self.beams)?;
            st.serialize_field("range_resolution_m", &self.range_resolution_m)?;
            st.serialize_field("ping_rate_hz", &self.ping_rate_hz)?;
            st.serialize_field("sound_speed_mps", &self.sound_speed_mps)?;
            st.serialize_field("range_sigma_m", &self.range_sigma_m)?;
            st.serialize_field("bearing_sigma_deg", &self.bearing_sigma_deg)?;
            st.serialize_field("frequency_khz", &self.frequency_khz)?;
            st.serialize_field("source_level_db", &self.source_level_db)?;
            st.serialize_field("target_strength_db", &self.target_strength_db)?;
            st.serialize_field("noise_level_db", &self.noise_level_db)?;
            st.serialize_field("directivity_index_db", &self.directivity_index_db)?;
            st.serialize_field("detection_threshold_db", &self.detection_threshold_db)?;
            st.serialize_field("fluctuation_db", &self.fluctuation_db)?;
            if let Some(a) = self.absorption_db_per_km {
                st.serialize_field("absorption_db_per_km", &a)?;
            }
            st.serialize_field("clutter_per_ping", &self.clutter_per_ping)?;
        }
        st.end()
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
    /// A forward-looking sonar: pings, beams, noise, detection probability,
    /// clutter, occlusion ([`Fls`]); the follower tracks its target.
    Fls,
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
            // An fls sonar is built as an [`Fls`]; its fan gate is this one.
            SonarKind::Gate | SonarKind::Fls => Sonar::Gate {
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
    fn serialised_tables_round_trip_with_the_keys_of_their_kind() {
        let gate = SonarParams::default();
        let text = toml::to_string(&gate).unwrap();
        assert_eq!(text.lines().count(), 4, "{text}");
        assert_eq!(toml::from_str::<SonarParams>(&text).unwrap(), gate);
        let fls = SonarParams {
            kind: SonarKind::Fls,
            beams: 512,
            absorption_db_per_km: Some(90.0),
            ..SonarParams::default()
        };
        let text = toml::to_string(&fls).unwrap();
        assert_eq!(toml::from_str::<SonarParams>(&text).unwrap(), fls);
        assert!(text.contains("fov_deg") && text.contains("beams = 512"));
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
