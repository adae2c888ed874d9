//! Constant-velocity Kalman filter on a target's world position and velocity
//! (Bar-Shalom, Li and Kirubarajan, *Estimation with Applications to Tracking
//! and Navigation*, 2001, Sec. 6.2 and 10.3).
//!
//! State `x = [X, Y, VX, VY]` (north, east). Over an interval `T`:
//!
//! ```text
//! x' = F x,  F = [I  T I; 0  I]
//! P' = F P F' + q [T^3/3 I  T^2/2 I; T^2/2 I  T I]     (white-noise acceleration, PSD q)
//! ```
//!
//! Both are exact over any interval, so the mean is moved every step and the
//! covariance only when a ping needs it. A range/bearing detection is turned
//! into a world position `z = p_own + r (cos theta, sin theta)`, `theta = psi + b`,
//! with covariance `R = J diag(sr^2, sb^2) J'` (`J` the polar-to-Cartesian
//! Jacobian): the converted-measurement filter, linear in `x`.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};

/// A position measurement in the world with its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldFix {
    /// [north, east], m.
    pub z: Vector2<f64>,
    /// Covariance, m^2.
    pub r: Matrix2<f64>,
}

impl WorldFix {
    /// A range `r` and relative bearing `b` seen from (`x`, `y`) with heading `psi`,
    /// with standard deviations `sr` (m) and `sb` (rad).
    pub fn from_polar(x: f64, y: f64, psi: f64, r: f64, b: f64, sr: f64, sb: f64) -> WorldFix {
        let (s, c) = (psi + b).sin_cos();
        // J diag(sr^2, sb^2) J' with J = [c, -r s; s, r c], written out.
        let (a, t) = (sr * sr, r * r * sb * sb);
        let off = c * s * (a - t);
        WorldFix {
            z: Vector2::new(x + r * c, y + r * s),
            r: Matrix2::new(c * c * a + s * s * t, off, off, s * s * a + c * c * t),
        }
    }
}

/// The filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CvKalman {
    /// State at `t_s`.
    pub x: Vector4<f64>,
    /// Time of the state, s.
    pub t_s: f64,
    /// Covariance at `t_cov_s`.
    pub p: Matrix4<f64>,
    /// Time of the covariance, s.
    pub t_cov_s: f64,
    q: f64,
}

impl CvKalman {
    /// Starts at a fix, at rest, with velocity standard deviation `sv` (m/s) and
    /// acceleration noise PSD `q` (m^2/s^3).
    pub fn start(t_s: f64, fix: &WorldFix, sv: f64, q: f64) -> CvKalman {
        let mut p = Matrix4::zeros();
        p.fixed_view_mut::<2, 2>(0, 0).copy_from(&fix.r);
        p[(2, 2)] = sv * sv;
        p[(3, 3)] = sv * sv;
        CvKalman {
            x: Vector4::new(fix.z[0], fix.z[1], 0.0, 0.0),
            t_s,
            p,
            t_cov_s: t_s,
            q,
        }
    }

    /// Moves the mean to `t_s`.
    #[inline]
    pub fn predict_mean(&mut self, t_s: f64) {
        let dt = t_s - self.t_s;
        self.x[0] += self.x[2] * dt;
        self.x[1] += self.x[3] * dt;
        self.t_s = t_s;
    }

    /// Moves the covariance to the mean's time.
    pub fn predict_covariance(&mut self) {
        let t = self.t_s - self.t_cov_s;
        if t == 0.0 {
            return;
        }
        propagate_covariance(&mut self.p, self.q, t);
        self.t_cov_s = self.t_s;
    }

    /// A filter at state `x` with covariance `p` at `t_s`, acceleration
    /// noise PSD `q` (m^2/s^3).
    pub fn at(t_s: f64, x: Vector4<f64>, p: Matrix4<f64>, q: f64) -> CvKalman {
        CvKalman {
            x,
            t_s,
            p,
            t_cov_s: t_s,
            q,
        }
    }

    /// The mean and covariance `dt` seconds after the filter's (covariance
    /// current), the filter unchanged: `x' = F x`, `P' = F P F' + Q(dt)`.
    pub fn predicted(&self, dt: f64) -> (Vector4<f64>, Matrix4<f64>) {
        let mut x = self.x;
        x[0] += x[2] * dt;
        x[1] += x[3] * dt;
        let mut p = self.p;
        if dt != 0.0 {
            propagate_covariance(&mut p, self.q, dt);
        }
        (x, p)
    }

    /// The Kalman update with a measurement `z` of the whole state (`H = I`)
    /// with covariance `r` (covariance current). With `S = P + R` the gain is
    /// `K = P S^-1 = I - R S^-1`, so
    ///
    /// ```text
    /// x+ = x + K (z - x) = z + R S^-1 (x - z)
    /// P+ = (I - K) P     = R - R S^-1 R
    /// ```
    ///
    /// written in `R` so that a noise-free measurement (`R = 0`, `K = I`) is
    /// taken exactly: `x+ = z`, `P+ = 0`. A singular `S` (neither the
    /// prediction nor the measurement uncertain along some direction) takes
    /// the measurement: `x+ = z`, `P+ = R`.
    pub fn update_state(&mut self, z: &Vector4<f64>, r: &Matrix4<f64>) {
        let Some(si) = (self.p + r).try_inverse() else {
            self.x = *z;
            self.p = *r;
            return;
        };
        let rsi = r * si;
        self.x = z + rsi * (self.x - z);
        self.p = r - rsi * r;
        let pt = self.p.transpose();
        self.p = (self.p + pt) * 0.5;
    }

    /// Squared Mahalanobis distance of a fix from the prediction (covariance
    /// must be current), and the innovation covariance's inverse.
    pub fn distance2(&self, fix: &WorldFix) -> (f64, Matrix2<f64>) {
        let s = self.p.fixed_view::<2, 2>(0, 0).into_owned() + fix.r;
        let si = s.try_inverse().unwrap_or_else(Matrix2::zeros);
        let nu = fix.z - self.x.fixed_rows::<2>(0).into_owned();
        ((nu.transpose() * si * nu)[0], si)
    }

    /// The Kalman update with a fix (covariance must be current):
    /// `K = P H' S^-1`, `x += K nu`, `P -= K H P`, then symmetrised.
    pub fn update(&mut self, fix: &WorldFix) {
        let (_, si) = self.distance2(fix);
        self.update_with(fix, &si);
    }

    /// [`CvKalman::update`] given the innovation covariance's inverse from
    /// [`CvKalman::distance2`].
    pub fn update_with(&mut self, fix: &WorldFix, si: &Matrix2<f64>) {
        let nu = fix.z - self.x.fixed_rows::<2>(0).into_owned();
        let pht = self.p.fixed_view::<4, 2>(0, 0).into_owned();
        let k = pht * si;
        self.x += k * nu;
        let hp = self.p.fixed_view::<2, 4>(0, 0).into_owned();
        self.p -= k * hp;
        let pt = self.p.transpose();
        self.p = (self.p + pt) * 0.5;
    }
}

/// `P = F P F' + Q(t)` in place, `F` and `Q` of the module's equations.
fn propagate_covariance(p: &mut Matrix4<f64>, q: f64, t: f64) {
    // F P F' by its structure: rows 0-1 gain t rows 2-3, then columns likewise.
    for i in 0..2 {
        for j in 0..4 {
            p[(i, j)] += t * p[(i + 2, j)];
        }
    }
    for j in 0..2 {
        for i in 0..4 {
            p[(i, j)] += t * p[(i, j + 2)];
        }
    }
    let (a, b, c) = (q * t * t * t / 3.0, q * t * t / 2.0, q * t);
    for k in 0..2 {
        p[(k, k)] += a;
        p[(k, k + 2)] += b;
        p[(k + 2, k)] += b;
        p[(k + 2, k + 2)] += c;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_fix_matches_hand_calculation() {
        // 10 m dead ahead of a vehicle heading east at the origin.
        let f = WorldFix::from_polar(0.0, 0.0, std::f64::consts::FRAC_PI_2, 10.0, 0.0, 0.1, 0.01);
        assert!((f.z[0]).abs() < 1e-12 && (f.z[1] - 10.0).abs() < 1e-12);
        // Along the beam (east) sigma 0.1; across (north) 10 * 0.01 = 0.1.
        assert!((f.r[(1, 1)] - 0.01).abs() < 1e-12);
        assert!((f.r[(0, 0)] - 0.01).abs() < 1e-12);
    }

    #[test]
    fn covariance_over_two_intervals_equals_one() {
        let fix = WorldFix::from_polar(0.0, 0.0, 0.0, 10.0, 0.2, 0.1, 0.01);
        let mut a = CvKalman::start(0.0, &fix, 2.0, 0.04);
        let mut b = a;
        a.predict_mean(0.3);
        a.predict_covariance();
        a.predict_mean(1.0);
        a.predict_covariance();
        b.predict_mean(1.0);
        b.predict_covariance();
        assert!((a.p - b.p).abs().max() < 1e-12);
    }

    #[test]
    fn converges_on_a_moving_target() {
        // A target at 1.5 m/s north seen every 0.15 s with 0.1 m noise (no randomness:
        // alternate +/- errors) converges on its velocity.
        let mut k: Option<CvKalman> = None;
        for i in 0..400 {
            let t = i as f64 * 0.15;
            let e = if i % 2 == 0 { 0.1 } else { -0.1 };
            let fix = WorldFix {
                z: Vector2::new(1.5 * t + e, 5.0 - e),
                r: Matrix2::identity() * 0.01,
            };
            match &mut k {
                None => k = Some(CvKalman::start(t, &fix, 2.0, 0.01)),
                Some(f) => {
                    f.predict_mean(t);
                    f.predict_covariance();
                    assert!(f.distance2(&fix).0 < 13.8);
                    f.update(&fix);
                }
            }
        }
        let f = k.unwrap();
        assert!(
            (f.x[2] - 1.5).abs() < 0.05 && f.x[3].abs() < 0.05,
            "{:?}",
            f.x
        );
    }
}
