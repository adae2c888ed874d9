//! How a run ends.

use crate::model::Breach;

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// Every mission vehicle reached its last waypoint.
    MissionComplete,
    /// The time limit was reached.
    TimeLimit,
}

/// A run that could not go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A state became one the vehicle cannot be in: NaN or infinite, or
    /// beyond its model's envelope.
    #[error(
        "simulation diverged at t = {} s: vehicle '{vehicle}' has {breach} (state {})",
        seconds(*t_s),
        components(state)
    )]
    Diverged {
        /// Time at the end of the step that blew up, s.
        t_s: f64,
        /// Vehicle name.
        vehicle: String,
        /// What is wrong with its state.
        breach: Breach,
        /// Its state, component by component (name with unit, value).
        state: Vec<(&'static str, f64)>,
    },
    /// A vehicle's controller (a caller's) could not decide its command.
    #[error("the controller of vehicle '{vehicle}' failed at t = {} s: {message}", seconds(*t_s))]
    Controller {
        /// Time at the start of the step, s.
        t_s: f64,
        /// Vehicle name.
        vehicle: String,
        /// Why, in the controller's words.
        message: String,
    },
}

/// A time to the microsecond, without trailing zeros (3.8 s, not
/// 3.8000000000000003 s).
fn seconds(t: f64) -> String {
    let s = format!("{t:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn components(state: &[(&'static str, f64)]) -> String {
    state
        .iter()
        .map(|(k, v)| format!("{k} = {v:.6e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
