//! Surge: forward speed through the water as a state, driven by the
//! propeller's thrust against drag and added mass (T. Prestero, "Verification
//! of a six-degree of freedom simulation model for the REMUS autonomous
//! underwater vehicle", MIT/WHOI, 2001, his surge equation reduced to
//! straight-line motion):
//!
//! ```text
//! (m - X_udot) du/dt = X_u|u| u |u| + T
//! m = 30.48 kg (W / g of the steering model),  X_udot = -0.93 kg,  X_u|u| = -1.62 kg/m
//! ```
//!
//! Near a speed u0 the drag's slope gives the time constant
//! `tau = (m - X_udot) / (2 |X_u|u|| u0)`: 6.46 s at 1.5 m/s. At the thesis's
//! 1.543 m/s the drag is 3.86 N, Prestero's propeller thrust `X_prop`.
//!
//! Surge is decoupled from sway and yaw: Prestero's cross terms
//! `X_vr v r` and `X_rr r^2` (and the rigid body's `m v r`) are left out, as
//! the steering model is linearised about straight-line motion at constant
//! speed; the speed a vehicle loses in a tight turn is not modelled.
//!
//! The speed controller turns a commanded speed `u_c` into thrust: the steady
//! drag at `u_c` fed forward plus proportional feedback, within the thrust
//! limits,
//!
//! ```text
//! T = clamp(-X_u|u| u_c |u_c| + k_u (u_c - u), T_min, T_max)
//! ```
//!
//! whose small-signal closed loop has the time constant
//! `(m - X_udot) / (k_u + 2 |X_u|u|| u)` (1.26 s at 1.543 m/s with the default
//! `k_u` = 20 N s/m). The default largest thrust, 10 N, is about the drag at
//! REMUS 100's top speed of 2.5 m/s (Fossen's remus100: 2.5 m/s at 1525 rpm),
//! which it then tops out near; the smallest, -10 N, lets the propeller
//! reverse to brake (Fossen's remus100 models reverse thrust; the magnitude
//! is an assumption). Without braking (`min_thrust_n = 0`) a vehicle slows by
//! drag alone, at 0.12 m/s^2 from 1.5 m/s, too slowly for the inner vehicles
//! of a formation's turn.
//!
//! [`Propelled`](super::Propelled) runs a vehicle's body model with surge
//! as a second state.

use serde::{Deserialize, Serialize};

/// Propulsion as a scenario gives it (`[vehicles.NAME.propulsion]`): surge
/// coefficients, thrust limits and the speed controller's gain. The mass is
/// the steering model's, W / g.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PropulsionParams {
    /// Added mass in surge X_udot, kg (Prestero: -0.93).
    pub x_udot_kg: f64,
    /// Quadratic surge drag X_u|u|, kg/m (Prestero: -1.62).
    pub x_uu_kg_per_m: f64,
    /// Largest thrust, N (10: about the drag at 2.5 m/s).
    pub max_thrust_n: f64,
    /// Smallest thrust, N (-10: the propeller reverses to brake with the
    /// largest thrust's magnitude; 0: no braking).
    pub min_thrust_n: f64,
    /// Speed controller's proportional gain k_u, N per m/s (20).
    pub speed_gain_n_per_mps: f64,
}

impl Default for PropulsionParams {
    fn default() -> Self {
        PropulsionParams {
            x_udot_kg: -0.93,
            x_uu_kg_per_m: -1.62,
            max_thrust_n: 10.0,
            min_thrust_n: -10.0,
            speed_gain_n_per_mps: 20.0,
        }
    }
}

/// A vehicle's surge model and speed controller, built from
/// [`PropulsionParams`] and the vehicle's mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surge {
    /// m - X_udot, kg.
    inertia_kg: f64,
    /// 1 / (m - X_udot), 1/kg.
    inv_inertia: f64,
    /// X_u|u|, kg/m.
    x_uu: f64,
    /// Thrust limits (min, max), N.
    thrust_n: (f64, f64),
    /// k_u, N s/m.
    gain: f64,
}

impl Surge {
    /// The surge model of a vehicle of mass `mass_kg`.
    pub fn new(p: &PropulsionParams, mass_kg: f64) -> Surge {
        let inertia_kg = mass_kg - p.x_udot_kg;
        Surge {
            inertia_kg,
            inv_inertia: 1.0 / inertia_kg,
            x_uu: p.x_uu_kg_per_m,
            thrust_n: (p.min_thrust_n, p.max_thrust_n),
            gain: p.speed_gain_n_per_mps,
        }
    }

    /// m - X_udot, kg: the mass the thrust accelerates.
    pub fn inertia_kg(&self) -> f64 {
        self.inertia_kg
    }

    /// The drag at speed `u_mps`, N (positive against the motion):
    /// `-X_u|u| u |u|`.
    #[inline]
    pub fn drag_n(&self, u_mps: f64) -> f64 {
        -self.x_uu * u_mps * u_mps.abs()
    }

    /// du/dt under thrust `thrust_n` at speed `u_mps`, m/s^2.
    #[inline]
    pub fn accel(&self, thrust_n: f64, u_mps: f64) -> f64 {
        (thrust_n - self.drag_n(u_mps)) * self.inv_inertia
    }

    /// The speed controller's thrust for commanded speed `command_mps` at
    /// speed `u_mps`, N.
    #[inline]
    pub fn thrust(&self, command_mps: f64, u_mps: f64) -> f64 {
        (self.drag_n(command_mps) + self.gain * (command_mps - u_mps))
            .clamp(self.thrust_n.0, self.thrust_n.1)
    }

    /// The thrust limits (min, max), N.
    pub fn thrust_limits_n(&self) -> (f64, f64) {
        self.thrust_n
    }

    /// The open-loop time constant near `u_mps`, s:
    /// `(m - X_udot) / (2 |X_u|u|| u)` (infinite at rest or with no drag).
    pub fn time_constant_s(&self, u_mps: f64) -> f64 {
        self.inertia_kg / (2.0 * self.x_uu.abs() * u_mps.abs())
    }

    /// The speed at which the largest thrust balances the drag, m/s.
    pub fn top_speed_mps(&self) -> f64 {
        (self.thrust_n.1.max(0.0) / -self.x_uu).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prestero_s_drag_balances_his_thrust_at_the_thesis_speed() {
        let s = Surge::new(&PropulsionParams::default(), 299.0 / 9.81);
        // X_prop = 3.86 N (Prestero 2001) at 1.543 m/s.
        assert!((s.drag_n(1.543) - 3.857).abs() < 1e-3);
        // (30.48 + 0.93) / (2 * 1.62 * 1.5) = 6.463 s.
        assert!((s.time_constant_s(1.5) - 6.4628).abs() < 1e-3);
        // The controller asks for the drag at the commanded speed when there.
        assert!((s.thrust(1.543, 1.543) - s.drag_n(1.543)).abs() < 1e-15);
        assert_eq!(s.thrust(5.0, 0.0), 10.0);
        assert_eq!(s.thrust(0.0, 2.0), -10.0);
        assert!((s.top_speed_mps() - (10.0f64 / 1.62).sqrt()).abs() < 1e-15);
    }
}
