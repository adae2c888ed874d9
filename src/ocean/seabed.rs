//! The seabed: its depth under each point, at a constant depth or from a
//! small bathymetry grid, and a vehicle's altitude over it.
//!
//! A grid holds depths `d[i][j]` at `x = x0 + i dx` (north), `y = y0 + j dy`
//! (east); between nodes the depth is bilinear,
//!
//! ```text
//! d(x, y) = (1-a)(1-b) d[i][j] + a(1-b) d[i+1][j] + (1-a) b d[i][j+1] + a b d[i+1][j+1]
//! a = (x - x_i) / dx,  b = (y - y_j) / dy
//! ```
//!
//! which reproduces a plane exactly; beyond the grid the edge's depth holds.

use serde::{Deserialize, Serialize};

/// A bathymetry grid, as a scenario gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeabedGrid {
    /// North of the first row, m.
    pub x0_m: f64,
    /// East of the first column, m.
    pub y0_m: f64,
    /// Row spacing (north), m.
    pub dx_m: f64,
    /// Column spacing (east), m.
    pub dy_m: f64,
    /// Depths, m (positive down): one row per north position, each with a
    /// depth per east position.
    pub depths_m: Vec<Vec<f64>>,
}

/// The seabed.
#[derive(Debug, Clone, PartialEq)]
pub enum Seabed {
    /// The same depth everywhere, m.
    Flat(f64),
    /// A bilinear grid (at least 2 x 2, checked by the scenario).
    Grid(SeabedGrid),
}

impl Seabed {
    /// The seabed's depth under (x north, y east), m.
    #[inline]
    pub fn depth_at(&self, x_m: f64, y_m: f64) -> f64 {
        match self {
            Seabed::Flat(d) => *d,
            Seabed::Grid(g) => g.depth_at(x_m, y_m),
        }
    }

    /// A vehicle's altitude over the seabed at (x, y) and depth z, m
    /// (negative: below the bottom).
    #[inline]
    pub fn altitude_m(&self, x_m: f64, y_m: f64, z_m: f64) -> f64 {
        self.depth_at(x_m, y_m) - z_m
    }
}

impl SeabedGrid {
    /// Bilinear depth, clamped to the grid's edges.
    pub fn depth_at(&self, x_m: f64, y_m: f64) -> f64 {
        let (ni, nj) = (self.depths_m.len(), self.depths_m[0].len());
        let cell = |p: f64, p0: f64, dp: f64, n: usize| {
            let u = ((p - p0) / dp).clamp(0.0, (n - 1) as f64);
            let i = (u.floor() as usize).min(n - 2);
            (i, u - i as f64)
        };
        let (i, a) = cell(x_m, self.x0_m, self.dx_m, ni);
        let (j, b) = cell(y_m, self.y0_m, self.dy_m, nj);
        let d = &self.depths_m;
        (1.0 - a) * (1.0 - b) * d[i][j]
            + a * (1.0 - b) * d[i + 1][j]
            + (1.0 - a) * b * d[i][j + 1]
            + a * b * d[i + 1][j + 1]
    }

    /// Checks the grid's shape and values; the offending field and why.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        for (k, v) in [
            ("x0_m", self.x0_m),
            ("y0_m", self.y0_m),
            ("dx_m", self.dx_m),
            ("dy_m", self.dy_m),
        ] {
            if !v.is_finite() {
                return Err((k, format!("must be a finite number, got {v}")));
            }
        }
        for (k, v) in [("dx_m", self.dx_m), ("dy_m", self.dy_m)] {
            if v <= 0.0 {
                return Err((k, format!("must be positive, got {v}")));
            }
        }
        let rows = self.depths_m.len();
        let cols = self.depths_m.first().map_or(0, Vec::len);
        if rows < 2 || cols < 2 {
            return Err((
                "depths_m",
                format!("needs at least 2 rows of 2 depths, got {rows} x {cols}"),
            ));
        }
        if let Some(r) = self.depths_m.iter().position(|r| r.len() != cols) {
            return Err((
                "depths_m",
                format!(
                    "every row needs {cols} depths, row {r} has {}",
                    self.depths_m[r].len()
                ),
            ));
        }
        if let Some(d) = self
            .depths_m
            .iter()
            .flatten()
            .find(|d| !(d.is_finite() && **d > 0.0))
        {
            return Err((
                "depths_m",
                format!("a depth must be positive metres (z down), got {d}"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane d = 20 + 0.1 x - 0.05 y sampled on a 3 x 4 grid.
    fn plane() -> SeabedGrid {
        let f = |x: f64, y: f64| 20.0 + 0.1 * x - 0.05 * y;
        SeabedGrid {
            x0_m: -50.0,
            y0_m: 10.0,
            dx_m: 100.0,
            dy_m: 40.0,
            depths_m: (0..3)
                .map(|i| {
                    (0..4)
                        .map(|j| f(-50.0 + 100.0 * i as f64, 10.0 + 40.0 * j as f64))
                        .collect()
                })
                .collect(),
        }
    }

    #[test]
    fn bilinear_reproduces_a_plane_inside_and_clamps_outside() {
        let g = plane();
        g.validate().unwrap();
        for &(x, y) in &[
            (-50.0, 10.0),
            (0.0, 37.0),
            (149.9, 129.0),
            (73.2, 90.0),
            (150.0, 130.0),
        ] {
            let want = 20.0 + 0.1 * x - 0.05 * y;
            assert!((g.depth_at(x, y) - want).abs() < 1e-12, "{x} {y}");
        }
        // Beyond the north edge, the edge's depth.
        assert!((g.depth_at(400.0, 50.0) - g.depth_at(150.0, 50.0)).abs() < 1e-12);
        assert!((g.depth_at(-400.0, -50.0) - g.depth_at(-50.0, 10.0)).abs() < 1e-12);
        let s = Seabed::Grid(g);
        assert!((s.altitude_m(0.0, 10.0, 5.0) - (20.0 - 0.5 - 5.0)).abs() < 1e-12);
        assert_eq!(Seabed::Flat(30.0).altitude_m(1e3, -1e3, 12.0), 18.0);
    }

    #[test]
    fn bad_grids_name_their_field() {
        let mut g = plane();
        g.depths_m[1].pop();
        assert_eq!(g.validate().unwrap_err().0, "depths_m");
        let mut g = plane();
        g.depths_m.truncate(1);
        assert_eq!(g.validate().unwrap_err().0, "depths_m");
        let mut g = plane();
        g.depths_m[2][3] = -1.0;
        assert_eq!(g.validate().unwrap_err().0, "depths_m");
        let g = SeabedGrid {
            dy_m: 0.0,
            ..plane()
        };
        assert_eq!(g.validate().unwrap_err().0, "dy_m");
    }
}
