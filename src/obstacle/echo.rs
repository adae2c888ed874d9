//! What a forward-looking sonar's beams see of the obstacles: in every beam
//! an obstacle spans, its face's nearest point in that beam and the target
//! strength of the face there.
//!
//! One echo per beam per obstacle face, at the face's nearest range inside the
//! beam (the first range cell the face fills, where a detector's leading edge
//! fires); of several faces in one beam the nearest wins (it hides the rest,
//! as a nearer vehicle does). The target strength of the patch of face the
//! beam and one range cell insonify is that of a diffuse surface (Lambert's
//! rule, R. J. Urick, *Principles of Underwater Sound*, 3rd ed., 1983,
//! Sec. 8.4; K. V. Mackenzie, "Bottom reverberation for 530- and 1030-cps
//! sound in deep water", JASA 33, 1961, for the law's fit to the seabed):
//!
//! ```text
//! TS = mu + 10 log10(cos^2 i) + 10 log10(A)          dB re 1 m^2
//! A  = w h,   w = min(R dtheta / cos i, dr / sin i, chord),   h = min(R dphi, height)
//! ```
//!
//! with `i` the angle of incidence from the face's normal, `R` the range,
//! `dtheta` the beam width, `dr` the range cell (a face seen obliquely
//! spreads over many cells: one holds `dr / sin i` of it), `chord` the length
//! of the piece of face, `dphi` = 20 degrees the vertical beam the sonar's
//! directivity index assumes (docs/sonar.md) and `height` the face's height.
//! `mu`, the obstacle's `backscatter_db`, is -20 dB by default: rock and
//! concrete are rougher and harder than Mackenzie's deep-sea floor (-27 dB).

use super::Obstacles;
use super::index::{Piece, Prim};

/// Vertical beam width the echo's insonified height assumes, rad (20 degrees).
pub const VERTICAL_BEAM_RAD: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// The sonar's beams and cells as the echo geometry needs them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beams {
    /// Half the field of view, rad (at most 90 degrees: faces are seen ahead).
    pub half_fov_rad: f64,
    /// Beam width, rad.
    pub beam_width_rad: f64,
    /// Number of beams.
    pub beams: u32,
    /// Nearest range, m.
    pub min_range_m: f64,
    /// Farthest range, m.
    pub max_range_m: f64,
    /// Range cell, m.
    pub cell_m: f64,
}

/// The nearest face echo of each beam of one ping. A beam keeps its nearest
/// face's range and what its target strength needs; the strength (a
/// logarithm) is worked out for that face alone, when the echoes are read.
#[derive(Debug, Clone, Default)]
pub struct BeamHits {
    range: Vec<f64>,
    patch: Vec<Patch>,
    stamp: Vec<u32>,
    now: u32,
    /// The beams holding an echo, in the order first hit.
    touched: Vec<u32>,
    /// The fan of the ping the echoes are of.
    beams: Option<Beams>,
}

/// What a face's target strength in one beam needs ([`face_ts`]).
#[derive(Debug, Clone, Copy, Default)]
struct Patch {
    cos_i: f64,
    chord_m: f64,
    backscatter_db: f64,
    height_m: f64,
    obstacle: u32,
}

/// One beam's face echo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceEcho {
    /// The beam.
    pub beam: u32,
    /// Range of the face's nearest point in it, m.
    pub range_m: f64,
    /// Target strength of the face there, dB re 1 m^2.
    pub ts_db: f64,
    /// Which obstacle.
    pub obstacle: u32,
}

impl BeamHits {
    /// No beams yet.
    pub const fn new() -> BeamHits {
        BeamHits {
            range: Vec::new(),
            patch: Vec::new(),
            stamp: Vec::new(),
            now: 0,
            touched: Vec::new(),
            beams: None,
        }
    }

    /// Room for `beams` beams (never grown by a ping after this).
    pub fn reserve(&mut self, beams: usize) {
        if self.range.len() < beams {
            self.range.resize(beams, 0.0);
            self.patch.resize(beams, Patch::default());
            self.stamp.resize(beams, 0);
        }
        self.touched.reserve(beams);
    }

    fn begin(&mut self, beams: &Beams) {
        self.reserve(beams.beams as usize);
        self.beams = Some(*beams);
        self.touched.clear();
        self.now = self.now.wrapping_add(1);
        if self.now == 0 {
            self.stamp.fill(0);
            self.now = 1;
        }
    }

    /// Offers a face at `range_m` in `beam`: kept if the beam holds no
    /// nearer one (of two at one range, the first offered).
    #[inline]
    fn offer(&mut self, beam: u32, range_m: f64, patch: Patch) {
        let b = beam as usize;
        if self.stamp[b] != self.now {
            self.stamp[b] = self.now;
            self.touched.push(beam);
        } else if range_m >= self.range[b] {
            return;
        }
        self.range[b] = range_m;
        self.patch[b] = patch;
    }

    /// The echoes found, one per beam touched.
    pub fn echoes(&self) -> impl Iterator<Item = FaceEcho> + '_ {
        let beams = self.beams;
        self.touched.iter().map(move |&b| {
            let (range_m, p) = (self.range[b as usize], self.patch[b as usize]);
            FaceEcho {
                beam: b,
                range_m,
                ts_db: beams.map_or(f64::NAN, |f| {
                    face_ts(
                        &f,
                        range_m,
                        p.cos_i,
                        p.chord_m,
                        p.backscatter_db,
                        p.height_m,
                    )
                }),
                obstacle: p.obstacle,
            }
        })
    }

    /// How many beams hold an echo.
    pub fn len(&self) -> usize {
        self.touched.len()
    }

    /// Whether none does.
    pub fn is_empty(&self) -> bool {
        self.touched.is_empty()
    }
}

/// The target strength of a patch of face at range `r` and incidence cosine
/// `cos_i` (see the module docs).
#[inline]
fn face_ts(b: &Beams, r: f64, cos_i: f64, chord: f64, bs_db: f64, height_m: f64) -> f64 {
    let cos_i = cos_i.clamp(1e-3, 1.0);
    let sin_i = (1.0 - cos_i * cos_i).sqrt();
    let along = r * b.beam_width_rad / cos_i;
    let cell = if sin_i > 1e-9 {
        b.cell_m / sin_i
    } else {
        f64::INFINITY
    };
    let w = along.min(cell).min(chord);
    let h = (r * VERTICAL_BEAM_RAD).min(height_m);
    bs_db + 10.0 * (cos_i * cos_i * w * h).log10()
}

/// The beam index of a bearing, clamped to the fan (a float index first).
#[inline]
fn beam_index(b: &Beams, theta: f64) -> i64 {
    ((theta + b.half_fov_rad) / b.beam_width_rad).floor() as i64
}

/// The sonar's frame: its position (north, east, m) and heading (cos, sin).
#[derive(Debug, Clone, Copy)]
struct Frame {
    own: (f64, f64),
    trig: (f64, f64),
}

impl Frame {
    /// A world point's offset in the sonar's frame: ahead, right.
    #[inline]
    fn local(&self, p: (f64, f64)) -> (f64, f64) {
        let (dx, dy) = (p.0 - self.own.0, p.1 - self.own.1);
        let (c, s) = self.trig;
        (dx * c + dy * s, -dx * s + dy * c)
    }
}

/// A cheap test that a piece cannot echo in the fan, before its bearings are
/// worked out: a circle farther than the farthest range plus its radius, or a
/// piece wholly beyond one of the fan's edges. For a fan of at most 180
/// degrees the fan is the intersection of the two half-planes its edges
/// bound (`p . n >= 0`, `n` each edge's inward normal), so a piece wholly
/// outside one of them spans no beam. Both tests keep a margin (1e-6 m plus
/// a relative 1e-9) far above rounding: what they drop would give no echo.
#[derive(Debug, Clone, Copy)]
struct Cull {
    /// Inward normals of the port and starboard edges, in (ahead, right);
    /// None for a fan wider than 180 degrees.
    normals: Option<[(f64, f64); 2]>,
    max_range_m: f64,
}

impl Cull {
    fn new(b: &Beams) -> Cull {
        let (sh, ch) = b.half_fov_rad.sin_cos();
        Cull {
            normals: (b.half_fov_rad <= std::f64::consts::FRAC_PI_2)
                .then_some([(sh, ch), (sh, -ch)]),
            max_range_m: b.max_range_m,
        }
    }

    /// Whether the points `q` (in the sonar's frame), grown by `r`, lie
    /// wholly beyond one edge.
    #[inline]
    fn beyond_an_edge(&self, q: &[(f64, f64)], r: f64) -> bool {
        let Some(normals) = self.normals else {
            return false;
        };
        normals.iter().any(|n| {
            q.iter().all(|p| {
                let tol = 1e-6 + 1e-9 * (p.0.abs() + p.1.abs() + r);
                p.0 * n.0 + p.1 * n.1 < -(r + tol)
            })
        })
    }

    /// Whether a circle of radius `r` centred at `q` is surely out of reach.
    #[inline]
    fn circle_out(&self, q: (f64, f64), r: f64) -> bool {
        let reach = self.max_range_m + r;
        q.0 * q.0 + q.1 * q.1 > reach * reach * (1.0 + 1e-9) || self.beyond_an_edge(&[q], r)
    }
}

/// The face echoes of a ping from a sonar at `own` (north, east, m) with
/// heading (cos, sin) `trig`, over the obstacles in the box `area` of offsets
/// from it (the fan's bounding box), into `hits`. Each piece the index gives
/// is first put through [`Cull`]; those left are worked out beam by beam over
/// the beams their bearings span ([`piece_echoes`]).
pub fn faces(
    obstacles: &Obstacles,
    own: (f64, f64),
    trig: (f64, f64),
    beams: &Beams,
    area: ((f64, f64), (f64, f64)),
    hits: &mut BeamHits,
) {
    hits.begin(beams);
    let (lo, hi) = area;
    let frame = Frame { own, trig };
    let cull = Cull::new(beams);
    obstacles.for_each_in_box(
        (own.0 + lo.0, own.1 + lo.1),
        (own.0 + hi.0, own.1 + hi.1),
        |p| match p.prim {
            Prim::Circle { c, r } => {
                let q = frame.local(c);
                if !cull.circle_out(q, r) {
                    circle_echoes(p, q, r, beams, hits);
                }
            }
            Prim::Segment { a, b } => {
                let (a, b) = (frame.local(a), frame.local(b));
                if !cull.beyond_an_edge(&[a, b], 0.0) {
                    segment_echoes(p, a, b, beams, hits);
                }
            }
        },
    );
}

/// One piece's echoes, without the cull (what [`faces`] gives for a piece it
/// keeps).
#[cfg(test)]
fn piece_echoes(p: &Piece, frame: Frame, beams: &Beams, hits: &mut BeamHits) {
    match p.prim {
        Prim::Circle { c, r } => circle_echoes(p, frame.local(c), r, beams, hits),
        Prim::Segment { a, b } => segment_echoes(p, frame.local(a), frame.local(b), beams, hits),
    }
}

/// A circle's echoes, its centre at (`ax` ahead, `ry` right) of the sonar.
#[inline]
fn circle_echoes(p: &Piece, (ax, ry): (f64, f64), r: f64, beams: &Beams, hits: &mut BeamHits) {
    let last = beams.beams as i64 - 1;
    let d = ax.hypot(ry);
    if d <= r || d - r > beams.max_range_m {
        return;
    }
    let beta = ry.atan2(ax);
    let alpha = (r / d).asin();
    let (b0, b1) = (
        beam_index(beams, beta - alpha),
        beam_index(beams, beta + alpha),
    );
    if b1 < 0 || b0 > last {
        return;
    }
    for b in b0.max(0)..=b1.min(last) {
        let t0 = -beams.half_fov_rad + b as f64 * beams.beam_width_rad;
        let t1 = t0 + beams.beam_width_rad;
        let (range, cos_i) = if beta >= t0 && beta <= t1 {
            (d - r, 1.0)
        } else {
            let te = if beta < t0 { t0 } else { t1 };
            let (sd, cd) = (te - beta).sin_cos();
            let off = d * sd;
            if off.abs() >= r {
                continue;
            }
            let h = (r * r - off * off).sqrt();
            (d * cd - h, h / r)
        };
        if range < beams.min_range_m || range > beams.max_range_m {
            continue;
        }
        hits.offer(b as u32, range, patch(p, cos_i, 2.0 * r));
    }
}

/// A segment's echoes, its ends at `a` and `e` (ahead, right) of the sonar.
#[inline]
fn segment_echoes(
    p: &Piece,
    mut a: (f64, f64),
    mut e: (f64, f64),
    beams: &Beams,
    hits: &mut BeamHits,
) {
    let last = beams.beams as i64 - 1;
    // Faces are seen ahead only (validation keeps an fls fan with
    // obstacles within 180 degrees): clip to ahead > 0.
    const AHEAD: f64 = 1e-6;
    if a.0 < AHEAD && e.0 < AHEAD {
        return;
    }
    if a.0 < AHEAD || e.0 < AHEAD {
        let t = (AHEAD - a.0) / (e.0 - a.0);
        let q = (AHEAD, a.1 + t * (e.1 - a.1));
        if a.0 < AHEAD {
            a = q;
        } else {
            e = q;
        }
    }
    let (ux, uy) = (e.0 - a.0, e.1 - a.1);
    let len = ux.hypot(uy);
    if len <= 0.0 {
        return;
    }
    let (ux, uy) = (ux / len, uy / len);
    let along = a.0 * ux + a.1 * uy;
    let f = (a.0 - along * ux, a.1 - along * uy);
    let pd = f.0.hypot(f.1);
    if pd < 1e-9 || pd > beams.max_range_m {
        return;
    }
    let theta_f = f.1.atan2(f.0);
    let (ta, tb) = (a.1.atan2(a.0), e.1.atan2(e.0));
    let (lo_t, hi_t) = if ta <= tb { (ta, tb) } else { (tb, ta) };
    let (b0, b1) = (beam_index(beams, lo_t), beam_index(beams, hi_t));
    if b1 < 0 || b0 > last {
        return;
    }
    for b in b0.max(0)..=b1.min(last) {
        let t0 = (-beams.half_fov_rad + b as f64 * beams.beam_width_rad).max(lo_t);
        let t1 = (-beams.half_fov_rad + (b + 1) as f64 * beams.beam_width_rad).min(hi_t);
        if t1 < t0 {
            continue;
        }
        let te = theta_f.clamp(t0, t1);
        let cos_i = (te - theta_f).cos();
        let range = pd / cos_i;
        if range < beams.min_range_m || range > beams.max_range_m {
            continue;
        }
        hits.offer(b as u32, range, patch(p, cos_i, len));
    }
}

#[inline]
fn patch(p: &Piece, cos_i: f64, chord_m: f64) -> Patch {
    Patch {
        cos_i,
        chord_m,
        backscatter_db: p.backscatter_db,
        height_m: p.height_m,
        obstacle: p.obstacle,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Obstacle;

    fn beams() -> Beams {
        Beams {
            half_fov_rad: 60f64.to_radians(),
            beam_width_rad: 1f64.to_radians(),
            beams: 120,
            min_range_m: 1.0,
            max_range_m: 110.0,
            cell_m: 0.025,
        }
    }

    fn ping(o: &Obstacles, psi: f64) -> Vec<FaceEcho> {
        let mut hits = BeamHits::default();
        let area = ((-120.0, -120.0), (120.0, 120.0));
        faces(
            o,
            (0.0, 0.0),
            (psi.cos(), psi.sin()),
            &beams(),
            area,
            &mut hits,
        );
        let mut v: Vec<_> = hits.echoes().collect();
        v.sort_by_key(|e| e.beam);
        v
    }

    /// The echoes of a ping as `faces` gives them, with every bit.
    fn bits(hits: &BeamHits) -> Vec<(u32, u64, u64, u32)> {
        hits.echoes()
            .map(|e| (e.beam, e.range_m.to_bits(), e.ts_db.to_bits(), e.obstacle))
            .collect()
    }

    #[test]
    fn the_cull_drops_only_pieces_that_give_no_echo() {
        // Rocks spread round the sonar and rocks just touching the fan's
        // edges and its farthest range (within 1e-7 m of tangency, on both
        // sides), a wall, for fans of 120 and 180 degrees and many headings:
        // `faces` gives the same echoes, bit for bit and in the same order,
        // as every piece of the index's query worked out without the cull.
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut kept, mut culled) = (0usize, 0usize);
        for fov_deg in [120.0f64, 180.0] {
            let b = Beams {
                half_fov_rad: (fov_deg / 2.0).to_radians(),
                ..beams()
            };
            for trial in 0..40 {
                let psi = next() * std::f64::consts::TAU;
                let (c, s) = (psi.cos(), psi.sin());
                let own = (next() * 50.0 - 25.0, next() * 50.0 - 25.0);
                // A world point at `ahead`, `right` of the sonar.
                let at = |ahead: f64, right: f64| {
                    (own.0 + ahead * c - right * s, own.1 + ahead * s + right * c)
                };
                let mut v = Vec::new();
                for _ in 0..60 {
                    let (x, y) = (next() * 300.0 - 150.0, next() * 300.0 - 150.0);
                    v.push(Obstacle::circle(own.0 + x, own.1 + y, 0.5 + next() * 4.0));
                }
                for _ in 0..40 {
                    // Tangent to an edge ray (or to the farthest range), a hair in or out.
                    let r = 0.5 + next() * 4.0;
                    let dist = 5.0 + next() * 110.0;
                    let side = if next() < 0.5 { -1.0 } else { 1.0 };
                    let hair = (next() - 0.5) * 2e-7;
                    let t = side * b.half_fov_rad;
                    let o = if next() < 0.8 {
                        // Along the edge, offset outward by r + hair.
                        let (n0, n1) = (-t.sin() * side, t.cos() * side);
                        let (e0, e1) = (dist * t.cos(), dist * t.sin());
                        at(e0 + n0 * (r + hair), e1 + n1 * (r + hair))
                    } else {
                        let d = b.max_range_m + r + hair;
                        let beta = (next() - 0.5) * 2.0 * b.half_fov_rad;
                        at(d * beta.cos(), d * beta.sin())
                    };
                    v.push(Obstacle::circle(o.0, o.1, r));
                }
                let (p, q) = (at(30.0 + trial as f64, -80.0), at(45.0, 90.0));
                let (p2, q2) = (at(31.0 + trial as f64, -80.0), at(46.0, 90.0));
                v.push(Obstacle::polygon(vec![
                    [p.0, p.1],
                    [q.0, q.1],
                    [q2.0, q2.1],
                    [p2.0, p2.1],
                ]));
                let o = Obstacles::new(v);
                let frame = Frame { own, trig: (c, s) };
                let area = ((-120.0, -120.0), (120.0, 120.0));
                let mut hits = BeamHits::new();
                faces(&o, own, (c, s), &b, area, &mut hits);
                let mut all = BeamHits::new();
                all.begin(&b);
                let (lo, hi) = area;
                o.for_each_in_box(
                    (own.0 + lo.0, own.1 + lo.1),
                    (own.0 + hi.0, own.1 + hi.1),
                    |p| {
                        let before = all.len();
                        piece_echoes(p, frame, &b, &mut all);
                        let echoes = all.len() > before;
                        let out = match p.prim {
                            Prim::Circle { c, r } => Cull::new(&b).circle_out(frame.local(c), r),
                            Prim::Segment { a, b: e } => {
                                Cull::new(&b).beyond_an_edge(&[frame.local(a), frame.local(e)], 0.0)
                            }
                        };
                        assert!(!(out && echoes), "{p:?} culled but echoes");
                        if out {
                            culled += 1;
                        } else {
                            kept += 1;
                        }
                    },
                );
                assert_eq!(bits(&hits), bits(&all), "fov {fov_deg}, trial {trial}");
                assert!(!hits.is_empty());
            }
        }
        // Both sides of the cull are exercised.
        assert!(culled > 1000 && kept > 1000, "culled {culled}, kept {kept}");
    }

    #[test]
    fn a_rock_ahead_fills_the_beams_it_spans_at_its_nearest_range() {
        // A 2 m rock 30 m dead ahead spans 2 asin(2/30) = 7.6 degrees.
        let o = Obstacles::new(vec![Obstacle::circle(30.0, 0.0, 2.0)]);
        let e = ping(&o, 0.0);
        assert!((7..=9).contains(&e.len()), "{} beams", e.len());
        let centre = e.iter().find(|x| x.beam == 60).unwrap();
        assert!((centre.range_m - 28.0).abs() < 1e-9);
        // Off the centre beams the face is farther and more oblique: weaker.
        let edge = &e[0];
        assert!(edge.range_m > centre.range_m && edge.ts_db < centre.ts_db);
        // Normal incidence: -20 + 10 log10(28 * 1 deg * min(28 * 20 deg, 5)).
        let want = -20.0 + 10.0 * (28.0 * 1f64.to_radians() * 5.0).log10();
        assert!((centre.ts_db - want).abs() < 1e-9, "{}", centre.ts_db);
        // Behind the sonar: nothing.
        assert!(ping(&o, std::f64::consts::PI).is_empty());
    }

    #[test]
    fn a_wall_across_the_fan_is_one_echo_per_beam_and_hides_what_is_behind() {
        // A wall 20 m ahead across the whole fan, and a rock behind it.
        let o = Obstacles::new(vec![
            Obstacle::polygon(vec![
                [20.0, -100.0],
                [21.0, -100.0],
                [21.0, 100.0],
                [20.0, 100.0],
            ]),
            Obstacle::circle(40.0, 0.0, 3.0),
        ]);
        let e = ping(&o, 0.0);
        assert_eq!(e.len(), 120);
        for x in &e {
            assert_eq!(x.obstacle, 0, "the rock behind the wall is hidden");
            let t = -60f64.to_radians() + (x.beam as f64 + 0.5) * 1f64.to_radians();
            // Within the beam's width of 20 / cos(bearing).
            assert!(
                (x.range_m - 20.0 / t.cos()).abs() < 20.0 / t.cos() * 0.04,
                "{x:?}"
            );
        }
    }
}
