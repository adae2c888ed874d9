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

use crate::model::Dynamics;

use super::World;
use super::schedule;

impl<D: Dynamics> World<D> {
    /// Stages 1 to 4 of every vehicle (sense and estimate unless a caller has
    /// run them, then command and actuate) and the record of what was
    /// computed. `PHYSICAL`: some vehicle's actuators have dynamics, which
    /// are advanced, and the commands are recorded; without, the step is the
    /// appendix's, with nothing of the actuators' dynamics in it.
    pub(in crate::sim) fn run_stages<const PHYSICAL: bool>(&mut self, t_s: f64) {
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
        let believes = self.derived.believes;
        schedule::each3(
            &mut self.vehicles,
            &mut self.inputs,
            &mut self.telemetry,
            |first, vehicles, inputs, telemetry| {
                let poses = &scene.poses[first..first + vehicles.len()];
                let each = vehicles.iter_mut().zip(poses).zip(inputs).zip(telemetry);
                for (k, (((v, own), input), tel)) in each.enumerate() {
                    let me = first + k;
                    let belief = &scene.believed[me];
                    if !sensed {
                        sense::run(me, own, v, &scene);
                        estimate::run(belief, v, &scene);
                    }
                    command::run(me, belief, v, &scene);
                    if PHYSICAL {
                        actuate::physical(v, input);
                        observe::record_commands(v, tel);
                    } else {
                        actuate::run(v, input);
                    }
                    observe::record(own, v, input, &scene, velocities, tel);
                    if believes {
                        observe::record_belief(belief, v, tel);
                    }
                }
            },
        );
    }
}
