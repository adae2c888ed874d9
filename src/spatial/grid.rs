//! A hashed uniform grid (Teschner et al., "Optimized Spatial Hashing for
//! Collision Detection of Deformable Objects", VMV 2003): points are binned into
//! square cells of side `cell_m`; cells are hashed into a table of buckets sized
//! to the point count; a query scans the buckets of the cells its disc touches
//! and filters by cell and distance, so hash collisions cost time, never results.

/// floor() as an integer without a libm call (baseline x86-64 has no rounding
/// instruction); exact for |v| < 2^53.
#[inline]
fn floor_i64(v: f64) -> i64 {
    let i = v as i64;
    if (i as f64) > v { i - 1 } else { i }
}

/// A grid over a set of points, rebuilt with [`Grid::rebuild`].
#[derive(Debug, Clone)]
pub struct Grid {
    cell_m: f64,
    inv_cell: f64,
    mask: usize,
    /// Bucket start offsets into `order` (len = buckets + 1).
    start: Vec<u32>,
    /// Scratch copy of `start` used while filling.
    next: Vec<u32>,
    /// Point indices sorted by bucket.
    order: Vec<u32>,
    /// Cell coordinates of each point.
    cell_of: Vec<(i64, i64)>,
    /// Positions as last built.
    pos: Vec<(f64, f64)>,
}

impl Grid {
    /// An empty grid with cells of `cell_m` metres (must be positive).
    pub fn new(cell_m: f64) -> Grid {
        assert!(
            cell_m > 0.0 && cell_m.is_finite(),
            "grid cell must be positive"
        );
        Grid {
            cell_m,
            inv_cell: 1.0 / cell_m,
            mask: 0,
            start: Vec::new(),
            next: Vec::new(),
            order: Vec::new(),
            cell_of: Vec::new(),
            pos: Vec::new(),
        }
    }

    /// Cell side, m.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    #[inline]
    fn cell(&self, x: f64, y: f64) -> (i64, i64) {
        (floor_i64(x * self.inv_cell), floor_i64(y * self.inv_cell))
    }

    #[inline]
    fn bucket(&self, c: (i64, i64)) -> usize {
        // Teschner's primes; wrapping keeps negative cells well spread.
        let h = (c.0.wrapping_mul(73_856_093)) ^ (c.1.wrapping_mul(19_349_663));
        (h as usize) & self.mask
    }

    /// Bins the points (x north, y east). Reuses its buffers: after the first
    /// call with a given number of points it allocates nothing.
    pub fn rebuild(&mut self, points: impl ExactSizeIterator<Item = (f64, f64)>) {
        let n = points.len();
        let buckets = (2 * n).next_power_of_two().max(16);
        self.mask = buckets - 1;
        self.start.clear();
        self.start.resize(buckets + 1, 0);
        self.pos.clear();
        self.cell_of.clear();
        for (x, y) in points {
            self.pos.push((x, y));
            let c = self.cell(x, y);
            self.cell_of.push(c);
            let b = self.bucket(c);
            self.start[b + 1] += 1;
        }
        for b in 0..buckets {
            self.start[b + 1] += self.start[b];
        }
        self.order.clear();
        self.order.resize(n, 0);
        // Fill from the back of each bucket so the order within one is by index.
        self.next.clear();
        self.next.extend_from_slice(&self.start);
        for i in (0..n).rev() {
            let b = self.bucket(self.cell_of[i]);
            self.next[b + 1] -= 1;
            self.order[self.next[b + 1] as usize] = i as u32;
        }
    }

    /// Calls `f(index, distance_m)` for every point within `radius_m` of (x, y),
    /// in no particular order.
    #[inline]
    pub fn for_each_within(&self, x: f64, y: f64, radius_m: f64, mut f: impl FnMut(usize, f64)) {
        if self.pos.is_empty() {
            return;
        }
        let lo = self.cell(x - radius_m, y - radius_m);
        let hi = self.cell(x + radius_m, y + radius_m);
        let r2 = radius_m * radius_m;
        for cx in lo.0..=hi.0 {
            for cy in lo.1..=hi.1 {
                let b = self.bucket((cx, cy));
                let (s, e) = (self.start[b] as usize, self.start[b + 1] as usize);
                for &i in &self.order[s..e] {
                    let i = i as usize;
                    if self.cell_of[i] != (cx, cy) {
                        continue;
                    }
                    let (px, py) = self.pos[i];
                    let (dx, dy) = (px - x, py - y);
                    let d2 = dx * dx + dy * dy;
                    if d2 <= r2 {
                        f(i, d2.sqrt());
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The grid finds exactly the points a brute-force scan finds.
        #[test]
        fn matches_brute_force(
            pts in proptest::collection::vec((-500.0f64..500.0, -500.0f64..500.0), 0..200),
            q in (-600.0f64..600.0, -600.0f64..600.0),
            r in 0.0f64..150.0,
            cell in 1.0f64..80.0,
        ) {
            let mut g = Grid::new(cell);
            g.rebuild(pts.iter().copied());
            let mut found = Vec::new();
            g.for_each_within(q.0, q.1, r, |i, d| found.push((i, d)));
            found.sort_by_key(|p| p.0);
            let brute: Vec<usize> = pts.iter().enumerate()
                .filter(|(_, p)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)) <= r * r)
                .map(|(i, _)| i).collect();
            prop_assert_eq!(found.iter().map(|p| p.0).collect::<Vec<_>>(), brute);
            for (i, d) in found {
                let p = pts[i];
                prop_assert!((d - ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn rebuild_reuses_its_buffers() {
        let mut g = Grid::new(10.0);
        let pts: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, -(i as f64))).collect();
        g.rebuild(pts.iter().copied());
        let cap = (g.order.capacity(), g.start.capacity(), g.pos.capacity());
        g.rebuild(pts.iter().map(|p| (p.0 + 3.0, p.1)));
        assert_eq!(
            cap,
            (g.order.capacity(), g.start.capacity(), g.pos.capacity())
        );
    }
}
