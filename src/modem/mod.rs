//! Acoustic modems: position reports broadcast over a shared, slow, lossy
//! channel, the baseline a forward-looking sonar is measured against
//! (docs/modem.md).
//!
//! Every broadcaster sends its position, course and speed in one packet per
//! slot of a TDMA cycle ([`channel`]): with N broadcasters and slots of `slot_s`
//! each is heard once every `N slot_s`. A packet takes `airtime_s` to send at
//! its WHOI Micro-Modem rate ([`rates`]), travels `range / c`, and each of its
//! frames is lost with a probability interpolated in range from a table. A
//! follower's [`Modem`] sensor hears the packets and delivers its target's
//! reports when they arrive; [`crate::tracking::ReportFilter`] filters them
//! and propagates the estimate to the present.

pub mod channel;
mod fused;
pub mod rates;
mod receiver;

pub use channel::{Channel, FrameErrorCurve};
pub use fused::FusedSensor;
pub use rates::Rate;
pub use receiver::Modem;

use serde::{Deserialize, Serialize};

/// The modem channel as a scenario gives it (`[modem]`; used by followers
/// with `sonar.kind = "modem"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModemParams {
    /// WHOI Micro-Modem packet rate, 0 to 5 ([`rates::RATES`]).
    pub rate: u32,
    /// TDMA slot length, s: each broadcaster sends once per cycle of
    /// `broadcasters x slot_s`.
    pub slot_s: f64,
    /// Speed of sound, m/s.
    pub sound_speed_mps: f64,
    /// Size of one position report, bytes (sent in whole frames; larger than
    /// the rate's packet is refused).
    pub message_bytes: u32,
    /// The vehicles that broadcast, in slot order; empty = every vehicle in
    /// scenario order.
    pub broadcasters: Vec<String>,
    /// After this long without a report the follower's estimate stops
    /// moving and the target counts as lost, s.
    pub coast_s: f64,
    /// Frame error probability against range.
    pub frame_error: FrameErrorSpec,
    /// The follower's filter: standard deviation of a report's position about
    /// the sender's navigated track, per axis, m.
    pub report_position_sd_m: f64,
    /// The follower's filter: standard deviation of a report's velocity, per
    /// axis, m/s.
    pub report_velocity_sd_mps: f64,
    /// The follower's filter: power spectral density of the target's
    /// acceleration, per axis, m^2/s^3.
    pub target_accel_psd_m2_per_s3: f64,
}

impl ModemParams {
    /// The report filter's model of a follower on this channel.
    pub fn report_model(&self) -> crate::tracking::ReportModel {
        crate::tracking::ReportModel {
            position_sd_m: self.report_position_sd_m,
            velocity_sd_mps: self.report_velocity_sd_mps,
            accel_psd_m2_per_s3: self.target_accel_psd_m2_per_s3,
            coast_s: self.coast_s,
        }
    }
}

/// The frame error table: probabilities at ranges, interpolated linearly
/// between them and held beyond the ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameErrorSpec {
    /// Ranges, m, increasing.
    pub range_m: Vec<f64>,
    /// Frame error probability at each range, 0..1.
    pub probability: Vec<f64>,
}

impl Default for FrameErrorSpec {
    /// An illustrative shallow-water PSK curve: 5 % of frames lost close in,
    /// 10 % at 1 km, half at 2 km, none heard past 3 km (docs/modem.md).
    fn default() -> Self {
        FrameErrorSpec {
            range_m: vec![0.0, 1000.0, 2000.0, 3000.0],
            probability: vec![0.05, 0.1, 0.5, 1.0],
        }
    }
}

impl Default for ModemParams {
    fn default() -> Self {
        ModemParams {
            rate: 1,
            slot_s: 4.0,
            sound_speed_mps: 1500.0,
            message_bytes: 32,
            broadcasters: Vec::new(),
            coast_s: 30.0,
            frame_error: FrameErrorSpec::default(),
            report_position_sd_m: 0.1,
            report_velocity_sd_mps: 0.05,
            target_accel_psd_m2_per_s3: 0.01,
        }
    }
}
