//! Depth keeping: each vehicle's error from its commanded depth, at every step;
//! with a seabed, its altitude over it and its contacts with the bottom (an
//! altitude of zero or less: the event of hitting it).

use serde::Serialize;

use crate::sim::StepView;

/// One vehicle's depth keeping over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DepthSummary {
    /// Vehicle name.
    pub name: String,
    /// Root-mean-square depth error `z - z_cmd` over every step, m.
    pub rms_error_m: f64,
    /// Largest |z - z_cmd|, m.
    pub max_abs_error_m: f64,
    /// The error at the last step, m.
    pub final_error_m: f64,
    /// Shallowest and deepest depth reached, m.
    pub depth_range_m: [f64; 2],
    /// Largest |pitch|, degrees.
    pub max_abs_pitch_deg: f64,
    /// Largest |stern plane|, degrees (the control effort in the vertical plane).
    pub max_abs_stern_deg: f64,
    /// Mean |stern plane|, degrees.
    pub mean_abs_stern_deg: f64,
    /// The lowest altitude over the seabed, m (with a seabed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_altitude_m: Option<f64>,
    /// The time of the first contact with the bottom, s (with a seabed, when
    /// the vehicle hit it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottom_hit_s: Option<f64>,
    /// Steps spent on or below the bottom (with a seabed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottom_steps: Option<u64>,
}

#[derive(Debug, Clone, Copy)]
struct Acc {
    sq: f64,
    max_abs: f64,
    last: f64,
    z: [f64; 2],
    pitch: f64,
    stern_max: f64,
    stern_sum: f64,
    altitude: f64,
    hit_s: Option<f64>,
    bottom_steps: u64,
}

/// The observer gathering [`DepthSummary`]s (allocates only when made).
#[derive(Debug, Clone)]
pub struct DepthStats {
    acc: Vec<Acc>,
    steps: u64,
    seabed: bool,
}

impl DepthStats {
    /// Statistics for `n` vehicles, over a seabed or not (the altitudes are
    /// the world's, in each vehicle's telemetry).
    pub fn new(n: usize, seabed: bool) -> Self {
        let acc = Acc {
            sq: 0.0,
            max_abs: 0.0,
            last: 0.0,
            z: [f64::INFINITY, f64::NEG_INFINITY],
            pitch: 0.0,
            stern_max: 0.0,
            stern_sum: 0.0,
            altitude: f64::INFINITY,
            hit_s: None,
            bottom_steps: 0,
        };
        DepthStats {
            acc: vec![acc; n],
            steps: 0,
            seabed,
        }
    }

    /// The summaries, named.
    pub fn summary(&self, names: &[String]) -> Vec<DepthSummary> {
        let n = self.steps.max(1) as f64;
        self.acc
            .iter()
            .zip(names)
            .map(|(a, name)| DepthSummary {
                name: name.clone(),
                rms_error_m: (a.sq / n).sqrt(),
                max_abs_error_m: a.max_abs,
                final_error_m: a.last,
                depth_range_m: a.z,
                max_abs_pitch_deg: a.pitch.to_degrees(),
                max_abs_stern_deg: a.stern_max.to_degrees(),
                mean_abs_stern_deg: (a.stern_sum / n).to_degrees(),
                min_altitude_m: self.seabed.then_some(a.altitude),
                bottom_hit_s: a.hit_s,
                bottom_steps: self.seabed.then_some(a.bottom_steps),
            })
            .collect()
    }
}

impl DepthStats {
    /// One step of every vehicle.
    pub fn on_step(&mut self, view: &StepView<'_>) {
        self.steps += 1;
        for ((a, s), t) in self.acc.iter_mut().zip(view.poses).zip(view.telemetry) {
            let e = s.z_m - t.depth_cmd_m;
            a.sq += e * e;
            a.max_abs = a.max_abs.max(e.abs());
            a.last = e;
            a.z = [a.z[0].min(s.z_m), a.z[1].max(s.z_m)];
            a.pitch = a.pitch.max(s.theta_rad.abs());
            a.stern_max = a.stern_max.max(t.stern_rad.abs());
            a.stern_sum += t.stern_rad.abs();
            if self.seabed {
                let h = t.altitude_m;
                a.altitude = a.altitude.min(h);
                if h <= 0.0 {
                    a.bottom_steps += 1;
                    a.hit_s.get_or_insert(view.t_s);
                }
            }
        }
    }
}
