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

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::model::Model;

use super::pilot::Fault;

use super::Arena;
use super::schedule;

impl<M: Model> Arena<M> {
    /// Stages 1 to 4 of every vehicle (sense and estimate unless a caller has
    /// run them, then command and actuate) and the record of what was
    /// computed; a world with physical actuators records the commands too.
    /// Returns the first vehicle (by id) whose controller failed, with why.
    pub(in crate::sim) fn run_stages(&mut self, t_s: f64) -> Option<(usize, Fault)> {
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
        let faults = Faults::default();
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
                if let Err(f) = command::run(me, belief, v, &scene) {
                    faults.note(me, f);
                }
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
        faults.first()
    }
}

/// The controllers' faults of a step, from every core: the first by vehicle
/// id is kept (so that the one reported does not depend on the threads).
#[derive(Default)]
struct Faults {
    any: AtomicBool,
    first: Mutex<Option<(usize, Fault)>>,
}

impl Faults {
    fn note(&self, vehicle: usize, f: Fault) {
        self.any.store(true, Ordering::Relaxed);
        let mut first = self.first.lock().unwrap_or_else(|e| e.into_inner());
        if first.as_ref().is_none_or(|(v, _)| vehicle < *v) {
            *first = Some((vehicle, f));
        }
    }

    #[inline]
    fn first(self) -> Option<(usize, Fault)> {
        if !self.any.load(Ordering::Relaxed) {
            return None;
        }
        self.first.into_inner().unwrap_or_else(|e| e.into_inner())
    }
}
