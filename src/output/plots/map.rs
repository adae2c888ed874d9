//! What a map figure ([`tracks`](mod@super::tracks)) draws besides the tracks:
//! vehicle outlines along the heading and the mean crab angle between heading
//! and course, waypoint labels placed off the tracks, and obstacle outlines
//! clipped to the window.

use crate::angle::{rad_to_deg, ssa};

use super::ink::Ink;
use super::window::Window;
use super::{PlotInput, Series};

/// Mean heading minus course over ground in a window, degrees, per vehicle.
pub(super) fn crab_angles(p: &PlotInput<'_>, w: &Window) -> Vec<Option<f64>> {
    p.series
        .iter()
        .map(|s| {
            let idx: Vec<usize> = (0..s.t.len())
                .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
                .collect();
            if idx.len() <= 2 {
                return None;
            }
            let mut sum = 0.0;
            for w2 in idx.windows(2) {
                let (a, b) = (w2[0], w2[1]);
                let course = (s.y[b] - s.y[a]).atan2(s.x[b] - s.x[a]);
                sum += ssa(s.psi[a] - course);
            }
            Some(rad_to_deg(sum / (idx.len() - 1) as f64))
        })
        .collect()
}

/// The vehicle outline (a triangle along the heading) at sample `k`, `len` m long.
pub(super) fn hull(s: &Series, k: usize, len: f64) -> Vec<(f64, f64)> {
    let (x, y, psi) = (s.x[k], s.y[k], s.psi[k]);
    let (sn, cs) = psi.sin_cos();
    vec![
        (y + len * sn, x + len * cs),
        (
            y - 0.5 * len * sn - 0.25 * len * cs,
            x - 0.5 * len * cs + 0.25 * len * sn,
        ),
        (
            y - 0.5 * len * sn + 0.25 * len * cs,
            x - 0.5 * len * cs - 0.25 * len * sn,
        ),
    ]
}

/// Samples at which a close-up draws a hull: about eight over the window.
pub(super) fn hull_samples(s: &Series, w: &Window) -> Vec<usize> {
    let idx: Vec<usize> = (0..s.t.len())
        .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
        .collect();
    let every = (idx.len() / 8).max(1);
    idx.into_iter().step_by(every).collect()
}

/// Font of the waypoint labels, pixels.
pub(super) const WP_FONT: u32 = 14;

/// Where a waypoint's label goes: the first of eight places around its mark
/// (right, upper right, lower right, above, below, left, ...) that covers the
/// least data and stays inside the plot area. Pixels, the label's top left.
pub(super) fn label_spot(
    ink: &Ink,
    area: (u32, u32),
    at: (f64, f64),
    size: (u32, u32),
) -> (i32, i32) {
    let (x, y) = (at.0 as i32, at.1 as i32);
    let (tw, th) = (size.0 as i32, size.1 as i32);
    let (r, d) = (10, 7);
    let spots = [
        (x + r, y - th / 2),
        (x + d, y - d - th),
        (x + d, y + d),
        (x - tw / 2, y - r - th),
        (x - tw / 2, y + r),
        (x - r - tw, y - th / 2),
        (x - d - tw, y - d - th),
        (x - d - tw, y + d),
    ];
    let inside = |s: &(i32, i32)| {
        s.0 >= 0 && s.1 >= 0 && s.0 + tw <= area.0 as i32 && s.1 + th <= area.1 as i32
    };
    spots
        .iter()
        .map(|s| {
            (
                *s,
                (
                    !inside(s),
                    ink.count((s.0 - 1, s.1 - 1), (tw + 2, th + 2)).0,
                ),
            )
        })
        .min_by_key(|(_, cost)| *cost)
        .map_or((x + r, y - th / 2), |(s, _)| s)
}

/// The ring `ring` of (north, east) points clipped to the window `north` x
/// `east` (Sutherland and Hodgman, "Reentrant polygon clipping", CACM 17(1),
/// 1974: against each of the window's four edges in turn).
pub(super) fn clip_to_window(
    ring: &[(f64, f64)],
    north: (f64, f64),
    east: (f64, f64),
) -> Vec<(f64, f64)> {
    let mut out = ring.to_vec();
    // Each edge as (coordinate, bound, keep the side above the bound).
    for (axis, bound, above) in [
        (0, north.0, true),
        (0, north.1, false),
        (1, east.0, true),
        (1, east.1, false),
    ] {
        let v = |q: (f64, f64)| if axis == 0 { q.0 } else { q.1 };
        let keep = |q: (f64, f64)| if above { v(q) >= bound } else { v(q) <= bound };
        let input = std::mem::take(&mut out);
        for (i, &q) in input.iter().enumerate() {
            let prev = input[(i + input.len() - 1) % input.len()];
            if keep(q) != keep(prev) {
                let t = (bound - v(prev)) / (v(q) - v(prev));
                out.push((prev.0 + t * (q.0 - prev.0), prev.1 + t * (q.1 - prev.1)));
            }
            if keep(q) {
                out.push(q);
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plots::style::text_size;

    #[test]
    fn waypoint_labels_avoid_the_tracks() {
        let area = (400, 400);
        let mut ink = Ink::new(area);
        // A track through the waypoint, running east from it and up to it.
        ink.line([(200.0, 400.0), (200.0, 200.0), (400.0, 200.0)], true);
        ink.dot((200.0, 200.0), 7.0, true);
        let size = text_size("WP3", WP_FONT);
        let at = label_spot(&ink, area, (200.0, 200.0), size);
        let (h, _) = ink.count(at, (size.0 as i32, size.1 as i32));
        assert_eq!(h, 0, "label at {at:?} covers the track");
        // Kept inside the plot area at its edge.
        let at = label_spot(&Ink::new(area), area, (398.0, 5.0), size);
        assert!(at.0 + size.0 as i32 <= 400 && at.1 >= 0, "{at:?}");
    }

    #[test]
    fn obstacles_are_clipped_to_the_window() {
        // A wall across the window whose vertices all lie outside it: the
        // part inside, a rectangle 2 m by 50 m.
        let wall = [(40.0, -60.0), (42.0, -60.0), (42.0, 60.0), (40.0, 60.0)];
        let c = clip_to_window(&wall, (-20.0, 220.0), (-25.0, 25.0));
        let area2: f64 = (0..c.len())
            .map(|i| {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum();
        assert!((area2.abs() / 2.0 - 100.0).abs() < 1e-9, "{c:?}");
        for q in &c {
            assert!(q.1.abs() <= 25.0 && (40.0..=42.0).contains(&q.0));
        }
        // One wholly outside: nothing.
        assert!(clip_to_window(&wall, (100.0, 200.0), (-25.0, 25.0)).is_empty());
        // One wholly inside: itself.
        let rock = [(10.0, 0.0), (11.0, 1.0), (10.0, 2.0)];
        assert_eq!(
            clip_to_window(&rock, (0.0, 50.0), (-5.0, 5.0)),
            rock.to_vec()
        );
    }
}
