//! From a validated [`Scenario`] to a [`World`] and its [`Metrics`].

use crate::angle::deg_to_rad;
use crate::control::SlidingModeHeading;
use crate::formation::{AlphaBeta, RangeBearingFollower, SlotFollower, SlotFrame};
use crate::guidance::LosGuidance;
use crate::metrics::{FollowerSpec, Metrics, Thresholds};
use crate::model::{SteeringModel, VehicleState};
use crate::ocean::CurrentField;
use crate::sim::{FollowLaw, Pilot, SonarFollower, Vehicle, World};
use crate::sonar::{Fls, Sonar, SonarKind};
use crate::tracking::{Search, Tracker};

use super::{Invalid, Scenario};

/// A scenario ready to run.
#[derive(Debug, Clone)]
pub struct Built {
    /// The world at t = 0.
    pub world: World,
    /// Its statistics, empty.
    pub metrics: Metrics,
}

/// Builds the world: models, controller designs, guidance, sensors.
///
/// The scenario must have passed [`Scenario::validate`]; what can still fail here
/// is the control design (an uncontrollable model, no zero pole).
pub fn build(sc: &Scenario) -> Result<Built, Invalid> {
    let wrap = sc.simulation.angle_wrap;
    let names: Vec<&String> = sc.vehicles.keys().collect();
    let mut vehicles = Vec::with_capacity(names.len());
    let mut initial = Vec::with_capacity(names.len());
    let mut followers = Vec::new();
    let mut missions = Vec::new();
    for (i, (name, v)) in sc.vehicles.iter().enumerate() {
        let at = format!("vehicles.{name}");
        let model =
            SteeringModel::new(v.model).map_err(|m| Invalid::new(format!("{at}.model"), m))?;
        let start = [v.start.x_m, v.start.y_m];
        let pilot = if let Some(m) = &v.mission {
            let ap = v.autopilot.unwrap_or_default();
            let autopilot = SlidingModeHeading::design(&model.a, &model.b, &ap)
                .map_err(|e| Invalid::new(format!("{at}.autopilot.poles"), e.to_string()))?;
            missions.push((i, name.clone(), m.waypoints.len()));
            Pilot::Mission {
                guidance: LosGuidance::new(m, start, wrap),
                autopilot,
                speed_mps: m.speed_mps,
            }
        } else {
            let f = v.follow.as_ref().expect("validated: mission or follow");
            let target = names
                .iter()
                .position(|n| **n == f.target)
                .expect("validated target");
            let rb = RangeBearingFollower::new(f, wrap);
            followers.push(FollowerSpec {
                vehicle: i,
                name: name.clone(),
                target: f.target.clone(),
                range_cmd_m: rb.range_cmd_m(),
                bearing_cmd_rad: rb.bearing_cmd_rad(),
                fls: None,
            });
            let (range_cmd, bearing_cmd) = (rb.range_cmd_m(), rb.bearing_cmd_rad());
            let law = match f.frame {
                SlotFrame::Follower => FollowLaw::RangeBearing(rb),
                SlotFrame::Target => {
                    let ap = v.autopilot.unwrap_or_default();
                    let autopilot =
                        SlidingModeHeading::design(&model.a, &model.b, &ap).map_err(|e| {
                            Invalid::new(format!("{at}.autopilot.poles"), e.to_string())
                        })?;
                    FollowLaw::Slot {
                        law: SlotFollower::new(
                            f.range_m,
                            f.angle_deg,
                            f.slot_law,
                            f.avoidance,
                            (f.min_speed_mps, f.max_speed_mps),
                        ),
                        autopilot,
                        estimator: AlphaBeta::new(0.3, 0.02),
                    }
                }
            };
            let sp = v.sonar.unwrap_or_default();
            if sp.kind == SonarKind::Fls {
                let sonar = Fls::new(&sp, sc.simulation.dt_s, sc.simulation.seed, i);
                if let Some(f) = followers.last_mut() {
                    f.fls = Some((target, sonar.rate_hz(), sc.simulation.dt_s));
                }
                Pilot::SonarFollow(Box::new(SonarFollower {
                    target,
                    sonar,
                    tracker: Tracker::new(&v.tracker.unwrap_or_default())
                        .with_slot(range_cmd, bearing_cmd),
                    search: Search::new(&v.search.unwrap_or_default()),
                    law,
                    pinged: None,
                }))
            } else {
                Pilot::Follow {
                    target,
                    sonar: Sonar::new(&sp),
                    law,
                }
            }
        };
        vehicles.push(Vehicle {
            name: name.clone(),
            model,
            pilot,
        });
        initial.push(VehicleState {
            x_m: v.start.x_m,
            y_m: v.start.y_m,
            psi_rad: deg_to_rad(v.start.heading_deg),
            v_mps: v.start.v_mps,
            r_radps: deg_to_rad(v.start.r_degps),
        });
    }
    let n = vehicles.len();
    let world = World::new(
        vehicles,
        initial,
        CurrentField::Uniform(sc.current),
        sc.simulation.integrator,
        sc.simulation.dt_s,
        sc.simulation.max_steps(),
    );
    let sep = &sc.separation;
    let metrics = Metrics::with_fleet(
        n,
        followers,
        missions,
        sc.metrics.converge_tol_m,
        Some(Thresholds {
            collision_m: sep.collision_m,
            near_miss_m: sep.near_miss_m,
            search_radius_m: sep.search_radius_m,
        }),
        (sc.output.record_every, sc.simulation.max_steps()),
    );
    Ok(Built { world, metrics })
}
