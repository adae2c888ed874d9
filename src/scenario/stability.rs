//! Whether a scenario's step is within its integrator's stability limit for
//! its vehicles' poles (`shoal check` warns when it is not).

use nalgebra::{Matrix2, Matrix3, RowVector3};

use crate::control::{SlidingModeHeading, has_no_sway};
use crate::formation::SlotFrame;
use crate::sim::Integrator;

use super::{Scenario, VehicleSpec};

/// A vehicle whose poles the scenario's step is too long for.
///
/// The poles are those of its closed loop, linearised: the sway-yaw-heading
/// model `x' = A x + B delta` (state `[v, r, psi]`; `[r, psi]` for a model
/// without sway) under the rudder law
/// `delta = K x` of its pilot,
/// - the thesis's follower law (Eq. 49), `delta = -k_b B_err + k_r r`, with
///   the bearing error falling as the heading rises (`dB/dpsi = -1`), no
///   saturation: `K = [0, k_r, k_b]`;
/// - the sliding-mode autopilot (Eqs. 32-36) inside its boundary layer
///   (`tanh(s) = s`): `delta = -k2 r - (eta / phi) (S2 (r_com - r) + S3 psi_err)`
///   with `dpsi_err/dpsi = -1`: `K = [0, (eta / phi) S2 - k2, (eta / phi) S3]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepTooLong {
    /// The vehicle.
    pub vehicle: String,
    /// The scenario's step, s.
    pub dt_s: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// The longest stable step for its poles, s.
    pub limit_s: f64,
    /// The closed-loop poles that set it (re, im), rad/s.
    pub poles: Vec<(f64, f64)>,
}

impl std::fmt::Display for StepTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let poles: Vec<String> = self
            .poles
            .iter()
            .map(|&(re, im)| {
                if im == 0.0 {
                    format!("{re:.3}")
                } else {
                    format!("{re:.3}{im:+.3}i")
                }
            })
            .collect();
        write!(
            f,
            "a step of {} s is beyond the {} scheme's stability limit of {:.3} s for vehicle '{}' (poles {} rad/s): the run will blow up; use a shorter simulation.dt_s or integrator = \"rk4\"",
            self.dt_s,
            self.integrator.name(),
            self.limit_s,
            self.vehicle,
            poles.join(", ")
        )
    }
}

/// Vehicle `v`'s linearised closed-loop poles (re, im), rad/s (None when its
/// model or autopilot does not build: validation reports that).
pub fn closed_loop_poles(v: &VehicleSpec) -> Option<Vec<(f64, f64)>> {
    let (a, b) = v.heading_plant()?;
    let k = match &v.follow {
        Some(f) if f.frame == SlotFrame::Follower => {
            RowVector3::new(0.0, f.yaw_rate_gain, f.bearing_gain)
        }
        _ => {
            let p = v.autopilot.unwrap_or_default();
            let ap = SlidingModeHeading::design(&a, &b, &p).ok()?;
            let g = ap.eta / ap.phi();
            RowVector3::new(0.0, g * ap.s[1] - ap.k[1], g * ap.s[2])
        }
    };
    let closed: Matrix3<f64> = a + b * k;
    // A plant without sway: its sway row is zero, a pole at 0 that is no
    // mode of the vehicle; the poles are those of [r, psi].
    let eigenvalues = if has_no_sway(&a, &b) {
        let yaw: Matrix2<f64> = closed.fixed_view::<2, 2>(1, 1).into_owned();
        yaw.complex_eigenvalues()
            .iter()
            .copied()
            .collect::<Vec<_>>()
    } else {
        closed.complex_eigenvalues().iter().copied().collect()
    };
    Some(eigenvalues.iter().map(|z| (z.re, z.im)).collect())
}

/// Every vehicle whose closed-loop poles the step is too long for.
pub fn step_too_long(sc: &Scenario) -> Vec<StepTooLong> {
    let (dt, scheme) = (sc.simulation.dt_s, sc.simulation.integrator);
    sc.vehicles
        .iter()
        .filter_map(|(name, v)| {
            let poles = closed_loop_poles(v)?;
            let limit_s = scheme.stable_step_s(&poles);
            (dt > limit_s).then(|| StepTooLong {
                vehicle: name.clone(),
                dt_s: dt,
                integrator: scheme,
                limit_s,
                poles,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis() -> Scenario {
        let p = super::super::preset("thesis").unwrap();
        super::super::load(p.toml, "preset thesis", "thesis", &[])
            .unwrap()
            .scenario
    }

    #[test]
    fn the_thesis_step_is_stable_and_its_follower_sets_the_limit() {
        let mut sc = thesis();
        assert!(step_too_long(&sc).is_empty());
        // The follower's yaw-rate feedback (k_r = 10 through B2 = -1.14) is
        // its fastest pole, near -12.6 rad/s: lagged Euler is stable below
        // about 1 / 12.6 = 0.08 s.
        let f = closed_loop_poles(&sc.vehicles["follower"]).unwrap();
        let fastest = f.iter().map(|p| p.0).fold(0.0, f64::min);
        assert!(fastest < -10.0 && fastest > -15.0, "{f:?}");
        sc.simulation.dt_s = 0.25;
        let w = step_too_long(&sc);
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].vehicle, "follower");
        assert!(
            w[0].limit_s > 0.05 && w[0].limit_s < 0.1,
            "{}",
            w[0].limit_s
        );
        // RK4 allows a longer step.
        sc.simulation.integrator = Integrator::Rk4;
        let h = Integrator::Rk4.stable_step_s(&f);
        assert!(h > w[0].limit_s * 2.0);
    }
}
