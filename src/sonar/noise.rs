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

/// Poisson draw with mean `lambda` by Knuth's multiplication method (exact;
/// O(lambda) uniforms, meant for the few false detections per ping).
pub fn poisson(rng: &mut ChaCha8Rng, lambda: f64) -> u32 {
    if lambda <= 0.0 {
        return 0;
    }
    let l = (-lambda).exp();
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
