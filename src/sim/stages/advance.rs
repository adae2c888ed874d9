//! Stage 5, advance: every vehicle's state moves by one step under its input,
//! through the integrator, in the water's current; then its pose (and, when a
//! slot needs it, its velocity over ground) for the next step. A vehicle with
//! propulsion advances its speed with its other states, under the step's
//! thrust ([`WithSurge`]), and records the thrust's work over the step.

use rayon::prelude::*;

use crate::model::{Dynamics, Input, Pose, Propelled, State, SurgeState, WithSurge};
use crate::ocean::CurrentField;

use super::super::integrator::{Integrator, Motion};
use super::super::observer::Telemetry;
use super::super::schedule;
use super::super::{Vehicle, World};

impl<D: Dynamics> World<D> {
    /// Advances every vehicle from its state at the start of the step at `t_s`
    /// (`motion.start_states`, posed at `motion.start_poses`) into
    /// `motion.states` and `motion.poses`; returns whether every new state is
    /// one its vehicle can be in ([`Dynamics::admits`]).
    pub(in crate::sim) fn advance(&mut self, t_s: f64) -> bool {
        let step = self.step_at(t_s);
        if self.derived.physical {
            return self.advance_physical(step);
        }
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

    /// What every vehicle's advance from `t_s` shares.
    fn step_at(&self, t_s: f64) -> Step {
        Step {
            scheme: self.integrator,
            current: self.current,
            t_s,
            dt_s: self.clock.dt_s,
            t_next_s: self.clock.time_at(self.clock.step + 1),
            velocities: self.derived.needs_velocity,
        }
    }

    /// [`World::advance`] in a world with physical actuators: vehicles with
    /// propulsion advance their speed with their state.
    fn advance_physical(&mut self, step: Step) -> bool {
        let (vehicles, inputs) = (&mut self.vehicles, &self.inputs);
        let telemetry = &mut self.telemetry;
        let m = &mut self.motion;
        let n = m.states.len();
        let (start, start_poses) = (&m.start_states, &m.start_poses);
        let one = |i: usize, v: &mut Vehicle<D>, out: Out<'_, D::State>| {
            let from = (&start[i], &start_poses[i]);
            step.propelled(v, &inputs[i], from, out);
        };
        if schedule::parallel(n) {
            vehicles
                .par_iter_mut()
                .zip(m.states.par_iter_mut())
                .zip(m.lags.par_iter_mut())
                .zip(m.poses.par_iter_mut())
                .zip(m.velocities.par_iter_mut())
                .zip(telemetry.par_iter_mut())
                .enumerate()
                .with_min_len(schedule::min_len(n))
                .for_each(|(i, (((((v, s), lag), pose), velocity), tel))| {
                    one(
                        i,
                        v,
                        Out {
                            s,
                            lag,
                            pose,
                            velocity,
                            tel,
                        },
                    );
                });
        } else {
            let each = vehicles
                .iter_mut()
                .zip(&mut m.states)
                .zip(&mut m.lags)
                .zip(&mut m.poses)
                .zip(&mut m.velocities)
                .zip(telemetry.iter_mut());
            for (i, (((((v, s), lag), pose), velocity), tel)) in each.enumerate() {
                one(
                    i,
                    v,
                    Out {
                        s,
                        lag,
                        pose,
                        velocity,
                        tel,
                    },
                );
            }
        }
        vehicles.iter().zip(&m.states).all(|(v, s)| v.admits(s))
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

    /// One vehicle's advance in a world with physical actuators: with
    /// propulsion, the body and its speed together under the step's thrust.
    #[inline]
    fn propelled<D: Dynamics>(
        &self,
        vehicle: &mut Vehicle<D>,
        input: &Input,
        (state, start_pose): (&D::State, &Pose),
        out: Out<'_, D::State>,
    ) {
        let Some(p) = &mut vehicle.propulsion else {
            let from = (state, start_pose);
            self.one(vehicle, input, from, out.s, out.lag, out.pose, out.velocity);
            return;
        };
        let surge = p.surge;
        let model = WithSurge {
            body: &vehicle.dynamics,
            surge: &surge,
            thrust_n: p.thrust_n,
        };
        let from = Propelled {
            body: *state,
            surge: SurgeState {
                u_mps: p.speed_mps,
                run_m: 0.0,
            },
        };
        let mut lag = Propelled {
            body: *out.lag,
            surge: p.lag,
        };
        let motion = Motion {
            state: &from,
            pose: start_pose,
            lag: &mut lag,
        };
        let new = self
            .scheme
            .advance(&model, &self.current, (self.t_s, self.dt_s), input, motion);
        *out.s = new.body;
        *out.lag = lag.body;
        p.lag = lag.surge;
        p.speed_mps = new.surge.u_mps;
        out.tel.thrust_work_j = p.thrust_n * new.surge.run_m;
        *out.pose = out.s.pose();
        if self.velocities {
            let pose = &*out.pose;
            let c = self.current.at(pose.x_m, pose.y_m, self.t_next_s);
            *out.velocity = model.velocity_over_ground(&new, pose, input, c);
        }
    }
}
