//! What the loop shows the outside world each step.

use crate::model::VehicleState;
use crate::sonar::{Detection, Origin};
use crate::tracking::ContactState;

/// What a vehicle computed in one step, beside its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Telemetry {
    /// Rudder command applied this step, rad.
    pub rudder_rad: f64,
    /// Forward speed through the water this step, m/s.
    pub speed_mps: f64,
    /// Active waypoint (1-based) for a mission vehicle, 0 otherwise.
    pub waypoint: u32,
    /// True range to the target, m (NaN for a vehicle with no target).
    pub range_m: f64,
    /// True bearing to the target relative to own heading, rad, unwrapped as the
    /// appendix computes it (NaN with no target).
    pub bearing_rad: f64,
    /// The follower's contact with its target (the trace's `contact` column).
    pub contact: ContactState,
    /// Range of the detection the tracker associated this step, m (NaN if none).
    pub range_meas_m: f64,
    /// Its bearing relative to own heading, rad (NaN if none).
    pub bearing_meas_rad: f64,
    /// The tracker's estimated range, m (NaN with no track or no tracker).
    pub range_est_m: f64,
    /// The estimated bearing relative to own heading, wrapped to [-pi, pi), rad.
    pub bearing_est_rad: f64,
    /// Whether the target is inside the sonar's fan this step (true geometry).
    pub target_in_fov: bool,
    /// Where the follower should be (its slot), north, m (NaN for none).
    pub slot_x_m: f64,
    /// Where the follower should be, east, m (NaN for none).
    pub slot_y_m: f64,
}

impl Telemetry {
    /// Distance from `state` to the slot, m (NaN when there is no slot).
    #[inline]
    pub fn slot_error_m(&self, state: &VehicleState) -> f64 {
        let (dx, dy) = (self.slot_x_m - state.x_m, self.slot_y_m - state.y_m);
        (dx * dx + dy * dy).sqrt()
    }
}

impl Default for Telemetry {
    fn default() -> Self {
        Telemetry {
            rudder_rad: 0.0,
            speed_mps: 0.0,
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
        }
    }
}

/// One step as observers see it: the state at the start of the step and what was
/// computed in it, for every vehicle (indexed like the world's arena).
#[derive(Debug, Clone, Copy)]
pub struct StepView<'a> {
    /// Step number, 0-based.
    pub step: u64,
    /// Time at the start of the step, s.
    pub t_s: f64,
    /// States at the start of the step.
    pub states: &'a [VehicleState],
    /// What each vehicle computed.
    pub telemetry: &'a [Telemetry],
}

/// One FLS ping as observers see it: the detections and what made them.
#[derive(Debug, Clone, Copy)]
pub struct PingView<'a> {
    /// Arena index of the observing vehicle.
    pub vehicle: usize,
    /// Arena index of its target.
    pub target: usize,
    /// Time of the ping (start of the step), s.
    pub t_s: f64,
    /// The step it was made in, 0-based.
    pub step: u64,
    /// The detections.
    pub detections: &'a [Detection],
    /// What made each one (ground truth).
    pub origins: &'a [Origin],
    /// The detection the tracker used for its target.
    pub associated: Option<usize>,
    /// Whether the target was inside the fan (true geometry).
    pub target_in_fov: bool,
}

/// Something that watches the run: a trace recorder, online statistics.
///
/// Called from inside the loop, so implementations must not allocate per call
/// in steady state.
pub trait Observer {
    /// Whether this observer reads [`StepView::telemetry`]. When the run's
    /// observer does not, the world does not compute the telemetry of the
    /// mission and gate-sensor pilots, and the view's slice is empty.
    fn wants_telemetry(&self) -> bool {
        true
    }
    /// Called once per step, before the state update.
    fn on_step(&mut self, view: &StepView<'_>);
    /// Called when `vehicle` reached waypoint `waypoint` (1-based) in the step that
    /// started at `t_s`.
    fn on_waypoint(&mut self, _vehicle: usize, _waypoint: usize, _t_s: f64) {}
    /// Called for every FLS ping, before the step's [`Observer::on_step`].
    fn on_ping(&mut self, _ping: &PingView<'_>) {}
}

/// An observer that keeps nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn wants_telemetry(&self) -> bool {
        false
    }
    fn on_step(&mut self, _view: &StepView<'_>) {}
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn wants_telemetry(&self) -> bool {
        self.0.wants_telemetry() || self.1.wants_telemetry()
    }
    fn on_step(&mut self, view: &StepView<'_>) {
        self.0.on_step(view);
        self.1.on_step(view);
    }
    fn on_waypoint(&mut self, vehicle: usize, waypoint: usize, t_s: f64) {
        self.0.on_waypoint(vehicle, waypoint, t_s);
        self.1.on_waypoint(vehicle, waypoint, t_s);
    }
    fn on_ping(&mut self, ping: &PingView<'_>) {
        self.0.on_ping(ping);
        self.1.on_ping(ping);
    }
}

impl<T: Observer + ?Sized> Observer for &mut T {
    fn wants_telemetry(&self) -> bool {
        (**self).wants_telemetry()
    }
    fn on_step(&mut self, view: &StepView<'_>) {
        (**self).on_step(view)
    }
    fn on_waypoint(&mut self, vehicle: usize, waypoint: usize, t_s: f64) {
        (**self).on_waypoint(vehicle, waypoint, t_s)
    }
    fn on_ping(&mut self, ping: &PingView<'_>) {
        (**self).on_ping(ping)
    }
}
