//! Random draws of the sensor: Gaussian noise, Poisson clutter counts and
//! exponential clutter levels, from the sensor's own ChaCha8 generator.
//!
//! Each FLS has one `ChaCha8Rng` keyed by `simulation.seed` on stream = the
//! vehicle's arena index ([`sensor_rng`]), so its draws depend on nothing but the
//! seed, the vehicle and what that sensor saw.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The generator of the sensor on vehicle `vehicle`: key from `seed`
/// (`seed_from_u64`), stream `vehicle`.
pub fn sensor_rng(seed: u64, vehicle: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(vehicle as u64);
    rng
}

/// Uniform in [0, 1).
#[inline]
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// Standard normal draw by the Box-Muller transform (one of the pair; the
/// generator advances by two uniforms per call, so draws stay aligned).
#[inline]
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - uniform(rng); // (0, 1]
    let u2 = uniform(rng);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Standard normal draws by Marsaglia's polar method (no trigonometry), using
/// both values of each pair.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Normals {
    spare: Option<f64>,
}

impl Normals {
    /// The next standard normal draw.
    #[inline]
    pub fn draw(&mut self, rng: &mut ChaCha8Rng) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * uniform(rng) - 1.0;
            let v = 2.0 * uniform(rng) - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }
}

/// Poisson draw with mean `lambda` by Knuth's multiplication method (exact;
/// O(lambda) uniforms, meant for the few false detections per ping).
pub fn poisson(rng: &mut ChaCha8Rng, lambda: f64) -> u32 {
    if lambda <= 0.0 {
        return 0;
    }
    poisson_below(rng, (-lambda).exp())
}

/// [`poisson`] given `exp(-lambda)`.
#[inline]
pub fn poisson_below(rng: &mut ChaCha8Rng, l: f64) -> u32 {
    let mut k = 0u32;
    let mut p = uniform(rng);
    while p > l {
        k += 1;
        p *= uniform(rng);
    }
    k
}

/// Exponential draw with this mean.
#[inline]
pub fn exponential(rng: &mut ChaCha8Rng, mean: f64) -> f64 {
    -mean * (1.0 - uniform(rng)).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_moments() {
        let mut rng = sensor_rng(7, 0);
        let n = 200_000;
        let (mut s, mut s2, mut s4) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let x = standard_normal(&mut rng);
            s += x;
            s2 += x * x;
            s4 += x * x * x * x;
        }
        let n = n as f64;
        // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032.
        assert!((s / n).abs() < 0.01);
        assert!((s2 / n - 1.0).abs() < 0.015);
        assert!((s4 / n - 3.0).abs() < 0.06);
    }

    #[test]
    fn paired_normals_are_independent_standard() {
        let mut rng = sensor_rng(11, 2);
        let mut g = Normals::default();
        let n = 100_000;
        let (mut s, mut s2, mut sxy) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let (a, b) = (g.draw(&mut rng), g.draw(&mut rng));
            s += a + b;
            s2 += a * a + b * b;
            sxy += a * b;
        }
        let m = 2.0 * n as f64;
        assert!((s / m).abs() < 0.01);
        assert!((s2 / m - 1.0).abs() < 0.015);
        // The two values of a pair are uncorrelated: standard error 1/sqrt(n).
        assert!((sxy / n as f64).abs() < 0.015);
    }

    #[test]
    fn poisson_mean_and_variance() {
        let mut rng = sensor_rng(3, 1);
        for lambda in [0.5, 2.0, 8.0] {
            let n = 100_000;
            let (mut s, mut s2) = (0.0, 0.0);
            for _ in 0..n {
                let k = poisson(&mut rng, lambda) as f64;
                s += k;
                s2 += k * k;
            }
            let m = s / n as f64;
            let v = s2 / n as f64 - m * m;
            assert!(
                (m - lambda).abs() < 5.0 * (lambda / n as f64).sqrt(),
                "{lambda}: {m}"
            );
            assert!((v / lambda - 1.0).abs() < 0.03, "{lambda}: {v}");
        }
    }

    #[test]
    fn streams_differ_and_repeat() {
        let a: Vec<f64> = (0..4).map(|_| 0.0).collect();
        let mut r0 = sensor_rng(1, 0);
        let mut r1 = sensor_rng(1, 1);
        let mut r0b = sensor_rng(1, 0);
        let x: Vec<f64> = a.iter().map(|_| uniform(&mut r0)).collect();
        let y: Vec<f64> = a.iter().map(|_| uniform(&mut r1)).collect();
        let z: Vec<f64> = a.iter().map(|_| uniform(&mut r0b)).collect();
        assert_ne!(x, y);
        assert_eq!(x, z);
    }
}
