//! The thesis's vehicle in both planes: the steering model and the vertical
//! plane side by side, decoupled (Healey and Lienard 1993), a second [`Model`].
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

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use super::command::Command;
use super::dynamics::{ActuatorInfo, Applied, Breach, Model, SpeedInput};
use super::horizontal::Steering;
use super::kinematics::kinematics;
use super::pose::{Pose, Start};
use super::state::State;
use super::steering::SteeringModel;
use super::surface::Surface;
use super::vertical::VerticalModel;

crate::state_vector! {
    /// The state of a vehicle in both planes: position (X north, Y east, z down,
    /// m), heading and pitch (rad), sway, heave (m/s), yaw and pitch rate (rad/s).
    ///
    /// The appendix's lag is in the horizontal plane's `[psi, v, r]` only (the
    /// published figures contain it; the appendix has no vertical plane).
    /// Lagging the vertical plane too would put a step's delay inside the
    /// depth loop that no vehicle has; with fin servos it is enough to drive
    /// thesis-depth's high-gain depth autopilot unstable (`tests/depth.rs`,
    /// `stern_planes_follow_their_servo`).
    pub struct DepthState {
        /// North, m.
        x_m: now "m",
        /// East, m.
        y_m: now "m",
        /// Depth, m, positive down.
        z_m: now "m",
        /// Heading, rad, clockwise from north.
        psi_rad: lag "rad",
        /// Pitch, rad, positive nose up.
        theta_rad: now "rad",
        /// Sway, m/s.
        v_mps: lag "m/s",
        /// Yaw rate, rad/s.
        r_radps: lag "rad/s",
        /// Heave, m/s, positive down.
        w_mps: now "m/s",
        /// Pitch rate, rad/s.
        q_radps: now "rad/s",
    }
}

impl State for DepthState {
    #[inline]
    fn pose(&self) -> Pose {
        let (cos_theta, sin_theta) = crate::angle::cos_sin(self.theta_rad);
        Pose {
            z_m: self.z_m,
            theta_rad: self.theta_rad,
            cos_theta,
            sin_theta,
            w_mps: self.w_mps,
            q_radps: self.q_radps,
            ..Pose::level(self.x_m, self.y_m, self.psi_rad, self.r_radps)
        }
    }
}

/// What the hull of a [`SteeringDepth`] vehicle sees over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DepthInput {
    /// Rudder angle, rad.
    pub rudder_rad: f64,
    /// Forward speed through the water U, m/s.
    pub speed_mps: f64,
    /// Stern-plane angle, rad (positive pitches the nose down).
    pub stern_rad: f64,
}

impl SpeedInput for DepthInput {
    #[inline]
    fn speed_mps(&self) -> f64 {
        self.speed_mps
    }
    #[inline]
    fn with_speed(self, u_mps: f64) -> Self {
        DepthInput {
            speed_mps: u_mps,
            ..self
        }
    }
}

/// The thesis's vehicle in both planes: the steering model and the vertical
/// plane side by side, decoupled, with the rudder and the stern planes.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringDepth {
    /// The horizontal plane.
    pub steering: SteeringModel,
    /// The vertical plane.
    pub vertical: VerticalModel,
    /// The rudder.
    pub rudder: Surface,
    /// The stern planes (their limit is the depth autopilot's: ideal planes
    /// are as commanded).
    pub stern: Surface,
}

impl SteeringDepth {
    /// The largest pitch the decoupled model stands for, rad (beyond it the
    /// hull would be past vertical).
    pub const PITCH_LIMIT_RAD: f64 = std::f64::consts::FRAC_PI_2;
}

impl Model for SteeringDepth {
    type State = DepthState;
    type Input = DepthInput;

    fn initial_state(&self, s: &Start) -> DepthState {
        DepthState {
            x_m: s.x_m,
            y_m: s.y_m,
            z_m: s.z_m,
            psi_rad: s.psi_rad,
            v_mps: s.v_mps,
            r_radps: s.r_radps,
            ..DepthState::default()
        }
    }

    #[inline]
    fn actuate(&mut self, command: &Command, _state: &DepthState) -> DepthInput {
        DepthInput {
            rudder_rad: self.rudder.step(command.rudder_rad),
            speed_mps: Steering::speed_of(command),
            stern_rad: self.stern.step(command.stern_rad),
        }
    }

    #[inline]
    fn derivative(
        &self,
        s: &DepthState,
        pose: &Pose,
        input: &DepthInput,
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

    #[inline]
    fn velocity_over_ground(
        &self,
        s: &DepthState,
        pose: &Pose,
        input: &DepthInput,
        current_mps: (f64, f64),
    ) -> (f64, f64) {
        let (cos_t, sin_t) = pose.pitch_trig();
        let u_h = input.speed_mps * cos_t + s.w_mps * sin_t;
        kinematics(current_mps, u_h, s.v_mps, pose.cos_psi, pose.sin_psi)
    }

    #[inline]
    fn applied(&self, input: &DepthInput, _state: &DepthState) -> Applied {
        Applied {
            rudder_rad: input.rudder_rad,
            speed_mps: input.speed_mps,
            stern_rad: input.stern_rad,
            ..Applied::default()
        }
    }

    fn actuators(&self) -> ActuatorInfo {
        Steering::info(&self.rudder, &self.steering)
    }

    fn is_physical(&self) -> bool {
        self.rudder.is_servo() || self.stern.is_servo()
    }

    fn heading_plant(&self) -> (Matrix3<f64>, Vector3<f64>) {
        (self.steering.a, self.steering.b)
    }

    fn depth_plant(&self) -> Option<(Matrix4<f64>, Vector4<f64>)> {
        Some((self.vertical.a, self.vertical.b))
    }

    /// What [`SteeringDepth::breach`] finds nothing in, without naming it (the
    /// per-step check allocates nothing).
    #[inline]
    fn admits(&self, s: &DepthState) -> bool {
        let e = &self.steering.envelope;
        crate::model::Vector::is_finite(s)
            && s.r_radps.abs() <= e.r_max_radps
            && s.v_mps.abs() <= e.v_max_mps
            && s.theta_rad.abs() <= Self::PITCH_LIMIT_RAD
    }

    fn breach(&self, s: &DepthState) -> Option<Breach> {
        let e = &self.steering.envelope;
        Breach::non_finite(s).or_else(|| {
            Breach::beyond(&[
                ("r_radps", s.r_radps, e.r_max_radps, e.why),
                ("v_mps", s.v_mps, e.v_max_mps, e.why),
                (
                    "theta_rad",
                    s.theta_rad,
                    Self::PITCH_LIMIT_RAD,
                    "a hull past vertical, outside the decoupled model",
                ),
            ])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{SteeringInput, SteeringParams, VehicleState, VerticalParams};

    fn hull() -> SteeringDepth {
        SteeringDepth {
            steering: SteeringModel::new(SteeringParams::REMUS100).unwrap(),
            vertical: VerticalModel::new(VerticalParams::thesis_mirrored()).unwrap(),
            rudder: Surface::ideal(f64::INFINITY),
            stern: Surface::ideal(f64::INFINITY),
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
        let input = DepthInput {
            rudder_rad: 0.1,
            speed_mps: 1.543,
            stern_rad: 0.0,
        };
        let d = h.derivative(&s, &s.pose(), &input, (0.1, -0.2));
        let flat = VehicleState {
            x_m: 3.0,
            y_m: 0.0,
            psi_rad: 0.4,
            v_mps: 0.05,
            r_radps: -0.02,
        };
        let plane = Steering::new(h.steering.clone(), h.rudder);
        let flat_input = SteeringInput {
            rudder_rad: 0.1,
            speed_mps: 1.543,
        };
        let f = plane.derivative(&flat, &flat.pose(), &flat_input, (0.1, -0.2));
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
        let input = DepthInput {
            speed_mps: 1.5,
            ..DepthInput::default()
        };
        let d = h.derivative(&s, &s.pose(), &input, (0.0, 0.0));
        let speed = (d.x_m.powi(2) + d.y_m.powi(2) + d.z_m.powi(2)).sqrt();
        assert!((speed - (1.5f64.powi(2) + 0.04f64.powi(2)).sqrt()).abs() < 1e-12);
        assert!(d.z_m > 0.0, "nose down descends");
    }
}
