//! Formation templates: column, chain, echelon, wedge, line abreast and grid for
//! N followers, expanded into followers with their targets and slots.
//!
//! A template places each follower in the formation's frame (x ahead of the
//! leader, y to starboard, metres) and names the vehicle it follows. The slot is
//! the follower's offset from its target in that frame: range `|d|` and angle
//! `atan2(d_y, d_x)` clockwise from the target's course (180 degrees = astern);
//! for the thesis's follower-frame law the same offset is a range and a bearing
//! of the target from the follower. Followers start in their slots.

use serde::{Deserialize, Serialize};

use super::range_bearing::FollowParams;
use super::search::SearchParams;
use super::slot::SlotFrame;
use crate::angle::{deg_to_rad, rad_to_deg};
use crate::control::SlidingModeParams;
use crate::model::{FinParams, PropulsionParams};
use crate::sonar::SonarParams;
use crate::tracking::TrackerParams;

/// The shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Template {
    /// One line astern of the leader, every follower holding its slot on the leader.
    Column,
    /// One line astern, each follower holding station on the vehicle ahead of it.
    Chain,
    /// A diagonal line to one side, each follower on the one ahead of it on the
    /// line (so none looks at its target through another).
    Echelon,
    /// A V: alternately starboard and port, ranks further back; rank 1 follows
    /// the leader, each further rank the one ahead of it on its arm.
    Wedge,
    /// Side by side with the leader, alternately starboard and port, on the
    /// leader. Its targets are abeam: outside a forward-looking sonar's fan, so
    /// this shape needs the `ideal` sensor or a sonar that looks sideways.
    LineAbreast,
    /// `columns` columns behind the leader with a V-shaped front: the head of
    /// each column keeps station on the head of the next column toward the
    /// centre (45 degrees off its bow), the centre column's head on the leader,
    /// and every other vehicle on the one ahead of it; every target is within
    /// 1.5 spacings and inside a forward-looking sonar's fan.
    Grid,
}

/// Which side an echelon extends to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// To starboard.
    #[default]
    Starboard,
    /// To port.
    Port,
}

/// A formation template as a scenario gives it (`[formation]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormationSpec {
    /// The shape.
    pub template: Template,
    /// Name of the leading vehicle (it must exist).
    pub leader: String,
    /// Number of followers to create.
    pub count: usize,
    /// Spacing between neighbours, m.
    #[serde(default = "d_spacing")]
    pub spacing_m: f64,
    /// Echelon and wedge: arm angle off dead astern, degrees.
    #[serde(default = "d_arm")]
    pub angle_deg: f64,
    /// Echelon: side.
    #[serde(default)]
    pub side: Side,
    /// Grid: vehicles per row.
    #[serde(default = "d_columns")]
    pub columns: usize,
    /// Followers are named `<prefix>1`, `<prefix>2`, ...
    #[serde(default = "d_prefix")]
    pub name_prefix: String,
    /// Follow settings given to every follower (target, range, bearing and angle
    /// are set by the template; `frame` chooses the law, `target` by default).
    #[serde(default = "d_follow")]
    pub follow: FollowParams,
    /// Every follower's sonar (the thesis's by default).
    #[serde(default)]
    pub sonar: SonarParams,
    /// Every follower's tracker, with an `fls` sonar.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracker: Option<TrackerParams>,
    /// Every follower's search manoeuvre, with an `fls` sonar.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchParams>,
    /// Every follower's heading autopilot (target-frame followers; absent:
    /// the thesis's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub autopilot: Option<SlidingModeParams>,
    /// Every follower's rudder servo (absent: ideal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<FinParams>,
    /// Every follower's propulsion (absent: speed set directly).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propulsion: Option<PropulsionParams>,
    /// Every follower's obstacle avoidance, with an `fls` sonar.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avoid_obstacles: Option<crate::avoidance::AvoidParams>,
}

fn d_spacing() -> f64 {
    10.0
}
fn d_arm() -> f64 {
    45.0
}
fn d_columns() -> usize {
    10
}
fn d_prefix() -> String {
    "f".into()
}
fn d_follow() -> FollowParams {
    let mut f: FollowParams = toml::from_str("").expect("all follow keys have defaults");
    f.frame = SlotFrame::Target;
    f
}

/// One expanded follower: its name, target, formation-frame position and the
/// follow parameters with the slot filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Vehicle name.
    pub name: String,
    /// Position in the formation frame (x ahead, y starboard), m.
    pub at_m: (f64, f64),
    /// Follow parameters (target, range, bearing/angle set).
    pub follow: FollowParams,
}

impl FormationSpec {
    /// Places the followers: (formation-frame position, index of the target in
    /// the member list, with usize::MAX for the leader).
    pub fn layout(&self) -> Vec<((f64, f64), usize)> {
        let s = self.spacing_m;
        let a = deg_to_rad(self.angle_deg);
        let lead = usize::MAX;
        let n = self.count;
        match self.template {
            Template::Column => (1..=n).map(|k| ((-(k as f64) * s, 0.0), lead)).collect(),
            Template::Chain => (1..=n)
                .map(|k| ((-(k as f64) * s, 0.0), if k == 1 { lead } else { k - 2 }))
                .collect(),
            Template::Echelon => {
                let side = if self.side == Side::Starboard {
                    1.0
                } else {
                    -1.0
                };
                (1..=n)
                    .map(|k| {
                        (
                            (-(k as f64) * s * a.cos(), side * k as f64 * s * a.sin()),
                            if k == 1 { lead } else { k - 2 },
                        )
                    })
                    .collect()
            }
            Template::Wedge | Template::LineAbreast => (1..=n)
                .map(|k| {
                    let rank = k.div_ceil(2) as f64;
                    let side = if k % 2 == 1 { 1.0 } else { -1.0 };
                    let at = if self.template == Template::Wedge {
                        (-rank * s * a.cos(), side * rank * s * a.sin())
                    } else {
                        (0.0, side * rank * s)
                    };
                    // Wedge arms are chains: rank 2 on an arm follows rank 1 on it, so
                    // no follower looks at the leader through the one ahead of it.
                    let target = if self.template == Template::Wedge && k > 2 {
                        k - 3
                    } else {
                        lead
                    };
                    (at, target)
                })
                .collect(),
            Template::Grid => {
                // Columns across, with a V-shaped front: column c starts
                // (|c - centre| + 1) spacings behind the leader. The front vehicle
                // of each column keeps station on the front vehicle of the column
                // next to it toward the centre (45 degrees off its bow, in the
                // sonar's fan); every other vehicle on the one ahead of it.
                // With fewer vehicles than columns, the front row is as wide
                // as the vehicles, so that it is whole about its centre.
                let c = self.columns.clamp(1, n.max(1));
                let centre = c / 2;
                let index = |r: usize, col: usize| r * c + col;
                (0..n)
                    .map(|k| {
                        let (r, col) = (k / c, k % c);
                        let back = (col.abs_diff(centre) + 1 + r) as f64;
                        let at = (-back * s, (col as f64 - centre as f64) * s);
                        let target = if r > 0 {
                            index(r - 1, col)
                        } else if col == centre {
                            lead
                        } else if col < centre {
                            index(0, col + 1)
                        } else {
                            index(0, col - 1)
                        };
                        (at, target)
                    })
                    .collect()
            }
        }
    }

    /// Expands the template into followers.
    pub fn expand(&self) -> Vec<Member> {
        let layout = self.layout();
        let name = |i: usize| format!("{}{}", self.name_prefix, i + 1);
        layout
            .iter()
            .enumerate()
            .map(|(i, &(at, target))| {
                let (target_name, t_at) = if target == usize::MAX {
                    (self.leader.clone(), (0.0, 0.0))
                } else {
                    (name(target), layout[target].0)
                };
                let d = (at.0 - t_at.0, at.1 - t_at.1);
                let range = (d.0 * d.0 + d.1 * d.1).sqrt();
                let mut follow = self.follow.clone();
                follow.target = target_name;
                follow.range_m = range;
                // Slot off the target's course, clockwise, in [0, 360).
                follow.angle_deg = rad_to_deg(d.1.atan2(d.0)).rem_euclid(360.0);
                // The target as the follower sees it, relative to its own heading.
                follow.bearing_deg = rad_to_deg((-d.1).atan2(-d.0));
                Member {
                    name: name(i),
                    at_m: at,
                    follow,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(template: Template, count: usize) -> FormationSpec {
        let mut f: FormationSpec = toml::from_str(&format!(
            "template = \"{}\"\nleader = \"L\"\ncount = {count}",
            serde_json::to_value(template).unwrap().as_str().unwrap()
        ))
        .unwrap();
        f.spacing_m = 10.0;
        f
    }

    #[test]
    fn wedge_of_four_has_two_ranks_on_both_quarters() {
        let m = spec(Template::Wedge, 4).expand();
        assert_eq!(m.len(), 4);
        let h = 10.0 / 2f64.sqrt();
        let expect = [
            (-h, h, 135.0),
            (-h, -h, 225.0),
            (-2.0 * h, 2.0 * h, 135.0),
            (-2.0 * h, -2.0 * h, 225.0),
        ];
        // Rank 1 on the leader, rank 2 on rank 1 of its arm: every link 10 m on
        // the arm's quarter.
        let targets = ["L", "L", "f1", "f2"];
        for ((m, (x, y, ang)), target) in m.iter().zip(expect).zip(targets) {
            assert!(
                (m.at_m.0 - x).abs() < 1e-9 && (m.at_m.1 - y).abs() < 1e-9,
                "{m:?}"
            );
            assert_eq!(m.follow.target, target);
            assert!((m.follow.angle_deg - ang).abs() < 1e-9);
            assert!((m.follow.range_m - 10.0).abs() < 1e-9);
        }
        assert_eq!(m[0].follow.frame, SlotFrame::Target);
        // The thesis-frame view of the first slot: the leader 45 degrees to port.
        assert!((m[0].follow.bearing_deg + 45.0).abs() < 1e-9);
    }

    #[test]
    fn chain_follows_the_one_ahead() {
        let m = spec(Template::Chain, 3).expand();
        let targets: Vec<&str> = m.iter().map(|m| m.follow.target.as_str()).collect();
        assert_eq!(targets, ["L", "f1", "f2"]);
        for m in &m {
            assert!(
                (m.follow.range_m - 10.0).abs() < 1e-12
                    && (m.follow.angle_deg - 180.0).abs() < 1e-12
            );
        }
        let c = spec(Template::Column, 3).expand();
        assert_eq!(c[2].follow.target, "L");
        assert!((c[2].follow.range_m - 30.0).abs() < 1e-12);
    }

    #[test]
    fn line_abreast_and_echelon() {
        let m = spec(Template::LineAbreast, 2).expand();
        assert!(
            (m[0].follow.angle_deg - 90.0).abs() < 1e-9
                && (m[1].follow.angle_deg - 270.0).abs() < 1e-9
        );
        let mut e = spec(Template::Echelon, 2);
        e.side = Side::Port;
        let m = e.expand();
        // The second follows the first, one spacing along the port arm.
        assert!((m[1].follow.angle_deg - 225.0).abs() < 1e-9);
        assert!((m[1].follow.range_m - 10.0).abs() < 1e-9);
        assert_eq!(m[1].follow.target, "f1");
        assert!((m[1].at_m.1 + 20.0 * 45f64.to_radians().sin()).abs() < 1e-9);
    }

    #[test]
    fn a_grid_with_fewer_vehicles_than_columns_places_every_target() {
        // fleet-1000's 37 columns with 12 followers: the front row is 12 wide.
        for n in [1, 2, 12, 36, 37, 38] {
            let mut g = spec(Template::Grid, n);
            g.columns = 37;
            let layout = g.layout();
            assert_eq!(layout.len(), n);
            assert!(
                layout.iter().all(|&(_, t)| t == usize::MAX || t < n),
                "{n}: {layout:?}"
            );
            assert_eq!(g.expand().len(), n);
        }
    }

    #[test]
    fn grid_targets_are_one_spacing_away_and_lead_back_to_the_leader() {
        let mut g = spec(Template::Grid, 23);
        g.columns = 5;
        let layout = g.layout();
        for (i, &(at, t)) in layout.iter().enumerate() {
            let t_at = if t == usize::MAX {
                (0.0, 0.0)
            } else {
                layout[t].0
            };
            let (dx, dy) = (t_at.0 - at.0, t_at.1 - at.1);
            let d = (dx * dx + dy * dy).sqrt();
            assert!(
                (d - 10.0).abs() < 1e-9 || (d - 10.0 * 2f64.sqrt()).abs() < 1e-9,
                "member {i}: {d}"
            );
            // The target is ahead, within 45 degrees of the bow: in a 120 degree fan.
            assert!(dx > 0.0 && dy.abs() <= dx + 1e-9, "member {i}: {dx} {dy}");
            // Walking the targets reaches the leader.
            let mut k = i;
            let mut hops = 0;
            while k != usize::MAX {
                k = layout[k].1;
                hops += 1;
                assert!(hops <= layout.len());
            }
        }
    }
}
