//! Sliding-mode depth control (Healey and Lienard 1993, the diving law), designed
//! at start-up the thesis's way: pole placement on the vertical plane's
//! `[w, q, theta, z]` with one pole at 0 (the depth's integrator), then the
//! sliding surface S, the left null vector of `Ac = A - B k`:
//!
//! ```text
//! x~ = [w, q, theta, z - z_com]     (z - z_com clipped to +/- e_max)
//! sigma = S . x~
//! delta_s = -k x~ - eta tanh(sigma / phi),   |delta_s| <= delta_max
//! ```
//!
//! With `S . B > 0` the surface attracts (`sigma' = -eta (S . B) tanh(sigma/phi)`
//! off it, since `S' Ac = 0`); on it the motion has the placed poles other than
//! 0. Inside the boundary layer the law is linear and the closed loop has the
//! placed poles and `-(eta / phi) S . B`. The depth error is clipped at
//! `e_max = theta_max |S_theta / S_z|`, so that on the surface, far from the
//! commanded depth, the vehicle dives at about the pitch limit rather than
//! standing on its nose.

use nalgebra::{Matrix4, RowVector4, Vector4};
use serde::{Deserialize, Serialize};

use super::pole_placement::{ControlDesignError, ackermann};
use super::sliding::{SurfaceSign, sliding_surface};
use crate::angle::deg_to_rad;

/// The depth autopilot's design parameters, as a scenario gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DepthParams {
    /// Closed-loop poles for [w, q, theta, z], rad/s; one must be 0.
    pub poles: [f64; 4],
    /// Switching gain eta, rad.
    pub eta: f64,
    /// Boundary-layer thickness phi.
    pub phi: f64,
    /// Stern-plane limit, degrees (REMUS-class fins: 15).
    pub stern_limit_deg: f64,
    /// Pitch the dive is held near far from the commanded depth, degrees.
    pub pitch_limit_deg: f64,
}

impl Default for DepthParams {
    fn default() -> Self {
        DepthParams {
            poles: [-0.5, -0.6, -0.7, 0.0],
            eta: 0.5,
            phi: 0.1,
            stern_limit_deg: 15.0,
            pitch_limit_deg: 20.0,
        }
    }
}

/// A designed sliding-mode depth controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingModeDepth {
    /// Pole-placement gain k for [w, q, theta, z] (its z term is 0).
    pub k: RowVector4<f64>,
    /// Sliding surface S (unit, S . B > 0).
    pub s: Vector4<f64>,
    /// Switching gain.
    pub eta: f64,
    /// 1 / phi.
    inv_phi: f64,
    /// Stern-plane limit, rad.
    pub stern_limit_rad: f64,
    /// The depth error's clip e_max, m.
    pub depth_error_limit_m: f64,
}

impl SlidingModeDepth {
    /// Designs k and S from the vertical plane's A, B.
    pub fn design(
        a: &Matrix4<f64>,
        b: &Vector4<f64>,
        p: &DepthParams,
    ) -> Result<Self, ControlDesignError> {
        let k = ackermann(a, b, p.poles)?;
        let s = sliding_surface(a, b, &k, SurfaceSign::Positive)?;
        let e_max = if s[3] == 0.0 {
            f64::INFINITY
        } else {
            deg_to_rad(p.pitch_limit_deg) * (s[2] / s[3]).abs()
        };
        Ok(SlidingModeDepth {
            k,
            s,
            eta: p.eta,
            inv_phi: 1.0 / p.phi,
            stern_limit_rad: deg_to_rad(p.stern_limit_deg),
            depth_error_limit_m: e_max,
        })
    }

    /// The stern plane for heave `w`, pitch rate `q`, pitch `theta`, depth
    /// `z_m` and commanded depth `z_com_m`.
    #[inline]
    pub fn stern(&self, w: f64, q: f64, theta: f64, z_m: f64, z_com_m: f64) -> f64 {
        let e = (z_m - z_com_m).clamp(-self.depth_error_limit_m, self.depth_error_limit_m);
        let x = Vector4::new(w, q, theta, e);
        let sigma = self.s.dot(&x);
        let d = -(self.k * x)[0] - self.eta * super::tanh::tanh(sigma * self.inv_phi);
        d.clamp(-self.stern_limit_rad, self.stern_limit_rad)
    }

    /// The closed loop inside the boundary layer, `A - B (k + (eta/phi) S')`.
    pub fn linear_closed_loop(&self, a: &Matrix4<f64>, b: &Vector4<f64>) -> Matrix4<f64> {
        a - b * (self.k + self.s.transpose() * (self.eta * self.inv_phi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{VerticalModel, VerticalParams};

    #[test]
    fn the_placed_poles_and_the_switching_pole_are_the_linear_closed_loop() {
        for params in [VerticalParams::PRESTERO, VerticalParams::thesis_mirrored()] {
            let m = VerticalModel::new(params).unwrap();
            let p = DepthParams::default();
            let c = SlidingModeDepth::design(&m.a, &m.b, &p).unwrap();
            assert!(c.k[3].abs() < 1e-9, "{}", c.k);
            let ac = m.a - m.b * c.k;
            assert!((c.s.transpose() * ac).norm() < 1e-10);
            assert!(c.s.dot(&m.b) > 0.0);
            let mut eig: Vec<f64> = c
                .linear_closed_loop(&m.a, &m.b)
                .complex_eigenvalues()
                .iter()
                .map(|z| {
                    assert!(z.im.abs() < 1e-9);
                    z.re
                })
                .collect();
            eig.sort_by(|a, b| b.total_cmp(a));
            let switching = -(p.eta / p.phi) * c.s.dot(&m.b);
            let mut want = vec![-0.5, -0.6, -0.7, switching];
            want.sort_by(|a, b| b.total_cmp(a));
            for (e, w) in eig.iter().zip(&want) {
                assert!((e - w).abs() < 1e-7, "{eig:?} vs {want:?}");
            }
        }
    }

    /// Gains against the hand design (numpy, the same formula written
    /// separately): Prestero's set, poles [-0.5, -0.6, -0.7, 0].
    #[test]
    fn prestero_gains_match_the_hand_design() {
        let m = VerticalModel::new(VerticalParams::PRESTERO).unwrap();
        let c = SlidingModeDepth::design(&m.a, &m.b, &DepthParams::default()).unwrap();
        let want_k = [-3.9554, 0.4120, 0.4518];
        let want_s = [0.6757, -0.6328, -0.3753, 0.0457];
        for (i, k) in want_k.iter().enumerate() {
            assert!((c.k[i] - k).abs() < 5e-5, "{}", c.k);
        }
        for (i, s) in want_s.iter().enumerate() {
            assert!((c.s[i] - s).abs() < 5e-5, "{}", c.s);
        }
    }

    #[test]
    fn the_planes_saturate_and_dive_towards_a_deeper_command() {
        let m = VerticalModel::new(VerticalParams::PRESTERO).unwrap();
        let c = SlidingModeDepth::design(&m.a, &m.b, &DepthParams::default()).unwrap();
        // 30 m above the commanded depth: full plane, the sign that dives (Mds < 0: a
        // positive plane pitches the nose down).
        assert_eq!(c.stern(0.0, 0.0, 0.0, 0.0, 30.0), c.stern_limit_rad);
        assert_eq!(c.stern(0.0, 0.0, 0.0, 60.0, 30.0), -c.stern_limit_rad);
    }
}
