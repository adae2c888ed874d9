//! Validation of navigation errors (`[navigation]`, a vehicle's `navigation`).

use crate::navigation::NavigationParams;

use super::super::error::Invalid;
use super::{Table, at_most, non_negative};

/// Every error finite and non-negative; the bias and scale below what dead
/// reckoning means (a heading bias under 90 degrees, a scale error under 1).
pub(super) fn check(t: Table, p: &NavigationParams) -> Result<(), Invalid> {
    non_negative(p.heading_bias_sd_deg)
        .and_then(|()| at_most(p.heading_bias_sd_deg, 90.0))
        .map_err(t.at("heading_bias_sd_deg"))?;
    non_negative(p.speed_scale_sd)
        .and_then(|()| at_most(p.speed_scale_sd, 1.0))
        .map_err(t.at("speed_scale_sd"))?;
    non_negative(p.heading_walk_deg_per_sqrt_s).map_err(t.at("heading_walk_deg_per_sqrt_s"))?;
    non_negative(p.position_walk_m_per_sqrt_s).map_err(t.at("position_walk_m_per_sqrt_s"))?;
    Ok(())
}
