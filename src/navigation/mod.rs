//! Navigation: what a vehicle believes its own position to be, by dead
//! reckoning from a known fix (docs/modem.md).
//!
//! Each step the estimate moves by the step's true displacement over ground
//! `d` as a DVL and a heading reference measure it:
//!
//! ```text
//! d_est = (1 + s) R(b + h(t)) d + w,     e += d_est - d   (e = estimate - truth)
//! s ~ N(0, speed_scale_sd)                 drawn once per vehicle and run
//! b ~ N(0, heading_bias_sd)                drawn once per vehicle and run
//! h(t + dt) = h(t) + N(0, heading_walk^2 dt)           (a heading random walk)
//! w ~ N(0, position_walk^2 dt) on each axis            (a position random walk)
//! ```
//!
//! On a straight leg of length D the scale and bias give an error
//! `((1 + s) R(b) - I) d`, about `s D` along track and `b D` across it: a
//! drift of `sqrt(s^2 + b^2)` of the distance travelled, whose mean square
//! share is `speed_scale_sd^2 + heading_bias_sd^2` (a DVL-aided REMUS-class
//! vehicle drifts about 0.1 to 1 % of distance: Kinsey, Eustice and
//! Whitcomb, "A survey of underwater vehicle navigation", IFAC MCMC 2006).
//! The position walk adds a variance `position_walk^2 T` per axis after `T`;
//! the heading walk a cross-track variance `heading_walk^2 U^2 T^3 / 3` at
//! speed `U`. The heading the autopilot steers by is the true one: the bias
//! is the DVL's misalignment to the heading reference, which rotates only
//! the measured velocity.

use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::model::Pose;
use crate::sonar::noise::{Normals, sensor_rng};

/// The navigation errors of a scenario (`[navigation]`, for every vehicle,
/// or a vehicle's own `navigation` table). All zero: the vehicle knows where
/// it is.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavigationParams {
    /// One standard deviation of the heading bias drawn for each vehicle, degrees.
    pub heading_bias_sd_deg: f64,
    /// One standard deviation of the speed scale error drawn for each vehicle,
    /// a fraction (0.003 = 0.3 %).
    pub speed_scale_sd: f64,
    /// Heading random walk, degrees per square root of a second.
    pub heading_walk_deg_per_sqrt_s: f64,
    /// Position random walk on each axis, m per square root of a second.
    pub position_walk_m_per_sqrt_s: f64,
}

impl NavigationParams {
    /// Whether every error is zero (the vehicle navigates on the truth).
    pub fn is_exact(&self) -> bool {
        self.heading_bias_sd_deg == 0.0
            && self.speed_scale_sd == 0.0
            && self.heading_walk_deg_per_sqrt_s == 0.0
            && self.position_walk_m_per_sqrt_s == 0.0
    }

    /// The root-mean-square drift as a share of distance from the scale and
    /// bias: `sqrt(speed_scale_sd^2 + heading_bias_sd^2)` (bias in radians).
    pub fn drift_share(&self) -> f64 {
        self.speed_scale_sd
            .hypot(self.heading_bias_sd_deg.to_radians())
    }
}

/// One vehicle's dead reckoning.
#[derive(Debug, Clone)]
pub struct Navigation {
    /// `1 + s`.
    scale: f64,
    /// The heading bias `b`, rad.
    bias_rad: f64,
    /// The heading walk `h`, rad.
    walk_rad: f64,
    heading_walk: f64,
    position_walk: f64,
    rng: ChaCha8Rng,
    normals: &'static Normals,
    /// Estimate minus truth, north and east, m.
    error_m: (f64, f64),
}

impl Navigation {
    /// The navigation of vehicle `vehicle` with these errors, its draws from
    /// the run's `seed` (stream `2^33 + vehicle`, apart from its sensor's),
    /// starting on a known fix.
    pub fn new(p: &NavigationParams, seed: u64, vehicle: usize) -> Navigation {
        let normals = Normals::shared();
        let mut rng = sensor_rng(seed, (1usize << 33) + vehicle);
        let s = p.speed_scale_sd * normals.draw(&mut rng);
        let b = p.heading_bias_sd_deg.to_radians() * normals.draw(&mut rng);
        Navigation {
            scale: 1.0 + s,
            bias_rad: b,
            walk_rad: 0.0,
            heading_walk: p.heading_walk_deg_per_sqrt_s.to_radians(),
            position_walk: p.position_walk_m_per_sqrt_s,
            rng,
            normals,
            error_m: (0.0, 0.0),
        }
    }

    /// The speed scale error `s` drawn for this vehicle.
    pub fn speed_scale(&self) -> f64 {
        self.scale - 1.0
    }

    /// The heading bias `b` drawn for this vehicle, rad.
    pub fn heading_bias_rad(&self) -> f64 {
        self.bias_rad
    }

    /// The heading error now, `b + h`, rad.
    pub fn heading_error_rad(&self) -> f64 {
        self.bias_rad + self.walk_rad
    }

    /// Estimate minus truth, north and east, m.
    pub fn error_m(&self) -> (f64, f64) {
        self.error_m
    }

    /// Dead-reckons one step of `dt_s` from the true pose `from` to `to`.
    #[inline]
    pub fn advance(&mut self, from: &Pose, to: &Pose, dt_s: f64) {
        let (dx, dy) = (to.x_m - from.x_m, to.y_m - from.y_m);
        let (sin, cos) = (self.bias_rad + self.walk_rad).sin_cos();
        let k = self.scale;
        let mut ex = k * (cos * dx - sin * dy) - dx;
        let mut ey = k * (sin * dx + cos * dy) - dy;
        let root_dt = dt_s.sqrt();
        if self.position_walk > 0.0 {
            ex += self.position_walk * root_dt * self.normals.draw(&mut self.rng);
            ey += self.position_walk * root_dt * self.normals.draw(&mut self.rng);
        }
        if self.heading_walk > 0.0 {
            self.walk_rad += self.heading_walk * root_dt * self.normals.draw(&mut self.rng);
        }
        self.error_m.0 += ex;
        self.error_m.1 += ey;
    }

    /// What the vehicle believes of itself at the true pose `truth`: the
    /// position moved by the error, the heading and rates true.
    #[inline]
    pub fn believe(&self, truth: &Pose) -> Pose {
        Pose {
            x_m: truth.x_m + self.error_m.0,
            y_m: truth.y_m + self.error_m.1,
            ..*truth
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{State, VehicleState};

    fn at(x_m: f64, y_m: f64) -> Pose {
        VehicleState {
            x_m,
            y_m,
            ..Default::default()
        }
        .pose()
    }

    #[test]
    fn exact_navigation_follows_the_truth_to_the_bit() {
        let mut n = Navigation::new(&NavigationParams::default(), 3, 0);
        let (a, b) = (at(1.25, -3.5), at(2.75, -1.0));
        n.advance(&a, &b, 0.0625);
        assert_eq!(n.error_m(), (0.0, 0.0));
        assert_eq!(n.believe(&b), b);
    }

    #[test]
    fn a_bias_and_a_scale_drift_by_hand() {
        let mut n = Navigation::new(&NavigationParams::default(), 3, 0);
        // A 1 % scale and a 1 degree bias on 100 m north, in 1 m steps:
        // error = (1.01 cos 1deg - 1, 1.01 sin 1deg) x 100 m.
        n.scale = 1.01;
        n.bias_rad = 1f64.to_radians();
        for i in 0..100 {
            n.advance(&at(i as f64, 0.0), &at(i as f64 + 1.0, 0.0), 1.0);
        }
        let (ex, ey) = n.error_m();
        let (s, c) = 1f64.to_radians().sin_cos();
        assert!((ex - (1.01 * c - 1.0) * 100.0).abs() < 1e-9);
        assert!((ey - 1.01 * s * 100.0).abs() < 1e-9);
        let p = n.believe(&at(100.0, 0.0));
        assert_eq!((p.x_m, p.psi_rad), (100.0 + ex, 0.0));
    }

    #[test]
    fn vehicles_and_seeds_draw_their_own_errors() {
        let p = NavigationParams {
            heading_bias_sd_deg: 0.5,
            speed_scale_sd: 0.003,
            ..Default::default()
        };
        let b = |seed, v| Navigation::new(&p, seed, v).heading_bias_rad();
        assert_eq!(b(1, 0), b(1, 0));
        assert_ne!(b(1, 0), b(1, 1));
        assert_ne!(b(1, 0), b(2, 0));
        assert!((p.drift_share() - 0.003f64.hypot(0.5f64.to_radians())).abs() < 1e-15);
    }
}
