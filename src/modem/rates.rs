//! The WHOI Micro-Modem's packet rates: frames per packet, bytes per frame
//! and burst rate (Freitag et al., "The WHOI Micro-Modem: an acoustic
//! communications and navigation system for multiple platforms", OCEANS
//! 2005; burst rates from the Micro-Modem documentation, acomms.whoi.edu).
//!
//! The burst rate is the user data of a full packet over the time the packet
//! takes, so a packet of `k` frames of `b` bytes is on the air for
//! `8 k b / burst_bps` seconds.

/// One packet rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rate {
    /// Frames in a full packet.
    pub frames: u32,
    /// Bytes in a frame.
    pub frame_bytes: u32,
    /// Burst rate, bit/s.
    pub burst_bps: f64,
}

/// Rates 0 to 5: rate 0 is FH-FSK, the others PSK with less coding as the
/// rate rises.
pub const RATES: [Rate; 6] = [
    Rate {
        frames: 1,
        frame_bytes: 32,
        burst_bps: 80.0,
    },
    Rate {
        frames: 3,
        frame_bytes: 64,
        burst_bps: 250.0,
    },
    Rate {
        frames: 3,
        frame_bytes: 64,
        burst_bps: 500.0,
    },
    Rate {
        frames: 2,
        frame_bytes: 256,
        burst_bps: 1200.0,
    },
    Rate {
        frames: 2,
        frame_bytes: 256,
        burst_bps: 1300.0,
    },
    Rate {
        frames: 8,
        frame_bytes: 256,
        burst_bps: 5300.0,
    },
];

impl Rate {
    /// Rate `index` (0 to 5), if there is one.
    pub fn of(index: u32) -> Option<Rate> {
        RATES.get(index as usize).copied()
    }

    /// The most a packet carries, bytes: `frames frame_bytes`.
    pub fn capacity_bytes(&self) -> u32 {
        self.frames * self.frame_bytes
    }

    /// The frames a message of `bytes` fills, `ceil(bytes / frame_bytes)`, or
    /// None when it is larger than a packet (refused: a report is never split
    /// over packets).
    pub fn frames_for(&self, bytes: u32) -> Option<u32> {
        let k = bytes.div_ceil(self.frame_bytes);
        (bytes > 0 && k <= self.frames).then_some(k)
    }

    /// Time on the air of `frames` whole frames, s: `8 frames frame_bytes / burst_bps`.
    pub fn airtime_s(&self, frames: u32) -> f64 {
        8.0 * f64::from(frames * self.frame_bytes) / self.burst_bps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_of_the_issue_and_its_airtimes_by_hand() {
        let frames: Vec<u32> = RATES.iter().map(|r| r.frames).collect();
        let bytes: Vec<u32> = RATES.iter().map(|r| r.frame_bytes).collect();
        assert_eq!(frames, [1, 3, 3, 2, 2, 8]);
        assert_eq!(bytes, [32, 64, 64, 256, 256, 256]);
        // Rate 0: 32 bytes = 256 bits at 80 bit/s = 3.2 s.
        assert_eq!(Rate::of(0).unwrap().airtime_s(1), 3.2);
        // Rate 1: one 64-byte frame, 512 bits at 250 bit/s = 2.048 s.
        assert_eq!(Rate::of(1).unwrap().airtime_s(1), 2.048);
        // Rate 5: a full packet, 8 x 256 x 8 = 16384 bits at 5300 bit/s.
        assert!((Rate::of(5).unwrap().airtime_s(8) - 16384.0 / 5300.0).abs() < 1e-15);
        assert!(Rate::of(6).is_none());
    }

    #[test]
    fn messages_fill_whole_frames_and_larger_than_a_packet_are_refused() {
        let r1 = Rate::of(1).unwrap();
        assert_eq!(r1.frames_for(1), Some(1));
        assert_eq!(r1.frames_for(64), Some(1));
        assert_eq!(r1.frames_for(65), Some(2));
        assert_eq!(r1.frames_for(192), Some(3));
        assert_eq!(r1.frames_for(193), None);
        assert_eq!(r1.frames_for(0), None);
        assert_eq!(Rate::of(0).unwrap().frames_for(33), None);
        assert_eq!(r1.capacity_bytes(), 192);
    }
}
