//! The stages of a step, in order (see the [`sim`](super) module docs). Each
//! stage of one vehicle reads only the start-of-step scene and writes only that
//! vehicle's own parts, so the world can run them vehicle by vehicle, on all
//! cores for a fleet.

pub(super) mod actuate;
pub(super) mod advance;
pub(super) mod command;
pub(super) mod estimate;
pub(super) mod navigate;
pub(super) mod observe;
pub(super) mod sense;
