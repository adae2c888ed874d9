//! A body model with surge as a second state ([`Propelled`]): the integrator
//! advances both together, and the body sees the surge speed as its input
//! speed (so `speed_dependence = "scaled"` uses the actual speed); the
//! surge is driven by the thrust its speed controller sets for the step
//! ([`Surge`], Prestero 2001). A world whose vehicles all have their speed
//! set directly (the appendix) has no surge state and pays nothing for it.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use super::command::Command;
use super::dynamics::{ActuatorInfo, Applied, Breach, Model, SpeedInput};
use super::pose::{Pose, Start};
use super::propulsion::Surge;
use super::state::{Component, State, Vector};

crate::state_vector! {
    /// The surge part of a state: forward speed through the water and the
    /// distance run through the water since the step began (its rate is the
    /// speed; the thrust's work over a step is the thrust times it). The
    /// appendix's lagged Euler lags the speed (a velocity), not the distance.
    pub struct SurgeState {
        /// Forward speed through the water u, m/s.
        u_mps: lag "m/s",
        /// Distance through the water since the step's start, m.
        run_m: now "m",
    }
}

/// A body's state with its surge.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropelledState<S> {
    /// The body's state.
    pub body: S,
    /// The surge.
    pub surge: SurgeState,
}

impl<S: Vector> std::ops::Add for PropelledState<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        PropelledState {
            body: self.body + o.body,
            surge: self.surge + o.surge,
        }
    }
}

impl<S: Vector> std::ops::Mul<f64> for PropelledState<S> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, h: f64) -> Self {
        PropelledState {
            body: self.body * h,
            surge: self.surge * h,
        }
    }
}

impl<S: Vector> std::ops::Div<f64> for PropelledState<S> {
    type Output = Self;
    #[inline(always)]
    fn div(self, n: f64) -> Self {
        PropelledState {
            body: self.body / n,
            surge: self.surge / n,
        }
    }
}

impl<S: Vector> Vector for PropelledState<S> {
    const DIM: usize = S::DIM + SurgeState::DIM;
    /// The body's: the speed is recorded as the applied speed, and the
    /// distance run is the step's own account.
    const RECORDED: usize = S::RECORDED;

    #[inline(always)]
    fn zip(a: &Self, b: &Self, f: impl Fn(Component, f64, f64) -> f64) -> Self {
        PropelledState {
            body: S::zip(&a.body, &b.body, &f),
            surge: SurgeState::zip(&a.surge, &b.surge, &f),
        }
    }

    fn visit(&self, f: &mut dyn FnMut(Component, f64)) {
        self.body.visit(f);
        self.surge.visit(f);
    }

    #[inline]
    fn is_finite(&self) -> bool {
        self.body.is_finite() && self.surge.is_finite()
    }
}

impl<S: State> State for PropelledState<S> {
    #[inline]
    fn pose(&self) -> Pose {
        self.body.pose()
    }
}

/// A body model `M` whose speed may be a state driven by thrust: with a
/// [`Surge`], `d/dt [body, u, run] = [f_body(body, rudder, u), du/dt, u]`
/// under the thrust its speed controller sets for the step; without one,
/// the body's speed is set directly, as the appendix does.
#[derive(Debug, Clone, PartialEq)]
pub struct Propelled<M> {
    /// The body.
    pub body: M,
    /// Its surge model and speed controller (None: speed set directly).
    pub surge: Option<Surge>,
    /// The thrust of the step under way, N.
    thrust_n: f64,
    /// The thrust's work over the last step, J.
    work_j: f64,
}

impl<M> Propelled<M> {
    /// `body` with propulsion by `surge` (None: its speed set directly).
    pub fn new(body: M, surge: Option<Surge>) -> Propelled<M> {
        Propelled {
            body,
            surge,
            thrust_n: 0.0,
            work_j: f64::NAN,
        }
    }

    /// The state of `body` at `body_state` moving at `u_mps`.
    pub fn state<S>(body_state: S, u_mps: f64) -> PropelledState<S> {
        PropelledState {
            body: body_state,
            surge: SurgeState { u_mps, run_m: 0.0 },
        }
    }
}

impl<M> Model for Propelled<M>
where
    M: Model,
    M::Input: SpeedInput,
{
    type State = PropelledState<M::State>;
    type Input = M::Input;

    fn initial_state(&self, start: &Start) -> Self::State {
        Propelled::<M>::state(self.body.initial_state(start), start.u_mps)
    }

    #[inline]
    fn actuate(&mut self, command: &Command, s: &Self::State) -> M::Input {
        let input = self.body.actuate(command, &s.body);
        match &self.surge {
            Some(surge) => {
                let u = s.surge.u_mps;
                self.thrust_n = surge.thrust(input.speed_mps(), u);
                input.with_speed(u)
            }
            None => input,
        }
    }

    #[inline]
    fn derivative(
        &self,
        s: &Self::State,
        pose: &Pose,
        input: &M::Input,
        current_mps: (f64, f64),
    ) -> Self::State {
        match &self.surge {
            Some(surge) => {
                let u = s.surge.u_mps;
                let body_input = input.with_speed(u);
                PropelledState {
                    body: self
                        .body
                        .derivative(&s.body, pose, &body_input, current_mps),
                    surge: SurgeState {
                        u_mps: surge.accel(self.thrust_n, u),
                        run_m: u,
                    },
                }
            }
            None => PropelledState {
                body: self.body.derivative(&s.body, pose, input, current_mps),
                surge: SurgeState::default(),
            },
        }
    }

    #[inline]
    fn velocity_over_ground(
        &self,
        s: &Self::State,
        pose: &Pose,
        input: &M::Input,
        current_mps: (f64, f64),
    ) -> (f64, f64) {
        let input = match self.surge {
            Some(_) => input.with_speed(s.surge.u_mps),
            None => *input,
        };
        self.body
            .velocity_over_ground(&s.body, pose, &input, current_mps)
    }

    /// The thrust's work over the step: the thrust times the distance run,
    /// which then starts again from 0.
    #[inline]
    fn settle(&mut self, s: &mut Self::State) {
        self.body.settle(&mut s.body);
        if self.surge.is_some() {
            self.work_j = self.thrust_n * s.surge.run_m;
            s.surge.run_m = 0.0;
        }
    }

    #[inline]
    fn applied(&self, input: &M::Input, s: &Self::State) -> Applied {
        let body = self.body.applied(input, &s.body);
        match self.surge {
            Some(_) => Applied {
                thrust_n: self.thrust_n,
                thrust_work_j: self.work_j,
                ..body
            },
            None => body,
        }
    }

    fn actuators(&self) -> ActuatorInfo {
        let body = self.body.actuators();
        match self.surge {
            Some(surge) => ActuatorInfo {
                propulsion: true,
                surge,
                ..body
            },
            None => body,
        }
    }

    fn is_physical(&self) -> bool {
        self.surge.is_some() || self.body.is_physical()
    }

    #[inline]
    fn speed_state_mps(&self, s: &Self::State) -> Option<f64> {
        self.surge.map(|_| s.surge.u_mps)
    }

    fn heading_plant(&self) -> (Matrix3<f64>, Vector3<f64>) {
        self.body.heading_plant()
    }

    fn depth_plant(&self) -> Option<(Matrix4<f64>, Vector4<f64>)> {
        self.body.depth_plant()
    }

    #[inline]
    fn admits(&self, s: &Self::State) -> bool {
        self.body.admits(&s.body) && (self.surge.is_none() || s.surge.u_mps.is_finite())
    }

    fn breach(&self, s: &Self::State) -> Option<Breach> {
        self.body.breach(&s.body).or_else(|| {
            (self.surge.is_some() && !s.surge.u_mps.is_finite()).then_some(Breach::NonFinite {
                quantity: "u_mps",
                value: s.surge.u_mps,
            })
        })
    }
}
