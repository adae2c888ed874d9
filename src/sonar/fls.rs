//! The forward-looking sonar as a sensor: one ping turns the targets near the
//! vehicle into unlabeled detections.
//!
//! A ping, for the targets offered to it (every other vehicle near enough) and
//! the obstacles in its fan's bounding box (when the world has any):
//! 1. keeps the vehicles inside the fan ([`Fan::contains`]) with their true
//!    range and bearing, adds each obstacle face's echo in every beam it spans
//!    (its nearest range in that beam, [`crate::obstacle::echo`]), and sorts
//!    them all by range (ties by arena index, obstacles after vehicles);
//! 2. occlusion: a target whose beam already holds a nearer target (vehicle
//!    or face) is not seen, so a rock hides the vehicle behind it and a
//!    vehicle hides the face behind it;
//! 3. detection: the echo's SNR is the sonar equation's mean plus a Gaussian
//!    fluctuation ([`SonarEquation`]), with a vehicle's target strength or the
//!    face's; the target is detected when it clears DT;
//! 4. the detection's range and bearing get Gaussian noise and are quantized to
//!    their cell and beam centres; one pushed out of the fan is lost (a face's
//!    echo keeps its beam: the face fills it, so only its range is noisy);
//! 5. clutter: a Poisson number of false detections (mean `clutter_per_ping`),
//!    uniform over beams and range cells, with levels DT + an exponential of
//!    mean 3 dB (the tail of the noise above the threshold);
//! 6. with a seabed, bottom echoes where the fan meets it ([`super::bottom`]);
//! 7. the detections are sorted by bearing then range, as a sonar image is read,
//!    so their order says nothing of their origin.
//!
//! What made each detection ([`Origin`]) is kept beside them for statistics and
//! tests only; an estimator sees the detections alone.

use rand_chacha::ChaCha8Rng;

use crate::angle::deg_to_rad;
use crate::model::Pose;
use crate::obstacle::Obstacles;
use crate::obstacle::echo::{self, BeamHits, Beams};
use crate::sensor::{Contact, Detection, Look, Measurements, Origin, Sensor};

use super::SonarParams;
use super::aperture::Aperture;
use super::bottom::Bottom;
use super::equation::SonarEquation;
use super::fan::Fan;
use super::noise::{Normals, exponential, poisson, poisson_below, sensor_rng, uniform};
use super::ping::{PingClock, effective_rate_hz};

/// A target inside the fan: its offset along (`ahead`) and across (`right`) the
/// sonar axis, m.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    id: u32,
    /// Beam (the last one for a bearing exactly on the starboard edge).
    beam: u32,
    /// The bearing `right.atan2(ahead)`, rad (NaN until the ping fires).
    bearing_rad: f64,
    /// The squared range when offered, the range (its root) once fired.
    range_m: f64,
    ahead: f64,
    right: f64,
    /// An obstacle face's target strength, dB (unused for a vehicle).
    ts_db: f64,
}

/// Candidates of obstacle faces carry this bit in their id.
const FACE: u32 = 1 << 31;

/// The position of a detection in the sonar image, as one sort key: beam, then
/// range cell.
#[inline]
fn image_key(beam: u32, cell: u32) -> u64 {
    ((beam as u64) << 32) | cell as u64
}

/// A ping's working buffers, one set per thread, shared by its sonars.
struct Scratch {
    /// The targets inside the fan.
    candidates: Vec<Candidate>,
    /// Their sort keys: range bits, arena index, position.
    order: Vec<u128>,
    /// Per beam, the last ping (stamp) that put a target in it.
    beam_stamp: Vec<u32>,
    stamp: u32,
    /// Detections, before sorting.
    image: Vec<(Detection, Origin)>,
    /// Their sort keys: image position, then index into `image`.
    image_order: Vec<u128>,
    /// The obstacle faces in each beam.
    faces: BeamHits,
}

/// Stable insertion sort of detections (with their origins) by intensity
/// ([`f64::total_cmp`]).
#[cold]
fn sort_run_by_intensity(d: &mut [Detection], o: &mut [Origin]) {
    for i in 1..d.len() {
        let mut j = i;
        while j > 0 && d[j - 1].intensity_db.total_cmp(&d[j].intensity_db).is_gt() {
            d.swap(j - 1, j);
            o.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// Adds a detection at image position `key` to a ping's image and its keys.
#[inline]
fn push_image(
    image: &mut Vec<(Detection, Origin)>,
    order: &mut Vec<u128>,
    key: u64,
    d: Detection,
    o: Origin,
) {
    order.push((key as u128) << 64 | image.len() as u128);
    image.push((d, o));
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = const {
        std::cell::RefCell::new(Scratch {
            candidates: Vec::new(),
            order: Vec::new(),
            beam_stamp: Vec::new(),
            stamp: 0,
            image: Vec::new(),
            image_order: Vec::new(),
            faces: BeamHits::new(),
        })
    };
}

/// The world's obstacles as a ping sees them: the obstacles, the sonar's
/// position (north, east, m) and its heading (cos, sin).
pub type Faces<'a> = (&'a Obstacles, (f64, f64), (f64, f64));

/// The targets offered to a ping (see [`Fls::ping`]).
pub struct Offers<'a> {
    fan: &'a Fan,
    aperture: &'a Aperture,
    /// The sonar's pitch, (cos, sin).
    pitch: (f64, f64),
    candidates: &'a mut Vec<Candidate>,
}

impl Offers<'_> {
    /// Offers target `id` at offset (`dx`, `dy`) (north, east, m) from a sonar
    /// with heading (cos, sin) `trig`, level with it; kept if inside the fan.
    #[inline]
    pub fn offer(&mut self, id: usize, dx: f64, dy: f64, trig: (f64, f64)) {
        self.offer_at(id, dx, dy, 0.0, trig);
    }

    /// Offers target `id` at offset (`dx`, `dy`, `dz`) (north, east, down, m);
    /// kept if inside the fan: the slant range within its limits, the
    /// horizontal bearing within its width and the elevation within its
    /// vertical aperture ([`Aperture`]). The detection's range is the slant
    /// range (what the sonar measures), its bearing the horizontal one.
    #[inline]
    pub fn offer_at(&mut self, id: usize, dx: f64, dy: f64, dz: f64, trig: (f64, f64)) {
        // `Fan::contains`'s test, evaluated without branches on its outcome
        // (whether a neighbour is inside the fan is a coin toss a branch
        // predictor loses): the candidate is written in any case and kept if
        // inside.
        let f = self.fan;
        let r2 = dx * dx + dy * dy;
        // The slant range's square (r2 itself, bit for bit, when level).
        let s2 = r2 + dz * dz;
        let ahead = dx * trig.0 + dy * trig.1;
        let ring = (s2 <= f.max_range_m * f.max_range_m) & (s2 >= f.min_range_m * f.min_range_m);
        let tall = if dz == 0.0 && self.pitch.1 == 0.0 {
            self.aperture.level_sees()
        } else {
            self.aperture.sees(r2.sqrt(), -dz, self.pitch)
        };
        // Its cone test `ahead >= cos(fov / 2) sqrt(r2)` without the root:
        // for a field of view up to 180 degrees, on the squares, unless they
        // are within a relative 1e-9 of each other (rounding then might
        // decide), where the root is taken as `contains` takes it.
        let ch = f.cos_half_fov;
        let (lhs, rhs) = (ahead * ahead, ch * ch * r2);
        let surely_in = (ahead >= 0.0) & (lhs > rhs * (1.0 + 1e-9));
        let surely_out = (ahead < 0.0) | (lhs < rhs * (1.0 - 1e-9));
        let cone = if ch >= 0.0 && (surely_in | surely_out) {
            surely_in
        } else {
            ahead >= ch * r2.sqrt()
        };
        let n = self.candidates.len();
        self.candidates.push(Candidate {
            id: id as u32,
            beam: 0,
            bearing_rad: f64::NAN,
            range_m: s2,
            ahead,
            right: -dx * trig.1 + dy * trig.0,
            ts_db: 0.0,
        });
        self.candidates.truncate(n + (ring & cone & tall) as usize);
    }
}

/// A forward-looking sonar with its own random generator (its working
/// buffers are shared per thread, see [`Fls::ping`]).
#[derive(Debug, Clone)]
pub struct Fls {
    /// Beams and cells.
    pub fan: Fan,
    /// The vertical aperture.
    pub aperture: Aperture,
    /// The sonar's pitch at the ping being sent, rad (its vehicle's; set by
    /// [`Sensor::sense`], 0 for [`Fls::ping_offsets`]).
    pub pitch_rad: f64,
    /// (cos, sin) of `pitch_rad`.
    pub pitch_trig: (f64, f64),
    /// The seabed it sees (None: no bottom echoes).
    pub bottom: Option<Bottom>,
    /// Its altitude over the seabed at the ping being sent, m (set by
    /// [`Sensor::sense`] with a seabed).
    pub altitude_m: f64,
    /// The sonar equation.
    pub equation: SonarEquation,
    range_sigma_m: f64,
    bearing_sigma_rad: f64,
    clutter_per_ping: f64,
    exp_neg_clutter: f64,
    rate_hz: f64,
    clock: PingClock,
    rng: ChaCha8Rng,
    normals: &'static Normals,
    /// Pings sent so far.
    pub pings: u64,
    /// The most targets a ping can be offered (the other vehicles of the
    /// world): the thread's buffers are sized for it at the first ping, so
    /// later pings never grow them.
    max_targets: usize,
}

impl Fls {
    /// The sonar of vehicle `vehicle`, stepping at `dt_s`, drawing from the
    /// generator of (`seed`, `vehicle`).
    pub fn new(p: &SonarParams, dt_s: f64, seed: u64, vehicle: usize) -> Fls {
        let fan = Fan::new(p);
        let rate_hz = effective_rate_hz(p.ping_rate_hz, p.max_range_m, p.sound_speed_mps, dt_s);
        Fls {
            fan,
            aperture: Aperture::new(p),
            pitch_rad: 0.0,
            pitch_trig: (1.0, 0.0),
            bottom: None,
            altitude_m: f64::INFINITY,
            equation: SonarEquation::new(p),
            range_sigma_m: p.range_sigma_m,
            bearing_sigma_rad: deg_to_rad(p.bearing_sigma_deg),
            clutter_per_ping: p.clutter_per_ping,
            exp_neg_clutter: (-p.clutter_per_ping).exp(),
            rate_hz,
            clock: PingClock::new(rate_hz),
            rng: sensor_rng(seed, vehicle),
            normals: Normals::shared(),
            pings: 0,
            max_targets: 64,
        }
    }

    /// The effective ping rate, Hz ([`effective_rate_hz`]).
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Mean false detections per ping.
    pub fn clutter_per_ping(&self) -> f64 {
        self.clutter_per_ping
    }

    /// Detections a ping may hold: a target per beam and four times the mean
    /// clutter and the most bottom echoes (more is possible and only grows
    /// the lists).
    pub fn detections_capacity(&self) -> usize {
        let f = &self.fan;
        let bottom = self.bottom.as_ref().map_or(0.0, |b| {
            4.0 * b.echoes_per_m2 * f.half_fov_rad * f.max_range_m * f.max_range_m
        });
        f.beams as usize + (4.0 * self.clutter_per_ping + bottom) as usize + 16
    }

    /// Standard deviations of a detection's range (m) and bearing (rad) about
    /// the truth: noise and quantization, `sqrt(sigma^2 + cell^2 / 12)`.
    pub fn measurement_sigmas(&self) -> (f64, f64) {
        let q = |s: f64, w: f64| (s * s + w * w / 12.0).sqrt();
        (
            q(self.range_sigma_m, self.fan.cell_m),
            q(self.bearing_sigma_rad, self.fan.beam_width_rad),
        )
    }

    /// Whether a ping is sent in the step starting at `t_s` (advances the clock).
    #[inline]
    pub fn due(&mut self, t_s: f64) -> bool {
        self.clock.due(t_s)
    }

    /// Sends a ping over the targets that `targets` offers (each target once,
    /// in any order), writing its detections and their origins into `out`
    /// (which the caller has cleared; its time and delivery flag are the
    /// caller's). The working buffers are shared by every sonar on the thread
    /// (a fleet's sonars then do not crowd the cache).
    pub fn ping(&mut self, targets: impl FnOnce(&mut Offers<'_>), out: &mut Measurements) {
        self.ping_among(targets, None, out);
    }

    /// [`ping`](Self::ping) in a world with obstacles: `faces` is the world's
    /// obstacles with the sonar's position (north, east, m) and heading
    /// (cos, sin); their faces in the fan are echoes of this ping, and
    /// occlude and are occluded beam by beam with the vehicles.
    pub fn ping_among(
        &mut self,
        targets: impl FnOnce(&mut Offers<'_>),
        faces: Option<Faces<'_>>,
        out: &mut Measurements,
    ) {
        let cap = self.detections_capacity();
        let beams = self.fan.beams as usize;
        SCRATCH.with_borrow_mut(|s| {
            s.candidates.clear();
            s.order.clear();
            s.image.clear();
            s.image_order.clear();
            // Sized once per thread (the first ping), never grown afterwards.
            s.candidates.reserve(self.max_targets + beams);
            s.order.reserve(self.max_targets + beams);
            s.image.reserve(cap);
            s.image_order.reserve(cap);
            targets(&mut Offers {
                fan: &self.fan,
                aperture: &self.aperture,
                pitch: self.pitch_trig,
                candidates: &mut s.candidates,
            });
            let with_faces = if let Some((obstacles, at, trig)) = faces {
                let area = self.fan.bounding_box(trig);
                echo::faces(obstacles, at, trig, &self.beams(), area, &mut s.faces);
                !s.faces.is_empty()
            } else {
                false
            };
            self.fire_at(s, with_faces, out);
        });
    }

    /// The fan as the obstacle echoes need it.
    pub fn beams(&self) -> Beams {
        Beams {
            half_fov_rad: self.fan.half_fov_rad,
            beam_width_rad: self.fan.beam_width_rad,
            beams: self.fan.beams,
            min_range_m: self.fan.min_range_m,
            max_range_m: self.fan.max_range_m,
            cell_m: self.fan.cell_m,
        }
    }

    /// A ping over targets at these offsets (id, north, east, m) from a sonar
    /// with heading (cos, sin) `trig`.
    pub fn ping_offsets(
        &mut self,
        targets: &[(usize, f64, f64)],
        trig: (f64, f64),
        out: &mut Measurements,
    ) {
        out.clear();
        self.ping(
            |o| {
                for &(id, dx, dy) in targets {
                    o.offer(id, dx, dy, trig);
                }
            },
            out,
        );
    }

    fn fire_at(&mut self, s: &mut Scratch, with_faces: bool, out: &mut Measurements) {
        self.pings += 1;
        let beams = self.fan.beams as usize;
        if s.beam_stamp.len() < beams {
            s.beam_stamp.resize(beams, 0);
        }
        s.stamp = s.stamp.wrapping_add(1);
        if s.stamp == 0 {
            s.beam_stamp.fill(0);
            s.stamp = 1;
        }
        // Each candidate's beam first: independent of each other, these pipeline.
        let fan = self.fan;
        for c in &mut s.candidates {
            // The range (`Fan::contains`'s), from the square kept by the offer.
            c.range_m = c.range_m.sqrt();
            c.bearing_rad = c.right.atan2(c.ahead);
            // A bearing exactly on the starboard edge belongs to the last beam.
            c.beam = fan.beam_of(c.bearing_rad).unwrap_or(fan.beams - 1);
        }
        if with_faces {
            for e in s.faces.echoes() {
                s.candidates.push(Candidate {
                    id: FACE | e.obstacle,
                    beam: e.beam,
                    bearing_rad: fan.beam_centre(e.beam),
                    range_m: e.range_m,
                    ahead: 0.0,
                    right: 0.0,
                    ts_db: e.ts_db,
                });
            }
        }
        // By range, ties by arena index: a non-negative range's bits order like
        // the range itself, so one integer key per candidate sorts them.
        s.order.clear();
        s.order
            .extend(s.candidates.iter().enumerate().map(|(k, c)| {
                ((c.range_m.to_bits() as u128) << 64) | ((c.id as u128) << 32) | k as u128
            }));
        s.order.sort_unstable();
        s.image.clear();
        s.image_order.clear();
        for &key in &s.order {
            let c = s.candidates[key as u32 as usize];
            let slot = &mut s.beam_stamp[c.beam as usize];
            if *slot == s.stamp {
                continue; // occluded by a nearer target in this beam
            }
            *slot = s.stamp;
            let face = c.id & FACE != 0;
            let mean = if face {
                self.equation.snr_of_db(c.range_m, c.ts_db)
            } else {
                self.equation.snr_db(c.range_m)
            };
            let snr = mean + self.equation.fluctuation_db * self.normals.draw(&mut self.rng);
            if snr < self.equation.threshold_db {
                continue;
            }
            let r = c.range_m + self.range_sigma_m * self.normals.draw(&mut self.rng);
            // The bearing `atan2(right, ahead) + noise` is needed only as its
            // beam; a face fills its beam and keeps it.
            let beam = if face {
                Some(c.beam)
            } else {
                let turn = self.bearing_sigma_rad * self.normals.draw(&mut self.rng);
                fan.beam_of(c.bearing_rad + turn)
            };
            let (Some(cell), Some(beam)) = (fan.cell_of(r), beam) else {
                continue;
            };
            push_image(
                &mut s.image,
                &mut s.image_order,
                image_key(beam, cell),
                Detection {
                    range_m: fan.cell_centre(cell),
                    bearing_rad: fan.beam_centre(beam),
                    intensity_db: snr,
                },
                if face {
                    Origin::Obstacle(c.id & !FACE)
                } else {
                    Origin::Vehicle(c.id)
                },
            );
        }
        let k = if self.clutter_per_ping > 0.0 {
            poisson_below(&mut self.rng, self.exp_neg_clutter)
        } else {
            0
        };
        for _ in 0..k {
            let beam = ((uniform(&mut self.rng) * fan.beams as f64) as u32).min(fan.beams - 1);
            let cell = ((uniform(&mut self.rng) * fan.cells as f64) as u32).min(fan.cells - 1);
            let level = self.equation.threshold_db + exponential(&mut self.rng, 3.0);
            push_image(
                &mut s.image,
                &mut s.image_order,
                image_key(beam, cell),
                Detection {
                    range_m: fan.cell_centre(cell),
                    bearing_rad: fan.beam_centre(beam),
                    intensity_db: level,
                },
                Origin::Clutter,
            );
        }
        if self.bottom.is_some() {
            self.bottom_echoes(s);
        }
        // By bearing then range: the beam and cell centres grow with their
        // indices, so the indices order them; ties by intensity, then in the
        // order found (as a stable sort of the detections would leave them).
        // One integer key per detection sorts by position and order found;
        // the rare runs of one position are then put in intensity order.
        s.image_order.sort_unstable();

        // (Two detections in one cell are rare: noted while copying, so that
        // the usual ping needs no second pass.)
        let mut tie = false;
        let mut last = None;
        for &key in &s.image_order {
            let position = (key >> 64) as u64;
            tie |= last == Some(position);
            last = Some(position);
            let (d, o) = s.image[key as u64 as usize];
            out.detections.push(d);
            out.origins.push(o);
        }
        if tie {
            sort_ties_by_intensity(&s.image_order, out);
        }
    }
}

impl Fls {
    /// The bottom's echoes of this ping ([`Bottom`]): a Poisson number over
    /// the lit band, uniform over its area and across the beams.
    #[cold]
    fn bottom_echoes(&mut self, s: &mut Scratch) {
        let Some(bottom) = &self.bottom else { return };
        let fan = self.fan;
        let Some(band) = Bottom::band(
            self.altitude_m,
            self.pitch_rad,
            self.aperture.half_rad,
            self.aperture.tilt_rad,
            (fan.min_range_m, fan.max_range_m),
        ) else {
            return;
        };
        let k = poisson(
            &mut self.rng,
            bottom.mean_echoes(&band, 2.0 * fan.half_fov_rad),
        );
        let (n2, f2) = (band.near_m * band.near_m, band.far_m * band.far_m);
        for _ in 0..k {
            let beam = ((uniform(&mut self.rng) * fan.beams as f64) as u32).min(fan.beams - 1);
            let r = (n2 + uniform(&mut self.rng) * (f2 - n2)).sqrt();
            let level = self.equation.threshold_db + exponential(&mut self.rng, 3.0);
            let Some(cell) = fan.cell_of(r) else { continue };
            push_image(
                &mut s.image,
                &mut s.image_order,
                image_key(beam, cell),
                Detection {
                    range_m: fan.cell_centre(cell),
                    bearing_rad: fan.beam_centre(beam),
                    intensity_db: level,
                },
                Origin::Bottom,
            );
        }
    }
}

/// Puts each run of detections at one image position (`keys`, sorted, in the
/// ping's order) in intensity order.
#[cold]
#[inline(never)]
fn sort_ties_by_intensity(keys: &[u128], ping: &mut Measurements) {
    let mut a = 0;
    while a < keys.len() {
        let mut b = a + 1;
        while b < keys.len() && keys[b] >> 64 == keys[a] >> 64 {
            b += 1;
        }
        if b - a > 1 {
            sort_run_by_intensity(&mut ping.detections[a..b], &mut ping.origins[a..b]);
        }
        a = b;
    }
}

impl Sensor for Fls {
    /// A ping when one is due: every other vehicle that may lie in the fan's
    /// bounding box is offered (the sonar keeps those inside the fan and sorts
    /// them, so the order does not matter).
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        let t_s = look.scene.t_s;
        if !self.due(t_s) {
            return;
        }
        let own = look.own();
        let trig = own.trig();
        let (z, poses) = (own.z_m, look.scene.poses);
        self.pitch_rad = own.theta_rad;
        self.pitch_trig = own.pitch_trig();
        if let Some(b) = &self.bottom {
            self.altitude_m = b.seabed.altitude_m(own.x_m, own.y_m, z);
        }
        let area = self.fan.bounding_box(trig);
        let faces = look.scene.obstacles.map(|o| (o, (own.x_m, own.y_m), trig));
        self.ping_among(
            |offers| {
                look.scene.around(look.me, area, |j, dx, dy| {
                    offers.offer_at(j, dx, dy, poses[j].z_m - z, trig)
                })
            },
            faces,
            out,
        );
        out.delivered = true;
        out.pinged = true;
        out.t_s = t_s;
        out.detection_sigmas = self.measurement_sigmas();
    }

    fn reach_m(&self) -> f64 {
        self.fan.max_range_m
    }

    #[inline]
    fn in_view(&self, truth: &Contact, own: &Pose) -> bool {
        let fan = &self.fan;
        let (h, dz) = (truth.range_m, truth.dz_m);
        let slant = if dz == 0.0 {
            h
        } else {
            (h * h + dz * dz).sqrt()
        };
        slant >= fan.min_range_m
            && slant <= fan.max_range_m
            && truth.dx_m * own.cos_psi + truth.dy_m * own.sin_psi >= fan.cos_half_fov * h
            && self.aperture.sees(h, -dz, own.pitch_trig())
    }

    /// Sizes the ping buffers for up to `others` targets (the world's other
    /// vehicles) and a ping's detections.
    fn prepare(&mut self, others: usize, out: &mut Measurements) {
        self.max_targets = self.max_targets.max(others);
        let cap = self.detections_capacity();
        out.detections.reserve(cap);
        out.origins.reserve(cap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Which of these offsets an offer keeps, with the range it keeps.
    fn kept(fan: &Fan, points: &[(f64, f64)], trig: (f64, f64)) -> Vec<(u32, f64)> {
        let mut candidates = Vec::with_capacity(points.len());
        let mut offers = Offers {
            fan,
            aperture: &Aperture::new(&SonarParams::default()),
            pitch: (1.0, 0.0),
            candidates: &mut candidates,
        };
        for (id, &(dx, dy)) in points.iter().enumerate() {
            offers.offer(id, dx, dy, trig);
        }
        candidates
            .iter()
            .map(|c| (c.id, c.range_m.sqrt()))
            .collect()
    }

    #[test]
    fn an_offer_keeps_exactly_what_the_fan_contains_also_at_its_edges() {
        for fov_deg in [120.0, 90.0, 180.0, 130.0, 200.0] {
            let p = SonarParams {
                fov_deg,
                max_range_m: 40.0,
                min_range_m: 1.0,
                ..SonarParams::default()
            };
            let fan = Fan::new(&p);
            let psi: f64 = 0.3;
            let trig = (psi.cos(), psi.sin());
            // Bearings a few ulps around each fan edge and ranges around the
            // ring's edges, plus a spread of others.
            let mut points = Vec::new();
            for edge in [-fan.half_fov_rad, fan.half_fov_rad] {
                for k in -300..=300 {
                    let b = edge + k as f64 * 2e-16;
                    for r in [
                        0.5,
                        1.0,
                        1.0 + 1e-15,
                        7.3,
                        39.999999999999,
                        40.0,
                        40.0 + 1e-14,
                    ] {
                        points.push((r * (psi + b).cos(), r * (psi + b).sin()));
                    }
                }
            }
            for k in 0..2000 {
                let (b, r) = (k as f64 * 0.0137, 0.5 + (k % 97) as f64 * 0.43);
                points.push((r * b.cos(), r * b.sin()));
            }
            let want: Vec<(u32, f64)> = points
                .iter()
                .enumerate()
                .filter_map(|(id, &(dx, dy))| fan.contains(dx, dy, trig).map(|r| (id as u32, r)))
                .collect();
            let got = kept(&fan, &points, trig);
            assert_eq!(got, want, "fov {fov_deg}");
            assert!(
                want.len() > 1000 && want.len() < points.len(),
                "fov {fov_deg}"
            );
        }
    }
}
