//! Stage 5, advance: every vehicle's state moves by one step under its input,
//! through the integrator, in the water's current; then its pose (and, when a
//! slot needs it, its velocity over ground) for the next step.

use rayon::prelude::*;

use crate::model::{Dynamics, Input, Pose, State};
use crate::ocean::CurrentField;

use super::super::integrator::{Integrator, Motion};
use super::super::schedule;
use super::super::{Vehicle, World};

impl<D: Dynamics> World<D> {
    /// Advances every vehicle from its state at the start of the step at `t_s`
    /// (`motion.start_states`, posed at `motion.start_poses`) into
    /// `motion.states` and `motion.poses`; returns whether every new state is
    /// one its vehicle can be in ([`Dynamics::admits`]).
    pub(in crate::sim) fn advance(&mut self, t_s: f64) -> bool {
        let dt_s = self.clock.dt_s;
        let step = Step {
            scheme: self.integrator,
            current: self.current,
            t_s,
            dt_s,
            t_next_s: self.clock.time_at(self.clock.step + 1),
            velocities: self.derived.needs_velocity,
        };
        let (vehicles, inputs) = (&self.vehicles, &self.inputs);
        let m = &mut self.motion;
        let n = m.states.len();
        let (start, start_poses) = (&m.start_states, &m.start_poses);
        if schedule::parallel(n) {
            m.states
                .par_iter_mut()
                .zip(m.lags.par_iter_mut())
                .zip(m.poses.par_iter_mut())
                .zip(m.velocities.par_iter_mut())
                .enumerate()
                .with_min_len(schedule::min_len(n))
                .for_each(|(i, (((s, lag), pose), v))| {
                    let from = (&start[i], &start_poses[i]);
                    step.one(&vehicles[i], &inputs[i], from, s, lag, pose, v);
                });
            vehicles
                .iter()
                .zip(&m.states)
                .all(|(v, s)| v.dynamics.admits(s))
        } else {
            // Every list cut to the vehicle count, so that the indexing below
            // needs no checks.
            let (vehicles, inputs) = (&vehicles[..n], &inputs[..n]);
            let (start, start_poses) = (&start[..n], &start_poses[..n]);
            let (states, lags) = (&mut m.states[..n], &mut m.lags[..n]);
            let (poses, velocities) = (&mut m.poses[..n], &mut m.velocities[..n]);
            let mut finite = true;
            for i in 0..n {
                let from = (&start[i], &start_poses[i]);
                let s = &mut states[i];
                step.one(
                    &vehicles[i],
                    &inputs[i],
                    from,
                    s,
                    &mut lags[i],
                    &mut poses[i],
                    &mut velocities[i],
                );
                finite &= vehicles[i].dynamics.admits(s);
            }
            finite
        }
    }
}

/// What every vehicle's advance shares.
#[derive(Clone, Copy)]
struct Step {
    scheme: Integrator,
    current: CurrentField,
    t_s: f64,
    dt_s: f64,
    t_next_s: f64,
    velocities: bool,
}

impl Step {
    /// One vehicle's advance from its state and pose `from` into `s` and `pose`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn one<D: Dynamics>(
        &self,
        vehicle: &Vehicle<D>,
        input: &Input,
        (state, start_pose): (&D::State, &Pose),
        s: &mut D::State,
        lag: &mut D::State,
        pose: &mut Pose,
        velocity: &mut (f64, f64),
    ) {
        let model = &vehicle.dynamics;
        let motion = Motion {
            state,
            pose: start_pose,
            lag,
        };
        *s = self
            .scheme
            .advance(model, &self.current, (self.t_s, self.dt_s), input, motion);
        *pose = s.pose();
        if self.velocities {
            let c = self.current.at(pose.x_m, pose.y_m, self.t_next_s);
            *velocity = model.velocity_over_ground(s, pose, input, c);
        }
    }
}
