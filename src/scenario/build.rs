//! From a validated [`Scenario`] to a [`World`] and its [`Metrics`].

use crate::angle::deg_to_rad;
use crate::avoidance::Avoidance;
use crate::control::SlidingModeHeading;
use crate::formation::{RangeBearingFollower, Search, SlotFollower, SlotFrame};
use crate::guidance::LosGuidance;
use crate::metrics::{EffortSpec, FollowerSpec, Metrics, ObstacleAcc, StraightLegs, Thresholds};
use crate::model::{Fin, FinParams, SteeringModel, Surge, THESIS_SPEED_MPS, VehicleState};
use crate::modem::{Channel, FusedSensor, Modem};
use crate::navigation::Navigation;
use crate::ocean::CurrentField;
use crate::sim::Sensors;
use crate::sim::{
    Actuators, Follow, FollowLaw, Mission, Pilot, Propulsion, Role, Settings, Vehicle, World,
};
use crate::sonar::{Fls, Gate, SonarKind};
use crate::tracking::{AlphaBeta, Estimators, Fused, PassThrough, ReportFilter, Tracker};

use super::{Invalid, Scenario, VehicleSpec};
use std::sync::Arc;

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
    let mut effort = Vec::with_capacity(sc.vehicles.len());
    let dt_s = sc.simulation.dt_s;
    for (i, (name, v)) in sc.vehicles.iter().enumerate() {
        let at = format!("vehicles.{name}");
        let model =
            SteeringModel::new(v.model).map_err(|m| Invalid::new(format!("{at}.model"), m))?;
        let surge = Surge::new(&v.propulsion.unwrap_or_default(), model.params.mass_kg());
        let (mut vehicle, law_limit) = if let Some(m) = &v.mission {
            missions.push((i, name.clone(), m.waypoints.len()));
            let autopilot = autopilot(&model, v, &at)?;
            let limit = autopilot.rudder_limit_rad;
            let pilot = Pilot::Mission(Mission {
                guidance: LosGuidance::new(m, [v.start.x_m, v.start.y_m], sc.simulation.angle_wrap),
                autopilot,
                speed_mps: m.speed_mps,
                depth: None,
            });
            let mut vehicle = Vehicle::new(name.clone(), model, pilot)
                .with_actuators(actuators(v, limit, limit, dt_s));
            if let Some(sp) = &v.sonar {
                // Only to avoid obstacles (validated): the sonar feeds the map.
                let sonar = Fls::new(sp, sc.simulation.dt_s, sc.simulation.seed, i);
                vehicle = with_avoidance(vehicle, v, &sonar, autopilot)
                    .with_sensor(Sensors::Fls(Box::new(sonar)));
            }
            (vehicle, limit)
        } else {
            let (vehicle, spec, limit) = follower(sc, channel.as_ref(), i, name, v, model, &at)?;
            followers.push(spec);
            (vehicle, limit)
        };
        if v.propulsion.is_some() {
            let u0 = v.start.u_mps.unwrap_or_else(|| cruise_speed(v));
            vehicle = vehicle.with_propulsion(Propulsion::new(surge, u0));
        }
        effort.push(EffortSpec {
            name: name.clone(),
            rudder_limit_rad: vehicle.actuators.fin.map_or(law_limit, |f| f.limit_rad()),
            surge,
            servo: vehicle.actuators.fin.is_some(),
            propulsion: vehicle.propulsion.is_some(),
        });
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
    )
    .with_obstacles(sc.obstacles());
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
    )
    .with_effort(
        effort,
        dt_s,
        StraightLegs {
            yaw_rate_radps: deg_to_rad(sc.metrics.straight_yaw_rate_degps),
            settle_s: sc.metrics.straight_settle_s,
        },
    );
    let metrics = match world.obstacles_shared() {
        Some(o) => {
            let names = world.vehicles().iter().map(|v| v.name.clone()).collect();
            let limits = world
                .vehicles()
                .iter()
                .map(|v| v.actuators.rudder_limit_rad)
                .collect();
            metrics.with_obstacles(ObstacleAcc::new(o, names, limits, sc.simulation.dt_s))
        }
        None => metrics,
    };
    Ok(Built { world, metrics })
}

/// The actuators of vehicle `v`, whose control law limits the rudder to
/// `law_limit_rad`: ideal ones (the appendix's) limited to `ideal_limit_rad`,
/// or with `[actuators]` a fin servo whose deflection limit (its own, else
/// the law's, else [`FinParams::DEFAULT_LIMIT_DEG`]) also limits the command.
fn actuators(v: &VehicleSpec, ideal_limit_rad: f64, law_limit_rad: f64, dt_s: f64) -> Actuators {
    let Some(f) = &v.actuators else {
        return Actuators {
            rudder_limit_rad: ideal_limit_rad,
            ..Actuators::default()
        };
    };
    let own = f
        .deflection_limit_deg
        .map(deg_to_rad)
        .unwrap_or(if law_limit_rad.is_finite() {
            law_limit_rad
        } else {
            deg_to_rad(FinParams::DEFAULT_LIMIT_DEG)
        });
    let limit = own.min(law_limit_rad);
    Actuators {
        rudder_limit_rad: limit,
        fin: Some(Fin::new(f, limit, dt_s)),
        ..Actuators::default()
    }
}

/// The speed a vehicle with propulsion starts at when its start gives none:
/// its mission's speed, or its follow law's nominal speed within its limits.
fn cruise_speed(v: &VehicleSpec) -> f64 {
    match (&v.mission, &v.follow) {
        (Some(m), _) => m.speed_mps,
        (None, Some(f)) => f.nominal_speed_mps.clamp(f.min_speed_mps, f.max_speed_mps),
        (None, None) => THESIS_SPEED_MPS,
    }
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

/// Follower `i` (named `name`): its law, sensor, estimator and search, what
/// the statistics need to know of it, and the rudder limit of its law, rad.
fn follower(
    sc: &Scenario,
    channel: Option<&Arc<Channel>>,
    i: usize,
    name: &str,
    v: &VehicleSpec,
    model: SteeringModel,
    at: &str,
) -> Result<(Vehicle<SteeringModel>, FollowerSpec, f64), Invalid> {
    let f = v.follow.as_ref().expect("validated: mission or follow");
    let target = sc
        .vehicles
        .get_index_of(&f.target)
        .expect("validated target");
    let rb = RangeBearingFollower::new(f, sc.simulation.angle_wrap).with_step(sc.simulation.dt_s);
    let (range_cmd, bearing_cmd) = (rb.range_cmd_m(), rb.bearing_cmd_rad());
    let follow_limit = f.rudder_limit_deg.map_or(f64::INFINITY, deg_to_rad);
    let mut heading_autopilot = None;
    let (law, slot, law_limit) = match f.frame {
        SlotFrame::Follower => {
            let slot = rb.slot_geometry();
            (FollowLaw::RangeBearing(rb), slot, follow_limit)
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
            let limit = follow_limit.min(autopilot.rudder_limit_rad);
            heading_autopilot = Some(autopilot);
            (FollowLaw::Slot { law, autopilot }, slot, limit)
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
    let mut avoidance = None;
    let (sensor, estimator, search) = if sp.kind == SonarKind::Fused {
        let channel = channel.expect("validated: a fused follower has a channel");
        let filter = ReportFilter::new(sc.modem.as_ref().expect("validated").report_model());
        let sonar = Fls::new(&sp, sc.simulation.dt_s, sc.simulation.seed, i);
        spec.fls = Some((target, sonar.rate_hz(), sc.simulation.dt_s));
        spec.modem = Some(Arc::clone(channel));
        let tracker =
            Tracker::new(&v.tracker.unwrap_or_default()).with_slot(range_cmd, bearing_cmd);
        let modem = Modem::new(Arc::clone(channel), sc.simulation.seed, i);
        (
            Sensors::Fused(Box::new(FusedSensor { fls: sonar, modem })),
            Estimators::Fused(Box::new(Fused::new(tracker, filter))),
            Some(Search::new(&v.search.unwrap_or_default())),
        )
    } else if sp.kind == SonarKind::Fls {
        let sonar = Fls::new(&sp, sc.simulation.dt_s, sc.simulation.seed, i);
        if let (Some(a), Some(ap)) = (v.avoid_obstacles.filter(|a| a.enabled), heading_autopilot) {
            avoidance = Some(Avoidance::new(a, sonar.beams(), ap));
        }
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
        let filter = ReportFilter::new(sc.modem.as_ref().expect("validated").report_model());
        spec.modem = Some(Arc::clone(channel));
        (
            Sensors::Modem(Box::new(Modem::new(
                Arc::clone(channel),
                sc.simulation.seed,
                i,
            ))),
            Estimators::ReportFilter(Box::new(filter)),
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
        depth: None,
        target_depth_m: None,
    });
    let ideal_limit = f.rudder_limit_deg.map_or(f64::INFINITY, deg_to_rad);
    let actuators = actuators(v, ideal_limit, law_limit, sc.simulation.dt_s);
    let mut vehicle = Vehicle::new(name, model, pilot)
        .with_role(Role { target, slot })
        .with_sensor(sensor)
        .with_estimator(estimator)
        .with_actuators(actuators);
    if let Some(a) = avoidance {
        vehicle = vehicle.with_avoidance(a);
    }
    Ok((vehicle, spec, law_limit))
}

/// A mission vehicle with the obstacle avoidance of its scenario entry,
/// fed by `sonar`, turning headings into rudder with its own autopilot.
fn with_avoidance(
    vehicle: Vehicle<SteeringModel>,
    v: &VehicleSpec,
    sonar: &Fls,
    autopilot: SlidingModeHeading,
) -> Vehicle<SteeringModel> {
    match v.avoid_obstacles.filter(|a| a.enabled) {
        Some(a) => vehicle.with_avoidance(Avoidance::new(a, sonar.beams(), autopilot)),
        None => vehicle,
    }
}
