//! Validation of the obstacles (`[[obstacles]]`, `[obstacle_field]`) and of
//! each vehicle's `avoid_obstacles`, and the world's obstacles built from
//! them.

use crate::avoidance::AvoidParams;
use crate::formation::SlotFrame;
use crate::obstacle::field::MAX_ROCKS;
use crate::obstacle::{self, Obstacle, ObstacleSpec, Obstacles};
use crate::sonar::SonarKind;

use super::error::{ErrorKind, Invalid};
use super::validate::{Table, finite, positive};
use super::{Scenario, VehicleSpec};

/// How far from the origin an obstacle may lie, m (1,000 km: far beyond any
/// mission, near enough that the obstacle index's cells stay finite).
pub const MAX_OBSTACLE_COORD_M: f64 = 1e6;

/// A finite coordinate within [`MAX_OBSTACLE_COORD_M`] of the origin.
fn coordinate(value: f64) -> Result<(), ErrorKind> {
    finite(value)?;
    if value.abs() <= MAX_OBSTACLE_COORD_M {
        Ok(())
    } else {
        Err(ErrorKind::AboveMax {
            value: value.abs(),
            max: MAX_OBSTACLE_COORD_M,
        })
    }
}

fn non_negative(value: f64) -> Result<(), ErrorKind> {
    finite(value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ErrorKind::Negative { value })
    }
}

impl Scenario {
    /// Checks the obstacle entries, the field and every vehicle's avoidance.
    pub(super) fn check_obstacles(&self) -> Result<(), Invalid> {
        for (k, o) in self.obstacles.iter().enumerate() {
            check_obstacle(&format!("obstacles[{k}]"), o)?;
        }
        if let Some(f) = &self.obstacle_field {
            let t = Table("obstacle_field");
            non_negative(f.density_per_km2).map_err(t.at("density_per_km2"))?;
            let a = &f.area;
            for (key, v) in [
                ("area.x_min_m", a.x_min_m),
                ("area.x_max_m", a.x_max_m),
                ("area.y_min_m", a.y_min_m),
                ("area.y_max_m", a.y_max_m),
            ] {
                coordinate(v).map_err(t.at(key))?;
            }
            for (key, lo, hi, hi_key) in [
                ("area.x_min_m", a.x_min_m, a.x_max_m, "x_max_m"),
                ("area.y_min_m", a.y_min_m, a.y_max_m, "y_max_m"),
            ] {
                if lo >= hi {
                    return Err(t.at(key)(ErrorKind::NotBelow {
                        value: lo,
                        other: hi,
                        other_key: hi_key,
                    }));
                }
            }
            if f.count() > MAX_ROCKS {
                return Err(t.at("density_per_km2")(ErrorKind::AboveMax {
                    value: f.count(),
                    max: MAX_ROCKS,
                }));
            }
            positive(f.radius_m[0]).map_err(t.at("radius_m"))?;
            finite(f.radius_m[1]).map_err(t.at("radius_m"))?;
            if f.radius_m[1] < f.radius_m[0] {
                return Err(t.at("radius_m")(ErrorKind::MinAboveMax {
                    min: f.radius_m[0],
                    max: f.radius_m[1],
                    max_key: "radius_m[1]",
                }));
            }
            non_negative(f.keep_out_m).map_err(t.at("keep_out_m"))?;
            non_negative(f.gap_m).map_err(t.at("gap_m"))?;
            if let Some(b) = f.backscatter_db {
                finite(b).map_err(t.at("backscatter_db"))?;
            }
            if let Some(h) = f.height_m {
                positive(h).map_err(t.at("height_m"))?;
            }
        }
        let any = !self.obstacles.is_empty() || self.obstacle_field.is_some();
        for (name, v) in &self.vehicles {
            let t = format!("vehicles.{name}");
            v.check_avoidance(Table(&t), any)?;
        }
        Ok(())
    }

    /// The world's obstacles: the entries, then the field (drawn with its
    /// seed, or the simulation's), kept clear of every vehicle's start.
    pub fn obstacles(&self) -> Obstacles {
        let mut all: Vec<Obstacle> = self.obstacles.iter().map(Obstacle::from_spec).collect();
        if let Some(f) = &self.obstacle_field {
            let starts: Vec<(f64, f64)> = self
                .vehicles
                .values()
                .map(|v| (v.start.x_m, v.start.y_m))
                .collect();
            all.extend(f.generate(self.simulation.seed, &starts));
        }
        Obstacles::new(all)
    }
}

impl Scenario {
    /// The outlines of the world's obstacles, each a closed ring of (north,
    /// east) points, m (none when it has none).
    pub fn obstacle_outlines(&self) -> Vec<Vec<[f64; 2]>> {
        if self.obstacles.is_empty() && self.obstacle_field.is_none() {
            return Vec::new();
        }
        self.obstacles()
            .obstacles()
            .iter()
            .map(Obstacle::outline)
            .collect()
    }
}

fn check_obstacle(at: &str, o: &ObstacleSpec) -> Result<(), Invalid> {
    let t = Table(at);
    match (&o.circle, &o.polygon) {
        (Some(_), Some(_)) => {
            return Err(t.at("polygon")(ErrorKind::ObstacleShape {
                found: "not both",
            }));
        }
        (None, None) => {
            return Err(t.at("")(ErrorKind::ObstacleShape {
                found: "and this has neither",
            }));
        }
        (Some(c), None) => {
            coordinate(c.x_m).map_err(t.at("circle.x_m"))?;
            coordinate(c.y_m).map_err(t.at("circle.y_m"))?;
            positive(c.r_m).map_err(t.at("circle.r_m"))?;
            coordinate(c.r_m).map_err(t.at("circle.r_m"))?;
        }
        (None, Some(p)) => {
            let at = t.at("polygon");
            if p.len() < 3 {
                return Err(at(ErrorKind::PolygonTooFew { count: p.len() }));
            }
            for (i, v) in p.iter().enumerate() {
                if !(v[0].is_finite() && v[1].is_finite()) {
                    return Err(at(ErrorKind::VertexNotFinite {
                        index: i + 1,
                        point: *v,
                    }));
                }
                coordinate(v[0])
                    .and(coordinate(v[1]))
                    .map_err(t.at("polygon"))?;
            }
            if obstacle::self_intersects(p) || obstacle::signed_area2(p).abs() < 1e-9 {
                return Err(at(ErrorKind::PolygonNotSimple));
            }
        }
    }
    if let Some(b) = o.backscatter_db {
        finite(b).map_err(t.at("backscatter_db"))?;
    }
    if let Some(h) = o.height_m {
        positive(h).map_err(t.at("height_m"))?;
    }
    Ok(())
}

impl VehicleSpec {
    /// `avoid_obstacles`: its numbers, an fls sonar to feed it, a heading to
    /// bend; with obstacles in the world, a fan that sees them ahead.
    fn check_avoidance(&self, t: Table, obstacles: bool) -> Result<(), Invalid> {
        let fls = self.sonar.is_some_and(|s| s.kind == SonarKind::Fls);
        if obstacles
            && fls
            && let Some(s) = self.sonar
            && s.fov_deg > 180.0
        {
            return Err(t.at("sonar.fov_deg")(ErrorKind::FanTooWideForObstacles {
                value: s.fov_deg,
            }));
        }
        let Some(a) = self.avoid_obstacles else {
            return Ok(());
        };
        check_avoid_params(t, &a)?;
        if !a.enabled {
            return Ok(());
        }
        if !fls {
            return Err(t.at("avoid_obstacles.enabled")(ErrorKind::AvoidWithoutFls));
        }
        if self
            .follow
            .as_ref()
            .is_some_and(|f| f.frame != SlotFrame::Target)
        {
            return Err(t.at("avoid_obstacles.enabled")(
                ErrorKind::AvoidWithoutHeading,
            ));
        }
        Ok(())
    }
}

fn check_avoid_params(t: Table, a: &AvoidParams) -> Result<(), Invalid> {
    let k = |key| t.at(key);
    positive(a.buffer_m).map_err(k("avoid_obstacles.buffer_m"))?;
    positive(a.look_ahead_s).map_err(k("avoid_obstacles.look_ahead_s"))?;
    positive(a.max_bend_deg).map_err(k("avoid_obstacles.max_bend_deg"))?;
    if a.max_bend_deg > 180.0 {
        return Err(k("avoid_obstacles.max_bend_deg")(ErrorKind::AboveMax {
            value: a.max_bend_deg,
            max: 180.0,
        }));
    }
    non_negative(a.min_speed_mps).map_err(k("avoid_obstacles.min_speed_mps"))?;
    positive(a.cell_m).map_err(k("avoid_obstacles.cell_m"))?;
    positive(a.forget_s).map_err(k("avoid_obstacles.forget_s"))?;
    positive(a.occupied).map_err(k("avoid_obstacles.occupied"))?;
    non_negative(a.persist_s).map_err(k("avoid_obstacles.persist_s"))?;
    non_negative(a.target_radius_m).map_err(k("avoid_obstacles.target_radius_m"))
}
