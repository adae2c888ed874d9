//! The stages of a step, in order (see the [`sim`](super) module docs). Each
//! stage of one vehicle reads only the start-of-step scene and writes only that
//! vehicle's own parts, so the world can run them vehicle by vehicle, on all
//! cores for a fleet.

pub(super) mod actuate;
pub(super) mod advance;
pub(super) mod command;
pub(super) mod estimate;
pub(super) mod navigate;
pub(super) mod observe;
pub(super) mod sense;

use crate::model::Model;

use super::Arena;
use super::schedule;

impl<M: Model> Arena<M> {
    /// Stages 1 to 4 of every vehicle (sense and estimate unless a caller has
    /// run them, then command and actuate) and the record of what was
    /// computed; a world with physical actuators records the commands too.
    pub(in crate::sim) fn run_stages(&mut self, t_s: f64) {
        let sensed = self.sensed;
        if !sensed {
            self.neighbours.rebuild(&self.motion.poses);
        }
        let scene = self
            .neighbours
            .scene(&self.motion.poses, t_s, self.clock.dt_s)
            .with_obstacles(self.obstacles.as_deref())
            .believing(self.motion.believed(self.derived.navigated));
        let velocities = &self.motion.velocities;
        let states = &self.motion.states;
        let derived = self.derived;
        let seabed = self.seabed.as_deref();
        let lanes = (
            &mut self.vehicles[..],
            (
                &mut self.models[..],
                (&mut self.inputs[..], &mut self.telemetry[..]),
            ),
        );
        schedule::each(lanes, |first, (vehicles, (models, (inputs, telemetry)))| {
            let n = vehicles.len();
            let poses = &scene.poses[first..first + n];
            let states = &states[first..first + n];
            let each = vehicles
                .iter_mut()
                .zip(models.iter_mut())
                .zip(inputs.iter_mut())
                .zip(telemetry.iter_mut())
                .zip(poses.iter().zip(states));
            for (k, ((((v, model), input), tel), (own, state))) in each.enumerate() {
                let me = first + k;
                let belief = &scene.believed[me];
                if !sensed {
                    sense::run(me, own, v, &scene);
                    estimate::run(belief, v, &scene);
                }
                command::run(me, belief, v, &scene);
                *input = actuate::run(model, v, state);
                observe::record(own, v, &scene, velocities, tel);
                if derived.physical {
                    observe::record_commands(v, tel);
                }
                if derived.believes {
                    observe::record_belief(belief, v, tel);
                }
                if let Some(b) = seabed {
                    tel.altitude_m = b.altitude_m(own.x_m, own.y_m, own.z_m);
                }
            }
        });
    }
}
