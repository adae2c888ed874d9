//! A first-order Nomoto steering model, `kind = "nomoto"`: the yaw rate
//! answers the rudder with one time constant, and the vehicle moves along
//! its heading at its speed through the water, carried by the current.
//!
//! ```text
//! T r' + r = K delta           (yaw rate r, rad/s; rudder delta, rad)
//! psi' = r
//! X' = Uc + U cos(psi),  Y' = Vc + U sin(psi)
//! ```
//!
//! (Nomoto, Taguchi, Honda and Hirano, "On the steering qualities of ships",
//! *International Shipbuilding Progress* 4, 1957; Fossen, *Handbook of Marine
//! Craft Hydrodynamics and Motion Control*, 2011, Sec. 7.2.) A sway-yaw
//! model's yaw rate answers the rudder as `K (1 + T3 s) / ((1 + T1 s)(1 +
//! T2 s))`; Nomoto's first-order model keeps its steady-state gain K and
//! takes `T = T1 + T2 - T3`. The defaults are that of the thesis's REMUS 100
//! (the `linear` kind's default at 1.543 m/s): `K = -2.812 1/s`, `T =
//! 3.426 s`. K is negative as REMUS's `B2` is: a positive rudder turns to
//! port, which the thesis's follower law (its fixed-sign gains) assumes.
//!
//! The speed U is the command's (not below 0), set directly as the
//! appendix sets it; with `[propulsion]` it is a state driven by thrust
//! ([`Propelled`]). The model has no sway, so the vehicle crabs neither in a
//! turn nor in a current, and no vertical plane. K and T are constants: the
//! model does not rescale them with the speed (Fossen's `K = K' U / L`,
//! `T = T' L / U`), so they hold near the speed they were found at.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::command::Command;
use super::dynamics::{ActuatorInfo, Applied, Breach, Model};
use super::kind::{Assemble, ModelKind, Parts};
use super::pose::{Pose, Start};
use super::propelled::Propelled;
use super::propulsion::{PropulsionParams, Surge};
use super::state::State;
use super::horizontal::SteeringInput;
use super::surface::Surface;
use super::vertical::VerticalChoice;

/// The kind (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct Nomoto;

/// A Nomoto vehicle's parameters, the keys of `[vehicles.NAME.model]` with
/// `kind = "nomoto"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NomotoParams {
    /// Time constant T, s (`T_s`; REMUS 100: 3.426): the yaw rate reaches
    /// 63 % of its steady value T after a rudder step.
    #[serde(rename = "T_s")]
    pub t_s: f64,
    /// Gain K, 1/s (`K_per_s`; REMUS 100: -2.812): the steady yaw rate per
    /// radian of rudder, rad/s per rad. Negative: a positive rudder turns to
    /// port.
    #[serde(rename = "K_per_s")]
    pub k_per_s: f64,
    /// The mass the surge equation accelerates with `[propulsion]`, and the
    /// propulsive energy is priced with, kg (REMUS 100: W / g = 299 / 9.81).
    pub mass_kg: f64,
}

impl NomotoParams {
    /// The first-order Nomoto model of the thesis's REMUS 100 (see the
    /// module docs).
    pub const REMUS100: NomotoParams = NomotoParams {
        t_s: 3.426,
        k_per_s: -2.812,
        mass_kg: 299.0 / 9.81,
    };

    /// The steady yaw rate at rudder `delta_rad`, rad/s: `K delta`.
    pub fn steady_yaw_rate_radps(&self, delta_rad: f64) -> f64 {
        self.k_per_s * delta_rad
    }
}

impl Default for NomotoParams {
    fn default() -> Self {
        Self::REMUS100
    }
}

crate::state_vector! {
    /// A Nomoto vehicle's state: position (X north, Y east), m; heading psi,
    /// rad, clockwise from north (not wrapped); yaw rate r, rad/s. The
    /// appendix's lagged Euler lags the steering dynamics `[psi, r]`.
    pub struct NomotoState {
        /// North position, m.
        x_m: now "m",
        /// East position, m.
        y_m: now "m",
        /// Heading, rad, clockwise from north (not wrapped).
        psi_rad: lag "rad",
        /// Yaw rate, rad/s.
        r_radps: lag "rad/s",
    }
}

impl State for NomotoState {
    #[inline]
    fn pose(&self) -> Pose {
        Pose::level(self.x_m, self.y_m, self.psi_rad, self.r_radps)
    }
}

/// A Nomoto vehicle: its parameters and its rudder.
#[derive(Debug, Clone, PartialEq)]
pub struct NomotoVehicle {
    /// The parameters.
    pub params: NomotoParams,
    /// The rudder (ideal or a fin servo).
    pub rudder: Surface,
}

impl NomotoVehicle {
    /// The largest yaw rate the vehicle can reach, rad/s: twice the steady
    /// turn of a 90 degree rudder (a fin across the flow, which no rudder
    /// exceeds; a first-order model does not overshoot its steady state).
    pub fn max_yaw_rate_radps(&self) -> f64 {
        2.0 * self
            .params
            .steady_yaw_rate_radps(std::f64::consts::FRAC_PI_2)
            .abs()
    }
}

impl Model for NomotoVehicle {
    type State = NomotoState;
    type Input = SteeringInput;

    /// The start's position, heading and yaw rate (a start's sway is not a
    /// state of this model).
    fn initial_state(&self, s: &Start) -> NomotoState {
        NomotoState {
            x_m: s.x_m,
            y_m: s.y_m,
            psi_rad: s.psi_rad,
            r_radps: s.r_radps,
        }
    }

    #[inline]
    fn actuate(&mut self, command: &Command, _state: &NomotoState) -> SteeringInput {
        SteeringInput {
            rudder_rad: self.rudder.step(command.rudder_rad),
            speed_mps: command.speed_mps.clamp(0.0, f64::INFINITY),
        }
    }

    #[inline]
    fn derivative(
        &self,
        s: &NomotoState,
        pose: &Pose,
        input: &SteeringInput,
        current_mps: (f64, f64),
    ) -> NomotoState {
        let p = &self.params;
        let (xd, yd) = self.velocity_over_ground(s, pose, input, current_mps);
        NomotoState {
            x_m: xd,
            y_m: yd,
            psi_rad: s.r_radps,
            r_radps: (p.k_per_s * input.rudder_rad - s.r_radps) / p.t_s,
        }
    }

    #[inline]
    fn velocity_over_ground(
        &self,
        _s: &NomotoState,
        pose: &Pose,
        input: &SteeringInput,
        current_mps: (f64, f64),
    ) -> (f64, f64) {
        (
            current_mps.0 + input.speed_mps * pose.cos_psi,
            current_mps.1 + input.speed_mps * pose.sin_psi,
        )
    }

    #[inline]
    fn applied(&self, input: &SteeringInput, _state: &NomotoState) -> Applied {
        Applied {
            rudder_rad: input.rudder_rad,
            speed_mps: input.speed_mps,
            ..Applied::default()
        }
    }

    fn actuators(&self) -> ActuatorInfo {
        ActuatorInfo {
            rudder_limit_rad: self.rudder.limit_rad,
            servo_limit_rad: self.rudder.servo.map(|f| f.limit_rad()),
            propulsion: false,
            surge: Surge::new(&PropulsionParams::default(), self.params.mass_kg),
        }
    }

    fn is_physical(&self) -> bool {
        self.rudder.is_servo()
    }

    fn heading_plant(&self) -> (Matrix3<f64>, Vector3<f64>) {
        plant(&self.params)
    }

    /// Finite, with the yaw rate within [`NomotoVehicle::max_yaw_rate_radps`].
    #[inline]
    fn admits(&self, s: &NomotoState) -> bool {
        (s.x_m + s.y_m + s.psi_rad).is_finite() && s.r_radps.abs() <= self.max_yaw_rate_radps()
    }

    fn breach(&self, s: &NomotoState) -> Option<Breach> {
        Breach::non_finite(s).or_else(|| {
            Breach::beyond(&[(
                "r_radps",
                s.r_radps,
                self.max_yaw_rate_radps(),
                "twice the steady turn of a 90 degree rudder, |K| pi",
            )])
        })
    }
}

/// The heading plant on `[v, r, psi]`: `r' = -r / T + (K / T) delta`,
/// `psi' = r`, and no sway (its row, column and input zero), which the
/// heading design takes as a plant designed on `[r, psi]`.
fn plant(p: &NomotoParams) -> (Matrix3<f64>, Vector3<f64>) {
    #[rustfmt::skip]
    let a = Matrix3::new(
        0.0, 0.0,            0.0,
        0.0, -1.0 / p.t_s,   0.0,
        0.0, 1.0,            0.0,
    );
    (a, Vector3::new(0.0, p.k_per_s / p.t_s, 0.0))
}

impl ModelKind for Nomoto {
    const NAME: &'static str = "nomoto";
    const SUMMARY: &'static str = "first-order Nomoto steering (T r' + r = K delta, Fossen 2011 Sec. 7.2), moving along its heading at its speed; no sway, no vertical plane";
    type Params = NomotoParams;

    fn check(p: &NomotoParams) -> Result<(), (String, String)> {
        let bad = |key: &str, m: String| Err((key.to_string(), m));
        if !(p.t_s.is_finite() && p.t_s > 0.0) {
            return bad(
                "T_s",
                format!("the time constant must be a positive number of seconds, got {}", p.t_s),
            );
        }
        if !(p.k_per_s.is_finite() && p.k_per_s != 0.0) {
            return bad(
                "K_per_s",
                format!(
                    "the gain must be a finite number of 1/s other than 0 (a rudder that does not turn the vehicle cannot steer it), got {}",
                    p.k_per_s
                ),
            );
        }
        if !(p.mass_kg.is_finite() && p.mass_kg > 0.0) {
            return bad(
                "mass_kg",
                format!("the mass must be a positive number of kg, got {}", p.mass_kg),
            );
        }
        Ok(())
    }

    fn mass_kg(p: &NomotoParams) -> f64 {
        p.mass_kg
    }

    fn heading_plant(p: &NomotoParams) -> Result<(Matrix3<f64>, Vector3<f64>), String> {
        Ok(plant(p))
    }

    fn depth_plant(
        _p: &NomotoParams,
        _vertical: &VerticalChoice,
    ) -> Result<(Matrix4<f64>, Vector4<f64>), String> {
        Err(no_vertical_plane())
    }

    fn assemble<A: Assemble>(
        vehicles: &[Parts<'_, NomotoParams>],
        to: A,
    ) -> Result<A::Out, (usize, String)> {
        if let Some(i) = vehicles.iter().position(|p| p.vertical.is_some()) {
            return Err((i, no_vertical_plane()));
        }
        let hull = |p: &Parts<'_, NomotoParams>| NomotoVehicle {
            params: *p.params,
            rudder: p.rudder,
        };
        if vehicles.iter().any(|p| p.propulsion.is_some()) {
            let models = vehicles
                .iter()
                .map(|p| {
                    let surge = p.propulsion.map(|prop| Surge::new(&prop, p.params.mass_kg));
                    Propelled::new(hull(p), surge)
                })
                .collect();
            Ok(to.world(models))
        } else {
            Ok(to.world(vehicles.iter().map(hull).collect()))
        }
    }
}

fn no_vertical_plane() -> String {
    "the nomoto model has no vertical plane: a vehicle with [depth] needs the linear kind"
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{SteeringModel, SteeringParams};

    /// The defaults are the first-order Nomoto model of the thesis's REMUS
    /// 100: K the steady yaw rate per rudder of its sway-yaw model, T = T1 +
    /// T2 - T3 from its yaw-rate transfer function.
    #[test]
    fn the_defaults_are_remus_100s_first_order_nomoto_model() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let a2 = m.a2();
        let (a11, a21, b1, b2) = (a2[(0, 0)], a2[(1, 0)], m.b[0], m.b[1]);
        // r / delta = (b2 s + (a21 b1 - a11 b2)) / (s^2 - tr s + det).
        let (tr, det) = (a2.trace(), a2.determinant());
        let num0 = a21 * b1 - a11 * b2;
        let k = num0 / det;
        let t3 = b2 / num0;
        // T1 + T2 = -(1/p1 + 1/p2) = -tr / det.
        let t = -tr / det - t3;
        let p = NomotoParams::default();
        assert!((p.k_per_s - k).abs() < 5e-4, "K = {k}");
        assert!((p.t_s - t).abs() < 5e-4, "T = {t}");
        // The same steady turn as the linear model's, to the rounding.
        let turn = m.steady_turn(0.1).unwrap();
        assert!((p.steady_yaw_rate_radps(0.1) - turn.r_radps).abs() < 1e-4);
        assert_eq!(p.mass_kg, SteeringParams::REMUS100.mass_kg());
    }

    #[test]
    fn check_names_the_key() {
        assert_eq!(Nomoto::check(&NomotoParams::default()), Ok(()));
        for (params, key) in [
            (
                NomotoParams {
                    t_s: 0.0,
                    ..Default::default()
                },
                "T_s",
            ),
            (
                NomotoParams {
                    t_s: f64::NAN,
                    ..Default::default()
                },
                "T_s",
            ),
            (
                NomotoParams {
                    k_per_s: 0.0,
                    ..Default::default()
                },
                "K_per_s",
            ),
            (
                NomotoParams {
                    k_per_s: f64::INFINITY,
                    ..Default::default()
                },
                "K_per_s",
            ),
            (
                NomotoParams {
                    mass_kg: -1.0,
                    ..Default::default()
                },
                "mass_kg",
            ),
        ] {
            let (k, message) = Nomoto::check(&params).unwrap_err();
            assert_eq!(k, key, "{message}");
        }
    }

    /// A rudder step from rest: `r(t) = K delta (1 - e^(-t/T))`, integrated
    /// with RK4 here against the closed form.
    #[test]
    fn a_rudder_step_rises_to_k_delta_with_time_constant_t() {
        let mut v = NomotoVehicle {
            params: NomotoParams::default(),
            rudder: Surface::ideal(f64::INFINITY),
        };
        let p = v.params;
        let delta = 0.1;
        let input = v.actuate(
            &Command {
                rudder_rad: delta,
                speed_mps: 1.5,
                stern_rad: 0.0,
            },
            &NomotoState::default(),
        );
        let f = |s: &NomotoState| v.derivative(s, &s.pose(), &input, (0.0, 0.0));
        let (h, mut s) = (0.01, NomotoState::default());
        for i in 1..=2000 {
            let k1 = f(&s);
            let k2 = f(&(s + k1 * (h / 2.0)));
            let k3 = f(&(s + k2 * (h / 2.0)));
            let k4 = f(&(s + k3 * h));
            s = s + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            let t = i as f64 * h;
            let want = p.k_per_s * delta * (1.0 - (-t / p.t_s).exp());
            assert!((s.r_radps - want).abs() < 1e-9, "t = {t}: {}", s.r_radps);
        }
        // 20 s is almost 6 T: the steady turn.
        assert!((s.r_radps - p.k_per_s * delta).abs() < 0.01 * (p.k_per_s * delta).abs());
        assert!(v.admits(&s));
        let fast = NomotoState {
            r_radps: 1.01 * v.max_yaw_rate_radps(),
            ..s
        };
        assert!(!v.admits(&fast));
        assert!(matches!(v.breach(&fast), Some(Breach::Beyond { quantity: "r_radps", .. })));
    }

    #[test]
    fn it_moves_along_its_heading_and_with_the_current() {
        let v = NomotoVehicle {
            params: NomotoParams::default(),
            rudder: Surface::ideal(0.2),
        };
        let s = NomotoState {
            psi_rad: std::f64::consts::FRAC_PI_2,
            ..Default::default()
        };
        let input = SteeringInput {
            rudder_rad: 0.0,
            speed_mps: 2.0,
        };
        let (xd, yd) = v.velocity_over_ground(&s, &s.pose(), &input, (0.1, -0.3));
        assert!((xd - 0.1).abs() < 1e-15 && (yd - 1.7).abs() < 1e-15);
        let d = v.derivative(&s, &s.pose(), &input, (0.1, -0.3));
        assert_eq!((d.x_m, d.y_m), (xd, yd));
    }
}
