//! The thesis's vehicle in the horizontal plane: the linear steering model
//! ([`SteeringModel`], thesis Ch. II) with its rudder ([`Surface`]: ideal or
//! a fin servo) and its speed set directly, as the appendix does. State
//! `[X, Y, psi, v, r]`; the kinematics with the current (thesis Eq. 17 as the
//! appendix codes it, [`kinematics`]).

use nalgebra::{Matrix3, Vector3};

use super::command::Command;
use super::dynamics::{ActuatorInfo, Applied, Breach, Model, SpeedInput};
use super::kinematics::kinematics;
use super::pose::{Pose, Start};
use super::propulsion::{PropulsionParams, Surge};
use super::state::State;
use super::steering::SteeringModel;
use super::surface::Surface;

crate::state_vector! {
    /// The state of one vehicle in the horizontal plane.
    ///
    /// Position in metres (X north, Y east), heading `psi` in radians clockwise from
    /// north, sway velocity `v` in m/s (positive to starboard), yaw rate `r` in rad/s.
    /// The appendix's lagged Euler lags `[psi, v, r]`.
    pub struct VehicleState {
        /// North position, m.
        x_m: now "m",
        /// East position, m.
        y_m: now "m",
        /// Heading, rad, clockwise from north (not wrapped).
        psi_rad: lag "rad",
        /// Sway velocity, m/s.
        v_mps: lag "m/s",
        /// Yaw rate, rad/s.
        r_radps: lag "rad/s",
    }
}

impl State for VehicleState {
    #[inline]
    fn pose(&self) -> Pose {
        Pose::level(self.x_m, self.y_m, self.psi_rad, self.r_radps)
    }
}

/// What the hull of a [`Steering`] vehicle sees over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SteeringInput {
    /// Rudder angle, rad (for REMUS, B2 < 0: a positive rudder turns to port).
    pub rudder_rad: f64,
    /// Forward speed through the water U, m/s.
    pub speed_mps: f64,
}

impl SpeedInput for SteeringInput {
    #[inline]
    fn speed_mps(&self) -> f64 {
        self.speed_mps
    }
    #[inline]
    fn with_speed(self, u_mps: f64) -> Self {
        SteeringInput {
            speed_mps: u_mps,
            ..self
        }
    }
}

/// The thesis's vehicle in the horizontal plane: the steering model and its rudder.
#[derive(Debug, Clone, PartialEq)]
pub struct Steering {
    /// The linear steering model.
    pub plant: SteeringModel,
    /// The rudder.
    pub rudder: Surface,
}

impl Steering {
    /// The vehicle of `plant` with `rudder`.
    pub fn new(plant: SteeringModel, rudder: Surface) -> Steering {
        Steering { plant, rudder }
    }

    /// The speed the hull is set to for `command`: the command, not below 0.
    #[inline]
    pub(super) fn speed_of(command: &Command) -> f64 {
        command.speed_mps.clamp(0.0, f64::INFINITY)
    }

    /// The actuators' description of a vehicle with `rudder` and the
    /// steering model's mass.
    pub(super) fn info(rudder: &Surface, plant: &SteeringModel) -> ActuatorInfo {
        ActuatorInfo {
            rudder_limit_rad: rudder.limit_rad,
            servo_limit_rad: rudder.servo.map(|f| f.limit_rad()),
            propulsion: false,
            surge: Surge::new(&PropulsionParams::default(), plant.params.mass_kg()),
        }
    }
}

impl Model for Steering {
    type State = VehicleState;
    type Input = SteeringInput;

    fn initial_state(&self, s: &Start) -> VehicleState {
        VehicleState {
            x_m: s.x_m,
            y_m: s.y_m,
            psi_rad: s.psi_rad,
            v_mps: s.v_mps,
            r_radps: s.r_radps,
        }
    }

    #[inline]
    fn actuate(&mut self, command: &Command, _state: &VehicleState) -> SteeringInput {
        SteeringInput {
            rudder_rad: self.rudder.step(command.rudder_rad),
            speed_mps: Self::speed_of(command),
        }
    }

    #[inline]
    fn derivative(
        &self,
        s: &VehicleState,
        pose: &Pose,
        input: &SteeringInput,
        current_mps: (f64, f64),
    ) -> VehicleState {
        let d = self
            .plant
            .sway_yaw(s.v_mps, s.r_radps, input.rudder_rad, input.speed_mps);
        let (xd, yd) = self.velocity_over_ground(s, pose, input, current_mps);
        VehicleState {
            x_m: xd,
            y_m: yd,
            psi_rad: d.psi_dot,
            v_mps: d.v_dot,
            r_radps: d.r_dot,
        }
    }

    #[inline]
    fn velocity_over_ground(
        &self,
        s: &VehicleState,
        pose: &Pose,
        input: &SteeringInput,
        current_mps: (f64, f64),
    ) -> (f64, f64) {
        kinematics(
            current_mps,
            input.speed_mps,
            s.v_mps,
            pose.cos_psi,
            pose.sin_psi,
        )
    }

    #[inline]
    fn applied(&self, input: &SteeringInput, _state: &VehicleState) -> Applied {
        Applied {
            rudder_rad: input.rudder_rad,
            speed_mps: input.speed_mps,
            ..Applied::default()
        }
    }

    fn actuators(&self) -> ActuatorInfo {
        Self::info(&self.rudder, &self.plant)
    }

    fn is_physical(&self) -> bool {
        self.rudder.is_servo()
    }

    fn heading_plant(&self) -> (Matrix3<f64>, Vector3<f64>) {
        (self.plant.a, self.plant.b)
    }

    /// Finite, with sway and yaw rate inside the
    /// [`Envelope`](super::Envelope) (NaN fails every comparison, so it is
    /// refused too).
    #[inline]
    fn admits(&self, s: &VehicleState) -> bool {
        let e = &self.plant.envelope;
        // The sum is finite exactly when each term is (but for an overflow
        // beyond 1e308, itself a divergence).
        (s.x_m + s.y_m + s.psi_rad).is_finite()
            && s.v_mps.abs() <= e.v_max_mps
            && s.r_radps.abs() <= e.r_max_radps
    }

    fn breach(&self, s: &VehicleState) -> Option<Breach> {
        let e = &self.plant.envelope;
        Breach::non_finite(s).or_else(|| {
            Breach::beyond(&[
                ("r_radps", s.r_radps, e.r_max_radps, e.why),
                ("v_mps", s.v_mps, e.v_max_mps, e.why),
            ])
        })
    }
}
