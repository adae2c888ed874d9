//! The active sonar equation, noise-limited (Urick, *Principles of Underwater
//! Sound*, 3rd ed., Ch. 2 and 12):
//!
//! ```text
//! SNR(R) = SL - 2 TL(R) + TS - (NL - DI)          dB
//! TL(R)  = 20 log10(R / 1 m) + alpha R            dB (spherical spreading + absorption)
//! SE(R)  = SNR(R) - DT                            signal excess
//! Pd(R)  = Phi(SE(R) / sigma)                      sigma = echo fluctuation, dB
//! ```
//!
//! A ping's echo level fluctuates about its mean by a Gaussian number of dB with
//! standard deviation `sigma` (5.6 dB is the spread of a Rayleigh-fading echo's
//! level, Urick Sec. 12.4); the target is detected when its fluctuated SNR clears
//! DT, so the probability of detection is the normal CDF of `SE / sigma`
//! (Urick's "transition zone" model).

use super::SonarParams;

/// Seawater absorption, dB/km, after Ainslie and McColm (1998), "A simplified
/// formula for viscous and chemical absorption in sea water", JASA 103(3):
/// boric acid + magnesium sulphate relaxations + pure water viscosity.
///
/// `f_khz` frequency, `t_c` temperature in C, `s_psu` salinity, `ph`, `z_km` depth.
pub fn absorption_db_per_km(f_khz: f64, t_c: f64, s_psu: f64, ph: f64, z_km: f64) -> f64 {
    let f2 = f_khz * f_khz;
    let f1 = 0.78 * (s_psu / 35.0).sqrt() * (t_c / 26.0).exp();
    let fm = 42.0 * (t_c / 17.0).exp();
    let boric = 0.106 * f1 * f2 / (f1 * f1 + f2) * ((ph - 8.0) / 0.56).exp();
    let mgso4 =
        0.52 * (1.0 + t_c / 43.0) * (s_psu / 35.0) * fm * f2 / (fm * fm + f2) * (-z_km / 6.0).exp();
    let water = 0.00049 * f2 * (-(t_c / 27.0 + z_km / 17.0)).exp();
    boric + mgso4 + water
}

/// The terms of the sonar equation for one device, in dB.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarEquation {
    /// SL + TS - (NL - DI), dB: the SNR at 1 m before losses.
    pub figure_db: f64,
    /// SL - (NL - DI), dB: the same without the target strength (for echoes
    /// of another target strength, an obstacle's face).
    pub base_db: f64,
    /// Absorption alpha, dB/m.
    pub alpha_db_per_m: f64,
    /// Detection threshold DT, dB.
    pub threshold_db: f64,
    /// Echo fluctuation sigma, dB.
    pub fluctuation_db: f64,
}

impl SonarEquation {
    /// The equation for these parameters; absorption from
    /// [`absorption_db_per_km`] at 10 C, 35 psu, pH 8, 0 m unless given.
    pub fn new(p: &SonarParams) -> SonarEquation {
        let alpha_km = p
            .absorption_db_per_km
            .unwrap_or_else(|| absorption_db_per_km(p.frequency_khz, 10.0, 35.0, 8.0, 0.0));
        SonarEquation {
            figure_db: p.source_level_db + p.target_strength_db
                - (p.noise_level_db - p.directivity_index_db),
            base_db: p.source_level_db - (p.noise_level_db - p.directivity_index_db),
            alpha_db_per_m: alpha_km / 1000.0,
            threshold_db: p.detection_threshold_db,
            fluctuation_db: p.fluctuation_db,
        }
    }

    /// Two-way transmission loss 2 TL(R), dB (R at least 1 m).
    #[inline]
    pub fn two_way_loss_db(&self, range_m: f64) -> f64 {
        let r = range_m.max(1.0);
        2.0 * (20.0 * r.log10() + self.alpha_db_per_m * r)
    }

    /// Mean echo-to-noise ratio at this range, dB.
    #[inline]
    pub fn snr_db(&self, range_m: f64) -> f64 {
        self.figure_db - self.two_way_loss_db(range_m)
    }

    /// Mean echo-to-noise ratio at this range of a target of strength
    /// `ts_db`, dB.
    #[inline]
    pub fn snr_of_db(&self, range_m: f64, ts_db: f64) -> f64 {
        self.base_db + ts_db - self.two_way_loss_db(range_m)
    }

    /// Signal excess SE = SNR - DT, dB.
    #[inline]
    pub fn signal_excess_db(&self, range_m: f64) -> f64 {
        self.snr_db(range_m) - self.threshold_db
    }

    /// Probability of detection at this range: `Phi(SE / sigma)`.
    pub fn detection_probability(&self, range_m: f64) -> f64 {
        let se = self.signal_excess_db(range_m);
        if self.fluctuation_db <= 0.0 {
            return if se >= 0.0 { 1.0 } else { 0.0 };
        }
        normal_cdf(se / self.fluctuation_db)
    }
}

/// Standard normal CDF, via erfc (Numerical Recipes' Chebyshev fit, |error| < 1.2e-7).
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.26551223
            + t * (1.00002368
                + t * (0.37409196
                    + t * (0.09678418
                        + t * (-0.18628806
                            + t * (0.27886807
                                + t * (-1.13520398
                                    + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absorption_matches_published_figures() {
        // Ainslie & McColm Fig. 1-type values: ~0.06 dB/km at 1 kHz, ~33 dB/km
        // at 100 kHz, ~100 dB/km at 400 kHz (10 C, 35 psu, pH 8, surface).
        let a1 = absorption_db_per_km(1.0, 10.0, 35.0, 8.0, 0.0);
        let a100 = absorption_db_per_km(100.0, 10.0, 35.0, 8.0, 0.0);
        let a400 = absorption_db_per_km(400.0, 10.0, 35.0, 8.0, 0.0);
        assert!((0.04..0.09).contains(&a1), "{a1}");
        assert!((28.0..40.0).contains(&a100), "{a100}");
        assert!((90.0..115.0).contains(&a400), "{a400}");
    }

    #[test]
    fn hand_calculation_at_110_m() {
        let p = SonarParams {
            absorption_db_per_km: Some(100.0),
            ..SonarParams::default()
        };
        let e = SonarEquation::new(&p);
        // 195 - 25 - (80 - 30) = 120; 2 TL = 2 (20 log10 110 + 11) = 103.6277.
        assert!((e.figure_db - 120.0).abs() < 1e-12);
        let two_tl = 2.0 * (20.0 * 110f64.log10() + 11.0);
        assert!((e.two_way_loss_db(110.0) - two_tl).abs() < 1e-12);
        assert!((e.signal_excess_db(110.0) - (120.0 - two_tl - 10.0)).abs() < 1e-12);
        // SE = 6.3443 dB over sigma 5.6: Phi(1.1329) = 0.8714.
        assert!((e.detection_probability(110.0) - 0.8714).abs() < 2e-4);
        // Monotone in range.
        let mut last = 1.0;
        for r in 1..=200 {
            let pd = e.detection_probability(r as f64);
            assert!(pd <= last + 1e-15);
            last = pd;
        }
    }

    #[test]
    fn a_750_khz_130_degree_device() {
        // docs/sonar.md: SL 210, 750 kHz; alpha ~238 dB/km; Pd 0.76 at 90 m.
        let p = SonarParams {
            fov_deg: 130.0,
            beams: 512,
            max_range_m: 120.0,
            frequency_khz: 750.0,
            source_level_db: 210.0,
            ..SonarParams::default()
        };
        let e = SonarEquation::new(&p);
        assert!((e.alpha_db_per_m * 1000.0 - 238.4).abs() < 0.5);
        assert!((e.detection_probability(90.0) - 0.758).abs() < 0.005);
        assert!(e.detection_probability(60.0) > 0.9999);
        assert!(e.detection_probability(120.0) < 0.01);
    }

    #[test]
    fn normal_cdf_values() {
        for (x, p) in [
            (0.0, 0.5),
            (1.0, 0.8413447),
            (-1.96, 0.0249979),
            (3.0, 0.9986501),
        ] {
            assert!((normal_cdf(x) - p).abs() < 2e-7, "{x}");
        }
    }
}
