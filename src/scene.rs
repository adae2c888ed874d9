//! The start-of-step snapshot: what every vehicle's sensor, estimator and pilot
//! may read of the others (each vehicle's pose, addressed by [`VehicleId`],
//! and the world's obstacles), with the neighbour queries over it through the
//! fleet's [`Grid`], rebuilt every step.

use crate::model::Pose;
use crate::obstacle::Obstacles;
use crate::spatial::{Grid, VehicleId};

/// Up to this many vehicles, neighbour queries look at them all instead of
/// through a grid.
pub const SMALL_WORLD: usize = 16;
/// The grid's cell is the widest neighbourhood over this while the fleet fills
/// its dense layout: a query then reads one range of cells per row, and fine
/// cells keep the box's rows close to the box.
const DENSE_CELLS_PER_REACH: f64 = 8.0;
/// The cell over the widest neighbourhood for a fleet spread too thinly for
/// the dense layout: a hashed query looks up each cell, so a ping's fan box
/// should touch about a dozen.
const HASHED_CELLS_PER_REACH: f64 = 2.0;

/// Neighbour queries over the fleet's positions, kept by the world and
/// rebuilt at every step's start.
#[derive(Debug, Clone)]
pub struct Neighbours {
    grid: Grid,
    reach_m: f64,
}

impl Neighbours {
    /// Queries out to `reach_m` (the widest any sensor or pilot asks about).
    pub fn new(reach_m: f64) -> Neighbours {
        Neighbours {
            grid: Grid::with_cells(
                (reach_m / DENSE_CELLS_PER_REACH).max(0.5),
                (reach_m / HASHED_CELLS_PER_REACH).max(1.0),
            ),
            reach_m,
        }
    }

    /// The widest query it serves, m.
    pub fn reach_m(&self) -> f64 {
        self.reach_m
    }

    /// Whether queries go through the grid (else they scan every vehicle).
    fn gridded(&self, n: usize) -> bool {
        self.reach_m > 0.0 && n > SMALL_WORLD
    }

    /// Bins the poses for this step's queries.
    pub fn rebuild(&mut self, poses: &[Pose]) {
        if self.gridded(poses.len()) {
            self.grid.rebuild(poses.iter().map(|p| (p.x_m, p.y_m)));
        }
    }

    /// The scene of `poses` (binned by the last [`rebuild`](Self::rebuild)) at `t_s`.
    pub fn scene<'a>(&'a self, poses: &'a [Pose], t_s: f64, dt_s: f64) -> Scene<'a> {
        Scene {
            poses,
            believed: poses,
            grid: self.gridded(poses.len()).then_some(&self.grid),
            t_s,
            dt_s,
            obstacles: None,
        }
    }
}

/// The fleet at the start of a step.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// Every vehicle's pose, by id.
    pub poses: &'a [Pose],
    /// Every vehicle's pose as it believes it to be (its navigation's
    /// estimate, [`crate::navigation`]; the true pose when it has none), by id.
    pub believed: &'a [Pose],
    grid: Option<&'a Grid>,
    /// Time at the start of the step, s.
    pub t_s: f64,
    /// The step, s.
    pub dt_s: f64,
    /// The world's obstacles, if it has any (what a sonar's ping sees; no
    /// vehicle's pilot reads them).
    pub obstacles: Option<&'a Obstacles>,
}

impl<'a> Scene<'a> {
    /// A scene of `poses` with no grid: every query scans them all.
    pub fn scanned(poses: &'a [Pose], t_s: f64, dt_s: f64) -> Scene<'a> {
        Scene {
            poses,
            believed: poses,
            grid: None,
            t_s,
            dt_s,
            obstacles: None,
        }
    }

    /// The same scene with these obstacles in it.
    #[inline]
    pub fn with_obstacles(mut self, obstacles: Option<&'a Obstacles>) -> Scene<'a> {
        self.obstacles = obstacles;
        self
    }

    /// The same scene with these believed poses (one per vehicle).
    pub fn believing(self, believed: &'a [Pose]) -> Scene<'a> {
        debug_assert_eq!(believed.len(), self.poses.len());
        Scene { believed, ..self }
    }

    /// Every vehicle within `r_m` of (x, y) with its distance, m: through the
    /// grid, or for a small world by looking at them all (in arena order).
    #[inline]
    pub fn near(&self, x: f64, y: f64, r_m: f64, mut f: impl FnMut(VehicleId, f64)) {
        match self.grid {
            Some(grid) => grid.for_each_within(x, y, r_m, f),
            None => {
                for (j, p) in self.poses.iter().enumerate() {
                    let (dx, dy) = (p.x_m - x, p.y_m - y);
                    let d2 = dx * dx + dy * dy;
                    if d2 <= r_m * r_m {
                        f(j, d2.sqrt());
                    }
                }
            }
        }
    }

    /// Every vehicle but `me` that may lie in the box `lo`..`hi` of offsets
    /// (north, east, m) from `me`, with its offset: those in the grid cells the
    /// box touches, or in a small world all of them (in arena order).
    #[inline]
    pub fn around(
        &self,
        me: VehicleId,
        (lo, hi): ((f64, f64), (f64, f64)),
        mut f: impl FnMut(VehicleId, f64, f64),
    ) {
        let own = &self.poses[me];
        let (x, y) = (own.x_m, own.y_m);
        match self.grid {
            Some(grid) => {
                grid.for_each_in_box((x + lo.0, y + lo.1), (x + hi.0, y + hi.1), |j, px, py| {
                    if j != me {
                        f(j, px - x, py - y);
                    }
                })
            }
            None => {
                for (j, p) in self.poses.iter().enumerate() {
                    if j != me {
                        f(j, p.x_m - x, p.y_m - y);
                    }
                }
            }
        }
    }
}
