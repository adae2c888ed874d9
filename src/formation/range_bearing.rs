//! The thesis's range/bearing follower (Eqs. 45 and 49, as coded in Appendix A).
//!
//! Speed from range (Eq. 45 as coded):
//!
//! ```text
//! U = (-sign(R - R_com) R + Uo cos(psi) (Xf - X) + Uo sin(psi) (Yf - Y))
//!     / (cos(psi) (Xf - X) + sin(psi) (Yf - Y)),   clipped to [U_min, U_max]
//! ```
//!
//! where psi is the **leader's** heading in the appendix (the text says the
//! follower's). With the leader dead ahead this is `Uo + sign(R - R_com)/cos(.)`,
//! so in practice it is bang-bang between the limits.
//!
//! Rudder from bearing (Eq. 49): `delta = -k_b (B - B_com) + k_r r_f`, with the
//! bearing error wrapped once and no saturation in the appendix.
//!
//! Two departures make the law continuous for a vehicle whose actuators
//! have dynamics (both off by default, as the appendix has neither):
//!
//! - **A boundary layer on the speed law** (`follow.speed_boundary_m` =
//!   `phi_R`), as the heading autopilot has with `phi`: `sign(R - R_com)` is
//!   replaced by `sat((R - R_com) / phi_R)`. With the target dead ahead the
//!   law is then `U = Uo + sat(e / phi_R) R / |proj|`, proportional within
//!   `phi_R` of the commanded range (gain `1 / phi_R` m/s per m) and the
//!   appendix's bang-bang beyond it. With speed set directly the range error
//!   then decays with the time constant `phi_R`; through a speed loop of time
//!   constant `tau_u` the pair `tau_u e'' + e' + e / phi_R = 0` is damped
//!   (zeta >= 0.7) for `phi_R >= 2 tau_u`.
//! - **A low-pass filter on the bearing error** (`follow.bearing_filter_s` =
//!   `T_b`): the error passes a critically damped second-order filter of time
//!   constant `T_b` ([`AngleReference`]) before Eq. 49, so that the jumps of a
//!   sonar track's bearing at each ping (noise and 1 degree beams, times `k_b`
//!   = 5) do not reach the rudder at full scale. The yaw-rate term, from the
//!   follower's own gyro, is not filtered. The filter restarts from the raw
//!   error when the contact comes back.

use serde::{Deserialize, Serialize};

use super::SlotGeometry;
use super::slot::{AvoidanceParams, SlotFrame, SlotLawParams};
use crate::angle::{AngleWrap, deg_to_rad};
use crate::control::{AngleReference, Command};
use crate::model::{Pose, THESIS_SPEED_MPS};
use crate::sensor::Contact;

/// Whose heading the speed law (Eq. 45) projects the separation on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedHeading {
    /// The target's true heading, as the appendix codes it. An FLS cannot
    /// measure it: this reads it from the simulation, like a modem would.
    #[default]
    Target,
    /// The follower's own heading, as the text's Eq. 45 writes it.
    Own,
    /// The target's heading estimated from an FLS track's velocity (the
    /// follower's own heading while the estimated speed is below 0.2 m/s).
    Track,
}

/// A follower's formation parameters as a scenario gives them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FollowParams {
    /// Name of the vehicle to follow.
    #[serde(default)]
    pub target: String,
    /// How the slot is stated: `follower` (the thesis: range and bearing relative
    /// to the follower's own heading, laws Eq. 45/49) or `target` (range and angle
    /// off the target's course, held by the slot law in `formation::slot`).
    #[serde(default)]
    pub frame: SlotFrame,
    /// Commanded range R_com, m (appendix: 10).
    #[serde(default = "d_range")]
    pub range_m: f64,
    /// Commanded bearing B_com relative to the follower's heading, degrees
    /// (appendix: 0).
    #[serde(default)]
    pub bearing_deg: f64,
    /// Heading used in the speed law.
    #[serde(default)]
    pub speed_heading: SpeedHeading,
    /// Nominal speed Uo in the speed law, m/s (appendix: 1.543).
    #[serde(default = "d_nominal")]
    pub nominal_speed_mps: f64,
    /// Minimum speed, m/s (appendix: 1).
    #[serde(default = "d_min")]
    pub min_speed_mps: f64,
    /// Maximum speed, m/s (appendix: 2).
    #[serde(default = "d_max")]
    pub max_speed_mps: f64,
    /// Bearing gain k_b, rad of rudder per rad of bearing error (appendix: 5).
    #[serde(default = "d_kb")]
    pub bearing_gain: f64,
    /// Yaw-rate gain k_r, rad of rudder per rad/s (appendix: 10).
    #[serde(default = "d_kr")]
    pub yaw_rate_gain: f64,
    /// Rudder saturation, degrees; absent means none (the appendix).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rudder_limit_deg: Option<f64>,
    /// Boundary layer of the speed law, m: `sign(R - R_com)` becomes
    /// `sat((R - R_com) / speed_boundary_m)`. Absent: the sign (the appendix).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_boundary_m: Option<f64>,
    /// Time constant of a low-pass filter on the bearing error fed to the
    /// rudder law, s. Absent: none (the appendix).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_filter_s: Option<f64>,
    /// Target frame: the slot's angle clockwise from the target's course,
    /// degrees (180 = dead astern, 135 = starboard quarter, 90 = starboard beam).
    #[serde(default = "d_angle")]
    pub angle_deg: f64,
    /// Target frame: gains of the slot law.
    #[serde(default)]
    pub slot_law: SlotLawParams,
    /// Target frame: the collision-avoidance term.
    #[serde(default)]
    pub avoidance: AvoidanceParams,
}

fn d_angle() -> f64 {
    180.0
}

fn d_range() -> f64 {
    10.0
}
fn d_nominal() -> f64 {
    THESIS_SPEED_MPS
}
fn d_min() -> f64 {
    1.0
}
fn d_max() -> f64 {
    2.0
}
fn d_kb() -> f64 {
    5.0
}
fn d_kr() -> f64 {
    10.0
}

/// MATLAB's `sign`: -1, 0 or 1 (Rust's `signum` gives 1 for +0).
#[inline]
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The built follower law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeBearingFollower {
    range_cmd_m: f64,
    bearing_cmd_rad: f64,
    slot: SlotGeometry,
    speed_heading: SpeedHeading,
    nominal_speed_mps: f64,
    min_speed_mps: f64,
    max_speed_mps: f64,
    bearing_gain: f64,
    yaw_rate_gain: f64,
    rudder_limit_rad: f64,
    wrap: AngleWrap,
    last_speed_mps: f64,
    /// `1 / phi_R`, 1/m (0: the sign, the appendix).
    inv_speed_boundary: f64,
    /// The bearing filter's time constant, s (0: none).
    bearing_filter_s: f64,
    /// The bearing filter, once the step is known.
    bearing_filter: Option<AngleReference>,
}

impl RangeBearingFollower {
    /// Builds the law; `wrap` is how bearing errors are wrapped.
    pub fn new(p: &FollowParams, wrap: AngleWrap) -> Self {
        RangeBearingFollower {
            range_cmd_m: p.range_m,
            bearing_cmd_rad: deg_to_rad(p.bearing_deg),
            slot: SlotGeometry::follower_frame(p.range_m, p.bearing_deg),
            speed_heading: p.speed_heading,
            nominal_speed_mps: p.nominal_speed_mps,
            min_speed_mps: p.min_speed_mps,
            max_speed_mps: p.max_speed_mps,
            bearing_gain: p.bearing_gain,
            yaw_rate_gain: p.yaw_rate_gain,
            rudder_limit_rad: p.rudder_limit_deg.map_or(f64::INFINITY, deg_to_rad),
            wrap,
            last_speed_mps: p.nominal_speed_mps.clamp(p.min_speed_mps, p.max_speed_mps),
            inv_speed_boundary: p.speed_boundary_m.map_or(0.0, |b| 1.0 / b),
            bearing_filter_s: p.bearing_filter_s.unwrap_or(0.0),
            bearing_filter: None,
        }
    }

    /// The law stepped every `dt_s` (for its bearing filter).
    pub fn with_step(mut self, dt_s: f64) -> Self {
        if self.bearing_filter_s > 0.0 {
            self.bearing_filter = Some(AngleReference::new(self.bearing_filter_s, dt_s));
        }
        self
    }

    /// Commanded range, m.
    pub fn range_cmd_m(&self) -> f64 {
        self.range_cmd_m
    }

    /// Commanded bearing, rad.
    pub fn bearing_cmd_rad(&self) -> f64 {
        self.bearing_cmd_rad
    }

    /// Whose heading the speed law uses.
    pub fn speed_heading(&self) -> SpeedHeading {
        self.speed_heading
    }

    /// Wrapped bearing error of a contact.
    #[inline]
    pub fn bearing_error(&self, bearing_rad: f64) -> f64 {
        self.wrap.error(bearing_rad - self.bearing_cmd_rad)
    }

    /// The command for this step.
    ///
    /// `own_trig` and `target_trig` are (cos, sin) of the follower's and the
    /// target's headings (true or, for [`SpeedHeading::Track`], estimated),
    /// computed once per step by the caller. With no contact the
    /// follower holds its last speed and steers with the yaw-rate term alone
    /// (bearing error taken as zero): it keeps its heading until it sees again.
    #[inline(always)]
    pub fn command(
        &mut self,
        own: &Pose,
        own_trig: (f64, f64),
        target_trig: (f64, f64),
        contact: Option<&Contact>,
    ) -> Command {
        let Some(c) = contact else {
            if let Some(f) = &mut self.bearing_filter {
                f.reset();
            }
            return Command {
                rudder_rad: self.saturate(self.yaw_rate_gain * own.r_radps),
                speed_mps: self.last_speed_mps,
                stern_rad: 0.0,
            };
        };
        let (cos_psi, sin_psi) = match self.speed_heading {
            SpeedHeading::Target | SpeedHeading::Track => target_trig,
            SpeedHeading::Own => own_trig,
        };
        // (Xf - X, Yf - Y): follower minus target.
        let (fx, fy) = (-c.dx_m, -c.dy_m);
        let uo = self.nominal_speed_mps;
        let e = c.range_m - self.range_cmd_m;
        let switch = if self.inv_speed_boundary > 0.0 {
            (e * self.inv_speed_boundary).clamp(-1.0, 1.0)
        } else {
            sign(e)
        };
        let num = -switch * c.range_m + uo * cos_psi * fx + uo * sin_psi * fy;
        let den = cos_psi * fx + sin_psi * fy;
        let mut u = num / den;
        // The law is singular when the target is abeam of the projection heading;
        // the clip below would pass a NaN through, so choose the slow limit.
        if u.is_nan() {
            u = self.min_speed_mps;
        }
        if u < self.min_speed_mps {
            u = self.min_speed_mps;
        }
        if u > self.max_speed_mps {
            u = self.max_speed_mps;
        }
        self.last_speed_mps = u;
        let mut b_err = self.bearing_error(c.bearing_rad);
        if let Some(f) = &mut self.bearing_filter {
            b_err = f.step(b_err).0;
        }
        let rudder = -self.bearing_gain * b_err + self.yaw_rate_gain * own.r_radps;
        Command {
            rudder_rad: self.saturate(rudder),
            speed_mps: u,
            stern_rad: 0.0,
        }
    }

    /// The slot: where the follower would have the target at the commanded
    /// range and bearing ([`SlotGeometry::FollowerFrame`]).
    pub fn slot_geometry(&self) -> SlotGeometry {
        self.slot
    }

    #[inline]
    fn saturate(&self, d: f64) -> f64 {
        if d.abs() > self.rudder_limit_rad {
            self.rudder_limit_rad * d.signum()
        } else {
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> FollowParams {
        toml::from_str("target = \"leader\"").unwrap()
    }

    fn follower_at(x: f64, y: f64) -> Pose {
        Pose {
            x_m: x,
            y_m: y,
            ..Default::default()
        }
    }

    #[test]
    fn defaults_are_the_appendix_values() {
        let p = params();
        assert_eq!(
            (p.range_m, p.bearing_deg, p.min_speed_mps, p.max_speed_mps),
            (10.0, 0.0, 1.0, 2.0)
        );
        assert_eq!(
            (p.bearing_gain, p.yaw_rate_gain, p.rudder_limit_deg),
            (5.0, 10.0, None)
        );
    }

    #[test]
    fn far_behind_goes_fast_too_close_goes_slow() {
        let mut law = RangeBearingFollower::new(&params(), AngleWrap::Appendix);
        let leader = follower_at(30.0, 0.0);
        let f = follower_at(0.0, 0.0);
        let c = Contact::between(&f, &leader);
        let cmd = law.command(&f, (1.0, 0.0), (1.0, 0.0), Some(&c));
        // U = Uo + sign(R - Rc) * R / R = 2.543, clipped to 2.
        assert_eq!(cmd.speed_mps, 2.0);
        assert_eq!(cmd.rudder_rad, 0.0);
        let c = Contact::between(&f, &follower_at(5.0, 0.0));
        assert_eq!(
            law.command(&f, (1.0, 0.0), (1.0, 0.0), Some(&c)).speed_mps,
            1.0
        );
    }

    #[test]
    fn thesis_first_rudder_command_is_unsaturated() {
        let mut law = RangeBearingFollower::new(&params(), AngleWrap::Appendix);
        let f = follower_at(-25.0, 125.0);
        let c = Contact::between(&f, &follower_at(0.0, 100.0));
        let cmd = law.command(&f, (1.0, 0.0), (1.0, 0.0), Some(&c));
        // -5 * (-45 deg) = 3.93 rad (thesis-notes).
        assert!((cmd.rudder_rad - 5.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let mut limited = RangeBearingFollower::new(
            &FollowParams {
                rudder_limit_deg: Some(9.0),
                ..params()
            },
            AngleWrap::Appendix,
        );
        assert_eq!(
            limited
                .command(&f, (1.0, 0.0), (1.0, 0.0), Some(&c))
                .rudder_rad,
            deg_to_rad(9.0)
        );
    }

    #[test]
    fn no_contact_holds_speed_and_damps_yaw() {
        let mut law = RangeBearingFollower::new(&params(), AngleWrap::Appendix);
        let f = Pose {
            r_radps: 0.1,
            ..Default::default()
        };
        let cmd = law.command(&f, (1.0, 0.0), (1.0, 0.0), None);
        assert_eq!(cmd.speed_mps, 1.543);
        assert!((cmd.rudder_rad - 1.0).abs() < 1e-15);
    }
}
