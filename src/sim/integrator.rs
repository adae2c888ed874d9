//! Integration schemes: one step of any [`Model`], with the input held over
//! the step (zero-order hold).
//!
//! The schemes see a model only through its [`State`] arithmetic and its
//! derivative `xdot = f(x, u, c)`, with `c` the current at the vehicle:
//!
//! ```text
//! lagged Euler:  x(i+1) = x(i) + dt L(f(x(i)), f(x(i-1)))    L: the lagged components of the second, the rest of the first
//! Euler:         x(i+1) = x(i) + dt f(x(i))
//! RK4:           x(i+1) = x(i) + dt (k1 + 2 k2 + 2 k3 + k4) / 6
//! ```

use serde::{Deserialize, Serialize};

use crate::model::{Model, Pose, State, Vector};
use crate::ocean::CurrentField;

/// How the state advances by one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// The appendix's scheme: the kinematics use the current state, but the
    /// components a state marks as lagged (the steering dynamics `[v, r,
    /// psi]`, [`Component::appendix_lag`](crate::model::Component)) advance
    /// with the derivative computed in the *previous* step (zero in the
    /// first): a one-step lag in the dynamics that the published figures
    /// contain.
    #[default]
    LaggedEuler,
    /// Forward Euler on the whole state.
    Euler,
    /// Classical fourth-order Runge-Kutta on the whole state.
    Rk4,
}

/// One vehicle's motion at a step's start: its state, the state's pose, and
/// the lagged-Euler memory (the last step's rate; unused by the other schemes).
#[derive(Debug)]
pub struct Motion<'a, S> {
    /// The state at the step's start.
    pub state: &'a S,
    /// `state.pose()`.
    pub pose: &'a Pose,
    /// The previous step's rate (lagged Euler), updated.
    pub lag: &'a mut S,
}

impl Integrator {
    /// The state `dt_s` after `motion`'s, from time `t_s`, under `input`, in
    /// the water of `current`.
    #[inline(always)]
    pub fn advance<M: Model>(
        self,
        model: &M,
        current: &CurrentField,
        (t_s, dt_s): (f64, f64),
        input: &M::Input,
        motion: Motion<'_, M::State>,
    ) -> M::State {
        let rate = |s: &M::State, pose: &Pose, t: f64| {
            model.derivative(s, pose, input, current.at(pose.x_m, pose.y_m, t))
        };
        let s0 = *motion.state;
        match self {
            Integrator::LaggedEuler => {
                let now = rate(&s0, motion.pose, t_s);
                let step =
                    M::State::zip(
                        &now,
                        motion.lag,
                        |c, now, before| {
                            if c.appendix_lag { before } else { now }
                        },
                    );
                *motion.lag = now;
                s0 + step * dt_s
            }
            Integrator::Euler => s0 + rate(&s0, motion.pose, t_s) * dt_s,
            Integrator::Rk4 => {
                let half = dt_s / 2.0;
                let k1 = rate(&s0, motion.pose, t_s);
                let s1 = s0 + k1 * half;
                let k2 = rate(&s1, &s1.pose(), t_s + half);
                let s2 = s0 + k2 * half;
                let k3 = rate(&s2, &s2.pose(), t_s + half);
                let s3 = s0 + k3 * dt_s;
                let k4 = rate(&s3, &s3.pose(), t_s + dt_s);
                s0 + ((k1 + k2 * 2.0 + k3 * 2.0 + k4) / 6.0) * dt_s
            }
        }
    }
}

impl Integrator {
    /// The scheme as a scenario spells it.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::LaggedEuler => "lagged-euler",
            Integrator::Euler => "euler",
            Integrator::Rk4 => "rk4",
        }
    }

    /// The amplification of one step `h` of this scheme on `x' = lambda x`
    /// with `z = lambda h`: its largest root's magnitude (the scheme is stable
    /// for that mode while it is below 1).
    ///
    /// - Euler: `|1 + z|`;
    /// - RK4: `|1 + z + z^2/2 + z^3/6 + z^4/24|`;
    /// - lagged Euler (`x(i+1) = x(i) + z x(i-1)`): the larger root of
    ///   `w^2 - w - z = 0`.
    pub fn amplification((re, im): (f64, f64), h: f64) -> [f64; 3] {
        use nalgebra::Complex;
        let z = Complex::new(re * h, im * h);
        let one = Complex::new(1.0, 0.0);
        let euler = (one + z).norm();
        let rk4 = (one + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0).norm();
        let disc = (one + z * 4.0).sqrt();
        let lagged = ((one + disc) / 2.0).norm().max(((one - disc) / 2.0).norm());
        [lagged, euler, rk4]
    }

    /// The longest stable step for the continuous poles `poles` (re, im),
    /// rad/s, s: where the amplification of some pole first reaches 1 (found
    /// by bisection to 1e-9 relative). Infinite when no pole limits the step
    /// (a pole at 0 sets none, and one with a positive real part is unstable
    /// at any step, so it sets none of its own either).
    pub fn stable_step_s(self, poles: &[(f64, f64)]) -> f64 {
        let k = match self {
            Integrator::LaggedEuler => 0,
            Integrator::Euler => 1,
            Integrator::Rk4 => 2,
        };
        let unstable = |h: f64| {
            poles
                .iter()
                .filter(|p| p.0 < 0.0)
                .any(|&p| Self::amplification(p, h)[k] > 1.0)
        };
        let fastest = poles
            .iter()
            .filter(|p| p.0 < 0.0)
            .map(|p| p.0.hypot(p.1))
            .fold(0.0, f64::max);
        if fastest == 0.0 {
            return f64::INFINITY;
        }
        // Every scheme here is unstable beyond 4 / |lambda| on its fastest pole.
        let (mut lo, mut hi) = (0.0, 4.0 / fastest);
        if !unstable(hi) {
            return f64::INFINITY;
        }
        while hi - lo > 1e-9 * hi {
            let mid = 0.5 * (lo + hi);
            if unstable(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Command, Steering, SteeringModel, SteeringParams, Surface, VehicleState};
    use crate::ocean::Current;

    fn run(scheme: Integrator, dt: f64, t_end: f64) -> VehicleState {
        let plant = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let mut model = Steering::new(plant, Surface::ideal(f64::INFINITY));
        let current = CurrentField::Uniform(Current {
            north: 0.1,
            east: -0.2,
        });
        let mut s = VehicleState::default();
        let mut lag = VehicleState::default();
        let input = model.actuate(
            &Command {
                rudder_rad: 0.1,
                speed_mps: 1.543,
                stern_rad: 0.0,
            },
            &VehicleState::default(),
        );
        let n = (t_end / dt).round() as usize;
        for i in 0..n {
            let pose = s.pose();
            let motion = Motion {
                state: &s,
                pose: &pose,
                lag: &mut lag,
            };
            s = scheme.advance(&model, &current, (i as f64 * dt, dt), &input, motion);
        }
        s
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        // Errors against a fine reference fall by about 2^4 when dt halves.
        let reference = run(Integrator::Rk4, 0.001, 20.0);
        let e = |dt| {
            let s = run(Integrator::Rk4, dt, 20.0);
            ((s.x_m - reference.x_m).powi(2) + (s.y_m - reference.y_m).powi(2)).sqrt()
        };
        let ratio = e(0.2) / e(0.1);
        assert!(ratio > 12.0 && ratio < 20.0, "ratio {ratio}");
    }

    #[test]
    fn euler_schemes_converge_at_first_order_to_the_same_answer() {
        let reference = run(Integrator::Rk4, 0.001, 20.0);
        for scheme in [Integrator::Euler, Integrator::LaggedEuler] {
            let e = |dt| {
                let s = run(scheme, dt, 20.0);
                ((s.x_m - reference.x_m).powi(2) + (s.y_m - reference.y_m).powi(2)).sqrt()
            };
            let ratio = e(0.02) / e(0.01);
            assert!(ratio > 1.7 && ratio < 2.3, "{scheme:?} ratio {ratio}");
        }
    }

    #[test]
    fn stable_steps_match_the_hand_calculation_for_a_real_pole() {
        // lambda = -2: Euler is stable for h < 2 / 2 = 1; RK4 for
        // h < 2.7853 / 2 (the real root of 1 + z + z^2/2 + z^3/6 + z^4/24 = -1);
        // lagged Euler (w^2 - w + 2h = 0: roots' product 2h) for h < 1 / 2.
        let p = [(-2.0, 0.0)];
        let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
        assert!(close(Integrator::Euler.stable_step_s(&p), 1.0));
        assert!(close(Integrator::LaggedEuler.stable_step_s(&p), 0.5));
        assert!(close(
            Integrator::Rk4.stable_step_s(&p),
            2.785_293_563 / 2.0
        ));
        // REMUS 100's sway-yaw poles (-0.269, -1.752 rad/s): lagged Euler
        // limits the step to 1 / 1.752 = 0.571 s.
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let h = Integrator::LaggedEuler.stable_step_s(&m.open_loop_poles());
        assert!(close(h, 1.0 / 1.752_09) && h > 0.5707 && h < 0.5708, "{h}");
        // A pole at 0 sets no limit.
        assert_eq!(
            Integrator::Euler.stable_step_s(&[(0.0, 0.0)]),
            f64::INFINITY
        );
    }

    #[test]
    fn lagged_euler_first_step_leaves_the_dynamics_unchanged() {
        let s = run(Integrator::LaggedEuler, 0.0625, 0.0625);
        assert_eq!((s.v_mps, s.r_radps, s.psi_rad), (0.0, 0.0, 0.0));
        // ...while the kinematics moved with the current state and the current.
        assert!((s.x_m - (0.1 + 1.543) * 0.0625).abs() < 1e-15);
    }
}
