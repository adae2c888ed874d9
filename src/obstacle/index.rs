//! The world's obstacles in a uniform grid: each obstacle is cut into pieces
//! (a circle is one piece, a polygon's edges are cut into segments no longer
//! than a cell), and each piece is listed in every cell its bounding box
//! touches (a compressed row of piece indices per cell, built once). A query
//! over a box (a ping's fan, a clearance search) reads only the cells the box
//! touches, so its cost follows the obstacles near it, not their number.

use super::{Obstacle, Shape};

/// A piece of an obstacle's boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Prim {
    /// A whole circle: centre (north, east) and radius, m.
    Circle {
        /// Centre.
        c: (f64, f64),
        /// Radius.
        r: f64,
    },
    /// A straight piece of a polygon's edge, from `a` to `b` (north, east), m.
    Segment {
        /// One end.
        a: (f64, f64),
        /// The other end.
        b: (f64, f64),
    },
}

/// A piece with what its echo needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Its geometry.
    pub prim: Prim,
    /// Index of its obstacle.
    pub obstacle: u32,
    /// The obstacle's Lambert constant, dB.
    pub backscatter_db: f64,
    /// The obstacle's face height, m.
    pub height_m: f64,
    /// Cells of its bounding box, low corner and high corner.
    cells: ((i64, i64), (i64, i64)),
}

/// The world's obstacles and their index.
#[derive(Debug, Clone)]
pub struct Obstacles {
    obstacles: Vec<Obstacle>,
    pieces: Vec<Piece>,
    cell_m: f64,
    inv_cell: f64,
    /// Cell coordinates of the grid's first cell.
    origin: (i64, i64),
    rows: usize,
    cols: usize,
    /// Per cell (row-major), the start of its pieces in `ids`.
    start: Vec<u32>,
    ids: Vec<u32>,
}

/// The grid's cell, m, unless the obstacles spread so wide that it would need
/// more than [`MAX_CELLS_PER_PIECE`] cells a piece.
const CELL_M: f64 = 20.0;
const MAX_CELLS_PER_PIECE: f64 = 8.0;

#[inline]
fn floor_i64(v: f64) -> i64 {
    let i = v as i64;
    if (i as f64) > v {
        i.saturating_sub(1)
    } else {
        i
    }
}

/// Distance from `p` to the segment `a`-`b`.
#[inline]
pub fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let (wx, wy) = (p.0 - a.0, p.1 - a.1);
    let l2 = ux * ux + uy * uy;
    let t = if l2 > 0.0 {
        ((wx * ux + wy * uy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (wx - t * ux, wy - t * uy);
    (dx * dx + dy * dy).sqrt()
}

impl Obstacles {
    /// Indexes these obstacles (polygons must have at least three vertices).
    pub fn new(obstacles: Vec<Obstacle>) -> Obstacles {
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        let mut perimeter = 0.0;
        for o in &obstacles {
            let (a, b) = o.bounds();
            lo = (lo.0.min(a.0), lo.1.min(a.1));
            hi = (hi.0.max(b.0), hi.1.max(b.1));
            if let Shape::Polygon(p) = &o.shape {
                for i in 0..p.len() {
                    let (a, b) = (p[i], p[(i + 1) % p.len()]);
                    perimeter += (b[0] - a[0]).hypot(b[1] - a[1]);
                }
            }
        }
        if obstacles.is_empty() {
            (lo, hi) = ((0.0, 0.0), (0.0, 0.0));
        }
        // The cell: CELL_M, or coarser when the obstacles spread so wide that
        // the grid would need more than a few cells per piece.
        let area = (hi.0 - lo.0 + CELL_M) * (hi.1 - lo.1 + CELL_M);
        let n_est = obstacles.len() as f64 + perimeter / CELL_M + 64.0;
        let cell_m = CELL_M.max((area / (MAX_CELLS_PER_PIECE * n_est)).sqrt());
        let inv_cell = 1.0 / cell_m;
        let cell = |x: f64, y: f64| (floor_i64(x * inv_cell), floor_i64(y * inv_cell));
        let mut pieces = Vec::new();
        for (k, o) in obstacles.iter().enumerate() {
            let mut push = |prim: Prim| {
                let (a, b) = match prim {
                    Prim::Circle { c, r } => ((c.0 - r, c.1 - r), (c.0 + r, c.1 + r)),
                    Prim::Segment { a, b } => {
                        ((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)))
                    }
                };
                pieces.push(Piece {
                    prim,
                    obstacle: k as u32,
                    backscatter_db: o.backscatter_db,
                    height_m: o.height_m,
                    cells: (cell(a.0, a.1), cell(b.0, b.1)),
                });
            };
            match &o.shape {
                Shape::Circle(c) => push(Prim::Circle {
                    c: (c.x_m, c.y_m),
                    r: c.r_m,
                }),
                Shape::Polygon(p) => {
                    for i in 0..p.len() {
                        let (a, b) = (p[i], p[(i + 1) % p.len()]);
                        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                        let parts = (len / cell_m).ceil().max(1.0) as usize;
                        for j in 0..parts {
                            let (t0, t1) = (j as f64 / parts as f64, (j + 1) as f64 / parts as f64);
                            let at = |t: f64| (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
                            push(Prim::Segment {
                                a: at(t0),
                                b: at(t1),
                            });
                        }
                    }
                }
            }
        }
        let origin = cell(lo.0, lo.1);
        let far = cell(hi.0, hi.1);
        let rows = (far.0 - origin.0 + 1).max(1) as usize;
        let cols = (far.1 - origin.1 + 1).max(1) as usize;
        let mut start = vec![0u32; rows * cols + 1];
        let slot = |c: (i64, i64)| (c.0 - origin.0) as usize * cols + (c.1 - origin.1) as usize;
        for p in &pieces {
            let ((r0, c0), (r1, c1)) = p.cells;
            for r in r0..=r1 {
                for c in c0..=c1 {
                    start[slot((r, c)) + 1] += 1;
                }
            }
        }
        for i in 0..rows * cols {
            start[i + 1] += start[i];
        }
        let mut next = start.clone();
        let mut ids = vec![0u32; start[rows * cols] as usize];
        for (k, p) in pieces.iter().enumerate() {
            let ((r0, c0), (r1, c1)) = p.cells;
            for r in r0..=r1 {
                for c in c0..=c1 {
                    let s = slot((r, c));
                    ids[next[s] as usize] = k as u32;
                    next[s] += 1;
                }
            }
        }
        Obstacles {
            obstacles,
            pieces,
            cell_m,
            inv_cell,
            origin,
            rows,
            cols,
            start,
            ids,
        }
    }

    /// The obstacles, in scenario order (entries, then the field).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// The grid's cell, m.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Pieces in the index.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Every piece whose bounding box may meet the box `lo`..`hi` (north,
    /// east, m), each once: a piece is taken in the first cell (row, then
    /// column) where its cells and the box's overlap.
    #[inline]
    pub fn for_each_in_box(&self, lo: (f64, f64), hi: (f64, f64), mut f: impl FnMut(&Piece)) {
        if self.pieces.is_empty() {
            return;
        }
        let c = |x: f64, y: f64| {
            (
                floor_i64(x * self.inv_cell).saturating_sub(self.origin.0),
                floor_i64(y * self.inv_cell).saturating_sub(self.origin.1),
            )
        };
        let (a, b) = (c(lo.0, lo.1), c(hi.0, hi.1));
        let r0 = a.0.max(0);
        let c0 = a.1.max(0);
        let r1 = b.0.min(self.rows as i64 - 1);
        let c1 = b.1.min(self.cols as i64 - 1);
        for r in r0..=r1 {
            for col in c0..=c1 {
                let s = r as usize * self.cols + col as usize;
                let ids = &self.ids[self.start[s] as usize..self.start[s + 1] as usize];
                for &k in ids {
                    let p = &self.pieces[k as usize];
                    let ((pr0, pc0), _) = p.cells;
                    let first = ((pr0 - self.origin.0).max(r0), (pc0 - self.origin.1).max(c0));
                    if first == (r, col) {
                        f(p);
                    }
                }
            }
        }
    }

    /// The distance from (x north, y east) to the nearest obstacle surface,
    /// m: negative inside an obstacle; infinite with no obstacles. Searches
    /// rings of cells outward from the point's cell until no farther ring
    /// can hold anything nearer.
    pub fn clearance(&self, x: f64, y: f64) -> f64 {
        self.nearest(x, y).map_or(f64::INFINITY, |n| n.0)
    }

    /// [`clearance`](Self::clearance) with the index of the obstacle it is to
    /// (None with no obstacles).
    pub fn nearest(&self, x: f64, y: f64) -> Option<(f64, usize)> {
        if self.pieces.is_empty() {
            return None;
        }
        let pc = (
            floor_i64(x * self.inv_cell).saturating_sub(self.origin.0),
            floor_i64(y * self.inv_cell).saturating_sub(self.origin.1),
        );
        let (rows, cols) = (self.rows as i64, self.cols as i64);
        // Chebyshev distance in cells from the point's cell to the grid.
        let out_r =
            pc.0.saturating_neg()
                .max(pc.0.saturating_sub(rows - 1))
                .max(0);
        let out_c =
            pc.1.saturating_neg()
                .max(pc.1.saturating_sub(cols - 1))
                .max(0);
        let k0 = out_r.max(out_c);
        let k_max = k0.saturating_add(rows.max(cols));
        let mut best = f64::INFINITY;
        let mut best_piece = usize::MAX;
        for k in k0..=k_max {
            let mut visit = |r: i64, c: i64| {
                if r < 0 || c < 0 || r >= rows || c >= cols {
                    return;
                }
                let s = r as usize * self.cols + c as usize;
                for &id in &self.ids[self.start[s] as usize..self.start[s + 1] as usize] {
                    let d = match self.pieces[id as usize].prim {
                        Prim::Circle { c, r } => (x - c.0).hypot(y - c.1) - r,
                        Prim::Segment { a, b } => segment_distance((x, y), a, b),
                    };
                    if d < best {
                        best = d;
                        best_piece = id as usize;
                    }
                }
            };
            if k == 0 {
                visit(pc.0, pc.1);
            } else {
                // The ring's cells inside the grid only: a point far outside
                // it costs a ring's width, not its length.
                let (r_lo, r_hi) = (pc.0.saturating_sub(k), pc.0.saturating_add(k));
                let (c_lo, c_hi) = (pc.1.saturating_sub(k), pc.1.saturating_add(k));
                for c in c_lo.max(0)..=c_hi.min(cols - 1) {
                    visit(r_lo, c);
                    visit(r_hi, c);
                }
                for r in (r_lo + 1).max(0)..=(r_hi - 1).min(rows - 1) {
                    visit(r, c_lo);
                    visit(r, c_hi);
                }
            }
            // Anything in a farther ring is at least k cells away.
            if best <= k as f64 * self.cell_m {
                break;
            }
        }
        if best_piece == usize::MAX {
            return None;
        }
        let p = &self.pieces[best_piece];
        let k = p.obstacle as usize;
        if matches!(p.prim, Prim::Segment { .. }) && self.obstacles[k].contains(x, y) {
            Some((-best, k))
        } else {
            Some((best, k))
        }
    }

    /// Which obstacle, if any, holds the point.
    pub fn inside(&self, x: f64, y: f64) -> Option<usize> {
        let mut hit = None;
        let e = 1e-9;
        self.for_each_in_box((x - e, y - e), (x + e, y + e), |p| {
            if hit.is_none() && self.obstacles[p.obstacle as usize].contains(x, y) {
                hit = Some(p.obstacle as usize);
            }
        });
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field() -> Obstacles {
        let mut v = vec![
            Obstacle::circle(50.0, 50.0, 3.0),
            Obstacle::polygon(vec![
                [0.0, 100.0],
                [250.0, 100.0],
                [250.0, 108.0],
                [0.0, 108.0],
            ]),
        ];
        for k in 0..40 {
            v.push(Obstacle::circle(
                (k * 37 % 400) as f64,
                (k * 53 % 300) as f64 - 100.0,
                1.0 + (k % 4) as f64,
            ));
        }
        Obstacles::new(v)
    }

    /// The clearance by looking at every piece.
    fn brute(o: &Obstacles, x: f64, y: f64) -> f64 {
        let d = o
            .pieces()
            .iter()
            .map(|p| match p.prim {
                Prim::Circle { c, r } => (x - c.0).hypot(y - c.1) - r,
                Prim::Segment { a, b } => segment_distance((x, y), a, b),
            })
            .fold(f64::INFINITY, f64::min);
        let inside = o
            .obstacles()
            .iter()
            .any(|ob| matches!(ob.shape, Shape::Polygon(_)) && ob.contains(x, y));
        if inside { -d } else { d }
    }

    #[test]
    fn the_grid_clearance_is_the_nearest_surface_anywhere() {
        let o = field();
        for i in 0..60 {
            for j in 0..60 {
                let (x, y) = (-300.0 + i as f64 * 17.3, -400.0 + j as f64 * 19.1);
                let (g, b) = (o.clearance(x, y), brute(&o, x, y));
                assert!((g - b).abs() < 1e-9, "({x}, {y}): grid {g}, all {b}");
            }
        }
        // Inside the pier: negative.
        assert!((o.clearance(100.0, 104.0) + 4.0).abs() < 1e-9);
        assert_eq!(o.inside(100.0, 104.0), Some(1));
        assert_eq!(o.inside(100.0, 90.0), None);
    }

    #[test]
    fn a_box_query_gives_each_piece_near_it_once() {
        let o = field();
        for (lo, hi) in [
            ((-10.0, -10.0), (120.0, 130.0)),
            ((30.0, 90.0), (60.0, 200.0)),
            ((-500.0, -500.0), (500.0, 500.0)),
        ] {
            let mut got = Vec::new();
            o.for_each_in_box(lo, hi, |p| got.push(*p));
            let mut keys: Vec<_> = got.iter().map(|p| format!("{p:?}")).collect();
            let n = keys.len();
            keys.sort();
            keys.dedup();
            assert_eq!(keys.len(), n, "a piece twice");
            // Every piece whose box meets the query is there.
            for p in o.pieces() {
                let (a, b) = match p.prim {
                    Prim::Circle { c, r } => ((c.0 - r, c.1 - r), (c.0 + r, c.1 + r)),
                    Prim::Segment { a, b } => {
                        ((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)))
                    }
                };
                let meets = a.0 <= hi.0 && b.0 >= lo.0 && a.1 <= hi.1 && b.1 >= lo.1;
                if meets {
                    assert!(got.contains(p), "{p:?} missing for {lo:?} {hi:?}");
                }
            }
        }
    }
}
