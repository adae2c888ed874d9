//! Single-input pole placement by Ackermann's formula, for any number of
//! states (the heading autopilot's 3, the depth autopilot's 4).
//!
//! For `xdot = A x + B u` with `u = -k x` and n states, the gain placing the
//! closed-loop poles at p1..pn is
//!
//! ```text
//! k = [0 ... 0 1] inv([B, AB, ..., A^(n-1) B]) phi(A),   phi(A) = (A - p1 I) ... (A - pn I)
//! ```
//!
//! (Ogata, Modern Control Engineering, Sec. 10-2). For a single input the gain
//! is unique, so this equals MATLAB's `place` used by the appendix.

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// Why a controller could not be designed from a model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlDesignError {
    /// The pair (A, B) is not controllable: its controllability matrix is
    /// singular.
    #[error("the model is not controllable from its input (controllability matrix is singular)")]
    Uncontrollable,
    /// The closed loop has no (unique) sliding direction.
    #[error("the closed loop has no unique sliding surface: {0}")]
    NoSlidingSurface(String),
}

/// Ackermann's formula: the state-feedback row k placing `poles` (real, rad/s).
///
/// `phi(A)` is multiplied out left to right from `A - p1 I`, so that its
/// floating-point operations are the same for every n.
pub fn ackermann<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    poles: [f64; N],
) -> Result<SMatrix<f64, 1, N>, ControlDesignError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    assert!(N > 0, "a model has at least one state");
    let mut columns = [*b; N];
    for j in 1..N {
        columns[j] = a * columns[j - 1];
    }
    let wc = SMatrix::<f64, N, N>::from_columns(&columns);
    let scale = wc.abs().max().max(f64::MIN_POSITIVE);
    if wc.determinant().abs() < 1e-12 * scale.powi(N as i32) {
        return Err(ControlDesignError::Uncontrollable);
    }
    let wc_inv = wc.try_inverse().ok_or(ControlDesignError::Uncontrollable)?;
    let i = SMatrix::<f64, N, N>::identity();
    let phi = poles[1..]
        .iter()
        .fold(a - i * poles[0], |acc, &p| acc * (a - i * p));
    let mut last = SMatrix::<f64, 1, N>::zeros();
    last[N - 1] = 1.0;
    Ok(last * wc_inv * phi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{SteeringModel, SteeringParams, VerticalModel, VerticalParams};
    use nalgebra::{Matrix3, Vector3};

    fn bits<const N: usize>(k: &SMatrix<f64, 1, N>) -> Vec<u64> {
        k.iter().map(|v| v.to_bits()).collect()
    }

    /// The gains, bit for bit, that the 3- and 4-state formulas written
    /// separately gave (before they were one): the heading autopilot's and
    /// the depth autopilot's on both vertical-plane sets.
    #[test]
    fn the_heading_and_depth_gains_are_those_of_the_separate_formulas() {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let k = ackermann(&m.a, &m.b, [-1.4, -1.45, 0.0]).unwrap();
        assert_eq!(
            bits(&k),
            [0x3fe89b631b587d47, 0xbfe333696891706a, 0x8000000000000000],
            "{k}"
        );
        for (params, want) in [
            (
                VerticalParams::PRESTERO,
                [
                    0xc00fa4ba650682d6,
                    0x3fda5df5866b6ba8,
                    0x3fdceb11148a6982,
                    0,
                ],
            ),
            (
                VerticalParams::thesis_mirrored(),
                [
                    0xbfece9826064681d,
                    0x3fd5c01c223aa91f,
                    0x3fdf2d7f77a8af83,
                    0,
                ],
            ),
        ] {
            let m = VerticalModel::new(params).unwrap();
            let k = ackermann(&m.a, &m.b, [-0.5, -0.6, -0.7, 0.0]).unwrap();
            assert_eq!(bits(&k), want, "{k}");
        }
    }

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
