//! Scenarios: the TOML a user writes, the built-in presets, overrides
//! (`KEY=VALUE`), validation with errors that name the key and line, and the
//! build into a [`World`](crate::sim::World).
//!
//! This is an edge of the crate: it reads text. The simulation core never sees
//! TOML.
//!
//! ## Errors
//!
//! Validation ([`Scenario::validate`], [`Scenario::from_table`]) and the
//! build ([`build`]) give an [`Invalid`]: a key path and an [`ErrorKind`]
//! carrying the numbers. [`load`] gives a [`ScenarioError`]: the same kind
//! with the source, the line when the value came from the text, and the
//! [`Origin`], which names the override when one supplied the value.
//! [`locate`] places an [`Invalid`] found later (by [`build`]) the same way.
//! [`Override::parse`] gives an [`OverrideError`]. None of their messages
//! name a command-line flag; a program writes its own line from
//! [`ScenarioError::place`], [`ScenarioError::override_key`],
//! [`ScenarioError::key_beyond_override`] and [`ScenarioError::message`].
//!
//! ## Names and size
//!
//! A scenario's name becomes its output directory and must be 1 to
//! [`MAX_NAME_LEN`] ASCII letters, digits, `-`, `_` and `.` (not `.` or
//! `..`); vehicle names are the same without `.`. A scenario has at most
//! [`MAX_VEHICLES`] vehicles, formation included.

mod build;
mod depth;
mod error;
mod expand;
mod load;
mod locate;
mod model;
mod modem;
mod names;
mod obstacles;
mod overrides;
mod presets;
mod stability;
mod types;
mod validate;

pub use build::{Built, build};
pub use depth::{DepthSpec, SeabedSpec};
pub use error::{
    Bounds, ErrorKind, Invalid, NameProblem, Origin, OverrideError, OverrideErrorKind,
    ScenarioError,
};
pub use load::{Loaded, from_table, load, locate};
pub use model::ModelSpec;
pub use modem::channel as modem_channel;
pub use names::{
    MAX_NAME_LEN, MAX_VEHICLES, check_scenario_name, check_vehicle_name, scenario_name_from,
};
pub use overrides::Override;
pub use presets::{PRESETS, Preset, preset};
pub use stability::{StepTooLong, step_too_long};
pub use types::*;
