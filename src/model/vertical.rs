//! The REMUS 100 vertical plane (heave, pitch rate, pitch, depth), decoupled
//! from the horizontal plane as in NPS practice (Healey and Lienard, "Multivariable
//! sliding mode control for autonomous diving and steering of unmanned underwater
//! vehicles", IEEE J. Oceanic Eng. 18(3), 1993), linearised at the speed U and
//! built from physical coefficients the way the steering model is:
//!
//! ```text
//! MM xdot = AA x + BB delta_s,   x = [w, q, theta, z]
//! MM = [m - Zwdot, -Zqdot, 0, 0; -Mwdot, Iyy - Mqdot, 0, 0; 0, 0, 1, 0; 0, 0, 0, 1]
//! AA = [Zw, Zq + m U, 0, 0; Mw, Mq, -zG W, 0; 0, 1, 0, 0; 1, 0, -U, 0]
//! BB = [Zds; Mds; 0; 0]
//! ```
//!
//! Axes: x forward, z down; w positive down, pitch theta positive nose up, q
//! its rate. The heave equation is `m (wdot - U q) = Z` (Fossen 2011, Eq. 7.36
//! linearised), the pitch equation carries the hydrostatic restoring moment
//! `M_theta = -zG W` (centre of gravity zG below the centre of buoyancy, a
//! neutrally buoyant hull). A positive stern plane lifts the tail
//! (`Zds < 0`) and pitches the nose down (`Mds < 0`): the vehicle dives.
//!
//! The vehicle itself ([`crate::model::SteeringDepth`]) uses the restoring moment
//! `-zG W sin(theta)` and the depth kinematics `zdot = -U sin(theta) + w cos(theta)`;
//! this module's A and B are their linearisation at theta = 0.

use nalgebra::{Complex, Matrix2, Matrix3, Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::remus::{SteeringParams, THESIS_SPEED_MPS};

/// A vehicle's vertical-plane parameters, SI units, dimensional coefficients
/// at the speed `speed_mps`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VerticalParams {
    /// Weight W, N (299, the thesis's; buoyancy B = W).
    pub weight_n: f64,
    /// Gravity g, m/s^2 (9.81); mass m = W/g (30.48 kg).
    pub gravity_mps2: f64,
    /// Pitch moment of inertia Iyy, kg m^2 (Prestero: 3.45).
    pub inertia_y_kgm2: f64,
    /// Centre of gravity below the centre of buoyancy zG, m (Prestero: 0.0196).
    pub zg_m: f64,
    /// Speed U the coefficients are linearised at, m/s (1.543).
    pub speed_mps: f64,
    /// Added mass Z_wdot, kg (Prestero: -35.5).
    pub z_wdot: f64,
    /// Added mass Z_qdot, kg m (Prestero: -1.93).
    pub z_qdot: f64,
    /// Added inertia M_wdot, kg m (Prestero: -1.93).
    pub m_wdot: f64,
    /// Added inertia M_qdot, kg m^2 (Prestero: -4.88).
    pub m_qdot: f64,
    /// Heave damping Z_w, kg/s (Prestero: Z_uw U = -28.6 U).
    pub z_w: f64,
    /// Heave-pitch coupling Z_q, kg m/s (Prestero: Z_uq U = -5.22 U).
    pub z_q: f64,
    /// Pitch-heave coupling M_w, kg m/s (Prestero: M_uw U = 24.0 U; body and
    /// fin lift and the Munk moment).
    pub m_w: f64,
    /// Pitch damping M_q, kg m^2/s (Prestero: M_uq U = -2.0 U).
    pub m_q: f64,
    /// Stern-plane heave force Z_ds, N/rad (Prestero: Z_uuds U^2 = -9.64 U^2).
    pub z_ds: f64,
    /// Stern-plane pitch moment M_ds, N m/rad (Prestero: M_uuds U^2 = -6.15 U^2).
    pub m_ds: f64,
}

impl VerticalParams {
    /// Prestero's REMUS 100 (T. Prestero, *Verification of a six-degree of
    /// freedom simulation model for the REMUS autonomous underwater vehicle*,
    /// MS thesis, MIT/WHOI, 2001, Tables 4.x and Appendix), the speed-dependent
    /// coefficients linearised at U = 1.543 m/s: `Z_w = Z_uw U`, `Z_q = Z_uq U`,
    /// `M_w = M_uw U`, `M_q = M_uq U`, `Z_ds = Z_uuds U^2`, `M_ds = M_uuds U^2`
    /// (the same values and signs as public code built on that thesis, e.g.
    /// the `REMUS.m` of Ariza Ramirez's path-following study, whose heave
    /// force carries `(Zuq + m) u q` and pitch moment `-zg W sin(theta)`).
    pub const PRESTERO: VerticalParams = VerticalParams::prestero_at(THESIS_SPEED_MPS);

    /// Prestero's coefficients linearised at `u` m/s.
    pub const fn prestero_at(u: f64) -> VerticalParams {
        VerticalParams {
            weight_n: 2.99e2,
            gravity_mps2: 9.81,
            inertia_y_kgm2: 3.45,
            zg_m: 1.96e-2,
            speed_mps: u,
            z_wdot: -3.55e1,
            z_qdot: -1.93,
            m_wdot: -1.93,
            m_qdot: -4.88,
            z_w: -2.86e1 * u,
            z_q: -5.22 * u,
            m_w: 2.40e1 * u,
            m_q: -2.0 * u,
            z_ds: -9.64 * u * u,
            m_ds: -6.15 * u * u,
        }
    }

    /// The thesis's horizontal coefficients mirrored into the vertical plane by
    /// the hull's symmetry about its axis. Rolling the body 90 degrees about x
    /// takes y to z and z to -y, so `w = v`, `q = -r`, `Z = Y`, `M = -N`; and
    /// the stern plane that lifts the tail is the rudder that pushes it to
    /// port, `delta_s = -delta_r`. Hence
    /// `Z_wdot = Y_vdot`, `Z_qdot = -Y_rdot`, `M_wdot = -N_vdot`, `M_qdot = N_rdot`,
    /// `Z_w = Y_v`, `Z_q = -Y_r`, `M_w = -N_v`, `M_q = N_r`,
    /// `Z_ds = -Y_delta / div`, `M_ds = N_delta / div`, with Iyy = Iz, and the
    /// hydrostatic zG (which the horizontal plane has no counterpart of) as
    /// given. Applied to Prestero's horizontal set this gives his vertical set
    /// exactly (Y_uv -> Z_uw = -28.6, Y_ur 5.22 -> Z_uq = -5.22, N_uv -24.0 ->
    /// M_uw = 24.0, Y_uudr 9.64 -> Z_uuds = -9.64, N_uudr -6.15 -> M_uuds = -6.15),
    /// which checks every sign.
    pub fn mirrored(h: &SteeringParams, zg_m: f64) -> VerticalParams {
        VerticalParams {
            weight_n: h.weight_n,
            gravity_mps2: h.gravity_mps2,
            inertia_y_kgm2: h.inertia_z_kgm2,
            zg_m,
            speed_mps: h.speed_mps,
            z_wdot: h.y_vdot,
            z_qdot: -h.y_rdot,
            m_wdot: -h.n_vdot,
            m_qdot: h.n_rdot,
            z_w: h.y_v,
            z_q: -h.y_r,
            m_w: -h.n_v,
            m_q: h.n_r,
            z_ds: -h.y_delta / h.delta_divisor,
            m_ds: h.n_delta / h.delta_divisor,
        }
    }

    /// The thesis's steering coefficients mirrored ([`Self::mirrored`]), with
    /// Prestero's zG.
    pub fn thesis_mirrored() -> VerticalParams {
        Self::mirrored(&SteeringParams::REMUS100, Self::PRESTERO.zg_m)
    }

    /// Mass m = W / g, kg.
    pub fn mass_kg(&self) -> f64 {
        self.weight_n / self.gravity_mps2
    }

    /// Checks physical sense; returns the offending field and why.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let fields: [(&'static str, f64); 15] = [
            ("weight_n", self.weight_n),
            ("gravity_mps2", self.gravity_mps2),
            ("inertia_y_kgm2", self.inertia_y_kgm2),
            ("zg_m", self.zg_m),
            ("speed_mps", self.speed_mps),
            ("z_wdot", self.z_wdot),
            ("z_qdot", self.z_qdot),
            ("m_wdot", self.m_wdot),
            ("m_qdot", self.m_qdot),
            ("z_w", self.z_w),
            ("z_q", self.z_q),
            ("m_w", self.m_w),
            ("m_q", self.m_q),
            ("z_ds", self.z_ds),
            ("m_ds", self.m_ds),
        ];
        for (k, v) in fields {
            if !v.is_finite() {
                return Err((k, format!("must be a finite number, got {v}")));
            }
        }
        for (k, v) in [
            ("weight_n", self.weight_n),
            ("gravity_mps2", self.gravity_mps2),
            ("inertia_y_kgm2", self.inertia_y_kgm2),
            ("speed_mps", self.speed_mps),
        ] {
            if v <= 0.0 {
                return Err((k, format!("must be positive, got {v}")));
            }
        }
        if self.zg_m < 0.0 {
            return Err((
                "zg_m",
                format!(
                    "must not be negative (a centre of gravity above the centre of buoyancy capsizes the hull), got {}",
                    self.zg_m
                ),
            ));
        }
        Ok(())
    }
}

/// Which vertical coefficients a vehicle has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VerticalSet {
    /// Prestero 2001 ([`VerticalParams::PRESTERO`]).
    #[default]
    Prestero,
    /// The vehicle's own steering coefficients mirrored by the hull's
    /// symmetry ([`VerticalParams::mirrored`]), with Prestero's zG.
    ThesisMirrored,
}

/// A vehicle's vertical coefficients as its depth table chooses them: a set,
/// or every coefficient given (Prestero's where left out).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VerticalChoice {
    /// The set (when `params` is not given).
    pub set: VerticalSet,
    /// Every coefficient.
    pub params: Option<VerticalParams>,
}

impl VerticalChoice {
    /// The vertical coefficients of a vehicle whose steering coefficients
    /// are `steering`.
    pub fn params(&self, steering: &SteeringParams) -> VerticalParams {
        match (self.params, self.set) {
            (Some(p), _) => p,
            (None, VerticalSet::Prestero) => VerticalParams::PRESTERO,
            (None, VerticalSet::ThesisMirrored) => {
                VerticalParams::mirrored(steering, VerticalParams::PRESTERO.zg_m)
            }
        }
    }
}

impl Default for VerticalParams {
    fn default() -> Self {
        Self::PRESTERO
    }
}

/// The linear vertical-plane model, built once from [`VerticalParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalModel {
    /// The parameters it was built from.
    pub params: VerticalParams,
    /// A = inv(MM) AA, state [w, q, theta, z].
    pub a: Matrix4<f64>,
    /// B = inv(MM) BB.
    pub b: Vector4<f64>,
    /// The mass matrix's inverse on [w, q].
    mm_inv: Matrix2<f64>,
}

/// A steady dive at a constant stern plane: the equilibrium of [w, q, theta]
/// (`0 = A3 x + B3 delta_s`) and the depth rate it gives.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SteadyDive {
    /// Stern plane held, rad.
    pub stern_rad: f64,
    /// Heave velocity, m/s.
    pub w_mps: f64,
    /// Pitch, rad.
    pub theta_rad: f64,
    /// Depth rate `w - U theta`, m/s (positive: descending).
    pub z_rate_mps: f64,
}

impl VerticalModel {
    /// Builds A and B. Fails only if the mass matrix is singular.
    pub fn new(params: VerticalParams) -> Result<Self, String> {
        let p = &params;
        let m = p.mass_kg();
        let u = p.speed_mps;
        let mm = Matrix2::new(
            m - p.z_wdot,
            -p.z_qdot,
            -p.m_wdot,
            p.inertia_y_kgm2 - p.m_qdot,
        );
        let mm_inv = mm
            .try_inverse()
            .ok_or_else(|| "the vertical mass matrix is singular".to_string())?;
        // The [w, q] rows of AA and BB.
        let aa = nalgebra::Matrix2x3::new(
            p.z_w,
            p.z_q + m * u,
            0.0,
            p.m_w,
            p.m_q,
            -p.zg_m * p.weight_n,
        );
        let top = mm_inv * aa;
        let bt = mm_inv * nalgebra::Vector2::new(p.z_ds, p.m_ds);
        #[rustfmt::skip]
        let a = Matrix4::new(
            top[(0, 0)], top[(0, 1)], top[(0, 2)], 0.0,
            top[(1, 0)], top[(1, 1)], top[(1, 2)], 0.0,
            0.0, 1.0, 0.0, 0.0,
            1.0, 0.0, -u, 0.0,
        );
        let b = Vector4::new(bt[0], bt[1], 0.0, 0.0);
        Ok(VerticalModel {
            params,
            a,
            b,
            mm_inv,
        })
    }

    /// Heave and pitch accelerations (wdot, qdot) at heave `w`, pitch rate
    /// `q`, pitch `theta` and stern plane `ds`, with the restoring moment
    /// `-zG W sin(theta)`.
    #[inline]
    pub fn heave_pitch(&self, w: f64, q: f64, theta: f64, ds: f64) -> (f64, f64) {
        self.heave_pitch_at(w, q, theta.sin(), ds)
    }

    /// [`VerticalModel::heave_pitch`] given `sin(theta)` (for a caller that
    /// has it already).
    #[inline]
    pub fn heave_pitch_at(&self, w: f64, q: f64, sin_theta: f64, ds: f64) -> (f64, f64) {
        let p = &self.params;
        let m = p.mass_kg();
        let z = p.z_w * w + (p.z_q + m * p.speed_mps) * q + p.z_ds * ds;
        let mm = p.m_w * w + p.m_q * q - p.zg_m * p.weight_n * sin_theta + p.m_ds * ds;
        let mi = &self.mm_inv;
        (
            mi[(0, 0)] * z + mi[(0, 1)] * mm,
            mi[(1, 0)] * z + mi[(1, 1)] * mm,
        )
    }

    /// The [w, q, theta] block of A.
    pub fn a3(&self) -> Matrix3<f64> {
        self.a.fixed_view::<3, 3>(0, 0).into_owned()
    }

    /// Open-loop poles of [w, q, theta] (the depth's pole at 0 left out), rad/s,
    /// as (re, im), largest real part first.
    pub fn open_loop_poles(&self) -> Vec<(f64, f64)> {
        let mut p: Vec<(f64, f64)> = self
            .a3()
            .complex_eigenvalues()
            .iter()
            .map(|c: &Complex<f64>| (c.re, c.im))
            .collect();
        p.sort_by(|x, y| y.0.total_cmp(&x.0).then(y.1.total_cmp(&x.1)));
        p
    }

    /// The steady dive at stern plane `ds` (rad); None when A3 is singular.
    pub fn steady_dive(&self, ds: f64) -> Option<SteadyDive> {
        let b3 = Vector3::new(self.b[0], self.b[1], 0.0);
        let x = -self.a3().try_inverse()? * b3 * ds;
        Some(SteadyDive {
            stern_rad: ds,
            w_mps: x[0],
            theta_rad: x[2],
            z_rate_mps: x[0] - self.params.speed_mps * x[2],
        })
    }

    /// The pitch a stern plane holds in the steady state, rad per rad (the
    /// static gain `theta / delta_s`), from the pitch-moment balance with q = 0:
    /// `0 = M_w w - zG W theta + M_ds ds` and `0 = Z_w w + Z_ds ds`, so
    /// `theta / ds = (M_ds - M_w Z_ds / Z_w) / (zG W)`. Infinite with zG = 0.
    pub fn static_pitch_gain(&self) -> f64 {
        let p = &self.params;
        (p.m_ds - p.m_w * p.z_ds / p.z_w) / (p.zg_m * p.weight_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::SteeringModel;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() < tol
    }

    /// A and B against a hand linearisation (the matrices above evaluated
    /// separately with numpy: inv(MM) AA, inv(MM) BB at U = 1.543 m/s).
    #[test]
    fn prestero_matrices_match_the_hand_linearisation() {
        let m = VerticalModel::new(VerticalParams::PRESTERO).unwrap();
        let want_a = [
            [-0.804338, 0.605656, 0.020720],
            [4.631978, -0.510794, -0.708330],
        ];
        for (i, row) in want_a.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert!(close(m.a[(i, j)], v, 5e-6), "A[{i},{j}] = {}", m.a[(i, j)]);
            }
        }
        assert!(close(m.b[0], -0.298463, 5e-6), "{}", m.b[0]);
        assert!(close(m.b[1], -1.688618, 5e-6), "{}", m.b[1]);
        assert_eq!(m.a[(3, 0)], 1.0);
        assert_eq!(m.a[(3, 2)], -1.543);
        // Open loop: a real pole at -2.18575 and an unstable pair
        // 0.435309 +/- 0.165096 i (the linear REMUS is unstable in pitch at
        // 1.543 m/s: the Munk moment M_uw outweighs the restoring zG W).
        let p = m.open_loop_poles();
        assert!(
            close(p[0].0, 0.435309, 5e-6) && close(p[0].1.abs(), 0.165096, 5e-6),
            "{p:?}"
        );
        assert!(close(p[2].0, -2.18575, 5e-5) && p[2].1 == 0.0, "{p:?}");
    }

    /// With the mirrored set and no hydrostatic term, the [w, q] block is the
    /// steering model's [v, r] block under `q = -r`: the same poles.
    #[test]
    fn mirrored_depth_plane_has_the_steering_poles_without_the_hydrostatic_term() {
        let h = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let v =
            VerticalModel::new(VerticalParams::mirrored(&SteeringParams::REMUS100, 0.0)).unwrap();
        let t = Matrix2::new(1.0, 0.0, 0.0, -1.0);
        let wq: Matrix2<f64> = v.a.fixed_view::<2, 2>(0, 0).into_owned();
        assert!((wq - t * h.a2() * t).norm() < 1e-12);
        assert!(close(v.b[0], -h.b[0], 1e-14) && close(v.b[1], h.b[1], 1e-14));
        let wq_eig = wq.complex_eigenvalues();
        let mut re: Vec<f64> = wq_eig.iter().map(|c| c.re).collect();
        re.sort_by(|a, b| b.total_cmp(a));
        let hp = h.open_loop_poles();
        assert!(close(re[0], hp[0].0, 1e-12) && close(re[1], hp[1].0, 1e-12));
        // With zG the hydrostatic moment adds a pitch stiffness: the hand
        // figures are -1.55857 and -0.231193 +/- 0.636632 i.
        let v = VerticalModel::new(VerticalParams::thesis_mirrored()).unwrap();
        let p = v.open_loop_poles();
        assert!(
            close(p[0].0, -0.231193, 5e-6) && close(p[0].1.abs(), 0.636632, 5e-6),
            "{p:?}"
        );
        assert!(close(p[2].0, -1.55857, 5e-5), "{p:?}");
    }

    /// Prestero's vertical set is his horizontal one mirrored (a check of every
    /// sign of the mapping and of the published values).
    #[test]
    fn prestero_vertical_is_prestero_horizontal_mirrored() {
        let u = THESIS_SPEED_MPS;
        let mirrored = VerticalParams::mirrored(&SteeringParams::prestero_at(u), 1.96e-2);
        let p = VerticalParams::PRESTERO;
        for (a, b) in [
            (mirrored.z_wdot, p.z_wdot),
            (mirrored.z_qdot, p.z_qdot),
            (mirrored.m_wdot, p.m_wdot),
            (mirrored.m_qdot, p.m_qdot),
            (mirrored.z_w, p.z_w),
            (mirrored.z_q, p.z_q),
            (mirrored.m_w, p.m_w),
            (mirrored.m_q, p.m_q),
            (mirrored.z_ds, p.z_ds),
            (mirrored.m_ds, p.m_ds),
        ] {
            assert!(close(a, b, 1e-12), "{a} vs {b}");
        }
    }

    /// The steady pitch of a held plane: the equilibrium equals the static
    /// gain from the moment balance, and is an equilibrium of the model.
    #[test]
    fn steady_pitch_equals_the_static_gain() {
        for params in [VerticalParams::PRESTERO, VerticalParams::thesis_mirrored()] {
            let m = VerticalModel::new(params).unwrap();
            let ds = 5f64.to_radians();
            let d = m.steady_dive(ds).unwrap();
            assert!(close(d.theta_rad / ds, m.static_pitch_gain(), 1e-9));
            // heave_pitch is A's [w, q] rows at small angles (sin theta = theta).
            let (w, q, th) = (0.01, -0.003, 1e-4);
            let (wd, qd) = m.heave_pitch(w, q, th, ds);
            let lin = m.a * Vector4::new(w, q, th, 0.0) + m.b * ds;
            assert!(close(wd, lin[0], 1e-10) && close(qd, lin[1], 1e-10));
        }
        // Hand figures: mirrored thesis set, 5 degrees of plane: theta -9.262 deg,
        // w -0.018943 m/s, descending at 0.23049 m/s.
        let m = VerticalModel::new(VerticalParams::thesis_mirrored()).unwrap();
        let d = m.steady_dive(5f64.to_radians()).unwrap();
        assert!(close(d.theta_rad.to_degrees(), -9.262197, 5e-6), "{d:?}");
        assert!(
            close(d.w_mps, -0.018943, 5e-6) && close(d.z_rate_mps, 0.230492, 5e-6),
            "{d:?}"
        );
    }

    #[test]
    fn a_positive_plane_pitches_the_nose_down() {
        let m = VerticalModel::new(VerticalParams::PRESTERO).unwrap();
        let (_, qd) = m.heave_pitch(0.0, 0.0, 0.0, 0.1);
        assert!(qd < 0.0);
    }

    #[test]
    fn validation_names_the_field() {
        let p = VerticalParams {
            zg_m: -0.01,
            ..VerticalParams::PRESTERO
        };
        assert_eq!(p.validate().unwrap_err().0, "zg_m");
        let p = VerticalParams {
            m_w: f64::NAN,
            ..VerticalParams::PRESTERO
        };
        assert_eq!(p.validate().unwrap_err().0, "m_w");
    }
}
