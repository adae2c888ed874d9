//! A field of rocks generated from a seed (`[obstacle_field]`).
//!
//! `round(density * area)` circles are placed uniformly over the field's
//! rectangle, each with a radius uniform in `radius_m`, from a ChaCha8
//! generator keyed by the field's seed (stream 0, independent of the
//! sensors'). A draw is refused and drawn again (up to 50 times per rock,
//! then the rock is left out) when its circle comes within `keep_out_m` of a
//! keep-out point (every vehicle's start) or within `gap_m` of a rock
//! already placed, so the field keeps a way in and its rocks stay apart.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{DEFAULT_BACKSCATTER_DB, DEFAULT_HEIGHT_M, Obstacle};

/// The rectangle a field fills, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Area {
    /// Southern edge (north coordinate), m.
    pub x_min_m: f64,
    /// Northern edge, m.
    pub x_max_m: f64,
    /// Western edge (east coordinate), m.
    pub y_min_m: f64,
    /// Eastern edge, m.
    pub y_max_m: f64,
}

/// A seeded field as a scenario gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldParams {
    /// Seed of the field (absent: `simulation.seed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Rocks per square kilometre.
    pub density_per_km2: f64,
    /// Smallest and largest radius, m.
    #[serde(default = "d_radius")]
    pub radius_m: [f64; 2],
    /// No rock within this distance of a vehicle's start, m.
    #[serde(default = "d_keep_out")]
    pub keep_out_m: f64,
    /// Least distance between two rocks' surfaces, m.
    #[serde(default = "d_gap")]
    pub gap_m: f64,
    /// Where the field lies.
    pub area: Area,
    /// Lambert constant of the rocks, dB (absent: -20).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub backscatter_db: Option<f64>,
    /// Height of the rocks, m (absent: 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
}

fn d_radius() -> [f64; 2] {
    [1.0, 4.0]
}
fn d_keep_out() -> f64 {
    30.0
}
fn d_gap() -> f64 {
    2.0
}

/// Most rocks a field may hold.
pub const MAX_ROCKS: f64 = 100_000.0;

impl FieldParams {
    /// How many rocks it asks for.
    pub fn count(&self) -> f64 {
        let a = &self.area;
        (self.density_per_km2 * (a.x_max_m - a.x_min_m) * (a.y_max_m - a.y_min_m) / 1e6).round()
    }

    /// The rocks, drawn with `seed` (the field's own seed, or the
    /// simulation's when it has none), none within the keep-out distance of
    /// the points `keep_out` (north, east).
    pub fn generate(&self, seed: u64, keep_out: &[(f64, f64)]) -> Vec<Obstacle> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed.unwrap_or(seed));
        let a = &self.area;
        let n = self.count().max(0.0) as usize;
        let mut rocks: Vec<(f64, f64, f64)> = Vec::with_capacity(n);
        for _ in 0..n {
            for _ in 0..50 {
                let x = a.x_min_m + rng.random::<f64>() * (a.x_max_m - a.x_min_m);
                let y = a.y_min_m + rng.random::<f64>() * (a.y_max_m - a.y_min_m);
                let r =
                    self.radius_m[0] + rng.random::<f64>() * (self.radius_m[1] - self.radius_m[0]);
                let kept = keep_out
                    .iter()
                    .all(|p| (p.0 - x).hypot(p.1 - y) >= self.keep_out_m + r);
                let apart = rocks
                    .iter()
                    .all(|q| (q.0 - x).hypot(q.1 - y) >= q.2 + r + self.gap_m);
                if kept && apart {
                    rocks.push((x, y, r));
                    break;
                }
            }
        }
        rocks
            .into_iter()
            .map(|(x, y, r)| Obstacle {
                backscatter_db: self.backscatter_db.unwrap_or(DEFAULT_BACKSCATTER_DB),
                height_m: self.height_m.unwrap_or(DEFAULT_HEIGHT_M),
                ..Obstacle::circle(x, y, r)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Shape;

    #[test]
    fn a_field_is_its_seed_keeps_out_and_keeps_apart() {
        let f = FieldParams {
            seed: None,
            density_per_km2: 500.0,
            radius_m: [1.0, 4.0],
            keep_out_m: 40.0,
            gap_m: 2.0,
            area: Area {
                x_min_m: 0.0,
                x_max_m: 400.0,
                y_min_m: -100.0,
                y_max_m: 100.0,
            },
            backscatter_db: None,
            height_m: None,
        };
        let start = [(0.0, 0.0)];
        let a = f.generate(7, &start);
        assert_eq!(a, f.generate(7, &start));
        assert_ne!(a, f.generate(8, &start));
        assert!(a.len() >= 38 && a.len() <= 40, "{}", a.len());
        let c: Vec<_> = a
            .iter()
            .map(|o| match o.shape {
                Shape::Circle(c) => c,
                _ => unreachable!(),
            })
            .collect();
        for (i, p) in c.iter().enumerate() {
            assert!(p.x_m.hypot(p.y_m) >= 40.0 + p.r_m);
            assert!((1.0..=4.0).contains(&p.r_m));
            for q in &c[i + 1..] {
                assert!((p.x_m - q.x_m).hypot(p.y_m - q.y_m) >= p.r_m + q.r_m + 2.0);
            }
        }
    }
}
