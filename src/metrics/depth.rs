//! Depth keeping: each vehicle's error from its commanded depth, at every step.

use serde::Serialize;

use crate::model::DepthState;
use crate::sim::{Observer, StepView};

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
}

/// The observer gathering [`DepthSummary`]s (allocates only when made).
#[derive(Debug, Clone)]
pub struct DepthStats {
    acc: Vec<Acc>,
    steps: u64,
}

impl DepthStats {
    /// Statistics for `n` vehicles.
    pub fn new(n: usize) -> Self {
        let acc = Acc {
            sq: 0.0,
            max_abs: 0.0,
            last: 0.0,
            z: [f64::INFINITY, f64::NEG_INFINITY],
            pitch: 0.0,
            stern_max: 0.0,
            stern_sum: 0.0,
        };
        DepthStats {
            acc: vec![acc; n],
            steps: 0,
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
            })
            .collect()
    }
}

impl Observer<DepthState> for DepthStats {
    fn on_step(&mut self, view: &StepView<'_, DepthState>) {
        self.steps += 1;
        for ((a, s), t) in self.acc.iter_mut().zip(view.states).zip(view.telemetry) {
            let e = s.z_m - t.depth_cmd_m;
            a.sq += e * e;
            a.max_abs = a.max_abs.max(e.abs());
            a.last = e;
            a.z = [a.z[0].min(s.z_m), a.z[1].max(s.z_m)];
            a.pitch = a.pitch.max(s.theta_rad.abs());
            a.stern_max = a.stern_max.max(t.stern_rad.abs());
            a.stern_sum += t.stern_rad.abs();
        }
    }
}
