//! Integration schemes for one vehicle over one step, with the command held
//! (zero-order hold) over the step.
//!
//! The continuous model is, with `f` the steering model and the current (Uc, Vc):
//!
//! ```text
//! Xdot = Uc + U cos(psi) - v sin(psi),  Ydot = Vc + U sin(psi) + v cos(psi)
//! [vdot, rdot, psidot] = f(v, r, delta)
//! ```

use serde::{Deserialize, Serialize};

use crate::angle::cos_sin;
use crate::model::{Command, SteeringDerivative, SteeringModel, VehicleState, kinematics};
use crate::ocean::CurrentField;

/// How the state advances by one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// The appendix's scheme: the kinematics use the current state, but `[v, r, psi]`
    /// advance with the derivative computed in the *previous* step (zero in the
    /// first): `x(i+1) = x(i) + dt xdot(i)` where `xdot(i)` was evaluated at step
    /// i-1. A one-step lag in the dynamics that the published figures contain.
    #[default]
    LaggedEuler,
    /// Forward Euler on the whole state.
    Euler,
    /// Classical fourth-order Runge-Kutta on the whole state.
    Rk4,
}

/// Advances `s` by `dt`; `lag` is the lagged-Euler memory (ignored otherwise);
/// `trig` is (cos, sin) of `s.psi_rad`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn advance(
    scheme: Integrator,
    model: &SteeringModel,
    current: &CurrentField,
    t_s: f64,
    dt: f64,
    s: &mut VehicleState,
    trig: (f64, f64),
    cmd: Command,
    lag: &mut SteeringDerivative,
) {
    match scheme {
        Integrator::LaggedEuler => {
            let d = model.derivative(s.v_mps, s.r_radps, cmd.rudder_rad, cmd.speed_mps);
            let c = current.at(s.x_m, s.y_m, t_s);
            let (xd, yd) = kinematics(c, cmd.speed_mps, s.v_mps, trig.0, trig.1);
            s.x_m += xd * dt;
            s.y_m += yd * dt;
            s.v_mps += dt * lag.v_dot;
            s.r_radps += dt * lag.r_dot;
            s.psi_rad += dt * lag.psi_dot;
            *lag = d;
        }
        Integrator::Euler => {
            let k = rate(model, current, t_s, s, trig, cmd);
            apply(s, &k, dt);
        }
        Integrator::Rk4 => {
            let s0 = *s;
            let k1 = rate(model, current, t_s, &s0, trig, cmd);
            let mut s1 = s0;
            apply(&mut s1, &k1, dt / 2.0);
            let k2 = rate(
                model,
                current,
                t_s + dt / 2.0,
                &s1,
                cos_sin(s1.psi_rad),
                cmd,
            );
            let mut s2 = s0;
            apply(&mut s2, &k2, dt / 2.0);
            let k3 = rate(
                model,
                current,
                t_s + dt / 2.0,
                &s2,
                cos_sin(s2.psi_rad),
                cmd,
            );
            let mut s3 = s0;
            apply(&mut s3, &k3, dt);
            let k4 = rate(model, current, t_s + dt, &s3, cos_sin(s3.psi_rad), cmd);
            let mut k = [0.0; 5];
            for i in 0..5 {
                k[i] = (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
            }
            apply(s, &k, dt);
        }
    }
}

/// The full state derivative [Xdot, Ydot, psidot, vdot, rdot].
#[inline]
fn rate(
    model: &SteeringModel,
    current: &CurrentField,
    t_s: f64,
    s: &VehicleState,
    trig: (f64, f64),
    cmd: Command,
) -> [f64; 5] {
    let d = model.derivative(s.v_mps, s.r_radps, cmd.rudder_rad, cmd.speed_mps);
    let c = current.at(s.x_m, s.y_m, t_s);
    let (xd, yd) = kinematics(c, cmd.speed_mps, s.v_mps, trig.0, trig.1);
    [xd, yd, d.psi_dot, d.v_dot, d.r_dot]
}

#[inline]
fn apply(s: &mut VehicleState, k: &[f64; 5], h: f64) {
    s.x_m += h * k[0];
    s.y_m += h * k[1];
    s.psi_rad += h * k[2];
    s.v_mps += h * k[3];
    s.r_radps += h * k[4];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::SteeringParams;
    use crate::ocean::Current;

    fn run(scheme: Integrator, dt: f64, t_end: f64) -> VehicleState {
        let model = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let current = CurrentField::Uniform(Current {
            north: 0.1,
            east: -0.2,
        });
        let mut s = VehicleState::default();
        let mut lag = SteeringDerivative::default();
        let cmd = Command {
            rudder_rad: 0.1,
            speed_mps: 1.543,
        };
        let n = (t_end / dt).round() as usize;
        for i in 0..n {
            let trig = cos_sin(s.psi_rad);
            advance(
                scheme,
                &model,
                &current,
                i as f64 * dt,
                dt,
                &mut s,
                trig,
                cmd,
                &mut lag,
            );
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
    fn lagged_euler_first_step_leaves_the_dynamics_unchanged() {
        let s = run(Integrator::LaggedEuler, 0.0625, 0.0625);
        assert_eq!((s.v_mps, s.r_radps, s.psi_rad), (0.0, 0.0, 0.0));
        // ...while the kinematics moved with the current state and the current.
        assert!((s.x_m - (0.1 + 1.543) * 0.0625).abs() < 1e-15);
    }
}
