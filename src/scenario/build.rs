//! From a validated [`Scenario`] to a [`World`] and its [`Metrics`]: one
//! builder for every model kind. The kind gives each vehicle's model from its
//! parameters ([`ModelKind::assemble`]) and the plants its autopilots are
//! designed on; everything else (pilots, sensors, estimators, avoidance,
//! navigation, the vertical plane's pilot, obstacles, seabed, current and
//! statistics) attaches here the same way whatever the model.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};

use crate::angle::deg_to_rad;
use crate::avoidance::Avoidance;
use crate::control::{SlidingModeDepth, SlidingModeHeading};
use crate::formation::{RangeBearingFollower, Search, SlotFollower, SlotFrame};
use crate::guidance::{DepthPilot, LosGuidance};
use crate::metrics::{
    DepthStats, EffortSpec, FollowerSpec, Metrics, ObstacleAcc, StraightLegs, Thresholds,
};
use crate::model::{
    self, Assemble, Fin, FinParams, KindVisitor, Model, ModelKind, Parts, Start, Surface, Surge,
    THESIS_SPEED_MPS,
};
use crate::modem::{Channel, FusedSensor, Modem};
use crate::navigation::Navigation;
use crate::ocean::CurrentField;
use crate::sim::{Follow, FollowLaw, Mission, Role, Sensors, Settings, Vehicle, World};
use crate::sonar::{Fls, Gate, SonarKind};
use crate::tracking::{AlphaBeta, Estimators, Fused, PassThrough, ReportFilter, Tracker};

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
    model::with_kind(sc.model_kind(), Builder(sc))
        .unwrap_or_else(|| Err(Invalid::new("vehicles", "unknown model kind")))
}

/// The build, once the kind is known.
struct Builder<'a>(&'a Scenario);

impl KindVisitor for Builder<'_> {
    type Out = Result<Built, Invalid>;
    fn visit<K: ModelKind>(self) -> Result<Built, Invalid> {
        build_kind::<K>(self.0)
    }
}

/// One vehicle made ready for its model: the vehicle, where it starts, and
/// the actuators its model is made with.
struct Prepared {
    vehicle: Vehicle,
    start: Start,
    rudder: Surface,
    stern: Option<Surface>,
}

fn build_kind<K: ModelKind>(sc: &Scenario) -> Result<Built, Invalid> {
    let channel = super::modem::channel(sc).map(Arc::new);
    let seabed = sc.seabed();
    let n = sc.vehicles.len();
    let mut prepared: Vec<Prepared> = Vec::with_capacity(n);
    let mut params_of: Vec<K::Params> = Vec::with_capacity(n);
    let mut followers = Vec::new();
    let mut missions = Vec::new();
    let mut effort = Vec::with_capacity(n);
    let dt_s = sc.simulation.dt_s;
    for (i, (name, v)) in sc.vehicles.iter().enumerate() {
        let at = format!("vehicles.{name}");
        let params = v.model.params::<K>(&format!("{at}.model"))?;
        let plant =
            K::heading_plant(&params).map_err(|m| Invalid::new(format!("{at}.model"), m))?;
        // The vertical plane's pilot, designed on the model's vertical plant.
        let mut stern = None;
        let mut depth = None;
        if let Some(d) = &v.depth {
            let (a, b) = K::depth_plant(&params, &d.choice())
                .map_err(|m| Invalid::new(format!("{at}.depth.model"), m))?;
            let autopilot = SlidingModeDepth::design(&a, &b, &d.autopilot)
                .map_err(|e| Invalid::new(format!("{at}.depth.autopilot.poles"), e.to_string()))?;
            // With fin servos, the stern planes get one too, with the rudder's
            // lag and rate limit and the depth autopilot's plane limit.
            let limit = autopilot.stern_limit_rad;
            stern = Some(match &v.actuators {
                Some(f) => Surface::servo(limit, Fin::new(f, limit, dt_s)),
                None => Surface::ideal(f64::INFINITY),
            });
            depth = Some(DepthPilot {
                target: d.target(seabed.as_ref()),
                autopilot,
            });
        }
        let (mut vehicle, rudder, law_limit) = if let Some(m) = &v.mission {
            missions.push((i, name.clone(), m.waypoints.len()));
            let autopilot = autopilot(&plant, v, &at)?;
            let limit = autopilot.rudder_limit_rad;
            let pilot = Box::new(Mission {
                guidance: LosGuidance::new(m, [v.start.x_m, v.start.y_m], sc.simulation.angle_wrap),
                autopilot,
                speed_mps: m.speed_mps,
                depth,
            });
            let mut vehicle = Vehicle::new(name.clone(), pilot);
            if let Some(sp) = &v.sonar {
                // Only to avoid obstacles (validated): the sonar feeds the map.
                let sonar = Fls::new(sp, dt_s, sc.simulation.seed, i);
                vehicle = with_avoidance(vehicle, v, &sonar, autopilot)
                    .with_sensor(Sensors::Fls(Box::new(sonar)));
            }
            (vehicle, rudder(v, limit, limit, dt_s), limit)
        } else {
            let (vehicle, spec, rudder, limit) =
                follower(sc, channel.as_ref(), (i, name), v, &plant, depth)?;
            followers.push(spec);
            (vehicle, rudder, limit)
        };
        let mut start = Start {
            x_m: v.start.x_m,
            y_m: v.start.y_m,
            z_m: v.depth.as_ref().map_or(0.0, |d| d.start_m),
            psi_rad: deg_to_rad(v.start.heading_deg),
            v_mps: v.start.v_mps,
            r_radps: deg_to_rad(v.start.r_degps),
            ..Start::default()
        };
        if v.propulsion.is_some() {
            start.u_mps = v.start.u_mps.unwrap_or_else(|| cruise_speed(v));
        }
        if let Some(b) = &seabed {
            let per_m2 = v.sonar.unwrap_or_default().bottom_echoes_per_m2;
            let fls = match &mut vehicle.sensor {
                Some(Sensors::Fls(f)) => Some(&mut **f),
                Some(Sensors::Fused(f)) => Some(&mut f.fls),
                _ => None,
            };
            if let Some(fls) = fls.filter(|_| per_m2 > 0.0) {
                fls.bottom = Some(crate::sonar::bottom::Bottom {
                    seabed: b.clone(),
                    echoes_per_m2: per_m2,
                });
            }
        }
        effort.push(EffortSpec {
            name: name.clone(),
            rudder_limit_rad: rudder.servo.map_or(law_limit, |f| f.limit_rad()),
            surge: Surge::new(&v.propulsion.unwrap_or_default(), K::mass_kg(&params)),
            servo: rudder.is_servo(),
            propulsion: v.propulsion.is_some(),
        });
        let vehicle = match sc.navigation_of(v) {
            Some(p) if !p.is_exact() => {
                vehicle.with_navigation(Navigation::new(&p, sc.simulation.seed, i))
            }
            _ => vehicle,
        };
        prepared.push(Prepared {
            vehicle,
            start,
            rudder,
            stern,
        });
        params_of.push(params);
    }
    let parts: Vec<Parts<'_, K::Params>> = prepared
        .iter()
        .zip(&params_of)
        .zip(sc.vehicles.values())
        .map(|((p, params), v)| Parts {
            params,
            rudder: p.rudder,
            stern: p.stern,
            vertical: v.depth.as_ref().map(|d| d.choice()),
            propulsion: v.propulsion,
        })
        .collect();
    let rudder_limits: Vec<f64> = prepared.iter().map(|p| p.rudder.limit_rad).collect();
    let assembler = Assembler {
        vehicles: prepared.into_iter().map(|p| (p.vehicle, p.start)).collect(),
        settings: Settings {
            integrator: sc.simulation.integrator,
            current: CurrentField::Uniform(sc.current),
            dt_s,
            max_steps: sc.simulation.max_steps(),
        },
    };
    let world = K::assemble(&parts, assembler).map_err(|(i, m)| {
        let name = sc.vehicles.get_index(i).map_or("", |e| e.0.as_str());
        Invalid::new(format!("vehicles.{name}.model"), m)
    })?;
    let world = world
        .with_obstacles(sc.obstacles())
        .with_seabed(seabed.clone());
    let sep = &sc.separation;
    let mut metrics = Metrics::new(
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
    if let Some(o) = world.obstacles_shared() {
        let names = world.vehicles().iter().map(|v| v.name.clone()).collect();
        metrics = metrics.with_obstacles(ObstacleAcc::new(o, names, rudder_limits, dt_s));
    }
    if sc.has_depth() {
        metrics = metrics.with_depth(DepthStats::new(n, seabed.is_some()));
    }
    Ok(Built { world, metrics })
}

/// The vehicles waiting for their kind's models, which make the world.
struct Assembler {
    vehicles: Vec<(Vehicle, Start)>,
    settings: Settings,
}

impl Assemble for Assembler {
    type Out = World;
    fn world<M: Model>(self, models: Vec<M>) -> World {
        let list = self
            .vehicles
            .into_iter()
            .zip(models)
            .map(|((v, start), m)| {
                let s = m.initial_state(&start);
                (v, m, s)
            })
            .collect();
        World::new(list, self.settings)
    }
}

/// The rudder of vehicle `v`, whose control law limits it to
/// `law_limit_rad`: ideal (the appendix's) limited to `ideal_limit_rad`, or
/// with `[actuators]` a fin servo whose deflection limit (its own, else the
/// law's, else [`FinParams::DEFAULT_LIMIT_DEG`]) also limits the command.
fn rudder(v: &VehicleSpec, ideal_limit_rad: f64, law_limit_rad: f64, dt_s: f64) -> Surface {
    let Some(f) = &v.actuators else {
        return Surface::ideal(ideal_limit_rad);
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
    Surface::servo(limit, Fin::new(f, limit, dt_s))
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

/// The sliding-mode heading autopilot of vehicle `v`, designed on its
/// model's steering plant.
fn autopilot(
    (a, b): &(Matrix3<f64>, Vector3<f64>),
    v: &VehicleSpec,
    at: &str,
) -> Result<SlidingModeHeading, Invalid> {
    SlidingModeHeading::design(a, b, &v.autopilot.unwrap_or_default())
        .map_err(|e| Invalid::new(format!("{at}.autopilot.poles"), e.to_string()))
}

/// Follower `i` (named `name`): its law, sensor, estimator and search, and
/// its `depth` pilot; what the statistics need to know of it, its rudder,
/// and the rudder limit of its law, rad.
fn follower(
    sc: &Scenario,
    channel: Option<&Arc<Channel>>,
    (i, name): (usize, &str),
    v: &VehicleSpec,
    plant: &(Matrix3<f64>, Vector3<f64>),
    depth: Option<DepthPilot>,
) -> Result<(Vehicle, FollowerSpec, Surface, f64), Invalid> {
    let at = &format!("vehicles.{name}");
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
            let autopilot = autopilot(plant, v, at)?;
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
    let pilot = Box::new(Follow {
        target,
        law,
        search,
        depth,
        target_depth_m: None,
    });
    let ideal_limit = f.rudder_limit_deg.map_or(f64::INFINITY, deg_to_rad);
    let rudder = rudder(v, ideal_limit, law_limit, sc.simulation.dt_s);
    let mut vehicle = Vehicle::new(name, pilot)
        .with_role(Role { target, slot })
        .with_sensor(sensor)
        .with_estimator(estimator);
    if let Some(a) = avoidance {
        vehicle = vehicle.with_avoidance(a);
    }
    Ok((vehicle, spec, rudder, law_limit))
}

/// A mission vehicle with the obstacle avoidance of its scenario entry,
/// fed by `sonar`, turning headings into rudder with its own autopilot.
fn with_avoidance(
    vehicle: Vehicle,
    v: &VehicleSpec,
    sonar: &Fls,
    autopilot: SlidingModeHeading,
) -> Vehicle {
    match v.avoid_obstacles.filter(|a| a.enabled) {
        Some(a) => vehicle.with_avoidance(Avoidance::new(a, sonar.beams(), autopilot)),
        None => vehicle,
    }
}
