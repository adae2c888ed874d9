//! REMUS 100 in both planes: the steering model and the vertical plane side
//! by side, decoupled (Healey and Lienard 1993), a second [`Dynamics`].
//!
//! ```text
//! [vdot, rdot] = steering(v, r, delta_r, U),      psidot = r
//! [wdot, qdot] = vertical(w, q, theta, delta_s),   thetadot = q
//! Xdot, Ydot   = kinematics(current, u_h, v, psi),  u_h = U cos(theta) + w sin(theta)
//! zdot         = -U sin(theta) + w cos(theta)
//! ```
//!
//! (Fossen 2011, Eq. 2.18, with roll zero and the sway terms of the pitched
//! frame dropped, as the decoupling does; the current has no vertical part.)

use super::dynamics::{Breach, Dynamics, Input, Pose, State};
use super::kinematics::kinematics;
use super::steering::SteeringModel;
use super::vertical::VerticalModel;

/// The state of a vehicle in both planes: position (X north, Y east, z down,
/// m), heading and pitch (rad), sway, heave (m/s), yaw and pitch rate (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct DepthState {
    /// North, m.
    pub x_m: f64,
    /// East, m.
    pub y_m: f64,
    /// Depth, m, positive down.
    pub z_m: f64,
    /// Heading, rad, clockwise from north.
    pub psi_rad: f64,
    /// Pitch, rad, positive nose up.
    pub theta_rad: f64,
    /// Sway, m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub r_radps: f64,
    /// Heave, m/s, positive down.
    pub w_mps: f64,
    /// Pitch rate, rad/s.
    pub q_radps: f64,
}

macro_rules! each {
    ($a:expr, $b:expr, $op:tt) => {
        DepthState {
            x_m: $a.x_m $op $b.x_m,
            y_m: $a.y_m $op $b.y_m,
            z_m: $a.z_m $op $b.z_m,
            psi_rad: $a.psi_rad $op $b.psi_rad,
            theta_rad: $a.theta_rad $op $b.theta_rad,
            v_mps: $a.v_mps $op $b.v_mps,
            r_radps: $a.r_radps $op $b.r_radps,
            w_mps: $a.w_mps $op $b.w_mps,
            q_radps: $a.q_radps $op $b.q_radps,
        }
    };
}

impl std::ops::Add for DepthState {
    type Output = DepthState;
    #[inline]
    fn add(self, o: DepthState) -> DepthState {
        each!(self, o, +)
    }
}

/// Every component `v`.
const fn splat(v: f64) -> DepthState {
    DepthState {
        x_m: v,
        y_m: v,
        z_m: v,
        psi_rad: v,
        theta_rad: v,
        v_mps: v,
        r_radps: v,
        w_mps: v,
        q_radps: v,
    }
}

impl std::ops::Mul<f64> for DepthState {
    type Output = DepthState;
    #[inline]
    fn mul(self, h: f64) -> DepthState {
        each!(self, splat(h), *)
    }
}

impl std::ops::Div<f64> for DepthState {
    type Output = DepthState;
    #[inline]
    fn div(self, n: f64) -> DepthState {
        each!(self, splat(n), /)
    }
}

impl State for DepthState {
    #[inline]
    fn pose(&self) -> Pose {
        let (cos_psi, sin_psi) = crate::angle::cos_sin(self.psi_rad);
        let (cos_theta, sin_theta) = crate::angle::cos_sin(self.theta_rad);
        Pose {
            x_m: self.x_m,
            y_m: self.y_m,
            psi_rad: self.psi_rad,
            cos_psi,
            sin_psi,
            r_radps: self.r_radps,
            z_m: self.z_m,
            theta_rad: self.theta_rad,
            cos_theta,
            sin_theta,
            w_mps: self.w_mps,
            q_radps: self.q_radps,
        }
    }

    /// The appendix's lag is in the horizontal plane's `[v, r, psi]` only
    /// (the published figures contain it; the appendix has no vertical
    /// plane): those from `before`, the positions and the vertical plane's
    /// `[w, q, theta]` from `now`. Lagging the vertical plane too would put a
    /// step's delay inside the depth loop that no vehicle has; with fin
    /// servos it is enough to drive thesis-depth's high-gain depth autopilot
    /// unstable (`tests/depth.rs`, `stern_planes_follow_their_servo`).
    #[inline]
    fn lagged(now: &Self, before: &Self) -> Self {
        DepthState {
            psi_rad: before.psi_rad,
            v_mps: before.v_mps,
            r_radps: before.r_radps,
            ..*now
        }
    }

    #[inline]
    fn is_finite(&self) -> bool {
        [
            self.x_m,
            self.y_m,
            self.z_m,
            self.psi_rad,
            self.theta_rad,
            self.v_mps,
            self.r_radps,
            self.w_mps,
            self.q_radps,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    fn components(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("x_m", self.x_m),
            ("y_m", self.y_m),
            ("z_m", self.z_m),
            ("psi_rad", self.psi_rad),
            ("theta_rad", self.theta_rad),
            ("v_mps", self.v_mps),
            ("r_radps", self.r_radps),
            ("w_mps", self.w_mps),
            ("q_radps", self.q_radps),
        ]
    }
}

/// REMUS 100 in both planes.
#[derive(Debug, Clone, PartialEq)]
pub struct Remus3d {
    /// The horizontal plane.
    pub steering: SteeringModel,
    /// The vertical plane.
    pub vertical: VerticalModel,
}

impl Remus3d {
    /// The largest pitch the decoupled model stands for, rad (beyond it the
    /// hull would be past vertical).
    pub const PITCH_LIMIT_RAD: f64 = std::f64::consts::FRAC_PI_2;
}

impl Dynamics for Remus3d {
    type State = DepthState;

    #[inline]
    fn derivative(
        &self,
        s: &DepthState,
        pose: &Pose,
        input: &Input,
        current_mps: (f64, f64),
    ) -> DepthState {
        let u = input.speed_mps;
        let h = self
            .steering
            .sway_yaw(s.v_mps, s.r_radps, input.rudder_rad, u);
        let (cos_t, sin_t) = pose.pitch_trig();
        let (w_dot, q_dot) =
            self.vertical
                .heave_pitch_at(s.w_mps, s.q_radps, sin_t, input.stern_rad);
        let u_h = u * cos_t + s.w_mps * sin_t;
        let (xd, yd) = kinematics(current_mps, u_h, s.v_mps, pose.cos_psi, pose.sin_psi);
        DepthState {
            x_m: xd,
            y_m: yd,
            z_m: -u * sin_t + s.w_mps * cos_t,
            psi_rad: h.psi_dot,
            theta_rad: s.q_radps,
            v_mps: h.v_dot,
            r_radps: h.r_dot,
            w_mps: w_dot,
            q_radps: q_dot,
        }
    }

    /// What [`Remus3d::breach`] finds nothing in, without naming it (the
    /// per-step check allocates nothing).
    #[inline]
    fn admits(&self, s: &DepthState) -> bool {
        let e = &self.steering.envelope;
        s.is_finite()
            && s.r_radps.abs() <= e.r_max_radps
            && s.v_mps.abs() <= e.v_max_mps
            && s.theta_rad.abs() <= Self::PITCH_LIMIT_RAD
    }

    fn breach(&self, s: &DepthState) -> Option<Breach> {
        if let Some((quantity, value)) = s.components().into_iter().find(|(_, v)| !v.is_finite()) {
            return Some(Breach::NonFinite { quantity, value });
        }
        let e = &self.steering.envelope;
        let why = e.why;
        for (quantity, value, limit, why) in [
            ("r_radps", s.r_radps, e.r_max_radps, why),
            ("v_mps", s.v_mps, e.v_max_mps, why),
            (
                "theta_rad",
                s.theta_rad,
                Self::PITCH_LIMIT_RAD,
                "a hull past vertical, outside the decoupled model",
            ),
        ] {
            if value.abs() > limit {
                return Some(Breach::Beyond {
                    quantity,
                    value,
                    limit,
                    why,
                });
            }
        }
        None
    }

    #[inline]
    fn velocity_over_ground(
        &self,
        s: &DepthState,
        pose: &Pose,
        input: &Input,
        current_mps: (f64, f64),
    ) -> (f64, f64) {
        let (cos_t, sin_t) = pose.pitch_trig();
        let u_h = input.speed_mps * cos_t + s.w_mps * sin_t;
        kinematics(current_mps, u_h, s.v_mps, pose.cos_psi, pose.sin_psi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{SteeringParams, VerticalParams};

    fn hull() -> Remus3d {
        Remus3d {
            steering: SteeringModel::new(SteeringParams::REMUS100).unwrap(),
            vertical: VerticalModel::new(VerticalParams::thesis_mirrored()).unwrap(),
        }
    }

    /// Level, with no stern plane, the horizontal part is the steering model's.
    #[test]
    fn level_motion_is_the_steering_models() {
        let h = hull();
        let s = DepthState {
            x_m: 3.0,
            psi_rad: 0.4,
            v_mps: 0.05,
            r_radps: -0.02,
            ..DepthState::default()
        };
        let input = Input {
            rudder_rad: 0.1,
            speed_mps: 1.543,
            stern_rad: 0.0,
        };
        let d = h.derivative(&s, &s.pose(), &input, (0.1, -0.2));
        let flat = crate::model::VehicleState {
            x_m: 3.0,
            y_m: 0.0,
            psi_rad: 0.4,
            v_mps: 0.05,
            r_radps: -0.02,
        };
        let f = h
            .steering
            .derivative(&flat, &flat.pose(), &input, (0.1, -0.2));
        assert_eq!(
            (d.x_m, d.y_m, d.psi_rad, d.v_mps, d.r_radps),
            (f.x_m, f.y_m, f.psi_rad, f.v_mps, f.r_radps)
        );
        assert_eq!(
            (d.z_m, d.theta_rad, d.w_mps, d.q_radps),
            (0.0, 0.0, 0.0, 0.0)
        );
    }

    /// The speed through the water is U whatever the pitch (a rotation).
    #[test]
    fn pitched_motion_keeps_the_speed() {
        let h = hull();
        let s = DepthState {
            theta_rad: -0.3,
            w_mps: 0.04,
            ..DepthState::default()
        };
        let input = Input {
            speed_mps: 1.5,
            ..Input::default()
        };
        let d = h.derivative(&s, &s.pose(), &input, (0.0, 0.0));
        let speed = (d.x_m.powi(2) + d.y_m.powi(2) + d.z_m.powi(2)).sqrt();
        assert!((speed - (1.5f64.powi(2) + 0.04f64.powi(2)).sqrt()).abs() < 1e-12);
        assert!(d.z_m > 0.0, "nose down descends");
    }
}
