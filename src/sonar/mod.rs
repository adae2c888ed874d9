//! Forward-looking sonar (thesis Ch. III and V.C): what a vehicle's FLS reports
//! about a target.
//!
//! The thesis models a 2D FLS with a 120 degree horizontal scan and 110 m range
//! (400 kHz class). Its appendix comments the sonar out and feeds the follower the
//! true range and bearing; [`Gate`] reproduces that inside the field of view
//! and reports nothing outside it.
//!
//! [`Fls`] is the sensor as a real device behaves (docs/sonar.md): pings limited by
//! the two-way travel time ([`ping`]), a fan of beams and range cells ([`fan`]),
//! detection probability from the active sonar equation ([`equation`]), noise and
//! clutter ([`noise`]), occlusion, and unlabeled detections ([`fls`]).

pub mod aperture;
pub mod bottom;
pub mod equation;
pub mod fan;
pub mod fls;
pub mod noise;
pub mod ping;

mod gate;

pub use fls::Fls;
pub use gate::Gate;

use serde::{Deserialize, Serialize};

/// Sonar parameters as a scenario gives them.
///
/// `kind`, `fov_deg`, `min_range_m`, `max_range_m`, `vertical_fov_deg` and
/// `tilt_deg` apply to every kind; the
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
    /// Full vertical beam width, degrees (20, an M900 / Oculus class fan; 10
    /// for an M450 class): a target outside it is not seen ([`aperture`]).
    pub vertical_fov_deg: f64,
    /// Tilt of the fan's axis below the vehicle's axis, degrees (3: a few
    /// degrees down, as FLS are mounted).
    pub tilt_deg: f64,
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
    /// Bottom echoes per square metre of seabed the fan lights, per ping
    /// (fls over a seabed; 5e-4: about 5 echoes a ping at 10 m altitude).
    pub bottom_echoes_per_m2: f64,
}

impl Default for SonarParams {
    fn default() -> Self {
        SonarParams {
            kind: SonarKind::Gate,
            fov_deg: 120.0,
            max_range_m: 110.0,
            min_range_m: 0.0,
            vertical_fov_deg: 20.0,
            tilt_deg: 3.0,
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
            bottom_echoes_per_m2: 5e-4,
        }
    }
}

/// Written out with the keys its kind reads: the fan for every kind, the rest
/// for an fls only (so a gate run's `scenario.toml` lists no unused terms).
impl Serialize for SonarParams {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let fls = self.kind.pings();
        let mut st = ser.serialize_struct("SonarParams", if fls { 22 } else { 6 })?;
        st.serialize_field("kind", &self.kind)?;
        st.serialize_field("fov_deg", &self.fov_deg)?;
        st.serialize_field("max_range_m", &self.max_range_m)?;
        st.serialize_field("min_range_m", &self.min_range_m)?;
        st.serialize_field("vertical_fov_deg", &self.vertical_fov_deg)?;
        st.serialize_field("tilt_deg", &self.tilt_deg)?;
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
            st.serialize_field("bottom_echoes_per_m2", &self.bottom_echoes_per_m2)?;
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
    /// Not a sonar: position reports over the scenario's acoustic modem
    /// channel (`[modem]`, [`crate::modem`]), filtered
    /// ([`crate::tracking::ReportFilter`]).
    Modem,
    /// An fls and a modem: the sonar's track near, the modem's reports far
    /// and while the sonar has none ([`crate::tracking::Fused`]).
    Fused,
}

impl SonarKind {
    /// Whether the kind has a forward-looking sonar that pings (fls, fused).
    pub fn pings(self) -> bool {
        matches!(self, SonarKind::Fls | SonarKind::Fused)
    }

    /// Whether the kind hears position reports over the modem (modem, fused).
    pub fn hears(self) -> bool {
        matches!(self, SonarKind::Modem | SonarKind::Fused)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serialised_tables_round_trip_with_the_keys_of_their_kind() {
        let gate = SonarParams::default();
        let text = toml::to_string(&gate).unwrap();
        assert_eq!(text.lines().count(), 6, "{text}");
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
}
