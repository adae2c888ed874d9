//! What a step shows the outside world: its events, and the [`Observer`]s
//! that see them.

use crate::model::{Component, Pose, Vector};
use crate::sensor::{ContactState, Measurements};
use crate::spatial::VehicleId;

/// What a vehicle computed in one step, beside its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Telemetry {
    /// Rudder applied this step (after the actuators' limits; with a fin
    /// servo, the fin's mean angle over the step), rad.
    pub rudder_rad: f64,
    /// Forward speed through the water this step (with propulsion, the
    /// speed at the step's start, a state), m/s.
    pub speed_mps: f64,
    /// The rudder the pilot commanded, before the actuators, rad (NaN in a
    /// world of ideal actuators, where it is not recorded).
    pub rudder_cmd_rad: f64,
    /// The speed the pilot commanded, m/s (NaN in a world of ideal actuators).
    pub speed_cmd_mps: f64,
    /// The propeller's thrust over the step, N (NaN without propulsion).
    pub thrust_n: f64,
    /// The work the thrust did over the step, J (NaN without propulsion):
    /// the thrust times the distance run through the water.
    pub thrust_work_j: f64,
    /// Active waypoint (1-based) for a mission vehicle, 0 otherwise.
    pub waypoint: u32,
    /// True range to the target, m (NaN for a vehicle with no target).
    pub range_m: f64,
    /// True bearing to the target relative to own heading, rad, unwrapped as the
    /// appendix computes it (NaN with no target).
    pub bearing_rad: f64,
    /// The follower's contact with its target (the trace's `contact` column).
    pub contact: ContactState,
    /// Range of the detection the estimator used this step, m (NaN if none).
    pub range_meas_m: f64,
    /// Its bearing relative to own heading, rad (NaN if none).
    pub bearing_meas_rad: f64,
    /// The estimated range, m (NaN with no track or no tracker).
    pub range_est_m: f64,
    /// The estimated bearing relative to own heading, wrapped to [-pi, pi), rad.
    pub bearing_est_rad: f64,
    /// Whether the target is inside the sensor's field of view this step (true
    /// geometry).
    pub target_in_fov: bool,
    /// Where the follower should be (its slot), north, m (NaN for none).
    pub slot_x_m: f64,
    /// Where the follower should be, east, m (NaN for none).
    pub slot_y_m: f64,
    /// Stern planes applied this step, rad (0 without a vertical plane).
    pub stern_rad: f64,
    /// Depth commanded this step, m (0 without a vertical plane).
    pub depth_cmd_m: f64,
    /// Where the vehicle believes it is (its navigation's estimate), north, m
    /// (NaN when the world keeps no beliefs: no vehicle navigates or has a modem).
    pub x_est_m: f64,
    /// Where the vehicle believes it is, east, m (NaN likewise).
    pub y_est_m: f64,
    /// Position reports of its target that reached it this step (a modem).
    pub reports: u32,
    /// Height over the seabed at the step's start, m (NaN in a world without
    /// a seabed).
    pub altitude_m: f64,
}

impl Telemetry {
    /// Distance from (`x_m`, `y_m`) (north, east) to the slot, m (NaN when
    /// there is no slot).
    #[inline]
    pub fn slot_error_m(&self, x_m: f64, y_m: f64) -> f64 {
        let (dx, dy) = (self.slot_x_m - x_m, self.slot_y_m - y_m);
        (dx * dx + dy * dy).sqrt()
    }
}

impl Default for Telemetry {
    fn default() -> Self {
        Telemetry {
            rudder_rad: 0.0,
            speed_mps: 0.0,
            rudder_cmd_rad: f64::NAN,
            speed_cmd_mps: f64::NAN,
            thrust_n: f64::NAN,
            thrust_work_j: f64::NAN,
            waypoint: 0,
            range_m: f64::NAN,
            bearing_rad: f64::NAN,
            contact: ContactState::None,
            range_meas_m: f64::NAN,
            bearing_meas_rad: f64::NAN,
            range_est_m: f64::NAN,
            bearing_est_rad: f64::NAN,
            target_in_fov: false,
            slot_x_m: f64::NAN,
            slot_y_m: f64::NAN,
            stern_rad: 0.0,
            depth_cmd_m: 0.0,
            x_est_m: f64::NAN,
            y_est_m: f64::NAN,
            reports: 0,
            altitude_m: f64::NAN,
        }
    }
}

/// The vehicles' states, whatever their model: each one's components in the
/// order its model declares them ([`Vector::declared`]).
pub trait StateRows: Sync {
    /// The components of a state (the same for every vehicle of a world).
    fn components(&self) -> Vec<Component>;
    /// How many of the leading components a record keeps (a model's
    /// internal components, such as the distance run within a step, last).
    fn recorded(&self) -> usize;
    /// Writes vehicle `i`'s first `out.len()` components into `out`.
    fn write(&self, i: usize, out: &mut [f64]);
}

impl<S: Vector> StateRows for Vec<S> {
    fn components(&self) -> Vec<Component> {
        S::declared()
    }

    fn recorded(&self) -> usize {
        S::RECORDED
    }

    #[inline]
    fn write(&self, i: usize, out: &mut [f64]) {
        let mut k = 0;
        self[i].visit(&mut |_, v| {
            if let Some(o) = out.get_mut(k) {
                *o = v;
            }
            k += 1;
        });
    }
}

/// One step as observers see it: the state at the start of the step and what was
/// computed in it, for every vehicle (indexed like the world's arena).
#[derive(Clone, Copy)]
pub struct StepView<'a> {
    /// Step number, 0-based.
    pub step: u64,
    /// Time at the start of the step, s.
    pub t_s: f64,
    /// States at the start of the step.
    pub states: &'a dyn StateRows,
    /// Their poses.
    pub poses: &'a [Pose],
    /// What each vehicle computed.
    pub telemetry: &'a [Telemetry],
}

impl std::fmt::Debug for StepView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StepView")
            .field("step", &self.step)
            .field("t_s", &self.t_s)
            .field("vehicles", &self.poses.len())
            .finish()
    }
}

/// One sensor's delivery as observers see it: the measurements, and what the
/// vehicle's estimator made of them.
#[derive(Debug, Clone, Copy)]
pub struct MeasurementView<'a> {
    /// The observing vehicle.
    pub vehicle: VehicleId,
    /// Its target, if it has one.
    pub target: Option<VehicleId>,
    /// Time of the step the measurements were delivered in (its start), s.
    pub t_s: f64,
    /// That step, 0-based.
    pub step: u64,
    /// The measurements (their own time stamp is `measurements.t_s`).
    pub measurements: &'a Measurements,
    /// The detection the estimator used for its target.
    pub used: Option<usize>,
    /// Whether the target was inside the sensor's field of view (true geometry).
    pub target_in_fov: bool,
}

/// Something that watches the run: a trace recorder, online statistics.
///
/// Called from inside the loop, so implementations must not allocate per call
/// in steady state.
pub trait Observer {
    /// Called once per step, after the step's deliveries and waypoints.
    fn on_step(&mut self, view: &StepView<'_>);
    /// Called when `vehicle` reached waypoint `waypoint` (1-based) in the step that
    /// started at `t_s`, before the step's [`Observer::on_step`].
    fn on_waypoint(&mut self, _vehicle: VehicleId, _waypoint: usize, _t_s: f64) {}
    /// Called for every sensor delivery, in arena order, before the step's
    /// [`Observer::on_step`].
    fn on_measurement(&mut self, _m: &MeasurementView<'_>) {}
}

/// An observer that keeps nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn on_step(&mut self, _view: &StepView<'_>) {}
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn on_step(&mut self, view: &StepView<'_>) {
        self.0.on_step(view);
        self.1.on_step(view);
    }
    fn on_waypoint(&mut self, vehicle: VehicleId, waypoint: usize, t_s: f64) {
        self.0.on_waypoint(vehicle, waypoint, t_s);
        self.1.on_waypoint(vehicle, waypoint, t_s);
    }
    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        self.0.on_measurement(m);
        self.1.on_measurement(m);
    }
}

impl<T: Observer + ?Sized> Observer for &mut T {
    fn on_step(&mut self, view: &StepView<'_>) {
        (**self).on_step(view)
    }
    fn on_waypoint(&mut self, vehicle: VehicleId, waypoint: usize, t_s: f64) {
        (**self).on_waypoint(vehicle, waypoint, t_s)
    }
    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        (**self).on_measurement(m)
    }
}
