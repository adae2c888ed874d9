//! The REMUS horizontal-plane steering model (thesis Ch. II, Eqs. 25-29, as coded
//! in Appendix A):
//!
//! ```text
//! MM xdot = AA x + BB delta,   x = [v, r, psi]
//! MM = [m - Yvdot, -Yrdot, 0; -Nvdot, Iz - Nrdot, 0; 0, 0, 1]
//! AA = [Yv, Yr - m V, 0; Nv, Nr, 0; 0, 1, 0],   BB = [Yd; Nd; 0]
//! A = inv(MM) AA,   B = inv(MM) BB
//! ```

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::remus::{MassMatrix, SpeedDependence, SteeringParams};

/// Sway and yaw accelerations (and psi rate) from one evaluation of the model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SteeringDerivative {
    /// dv/dt, m/s^2.
    pub v_dot: f64,
    /// dr/dt, rad/s^2.
    pub r_dot: f64,
    /// dpsi/dt = r, rad/s.
    pub psi_dot: f64,
}

/// A linear steering model, built once from [`SteeringParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringModel {
    /// The parameters it was built from.
    pub params: SteeringParams,
    /// A = inv(MM) AA at the linearisation speed, state [v, r, psi].
    pub a: Matrix3<f64>,
    /// B = inv(MM) BB at the linearisation speed.
    pub b: Vector3<f64>,
    /// inv(MM) [Yv, Yr; Nv, Nr] (hydrodynamic part, scales with U/V).
    a_hydro: Matrix2<f64>,
    /// inv(MM) [-m; 0] (Coriolis part of the r column, scales with U).
    a_coriolis: Vector2<f64>,
    /// What the vehicle can do.
    pub envelope: Envelope,
}

/// The largest sway and yaw rate a vehicle of this model can reach: twice the
/// steady turn the model gives for a 90 degree rudder (a fin across the flow,
/// which no rudder exceeds), at the linearisation speed V, or for a
/// speed-scaled model at up to [`Envelope::TOP_SPEED_MPS`] (where the steady
/// turn is that at V times U/V). A stable sway-yaw model with real poles does
/// not overshoot its steady state; twice leaves room for complex ones.
/// An open-loop unstable model has no steady turn to bound it (Prestero's
/// horizontal set): then [`Envelope::UNSTABLE`], what no vehicle of this
/// class does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Largest |v|, m/s.
    pub v_max_mps: f64,
    /// Largest |r|, rad/s.
    pub r_max_radps: f64,
    /// Where the bounds come from, for the divergence report.
    pub why: &'static str,
}

impl Envelope {
    /// The top speed a speed-scaled model's envelope allows for, m/s (REMUS
    /// 100 tops out near 2.6 m/s).
    pub const TOP_SPEED_MPS: f64 = 5.0;

    /// The bounds of a model with no steady turn: a full turn a second (a
    /// turning radius of a quarter of a metre at 1.5 m/s, a sixth of a REMUS
    /// 100's length) and a sway as fast as the top speed. A closed loop that
    /// holds such a model never comes near them; one that has lost it passes
    /// them within a few seconds (without them, Prestero's set with a
    /// saturated autopilot spun up to 1e4 rad/s and "reached" its waypoints).
    pub const UNSTABLE: Envelope = Envelope {
        v_max_mps: Self::TOP_SPEED_MPS,
        r_max_radps: 2.0 * std::f64::consts::PI,
        why: "a full turn a second or a sway at the top speed (an open-loop unstable model has no steady turn)",
    };

    fn of(model: &SteeringModel) -> Envelope {
        let unstable = Self::UNSTABLE;
        let stable = model.open_loop_poles().iter().all(|&(re, _)| re < 0.0);
        let Some(turn) = model
            .steady_turn(std::f64::consts::FRAC_PI_2)
            .filter(|_| stable)
        else {
            return unstable;
        };
        let speed = match model.params.speed_dependence {
            SpeedDependence::Fixed => 1.0,
            SpeedDependence::Scaled => (Self::TOP_SPEED_MPS / model.params.speed_mps).max(1.0),
        };
        Envelope {
            v_max_mps: 2.0 * turn.v_mps.abs() * speed,
            r_max_radps: 2.0 * turn.r_radps.abs() * speed,
            why: "twice the steady turn of a 90 degree rudder",
        }
    }
}

impl SteeringModel {
    /// Builds A and B from the parameters exactly as the appendix does.
    ///
    /// Fails only if the mass matrix is singular.
    pub fn new(params: SteeringParams) -> Result<Self, String> {
        let p = &params;
        let m = p.mass_kg();
        let v = p.speed_mps;
        let (c_vr, c_rv) = match p.mass_matrix {
            MassMatrix::Coupled => (-p.y_rdot, -p.n_vdot),
            MassMatrix::Diagonal => (0.0, 0.0),
        };
        let mm = Matrix3::new(
            m - p.y_vdot,
            c_vr,
            0.0,
            c_rv,
            p.inertia_z_kgm2 - p.n_rdot,
            0.0,
            0.0,
            0.0,
            1.0,
        );
        let aa = Matrix3::new(p.y_v, p.y_r - m * v, 0.0, p.n_v, p.n_r, 0.0, 0.0, 1.0, 0.0);
        let y_d = p.y_delta / p.delta_divisor;
        let n_d = p.n_delta / p.delta_divisor;
        let bb = Vector3::new(y_d, n_d, 0.0);
        let mm_inv = mm
            .try_inverse()
            .ok_or_else(|| "the mass matrix MM is singular".to_string())?;
        let a = mm_inv * aa;
        let b = mm_inv * bb;
        let mm2_inv: Matrix2<f64> = mm_inv.fixed_view::<2, 2>(0, 0).into_owned();
        let a_hydro = mm2_inv * Matrix2::new(p.y_v, p.y_r, p.n_v, p.n_r);
        let a_coriolis = mm2_inv * Vector2::new(-m, 0.0);
        let mut model = SteeringModel {
            params,
            a,
            b,
            a_hydro,
            a_coriolis,
            envelope: Envelope::UNSTABLE,
        };
        model.envelope = Envelope::of(&model);
        Ok(model)
    }

    /// The sway-yaw derivative at sway `v`, yaw rate `r`, rudder `delta` and
    /// forward speed `speed_mps` (used only with [`SpeedDependence::Scaled`]).
    ///
    /// Fixed: `vdot = A11 v + A12 r + B1 delta`, `rdot = A21 v + A22 r + B2 delta`,
    /// evaluated in the appendix's order. Scaled, with q = U/V:
    /// `A(U) = q inv(MM)[Yv Yr; Nv Nr] + U inv(MM)[0 -m; 0 0]`, `B(U) = q^2 B`.
    #[inline]
    pub fn sway_yaw(&self, v: f64, r: f64, delta: f64, speed_mps: f64) -> SteeringDerivative {
        match self.params.speed_dependence {
            SpeedDependence::Fixed => SteeringDerivative {
                v_dot: self.a[(0, 0)] * v + self.a[(0, 1)] * r + self.b[0] * delta,
                r_dot: self.a[(1, 0)] * v + self.a[(1, 1)] * r + self.b[1] * delta,
                psi_dot: r,
            },
            SpeedDependence::Scaled => {
                let q = speed_mps / self.params.speed_mps;
                let ah = &self.a_hydro;
                let ac = &self.a_coriolis;
                SteeringDerivative {
                    v_dot: q * ah[(0, 0)] * v
                        + (q * ah[(0, 1)] + speed_mps * ac[0]) * r
                        + q * q * self.b[0] * delta,
                    r_dot: q * ah[(1, 0)] * v
                        + (q * ah[(1, 1)] + speed_mps * ac[1]) * r
                        + q * q * self.b[1] * delta,
                    psi_dot: r,
                }
            }
        }
    }

    /// The 2x2 sway-yaw block of A.
    pub fn a2(&self) -> Matrix2<f64> {
        self.a.fixed_view::<2, 2>(0, 0).into_owned()
    }

    /// Open-loop sway/yaw poles (eigenvalues of the 2x2 block), rad/s.
    ///
    /// Returned as (re, im) pairs, largest real part first.
    pub fn open_loop_poles(&self) -> [(f64, f64); 2] {
        let m = self.a2();
        let tr = m.trace();
        let det = m.determinant();
        let disc = tr * tr / 4.0 - det;
        if disc >= 0.0 {
            let s = disc.sqrt();
            [(tr / 2.0 + s, 0.0), (tr / 2.0 - s, 0.0)]
        } else {
            let s = (-disc).sqrt();
            [(tr / 2.0, s), (tr / 2.0, -s)]
        }
    }

    /// Steady turn at constant rudder `delta` (rad): sway velocity, yaw rate,
    /// turning radius U/r and drift angle atan2(v, U), from `0 = A2 x + B2 delta`.
    pub fn steady_turn(&self, delta: f64) -> Option<SteadyTurn> {
        let a2 = self.a2();
        let b2 = Vector2::new(self.b[0], self.b[1]);
        let x = -a2.try_inverse()? * b2 * delta;
        let u = self.params.speed_mps;
        Some(SteadyTurn {
            rudder_rad: delta,
            v_mps: x[0],
            r_radps: x[1],
            radius_m: u / x[1].abs(),
            drift_rad: x[0].atan2(u),
        })
    }
}

/// A steady turn's figures (see [`SteeringModel::steady_turn`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SteadyTurn {
    /// Rudder angle held, rad.
    pub rudder_rad: f64,
    /// Steady sway velocity, m/s.
    pub v_mps: f64,
    /// Steady yaw rate, rad/s.
    pub r_radps: f64,
    /// Turning radius at the linearisation speed, m.
    pub radius_m: f64,
    /// Drift (sideslip) angle, rad.
    pub drift_rad: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Figures computed independently of this code (thesis-notes, Table 2 model).
    #[test]
    fn remus_matrices_match_the_independent_figures() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() < tol;
        assert!(close(m.a[(0, 0)], -1.03210, 5e-6), "{}", m.a[(0, 0)]);
        assert!(close(m.a[(0, 1)], -0.70837, 5e-6), "{}", m.a[(0, 1)]);
        assert!(close(m.a[(1, 0)], -0.77575, 5e-6), "{}", m.a[(1, 0)]);
        assert!(close(m.a[(1, 1)], -0.98885, 5e-6), "{}", m.a[(1, 1)]);
        assert!(close(m.b[0], 0.185661, 5e-7));
        assert!(close(m.b[1], -1.143744, 5e-7));
        assert_eq!(m.b[2], 0.0);
        assert_eq!(
            m.a.row(2).iter().copied().collect::<Vec<_>>(),
            vec![0.0, 1.0, 0.0]
        );
        let p = m.open_loop_poles();
        assert!(close(p[0].0, -0.26887, 5e-6) && p[0].1 == 0.0);
        assert!(close(p[1].0, -1.75209, 5e-6) && p[1].1 == 0.0);
    }

    #[test]
    fn scaled_model_equals_fixed_at_the_linearisation_speed() {
        let fixed = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let scaled = SteeringModel::new(SteeringParams {
            speed_dependence: SpeedDependence::Scaled,
            ..SteeringParams::REMUS100
        })
        .unwrap();
        let (v, r, d) = (0.13, -0.07, 0.11);
        let a = fixed.sway_yaw(v, r, d, 1.543);
        let b = scaled.sway_yaw(v, r, d, 1.543);
        assert!((a.v_dot - b.v_dot).abs() < 1e-14);
        assert!((a.r_dot - b.r_dot).abs() < 1e-14);
        // At twice the speed the rudder is four times as effective.
        let c = scaled.sway_yaw(0.0, 0.0, d, 2.0 * 1.543);
        let f = fixed.sway_yaw(0.0, 0.0, d, 1.543);
        assert!((c.r_dot - 4.0 * f.r_dot).abs() < 1e-13);
    }

    #[test]
    fn steady_turn_is_an_equilibrium() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let t = m.steady_turn(0.1).unwrap();
        let d = m.sway_yaw(t.v_mps, t.r_radps, 0.1, 1.543);
        assert!(d.v_dot.abs() < 1e-14 && d.r_dot.abs() < 1e-14);
        // Positive rudder gives a negative yaw rate for REMUS (B2 < 0).
        assert!(t.r_radps < 0.0);
    }

    #[test]
    fn diagonal_mass_matrix_drops_the_coupling() {
        let m = SteeringModel::new(SteeringParams {
            mass_matrix: MassMatrix::Diagonal,
            ..SteeringParams::REMUS100
        })
        .unwrap();
        let p = SteeringParams::REMUS100;
        let expect = p.y_v / (p.mass_kg() - p.y_vdot);
        assert!((m.a[(0, 0)] - expect).abs() < 1e-14);
    }
}
