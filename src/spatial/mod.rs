//! Spatial queries over the fleet: which vehicles are near a point.
//!
//! A uniform grid rebuilt every step by counting sort (O(N), no allocation after
//! the first build), dense over the fleet's rectangle or hashed when the fleet
//! is spread thinly, so neighbour queries cost about the number of vehicles
//! actually near instead of the whole fleet.

mod grid;

pub use grid::Grid;
