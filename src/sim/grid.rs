//! A uniform grid over the vehicles, so that a sonar ping looks only at the
//! vehicles near it (a later fleet of thousands keeps per-ping work proportional
//! to the targets actually in reach).
//!
//! Cells are squares of side `cell_m` (the longest sonar range in the world); a
//! query of radius at most `cell_m` visits the 3 x 3 cells around a point. The
//! grid is a sorted list of (cell key, vehicle), rebuilt in place in a step that
//! pings: no allocation once sized.

use crate::model::VehicleState;

/// The grid.
#[derive(Debug, Clone)]
pub struct Grid {
    cell_m: f64,
    entries: Vec<(u64, u32)>,
}

#[inline]
fn key(ix: i64, iy: i64) -> u64 {
    ((ix as u32 as u64) << 32) | (iy as u32 as u64)
}

impl Grid {
    /// An empty grid of `cell_m` cells, sized for `n` vehicles.
    pub fn new(cell_m: f64, n: usize) -> Grid {
        Grid {
            cell_m: cell_m.max(1e-6),
            entries: Vec::with_capacity(n),
        }
    }

    #[inline]
    fn cell(&self, x: f64, y: f64) -> (i64, i64) {
        (
            (x / self.cell_m).floor() as i64,
            (y / self.cell_m).floor() as i64,
        )
    }

    /// Puts every vehicle in its cell.
    pub fn rebuild(&mut self, states: &[VehicleState]) {
        self.entries.clear();
        for (i, s) in states.iter().enumerate() {
            let (ix, iy) = self.cell(s.x_m, s.y_m);
            self.entries.push((key(ix, iy), i as u32));
        }
        self.entries.sort_unstable();
    }

    /// Calls `f` with every vehicle within `cell_m` of (x, y) (and some a little
    /// farther: the caller tests the range), in a fixed order.
    #[inline]
    pub fn for_each_near(&self, x: f64, y: f64, mut f: impl FnMut(usize)) {
        let (cx, cy) = self.cell(x, y);
        for ix in cx - 1..=cx + 1 {
            for iy in cy - 1..=cy + 1 {
                let k = key(ix, iy);
                let start = self.entries.partition_point(|e| e.0 < k);
                for e in &self.entries[start..] {
                    if e.0 != k {
                        break;
                    }
                    f(e.1 as usize);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_vehicles_in_reach() {
        // 400 vehicles on a 20 m lattice, some at negative coordinates.
        let states: Vec<VehicleState> = (0..400)
            .map(|i| VehicleState {
                x_m: (i % 20) as f64 * 20.0 - 200.0,
                y_m: (i / 20) as f64 * 20.0 - 190.0,
                ..Default::default()
            })
            .collect();
        let mut g = Grid::new(50.0, states.len());
        g.rebuild(&states);
        for (px, py) in [(0.0, 0.0), (-123.0, 77.0), (180.0, -190.0)] {
            let mut near = Vec::new();
            g.for_each_near(px, py, |i| near.push(i));
            for (i, s) in states.iter().enumerate() {
                let d = ((s.x_m - px).powi(2) + (s.y_m - py).powi(2)).sqrt();
                if d <= 50.0 {
                    assert!(near.contains(&i), "{i} at {d} m missed");
                }
            }
            // 3 x 3 cells of 50 m hold at most 9 * 9 lattice points.
            assert!(near.len() <= 81);
        }
    }
}
