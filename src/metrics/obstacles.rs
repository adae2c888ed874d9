//! Obstacle statistics: each vehicle's closest clearance, its collisions
//! with obstacles, its steering effort and a follower's time out of
//! formation.
//!
//! A vehicle collides with an obstacle when its centre comes within
//! [`COLLISION_M`] of the obstacle's surface (half a REMUS hull's 1.6 m
//! length: its nose or tail touches); one collision is counted per entry into
//! that zone. The clearance is the distance from the centre to the nearest
//! surface (the obstacles' spatial index answers it). A follower is out of
//! formation while it is farther than `out_of_formation_m` from its slot.
//! The effort is the rudder the actuators delivered: its RMS, its largest
//! magnitude and the time spent at the limit.

use std::sync::Arc;

use serde::Serialize;

use crate::angle::rad_to_deg;
use crate::obstacle::Obstacles;
use crate::sim::StepView;

/// Clearance below which a vehicle has hit an obstacle, m.
pub const COLLISION_M: f64 = 0.8;
/// Slot error beyond which a follower is out of formation, m (unless set).
pub const OUT_OF_FORMATION_M: f64 = 5.0;

/// One collision with an obstacle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleCollision {
    /// Vehicle name.
    pub vehicle: String,
    /// Index of the obstacle (scenario entries first, then the field).
    pub obstacle: usize,
    /// Time of the step it began in, s.
    pub t_s: f64,
}

/// One vehicle's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleObstacles {
    /// Vehicle name.
    pub name: String,
    /// Least distance from its centre to an obstacle's surface, m.
    pub closest_clearance_m: f64,
    /// When, s.
    pub closest_at_s: f64,
    /// Collisions.
    pub collisions: u64,
    /// RMS rudder, degrees.
    pub rudder_rms_deg: f64,
    /// Largest rudder magnitude, degrees.
    pub rudder_max_abs_deg: f64,
    /// The actuators' rudder limit, degrees (absent: unlimited).
    pub rudder_limit_deg: Option<f64>,
    /// Time at the rudder limit, s.
    pub time_at_rudder_limit_s: f64,
    /// A follower's time farther than `out_of_formation_m` from its slot, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_out_of_formation_s: Option<f64>,
}

/// What `summary.json` says of the obstacles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleSummary {
    /// Obstacles in the world.
    pub count: usize,
    /// Clearance of a collision, m.
    pub collision_m: f64,
    /// Slot error of a follower out of formation, m.
    pub out_of_formation_m: f64,
    /// Every collision, in time order.
    pub collisions: Vec<ObstacleCollision>,
    /// Per vehicle, in arena order.
    pub vehicles: Vec<VehicleObstacles>,
}

#[derive(Debug, Clone)]
struct Acc {
    closest: (f64, f64),
    touching: bool,
    rudder2: f64,
    rudder_max: f64,
    at_limit: u64,
    out: u64,
    follower: bool,
}

/// The accumulator.
#[derive(Debug, Clone)]
pub struct ObstacleAcc {
    obstacles: Arc<Obstacles>,
    names: Vec<String>,
    limits_rad: Vec<f64>,
    dt_s: f64,
    out_m: f64,
    steps: u64,
    per: Vec<Acc>,
    collisions: Vec<ObstacleCollision>,
}

impl ObstacleAcc {
    /// Statistics over these obstacles for vehicles `names` with rudder
    /// limits `limits_rad` (infinite: none), stepped every `dt_s`.
    pub fn new(
        obstacles: Arc<Obstacles>,
        names: Vec<String>,
        limits_rad: Vec<f64>,
        dt_s: f64,
    ) -> ObstacleAcc {
        let n = names.len();
        ObstacleAcc {
            obstacles,
            names,
            limits_rad,
            dt_s,
            out_m: OUT_OF_FORMATION_M,
            steps: 0,
            per: vec![
                Acc {
                    closest: (f64::INFINITY, 0.0),
                    touching: false,
                    rudder2: 0.0,
                    rudder_max: 0.0,
                    at_limit: 0,
                    out: 0,
                    follower: false,
                };
                n
            ],
            collisions: Vec::with_capacity(64),
        }
    }

    /// One step.
    pub fn on_step(&mut self, view: &StepView<'_>) {
        self.steps += 1;
        for (i, (p, tel)) in view.poses.iter().zip(view.telemetry).enumerate() {
            let a = &mut self.per[i];
            let Some((c, k)) = self.obstacles.nearest(p.x_m, p.y_m) else {
                continue;
            };
            if c < a.closest.0 {
                a.closest = (c, view.t_s);
            }
            let touching = c < COLLISION_M;
            if touching && !a.touching {
                self.collisions.push(ObstacleCollision {
                    vehicle: self.names[i].clone(),
                    obstacle: k,
                    t_s: view.t_s,
                });
            }
            a.touching = touching;
            let d = tel.rudder_rad.abs();
            a.rudder2 += d * d;
            a.rudder_max = a.rudder_max.max(d);
            a.at_limit += (d >= self.limits_rad[i] * (1.0 - 1e-9)) as u64;
            let e = tel.slot_error_m(p.x_m, p.y_m);
            a.follower |= e.is_finite();
            a.out += (e > self.out_m) as u64;
        }
    }

    /// The summary so far.
    pub fn summary(&self) -> ObstacleSummary {
        let n = self.steps.max(1) as f64;
        ObstacleSummary {
            count: self.obstacles.len(),
            collision_m: COLLISION_M,
            out_of_formation_m: self.out_m,
            collisions: self.collisions.clone(),
            vehicles: self
                .per
                .iter()
                .enumerate()
                .map(|(i, a)| VehicleObstacles {
                    name: self.names[i].clone(),
                    closest_clearance_m: a.closest.0,
                    closest_at_s: a.closest.1,
                    collisions: self
                        .collisions
                        .iter()
                        .filter(|c| c.vehicle == self.names[i])
                        .count() as u64,
                    rudder_rms_deg: rad_to_deg((a.rudder2 / n).sqrt()),
                    rudder_max_abs_deg: rad_to_deg(a.rudder_max),
                    rudder_limit_deg: self.limits_rad[i]
                        .is_finite()
                        .then(|| rad_to_deg(self.limits_rad[i])),
                    time_at_rudder_limit_s: a.at_limit as f64 * self.dt_s,
                    time_out_of_formation_s: a.follower.then_some(a.out as f64 * self.dt_s),
                })
                .collect(),
        }
    }
}
