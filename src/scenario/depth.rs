//! The vertical plane in a scenario: a vehicle's `[vehicles.NAME.depth]`
//! table and its validation; the one builder then gives each vehicle the
//! model in both planes ([`SteeringDepth`](crate::model::SteeringDepth)). A scenario with no `depth` table is the horizontal-plane
//! world it always was; with one, every vehicle needs one.
//!
//! ```toml
//! [vehicles.leader.depth]
//! coefficients = "prestero"     # or "thesis-mirrored" (the steering set by the hull's symmetry)
//! start_m = 5.0                 # depth at t = 0, m
//! legs_m = [5.0, 10.0, 5.0]     # a mission: the depth on the way to each waypoint (or waypoints
//!                               # [x, y, z]: z the leg's depth, [x, y] holding the leg before's)
//! # below_target_m = -2.0       # a follower: this much deeper than its target as it estimates it (negative: above)
//! # hold_m = 10.0               # a follower: an absolute depth (default: its start depth)
//! # altitude_m = 8.0            # any vehicle: this high over the seabed (instead of the above)
//! [vehicles.leader.depth.autopilot]   # the sliding-mode depth autopilot (control::DepthParams)
//! [vehicles.leader.depth.model]       # every vertical coefficient (model::VerticalParams), Prestero's where left out
//!
//! [seabed]                      # optional: the bottom, for altitude and bottom contacts
//! depth_m = 40.0                # a flat bottom, m; or a grid:
//! # grid = { x0_m = 0.0, y0_m = 0.0, dx_m = 100.0, dy_m = 100.0, depths_m = [[30.0, 30.0], [50.0, 50.0]] }
//! ```

use serde::{Deserialize, Serialize};

use crate::control::DepthParams;
use crate::guidance::DepthTarget;
use crate::model::{VerticalChoice, VerticalParams, VerticalSet};
use crate::ocean::{Seabed, SeabedGrid};

use super::error::Invalid;
use super::validate::Table;
use super::{Scenario, VehicleSpec};

/// A vehicle's vertical plane, as a scenario gives it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthSpec {
    /// The coefficient set (when `model` is not given).
    #[serde(default)]
    pub coefficients: VerticalSet,
    /// Every coefficient, Prestero's where left out (instead of a set).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<VerticalParams>,
    /// Depth at t = 0, m (positive down).
    #[serde(default)]
    pub start_m: f64,
    /// A mission's depth on the way to each waypoint, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub legs_m: Option<Vec<f64>>,
    /// A follower's depth relative to its target's, m (positive: deeper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub below_target_m: Option<f64>,
    /// A follower's absolute depth, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold_m: Option<f64>,
    /// An altitude over the seabed to hold, m (a scenario with a seabed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude_m: Option<f64>,
    /// The depth autopilot.
    #[serde(default)]
    pub autopilot: DepthParams,
}

impl DepthSpec {
    /// The vertical coefficients it chooses, for the vehicle's model.
    pub fn choice(&self) -> VerticalChoice {
        VerticalChoice {
            set: self.coefficients,
            params: self.model,
        }
    }

    /// What depth the vehicle is commanded to, over `seabed`.
    pub(super) fn target(&self, seabed: Option<&Seabed>) -> DepthTarget {
        if let (Some(h), Some(b)) = (self.altitude_m, seabed) {
            return DepthTarget::Altitude {
                altitude_m: h,
                seabed: b.clone(),
            };
        }
        match (&self.legs_m, self.below_target_m, self.hold_m) {
            (Some(legs), _, _) => DepthTarget::Legs(legs.clone()),
            (None, Some(dz), _) => DepthTarget::BelowTarget(dz),
            (None, None, Some(z)) => DepthTarget::Absolute(z),
            (None, None, None) => DepthTarget::Absolute(self.start_m),
        }
    }
}

/// The seabed, as a scenario gives it: a constant depth or a grid.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeabedSpec {
    /// A flat bottom at this depth, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
    /// A bathymetry grid ([`SeabedGrid`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<SeabedGrid>,
}

impl SeabedSpec {
    /// The seabed (after validation: exactly one of the two is given).
    pub fn seabed(&self) -> Seabed {
        match (&self.grid, self.depth_m) {
            (Some(g), _) => Seabed::Grid(g.clone()),
            (None, d) => Seabed::Flat(d.unwrap_or(f64::INFINITY)),
        }
    }

    fn check(&self) -> Result<(), Invalid> {
        match (&self.grid, self.depth_m) {
            (Some(_), Some(_)) => Err(Invalid::new(
                "seabed.grid",
                "give depth_m or grid, not both",
            )),
            (None, None) => Err(Invalid::new(
                "seabed",
                "needs depth_m (a flat bottom) or grid",
            )),
            (None, Some(d)) if !(d.is_finite() && d > 0.0) => Err(Invalid::new(
                "seabed.depth_m",
                format!("must be a positive depth, m (z down), got {d}"),
            )),
            (Some(g), None) => g
                .validate()
                .map_err(|(k, m)| Invalid::new(format!("seabed.grid.{k}"), m)),
            _ => Ok(()),
        }
    }
}

impl Scenario {
    /// The seabed, if the scenario has one.
    pub fn seabed(&self) -> Option<Seabed> {
        self.seabed.as_ref().map(SeabedSpec::seabed)
    }

    /// Whether the scenario has a vertical plane (some vehicle has a `depth` table).
    pub fn has_depth(&self) -> bool {
        self.vehicles.values().any(|v| v.depth.is_some())
    }

    /// The vertical plane's checks: every vehicle has a `depth` table when one
    /// has, and each is sound.
    pub(super) fn check_depth(&self) -> Result<(), Invalid> {
        if let Some(b) = &self.seabed {
            if !self.has_depth() {
                return Err(Invalid::new(
                    "seabed",
                    "a seabed needs a vertical plane: give the vehicles depth tables",
                ));
            }
            b.check()?;
        }
        if !self.has_depth() {
            return Ok(());
        }
        for (name, v) in &self.vehicles {
            let at = format!("vehicles.{name}");
            let Some(d) = &v.depth else {
                return Err(Invalid::new(
                    format!("{at}.depth"),
                    "missing: in a scenario with a vertical plane every vehicle needs a depth table",
                ));
            };
            check(Table(&format!("{at}.depth")), d, v)?;
            if let Some(h) = d.altitude_m {
                let key = format!("{at}.depth.altitude_m");
                if self.seabed.is_none() {
                    return Err(Invalid::new(key, "an altitude needs a [seabed]"));
                }
                if !(h.is_finite() && h > 0.0) {
                    return Err(Invalid::new(
                        key,
                        format!("must be positive metres, got {h}"),
                    ));
                }
                let given = [
                    d.legs_m.is_some(),
                    d.below_target_m.is_some(),
                    d.hold_m.is_some(),
                ];
                if given.iter().any(|g| *g) {
                    return Err(Invalid::new(
                        key,
                        "give an altitude or a depth (legs_m, below_target_m, hold_m), not both",
                    ));
                }
            }
        }
        Ok(())
    }
}

fn check(t: Table, d: &DepthSpec, v: &VehicleSpec) -> Result<(), Invalid> {
    let bad = |key: &str, m: String| Invalid::new(t.path(key), m);
    let depth = |key: &str, z: f64| {
        if z.is_finite() && z >= 0.0 {
            Ok(())
        } else {
            Err(bad(
                key,
                format!("must be a depth, 0 or more metres (z down), got {z}"),
            ))
        }
    };
    if d.model.is_some() && d.coefficients != VerticalSet::Prestero {
        return Err(bad(
            "model",
            "give either coefficients or a model table, not both".into(),
        ));
    }
    if let Some(steering) = v.steering_params()
        && let Err((field, m)) = d.choice().params(&steering).validate()
    {
        return Err(bad(&format!("model.{field}"), m));
    }
    depth("start_m", d.start_m)?;
    match (&v.mission, &d.legs_m) {
        (Some(m), Some(legs)) => {
            if legs.len() != m.waypoints.len() {
                return Err(bad(
                    "legs_m",
                    format!(
                        "needs one depth per waypoint: {} waypoints, {} depths",
                        m.waypoints.len(),
                        legs.len()
                    ),
                ));
            }
            for z in legs {
                depth("legs_m", *z)?;
            }
        }
        (None, Some(_)) => return Err(bad("legs_m", "only a mission vehicle has legs".into())),
        _ => {}
    }
    for (key, given) in [
        ("below_target_m", d.below_target_m.is_some()),
        ("hold_m", d.hold_m.is_some()),
    ] {
        if given && v.follow.is_none() {
            return Err(bad(
                key,
                "only a follower holds a depth from its target or a fixed one".into(),
            ));
        }
    }
    if d.below_target_m.is_some() && d.hold_m.is_some() {
        return Err(bad(
            "hold_m",
            "give below_target_m or hold_m, not both".into(),
        ));
    }
    if let Some(dz) = d.below_target_m.filter(|z| !z.is_finite()) {
        return Err(bad(
            "below_target_m",
            format!("must be a finite number, got {dz}"),
        ));
    }
    if let Some(z) = d.hold_m {
        depth("hold_m", z)?;
    }
    let a = &d.autopilot;
    let zeros = a.poles.iter().filter(|p| **p == 0.0).count();
    if zeros != 1 || a.poles.iter().any(|p| !p.is_finite() || *p > 0.0) {
        return Err(bad(
            "autopilot.poles",
            format!(
                "needs four real poles, one of them 0 and the others negative, got {:?}",
                a.poles
            ),
        ));
    }
    for (key, x, max) in [
        ("autopilot.eta", a.eta, f64::INFINITY),
        ("autopilot.phi", a.phi, f64::INFINITY),
        ("autopilot.stern_limit_deg", a.stern_limit_deg, 90.0),
        ("autopilot.pitch_limit_deg", a.pitch_limit_deg, 89.0),
    ] {
        if !(x.is_finite() && x > 0.0 && x <= max) {
            return Err(bad(
                key,
                format!("must be above 0 and at most {max}, got {x}"),
            ));
        }
    }
    Ok(())
}
