//! Validation: what the types cannot say. Each step checks one part and names
//! the key of the first problem it finds. Everything here is linear in the
//! number of vehicles; key paths are written only for an error.

use crate::control::SlidingModeParams;
use crate::formation::{FollowParams, SlotFrame, SpeedHeading};
use crate::guidance::MissionParams;
use crate::sonar::{SonarKind, SonarParams};

use super::error::{Bounds, ErrorKind, Invalid};
use super::names::{MAX_VEHICLES, check_scenario_name, check_vehicle_name};
use super::{Scenario, VehicleSpec};

mod modem;
mod navigation;

type Check = Result<(), ErrorKind>;

pub(super) fn finite(value: f64) -> Check {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ErrorKind::NotFinite { value })
    }
}

pub(super) fn positive(value: f64) -> Check {
    finite(value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ErrorKind::NotPositive { value })
    }
}

pub(super) fn non_negative(value: f64) -> Check {
    finite(value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ErrorKind::Negative { value })
    }
}

pub(super) fn at_most(value: f64, max: f64) -> Check {
    if value <= max {
        Ok(())
    } else {
        Err(ErrorKind::AboveMax { value, max })
    }
}

fn at_least_one(value: u64) -> Check {
    if value >= 1 {
        Ok(())
    } else {
        Err(ErrorKind::TooFew { value, min: 1 })
    }
}

/// Where a table sits (`vehicles.follower`, or `` for the root): gives the
/// error for a key in it.
#[derive(Clone, Copy)]
pub(super) struct Table<'a>(pub(super) &'a str);

impl<'a> Table<'a> {
    /// The full path of `key` in this table.
    pub(super) fn path(self, key: &str) -> String {
        if self.0.is_empty() {
            key.to_string()
        } else if key.is_empty() {
            self.0.to_string()
        } else {
            format!("{}.{key}", self.0)
        }
    }

    /// Turns a problem with `key` into an [`Invalid`] (the path is written
    /// only then).
    pub(super) fn at(self, key: &'a str) -> impl FnOnce(ErrorKind) -> Invalid + 'a {
        move |kind| Invalid::at(self.path(key), kind)
    }
}

impl Scenario {
    /// Checks meaning: finite numbers, positive steps, names, consistent
    /// vehicles, followers that lead back to a mission vehicle.
    pub fn validate(&self) -> Result<(), Invalid> {
        let root = Table("");
        if let Some(n) = &self.name {
            check_scenario_name(n).map_err(root.at("name"))?;
        }
        self.check_simulation()?;
        self.check_settings()?;
        self.check_separation()?;
        if self.vehicles.is_empty() {
            return Err(Invalid::at("vehicles", ErrorKind::NoVehicles));
        }
        if self.vehicles.len() > MAX_VEHICLES {
            return Err(Invalid::at(
                "vehicles",
                ErrorKind::TooManyVehicles {
                    count: self.vehicles.len() as u64,
                    max: MAX_VEHICLES as u64,
                },
            ));
        }
        if let Some(n) = &self.navigation {
            navigation::check(Table("navigation"), n)?;
        }
        self.check_models()?;
        for (name, v) in &self.vehicles {
            let at = format!("vehicles.{name}");
            check_vehicle_name(name).map_err(root.at(&at))?;
            v.validate(Table(&at), name, self)?;
            if let Some(n) = &v.navigation {
                navigation::check(Table(&format!("{at}.navigation")), n)?;
            }
        }
        self.check_depth()?;
        self.check_obstacles()?;
        self.check_follow_graph()?;
        if let Some(m) = &self.modem {
            modem::check_channel(m, self)?;
        }
        Ok(())
    }

    fn check_metrics(&self) -> Result<(), Invalid> {
        let t = Table("metrics");
        non_negative(self.metrics.converge_tol_m).map_err(t.at("converge_tol_m"))?;
        positive(self.metrics.straight_yaw_rate_degps).map_err(t.at("straight_yaw_rate_degps"))?;
        non_negative(self.metrics.straight_settle_s).map_err(t.at("straight_settle_s"))
    }

    fn check_simulation(&self) -> Result<(), Invalid> {
        let t = Table("simulation");
        let s = &self.simulation;
        positive(s.dt_s).map_err(t.at("dt_s"))?;
        positive(s.duration_s).map_err(t.at("duration_s"))?;
        if s.dt_s > s.duration_s {
            return Err(t.at("dt_s")(ErrorKind::StepLongerThanDuration {
                dt_s: s.dt_s,
                duration_s: s.duration_s,
            }));
        }
        Ok(())
    }

    fn check_settings(&self) -> Result<(), Invalid> {
        finite(self.current.north).map_err(Table("current").at("north"))?;
        finite(self.current.east).map_err(Table("current").at("east"))?;
        self.check_metrics()?;
        let out = Table("output");
        if let Some(t) = self.output.fan_time_s {
            non_negative(t).map_err(out.at("fan_time_s"))?;
        }
        at_least_one(self.output.record_every).map_err(out.at("record_every"))
    }

    fn check_separation(&self) -> Result<(), Invalid> {
        let t = Table("separation");
        let s = &self.separation;
        positive(s.collision_m).map_err(t.at("collision_m"))?;
        positive(s.near_miss_m).map_err(t.at("near_miss_m"))?;
        positive(s.search_radius_m).map_err(t.at("search_radius_m"))?;
        if s.near_miss_m < s.collision_m {
            return Err(t.at("near_miss_m")(ErrorKind::Below {
                value: s.near_miss_m,
                other: s.collision_m,
                other_key: "collision_m",
            }));
        }
        if s.search_radius_m < s.near_miss_m {
            return Err(t.at("search_radius_m")(ErrorKind::Below {
                value: s.search_radius_m,
                other: s.near_miss_m,
                other_key: "near_miss_m",
            }));
        }
        Ok(())
    }

    /// Every chain of followers must end at a mission vehicle: refuses loops
    /// (a follows b, b follows a), naming them. Each vehicle is walked once.
    fn check_follow_graph(&self) -> Result<(), Invalid> {
        #[derive(Clone, Copy, PartialEq)]
        enum Seen {
            No,
            OnPath,
            Done,
        }
        let target = |i: usize| -> Option<usize> {
            let f = self.vehicles.get_index(i)?.1.follow.as_ref()?;
            self.vehicles.get_index_of(&f.target)
        };
        let name = |i: usize| self.vehicles.get_index(i).map_or("", |e| e.0.as_str());
        let mut seen = vec![Seen::No; self.vehicles.len()];
        let mut path = Vec::new();
        for start in 0..self.vehicles.len() {
            path.clear();
            let mut next = Some(start);
            while let Some(i) = next {
                match seen[i] {
                    Seen::Done => break,
                    Seen::OnPath => {
                        // The loop is the path from i on; written from the
                        // vehicle of the loop that comes first in the scenario.
                        let mut cycle =
                            path[path.iter().position(|&p| p == i).unwrap_or(0)..].to_vec();
                        let first = (0..cycle.len()).min_by_key(|&k| cycle[k]).unwrap_or(0);
                        cycle.rotate_left(first);
                        return Err(Invalid::at(
                            format!("vehicles.{}.follow.target", name(cycle[0])),
                            ErrorKind::FollowCycle {
                                cycle: cycle.iter().map(|&c| name(c).to_string()).collect(),
                            },
                        ));
                    }
                    Seen::No => {
                        seen[i] = Seen::OnPath;
                        path.push(i);
                        next = target(i);
                    }
                }
            }
            for &p in &path {
                seen[p] = Seen::Done;
            }
        }
        Ok(())
    }
}

impl VehicleSpec {
    /// Checks one vehicle, named `name`, whose table is `t`.
    fn validate(&self, t: Table, name: &str, sc: &Scenario) -> Result<(), Invalid> {
        self.check_start(t)?;
        self.check_actuators(t)?;
        self.check_propulsion(t)?;
        match (&self.mission, &self.follow) {
            (None, None) => Err(t.at("")(ErrorKind::NoRole)),
            (Some(_), Some(_)) => Err(t.at("follow")(ErrorKind::BothRoles)),
            (Some(m), None) => self.check_mission(t, m),
            (None, Some(f)) => {
                self.check_follow(t, f, name, sc)?;
                self.check_slot_law(t, f)?;
                let s = self.sonar.unwrap_or_default();
                check_sonar(t, &s)?;
                if s.kind.pings() {
                    check_fls(t, &s, f)?;
                    if s.kind.hears() {
                        modem::check_follower(t, f, sc)?;
                    }
                    self.check_tracker(t)?;
                    self.check_search(t)
                } else if s.kind == SonarKind::Modem {
                    modem::check_follower(t, f, sc)?;
                    match self.tracking_key() {
                        Some(k) => Err(t.at(k)(ErrorKind::TrackerWithoutFls)),
                        None => Ok(()),
                    }
                } else if f.speed_heading == SpeedHeading::Track {
                    Err(t.at("follow.speed_heading")(ErrorKind::TrackWithoutFls))
                } else if let Some(k) = self.tracking_key() {
                    Err(t.at(k)(ErrorKind::TrackerWithoutFls))
                } else {
                    Ok(())
                }
            }
        }
    }

    /// `tracker` or `search`, whichever of them is given.
    fn tracking_key(&self) -> Option<&'static str> {
        if self.tracker.is_some() {
            Some("tracker")
        } else if self.search.is_some() {
            Some("search")
        } else {
            None
        }
    }

    fn check_start(&self, t: Table) -> Result<(), Invalid> {
        let s = &self.start;
        finite(s.x_m).map_err(t.at("start.x_m"))?;
        finite(s.y_m).map_err(t.at("start.y_m"))?;
        finite(s.heading_deg).map_err(t.at("start.heading_deg"))?;
        finite(s.v_mps).map_err(t.at("start.v_mps"))?;
        finite(s.r_degps).map_err(t.at("start.r_degps"))?;
        if let Some(u) = s.u_mps {
            non_negative(u).map_err(t.at("start.u_mps"))?;
        }
        Ok(())
    }

    /// The rudder servo: a lag of zero or more, a positive rate limit
    /// (infinite allowed: none) and a deflection limit of at most 90 degrees.
    fn check_actuators(&self, t: Table) -> Result<(), Invalid> {
        let Some(a) = &self.actuators else {
            return Ok(());
        };
        non_negative(a.time_constant_s).map_err(t.at("actuators.time_constant_s"))?;
        let rate = a.rate_limit_degps;
        if rate.is_nan() {
            return Err(t.at("actuators.rate_limit_degps")(ErrorKind::NotFinite {
                value: rate,
            }));
        }
        if rate <= 0.0 {
            return Err(t.at("actuators.rate_limit_degps")(ErrorKind::NotPositive {
                value: rate,
            }));
        }
        if let Some(l) = a.deflection_limit_deg {
            positive(l)
                .and_then(|()| at_most(l, 90.0))
                .map_err(t.at("actuators.deflection_limit_deg"))?;
        }
        Ok(())
    }

    /// Propulsion: a positive surge inertia, a drag that opposes the motion,
    /// thrust limits in order, a gain of zero or more; the start speed, if
    /// given, needs propulsion.
    fn check_propulsion(&self, t: Table) -> Result<(), Invalid> {
        let Some(p) = &self.propulsion else {
            if self.start.u_mps.is_some() {
                return Err(t.at("start.u_mps")(ErrorKind::SpeedWithoutPropulsion));
            }
            return Ok(());
        };
        finite(p.x_udot_kg).map_err(t.at("propulsion.x_udot_kg"))?;
        let mass_kg = self.model.mass_kg().unwrap_or(f64::NAN);
        let inertia_kg = mass_kg - p.x_udot_kg;
        if inertia_kg <= 0.0 {
            return Err(t.at("propulsion.x_udot_kg")(ErrorKind::SurgeInertia {
                inertia_kg,
                mass_kg,
            }));
        }
        finite(p.x_uu_kg_per_m).map_err(t.at("propulsion.x_uu_kg_per_m"))?;
        if p.x_uu_kg_per_m >= 0.0 {
            return Err(t.at("propulsion.x_uu_kg_per_m")(ErrorKind::NotNegative {
                value: p.x_uu_kg_per_m,
            }));
        }
        positive(p.max_thrust_n).map_err(t.at("propulsion.max_thrust_n"))?;
        finite(p.min_thrust_n).map_err(t.at("propulsion.min_thrust_n"))?;
        if p.min_thrust_n > p.max_thrust_n {
            return Err(t.at("propulsion.min_thrust_n")(ErrorKind::MinAboveMax {
                min: p.min_thrust_n,
                max: p.max_thrust_n,
                max_key: "max_thrust_n",
            }));
        }
        non_negative(p.speed_gain_n_per_mps).map_err(t.at("propulsion.speed_gain_n_per_mps"))
    }

    /// A mission vehicle: its speed, guidance, waypoints and autopilot.
    fn check_mission(&self, t: Table, m: &MissionParams) -> Result<(), Invalid> {
        if let Some(s) = &self.sonar {
            let avoids = self.avoid_obstacles.is_some();
            if !avoids || s.kind != SonarKind::Fls {
                return Err(t.at("sonar")(ErrorKind::SonarOnMissionVehicle));
            }
            check_sonar(t, s)?;
            check_fls_sensor(t, s)?;
        }
        if let Some(k) = self.tracking_key() {
            return Err(t.at(k)(ErrorKind::TrackerOnMissionVehicle));
        }
        positive(m.speed_mps).map_err(t.at("mission.speed_mps"))?;
        non_negative(m.watch_radius_m).map_err(t.at("mission.watch_radius_m"))?;
        positive(m.lookahead_m).map_err(t.at("mission.lookahead_m"))?;
        self.check_waypoints(t, m)?;
        let a = self.autopilot.unwrap_or_default();
        check_autopilot(t, &a)?;
        non_negative(a.eta).map_err(t.at("autopilot.eta"))?;
        finite(a.r_com_radps).map_err(t.at("autopilot.r_com_radps"))
    }

    fn check_waypoints(&self, t: Table, m: &MissionParams) -> Result<(), Invalid> {
        let at = t.at("mission.waypoints");
        if m.waypoints.is_empty() {
            return Err(at(ErrorKind::NoWaypoints));
        }
        let mut prev = [self.start.x_m, self.start.y_m];
        for (i, w) in m.waypoints.iter().enumerate() {
            let index = i + 1;
            if !(w[0].is_finite() && w[1].is_finite()) {
                return Err(at(ErrorKind::WaypointNotFinite { index, point: *w }));
            }
            if w == &prev {
                return Err(at(ErrorKind::WaypointRepeated { index }));
            }
            prev = *w;
        }
        Ok(())
    }

    /// A follower: its target and the range/bearing law's numbers.
    fn check_follow(
        &self,
        t: Table,
        f: &FollowParams,
        name: &str,
        sc: &Scenario,
    ) -> Result<(), Invalid> {
        if self.autopilot.is_some() && f.frame == SlotFrame::Follower {
            return Err(t.at("autopilot")(ErrorKind::AutopilotOnBearingFollower));
        }
        let target = t.at("follow.target");
        if f.target.is_empty() {
            return Err(target(ErrorKind::NoTarget));
        }
        if f.target == name {
            return Err(target(ErrorKind::FollowsItself));
        }
        if !sc.vehicles.contains_key(&f.target) {
            return Err(target(ErrorKind::UnknownVehicle {
                name: f.target.clone(),
                known: sc.vehicles.keys().cloned().collect(),
            }));
        }
        positive(f.range_m).map_err(t.at("follow.range_m"))?;
        finite(f.bearing_deg).map_err(t.at("follow.bearing_deg"))?;
        finite(f.nominal_speed_mps).map_err(t.at("follow.nominal_speed_mps"))?;
        non_negative(f.min_speed_mps).map_err(t.at("follow.min_speed_mps"))?;
        positive(f.max_speed_mps).map_err(t.at("follow.max_speed_mps"))?;
        if f.min_speed_mps > f.max_speed_mps {
            return Err(t.at("follow.min_speed_mps")(ErrorKind::MinAboveMax {
                min: f.min_speed_mps,
                max: f.max_speed_mps,
                max_key: "max_speed_mps",
            }));
        }
        finite(f.bearing_gain).map_err(t.at("follow.bearing_gain"))?;
        finite(f.yaw_rate_gain).map_err(t.at("follow.yaw_rate_gain"))?;
        if let Some(l) = f.rudder_limit_deg {
            positive(l).map_err(t.at("follow.rudder_limit_deg"))?;
        }
        if let Some(b) = f.speed_boundary_m {
            positive(b).map_err(t.at("follow.speed_boundary_m"))?;
        }
        if let Some(b) = f.bearing_filter_s {
            non_negative(b).map_err(t.at("follow.bearing_filter_s"))?;
        }
        Ok(())
    }

    /// A target-frame follower's slot law, avoidance and autopilot; a
    /// follower-frame one has none of them.
    fn check_slot_law(&self, t: Table, f: &FollowParams) -> Result<(), Invalid> {
        if f.frame != SlotFrame::Target {
            if f.avoidance.enabled {
                return Err(t.at("follow.avoidance.enabled")(
                    ErrorKind::AvoidanceWithoutSlot,
                ));
            }
            return Ok(());
        }
        finite(f.angle_deg).map_err(t.at("follow.angle_deg"))?;
        let l = &f.slot_law;
        non_negative(l.kp_per_s).map_err(t.at("follow.slot_law.kp_per_s"))?;
        non_negative(l.ki_per_s2).map_err(t.at("follow.slot_law.ki_per_s2"))?;
        non_negative(l.integral_limit_mps).map_err(t.at("follow.slot_law.integral_limit_mps"))?;
        non_negative(l.integrate_within_m).map_err(t.at("follow.slot_law.integrate_within_m"))?;
        let kiv = t.at("follow.slot_law.keep_in_view_deg");
        non_negative(l.keep_in_view_deg)
            .and_then(|()| at_most(l.keep_in_view_deg, 180.0))
            .map_err(kiv)?;
        non_negative(l.keep_in_view_ahead_s)
            .map_err(t.at("follow.slot_law.keep_in_view_ahead_s"))?;
        non_negative(l.heading_reference_s).map_err(t.at("follow.slot_law.heading_reference_s"))?;
        let a = &f.avoidance;
        positive(a.radius_m).map_err(t.at("follow.avoidance.radius_m"))?;
        non_negative(a.gain).map_err(t.at("follow.avoidance.gain"))?;
        non_negative(a.max_mps).map_err(t.at("follow.avoidance.max_mps"))?;
        check_autopilot(t, &self.autopilot.unwrap_or_default())
    }

    fn check_tracker(&self, t: Table) -> Result<(), Invalid> {
        let k = self.tracker.unwrap_or_default();
        let at = |key| t.at(key);
        positive(k.accel_sigma_mps2).map_err(at("tracker.accel_sigma_mps2"))?;
        positive(k.init_speed_sigma_mps).map_err(at("tracker.init_speed_sigma_mps"))?;
        positive(k.gate_chi2).map_err(at("tracker.gate_chi2"))?;
        positive(k.coast_s).map_err(at("tracker.coast_s"))?;
        non_negative(k.init_window_db).map_err(at("tracker.init_window_db"))?;
        non_negative(k.level_gate_db).map_err(at("tracker.level_gate_db"))?;
        positive(k.coast_other_s).map_err(at("tracker.coast_other_s"))?;
        non_negative(k.continue_s).map_err(at("tracker.continue_s"))?;
        non_negative(k.continue_chi2).map_err(at("tracker.continue_chi2"))?;
        non_negative(k.watch_radius_m).map_err(at("tracker.watch_radius_m"))?;
        non_negative(k.min_target_speed_mps).map_err(at("tracker.min_target_speed_mps"))?;
        at_least_one(k.max_tracks.into()).map_err(at("tracker.max_tracks"))?;
        if !(k.level_weight > 0.0 && k.level_weight <= 1.0) {
            return Err(at("tracker.level_weight")(ErrorKind::OutOfRange {
                value: k.level_weight,
                min: 0.0,
                max: 1.0,
                bounds: Bounds::LeftOpen,
            }));
        }
        let (hits, pings) = (k.confirm_hits, k.confirm_pings);
        if hits == 0 || pings > 32 || hits > pings {
            return Err(at("tracker.confirm_hits")(ErrorKind::ConfirmCounts {
                hits: hits.into(),
                pings: pings.into(),
            }));
        }
        Ok(())
    }

    fn check_search(&self, t: Table) -> Result<(), Invalid> {
        let q = self.search.unwrap_or_default();
        positive(q.speed_mps).map_err(t.at("search.speed_mps"))?;
        positive(q.rudder_deg).map_err(t.at("search.rudder_deg"))?;
        finite(q.bearing_gain).map_err(t.at("search.bearing_gain"))?;
        finite(q.yaw_rate_gain).map_err(t.at("search.yaw_rate_gain"))?;
        non_negative(q.extrapolate_s).map_err(t.at("search.extrapolate_s"))?;
        non_negative(q.lost_s).map_err(t.at("search.lost_s"))?;
        non_negative(q.arrive_m).map_err(t.at("search.arrive_m"))?;
        finite(q.weave_deg).map_err(t.at("search.weave_deg"))?;
        positive(q.weave_period_s).map_err(t.at("search.weave_period_s"))
    }
}

/// The autopilot keys a target-frame follower and a mission vehicle share.
fn check_autopilot(t: Table, a: &SlidingModeParams) -> Result<(), Invalid> {
    for (i, p) in a.poles.iter().enumerate() {
        finite(*p).map_err(|kind| Invalid::at(t.path(&format!("autopilot.poles[{i}]")), kind))?;
    }
    positive(a.phi).map_err(t.at("autopilot.phi"))?;
    positive(a.rudder_limit_deg).map_err(t.at("autopilot.rudder_limit_deg"))
}

/// The fan every sonar has.
fn check_sonar(t: Table, s: &SonarParams) -> Result<(), Invalid> {
    positive(s.fov_deg)
        .and_then(|()| at_most(s.fov_deg, 360.0))
        .map_err(t.at("sonar.fov_deg"))?;
    positive(s.max_range_m).map_err(t.at("sonar.max_range_m"))?;
    non_negative(s.min_range_m).map_err(t.at("sonar.min_range_m"))?;
    positive(s.vertical_fov_deg)
        .and_then(|()| at_most(s.vertical_fov_deg, 180.0))
        .map_err(t.at("sonar.vertical_fov_deg"))?;
    finite(s.tilt_deg).map_err(t.at("sonar.tilt_deg"))?;
    if s.tilt_deg.abs() > 90.0 {
        return Err(t.at("sonar.tilt_deg")(ErrorKind::OutOfRange {
            value: s.tilt_deg,
            min: -90.0,
            max: 90.0,
            bounds: Bounds::Closed,
        }));
    }
    if s.min_range_m >= s.max_range_m {
        return Err(t.at("sonar.min_range_m")(ErrorKind::NotBelow {
            value: s.min_range_m,
            other: s.max_range_m,
            other_key: "max_range_m",
        }));
    }
    Ok(())
}

/// A real sonar's beams, noise and sonar equation, and the law it can feed.
fn check_fls(t: Table, s: &SonarParams, f: &FollowParams) -> Result<(), Invalid> {
    if f.frame == SlotFrame::Follower && f.speed_heading == SpeedHeading::Target {
        return Err(t.at("follow.speed_heading")(ErrorKind::TrueHeadingWithFls));
    }
    check_fls_sensor(t, s)
}

/// The beams, noise and sonar equation of an fls.
fn check_fls_sensor(t: Table, s: &SonarParams) -> Result<(), Invalid> {
    if s.beams == 0 || s.beams > 4096 {
        return Err(t.at("sonar.beams")(ErrorKind::OutOfRange {
            value: s.beams.into(),
            min: 1.0,
            max: 4096.0,
            bounds: Bounds::Closed,
        }));
    }
    let at = |key| t.at(key);
    positive(s.range_resolution_m).map_err(at("sonar.range_resolution_m"))?;
    let span = s.max_range_m - s.min_range_m;
    if s.range_resolution_m > span {
        return Err(at("sonar.range_resolution_m")(ErrorKind::LongerThanSpan {
            value: s.range_resolution_m,
            span,
        }));
    }
    non_negative(s.ping_rate_hz).map_err(at("sonar.ping_rate_hz"))?;
    positive(s.sound_speed_mps).map_err(at("sonar.sound_speed_mps"))?;
    non_negative(s.range_sigma_m).map_err(at("sonar.range_sigma_m"))?;
    non_negative(s.bearing_sigma_deg).map_err(at("sonar.bearing_sigma_deg"))?;
    positive(s.frequency_khz).map_err(at("sonar.frequency_khz"))?;
    finite(s.source_level_db).map_err(at("sonar.source_level_db"))?;
    finite(s.target_strength_db).map_err(at("sonar.target_strength_db"))?;
    finite(s.noise_level_db).map_err(at("sonar.noise_level_db"))?;
    finite(s.directivity_index_db).map_err(at("sonar.directivity_index_db"))?;
    finite(s.detection_threshold_db).map_err(at("sonar.detection_threshold_db"))?;
    non_negative(s.fluctuation_db).map_err(at("sonar.fluctuation_db"))?;
    if let Some(a) = s.absorption_db_per_km {
        non_negative(a).map_err(at("sonar.absorption_db_per_km"))?;
    }
    non_negative(s.clutter_per_ping)
        .and_then(|()| at_most(s.clutter_per_ping, 200.0))
        .map_err(at("sonar.clutter_per_ping"))?;
    non_negative(s.bottom_echoes_per_m2)
        .and_then(|()| at_most(s.bottom_echoes_per_m2, 0.01))
        .map_err(at("sonar.bottom_echoes_per_m2"))
}
