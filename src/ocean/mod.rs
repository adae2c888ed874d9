//! The ocean: currents, and the seabed ([`seabed`]).
//!
//! The thesis adds a constant current (Uc north, Vc east) to the kinematics of
//! every vehicle; it does not enter the dynamics, which are relative to the water.

pub mod seabed;

pub use seabed::{Seabed, SeabedGrid};

use serde::{Deserialize, Serialize};

/// A current field: what the water does at a place and time.
///
/// One variant today; fields that vary in space or time become further variants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurrentField {
    /// The same current everywhere, always.
    Uniform(Current),
}

impl Default for CurrentField {
    fn default() -> Self {
        CurrentField::Uniform(Current::default())
    }
}

impl CurrentField {
    /// Current over ground at (x north, y east) and time t, as (north, east) m/s.
    #[inline]
    pub fn at(&self, _x_m: f64, _y_m: f64, _t_s: f64) -> (f64, f64) {
        match *self {
            CurrentField::Uniform(c) => (c.north, c.east),
        }
    }
}

/// A uniform current, m/s (the thesis's Uc north and Vc east).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Current {
    /// Northward component Uc, m/s.
    pub north: f64,
    /// Eastward component Vc, m/s.
    pub east: f64,
}
