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
use super::index::Prim;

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

/// The nearest face echo of each beam of one ping.
#[derive(Debug, Clone, Default)]
pub struct BeamHits {
    range: Vec<f64>,
    ts: Vec<f64>,
    obstacle: Vec<u32>,
    stamp: Vec<u32>,
    now: u32,
    /// The beams holding an echo, in the order first hit.
    touched: Vec<u32>,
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
            ts: Vec::new(),
            obstacle: Vec::new(),
            stamp: Vec::new(),
            now: 0,
            touched: Vec::new(),
        }
    }

    /// Room for `beams` beams (never grown by a ping after this).
    pub fn reserve(&mut self, beams: usize) {
        if self.range.len() < beams {
            self.range.resize(beams, 0.0);
            self.ts.resize(beams, 0.0);
            self.obstacle.resize(beams, 0);
            self.stamp.resize(beams, 0);
        }
        self.touched.reserve(beams);
    }

    fn begin(&mut self, beams: usize) {
        self.reserve(beams);
        self.touched.clear();
        self.now = self.now.wrapping_add(1);
        if self.now == 0 {
            self.stamp.fill(0);
            self.now = 1;
        }
    }

    #[inline]
    fn offer(&mut self, beam: u32, range_m: f64, ts_db: f64, obstacle: u32) {
        let b = beam as usize;
        if self.stamp[b] != self.now {
            self.stamp[b] = self.now;
            self.touched.push(beam);
        } else if range_m >= self.range[b] {
            return;
        }
        self.range[b] = range_m;
        self.ts[b] = ts_db;
        self.obstacle[b] = obstacle;
    }

    /// The echoes found, one per beam touched.
    pub fn echoes(&self) -> impl Iterator<Item = FaceEcho> + '_ {
        self.touched.iter().map(|&b| FaceEcho {
            beam: b,
            range_m: self.range[b as usize],
            ts_db: self.ts[b as usize],
            obstacle: self.obstacle[b as usize],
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

/// The face echoes of a ping from a sonar at `own` (north, east, m) with
/// heading (cos, sin) `trig`, over the obstacles in the box `area` of offsets
/// from it (the fan's bounding box), into `hits`.
pub fn faces(
    obstacles: &Obstacles,
    own: (f64, f64),
    trig: (f64, f64),
    beams: &Beams,
    area: ((f64, f64), (f64, f64)),
    hits: &mut BeamHits,
) {
    hits.begin(beams.beams as usize);
    let (lo, hi) = area;
    let (c, s) = trig;
    // World offset to the sonar's frame: ahead, right.
    let local = |x: f64, y: f64| {
        let (dx, dy) = (x - own.0, y - own.1);
        (dx * c + dy * s, -dx * s + dy * c)
    };
    let last = beams.beams as i64 - 1;
    obstacles.for_each_in_box(
        (own.0 + lo.0, own.1 + lo.1),
        (own.0 + hi.0, own.1 + hi.1),
        |p| {
            match p.prim {
                Prim::Circle { c: centre, r } => {
                    let (ax, ry) = local(centre.0, centre.1);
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
                        let ts =
                            face_ts(beams, range, cos_i, 2.0 * r, p.backscatter_db, p.height_m);
                        hits.offer(b as u32, range, ts, p.obstacle);
                    }
                }
                Prim::Segment { a, b: e } => {
                    let (mut a, mut e) = (local(a.0, a.1), local(e.0, e.1));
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
                        let t1 =
                            (-beams.half_fov_rad + (b + 1) as f64 * beams.beam_width_rad).min(hi_t);
                        if t1 < t0 {
                            continue;
                        }
                        let te = theta_f.clamp(t0, t1);
                        let cos_i = (te - theta_f).cos();
                        let range = pd / cos_i;
                        if range < beams.min_range_m || range > beams.max_range_m {
                            continue;
                        }
                        let ts = face_ts(beams, range, cos_i, len, p.backscatter_db, p.height_m);
                        hits.offer(b as u32, range, ts, p.obstacle);
                    }
                }
            }
        },
    );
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
