//! Stage 5, advance: every vehicle's state moves by one step under its input,
//! through the integrator, in the water's current; its model closes the
//! step's actuator account ([`Model::settle`]); then its pose (and, when a
//! slot needs it, its velocity over ground) for the next step, and the
//! record of what its actuators applied.

use crate::model::{Model, Pose, State};
use crate::ocean::CurrentField;

use super::super::Arena;
use super::super::integrator::{Integrator, Motion};
use super::super::observer::Telemetry;
use super::super::schedule;

impl<M: Model> Arena<M> {
    /// Advances every vehicle from its state at the start of the step at `t_s`
    /// (`motion.start_states`, posed at `motion.start_poses`) into
    /// `motion.states` and `motion.poses`; returns whether every new state is
    /// one its vehicle can be in ([`Model::admits`]).
    pub(in crate::sim) fn advance(&mut self, t_s: f64) -> bool {
        let step = Step {
            scheme: self.integrator,
            current: self.current,
            t_s,
            dt_s: self.clock.dt_s,
            t_next_s: self.clock.time_at(self.clock.step + 1),
            velocities: self.derived.needs_velocity,
        };
        let m = &mut self.motion;
        let (start, start_poses) = (&m.start_states[..], &m.start_poses[..]);
        let inputs = &self.inputs[..];
        let lanes = (
            &mut self.models[..],
            (
                &mut m.states[..],
                (
                    &mut m.lags[..],
                    (
                        &mut m.poses[..],
                        (&mut m.velocities[..], &mut self.telemetry[..]),
                    ),
                ),
            ),
        );
        schedule::each(
            lanes,
            |first, (models, (states, (lags, (poses, (velocities, telemetry)))))| {
                let n = models.len();
                let from = start[first..first + n]
                    .iter()
                    .zip(&start_poses[first..first + n]);
                let each = models
                    .iter_mut()
                    .zip(states.iter_mut())
                    .zip(lags.iter_mut())
                    .zip(poses.iter_mut())
                    .zip(velocities.iter_mut())
                    .zip(telemetry.iter_mut())
                    .zip(inputs[first..first + n].iter().zip(from));
                for ((((((model, s), lag), pose), velocity), tel), (input, from)) in each {
                    step.one(
                        model,
                        input,
                        from,
                        Out {
                            s,
                            lag,
                            pose,
                            velocity,
                            tel,
                        },
                    );
                }
            },
        );
        self.models
            .iter()
            .zip(&self.motion.states)
            .all(|(model, s)| model.admits(s))
    }
}

/// Where one vehicle's advance writes: its new state, its lagged-Euler
/// memory, its pose, its velocity over ground and its record.
struct Out<'a, S> {
    s: &'a mut S,
    lag: &'a mut S,
    pose: &'a mut Pose,
    velocity: &'a mut (f64, f64),
    tel: &'a mut Telemetry,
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
    /// One vehicle's advance from its state and pose `from` under `input`.
    #[inline(always)]
    fn one<M: Model>(
        &self,
        model: &mut M,
        input: &M::Input,
        (state, start_pose): (&M::State, &Pose),
        out: Out<'_, M::State>,
    ) {
        let motion = Motion {
            state,
            pose: start_pose,
            lag: out.lag,
        };
        let mut s = self
            .scheme
            .advance(model, &self.current, (self.t_s, self.dt_s), input, motion);
        model.settle(&mut s);
        *out.s = s;
        *out.pose = s.pose();
        let applied = model.applied(input, state);
        let tel = out.tel;
        tel.rudder_rad = applied.rudder_rad;
        tel.speed_mps = applied.speed_mps;
        tel.stern_rad = applied.stern_rad;
        tel.thrust_n = applied.thrust_n;
        tel.thrust_work_j = applied.thrust_work_j;
        if self.velocities {
            let pose = &*out.pose;
            let c = self.current.at(pose.x_m, pose.y_m, self.t_next_s);
            *out.velocity = model.velocity_over_ground(out.s, pose, input, c);
        }
    }
}
