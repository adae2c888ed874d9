//! The modem channel of a scenario's `[modem]` table.

use crate::modem::{Channel, ModemParams};
use crate::spatial::VehicleId;

use super::Scenario;

/// The channel of a validated scenario's `[modem]` table, if it has one.
pub fn channel(sc: &Scenario) -> Option<Channel> {
    sc.modem
        .as_ref()
        .map(|m| Channel::new(m, broadcasters(m, sc)))
}

/// The broadcasters' arena indices in slot order (every vehicle when none
/// are listed).
pub(super) fn broadcasters(m: &ModemParams, sc: &Scenario) -> Vec<VehicleId> {
    if m.broadcasters.is_empty() {
        (0..sc.vehicles.len()).collect()
    } else {
        m.broadcasters
            .iter()
            .map(|n| sc.vehicles.get_index_of(n).expect("validated broadcaster"))
            .collect()
    }
}
