//! A vehicle's modem: it sends its own report in its slots and hears the
//! others', and delivers its target's reports in the step they arrive.

use std::collections::VecDeque;
use std::sync::Arc;

use rand_chacha::ChaCha8Rng;

use crate::model::Pose;
use crate::sensor::{Contact, Look, Measurements, Report, Sensor};
use crate::sonar::noise::{sensor_rng, uniform};
use crate::spatial::VehicleId;

use super::Channel;

/// Reports in flight to one receiver at most (more are dropped, oldest first:
/// it takes slots shorter than a hundredth of the travel time).
const IN_FLIGHT: usize = 64;

/// A modem on one vehicle.
///
/// In each step it sends or hears the slots that start in it
/// ([`Channel::slot_step`]). A packet from another vehicle is decoded when
/// each of its frames survives a draw against the frame error at the range
/// when it was sent; its target's decoded reports wait until their arrival
/// time ([`Channel::arrival_s`]) and are delivered at the first step that
/// starts at or after it. A report gives the sender's pose at the step it
/// was sent and its velocity over ground over the step before (the
/// difference of its positions over `dt`; zero at the first step).
#[derive(Debug, Clone)]
pub struct Modem {
    channel: Arc<Channel>,
    rng: ChaCha8Rng,
    next_slot: u64,
    next_step: u64,
    /// The target's position at the last step, for its velocity.
    last_target: Option<(VehicleId, f64, f64)>,
    in_flight: VecDeque<(f64, Report)>,
}

impl Modem {
    /// The modem of vehicle `vehicle` on `channel`, its loss draws from the
    /// run's `seed` (stream `2^32 + vehicle`, apart from any sonar's).
    pub fn new(channel: Arc<Channel>, seed: u64, vehicle: usize) -> Modem {
        Modem {
            channel,
            rng: sensor_rng(seed, (1usize << 32) + vehicle),
            next_slot: 0,
            next_step: 0,
            last_target: None,
            in_flight: VecDeque::new(),
        }
    }

    /// The channel it shares.
    pub fn channel(&self) -> &Channel {
        &self.channel
    }

    /// Sends or hears slot `k`, sent at `t_s`.
    fn slot(&mut self, k: u64, look: &Look<'_>, velocity: (f64, f64), out: &mut Measurements) {
        let c = &*self.channel;
        let from = c.owner(k);
        if from == look.me {
            out.modem.bytes_sent += u64::from(c.message_bytes);
            return;
        }
        let own = look.own();
        let p = &look.scene.poses[from];
        let range_m = (p.x_m - own.x_m).hypot(p.y_m - own.y_m);
        let fer = c.frame_error.at(range_m);
        // One draw per frame, all drawn, so the stream does not depend on
        // which frame failed.
        let mut decoded = true;
        for _ in 0..c.frames {
            decoded &= uniform(&mut self.rng) >= fer;
        }
        out.modem.packets_heard += 1;
        if !decoded {
            out.modem.packets_lost += 1;
            return;
        }
        out.modem.bytes_received += u64::from(c.message_bytes);
        if look.target.is_some_and(|t| t.id == from) {
            if self.in_flight.len() == IN_FLIGHT {
                self.in_flight.pop_front();
            }
            let t_s = look.scene.t_s;
            let report = Report {
                from,
                t_s,
                x_m: p.x_m,
                y_m: p.y_m,
                psi_rad: p.psi_rad,
                vx_mps: velocity.0,
                vy_mps: velocity.1,
            };
            self.in_flight
                .push_back((c.arrival_s(t_s, range_m), report));
        }
    }
}

impl Sensor for Modem {
    /// Listens every step (delivered, with the step's reports, possibly none).
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        let scene = look.scene;
        let (t_s, dt_s) = (scene.t_s, scene.dt_s);
        let step = (t_s / dt_s).round() as u64;
        let target = look.target.map(|t| {
            let p = &scene.poses[t.id];
            (t.id, p.x_m, p.y_m)
        });
        let velocity = match (self.last_target, target) {
            (Some((a, x0, y0)), Some((b, x1, y1))) if a == b => {
                ((x1 - x0) / dt_s, (y1 - y0) / dt_s)
            }
            _ => (0.0, 0.0),
        };
        self.last_target = target;
        while self.next_step <= step {
            let k = self.next_slot;
            self.next_slot += 1;
            self.next_step = self.channel.slot_step(self.next_slot, dt_s);
            self.slot(k, look, velocity, out);
        }
        while let Some(&(arrival_s, report)) = self.in_flight.front()
            && arrival_s <= t_s
        {
            out.reports.push(report);
            self.in_flight.pop_front();
        }
        out.delivered = true;
        out.t_s = t_s;
    }

    /// It hears the whole fleet through the scene's poses, no neighbour queries.
    fn reach_m(&self) -> f64 {
        0.0
    }

    /// A modem has no field of view.
    fn in_view(&self, _truth: &Contact, _own: &Pose) -> bool {
        true
    }

    fn prepare(&mut self, _others: usize, out: &mut Measurements) {
        self.in_flight.reserve(IN_FLIGHT);
        out.reports.reserve(IN_FLIGHT);
    }
}
