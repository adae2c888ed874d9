//! A critically damped second-order reference model for an angle: the
//! commanded angle `psi_c` is followed by `psi_d` with
//!
//! ```text
//! psi_d'' + 2 omega psi_d' + omega^2 psi_d = omega^2 psi_c,   omega = 1 / T
//! ```
//!
//! the form of the heading reference model in T. I. Fossen's REMUS 100
//! autopilot (Python Vehicle Simulator, `vehicles/remus100.py`: `wn_d = 0.1`
//! rad/s, `zeta_d = 1`; *Handbook of Marine Craft Hydrodynamics and Motion
//! Control*, 2nd ed., 2021, on reference models). Fed a noisy command (a
//! heading from a sonar track, or a sonar bearing), it passes what changes
//! slower than `T` and rolls the rest off as `1 / (T s)^2`: a first-order
//! filter would leave a heading loop's rudder, which answers to the rate of
//! change of its command, with the noise's full bandwidth.
//!
//! The model is advanced exactly over a step of length `h` with the command
//! held (zero-order hold), from the transition matrix of its double pole at
//! `-omega`: `Phi = exp(-omega h) [[1 + omega h, h], [-omega^2 h, 1 - omega h]]`.
//! Angles are followed by their smallest signed difference, so the command
//! may wrap.

use crate::angle::ssa;

/// The model's step: its transition matrix and the command's effect.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Transition {
    /// The transition matrix over a step.
    phi: [[f64; 2]; 2],
    /// The command's effect over a step.
    gamma: [f64; 2],
}

impl Transition {
    fn new(time_constant_s: f64, dt_s: f64) -> Transition {
        let w = 1.0 / time_constant_s;
        let h = dt_s;
        let e = (-w * h).exp();
        let phi = [
            [e * (1.0 + w * h), e * h],
            [-e * w * w * h, e * (1.0 - w * h)],
        ];
        // Gamma = inv(A) (Phi - I) B, B = [0, omega^2].
        let gamma = [1.0 - phi[0][0], w * w * phi[0][1]];
        Transition { phi, gamma }
    }

    /// The change of the value and the new rate over a step from rate `r`,
    /// the command `u` ahead of the value.
    #[inline]
    fn step(&self, r: f64, u: f64) -> (f64, f64) {
        let (p, g) = (&self.phi, &self.gamma);
        (p[0][1] * r + g[0] * u, p[1][1] * r + g[1] * u)
    }
}

/// The reference model of one angle, and its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleReference {
    step: Transition,
    /// The angle and its rate (None: restart at the next command, at rest).
    state: Option<(f64, f64)>,
}

impl AngleReference {
    /// A model of time constant `time_constant_s` (> 0), stepped every `dt_s`.
    pub fn new(time_constant_s: f64, dt_s: f64) -> AngleReference {
        AngleReference {
            step: Transition::new(time_constant_s, dt_s),
            state: None,
        }
    }

    /// Forgets the state: the next command starts the model afresh.
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// The angle and its rate after a step toward `command_rad` (rad, rad/s).
    /// A restarted model starts at the command, at rest.
    #[inline]
    pub fn step(&mut self, command_rad: f64) -> (f64, f64) {
        let (angle, rate) = match self.state {
            None => (command_rad, 0.0),
            Some((a, r)) => {
                // In the model's own frame, centred on its angle now.
                let (da, r) = self.step.step(r, ssa(command_rad - a));
                (ssa(a + da), r)
            }
        };
        self.state = Some((angle, rate));
        (angle, rate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_follows_the_critically_damped_response_at_any_step() {
        // psi_d(t) = c (1 - (1 + w t) exp(-w t)) for a step c from rest.
        for dt in [0.0625, 0.01, 0.3] {
            let mut m = AngleReference::new(2.0, dt);
            m.step(0.0);
            let c = 0.3;
            for k in 1..=40 {
                let (a, r) = m.step(c);
                let (w, t) = (0.5, k as f64 * dt);
                let want = c * (1.0 - (1.0 + w * t) * (-w * t).exp());
                let want_rate = c * w * w * t * (-w * t).exp();
                assert!((a - want).abs() < 1e-14, "{dt} {k}: {a} {want}");
                assert!((r - want_rate).abs() < 1e-14, "{dt} {k}");
            }
        }
    }

    #[test]
    fn it_settles_on_the_command_across_the_wrap() {
        let mut m = AngleReference::new(1.0, 0.0625);
        m.step(3.1);
        let mut a = 0.0;
        for _ in 0..400 {
            a = m.step(-3.1).0;
        }
        // 3.1 to -3.1 is 0.083 rad the short way, through pi.
        assert!((a + 3.1).abs() < 1e-9, "{a}");
    }
}
