//! A uniform grid: points are binned into square cells of side `cell_m` by a
//! counting sort, so the points of one cell, and of a run of cells, sit side by
//! side in memory.
//!
//! Two layouts, chosen at each rebuild:
//! - dense: the cells of the points' bounding rectangle, row by row (north,
//!   then east). The cells of one row of a query box are then one contiguous
//!   range: a query reads one range per row, with no test of cell membership.
//!   Used while the rectangle has at most [`DENSE_CELLS_PER_POINT`] cells per
//!   point (a formation; a fleet's bounding rectangle is mostly filled);
//! - hashed (Teschner et al., "Optimized Spatial Hashing for Collision
//!   Detection of Deformable Objects", VMV 2003): cells hashed into a table of
//!   buckets sized to the point count; a query looks up each cell's bucket and
//!   filters by cell, so hash collisions cost time, never results. For points
//!   spread thinly over a wide area.
//!
//! Both report the points of a query in the same order: by cell (north, then
//! east), then by index within a cell. A grid may use finer cells when dense
//! than when hashed ([`Grid::with_cells`]): a dense query costs a range per
//! row, so fine cells cut the points it reads, while a hashed query costs a
//! lookup per cell.

use super::cells::{Bins, CellRect, floor_i64};

/// The dense layout is used while the points' bounding rectangle has at most
/// this many cells per point (plus [`DENSE_CELLS_MIN`]): its offsets array is
/// then a few times the size of the points' own arrays.
pub const DENSE_CELLS_PER_POINT: usize = 16;
/// Cells the dense layout may always use, however few the points.
const DENSE_CELLS_MIN: usize = 1024;

/// Buckets of the hashed layout for `n` points: at least two per point.
fn hashed_buckets(n: usize) -> usize {
    (2 * n).next_power_of_two().max(16)
}

/// How the cells are laid out (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Layout {
    /// The cells of a rectangle, row-major.
    Dense(CellRect),
    /// Cells hashed into `mask + 1` buckets.
    Hashed { mask: usize },
}

/// The slot of cell `c` in a layout's `start`: its row-major index (dense)
/// or its bucket (hashed).
#[inline]
fn slot(layout: Layout, c: (i64, i64)) -> usize {
    match layout {
        Layout::Dense(rect) => rect.slot(c),
        Layout::Hashed { mask } => {
            // Teschner's primes; wrapping keeps negative cells well spread.
            let h = (c.0.wrapping_mul(73_856_093)) ^ (c.1.wrapping_mul(19_349_663));
            (h as usize) & mask
        }
    }
}

/// A grid over a set of points, rebuilt with [`Grid::rebuild`].
#[derive(Debug, Clone)]
pub struct Grid {
    /// Cell side of each layout, m.
    dense_cell_m: f64,
    hashed_cell_m: f64,
    /// The cell side of the last rebuild's layout, m, and its inverse.
    cell_m: f64,
    inv_cell: f64,
    layout: Layout,
    /// Whether the dense layout may be chosen (tests compare the two).
    dense_allowed: bool,
    /// Point indices sorted by cell (dense) or bucket (hashed).
    bins: Bins,
    /// Cell coordinates of each point, in arena order.
    cell_of: Vec<(i64, i64)>,
    /// Positions, in arena order (kept only to know whether the grid is empty
    /// and to rebuild; queries read the sorted copies below).
    pos: Vec<(f64, f64)>,
    /// Position of `order[k]` at `k`: a query scans a cell's points
    /// contiguously, without going back to the arena order.
    sorted_pos: Vec<(f64, f64)>,
    /// Cell of `order[k]` at `k` (hashed layout only: a bucket may hold
    /// several cells).
    sorted_cell: Vec<(i64, i64)>,
}

impl Grid {
    /// An empty grid with cells of `cell_m` metres (must be positive).
    pub fn new(cell_m: f64) -> Grid {
        Grid::with_cells(cell_m, cell_m)
    }

    /// An empty grid with cells of `dense_cell_m` metres while the dense
    /// layout fits them, else hashed cells of `hashed_cell_m` (both positive).
    pub fn with_cells(dense_cell_m: f64, hashed_cell_m: f64) -> Grid {
        for c in [dense_cell_m, hashed_cell_m] {
            assert!(c > 0.0 && c.is_finite(), "grid cell must be positive");
        }
        Grid {
            dense_cell_m,
            hashed_cell_m,
            cell_m: dense_cell_m,
            inv_cell: 1.0 / dense_cell_m,
            layout: Layout::Hashed { mask: 0 },
            dense_allowed: true,
            bins: Bins::default(),
            cell_of: Vec::new(),
            pos: Vec::new(),
            sorted_pos: Vec::new(),
            sorted_cell: Vec::new(),
        }
    }

    /// Cell side of the last rebuild's layout, m.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Whether the last rebuild chose the dense layout.
    pub fn is_dense(&self) -> bool {
        matches!(self.layout, Layout::Dense(_))
    }

    #[inline]
    fn cell(&self, x: f64, y: f64) -> (i64, i64) {
        (floor_i64(x * self.inv_cell), floor_i64(y * self.inv_cell))
    }

    /// The slot of cell `c` in `start`: its row-major index (dense) or its
    /// bucket (hashed).
    #[inline]
    fn slot(&self, c: (i64, i64)) -> usize {
        slot(self.layout, c)
    }

    /// The layout for points whose cells span `lo..=hi`: dense if its
    /// rectangle is small enough for `n` points.
    fn choose_layout(&self, n: usize, lo: (i64, i64), hi: (i64, i64)) -> Layout {
        let rows = hi.0 as i128 - lo.0 as i128 + 1;
        let cols = hi.1 as i128 - lo.1 as i128 + 1;
        let limit = DENSE_CELLS_PER_POINT
            .saturating_mul(n)
            .saturating_add(DENSE_CELLS_MIN) as i128;
        // (No points give an empty span, hi < lo: hashed.)
        let fits =
            rows > 0 && cols > 0 && rows.checked_mul(cols).is_some_and(|cells| cells <= limit);
        if self.dense_allowed && n > 0 && fits {
            Layout::Dense(CellRect {
                x0: lo.0,
                y0: lo.1,
                rows: rows as usize,
                cols: cols as usize,
            })
        } else {
            Layout::Hashed {
                mask: hashed_buckets(n) - 1,
            }
        }
    }

    /// Bins the points (x north, y east). Reuses its buffers: after the first
    /// call with a given number of points it allocates nothing.
    pub fn rebuild(&mut self, points: impl ExactSizeIterator<Item = (f64, f64)>) {
        let n = points.len();
        self.pos.clear();
        self.pos.extend(points);
        self.set_cell(self.dense_cell_m);
        let (lo, hi) = self.bin_cells();
        self.layout = self.choose_layout(n, lo, hi);
        if !self.is_dense() && self.hashed_cell_m != self.dense_cell_m {
            self.set_cell(self.hashed_cell_m);
            self.bin_cells();
        }
        let slots = match self.layout {
            Layout::Dense(rect) => rect.rows * rect.cols,
            Layout::Hashed { mask } => mask + 1,
        };
        // Room for the most slots either layout may take for n points, so
        // that a fleet whose rectangle grows step by step allocates nothing.
        let most = DENSE_CELLS_PER_POINT * n + DENSE_CELLS_MIN + 1;
        let most = most.max(hashed_buckets(n) + 1);
        self.sorted_pos.clear();
        self.sorted_pos.resize(n, (0.0, 0.0));
        let hashed = !self.is_dense();
        self.sorted_cell.clear();
        if hashed {
            self.sorted_cell.resize(n, (0, 0));
        }
        let (layout, cell_of, pos) = (self.layout, &self.cell_of, &self.pos);
        let (sorted_pos, sorted_cell) = (&mut self.sorted_pos, &mut self.sorted_cell);
        self.bins.sort(
            slots,
            most,
            n,
            |i| std::iter::once(slot(layout, cell_of[i])),
            |k, i| {
                sorted_pos[k] = pos[i];
                if hashed {
                    sorted_cell[k] = cell_of[i];
                }
            },
        );
    }

    fn set_cell(&mut self, cell_m: f64) {
        self.cell_m = cell_m;
        self.inv_cell = 1.0 / cell_m;
    }

    /// Each point's cell; returns the smallest and largest cell coordinates.
    fn bin_cells(&mut self) -> ((i64, i64), (i64, i64)) {
        self.cell_of.clear();
        let (mut lo, mut hi) = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
        for &(x, y) in &self.pos {
            let c = (floor_i64(x * self.inv_cell), floor_i64(y * self.inv_cell));
            self.cell_of.push(c);
            lo = (lo.0.min(c.0), lo.1.min(c.1));
            hi = (hi.0.max(c.0), hi.1.max(c.1));
        }
        (lo, hi)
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
        match self.layout {
            Layout::Dense(rect) => {
                // The box's cells clipped to the rectangle: in each row, the
                // points of cells c0..=c1 are the range of slots c0..=c1.
                let Some((r0, r1, c0, c1)) = rect.clip(lo, hi) else {
                    return;
                };
                let (start, order) = (&self.bins.start, &self.bins.ids);
                for r in r0..=r1 {
                    let row = r * rect.cols;
                    let (s, e) = (start[row + c0] as usize, start[row + c1 + 1] as usize);
                    for (&(x, y), &i) in self.sorted_pos[s..e].iter().zip(&order[s..e]) {
                        f(i as usize, x, y);
                    }
                }
            }
            Layout::Hashed { .. } => {
                for cx in lo.0..=hi.0 {
                    for cy in lo.1..=hi.1 {
                        let (s, e) = self.bins.span(self.slot((cx, cy)));
                        let points = self.sorted_pos[s..e]
                            .iter()
                            .zip(&self.sorted_cell[s..e])
                            .zip(&self.bins.ids[s..e]);
                        for ((&(x, y), &c), &i) in points {
                            if c == (cx, cy) {
                                f(i as usize, x, y);
                            }
                        }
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
            coarse in 1.0f64..8.0,
        ) {
            let mut g = Grid::with_cells(cell, cell * coarse);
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
            coarse in 1.0f64..8.0,
        ) {
            let hi = (lo.0 + size.0, lo.1 + size.1);
            let mut g = Grid::with_cells(cell, cell * coarse);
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

    /// The same points queried through both layouts.
    fn both_layouts(pts: &[(f64, f64)], cell: f64) -> (Grid, Grid) {
        let mut dense = Grid::new(cell);
        dense.rebuild(pts.iter().copied());
        let mut hashed = Grid::new(cell);
        hashed.dense_allowed = false;
        hashed.rebuild(pts.iter().copied());
        assert!(!hashed.is_dense());
        (dense, hashed)
    }

    proptest! {
        /// Both layouts report the same points of a box in the same order,
        /// whichever layout the first chose.
        #[test]
        fn layouts_agree_in_order(
            pts in proptest::collection::vec((-200.0f64..200.0, -200.0f64..200.0), 1..300),
            lo in (-260.0f64..260.0, -260.0f64..260.0),
            size in (0.0f64..120.0, 0.0f64..120.0),
            cell in 1.0f64..40.0,
        ) {
            let hi = (lo.0 + size.0, lo.1 + size.1);
            let (dense, hashed) = both_layouts(&pts, cell);
            let mut a = Vec::new();
            dense.for_each_in_box(lo, hi, |i, x, y| a.push((i, x, y)));
            let mut b = Vec::new();
            hashed.for_each_in_box(lo, hi, |i, x, y| b.push((i, x, y)));
            prop_assert_eq!(a, b);
        }
    }

    #[test]
    fn a_formation_is_dense_and_a_scattered_few_are_hashed() {
        // 1,000 points 10 m apart on 5 m cells: 74 x 54 cells, 4 per point.
        let pts: Vec<(f64, f64)> = (0..1000)
            .map(|i| ((i / 37) as f64 * 10.0, (i % 37) as f64 * 10.0))
            .collect();
        let (dense, _) = both_layouts(&pts, 5.0);
        assert!(dense.is_dense());
        // Two points 1 km apart on 1 m cells: a million cells.
        let (far, _) = both_layouts(&[(0.0, 0.0), (1000.0, 1000.0)], 1.0);
        assert!(!far.is_dense());
        // Points at the ends of the i64 cell range do not overflow the size.
        let (huge, _) = both_layouts(&[(-9e18, -9e18), (9e18, 9e18)], 1.0);
        assert!(!huge.is_dense());
        let mut found = Vec::new();
        huge.for_each_in_box((-1.0, -1.0), (1.0, 1.0), |i, _, _| found.push(i));
        assert!(found.is_empty());
    }

    #[test]
    fn a_sparse_fleet_falls_back_to_the_coarser_hashed_cells() {
        let mut g = Grid::with_cells(2.0, 20.0);
        let pts = [(0.0, 0.0), (5.0, 3.0), (9000.0, -9000.0), (-3.0, 4.0)];
        g.rebuild(pts.iter().copied());
        assert!(!g.is_dense() && g.cell_m() == 20.0);
        let mut found = Vec::new();
        g.for_each_within(0.0, 0.0, 6.0, |i, _| found.push(i));
        found.sort_unstable();
        assert_eq!(found, [0, 1, 3]);
        g.rebuild(pts.iter().take(2).copied());
        assert!(g.is_dense() && g.cell_m() == 2.0);
    }

    #[test]
    fn rebuild_reuses_its_buffers() {
        let mut g = Grid::new(10.0);
        let pts: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, -(i as f64))).collect();
        g.rebuild(pts.iter().copied());
        let cap = (
            g.bins.ids.capacity(),
            g.bins.start.capacity(),
            g.pos.capacity(),
        );
        g.rebuild(pts.iter().map(|p| (p.0 + 3.0, p.1)));
        assert_eq!(
            cap,
            (
                g.bins.ids.capacity(),
                g.bins.start.capacity(),
                g.pos.capacity()
            )
        );
    }
}
