//! A fin servo (the rudder now; the stern planes with the vertical plane): the
//! fin's angle follows its command through a first-order lag with a rate
//! limit, within its deflection limit,
//!
//! ```text
//! delta_c <- clamp(delta_c, -limit, limit)
//! d delta / dt = clamp((delta_c - delta) / T, -R, R)
//! ```
//!
//! (T. I. Fossen's REMUS 100 model in his Python Vehicle Simulator,
//! `vehicles/remus100.py`, after his *Handbook of Marine Craft Hydrodynamics
//! and Motion Control*, 2nd ed., 2021: the lag with `T_delta = 0.1 s` and a
//! 15 degree deflection limit `deltaMax_r`; it has no rate limit).
//!
//! With the command held over a step of length `h`, the equation is solved
//! exactly: while `|delta_c - delta| > R T` the fin slews at `R`, then it
//! closes the rest as `exp(-t / T)`. [`Fin::step`] moves the fin to its angle
//! at the step's end and returns its mean angle over the step, which is what
//! the hull sees when the input is held over the step (the integral of the
//! fin's force over the step is right whatever the step).
//!
//! The rate limit's default, 30 degrees per second, is an assumption: no
//! published figure for REMUS 100's fin servos was found (Prestero 2001 and
//! Fossen give none). It is a slow electromechanical fin actuator's slew rate,
//! slower than the lag's own initial rate for a full-scale step (9 degrees
//! over 0.1 s is 90 degrees per second), so that it binds on large steps;
//! sweep it (`--vary vehicles.NAME.actuators.rate_limit_degps=...`) to see
//! what it does to a formation.

use serde::{Deserialize, Serialize};

use crate::angle::deg_to_rad;

/// The fin servo as a scenario gives it (`[vehicles.NAME.actuators]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FinParams {
    /// Time constant T of the lag, s (Fossen's remus100: 0.1). 0: no lag.
    pub time_constant_s: f64,
    /// Largest fin rate R, degrees per second (an assumption, see the module
    /// docs). Infinite (`inf`): no rate limit.
    pub rate_limit_degps: f64,
    /// Largest deflection, degrees. Absent: the vehicle's rudder limit (its
    /// autopilot's, or `follow.rudder_limit_deg`), or
    /// [`FinParams::DEFAULT_LIMIT_DEG`] when it has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deflection_limit_deg: Option<f64>,
}

impl FinParams {
    /// The deflection limit of a vehicle whose control law has none: Fossen's
    /// remus100 `deltaMax_r`, 15 degrees.
    pub const DEFAULT_LIMIT_DEG: f64 = 15.0;
}

impl Default for FinParams {
    fn default() -> Self {
        FinParams {
            time_constant_s: 0.1,
            rate_limit_degps: 30.0,
            deflection_limit_deg: None,
        }
    }
}

/// A fin servo and its angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fin {
    /// Time constant T, s.
    time_constant_s: f64,
    /// Rate limit R, rad/s.
    rate_radps: f64,
    /// Deflection limit, rad.
    limit_rad: f64,
    /// The step h, s.
    dt_s: f64,
    /// `exp(-h / T)`: the lag's decay over a whole step.
    decay: f64,
    /// `T (1 - exp(-h / T)) / h`: the mean of the decaying part over a step.
    mean_decay: f64,
    /// `R T`: the error below which the fin no longer slews (infinite with
    /// no rate limit).
    slew_rad: f64,
    /// The fin's angle now, rad.
    angle_rad: f64,
}

impl Fin {
    /// A fin at rest at 0 with these parameters, deflection limit `limit_rad`,
    /// stepped every `dt_s`.
    pub fn new(p: &FinParams, limit_rad: f64, dt_s: f64) -> Fin {
        let t = p.time_constant_s;
        let (decay, mean_decay) = if t > 0.0 {
            let d = (-dt_s / t).exp();
            (d, t * (1.0 - d) / dt_s)
        } else {
            (0.0, 0.0)
        };
        let rate_radps = deg_to_rad(p.rate_limit_degps);
        Fin {
            time_constant_s: t,
            rate_radps,
            slew_rad: if rate_radps.is_infinite() {
                f64::INFINITY
            } else {
                rate_radps * t
            },
            limit_rad,
            dt_s,
            decay,
            mean_decay,
            angle_rad: 0.0,
        }
    }

    /// The fin's angle now, rad.
    pub fn angle_rad(&self) -> f64 {
        self.angle_rad
    }

    /// The deflection limit, rad.
    pub fn limit_rad(&self) -> f64 {
        self.limit_rad
    }

    /// The rate limit, rad/s.
    pub fn rate_limit_radps(&self) -> f64 {
        self.rate_radps
    }

    /// Moves the fin over one step toward `command_rad` (limited to the
    /// deflection limit and held over the step); returns its mean angle over
    /// the step. The fin ends the step at [`Fin::angle_rad`].
    #[inline]
    pub fn step(&mut self, command_rad: f64) -> f64 {
        let c = command_rad.clamp(-self.limit_rad, self.limit_rad);
        let (h, t, r) = (self.dt_s, self.time_constant_s, self.rate_radps);
        let d0 = self.angle_rad;
        let e = c - d0;
        let slew = self.slew_rad;
        if e.abs() <= slew {
            // The lag alone: e(t) = e exp(-t / T).
            self.angle_rad = c - e * self.decay;
            return c - e * self.mean_decay;
        }
        // Slewing at R until |e| = R T, which takes t1.
        let s = e.signum();
        let t1 = (e.abs() - slew) / r;
        if t1 >= h {
            self.angle_rad = d0 + s * r * h;
            return d0 + s * r * h / 2.0;
        }
        // Slew for t1, then the lag for the rest of the step.
        let rest = h - t1;
        let (end, mean_rest) = if t > 0.0 {
            let d = (-rest / t).exp();
            (c - s * slew * d, c * rest - s * slew * t * (1.0 - d))
        } else {
            (c, c * rest)
        };
        self.angle_rad = end;
        ((d0 + s * r * t1 / 2.0) * t1 + mean_rest) / h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fin(t: f64, rate: f64, dt: f64) -> Fin {
        Fin::new(
            &FinParams {
                time_constant_s: t,
                rate_limit_degps: rate,
                deflection_limit_deg: None,
            },
            deg_to_rad(9.0),
            dt,
        )
    }

    #[test]
    fn a_small_step_is_the_lag_alone_at_any_step_length() {
        // 1 degree: below R T = 3 degrees, so no slewing.
        for dt in [0.0625, 0.01, 0.2] {
            let mut f = fin(0.1, 30.0, dt);
            let c = deg_to_rad(1.0);
            for k in 1..=20 {
                f.step(c);
                let t = k as f64 * dt;
                let want = c * (1.0 - (-t / 0.1).exp());
                assert!((f.angle_rad() - want).abs() < 1e-15, "{dt} {k}");
            }
        }
    }

    #[test]
    fn a_full_scale_step_slews_at_the_rate_limit_then_lags() {
        // By hand: a 9 degree step, R = 30 deg/s, T = 0.1 s. The fin slews
        // while the error exceeds R T = 3 degrees, reaching 6 degrees at
        // t1 = 6 / 30 = 0.2 s; then delta = 9 - 3 exp(-(t - 0.2) / 0.1).
        let want = |t: f64| {
            if t <= 0.2 {
                30.0 * t
            } else {
                9.0 - 3.0 * (-(t - 0.2) / 0.1).exp()
            }
        };
        for dt in [0.0625, 0.01, 0.05] {
            let mut f = fin(0.1, 30.0, dt);
            let mut last = 0.0;
            for k in 1..=60 {
                f.step(deg_to_rad(20.0)); // beyond the limit: the step is to 9
                let t = k as f64 * dt;
                let d = f.angle_rad().to_degrees();
                assert!((d - want(t)).abs() < 1e-12, "{dt} {t}: {d} {}", want(t));
                // Never faster than the rate limit, never past the limit.
                assert!((d - last) / dt <= 30.0 + 1e-9 && d <= 9.0 + 1e-12);
                last = d;
            }
        }
        // 95 % of the step (8.55 degrees) at t1 + T ln(3 / 0.45) = 0.390 s.
        let t95 = 0.2 + 0.1 * (3.0f64 / 0.45).ln();
        assert!((want(t95) - 8.55).abs() < 1e-12);
    }

    #[test]
    fn the_mean_over_a_step_is_the_integral_of_the_angle() {
        // Against a fine sub-division of the same step.
        let mut coarse = fin(0.1, 30.0, 0.25);
        let mut fine = fin(0.1, 30.0, 0.25 / 1000.0);
        let c = deg_to_rad(-9.0);
        let mean = coarse.step(c);
        let sum: f64 = (0..1000).map(|_| fine.step(c)).sum();
        assert!(
            (mean - sum / 1000.0).abs() < 1e-13,
            "{mean} {}",
            sum / 1000.0
        );
        assert!((coarse.angle_rad() - fine.angle_rad()).abs() < 1e-13);
    }

    #[test]
    fn the_command_is_limited_and_no_lag_no_rate_is_ideal() {
        let mut ideal = fin(0.0, f64::INFINITY, 0.0625);
        assert_eq!(ideal.step(1.0), deg_to_rad(9.0));
        assert_eq!(ideal.angle_rad(), deg_to_rad(9.0));
        // A pure rate limit: 30 deg/s moves 1.875 degrees in a step.
        let mut rate = fin(0.0, 30.0, 0.0625);
        rate.step(1.0);
        assert!((rate.angle_rad() - deg_to_rad(1.875)).abs() < 1e-15);
    }
}
