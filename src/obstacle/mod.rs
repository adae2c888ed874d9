//! Obstacles in the world: circles (rocks, pilings) and polygons (a pier, a
//! wall), held in a spatial index ([`Obstacles`]) that a sonar's ping, the
//! clearance of the record and the drawings query.
//!
//! The obstacles belong to the world, never to a vehicle: a vehicle knows of
//! them only what its own forward-looking sonar sees (their echoes,
//! [`echo`]), and keeps that in its own map (`crate::avoidance`).
//!
//! Geometry is in the world frame (x north, y east, metres). A polygon is a
//! closed ring of at least three vertices, in either order; its edges are
//! the faces a sonar sees. A scenario gives them as `[[obstacles]]` and an
//! `[obstacle_field]` generated from a seed ([`field`]).

pub mod echo;
pub mod field;
mod index;

pub use field::FieldParams;
pub use index::Obstacles;

use serde::{Deserialize, Serialize};

/// Lambert backscattering constant of a rock or concrete face at normal
/// incidence, dB re 1 m^2 per m^2 (see [`echo`] and docs/obstacles.md).
pub const DEFAULT_BACKSCATTER_DB: f64 = -20.0;
/// Height of an obstacle's face above the seabed, m (the part a 2D sonar's
/// vertical beam can insonify).
pub const DEFAULT_HEIGHT_M: f64 = 5.0;

/// Points of a circle's drawn outline ([`Obstacle::outline`]).
pub const CIRCLE_POINTS: usize = 36;

/// A circle: a rock or a piling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre, north, m.
    pub x_m: f64,
    /// Centre, east, m.
    pub y_m: f64,
    /// Radius, m.
    pub r_m: f64,
}

/// One obstacle as a scenario gives it (`[[obstacles]]`): a circle or a
/// polygon, and how its faces echo.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// A circle `{ x_m, y_m, r_m }`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle: Option<Circle>,
    /// A polygon `[[x_m, y_m], ...]` (at least three vertices, closed implicitly).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
    /// Lambert constant of its faces, dB re 1 m^2/m^2 (absent: -20, rock or concrete).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub backscatter_db: Option<f64>,
    /// Height of its faces, m (absent: 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
}

/// The shape of an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A circle.
    Circle(Circle),
    /// A polygon's vertices (x north, y east), closed implicitly.
    Polygon(Vec<[f64; 2]>),
}

/// One obstacle of the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its shape.
    pub shape: Shape,
    /// Lambert constant of its faces, dB.
    pub backscatter_db: f64,
    /// Height of its faces, m.
    pub height_m: f64,
}

impl Obstacle {
    /// A circle with the default echo.
    pub fn circle(x_m: f64, y_m: f64, r_m: f64) -> Obstacle {
        Obstacle {
            shape: Shape::Circle(Circle { x_m, y_m, r_m }),
            backscatter_db: DEFAULT_BACKSCATTER_DB,
            height_m: DEFAULT_HEIGHT_M,
        }
    }

    /// A polygon with the default echo.
    pub fn polygon(points: Vec<[f64; 2]>) -> Obstacle {
        Obstacle {
            shape: Shape::Polygon(points),
            backscatter_db: DEFAULT_BACKSCATTER_DB,
            height_m: DEFAULT_HEIGHT_M,
        }
    }

    /// The obstacle of a scenario entry (validated: exactly one shape).
    pub fn from_spec(s: &ObstacleSpec) -> Obstacle {
        let shape = match (&s.circle, &s.polygon) {
            (Some(c), _) => Shape::Circle(*c),
            (None, Some(p)) => Shape::Polygon(p.clone()),
            (None, None) => Shape::Polygon(Vec::new()),
        };
        Obstacle {
            shape,
            backscatter_db: s.backscatter_db.unwrap_or(DEFAULT_BACKSCATTER_DB),
            height_m: s.height_m.unwrap_or(DEFAULT_HEIGHT_M),
        }
    }

    /// Its bounding box, ((x_min, y_min), (x_max, y_max)).
    pub fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        match &self.shape {
            Shape::Circle(c) => (
                (c.x_m - c.r_m, c.y_m - c.r_m),
                (c.x_m + c.r_m, c.y_m + c.r_m),
            ),
            Shape::Polygon(p) => p.iter().fold(
                (
                    (f64::INFINITY, f64::INFINITY),
                    (f64::NEG_INFINITY, f64::NEG_INFINITY),
                ),
                |(lo, hi), q| {
                    (
                        (lo.0.min(q[0]), lo.1.min(q[1])),
                        (hi.0.max(q[0]), hi.1.max(q[1])),
                    )
                },
            ),
        }
    }

    /// Its outline as a closed ring of (north, east) points, m, for drawing:
    /// a polygon's vertices, a circle as `CIRCLE_POINTS` points on it.
    pub fn outline(&self) -> Vec<[f64; 2]> {
        match &self.shape {
            Shape::Circle(c) => (0..CIRCLE_POINTS)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / CIRCLE_POINTS as f64;
                    [c.x_m + c.r_m * a.cos(), c.y_m + c.r_m * a.sin()]
                })
                .collect(),
            Shape::Polygon(p) => p.clone(),
        }
    }

    /// Whether the point (x north, y east) is inside it.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match &self.shape {
            Shape::Circle(c) => (x - c.x_m).powi(2) + (y - c.y_m).powi(2) < c.r_m * c.r_m,
            Shape::Polygon(p) => point_in_polygon(p, x, y),
        }
    }
}

/// Even-odd rule: whether (x, y) is inside the ring `p`.
pub fn point_in_polygon(p: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let n = p.len();
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        if (a[1] > y) != (b[1] > y) {
            let t = (y - a[1]) / (b[1] - a[1]);
            if x < a[0] + t * (b[0] - a[0]) {
                inside = !inside;
            }
        }
    }
    inside
}

/// Twice the signed area of the ring `p` (positive when its vertices turn
/// counter-clockwise in the (x, y) plane).
pub fn signed_area2(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// Whether two edges of the ring `p` that do not share a vertex cross.
pub fn self_intersects(p: &[[f64; 2]]) -> bool {
    let n = p.len();
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 1..n {
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let (d1, d2) = (cross(a, b, c), cross(a, b, d));
            let (d3, d4) = (cross(c, d, a), cross(c, d, b));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygons_know_their_inside_area_and_crossings() {
        let square = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        assert!(point_in_polygon(&square, 5.0, 5.0));
        assert!(!point_in_polygon(&square, 15.0, 5.0));
        assert_eq!(signed_area2(&square), 200.0);
        assert!(!self_intersects(&square));
        let bow_tie = vec![[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]];
        assert!(self_intersects(&bow_tie));
        let o = Obstacle::circle(3.0, 4.0, 1.0);
        assert!(o.contains(3.5, 4.0) && !o.contains(4.5, 4.0));
        assert_eq!(o.bounds(), ((2.0, 3.0), (4.0, 5.0)));
        // The drawn outline lies on the circle, starting due north of it.
        let ring = o.outline();
        assert_eq!(ring.len(), CIRCLE_POINTS);
        assert_eq!(ring[0], [4.0, 4.0]);
        for q in &ring {
            assert!(((q[0] - 3.0).hypot(q[1] - 4.0) - 1.0).abs() < 1e-12);
        }
        assert_eq!(Obstacle::polygon(square.clone()).outline(), square);
    }
}
