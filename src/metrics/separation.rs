//! Separation safety: the closest approach between any two vehicles over the
//! run, near-miss and collision events, found through a spatial grid so the
//! cost grows with the number of vehicles actually close, not with all pairs.

use serde::Serialize;

use rayon::prelude::*;

use crate::model::Pose;
use crate::sim::StepView;
use crate::spatial::Grid;

/// Thresholds (see `scenario::SeparationSpec`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Collision distance, m.
    pub collision_m: f64,
    /// Near-miss distance, m.
    pub near_miss_m: f64,
    /// Search radius, m.
    pub search_radius_m: f64,
}

/// A close encounter: two vehicles within the near-miss distance, from its start
/// to its end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Encounter {
    /// The pair's names.
    pub pair: [String; 2],
    /// "collision" when the pair came within the collision distance, else "near-miss".
    pub kind: &'static str,
    /// First step time within the near-miss distance, s.
    pub start_s: f64,
    /// Last step time within it, s.
    pub end_s: f64,
    /// Closest distance, m, and when.
    pub min_separation_m: f64,
    /// Time of the closest distance, s.
    pub min_at_s: f64,
}

/// The fleet's separation summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeparationSummary {
    /// Smallest distance between any two vehicles over the run, m (None when no
    /// two vehicles ever came within the search radius).
    pub min_separation_m: Option<f64>,
    /// The pair that came that close.
    pub min_pair: Option<[String; 2]>,
    /// When, s.
    pub min_at_s: Option<f64>,
    /// Thresholds used, m.
    pub collision_m: f64,
    /// Near-miss threshold, m.
    pub near_miss_m: f64,
    /// Search radius, m.
    pub search_radius_m: f64,
    /// Number of near misses (encounters that did not reach the collision distance).
    pub near_misses: usize,
    /// Number of collisions.
    pub collisions: usize,
    /// The encounters (the first 1,000).
    pub events: Vec<Encounter>,
    /// Encounters not listed.
    pub events_not_listed: usize,
}

#[derive(Debug, Clone, Copy)]
struct Active {
    a: u32,
    b: u32,
    start_s: f64,
    last_s: f64,
    min_m: f64,
    min_at_s: f64,
    seen: bool,
}

#[derive(Debug, Clone, Copy)]
struct Closed {
    a: u32,
    b: u32,
    start_s: f64,
    end_s: f64,
    min_m: f64,
    min_at_s: f64,
}

const MAX_EVENTS: usize = 1000;

/// Online separation statistics (fed by [`Metrics`](super::Metrics)).
#[derive(Debug, Clone)]
pub struct Separation {
    th: Thresholds,
    grid: Grid,
    min: (f64, u32, u32, f64),
    /// Per vehicle: closest approach to any other, m.
    pub closest_m: Vec<f64>,
    active: Vec<Active>,
    closed: Vec<Closed>,
    near_misses: usize,
    collisions: usize,
    /// Fleet minimum separation at each step (within the search radius, else inf).
    pub step_min_m: f64,
    nearest: Vec<(f64, u32, bool)>,
    /// One vehicle's neighbours inside the near-miss distance (index, m).
    close_pairs: Vec<(u32, f64)>,
}

/// Fleets at least this large look for neighbours on all cores.
const PARALLEL_FROM: usize = 256;
/// Fleets this small compare every pair instead of building the grid.
const SMALL_FLEET: usize = 12;

/// How far beyond last step's nearest distance a vehicle first looks, m: more
/// than two vehicles at 2 m/s close in a 0.0625 s step, so the first look
/// rarely comes back empty. The results do not depend on it.
const HINT_MARGIN_M: f64 = 0.5;

/// Vehicle `i`'s nearest neighbour through the grid within `r` of its
/// position (x, y) (nearer, then lower index), and whether any neighbour is
/// within `near_miss` (which must be below `r` for this to cover them all).
#[inline]
fn nearest_in(grid: &Grid, i: usize, x: f64, y: f64, r: f64, near_miss: f64) -> (f64, u32, bool) {
    // `Grid::for_each_within`'s test and the tie rule, without branches:
    // whether a neighbour in the cells is within the radius is a coin toss
    // the branch predictor loses.
    let mut best = (f64::INFINITY, u32::MAX, false);
    let (r2, me) = (r * r, i as u32);
    grid.for_each_in_box((x - r, y - r), (x + r, y + r), |j, px, py| {
        let (dx, dy) = (px - x, py - y);
        let d2 = dx * dx + dy * dy;
        let d = d2.sqrt();
        let j = j as u32;
        let ok = (d2 <= r2) & (j != me);
        let better = ok & ((d < best.0) | ((d == best.0) & (j < best.1)));
        best.0 = if better { d } else { best.0 };
        best.1 = if better { j } else { best.1 };
        best.2 |= ok & (d < near_miss);
    });
    best
}

impl Separation {
    /// Statistics for `n` vehicles.
    pub fn new(n: usize, th: Thresholds) -> Separation {
        Separation {
            th,
            // Dense cells of half the radius: a vehicle's query box reads
            // five short rows (by area about 14 vehicles in fleet-1000,
            // against 20 on cells of the radius).
            grid: Grid::with_cells(th.search_radius_m / 2.0, th.search_radius_m),
            min: (f64::INFINITY, 0, 0, 0.0),
            closest_m: vec![f64::INFINITY; n],
            active: Vec::with_capacity(64),
            closed: Vec::with_capacity(64),
            near_misses: 0,
            collisions: 0,
            step_min_m: f64::INFINITY,
            nearest: Vec::with_capacity(n),
            close_pairs: Vec::with_capacity(64),
        }
    }

    /// Looks at one step.
    pub fn on_step(&mut self, view: &StepView<'_>) {
        self.index(view);
        self.scan(view);
    }

    /// The first part of [`Separation::on_step`]: bins the positions in the
    /// grid (so that it can run beside other work of the step).
    pub fn index(&mut self, view: &StepView<'_>) {
        let states = view.poses;
        if states.len() >= 2 && states.len() > SMALL_FLEET {
            self.grid.rebuild(states.iter().map(|s| (s.x_m, s.y_m)));
        }
    }

    /// The rest of [`Separation::on_step`], after [`Separation::index`].
    pub fn scan(&mut self, view: &StepView<'_>) {
        let poses = view.poses;
        if poses.len() < 2 {
            return;
        }
        for a in &mut self.active {
            a.seen = false;
        }
        if poses.len() <= SMALL_FLEET {
            self.scan_pairs(poses, view.t_s);
        } else {
            self.scan_grid(poses, view.t_s);
        }
        let mut k = 0;
        while k < self.active.len() {
            if self.active[k].seen {
                k += 1;
            } else {
                let e = self.active.swap_remove(k);
                self.close(e);
            }
        }
    }

    /// A small fleet's step: every pair once, in arena order (i < j).
    fn scan_pairs(&mut self, poses: &[Pose], t: f64) {
        let r = self.th.search_radius_m;
        let mut step_min = f64::INFINITY;
        for i in 0..poses.len() {
            for j in i + 1..poses.len() {
                let d = poses[i].distance_m(&poses[j]);
                if d > r {
                    continue;
                }
                self.closest_m[i] = self.closest_m[i].min(d);
                self.closest_m[j] = self.closest_m[j].min(d);
                step_min = step_min.min(d);
                // The first pair at the smallest distance.
                if d < self.min.0 {
                    self.min = (d, i as u32, j as u32, t);
                }
                if d < self.th.near_miss_m {
                    self.encounter(i as u32, j as u32, d, t);
                }
            }
        }
        self.step_min_m = step_min;
    }

    /// A fleet's step through the grid: each vehicle's nearest neighbour
    /// within the search radius (on all cores for large fleets), then the
    /// encounters of those with one inside the near-miss distance.
    fn scan_grid(&mut self, poses: &[Pose], t: f64) {
        let (grid, r) = (&self.grid, self.th.search_radius_m);
        let near_miss = self.th.near_miss_m;
        let nearest = |(i, slot): (usize, &mut (f64, u32, bool))| {
            let (x, y) = (poses[i].x_m, poses[i].y_m);
            // Last step's nearest distance, a little widened, bounds this
            // step's: a neighbour found well inside that radius is the
            // nearest within the search radius too (every point outside
            // it is farther, also after rounding its root: hence "well",
            // a relative 1e-9); if none is, the whole radius is searched.
            // The hint is at least the near-miss distance plus the
            // margin, so the near-miss flag sees every close neighbour.
            let prev = slot.0;
            let hint = (prev.max(near_miss) + HINT_MARGIN_M).min(r);
            let mut best = nearest_in(grid, i, x, y, hint, near_miss);
            // "Not well inside" rather than ">=", so that a NaN distance
            // (a diverged state) takes the full search too.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let not_well_inside = !(best.0 < hint * (1.0 - 1e-9));
            if hint < r && not_well_inside {
                best = nearest_in(grid, i, x, y, r, near_miss);
            }
            *slot = best;
        };
        self.nearest
            .resize(poses.len(), (f64::INFINITY, u32::MAX, false));
        if poses.len() >= PARALLEL_FROM {
            self.nearest
                .par_iter_mut()
                .enumerate()
                .with_min_len(256)
                .for_each(nearest);
        } else {
            self.nearest.iter_mut().enumerate().for_each(nearest);
        }
        let mut step_min = f64::INFINITY;
        for i in 0..poses.len() {
            let (d, j, close) = self.nearest[i];
            self.closest_m[i] = self.closest_m[i].min(d);
            if d < step_min {
                step_min = d;
            }
            if d < self.min.0 {
                let (a, b) = if (i as u32) < j {
                    (i as u32, j)
                } else {
                    (j, i as u32)
                };
                self.min = (d, a, b, t);
            }
            if close {
                self.encounters_of(i, poses, t);
            }
        }
        self.step_min_m = step_min;
    }

    /// Vehicle `i`'s pairs (i, j > i) strictly inside the near-miss distance at
    /// time `t` (rare), taken in arena order (as a small fleet's scan finds
    /// them), so that the order of the encounters does not depend on the
    /// grid's cells.
    #[cold]
    fn encounters_of(&mut self, i: usize, poses: &[Pose], t: f64) {
        let s = &poses[i];
        let near_miss = self.th.near_miss_m;
        let pairs = &mut self.close_pairs;
        pairs.clear();
        self.grid.for_each_within(s.x_m, s.y_m, near_miss, |j, d| {
            if j > i && d < near_miss {
                pairs.push((j as u32, d));
            }
        });
        pairs.sort_unstable_by_key(|p| p.0);
        for k in 0..self.close_pairs.len() {
            let (b, d) = self.close_pairs[k];
            self.encounter(i as u32, b, d, t);
        }
    }

    /// Pair (a, b) is `d` apart, inside the near-miss distance, at time `t`.
    fn encounter(&mut self, a: u32, b: u32, d: f64, t: f64) {
        match self.active.iter_mut().find(|e| e.a == a && e.b == b) {
            Some(e) => {
                e.seen = true;
                e.last_s = t;
                if d < e.min_m {
                    e.min_m = d;
                    e.min_at_s = t;
                }
            }
            None => self.active.push(Active {
                a,
                b,
                start_s: t,
                last_s: t,
                min_m: d,
                min_at_s: t,
                seen: true,
            }),
        }
    }

    fn close(&mut self, e: Active) {
        if e.min_m < self.th.collision_m {
            self.collisions += 1;
        } else {
            self.near_misses += 1;
        }
        if self.closed.len() < MAX_EVENTS {
            self.closed.push(Closed {
                a: e.a,
                b: e.b,
                start_s: e.start_s,
                end_s: e.last_s,
                min_m: e.min_m,
                min_at_s: e.min_at_s,
            });
        }
    }

    /// The summary; encounters still open at the end are closed there.
    pub fn summary(&self, names: &[String]) -> SeparationSummary {
        let mut s = self.clone();
        for e in std::mem::take(&mut s.active) {
            s.close(e);
        }
        let pair = |a: u32, b: u32| [names[a as usize].clone(), names[b as usize].clone()];
        let mut events: Vec<Encounter> = s
            .closed
            .iter()
            .map(|e| Encounter {
                pair: pair(e.a, e.b),
                kind: if e.min_m < self.th.collision_m {
                    "collision"
                } else {
                    "near-miss"
                },
                start_s: e.start_s,
                end_s: e.end_s,
                min_separation_m: e.min_m,
                min_at_s: e.min_at_s,
            })
            .collect();
        events.sort_by(|x, y| x.start_s.total_cmp(&y.start_s));
        let found = s.min.0.is_finite();
        SeparationSummary {
            min_separation_m: found.then_some(s.min.0),
            min_pair: found.then(|| pair(s.min.1, s.min.2)),
            min_at_s: found.then_some(s.min.3),
            collision_m: self.th.collision_m,
            near_miss_m: self.th.near_miss_m,
            search_radius_m: self.th.search_radius_m,
            near_misses: s.near_misses,
            collisions: s.collisions,
            events_not_listed: (s.near_misses + s.collisions).saturating_sub(events.len()),
            events,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, VehicleState};
    use crate::sim::Telemetry;

    fn at(x: f64, y: f64) -> Pose {
        Pose {
            x_m: x,
            y_m: y,
            ..Default::default()
        }
    }

    /// The view of a step of vehicles at `poses`.
    fn view<'a>(step: u64, t_s: f64, poses: &'a [Pose], tel: &'a [Telemetry]) -> StepView<'a> {
        const NONE: &Vec<VehicleState> = &Vec::new();
        StepView {
            step,
            t_s,
            states: NONE,
            poses,
            telemetry: tel,
        }
    }

    #[test]
    fn a_head_on_pass_is_one_encounter_with_the_right_closest_approach() {
        // Two vehicles on parallel opposite tracks 2 m apart: a near miss whose
        // closest approach is exactly 2 m (hand calculation), plus a bystander.
        let th = Thresholds {
            collision_m: 1.0,
            near_miss_m: 3.0,
            search_radius_m: 20.0,
        };
        let mut sep = Separation::new(3, th);
        let tel = [Telemetry::default(); 3];
        for k in 0..=200 {
            let t = k as f64 * 0.1;
            let states = [at(-10.0 + t, 0.0), at(10.0 - t, 2.0), at(500.0, 500.0)];
            sep.on_step(&view(k, t, &states, &tel));
        }
        let names = ["a".to_string(), "b".to_string(), "c".to_string()];
        let s = sep.summary(&names);
        assert_eq!(s.min_separation_m, Some(2.0));
        assert_eq!(s.min_pair, Some(["a".to_string(), "b".to_string()]));
        assert!((s.min_at_s.unwrap() - 10.0).abs() < 1e-9);
        assert_eq!((s.near_misses, s.collisions), (1, 0));
        let e = &s.events[0];
        // Within 3 m while |2 (t - 10)| < sqrt(9 - 4): from 8.88 s to 11.12 s.
        assert!(
            (e.start_s - 8.9).abs() < 1e-9 && (e.end_s - 11.1).abs() < 1e-9,
            "{e:?}"
        );
        assert!(sep.closest_m[2].is_infinite());
    }

    /// Each vehicle's nearest neighbour by a scan of all pairs: the nearest
    /// root of the squared distance, the lower index on a tie.
    /// Thresholds of the grid tests: a 15 m search over vehicles a few
    /// metres apart.
    const GRID_TEST: Thresholds = Thresholds {
        collision_m: 1.0,
        near_miss_m: 3.0,
        search_radius_m: 15.0,
    };

    /// 60 vehicles scattered over a 60 m square by `next`.
    fn scattered(next: &mut impl FnMut() -> f64) -> Vec<Pose> {
        (0..60).map(|_| at(60.0 * next(), 60.0 * next())).collect()
    }

    /// A fixed sequence in [0, 1) (a linear congruential generator), for
    /// scattering test vehicles the same way on every run.
    fn unit_sequence(seed: u64) -> impl FnMut() -> f64 {
        let mut u = seed;
        move || {
            u = u
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (u >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn nearest_by_all_pairs(states: &[Pose], r: f64, nm: f64) -> Vec<(f64, u32, bool)> {
        (0..states.len())
            .map(|i| {
                let mut best = (f64::INFINITY, u32::MAX, false);
                for (j, s) in states.iter().enumerate() {
                    let (dx, dy) = (s.x_m - states[i].x_m, s.y_m - states[i].y_m);
                    let d2 = dx * dx + dy * dy;
                    if j == i || d2 > r * r {
                        continue;
                    }
                    let d = d2.sqrt();
                    if d < best.0 || (d == best.0 && (j as u32) < best.1) {
                        best = (d, j as u32, best.2);
                    }
                    best.2 |= d < nm;
                }
                best
            })
            .collect()
    }

    #[test]
    fn the_grid_scan_finds_the_nearest_as_a_scan_of_all_pairs_does_even_when_roots_tie() {
        let th = GRID_TEST;
        // 60 vehicles scattered over 60 m, so that the grid is used.
        let mut next = unit_sequence(12345);
        let mut states = scattered(&mut next);
        // Vehicle 50 alone at (-1000, 0) with two neighbours 5 m away whose
        // squared distances differ by an ulp while their roots are equal:
        // the lower index (13) is the nearest, though 40 is nearer squared.
        states[50] = at(-1000.0, 0.0);
        states[13] = at(-997.0, 4.0);
        states[40] = at(-997.0, 4f64.next_down());
        let d2 = |s: &Pose| (s.x_m + 1000.0).powi(2) + s.y_m.powi(2);
        assert!(d2(&states[40]) < d2(&states[13]));
        assert_eq!(d2(&states[40]).sqrt(), d2(&states[13]).sqrt());
        let mut sep = Separation::new(states.len(), th);
        let tel = vec![Telemetry::default(); states.len()];
        sep.on_step(&view(0, 0.0, &states, &tel));
        let want = nearest_by_all_pairs(&states, th.search_radius_m, th.near_miss_m);
        assert_eq!(sep.nearest[50], (5.0, 13, false));
        assert_eq!(sep.nearest, want);
        assert!(
            want.iter().filter(|n| n.2).count() > 3,
            "some near misses checked"
        );
    }

    #[test]
    fn last_steps_nearest_as_a_hint_changes_no_result() {
        // 60 vehicles over 60 m drifting a little each step, and every fifth
        // step one of them jumping far (where last step's nearest is no
        // longer a bound and the whole radius must be searched): each step's
        // nearest is the all-pairs scan's.
        let th = GRID_TEST;
        let mut next = unit_sequence(777);
        let mut states = scattered(&mut next);
        let mut sep = Separation::new(states.len(), th);
        let tel = vec![Telemetry::default(); states.len()];
        let mut fallbacks = 0;
        for step in 0..40 {
            for s in states.iter_mut() {
                s.x_m += 0.3 * (next() - 0.5);
                s.y_m += 0.3 * (next() - 0.5);
            }
            if step % 5 == 4 {
                let k = (next() * 60.0) as usize;
                states[k] = at(60.0 * next(), 60.0 * next());
            }
            let before = sep.nearest.clone();
            sep.on_step(&view(step, step as f64, &states, &tel));
            let want = nearest_by_all_pairs(&states, th.search_radius_m, th.near_miss_m);
            assert_eq!(sep.nearest, want, "step {step}");
            // Count the vehicles whose nearest moved beyond its hint.
            fallbacks += before
                .iter()
                .zip(&want)
                .filter(|(b, w)| b.0.is_finite() && w.0 > b.0.max(3.0) + HINT_MARGIN_M)
                .count();
        }
        assert!(fallbacks > 3, "the fallback was exercised ({fallbacks})");
    }

    #[test]
    fn a_collision_is_classified_as_one() {
        let th = Thresholds {
            collision_m: 1.0,
            near_miss_m: 3.0,
            search_radius_m: 20.0,
        };
        let mut sep = Separation::new(2, th);
        let tel = [Telemetry::default(); 2];
        let states = [at(0.0, 0.0), at(0.5, 0.0)];
        sep.on_step(&view(0, 0.0, &states, &tel));
        let s = sep.summary(&["a".into(), "b".into()]);
        assert_eq!((s.near_misses, s.collisions), (0, 1));
        assert_eq!(s.events[0].kind, "collision");
    }
}
