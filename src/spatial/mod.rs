//! Uniform grids, so that a query near a place costs about the items near it,
//! not their number; and [`VehicleId`], a vehicle's index in the arena.
//!
//! - [`Grid`]: points (the fleet's positions) rebuilt every step by counting
//!   sort (O(N), no allocation after the first build), dense over the points'
//!   rectangle or hashed when they are spread thinly: the start-of-step
//!   scene's neighbour queries (`crate::scene`) and the separation metric;
//! - [`BoxGrid`]: items by their bounding boxes, built once, each listed in
//!   every cell its box touches: the obstacles' pieces (`crate::obstacle`),
//!   with box queries and a nearest-item search.
//!
//! Both keep their cells row by row with the same cell arithmetic and the same
//! counting sort (`cells`). The module depends on nothing else of the crate.

mod boxes;
mod cells;
mod grid;

pub use boxes::BoxGrid;
pub use grid::Grid;

/// Index of a vehicle in the world's arena (the order of the scenario's vehicles).
pub type VehicleId = usize;
