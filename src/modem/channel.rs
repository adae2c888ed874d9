//! The shared channel: a TDMA schedule, the time a packet takes to send and
//! to travel, and the chance it is lost.
//!
//! ```text
//! slot k starts at k slot_s, sent by broadcaster k mod N, in the first step
//!   at or after its start (step ceil(k slot_s / dt))
//! arrival    = t_sent + airtime_s + range / c          (range when sent)
//! P(lost)    = 1 - (1 - FER(range))^frames             (frames lost independently)
//! utilisation = airtime_s / slot_s                      (every slot is used)
//! ```
//!
//! Slots do not overlap as long as `slot_s >= airtime_s` (validated); a slot
//! shorter than airtime plus the longest travel time lets packets overlap at a
//! distant receiver, which this model does not penalise.

use crate::spatial::VehicleId;

use super::{FrameErrorSpec, ModemParams, Rate};

/// Frame error probability against range: linear between the table's points,
/// held beyond its ends.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameErrorCurve {
    points: Vec<(f64, f64)>,
}

impl FrameErrorCurve {
    /// The curve of a validated table (ranges increasing, probabilities 0..1).
    pub fn new(spec: &FrameErrorSpec) -> FrameErrorCurve {
        FrameErrorCurve {
            points: spec
                .range_m
                .iter()
                .copied()
                .zip(spec.probability.iter().copied())
                .collect(),
        }
    }

    /// The same probability at every range.
    pub fn constant(p: f64) -> FrameErrorCurve {
        FrameErrorCurve {
            points: vec![(0.0, p)],
        }
    }

    /// The probability at `range_m`.
    pub fn at(&self, range_m: f64) -> f64 {
        let p = &self.points;
        let i = p.partition_point(|&(r, _)| r <= range_m);
        if i == 0 {
            return p[0].1;
        }
        if i == p.len() {
            return p[i - 1].1;
        }
        let ((r0, p0), (r1, p1)) = (p[i - 1], p[i]);
        p0 + (p1 - p0) * (range_m - r0) / (r1 - r0)
    }
}

/// The channel every broadcaster shares.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The broadcasters, in slot order.
    pub broadcasters: Vec<VehicleId>,
    /// Slot length, s.
    pub slot_s: f64,
    /// Speed of sound, m/s.
    pub sound_speed_mps: f64,
    /// Bytes of one report.
    pub message_bytes: u32,
    /// Frames a report fills.
    pub frames: u32,
    /// Time a report's packet is on the air, s.
    pub airtime_s: f64,
    /// Frame error against range.
    pub frame_error: FrameErrorCurve,
}

impl Channel {
    /// The channel of validated parameters and these broadcasters.
    pub fn new(p: &ModemParams, broadcasters: Vec<VehicleId>) -> Channel {
        let rate = Rate::of(p.rate).expect("validated rate");
        let frames = rate.frames_for(p.message_bytes).expect("validated size");
        Channel {
            broadcasters,
            slot_s: p.slot_s,
            sound_speed_mps: p.sound_speed_mps,
            message_bytes: p.message_bytes,
            frames,
            airtime_s: rate.airtime_s(frames),
            frame_error: FrameErrorCurve::new(&p.frame_error),
        }
    }

    /// A channel with no airtime, no travel time and no loss (the ideal
    /// sensor's equal, for tests).
    pub fn ideal(broadcasters: Vec<VehicleId>, slot_s: f64) -> Channel {
        Channel {
            broadcasters,
            slot_s,
            sound_speed_mps: f64::INFINITY,
            message_bytes: 32,
            frames: 1,
            airtime_s: 0.0,
            frame_error: FrameErrorCurve::constant(0.0),
        }
    }

    /// Who sends in slot `k`: broadcaster `k mod N`.
    #[inline]
    pub fn owner(&self, k: u64) -> VehicleId {
        self.broadcasters[(k % self.broadcasters.len() as u64) as usize]
    }

    /// The step in which slot `k` is sent: the first at or after its start,
    /// `ceil(k slot_s / dt)` (to within 1e-9 of a step, so that a slot that is
    /// a whole number of steps starts on its step).
    #[inline]
    pub fn slot_step(&self, k: u64, dt_s: f64) -> u64 {
        (k as f64 * self.slot_s / dt_s - 1e-9).ceil().max(0.0) as u64
    }

    /// Travel time over `range_m`, s: `range / c`.
    #[inline]
    pub fn delay_s(&self, range_m: f64) -> f64 {
        range_m / self.sound_speed_mps
    }

    /// When a packet sent at `t_s` to a receiver `range_m` away has arrived
    /// whole, s: `t + airtime + range / c`.
    #[inline]
    pub fn arrival_s(&self, t_s: f64, range_m: f64) -> f64 {
        t_s + self.airtime_s + self.delay_s(range_m)
    }

    /// The chance a report is lost at `range_m`: `1 - (1 - FER)^frames`.
    pub fn loss_probability(&self, range_m: f64) -> f64 {
        1.0 - (1.0 - self.frame_error.at(range_m)).powi(self.frames as i32)
    }

    /// Share of the time the channel carries a packet: `airtime / slot`.
    pub fn utilisation(&self) -> f64 {
        (self.airtime_s / self.slot_s).min(1.0)
    }

    /// Packets broadcaster number `index` (in slot order) sends in the first
    /// `steps` steps of `dt_s`.
    pub fn packets_sent(&self, index: usize, steps: u64, dt_s: f64) -> u64 {
        let n = self.broadcasters.len() as u64;
        // Slots sent before step `steps`: k with slot_step(k) < steps.
        let mut slots = ((steps as f64 * dt_s / self.slot_s) + 1.0).floor() as u64 + 1;
        while slots > 0 && self.slot_step(slots - 1, dt_s) >= steps {
            slots -= 1;
        }
        let i = index as u64;
        if slots > i {
            (slots - i).div_ceil(n)
        } else {
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(n: usize, slot_s: f64) -> Channel {
        Channel::new(
            &ModemParams {
                slot_s,
                ..ModemParams::default()
            },
            (0..n).collect(),
        )
    }

    #[test]
    fn slots_go_round_the_broadcasters_in_order() {
        let c = Channel {
            broadcasters: vec![3, 0, 7],
            ..channel(3, 4.0)
        };
        let owners: Vec<_> = (0..7).map(|k| c.owner(k)).collect();
        assert_eq!(owners, [3, 0, 7, 3, 0, 7, 3]);
        // 4 s slots on 0.0625 s steps: slot k in step 64 k; 0.1 s slots:
        // slot 1 starts at 0.1 s, inside step 1 (0.0625..0.125), sent at step 2.
        assert_eq!(c.slot_step(5, 0.0625), 320);
        let short = channel(3, 0.1);
        assert_eq!(short.slot_step(1, 0.0625), 2);
        assert_eq!(short.slot_step(5, 0.0625), 8);
    }

    #[test]
    fn delay_airtime_and_loss_by_hand() {
        let c = channel(2, 4.0);
        // 32-byte report at rate 1: one 64-byte frame, 2.048 s.
        assert_eq!((c.frames, c.airtime_s), (1, 2.048));
        assert_eq!(c.delay_s(750.0), 0.5);
        assert_eq!(c.arrival_s(10.0, 750.0), 12.548);
        // Default curve: 0.05 at 0 m, 0.1 at 1 km: 0.075 at 500 m.
        assert!((c.frame_error.at(500.0) - 0.075).abs() < 1e-15);
        assert_eq!(c.frame_error.at(-1.0), 0.05);
        assert_eq!(c.frame_error.at(1e6), 1.0);
        assert_eq!(c.frame_error.at(2000.0), 0.5);
        // Two frames at 1 km: 1 - 0.9^2.
        let two = Channel {
            frames: 2,
            ..c.clone()
        };
        assert!((two.loss_probability(1000.0) - 0.19).abs() < 1e-15);
        assert!((c.utilisation() - 0.512).abs() < 1e-15);
    }

    #[test]
    fn packets_sent_count_the_slots_each_owns() {
        let c = channel(3, 4.0);
        // 100 s at 0.0625: steps 0..1600; slots at steps 0, 64, .. 1536:
        // 25 slots (k = 0..24), owners 0,1,2,...: 9, 8, 8.
        let by_hand: Vec<u64> = (0..3).map(|i| c.packets_sent(i, 1600, 0.0625)).collect();
        assert_eq!(by_hand, [9, 8, 8]);
        // Against a count of the schedule itself.
        for steps in [0, 1, 64, 65, 1000, 1601] {
            for i in 0..3 {
                let counted = (0..200)
                    .filter(|&k| c.slot_step(k, 0.0625) < steps && c.owner(k) == i)
                    .count() as u64;
                assert_eq!(c.packets_sent(i, steps, 0.0625), counted, "{steps} {i}");
            }
        }
    }
}
