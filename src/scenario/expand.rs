//! Expanding a `[formation]` template into vehicles.

use crate::formation::FormationSpec;

use super::{Invalid, Scenario, StartSpec, VehicleSpec};

impl Scenario {
    /// Replaces the `[formation]` table by the followers it describes, placed in
    /// their slots around the leader's start. Run before [`Scenario::validate`].
    pub fn expand_formation(&mut self) -> Result<(), Invalid> {
        let Some(f) = self.formation.take() else {
            return Ok(());
        };
        check(&f)?;
        let leader = self.vehicles.get(&f.leader).ok_or_else(|| {
            let names: Vec<&str> = self.vehicles.keys().map(String::as_str).collect();
            Invalid::new(
                "formation.leader",
                format!(
                    "no vehicle named '{}' (vehicles: {})",
                    f.leader,
                    names.join(", ")
                ),
            )
        })?;
        let start = leader.start;
        let (s, c) = crate::angle::deg_to_rad(start.heading_deg).sin_cos();
        for m in f.expand() {
            if self.vehicles.contains_key(&m.name) {
                return Err(Invalid::new(
                    "formation.name_prefix",
                    format!(
                        "the template's vehicle '{}' clashes with a vehicle of the scenario",
                        m.name
                    ),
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
                model: Default::default(),
                autopilot: None,
                mission: None,
                follow: Some(m.follow),
                sonar: Some(f.sonar),
                tracker: f.tracker,
                search: f.search,
            };
            self.vehicles.insert(m.name, v);
        }
        Ok(())
    }
}

fn check(f: &FormationSpec) -> Result<(), Invalid> {
    if f.count == 0 {
        return Err(Invalid::new("formation.count", "must be at least 1"));
    }
    if !(f.spacing_m.is_finite() && f.spacing_m > 0.0) {
        return Err(Invalid::new(
            "formation.spacing_m",
            format!("must be a positive number, got {}", f.spacing_m),
        ));
    }
    if !(f.angle_deg.is_finite() && f.angle_deg > 0.0 && f.angle_deg < 90.0) {
        return Err(Invalid::new(
            "formation.angle_deg",
            format!("must be between 0 and 90 degrees, got {}", f.angle_deg),
        ));
    }
    if f.columns == 0 {
        return Err(Invalid::new("formation.columns", "must be at least 1"));
    }
    if !f.follow.target.is_empty() {
        return Err(Invalid::new(
            "formation.follow.target",
            "is set by the template; leave it out",
        ));
    }
    Ok(())
}
