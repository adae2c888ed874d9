//! Sliding-mode heading control (thesis Ch. IV.C, Eqs. 32-36, as coded in
//! Appendix A).
//!
//! With `k` from pole placement (one pole at 0) the closed loop `Ac = A - B k`
//! has a left null vector S (`S' Ac = 0`, the eigenvector of `Ac'` for eigenvalue
//! 0). The appendix's rudder law is
//!
//! ```text
//! sigma = S2 (r_com - r) + S3 psi_err
//! delta = -k2 r - eta tanh(sigma / phi),   |delta| <= delta_max
//! ```
//!
//! (the v terms are multiplied by zero in the appendix and dropped; the text's
//! Eq. 36 is a typo). Sliding is stable only when `S . B < 0`, so the sign of S is
//! chosen by that rule, not by whatever an eigen solver returns. The surface is
//! found for any number of states ([`sliding_surface`]; the depth autopilot's
//! has 4).
//!
//! A model without a sway state (a first-order Nomoto model) gives its plant
//! with the sway row, column and input zero ([`has_no_sway`]): its sway is no
//! mode the rudder can place, so the design places the poles on `[r, psi]`
//! alone, leaving out the first pole that is not 0 (listed for `v`). That is
//! the design a sway mode sitting at that pole would give (`k1 = 0`,
//! `S1 = 0`), so the law, which drops the `v` terms, is the design exactly.

use nalgebra::allocator::Allocator;
use nalgebra::{
    Const, DefaultAllocator, DimDiff, DimMin, DimSub, Matrix2, Matrix3, RowVector3, SMatrix,
    SVector, U1, Vector2, Vector3,
};
use serde::{Deserialize, Serialize};

use super::pole_placement::{ControlDesignError, ackermann};
use crate::angle::deg_to_rad;

/// The sign a sliding surface's `S . B` is given: the one with which its law's
/// switching term drives `sigma` to 0 (the heading law's is negative, the
/// depth law's positive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceSign {
    /// `S . B < 0`.
    Negative,
    /// `S . B > 0`.
    Positive,
}

/// The unit left null vector S of `Ac = A - B k` (`S' Ac = 0`), for any
/// number of states, with the sign of `S . B` given by `sign`.
///
/// Found from the SVD of `Ac'`: the right singular vector of its smallest
/// singular value, which must be (numerically) zero.
pub fn sliding_surface<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    k: &SMatrix<f64, 1, N>,
    sign: SurfaceSign,
) -> Result<SVector<f64, N>, ControlDesignError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>> + DimSub<U1>,
    DefaultAllocator: Allocator<DimDiff<Const<N>, U1>>,
{
    let ac = a - b * k;
    let svd = ac.transpose().svd(false, true);
    let v_t = svd
        .v_t
        .ok_or_else(|| ControlDesignError::NoSlidingSurface("SVD failed".into()))?;
    let (imin, smin) = svd
        .singular_values
        .iter()
        .copied()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .expect("a model has at least one state");
    let smax = svd.singular_values.max();
    if smin > 1e-9 * smax.max(1.0) {
        return Err(ControlDesignError::NoSlidingSurface(format!(
            "the closed loop has no pole at 0 (smallest singular value {smin:.3e}); \
             one of the poles must be 0"
        )));
    }
    let mut s: SVector<f64, N> = v_t.row(imin).transpose();
    s /= s.norm();
    let sb = s.dot(b);
    if sb == 0.0 {
        return Err(ControlDesignError::NoSlidingSurface(
            "S is orthogonal to B: the input cannot act on the sliding surface".into(),
        ));
    }
    let flip = match sign {
        SurfaceSign::Negative => sb > 0.0,
        SurfaceSign::Positive => sb < 0.0,
    };
    if flip {
        s = -s;
    }
    Ok(s)
}

/// Whether the plant `(a, b)` on `[v, r, psi]` has no sway: its sway row and
/// column zero and the rudder not acting on it, as a model without a sway
/// state gives it (the heading design is then on `[r, psi]`).
pub fn has_no_sway(a: &Matrix3<f64>, b: &Vector3<f64>) -> bool {
    b[0] == 0.0 && (0..3).all(|j| a[(0, j)] == 0.0 && a[(j, 0)] == 0.0)
}

/// The heading autopilot's design parameters, as a scenario gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SlidingModeParams {
    /// Closed-loop poles for [v, r, psi], rad/s; one must be 0 (the sliding
    /// constraint). Appendix: [-1.4, -1.45, 0.0]. For a plant without sway
    /// ([`has_no_sway`]) the first that is not 0 is left out.
    pub poles: [f64; 3],
    /// Switching gain eta, rad (appendix `Eta_FlightHeading` = 0.5).
    pub eta: f64,
    /// Boundary-layer thickness phi (appendix `Phi_FlightHeading` = 0.1).
    pub phi: f64,
    /// Commanded yaw rate r_com, rad/s (appendix: 0).
    pub r_com_radps: f64,
    /// Rudder saturation, degrees (appendix `sat` = 9).
    pub rudder_limit_deg: f64,
}

impl Default for SlidingModeParams {
    fn default() -> Self {
        SlidingModeParams {
            poles: [-1.4, -1.45, 0.0],
            eta: 0.5,
            phi: 0.1,
            r_com_radps: 0.0,
            rudder_limit_deg: 9.0,
        }
    }
}

/// A designed sliding-mode heading controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingModeHeading {
    /// Pole-placement gain k for [v, r, psi].
    pub k: RowVector3<f64>,
    /// Sliding surface vector S (unit, S . B < 0).
    pub s: Vector3<f64>,
    /// Switching gain.
    pub eta: f64,
    /// Boundary layer (read with [`phi`](Self::phi)).
    phi: f64,
    /// `1 / phi`: a multiplication on the loop's critical path instead of a division.
    inv_phi: f64,
    /// Commanded yaw rate, rad/s.
    pub r_com_radps: f64,
    /// Rudder limit, rad.
    pub rudder_limit_rad: f64,
}

impl SlidingModeHeading {
    /// Designs k and S from the model's A, B (on `[r, psi]` for a plant
    /// without sway, see the module docs).
    pub fn design(
        a: &Matrix3<f64>,
        b: &Vector3<f64>,
        p: &SlidingModeParams,
    ) -> Result<Self, ControlDesignError> {
        let (k, s) = if has_no_sway(a, b) {
            let sway = p.poles.iter().position(|&x| x != 0.0).unwrap_or(0);
            let mut poles = [0.0; 2];
            let rest = p.poles.iter().enumerate().filter(|&(i, _)| i != sway);
            for (slot, (_, &x)) in poles.iter_mut().zip(rest) {
                *slot = x;
            }
            let a2: Matrix2<f64> = a.fixed_view::<2, 2>(1, 1).into_owned();
            let b2 = Vector2::new(b[1], b[2]);
            let k2 = ackermann(&a2, &b2, poles)?;
            let s2 = sliding_surface(&a2, &b2, &k2, SurfaceSign::Negative)?;
            (
                RowVector3::new(0.0, k2[0], k2[1]),
                Vector3::new(0.0, s2[0], s2[1]),
            )
        } else {
            let k = ackermann(a, b, p.poles)?;
            (k, sliding_surface(a, b, &k, SurfaceSign::Negative)?)
        };
        Ok(SlidingModeHeading {
            k,
            s,
            eta: p.eta,
            phi: p.phi,
            inv_phi: 1.0 / p.phi,
            r_com_radps: p.r_com_radps,
            rudder_limit_rad: deg_to_rad(p.rudder_limit_deg),
        })
    }

    /// The boundary-layer thickness phi.
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// Sliding variable `sigma = S2 (r_com - r) + S3 psi_err`.
    #[inline]
    pub fn sigma(&self, r: f64, psi_err: f64) -> f64 {
        self.s[1] * (self.r_com_radps - r) + self.s[2] * psi_err
    }

    /// Rudder `delta = -k2 r - eta tanh(sigma/phi)`, saturated at the limit.
    #[inline]
    pub fn rudder(&self, r: f64, psi_err: f64) -> f64 {
        self.rudder_from(self.sigma(r, psi_err), r)
    }

    /// [`rudder`](Self::rudder) with the commanded yaw rate `r_com` of a
    /// heading that moves (a reference model's rate) in place of the
    /// design's: `sigma = S2 (r_com - r) + S3 psi_err`.
    #[inline]
    pub fn rudder_tracking(&self, r: f64, r_com: f64, psi_err: f64) -> f64 {
        self.rudder_from(self.s[1] * (r_com - r) + self.s[2] * psi_err, r)
    }

    #[inline]
    fn rudder_from(&self, sigma: f64, r: f64) -> f64 {
        let d = -self.k[1] * r - self.eta * tanh_exact(sigma * self.inv_phi);
        if d.abs() > self.rudder_limit_rad {
            self.rudder_limit_rad * d.signum()
        } else {
            d
        }
    }
}

/// `tanh`, skipping the library call where the result is exactly +/-1 in f64:
/// for |x| >= 19.1, 1 - tanh|x| = 2 e^(-2|x|) / (1 + e^(-2|x|)) < 2.6e-17, below
/// half an ulp of 1 (1.1e-16), so tanh rounds to exactly 1. Not an approximation.
#[inline]
fn tanh_exact(x: f64) -> f64 {
    if x.abs() >= 19.1 {
        x.signum()
    } else {
        x.tanh()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{DepthParams, SlidingModeDepth};
    use crate::model::{SteeringModel, SteeringParams, VerticalModel, VerticalParams};

    #[test]
    fn tanh_shortcut_is_exact() {
        for k in 0..20_000 {
            let x = 15.0 + k as f64 * 0.001;
            assert_eq!(tanh_exact(x), x.tanh(), "{x}");
            assert_eq!(tanh_exact(-x), (-x).tanh(), "{x}");
        }
        assert_eq!(tanh_exact(1e300), 1.0);
    }

    #[test]
    fn thesis_sliding_surface() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let c = SlidingModeHeading::design(&m.a, &m.b, &SlidingModeParams::default()).unwrap();
        // Independent figure (thesis-notes): S = [0.044194, 0.500421, 0.864653].
        assert!((c.s[0] - 0.044194).abs() < 5e-6, "{}", c.s);
        assert!((c.s[1] - 0.500421).abs() < 5e-6, "{}", c.s);
        assert!((c.s[2] - 0.864653).abs() < 5e-6, "{}", c.s);
        assert!(c.s.dot(&m.b) < 0.0);
        // S' Ac = 0.
        let ac = m.a - m.b * c.k;
        assert!((c.s.transpose() * ac).norm() < 1e-12);
    }

    /// The surfaces, bit for bit, that the 3- and 4-state versions written
    /// separately gave (before they were one): the heading autopilot's and
    /// the depth autopilot's on both vertical-plane sets.
    #[test]
    fn the_heading_and_depth_surfaces_are_those_of_the_separate_versions() {
        let bits = |s: &[f64]| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let c = SlidingModeHeading::design(&m.a, &m.b, &SlidingModeParams::default()).unwrap();
        assert_eq!(
            bits(c.s.as_slice()),
            [0x3fa6a0a2cb62c484, 0x3fe00373280d5c2e, 0x3febab3daeb65f1a]
        );
        for (params, want) in [
            (
                VerticalParams::PRESTERO,
                [
                    0x3fe59f71c0a75ee9,
                    0xbfe43ff3094be28b,
                    0xbfd8058603dce983,
                    0x3fa7678c65e8fc38,
                ],
            ),
            (
                VerticalParams::thesis_mirrored(),
                [
                    0x3fcddf3bbefefa7c,
                    0xbfe7af82835e8b16,
                    0xbfe3f9ee4ea23d46,
                    0x3fb6ddc02317f1de,
                ],
            ),
        ] {
            let m = VerticalModel::new(params).unwrap();
            let c = SlidingModeDepth::design(&m.a, &m.b, &DepthParams::default()).unwrap();
            assert_eq!(bits(c.s.as_slice()), want);
        }
    }

    #[test]
    fn rudder_saturates_at_the_limit() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let c = SlidingModeHeading::design(&m.a, &m.b, &SlidingModeParams::default()).unwrap();
        assert_eq!(c.rudder(0.0, 3.0), -c.rudder_limit_rad);
        assert_eq!(c.rudder(0.0, -3.0), c.rudder_limit_rad);
        // A positive heading error (target to starboard) needs a starboard turn,
        // r > 0, which for REMUS (B2 < 0) is a negative rudder: with S . B < 0,
        // sigma > 0 gives delta < 0 gives rdot = B2 delta > 0.
        assert!(c.rudder(0.0, 0.01) < 0.0);
        assert!(m.b[1] * c.rudder(0.0, 0.01) > 0.0);
    }

    /// A first-order Nomoto plant (`T r' + r = K delta`) given with a zero
    /// sway row: the design is the one on `[r, psi]` with the poles but the
    /// first, which is the design with a sway mode at that pole, and its
    /// closed loop (the law in its boundary layer) is stable.
    #[test]
    fn a_plant_without_sway_is_designed_on_yaw_and_heading() {
        let (k_gain, t) = (-2.812, 3.426);
        let a = Matrix3::new(0.0, 0.0, 0.0, 0.0, -1.0 / t, 0.0, 0.0, 1.0, 0.0);
        let b = Vector3::new(0.0, k_gain / t, 0.0);
        assert!(has_no_sway(&a, &b));
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        assert!(!has_no_sway(&m.a, &m.b));
        let p = SlidingModeParams::default();
        let c = SlidingModeHeading::design(&a, &b, &p).unwrap();
        assert_eq!((c.k[0], c.s[0]), (0.0, 0.0));
        // By hand: u = -k x places s^2 + (1/T + K k_r / T) s + K k_psi / T
        // at (s - p2) s, so k_r = (-p2 T - 1) / K, k_psi = 0.
        let p2 = p.poles[1];
        assert!((c.k[1] - (-p2 * t - 1.0) / k_gain).abs() < 1e-12, "{}", c.k);
        assert!(c.k[2].abs() < 1e-12, "{}", c.k);
        // S' Ac = 0 on [r, psi]: S_psi = -p2 S_r, and S . B < 0.
        assert!((c.s[2] + p2 * c.s[1]).abs() < 1e-12, "{}", c.s);
        assert!((c.s.norm() - 1.0).abs() < 1e-12);
        assert!(c.s.dot(&b) < 0.0);
        // The same as a sway mode at the left-out pole.
        let mut with_sway = a;
        with_sway[(0, 0)] = p.poles[0];
        let mut b_sway = b;
        b_sway[0] = 1.0;
        let d = SlidingModeHeading::design(&with_sway, &b_sway, &p).unwrap();
        assert!(
            (d.k - c.k).norm() < 1e-9 && (d.s - c.s).norm() < 1e-9,
            "{d:?} {c:?}"
        );
        // The closed loop `delta = (eta/phi S2 - k2) r + (eta/phi) S3 psi`
        // (see scenario::stability) on the Nomoto plant: both poles stable.
        let g = c.eta / c.phi();
        let (kr, kp) = (g * c.s[1] - c.k[1], g * c.s[2]);
        let closed = Matrix2::new(-1.0 / t + k_gain / t * kr, k_gain / t * kp, 1.0, 0.0);
        for z in closed.complex_eigenvalues().iter() {
            assert!(z.re < 0.0, "{closed}");
        }
    }

    #[test]
    fn no_zero_pole_means_no_surface() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let p = SlidingModeParams {
            poles: [-1.4, -1.45, -0.5],
            ..Default::default()
        };
        assert!(matches!(
            SlidingModeHeading::design(&m.a, &m.b, &p),
            Err(ControlDesignError::NoSlidingSurface(_))
        ));
    }
}
