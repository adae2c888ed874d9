//! Vehicle dynamics.
//!
//! [`Dynamics`] is the seam a vehicle model plugs into (state, input,
//! derivative). [`SteeringParams`] is a vehicle written as data (Table 2 of the
//! thesis, REMUS 100 by default); [`SteeringModel`] is the horizontal-plane
//! state-space model built from it the way the appendix does, the first
//! [`Dynamics`]; [`kinematics`] turns body velocities into north/east motion.
//! [`VerticalModel`] is the vertical plane (heave, pitch, depth), and
//! [`Remus3d`] the vehicle in both planes.
//!
//! The actuators' physics: a [`Fin`] servo (lag, rate limit, deflection
//! limit) and [`Surge`], forward speed as a state driven by thrust against
//! drag and added mass, run with a body's dynamics by [`WithSurge`].

mod depth;
mod dynamics;
mod fin;
mod kinematics;
mod remus;
mod steering;
mod surge;
mod vertical;

pub use depth::{DepthState, Remus3d};
pub use dynamics::{Breach, Dynamics, Input, Pose, State};
pub use fin::{Fin, FinParams};
pub use kinematics::kinematics;
pub use remus::{MassMatrix, SpeedDependence, SteeringParams, SteeringSet, THESIS_SPEED_MPS};
pub use steering::{Envelope, SteadyTurn, SteeringDerivative, SteeringModel};
pub use surge::{Propelled, PropulsionParams, Surge, SurgeState, WithSurge};
pub use vertical::{SteadyDive, VerticalModel, VerticalParams};

/// The state of one vehicle in the horizontal plane.
///
/// Position in metres (X north, Y east), heading `psi` in radians clockwise from
/// north, sway velocity `v` in m/s (positive to starboard), yaw rate `r` in rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct VehicleState {
    /// North position, m.
    pub x_m: f64,
    /// East position, m.
    pub y_m: f64,
    /// Heading, rad, clockwise from north (not wrapped).
    pub psi_rad: f64,
    /// Sway velocity, m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub r_radps: f64,
}

impl State for VehicleState {
    #[inline]
    fn pose(&self) -> Pose {
        let (cos_psi, sin_psi) = crate::angle::cos_sin(self.psi_rad);
        Pose {
            x_m: self.x_m,
            y_m: self.y_m,
            psi_rad: self.psi_rad,
            cos_psi,
            sin_psi,
            r_radps: self.r_radps,
            ..Pose::default()
        }
    }

    /// Positions from `now`; sway, yaw rate and heading from `before`.
    #[inline]
    fn lagged(now: &Self, before: &Self) -> Self {
        VehicleState {
            x_m: now.x_m,
            y_m: now.y_m,
            ..*before
        }
    }

    fn is_finite(&self) -> bool {
        self.x_m.is_finite()
            && self.y_m.is_finite()
            && self.psi_rad.is_finite()
            && self.v_mps.is_finite()
            && self.r_radps.is_finite()
    }

    fn components(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("x_m", self.x_m),
            ("y_m", self.y_m),
            ("psi_rad", self.psi_rad),
            ("v_mps", self.v_mps),
            ("r_radps", self.r_radps),
        ]
    }
}

impl std::ops::Add for VehicleState {
    type Output = VehicleState;
    #[inline]
    fn add(self, o: VehicleState) -> VehicleState {
        VehicleState {
            x_m: self.x_m + o.x_m,
            y_m: self.y_m + o.y_m,
            psi_rad: self.psi_rad + o.psi_rad,
            v_mps: self.v_mps + o.v_mps,
            r_radps: self.r_radps + o.r_radps,
        }
    }
}

impl std::ops::Mul<f64> for VehicleState {
    type Output = VehicleState;
    #[inline]
    fn mul(self, h: f64) -> VehicleState {
        VehicleState {
            x_m: self.x_m * h,
            y_m: self.y_m * h,
            psi_rad: self.psi_rad * h,
            v_mps: self.v_mps * h,
            r_radps: self.r_radps * h,
        }
    }
}

impl std::ops::Div<f64> for VehicleState {
    type Output = VehicleState;
    #[inline]
    fn div(self, n: f64) -> VehicleState {
        VehicleState {
            x_m: self.x_m / n,
            y_m: self.y_m / n,
            psi_rad: self.psi_rad / n,
            v_mps: self.v_mps / n,
            r_radps: self.r_radps / n,
        }
    }
}
