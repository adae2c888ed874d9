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
/// starts at or after it. A report gives the pose the sender believes it is
/// at when it sends ([`Scene::believed`](crate::scene::Scene), its own
/// navigation's estimate) and its believed velocity over ground over the
/// step before (the difference of its believed positions over `dt`; zero at
/// the first step). Range, travel time and loss are the true geometry's.
#[derive(Debug, Clone)]
pub struct Modem {
    channel: Arc<Channel>,
    rng: ChaCha8Rng,
    next_slot: u64,
    next_step: u64,
    /// The target's believed position at the last step, for its velocity.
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
        let truth = &look.scene.poses[from];
        let range_m = (truth.x_m - own.x_m).hypot(truth.y_m - own.y_m);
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
            let p = &look.scene.believed[from];
            let report = Report {
                from,
                t_s,
                x_m: p.x_m,
                y_m: p.y_m,
                psi_rad: p.psi_rad,
                vx_mps: velocity.0,
                vy_mps: velocity.1,
                z_m: p.z_m,
            };
            self.in_flight
                .push_back((c.arrival_s(t_s, range_m), report));
        }
    }
}

impl Modem {
    /// The step's slots and the reports that arrive in it, into `out`'s
    /// reports and tally (not its delivery flag: a fused follower's sonar
    /// owns that).
    pub fn hear(&mut self, look: &Look<'_>, out: &mut Measurements) {
        let scene = look.scene;
        let (t_s, dt_s) = (scene.t_s, scene.dt_s);
        let step = (t_s / dt_s).round() as u64;
        let target = look.target.map(|t| {
            let p = &scene.believed[t.id];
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
    }
}

impl Sensor for Modem {
    /// Listens every step (delivered, with the step's reports, possibly none).
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        self.hear(look, out);
        out.delivered = true;
        out.t_s = look.scene.t_s;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{State, VehicleState};
    use crate::modem::{FrameErrorCurve, ModemParams};
    use crate::scene::Scene;
    use crate::sensor::TargetTruth;

    const DT: f64 = 0.0625;

    fn pose(x_m: f64, y_m: f64) -> Pose {
        VehicleState {
            x_m,
            y_m,
            ..Default::default()
        }
        .pose()
    }

    /// Vehicle 1 listening to its target, vehicle 0, for `steps` steps (both
    /// still), with what it delivered at each step.
    fn listen(modem: &mut Modem, poses: &[Pose], steps: u64) -> Vec<Measurements> {
        let mut out = Vec::new();
        let mut m = Measurements::default();
        modem.prepare(poses.len() - 1, &mut m);
        for s in 0..steps {
            let scene = Scene::scanned(poses, s as f64 * DT, DT);
            let target = Some(TargetTruth {
                id: 0,
                contact: Contact::between(&poses[1], &poses[0]),
                in_view: true,
            });
            m.clear();
            modem.sense(
                &Look {
                    me: 1,
                    scene: &scene,
                    target,
                },
                &mut m,
            );
            out.push(m.clone());
        }
        out
    }

    fn channel(p: ModemParams, broadcasters: Vec<VehicleId>) -> Arc<Channel> {
        Arc::new(Channel::new(&p, broadcasters))
    }

    #[test]
    fn a_report_arrives_after_airtime_and_range_over_c_by_hand() {
        // 750 m apart, c = 1500 m/s: 0.5 s of travel; rate 1, one 64-byte
        // frame: 2.048 s on the air; no loss. Sent at 0 s, whole at 2.548 s,
        // delivered at the first step starting after it: step 41 (2.5625 s).
        let p = ModemParams {
            frame_error: crate::modem::FrameErrorSpec {
                range_m: vec![0.0],
                probability: vec![0.0],
            },
            ..ModemParams::default()
        };
        let mut modem = Modem::new(channel(p, vec![0, 1]), 7, 1);
        let got = listen(&mut modem, &[pose(750.0, 0.0), pose(0.0, 0.0)], 300);
        let delivered: Vec<(usize, f64)> = got
            .iter()
            .enumerate()
            .flat_map(|(s, m)| m.reports.iter().map(move |r| (s, r.t_s)))
            .collect();
        // Slots of 4 s: the target's are 0, 8, 16 s (steps 0, 128, 256).
        assert_eq!(delivered, [(41, 0.0), (169, 8.0), (297, 16.0)]);
        // It sends its own report in slot 1 (step 64) and slot 3 (step 192).
        let sent: Vec<usize> = (0..300).filter(|&s| got[s].modem.bytes_sent > 0).collect();
        assert_eq!(sent, [64, 192]);
        let heard: Vec<usize> = (0..300)
            .filter(|&s| got[s].modem.packets_heard > 0)
            .collect();
        assert_eq!(heard, [0, 128, 256]);
        let r = got[41].reports[0];
        assert_eq!((r.from, r.x_m, r.y_m), (0, 750.0, 0.0));
    }

    #[test]
    fn the_loss_rate_over_many_packets_matches_the_curve() {
        // A 257-byte report fills two 256-byte frames at rate 5; at 1500 m
        // the default curve gives FER 0.3, so a report is lost with
        // 1 - 0.7^2 = 0.51. One slot per step, 40 000 packets: the fraction
        // lost is within 4 sigma = 4 sqrt(0.51 0.49 / 40000) = 0.01.
        let p = ModemParams {
            rate: 5,
            message_bytes: 257,
            slot_s: DT,
            ..ModemParams::default()
        };
        // Only the target broadcasts.
        let c = channel(p, vec![0]);
        assert_eq!(c.frames, 2);
        assert!((c.frame_error.at(1500.0) - 0.3).abs() < 1e-15);
        let expected = c.loss_probability(1500.0);
        assert!((expected - 0.51).abs() < 1e-12);
        let n = 40_000;
        let mut modem = Modem::new(Arc::clone(&c), 2005, 1);
        let got = listen(&mut modem, &[pose(1500.0, 0.0), pose(0.0, 0.0)], n);
        let heard: u64 = got.iter().map(|m| m.modem.packets_heard).sum();
        let lost: u64 = got.iter().map(|m| m.modem.packets_lost).sum();
        assert_eq!(heard, n);
        let frac = lost as f64 / n as f64;
        let sigma = (expected * (1.0 - expected) / n as f64).sqrt();
        assert!(
            (frac - expected).abs() < 4.0 * sigma,
            "{frac} vs {expected}"
        );
        // Every decoded report whose arrival (0.77 s of airtime and 1 s of
        // travel after it was sent) falls within the run is delivered, once.
        let last_s = (n - 1) as f64 * DT;
        let deliverable = (0..n as usize)
            .filter(|&s| got[s].modem.packets_lost == 0)
            .filter(|&s| c.arrival_s(s as f64 * DT, 1500.0) <= last_s)
            .count();
        let delivered: usize = got.iter().map(|m| m.reports.len()).sum();
        assert_eq!(delivered, deliverable);
    }

    #[test]
    fn the_same_seed_loses_the_same_packets_and_another_does_not() {
        let p = ModemParams {
            slot_s: 0.0625,
            ..ModemParams::default()
        };
        let lost = |seed| {
            let mut modem = Modem::new(channel(p.clone(), vec![0]), seed, 1);
            listen(&mut modem, &[pose(1500.0, 0.0), pose(0.0, 0.0)], 2000)
                .iter()
                .map(|m| m.modem.packets_lost)
                .collect::<Vec<_>>()
        };
        assert_eq!(lost(1), lost(1));
        assert_ne!(lost(1), lost(2));
    }

    #[test]
    fn an_ideal_channel_delivers_every_step_at_once() {
        let mut modem = Modem::new(Arc::new(Channel::ideal(vec![0], DT)), 1, 1);
        let got = listen(&mut modem, &[pose(30.0, 4.0), pose(0.0, 0.0)], 50);
        for (s, m) in got.iter().enumerate() {
            assert_eq!(m.reports.len(), 1);
            assert_eq!(m.reports[0].t_s, s as f64 * DT);
        }
        assert_eq!(
            FrameErrorCurve::constant(0.0).at(1e9),
            Channel::ideal(vec![0], DT).loss_probability(1e9)
        );
    }
}
