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
    /// Positions, in arena order (kept only to know whether the grid is empty
    /// and to rebuild; queries read the bucket-ordered copies below).
    pos: Vec<(f64, f64)>,
    /// Cell and position of `order[k]` at `k`: a query scans each bucket's
    /// points contiguously, without going back to the arena order.
    sorted: Vec<Binned>,
}

/// A point as stored in its bucket.
#[derive(Debug, Clone, Copy, Default)]
struct Binned {
    cx: i64,
    cy: i64,
    x: f64,
    y: f64,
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
            sorted: Vec::new(),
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
        self.sorted.clear();
        self.sorted.resize(n, Binned::default());
        for i in (0..n).rev() {
            let c = self.cell_of[i];
            let b = self.bucket(c);
            self.next[b + 1] -= 1;
            let k = self.next[b + 1] as usize;
            self.order[k] = i as u32;
            let (x, y) = self.pos[i];
            self.sorted[k] = Binned {
                cx: c.0,
                cy: c.1,
                x,
                y,
            };
        }
    }

    /// Calls `f(index, distance_m)` for every point within `radius_m` of (x, y),
    /// in no particular order (by cell, then by index within a cell).
    #[inline]
    pub fn for_each_within(&self, x: f64, y: f64, radius_m: f64, mut f: impl FnMut(usize, f64)) {
        let r2 = radius_m * radius_m;
        self.for_each_in_box(
            (x - radius_m, y - radius_m),
            (x + radius_m, y + radius_m),
            |i, px, py| {
                let (dx, dy) = (px - x, py - y);
                let d2 = dx * dx + dy * dy;
                if d2 <= r2 {
                    f(i, d2.sqrt());
                }
            },
        );
    }

    /// Calls `f(index, x, y)` for every point in the cells that the box from
    /// `lo` to `hi` (north, east, m) touches: every point inside the box, and
    /// some outside it, which the caller filters. The order is by cell (north,
    /// then east), then by index within a cell.
    #[inline]
    pub fn for_each_in_box(
        &self,
        lo: (f64, f64),
        hi: (f64, f64),
        mut f: impl FnMut(usize, f64, f64),
    ) {
        if self.pos.is_empty() {
            return;
        }
        let lo = self.cell(lo.0, lo.1);
        let hi = self.cell(hi.0, hi.1);
        for cx in lo.0..=hi.0 {
            for cy in lo.1..=hi.1 {
                let b = self.bucket((cx, cy));
                let (s, e) = (self.start[b] as usize, self.start[b + 1] as usize);
                for (p, &i) in self.sorted[s..e].iter().zip(&self.order[s..e]) {
                    if p.cx == cx && p.cy == cy {
                        f(i as usize, p.x, p.y);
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

        /// A box query reports every point inside the box, each once, with its
        /// position.
        #[test]
        fn box_covers_every_point_inside(
            pts in proptest::collection::vec((-500.0f64..500.0, -500.0f64..500.0), 0..200),
            lo in (-600.0f64..600.0, -600.0f64..600.0),
            size in (0.0f64..300.0, 0.0f64..300.0),
            cell in 1.0f64..80.0,
        ) {
            let hi = (lo.0 + size.0, lo.1 + size.1);
            let mut g = Grid::new(cell);
            g.rebuild(pts.iter().copied());
            let mut found = Vec::new();
            g.for_each_in_box(lo, hi, |i, x, y| {
                assert_eq!((x, y), pts[i]);
                found.push(i);
            });
            let n = found.len();
            found.sort_unstable();
            found.dedup();
            prop_assert_eq!(found.len(), n);
            for (i, p) in pts.iter().enumerate() {
                let inside = p.0 >= lo.0 && p.0 <= hi.0 && p.1 >= lo.1 && p.1 <= hi.1;
                prop_assert!(!inside || found.binary_search(&i).is_ok(), "{} missed", i);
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
