//! The windows of space and time a figure shows: a map window ([`Window`]),
//! the run's time axis, and the close-ups' spans of a straight leg and a turn.

use super::PlotInput;

/// A map window: east range (horizontal), north range (vertical), time range.
#[derive(Debug, Clone, Copy)]
pub(super) struct Window {
    pub east: (f64, f64),
    pub north: (f64, f64),
    pub t: (f64, f64),
}

impl Window {
    /// The whole run and every waypoint, padded by 8 % (at least 20 m).
    pub fn all(p: &PlotInput<'_>) -> Window {
        let mut w = Window::time(p, f64::NEG_INFINITY, f64::INFINITY);
        for wp in p.waypoints.iter().flatten() {
            w.north = (w.north.0.min(wp[0]), w.north.1.max(wp[0]));
            w.east = (w.east.0.min(wp[1]), w.east.1.max(wp[1]));
        }
        w.pad(0.08, 20.0)
    }

    /// What the tracks cover from `t0` to `t1` s, padded by 10 % (at least
    /// 5 m) when `t0` is finite.
    pub fn time(p: &PlotInput<'_>, t0: f64, t1: f64) -> Window {
        let (mut n, mut e) = (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        );
        for s in &p.series {
            for i in 0..s.t.len() {
                if s.t[i] >= t0 && s.t[i] <= t1 {
                    n = (n.0.min(s.x[i]), n.1.max(s.x[i]));
                    e = (e.0.min(s.y[i]), e.1.max(s.y[i]));
                }
            }
        }
        if !n.0.is_finite() {
            n = (0.0, 1.0);
            e = (0.0, 1.0);
        }
        let w = Window {
            east: e,
            north: n,
            t: (t0, t1),
        };
        if t0.is_finite() { w.pad(0.1, 5.0) } else { w }
    }

    fn pad(mut self, frac: f64, min: f64) -> Window {
        let pe = ((self.east.1 - self.east.0) * frac).max(min);
        let pn = ((self.north.1 - self.north.0) * frac).max(min);
        self.east = (self.east.0 - pe, self.east.1 + pe);
        self.north = (self.north.0 - pn, self.north.1 + pn);
        self
    }

    /// Pixel size giving equal metres per pixel on both axes.
    pub fn size(&self, long: u32) -> (u32, u32) {
        let we = self.east.1 - self.east.0;
        let wn = self.north.1 - self.north.0;
        let (w, h) = if wn > we {
            ((long as f64 * (we / wn).max(0.45)) as u32 + 90, long + 60)
        } else {
            (long + 90, (long as f64 * (wn / we).max(0.45)) as u32 + 60)
        };
        (w.max(640), h.max(400))
    }
}

/// The time axis of a run's figures: from 0 to the last sample (at least 1 s).
pub(crate) fn time_axis(p: &PlotInput<'_>) -> (f64, f64) {
    let t1 = p
        .series
        .iter()
        .filter_map(|s| s.t.last().copied())
        .fold(1.0f64, f64::max);
    (0.0, t1)
}

/// The middle of the longest leg between waypoint arrivals, 30 s wide.
pub(super) fn straight_window(p: &PlotInput<'_>) -> Option<(f64, f64)> {
    let times = &p.summary.waypoints.first()?.reached_s;
    let mut legs: Vec<(f64, f64)> = times.windows(2).map(|w| (w[0], w[1])).collect();
    legs.sort_by(|a, b| (b.1 - b.0).total_cmp(&(a.1 - a.0)));
    let (a, b) = *legs.first()?;
    let mid = 0.5 * (a + b);
    Some((mid - 15.0, mid + 15.0))
}

/// From just before the second waypoint arrival to after the turn.
pub(crate) fn turn_window(p: &PlotInput<'_>) -> Option<(f64, f64)> {
    let times = &p.summary.waypoints.first()?.reached_s;
    let t = *times.get(1).or(times.first())?;
    Some(((t - 10.0).max(0.0), t + 30.0))
}
