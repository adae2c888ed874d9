//! Single-input pole placement by Ackermann's formula.
//!
//! For `xdot = A x + B u` with `u = -k x`, the gain placing the closed-loop
//! poles at p1..p3 is `k = [0 0 1] inv([B, AB, A^2 B]) phi(A)` with
//! `phi(A) = (A - p1 I)(A - p2 I)(A - p3 I)` (Ogata, Modern Control Engineering,
//! Sec. 10-2). For a single input the gain is unique, so this equals MATLAB's
//! `place` used by the appendix.

use nalgebra::{Matrix3, RowVector3, Vector3};

/// Why a controller could not be designed from a model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlDesignError {
    /// The pair (A, B) is not controllable; its controllability matrix has this
    /// reciprocal condition estimate.
    #[error("the model is not controllable from the rudder (controllability matrix is singular)")]
    Uncontrollable,
    /// The closed loop has no (unique) sliding direction.
    #[error("the closed loop has no unique sliding surface: {0}")]
    NoSlidingSurface(String),
}

/// Ackermann's formula: the state-feedback row k placing `poles` (real, rad/s).
pub fn ackermann(
    a: &Matrix3<f64>,
    b: &Vector3<f64>,
    poles: [f64; 3],
) -> Result<RowVector3<f64>, ControlDesignError> {
    let ab = a * b;
    let a2b = a * ab;
    let wc = Matrix3::from_columns(&[*b, ab, a2b]);
    let scale = wc.abs().max().max(f64::MIN_POSITIVE);
    if wc.determinant().abs() < 1e-12 * scale * scale * scale {
        return Err(ControlDesignError::Uncontrollable);
    }
    let wc_inv = wc.try_inverse().ok_or(ControlDesignError::Uncontrollable)?;
    let i = Matrix3::identity();
    let phi = (a - i * poles[0]) * (a - i * poles[1]) * (a - i * poles[2]);
    Ok(RowVector3::new(0.0, 0.0, 1.0) * wc_inv * phi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{SteeringModel, SteeringParams};

    #[test]
    fn thesis_gains() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let k = ackermann(&m.a, &m.b, [-1.4, -1.45, 0.0]).unwrap();
        // Independent figure (thesis-notes): k = [0.76897, -0.60003, 0.0];
        // the thesis quotes [0.769, -0.6, 0.0].
        assert!((k[0] - 0.76897).abs() < 5e-6, "{k}");
        assert!((k[1] + 0.60003).abs() < 5e-6, "{k}");
        assert!(k[2].abs() < 1e-12, "{k}");
    }

    #[test]
    fn closed_loop_has_the_requested_characteristic_polynomial() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let poles = [-0.8, -2.0, -0.3];
        let k = ackermann(&m.a, &m.b, poles).unwrap();
        let ac = m.a - m.b * k;
        // Characteristic polynomial s^3 + c2 s^2 + c1 s + c0 from trace/minors/det.
        let c2 = -ac.trace();
        let minors = ac[(0, 0)] * ac[(1, 1)] - ac[(0, 1)] * ac[(1, 0)] + ac[(0, 0)] * ac[(2, 2)]
            - ac[(0, 2)] * ac[(2, 0)]
            + ac[(1, 1)] * ac[(2, 2)]
            - ac[(1, 2)] * ac[(2, 1)];
        let c0 = -ac.determinant();
        let (p1, p2, p3) = (poles[0], poles[1], poles[2]);
        assert!((c2 - -(p1 + p2 + p3)).abs() < 1e-12);
        assert!((minors - (p1 * p2 + p1 * p3 + p2 * p3)).abs() < 1e-12);
        assert!((c0 - -(p1 * p2 * p3)).abs() < 1e-12);
    }

    #[test]
    fn uncontrollable_pair_is_refused() {
        let a = Matrix3::from_diagonal(&Vector3::new(-1.0, -2.0, 0.0));
        let b = Vector3::new(1.0, 0.0, 0.0);
        assert_eq!(
            ackermann(&a, &b, [-1.0, -2.0, 0.0]),
            Err(ControlDesignError::Uncontrollable)
        );
    }
}
