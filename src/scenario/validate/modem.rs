//! Validation of the modem channel (`[modem]`) and of the followers that use it.

use crate::formation::FollowParams;
use crate::modem::{ModemParams, Rate, rates::RATES};

use super::super::Scenario;
use super::super::error::{Bounds, ErrorKind, Invalid};
use super::{Table, at_most, finite, non_negative, positive};

/// A modem follower: the scenario has a channel and its target broadcasts.
pub(super) fn check_follower(t: Table, f: &FollowParams, sc: &Scenario) -> Result<(), Invalid> {
    let Some(m) = &sc.modem else {
        return Err(t.at("sonar.kind")(ErrorKind::ModemWithoutChannel));
    };
    if !m.broadcasters.is_empty() && !m.broadcasters.contains(&f.target) {
        return Err(t.at("follow.target")(ErrorKind::TargetNotBroadcasting {
            target: f.target.clone(),
        }));
    }
    Ok(())
}

/// The channel's numbers, its frame error table and its broadcasters.
pub(super) fn check_channel(m: &ModemParams, sc: &Scenario) -> Result<(), Invalid> {
    let t = Table("modem");
    let Some(rate) = Rate::of(m.rate) else {
        return Err(t.at("rate")(ErrorKind::OutOfRange {
            value: m.rate.into(),
            min: 0.0,
            max: (RATES.len() - 1) as f64,
            bounds: Bounds::Closed,
        }));
    };
    let Some(frames) = rate.frames_for(m.message_bytes) else {
        return Err(t.at("message_bytes")(ErrorKind::MessageTooLarge {
            bytes: m.message_bytes,
            rate: m.rate,
            frames: rate.frames,
            frame_bytes: rate.frame_bytes,
        }));
    };
    positive(m.slot_s).map_err(t.at("slot_s"))?;
    let dt_s = sc.simulation.dt_s;
    if m.slot_s < dt_s {
        return Err(t.at("slot_s")(ErrorKind::Below {
            value: m.slot_s,
            other: dt_s,
            other_key: "simulation.dt_s",
        }));
    }
    let airtime_s = rate.airtime_s(frames);
    if m.slot_s < airtime_s {
        return Err(t.at("slot_s")(ErrorKind::SlotShorterThanAirtime {
            slot_s: m.slot_s,
            airtime_s,
        }));
    }
    positive(m.sound_speed_mps).map_err(t.at("sound_speed_mps"))?;
    positive(m.coast_s).map_err(t.at("coast_s"))?;
    non_negative(m.report_position_sd_m).map_err(t.at("report_position_sd_m"))?;
    non_negative(m.report_velocity_sd_mps).map_err(t.at("report_velocity_sd_mps"))?;
    positive(m.target_accel_psd_m2_per_s3).map_err(t.at("target_accel_psd_m2_per_s3"))?;
    let fe = &m.frame_error;
    if fe.range_m.is_empty() || fe.range_m.len() != fe.probability.len() {
        return Err(t.at("frame_error.probability")(ErrorKind::LengthMismatch {
            len: fe.probability.len(),
            other_key: "range_m",
            other_len: fe.range_m.len(),
        }));
    }
    for (i, &r) in fe.range_m.iter().enumerate() {
        let key = || format!("modem.frame_error.range_m[{i}]");
        non_negative(r).map_err(|k| Invalid::at(key(), k))?;
        if i > 0 && r <= fe.range_m[i - 1] {
            return Err(Invalid::at(
                key(),
                ErrorKind::NotIncreasing { index: i, value: r },
            ));
        }
    }
    for (i, &p) in fe.probability.iter().enumerate() {
        let key = || format!("modem.frame_error.probability[{i}]");
        finite(p)
            .and_then(|()| non_negative(p))
            .and_then(|()| at_most(p, 1.0))
            .map_err(|k| Invalid::at(key(), k))?;
    }
    for (i, name) in m.broadcasters.iter().enumerate() {
        let key = || format!("modem.broadcasters[{i}]");
        if !sc.vehicles.contains_key(name) {
            return Err(Invalid::at(
                key(),
                ErrorKind::UnknownVehicle {
                    name: name.clone(),
                    known: sc.vehicles.keys().cloned().collect(),
                },
            ));
        }
        if m.broadcasters[..i].contains(name) {
            return Err(Invalid::at(
                key(),
                ErrorKind::DuplicateBroadcaster { name: name.clone() },
            ));
        }
    }
    Ok(())
}
