//! A vehicle's own map of what its forward-looking sonar saw: an evidence
//! grid that forgets.
//!
//! Cells of `cell_m` in the world frame, held in a toroidal table of
//! `SIDE x SIDE` slots (a cell's slot is its coordinates modulo `SIDE`; the
//! entry keeps its coordinates, so two cells a table apart never mix). Each
//! ping, in this order (Elfes, "Using occupancy grids for mobile robot
//! perception and navigation", IEEE Computer 22(6), 1989, in its
//! evidence-counting form):
//!
//! 1. forgetting: every cell's evidence `e <- e exp(-dt / tau)` (`tau` =
//!    `forget_s`, `dt` the time since the last ping);
//! 2. free space: a cell inside the fan nearer than the first return of its
//!    beam by more than `FREE_MARGIN_M` was seen empty, `e <- e / 2` (a
//!    vehicle that moved on leaves no trail; a miss of a rock's face costs
//!    half of one hit);
//! 3. hits: each detection adds 1 to the cell it falls in (at most
//!    `MAX_EVIDENCE`);
//! 4. cells below `DROP` are forgotten; cells of at least `occupied`
//!    evidence that have been hit for `persist_s` without a break are the
//!    map's obstacles. A break is a hit on a cell below `RESTART` (3/4): a
//!    cell seen empty has been halved below it, while forgetting alone takes
//!    a hit's 1 there only after `tau ln(4/3)` (15 s at 60 s), so the decay
//!    between two pings of a rock does not restart the count.
//!
//! Clutter is a single hit in a random cell, cleared by the next ping; a rock
//! face returns in every ping, for as long as it is in view. Another vehicle
//! returns from one cell only while it crosses it (a metre cell at 1.5 m/s
//! holds it for 0.7 s) and is seen gone afterwards: the persistence keeps the
//! formation's own vehicles out of the map. The map is sized once and never grows: past
//! `CAPACITY` cells a new hit is left out.

use crate::model::Pose;
use crate::obstacle::echo::Beams;
use crate::sensor::Detection;

/// Evidence below which a new hit starts a cell's persistence over (see 4.
/// above).
const RESTART: f64 = 0.75;
/// Slots on a side of the toroidal table.
const SIDE: usize = 256;
/// Most cells the map holds.
pub const CAPACITY: usize = 4096;
/// A cell this much nearer than its beam's first return was seen empty, m.
pub const FREE_MARGIN_M: f64 = 1.5;
/// Evidence of one hit, and the most a cell holds.
const MAX_EVIDENCE: f64 = 8.0;
/// Cells below this evidence are forgotten.
const DROP: f64 = 0.1;

#[derive(Debug, Clone, Copy)]
struct Cell {
    at: (i32, i32),
    evidence: f64,
    /// Since when its evidence has been at least 1, s.
    since_s: f64,
}

/// The evidence grid.
#[derive(Debug, Clone)]
pub struct EvidenceMap {
    cell_m: f64,
    forget_s: f64,
    occupied_at: f64,
    persist_s: f64,
    beams: Beams,
    /// Per slot, 1 + the index of its cell in `cells` (0: empty).
    slots: Vec<u32>,
    cells: Vec<Cell>,
    /// World centres of the occupied cells (north, east), after the last ping.
    occupied: Vec<(f64, f64)>,
    /// Per beam, the range of its first return in the ping.
    first: Vec<f64>,
    last_ping_s: Option<f64>,
}

impl EvidenceMap {
    /// An empty map of `cell_m` cells that forgets with time constant
    /// `forget_s`, whose cells of at least `occupied` evidence are obstacles,
    /// fed by a sonar with these beams.
    pub fn new(
        cell_m: f64,
        forget_s: f64,
        (occupied, persist_s): (f64, f64),
        beams: Beams,
    ) -> EvidenceMap {
        EvidenceMap {
            cell_m,
            forget_s,
            occupied_at: occupied,
            persist_s,
            beams,
            slots: vec![0; SIDE * SIDE],
            cells: Vec::with_capacity(CAPACITY),
            occupied: Vec::with_capacity(CAPACITY),
            first: vec![0.0; beams.beams as usize],
            last_ping_s: None,
        }
    }

    #[inline]
    fn cell_of(&self, x: f64, y: f64) -> (i32, i32) {
        (
            (x / self.cell_m).floor() as i32,
            (y / self.cell_m).floor() as i32,
        )
    }

    #[inline]
    fn slot(at: (i32, i32)) -> usize {
        at.0.rem_euclid(SIDE as i32) as usize * SIDE + at.1.rem_euclid(SIDE as i32) as usize
    }

    #[inline]
    fn centre(&self, at: (i32, i32)) -> (f64, f64) {
        (
            (at.0 as f64 + 0.5) * self.cell_m,
            (at.1 as f64 + 0.5) * self.cell_m,
        )
    }

    /// The occupied cells' centres (north, east), m.
    pub fn occupied(&self) -> &[(f64, f64)] {
        &self.occupied
    }

    /// Takes these cell centres as the occupied cells (for tests of what
    /// reads the map).
    #[cfg(test)]
    pub(crate) fn set_occupied(&mut self, cells: &[(f64, f64)]) {
        self.occupied.clear();
        self.occupied.extend_from_slice(cells);
    }

    /// Cells held.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The evidence of the cell holding (x, y) (0 when it holds none).
    pub fn evidence_at(&self, x: f64, y: f64) -> f64 {
        let at = self.cell_of(x, y);
        match self.slots[Self::slot(at)] {
            0 => 0.0,
            k if self.cells[k as usize - 1].at == at => self.cells[k as usize - 1].evidence,
            _ => 0.0,
        }
    }

    /// One ping from a sonar at `own` at time `t_s`: its `detections`, of
    /// which those for which `skip` is true (the tracked target's) add no hit.
    pub fn ping(
        &mut self,
        t_s: f64,
        own: &Pose,
        detections: &[Detection],
        mut skip: impl FnMut(usize, &Detection) -> bool,
    ) {
        let decay = match self.last_ping_s {
            Some(t0) => (-(t_s - t0).max(0.0) / self.forget_s).exp(),
            None => 1.0,
        };
        self.last_ping_s = Some(t_s);
        let b = self.beams;
        self.first.fill(b.max_range_m);
        let beam_of = |bearing: f64| {
            let k = ((bearing + b.half_fov_rad) / b.beam_width_rad).floor();
            (k >= 0.0 && k < b.beams as f64).then_some(k as usize)
        };
        for d in detections {
            if let Some(k) = beam_of(d.bearing_rad) {
                self.first[k] = self.first[k].min(d.range_m);
            }
        }
        let (s, c) = own.psi_rad.sin_cos();
        for cell in &mut self.cells {
            cell.evidence *= decay;
            let p = (
                (cell.at.0 as f64 + 0.5) * self.cell_m - own.x_m,
                (cell.at.1 as f64 + 0.5) * self.cell_m - own.y_m,
            );
            let (ahead, right) = (p.0 * c + p.1 * s, -p.0 * s + p.1 * c);
            let r = ahead.hypot(right);
            if r < b.min_range_m || ahead <= 0.0 {
                continue;
            }
            if let Some(k) = beam_of(right.atan2(ahead))
                && r < self.first[k] - FREE_MARGIN_M
            {
                cell.evidence *= 0.5;
            }
        }
        for (i, d) in detections.iter().enumerate() {
            if skip(i, d) {
                continue;
            }
            let th = own.psi_rad + d.bearing_rad;
            let at = self.cell_of(
                own.x_m + d.range_m * th.cos(),
                own.y_m + d.range_m * th.sin(),
            );
            let slot = Self::slot(at);
            match self.slots[slot] {
                k if k > 0 && self.cells[k as usize - 1].at == at => {
                    let c = &mut self.cells[k as usize - 1];
                    if c.evidence < RESTART {
                        c.since_s = t_s;
                    }
                    c.evidence = (c.evidence + 1.0).min(MAX_EVIDENCE);
                }
                k if k > 0 => {
                    // The slot holds a cell a table away: the nearer one
                    // (this hit's) takes it over.
                    self.cells[k as usize - 1] = Cell {
                        at,
                        evidence: 1.0,
                        since_s: t_s,
                    };
                }
                _ if self.cells.len() < CAPACITY => {
                    self.cells.push(Cell {
                        at,
                        evidence: 1.0,
                        since_s: t_s,
                    });
                    self.slots[slot] = self.cells.len() as u32;
                }
                _ => {}
            }
        }
        // Forget the faint cells (swap-remove, mending the moved cell's slot).
        let mut i = 0;
        while i < self.cells.len() {
            if self.cells[i].evidence < DROP {
                self.slots[Self::slot(self.cells[i].at)] = 0;
                self.cells.swap_remove(i);
                if i < self.cells.len() {
                    self.slots[Self::slot(self.cells[i].at)] = i as u32 + 1;
                }
            } else {
                i += 1;
            }
        }
        self.occupied.clear();
        for k in 0..self.cells.len() {
            let c = &self.cells[k];
            if c.evidence >= self.occupied_at && t_s - c.since_s >= self.persist_s {
                let c = self.centre(self.cells[k].at);
                self.occupied.push(c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    fn det(range_m: f64, bearing_deg: f64) -> Detection {
        Detection {
            range_m,
            bearing_rad: bearing_deg.to_radians(),
            intensity_db: 20.0,
        }
    }

    #[test]
    fn a_steady_echo_is_an_obstacle_clutter_and_moving_echoes_are_not() {
        let mut m = EvidenceMap::new(1.0, 60.0, (2.0, 0.0), beams());
        let own = Pose::default();
        // One hit: not yet an obstacle.
        m.ping(0.0, &own, &[det(30.2, 0.5)], |_, _| false);
        assert!(m.occupied().is_empty());
        assert_eq!(m.evidence_at(30.2, 0.26), 1.0);
        // The same place again: 1 e^(-0.2/60) + 1 >= 2 fails by the decay;
        // a third hit makes it one.
        m.ping(0.2, &own, &[det(30.2, 0.5)], |_, _| false);
        m.ping(0.4, &own, &[det(30.2, 0.5)], |_, _| false);
        assert_eq!(m.occupied().len(), 1);
        let (x, y) = m.occupied()[0];
        assert_eq!((x, y), (30.5, 0.5));
        // Seen empty: the beam's first return is now 60 m away, so the cell
        // at 30 m halves each ping until it is no obstacle and then forgotten.
        for k in 0..3 {
            m.ping(0.6 + 0.2 * k as f64, &own, &[det(60.0, 0.5)], |_, _| false);
        }
        assert!(m.evidence_at(30.2, 0.26) < 2.0);
        // A skipped detection adds nothing.
        let mut n = EvidenceMap::new(1.0, 60.0, (2.0, 0.0), beams());
        for k in 0..5 {
            n.ping(0.2 * k as f64, &own, &[det(20.0, 0.0)], |_, _| true);
        }
        assert!(n.is_empty());
    }

    #[test]
    fn an_echo_must_persist_to_be_an_obstacle() {
        let mut m = EvidenceMap::new(1.0, 60.0, (2.0, 1.0), beams());
        let own = Pose::default();
        for k in 0..5 {
            m.ping(0.2 * k as f64, &own, &[det(30.2, 0.5)], |_, _| false);
        }
        assert!(m.occupied().is_empty(), "0.8 s is not 1 s");
        m.ping(1.0, &own, &[det(30.2, 0.5)], |_, _| false);
        assert_eq!(m.occupied().len(), 1);
    }

    #[test]
    fn evidence_forgets_with_its_time_constant() {
        let mut m = EvidenceMap::new(1.0, 10.0, (2.0, 0.0), beams());
        let own = Pose::default();
        m.ping(0.0, &own, &[det(30.2, 0.5)], |_, _| false);
        // Behind the sonar now (it turned round): only forgetting acts.
        let back = Pose {
            psi_rad: std::f64::consts::PI,
            ..Pose::default()
        };
        m.ping(10.0, &back, &[], |_, _| false);
        assert!((m.evidence_at(30.2, 0.26) - (-1f64).exp()).abs() < 1e-12);
        m.ping(40.0, &back, &[], |_, _| false);
        assert!(m.is_empty());
    }
}
