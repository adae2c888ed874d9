//! Control effort, per vehicle: how hard its rudder and propeller work, over
//! the whole run and on the mission's straight legs.
//!
//! Every step counts. The rudder is the one applied (with a fin servo, the
//! fin's mean angle over the step); with physical actuators the commanded
//! rudder and speed are kept as well (`command`).
//!
//! - `rudder_rms_deg`, `rudder_mean_abs_deg`: the applied rudder's RMS and
//!   mean magnitude;
//! - `fin_travel_degps`: the rudder's total travel (the sum of its changes
//!   from step to step) per second;
//! - `rudder_at_limit_percent`: steps with the rudder within 1 % of its limit
//!   (a servo's lag approaches the limit without reaching it);
//! - `rudder_reversals_per_s`: sign changes per second, counted with a
//!   hysteresis of [`REVERSAL_DEG`] (the rudder must go from beyond
//!   +0.1 degree to beyond -0.1 degree or back), so that a rudder resting at
//!   zero to within rounding does not count;
//! - `speed_change_mean_mps2`, `speed_change_max_mps`, `speed_jumps_per_s`:
//!   the speed's total change per second, its largest change in one step,
//!   and the steps whose speed differs from the last step's by more than
//!   [`JUMP_MPS`], per second;
//! - `propulsive_energy_j` and `propulsive_power_w`: with propulsion, the
//!   thrust's work (thrust times the distance run through the water, each
//!   step, in magnitude); for a vehicle whose speed is set directly, the work
//!   a propeller would need for that speed history with the vehicle's surge
//!   coefficients: the drag's work at each step's speed plus the kinetic
//!   energy `(m - X_udot) u^2 / 2` of each rise in speed (falls are free, to
//!   the vehicle's advantage).
//!
//! Straight legs: the steps at which every mission vehicle has held its yaw
//! rate below `metrics.straight_yaw_rate_degps` (1) for at least
//! `metrics.straight_settle_s` (20 s); the run's start counts as a turn. A
//! world with no mission vehicle is straight from `straight_settle_s` on.

use serde::Serialize;

use crate::angle::rad_to_deg;
use crate::model::Surge;
use crate::sim::Telemetry;

/// The hysteresis of a rudder reversal, degrees.
pub const REVERSAL_DEG: f64 = 0.1;

/// A speed change larger than this in one step is a jump, m/s.
pub const JUMP_MPS: f64 = 0.5;

/// A rudder within this fraction of its limit is at the limit.
const AT_LIMIT: f64 = 0.99;

/// What the effort statistics need to know about a vehicle.
#[derive(Debug, Clone)]
pub struct EffortSpec {
    /// Its name.
    pub name: String,
    /// The rudder limit, rad (infinite: none).
    pub rudder_limit_rad: f64,
    /// Its surge model: its own with propulsion; for a vehicle whose speed is
    /// set directly, the one its energy figure is priced with.
    pub surge: Surge,
    /// It has a fin servo.
    pub servo: bool,
    /// It has propulsion (speed a state, thrust the input).
    pub propulsion: bool,
}

/// How the straight legs are told from the turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLegs {
    /// A mission vehicle turning faster than this is turning, rad/s.
    pub yaw_rate_radps: f64,
    /// Time since the last turn before a step counts as straight, s.
    pub settle_s: f64,
}

/// One vehicle's effort summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EffortSummary {
    /// Vehicle name.
    pub name: String,
    /// `"servo"` (a fin servo: lag and rate limit) or `"ideal"` (the rudder is
    /// the saturated command).
    pub actuators: &'static str,
    /// `"thrust"` (speed a state, driven by thrust) or `"speed-set"` (the
    /// commanded speed is the speed).
    pub propulsion: &'static str,
    /// The rudder limit, degrees (absent: none).
    pub rudder_limit_deg: Option<f64>,
    /// Over the whole run.
    pub all: EffortStats,
    /// On the straight legs.
    pub straight: EffortStats,
}

/// Effort over a stretch of the run (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EffortStats {
    /// Time counted, s.
    pub seconds: f64,
    /// RMS rudder, degrees.
    pub rudder_rms_deg: f64,
    /// Mean |rudder|, degrees.
    pub rudder_mean_abs_deg: f64,
    /// Rudder travel per second, degrees per second.
    pub fin_travel_degps: f64,
    /// Share of steps at the rudder limit, %.
    pub rudder_at_limit_percent: f64,
    /// Rudder sign changes per second.
    pub rudder_reversals_per_s: f64,
    /// Mean speed through the water, m/s.
    pub speed_mean_mps: f64,
    /// The speed's total change per second, m/s^2.
    pub speed_change_mean_mps2: f64,
    /// The largest speed change in one step, m/s.
    pub speed_change_max_mps: f64,
    /// Speed changes of more than 0.5 m/s in a step, per second.
    pub speed_jumps_per_s: f64,
    /// Propulsive energy, J.
    pub propulsive_energy_j: f64,
    /// Mean propulsive power, W.
    pub propulsive_power_w: f64,
    /// What was commanded, with physical actuators (absent with ideal ones,
    /// whose commands are not recorded).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command: Option<CommandStats>,
}

/// The commands over a stretch of the run, before the actuators.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CommandStats {
    /// RMS commanded rudder, degrees.
    pub rudder_rms_deg: f64,
    /// Commanded rudder sign changes per second.
    pub rudder_reversals_per_s: f64,
    /// Share of steps with the commanded rudder at or beyond the limit, %.
    pub rudder_saturated_percent: f64,
    /// Commanded speed changes of more than 0.5 m/s in a step, per second.
    pub speed_jumps_per_s: f64,
}

/// Sums over a stretch.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    steps: u64,
    rudder2: f64,
    rudder_abs: f64,
    travel: f64,
    at_limit: u64,
    reversals: u64,
    speed: f64,
    speed_travel: f64,
    speed_max_change: f64,
    jumps: u64,
    energy_j: f64,
    commands: u64,
    cmd_rudder2: f64,
    cmd_reversals: u64,
    cmd_saturated: u64,
    cmd_jumps: u64,
}

/// What a step adds.
#[derive(Debug, Clone, Copy)]
struct Step {
    rudder: f64,
    travel: f64,
    at_limit: bool,
    reversal: bool,
    speed: f64,
    speed_change: f64,
    energy_j: f64,
    command: Option<(f64, bool, bool, bool)>,
}

impl Sums {
    fn add(&mut self, s: &Step) {
        self.steps += 1;
        self.rudder2 += s.rudder * s.rudder;
        self.rudder_abs += s.rudder.abs();
        self.travel += s.travel;
        self.at_limit += s.at_limit as u64;
        self.reversals += s.reversal as u64;
        self.speed += s.speed;
        self.speed_travel += s.speed_change;
        self.speed_max_change = self.speed_max_change.max(s.speed_change);
        self.jumps += (s.speed_change > JUMP_MPS) as u64;
        self.energy_j += s.energy_j;
        if let Some((rudder, reversal, saturated, jump)) = s.command {
            self.commands += 1;
            self.cmd_rudder2 += rudder * rudder;
            self.cmd_reversals += reversal as u64;
            self.cmd_saturated += saturated as u64;
            self.cmd_jumps += jump as u64;
        }
    }

    fn stats(&self, dt_s: f64) -> EffortStats {
        let n = self.steps.max(1) as f64;
        let t = self.steps as f64 * dt_s;
        let per_s = |x: f64| if t > 0.0 { x / t } else { 0.0 };
        let percent = |k: u64| 100.0 * k as f64 / n;
        let command = (self.commands > 0).then(|| {
            let m = self.commands as f64;
            CommandStats {
                rudder_rms_deg: rad_to_deg((self.cmd_rudder2 / m).sqrt()),
                rudder_reversals_per_s: per_s(self.cmd_reversals as f64),
                rudder_saturated_percent: 100.0 * self.cmd_saturated as f64 / m,
                speed_jumps_per_s: per_s(self.cmd_jumps as f64),
            }
        });
        EffortStats {
            seconds: t,
            rudder_rms_deg: rad_to_deg((self.rudder2 / n).sqrt()),
            rudder_mean_abs_deg: rad_to_deg(self.rudder_abs / n),
            fin_travel_degps: rad_to_deg(per_s(self.travel)),
            rudder_at_limit_percent: percent(self.at_limit),
            rudder_reversals_per_s: per_s(self.reversals as f64),
            speed_mean_mps: self.speed / n,
            speed_change_mean_mps2: per_s(self.speed_travel),
            speed_change_max_mps: self.speed_max_change,
            speed_jumps_per_s: per_s(self.jumps as f64),
            propulsive_energy_j: self.energy_j,
            propulsive_power_w: per_s(self.energy_j),
            command,
        }
    }
}

/// The side a rudder is on, with hysteresis: +1 beyond `eps`, -1 beyond
/// `-eps`, else the last side. Returns whether it reversed.
#[inline]
fn side(last: &mut i8, d: f64, eps: f64) -> bool {
    let now = if d > eps {
        1
    } else if d < -eps {
        -1
    } else {
        return false;
    };
    let reversed = *last == -now;
    *last = now;
    reversed
}

/// One vehicle's running effort.
#[derive(Debug, Clone)]
pub(super) struct EffortAcc {
    spec: EffortSpec,
    all: Sums,
    straight: Sums,
    /// The last step's rudder, speed, commanded speed, and whether it was
    /// straight.
    last: Option<(f64, f64, f64, bool)>,
    side: i8,
    cmd_side: i8,
}

impl EffortAcc {
    pub(super) fn new(spec: EffortSpec) -> Self {
        EffortAcc {
            spec,
            all: Sums::default(),
            straight: Sums::default(),
            last: None,
            side: 0,
            cmd_side: 0,
        }
    }

    /// One step of this vehicle, recorded as `tel`, straight or not.
    #[inline]
    pub(super) fn on_step(&mut self, tel: &Telemetry, straight: bool, dt_s: f64) {
        let eps = REVERSAL_DEG.to_radians();
        let (d, u) = (tel.rudder_rad, tel.speed_mps);
        let (d0, u0, cmd_u0, straight0) = self.last.unwrap_or((d, u, tel.speed_cmd_mps, false));
        let limit = self.spec.rudder_limit_rad;
        let energy_j = if self.spec.propulsion {
            tel.thrust_work_j.abs()
        } else {
            let s = &self.spec.surge;
            let rise = 0.5 * s.inertia_kg() * (u * u - u0 * u0);
            s.drag_n(u).abs() * u.abs() * dt_s + rise.max(0.0)
        };
        let reversal = side(&mut self.side, d, eps);
        let command = tel.rudder_cmd_rad.is_finite().then(|| {
            let c = tel.rudder_cmd_rad;
            let reversal = side(&mut self.cmd_side, c, eps);
            let jump = (tel.speed_cmd_mps - cmd_u0).abs() > JUMP_MPS;
            (c, reversal, c.abs() >= limit, jump)
        });
        let step = Step {
            rudder: d,
            travel: (d - d0).abs(),
            at_limit: d.abs() >= AT_LIMIT * limit,
            reversal,
            speed: u,
            speed_change: (u - u0).abs(),
            energy_j,
            command,
        };
        self.all.add(&step);
        if straight {
            // Changes count on a straight leg when the step before was on it.
            let step = if straight0 {
                step
            } else {
                Step {
                    travel: 0.0,
                    reversal: false,
                    speed_change: 0.0,
                    command: command.map(|(c, _, s, _)| (c, false, s, false)),
                    ..step
                }
            };
            self.straight.add(&step);
        }
        self.last = Some((d, u, tel.speed_cmd_mps, straight));
    }

    pub(super) fn summary(&self, dt_s: f64) -> EffortSummary {
        let limit = self.spec.rudder_limit_rad;
        EffortSummary {
            name: self.spec.name.clone(),
            actuators: if self.spec.servo { "servo" } else { "ideal" },
            propulsion: if self.spec.propulsion {
                "thrust"
            } else {
                "speed-set"
            },
            rudder_limit_deg: limit.is_finite().then(|| rad_to_deg(limit)),
            all: self.all.stats(dt_s),
            straight: self.straight.stats(dt_s),
        }
    }
}

/// Tells the straight legs from the turns, step by step.
#[derive(Debug, Clone)]
pub(super) struct Legs {
    rule: StraightLegs,
    /// Mission vehicles' arena indices.
    missions: Vec<usize>,
    /// The last step at which one turned, s.
    last_turn_s: f64,
}

impl Legs {
    pub(super) fn new(rule: StraightLegs, missions: Vec<usize>) -> Legs {
        Legs {
            rule,
            missions,
            last_turn_s: 0.0,
        }
    }

    /// Whether the step at `t_s`, with the vehicles' yaw rates `r`, is on a
    /// straight leg.
    #[inline]
    pub(super) fn straight(&mut self, t_s: f64, r: impl Fn(usize) -> f64) -> bool {
        if self
            .missions
            .iter()
            .any(|&i| r(i).abs() >= self.rule.yaw_rate_radps)
        {
            self.last_turn_s = t_s;
        }
        t_s - self.last_turn_s >= self.rule.settle_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reversals_need_the_hysteresis() {
        let mut last = 0;
        let eps = REVERSAL_DEG.to_radians();
        let count = |xs: &[f64], last: &mut i8| xs.iter().filter(|&&d| side(last, d, eps)).count();
        // Rounding noise about zero: no reversal.
        assert_eq!(count(&[1e-12, -1e-12, 1e-12, -1e-12], &mut last), 0);
        // Through zero and beyond the band: reversals.
        assert_eq!(count(&[0.01, -0.01, 0.0, 0.01, -0.01], &mut last), 3);
    }
}
