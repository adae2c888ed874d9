//! From a validated [`Scenario`] to a [`World`] and its [`Metrics`].

use crate::angle::deg_to_rad;
use crate::control::SlidingModeHeading;
use crate::formation::{RangeBearingFollower, Search, SlotFollower, SlotFrame};
use crate::guidance::LosGuidance;
use crate::metrics::{FollowerSpec, Metrics, Thresholds};
use std::sync::Arc;

use crate::model::{SteeringModel, VehicleState};
use crate::modem::{Channel, FusedSensor, Modem};
use crate::navigation::Navigation;
use crate::ocean::CurrentField;
use crate::sensor::Sensors;
use crate::sim::{Actuators, Follow, FollowLaw, Mission, Pilot, Role, Settings, Vehicle, World};
use crate::sonar::{Fls, Gate, SonarKind};
use crate::tracking::{AlphaBeta, DeadReckoning, Estimators, Fused, PassThrough, Tracker};

use super::{Invalid, Scenario, VehicleSpec};

/// A scenario ready to run.
#[derive(Debug)]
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
    let channel = super::modem::channel(sc).map(Arc::new);
    let mut vehicles = Vec::with_capacity(sc.vehicles.len());
    let mut followers = Vec::new();
    let mut missions = Vec::new();
    for (i, (name, v)) in sc.vehicles.iter().enumerate() {
        let at = format!("vehicles.{name}");
        let model =
            SteeringModel::new(v.model).map_err(|m| Invalid::new(format!("{at}.model"), m))?;
        let vehicle = if let Some(m) = &v.mission {
            missions.push((i, name.clone(), m.waypoints.len()));
            let autopilot = autopilot(&model, v, &at)?;
            let limit = autopilot.rudder_limit_rad;
            let pilot = Pilot::Mission(Mission {
                guidance: LosGuidance::new(m, [v.start.x_m, v.start.y_m], sc.simulation.angle_wrap),
                autopilot,
                speed_mps: m.speed_mps,
            });
            Vehicle::new(name.clone(), model, pilot).with_actuators(Actuators {
                rudder_limit_rad: limit,
                ..Actuators::default()
            })
        } else {
            let (vehicle, spec) = follower(sc, channel.as_ref(), i, name, v, model, &at)?;
            followers.push(spec);
            vehicle
        };
        let vehicle = match sc.navigation_of(v) {
            Some(p) if !p.is_exact() => {
                vehicle.with_navigation(Navigation::new(&p, sc.simulation.seed, i))
            }
            _ => vehicle,
        };
        let start = VehicleState {
            x_m: v.start.x_m,
            y_m: v.start.y_m,
            psi_rad: deg_to_rad(v.start.heading_deg),
            v_mps: v.start.v_mps,
            r_radps: deg_to_rad(v.start.r_degps),
        };
        vehicles.push((vehicle, start));
    }
    let n = vehicles.len();
    let world = World::new(
        vehicles,
        Settings {
            integrator: sc.simulation.integrator,
            current: CurrentField::Uniform(sc.current),
            dt_s: sc.simulation.dt_s,
            max_steps: sc.simulation.max_steps(),
        },
    );
    let sep = &sc.separation;
    let metrics = Metrics::new(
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

/// The sliding-mode heading autopilot of vehicle `v`, designed from its model.
fn autopilot(
    model: &SteeringModel,
    v: &VehicleSpec,
    at: &str,
) -> Result<SlidingModeHeading, Invalid> {
    SlidingModeHeading::design(&model.a, &model.b, &v.autopilot.unwrap_or_default())
        .map_err(|e| Invalid::new(format!("{at}.autopilot.poles"), e.to_string()))
}

/// Follower `i` (named `name`): its law, sensor, estimator and search, and what
/// the statistics need to know of it.
fn follower(
    sc: &Scenario,
    channel: Option<&Arc<Channel>>,
    i: usize,
    name: &str,
    v: &VehicleSpec,
    model: SteeringModel,
    at: &str,
) -> Result<(Vehicle<SteeringModel>, FollowerSpec), Invalid> {
    let f = v.follow.as_ref().expect("validated: mission or follow");
    let target = sc
        .vehicles
        .get_index_of(&f.target)
        .expect("validated target");
    let rb = RangeBearingFollower::new(f, sc.simulation.angle_wrap);
    let (range_cmd, bearing_cmd) = (rb.range_cmd_m(), rb.bearing_cmd_rad());
    let (law, slot) = match f.frame {
        SlotFrame::Follower => {
            let slot = rb.slot_geometry();
            (FollowLaw::RangeBearing(rb), slot)
        }
        SlotFrame::Target => {
            let law = SlotFollower::new(
                f.range_m,
                f.angle_deg,
                f.slot_law,
                f.avoidance,
                (f.min_speed_mps, f.max_speed_mps),
            );
            let slot = law.slot_geometry();
            let autopilot = autopilot(&model, v, at)?;
            (FollowLaw::Slot { law, autopilot }, slot)
        }
    };
    let sp = v.sonar.unwrap_or_default();
    let mut spec = FollowerSpec {
        vehicle: i,
        name: name.to_string(),
        target: f.target.clone(),
        range_cmd_m: range_cmd,
        bearing_cmd_rad: bearing_cmd,
        fls: None,
        modem: None,
    };
    let (sensor, estimator, search) = if sp.kind == SonarKind::Fused {
        let channel = channel.expect("validated: a fused follower has a channel");
        let coast_s = sc.modem.as_ref().map_or(f64::INFINITY, |m| m.coast_s);
        let sonar = Fls::new(&sp, sc.simulation.dt_s, sc.simulation.seed, i);
        spec.fls = Some((target, sonar.rate_hz(), sc.simulation.dt_s));
        spec.modem = Some(Arc::clone(channel));
        let tracker =
            Tracker::new(&v.tracker.unwrap_or_default()).with_slot(range_cmd, bearing_cmd);
        let modem = Modem::new(Arc::clone(channel), sc.simulation.seed, i);
        (
            Sensors::Fused(Box::new(FusedSensor { fls: sonar, modem })),
            Estimators::Fused(Box::new(Fused::new(tracker, DeadReckoning::new(coast_s)))),
            Some(Search::new(&v.search.unwrap_or_default())),
        )
    } else if sp.kind == SonarKind::Fls {
        let sonar = Fls::new(&sp, sc.simulation.dt_s, sc.simulation.seed, i);
        spec.fls = Some((target, sonar.rate_hz(), sc.simulation.dt_s));
        let tracker =
            Tracker::new(&v.tracker.unwrap_or_default()).with_slot(range_cmd, bearing_cmd);
        (
            Sensors::Fls(Box::new(sonar)),
            Estimators::Tracker(Box::new(tracker)),
            Some(Search::new(&v.search.unwrap_or_default())),
        )
    } else if sp.kind == SonarKind::Modem {
        let channel = channel.expect("validated: a modem follower has a channel");
        let coast_s = sc.modem.as_ref().map_or(f64::INFINITY, |m| m.coast_s);
        spec.modem = Some(Arc::clone(channel));
        (
            Sensors::Modem(Box::new(Modem::new(
                Arc::clone(channel),
                sc.simulation.seed,
                i,
            ))),
            Estimators::DeadReckoning(DeadReckoning::new(coast_s)),
            None,
        )
    } else {
        let estimator = match f.frame {
            SlotFrame::Follower => Estimators::PassThrough(PassThrough::default()),
            SlotFrame::Target => Estimators::AlphaBeta(AlphaBeta::slot_law()),
        };
        (Sensors::Gate(Gate::new(&sp)), estimator, None)
    };
    let pilot = Pilot::Follow(Follow {
        target,
        law,
        search,
    });
    let actuators = Actuators {
        rudder_limit_rad: f.rudder_limit_deg.map_or(f64::INFINITY, deg_to_rad),
        ..Actuators::default()
    };
    let vehicle = Vehicle::new(name, model, pilot)
        .with_role(Role { target, slot })
        .with_sensor(sensor)
        .with_estimator(estimator)
        .with_actuators(actuators);
    Ok((vehicle, spec))
}
