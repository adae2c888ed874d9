//! Expanding a `[formation]` template into vehicles.

use crate::formation::FormationSpec;

use super::error::{Bounds, ErrorKind, Invalid};
use super::names::{MAX_VEHICLES, check_vehicle_name};
use super::validate::{Table, positive};
use super::{Scenario, StartSpec, VehicleSpec};

impl Scenario {
    /// Replaces the `[formation]` table by the followers it describes, placed in
    /// their slots around the leader's start. Run before [`Scenario::validate`].
    pub fn expand_formation(&mut self) -> Result<(), Invalid> {
        let Some(f) = self.formation.take() else {
            return Ok(());
        };
        check(&f)?;
        let count = (self.vehicles.len() as u64).saturating_add(f.count as u64);
        if count > MAX_VEHICLES as u64 {
            return Err(Invalid::at(
                "formation.count",
                ErrorKind::TooManyVehicles {
                    count,
                    max: MAX_VEHICLES as u64,
                },
            ));
        }
        let leader = self.vehicles.get(&f.leader).ok_or_else(|| {
            Invalid::at(
                "formation.leader",
                ErrorKind::UnknownVehicle {
                    name: f.leader.clone(),
                    known: self.vehicles.keys().cloned().collect(),
                },
            )
        })?;
        let start = leader.start;
        // With a vertical plane, the followers hold the leader's altitude when
        // it holds one (each vehicle has its own altimeter), and otherwise
        // keep the leader's depth as they estimate it (`below_target_m = 0`:
        // a sonar with no elevation measurement holds the last depth known).
        let depth = leader.depth.clone().map(|d| super::DepthSpec {
            legs_m: None,
            below_target_m: d.altitude_m.is_none().then_some(0.0),
            hold_m: None,
            ..d
        });
        // A scenario's vehicles share one model kind: the followers are of
        // the leader's, with that kind's default parameters.
        let model = super::ModelSpec::of_kind(leader.model.kind());
        let (s, c) = crate::angle::deg_to_rad(start.heading_deg).sin_cos();
        for m in f.expand() {
            if self.vehicles.contains_key(&m.name) {
                return Err(Invalid::at(
                    "formation.name_prefix",
                    ErrorKind::NameClash { name: m.name },
                ));
            }
            // Formation frame (x ahead, y starboard) to north/east.
            let (x, y) = m.at_m;
            let v = VehicleSpec {
                start: StartSpec {
                    x_m: start.x_m + x * c - y * s,
                    y_m: start.y_m + x * s + y * c,
                    heading_deg: start.heading_deg,
                    ..StartSpec::default()
                },
                model: model.clone(),
                autopilot: f.autopilot,
                mission: None,
                follow: Some(m.follow),
                sonar: Some(f.sonar),
                tracker: f.tracker,
                search: f.search,
                actuators: f.actuators,
                propulsion: f.propulsion,
                depth: depth.clone(),
                avoid_obstacles: f.avoid_obstacles,
                navigation: None,
            };
            self.vehicles.insert(m.name, v);
        }
        Ok(())
    }
}

fn check(f: &FormationSpec) -> Result<(), Invalid> {
    let t = Table("formation");
    if f.count == 0 {
        return Err(t.at("count")(ErrorKind::TooFew { value: 0, min: 1 }));
    }
    positive(f.spacing_m).map_err(t.at("spacing_m"))?;
    if !(f.angle_deg.is_finite() && f.angle_deg > 0.0 && f.angle_deg < 90.0) {
        return Err(t.at("angle_deg")(ErrorKind::OutOfRange {
            value: f.angle_deg,
            min: 0.0,
            max: 90.0,
            bounds: Bounds::Open,
        }));
    }
    if f.columns == 0 {
        return Err(t.at("columns")(ErrorKind::TooFew { value: 0, min: 1 }));
    }
    if !f.follow.target.is_empty() {
        return Err(t.at("follow.target")(ErrorKind::SetByTemplate));
    }
    // The longest name the template writes, `<prefix><count>`.
    check_vehicle_name(&format!("{}{}", f.name_prefix, f.count)).map_err(t.at("name_prefix"))
}
