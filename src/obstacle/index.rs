//! The world's obstacles in a uniform grid ([`BoxGrid`]): each obstacle is
//! cut into pieces (a circle is one piece, a polygon's edges are cut into
//! segments no longer than a cell), and each piece is listed in every cell its
//! bounding box touches. A query over a box (a ping's fan, a clearance search)
//! reads only the cells the box touches, so its cost follows the obstacles near
//! it, not their number.

use super::{Obstacle, Shape};
use crate::spatial::BoxGrid;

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

impl Prim {
    /// Its bounding box: low corner and high corner (north, east), m.
    pub fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        match *self {
            Prim::Circle { c, r } => ((c.0 - r, c.1 - r), (c.0 + r, c.1 + r)),
            Prim::Segment { a, b } => ((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1))),
        }
    }

    /// The distance from `p` to it, m (to a circle's rim, negative inside).
    #[inline]
    pub fn distance(&self, p: (f64, f64)) -> f64 {
        match *self {
            Prim::Circle { c, r } => (p.0 - c.0).hypot(p.1 - c.1) - r,
            Prim::Segment { a, b } => segment_distance(p, a, b),
        }
    }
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
}

/// The world's obstacles and their index.
#[derive(Debug, Clone)]
pub struct Obstacles {
    obstacles: Vec<Obstacle>,
    pieces: Vec<Piece>,
    /// The pieces by their bounding boxes.
    grid: BoxGrid,
}

/// The grid's cell, m, unless the obstacles spread so wide that it would need
/// more than [`MAX_CELLS_PER_PIECE`] cells a piece.
const CELL_M: f64 = 20.0;
const MAX_CELLS_PER_PIECE: f64 = 8.0;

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
        let mut pieces = Vec::new();
        for (k, o) in obstacles.iter().enumerate() {
            let mut push = |prim: Prim| {
                pieces.push(Piece {
                    prim,
                    obstacle: k as u32,
                    backscatter_db: o.backscatter_db,
                    height_m: o.height_m,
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
        let grid = BoxGrid::new(cell_m, lo, hi, pieces.iter().map(|p| p.prim.bounds()));
        Obstacles {
            obstacles,
            pieces,
            grid,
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
        self.grid.cell_m()
    }

    /// Pieces in the index.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Every piece whose bounding box may meet the box `lo`..`hi` (north,
    /// east, m), each once ([`BoxGrid::for_each_in_box`]).
    #[inline]
    pub fn for_each_in_box(&self, lo: (f64, f64), hi: (f64, f64), mut f: impl FnMut(&Piece)) {
        self.grid.for_each_in_box(lo, hi, |k| f(&self.pieces[k]));
    }

    /// The distance from (x north, y east) to the nearest obstacle surface,
    /// m: negative inside an obstacle; infinite with no obstacles.
    pub fn clearance(&self, x: f64, y: f64) -> f64 {
        self.nearest(x, y).map_or(f64::INFINITY, |n| n.0)
    }

    /// [`clearance`](Self::clearance) with the index of the obstacle it is to
    /// (None with no obstacles): the nearest piece ([`BoxGrid::nearest`]),
    /// negative inside a polygon.
    pub fn nearest(&self, x: f64, y: f64) -> Option<(f64, usize)> {
        let (best, piece) = self
            .grid
            .nearest(x, y, |k| self.pieces[k].prim.distance((x, y)))?;
        let p = &self.pieces[piece];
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
