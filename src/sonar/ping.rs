//! When a sonar pings.
//!
//! A ping's echoes from the maximum range return after the two-way travel time
//! `2 R_max / c`, so the rate is at most `c / (2 R_max)` (6.82 Hz at 110 m and
//! 1500 m/s). The effective rate is the smallest of that, the requested rate and
//! the step rate `1 / dt` (one ping per step at most). Ping `k` is due at
//! `k T`; it is sent in the first step that starts at or after that time, with the
//! geometry at the start of that step (a latency under one step).

/// The effective ping rate, Hz: `min(requested or infinity, c / (2 R_max), 1 / dt)`.
pub fn effective_rate_hz(
    requested_hz: f64,
    max_range_m: f64,
    sound_speed_mps: f64,
    dt_s: f64,
) -> f64 {
    let travel = sound_speed_mps / (2.0 * max_range_m);
    let req = if requested_hz > 0.0 {
        requested_hz
    } else {
        f64::INFINITY
    };
    req.min(travel).min(1.0 / dt_s)
}

/// The ping clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PingClock {
    period_s: f64,
    next: u64,
}

impl PingClock {
    /// A clock at this rate, first ping at t = 0.
    pub fn new(rate_hz: f64) -> PingClock {
        PingClock {
            period_s: 1.0 / rate_hz,
            next: 0,
        }
    }

    /// The period, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Whether a ping is sent in the step starting at `t_s` (advances the clock).
    /// A tolerance of 1e-9 s absorbs the rounding of `k T` against `n dt`.
    #[inline]
    pub fn due(&mut self, t_s: f64) -> bool {
        if t_s + 1e-9 >= self.next as f64 * self.period_s {
            self.next += 1;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn travel_time_limits_the_rate() {
        let r = effective_rate_hz(0.0, 110.0, 1500.0, 0.0625);
        assert!((r - 1500.0 / 220.0).abs() < 1e-12);
        assert_eq!(effective_rate_hz(20.0, 10.0, 1500.0, 0.0625), 16.0);
        assert_eq!(effective_rate_hz(2.0, 110.0, 1500.0, 0.0625), 2.0);
    }

    #[test]
    fn one_ping_per_period() {
        // 2 Hz with 0.0625 s steps over 100 s: pings at 0, 0.5, ..., 99.5.
        let mut c = PingClock::new(2.0);
        let n = (0..1600).filter(|&i| c.due(i as f64 * 0.0625)).count();
        assert_eq!(n, 200);
    }
}
