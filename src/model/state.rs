//! A model's state vector: named components the integrator adds, scales and
//! splits without knowing their names, and the pose it places the vehicle at.
//!
//! A state is written with [`state_vector!`](crate::state_vector), which
//! declares each component once (its name with its unit, and whether the
//! appendix's lagged Euler lags it) and derives the vector arithmetic, the
//! component list the record and the divergence report read, and the finite
//! test from that declaration.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul};

use super::pose::Pose;

/// One component of a state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Component {
    /// Its name, with its unit (`x_m`, `r_radps`).
    pub name: &'static str,
    /// Its unit (`m`, `rad/s`).
    pub unit: &'static str,
    /// Whether the appendix's lagged Euler advances it with the previous
    /// step's rate (thesis Appendix A: the steering dynamics `[v, r, psi]`);
    /// the scheme itself is [`Integrator::LaggedEuler`](crate::sim::Integrator).
    pub appendix_lag: bool,
}

/// A vector of named real components (see the module docs).
///
/// A rate (a state's time derivative) has the same type. `+`, `* h` and `/ n`
/// act component by component.
pub trait Vector:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + Add<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + 'static
{
    /// The number of components.
    const DIM: usize;

    /// How many of the leading components a run's record keeps: all of them
    /// unless some are a model's internal accounting (declared last).
    const RECORDED: usize = Self::DIM;

    /// `f(component, a_i, b_i)` for each component `i`.
    fn zip(a: &Self, b: &Self, f: impl Fn(Component, f64, f64) -> f64) -> Self;

    /// Calls `f` with each component and its value, in declaration order.
    fn visit(&self, f: &mut dyn FnMut(Component, f64));

    /// True when every component is finite.
    fn is_finite(&self) -> bool;

    /// Each component's name and value (a report's copy; not for the loop).
    fn components(&self) -> Vec<(&'static str, f64)> {
        let mut out = Vec::with_capacity(Self::DIM);
        self.visit(&mut |c, v| out.push((c.name, v)));
        out
    }

    /// The components' declarations, in order.
    fn declared() -> Vec<Component> {
        let mut out = Vec::with_capacity(Self::DIM);
        Self::default().visit(&mut |c, _| out.push(c));
        out
    }
}

/// A model's state: a [`Vector`] that places the vehicle.
pub trait State: Vector {
    /// The pose at this state (one cosine and sine of the heading).
    fn pose(&self) -> Pose;
}

/// Declares a state vector: a struct of named `f64` components, each marked
/// `lag` (the appendix's lagged Euler advances it with the last step's rate)
/// or `now` and given its unit, with its [`Vector`] implementation.
///
/// ```
/// shoal::state_vector! {
///     /// A point moving along a line.
///     pub struct Point {
///         /// Position, m.
///         x_m: now "m",
///         /// Velocity, m/s.
///         u_mps: lag "m/s",
///     }
/// }
/// use shoal::model::Vector;
/// assert_eq!(Point::DIM, 2);
/// assert_eq!(Point { x_m: 1.0, u_mps: 2.0 }.components(), [("x_m", 1.0), ("u_mps", 2.0)]);
/// ```
#[macro_export]
macro_rules! state_vector {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[$fmeta:meta])* $field:ident : $lag:ident $unit:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: f64, )+
        }

        impl $crate::model::Vector for $name {
            const DIM: usize = [$(stringify!($field)),+].len();

            #[inline(always)]
            fn zip(
                a: &Self,
                b: &Self,
                f: impl Fn($crate::model::Component, f64, f64) -> f64,
            ) -> Self {
                $name {
                    $( $field: f(
                        $crate::model::Component {
                            name: stringify!($field),
                            unit: $unit,
                            appendix_lag: $crate::state_vector!(@lag $lag),
                        },
                        a.$field,
                        b.$field,
                    ), )+
                }
            }

            fn visit(&self, f: &mut dyn FnMut($crate::model::Component, f64)) {
                $( f(
                    $crate::model::Component {
                        name: stringify!($field),
                        unit: $unit,
                        appendix_lag: $crate::state_vector!(@lag $lag),
                    },
                    self.$field,
                ); )+
            }

            #[inline]
            fn is_finite(&self) -> bool {
                true $( && self.$field.is_finite() )+
            }
        }

        impl ::std::ops::Add for $name {
            type Output = $name;
            #[inline(always)]
            fn add(self, o: $name) -> $name {
                $name { $( $field: self.$field + o.$field, )+ }
            }
        }

        impl ::std::ops::Mul<f64> for $name {
            type Output = $name;
            #[inline(always)]
            fn mul(self, h: f64) -> $name {
                $name { $( $field: self.$field * h, )+ }
            }
        }

        impl ::std::ops::Div<f64> for $name {
            type Output = $name;
            #[inline(always)]
            fn div(self, n: f64) -> $name {
                $name { $( $field: self.$field / n, )+ }
            }
        }
    };
    (@lag lag) => { true };
    (@lag now) => { false };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::state_vector! {
        /// A test vector.
        pub struct Two {
            /// First.
            a_m: now "m",
            /// Second.
            b_mps: lag "m/s",
        }
    }

    #[test]
    fn the_declaration_gives_the_arithmetic_and_the_components() {
        let x = Two {
            a_m: 1.0,
            b_mps: 2.0,
        };
        let y = Two {
            a_m: 0.5,
            b_mps: -4.0,
        };
        assert_eq!(
            x + y,
            Two {
                a_m: 1.5,
                b_mps: -2.0
            }
        );
        assert_eq!(
            x * 2.0,
            Two {
                a_m: 2.0,
                b_mps: 4.0
            }
        );
        assert_eq!(
            x / 2.0,
            Two {
                a_m: 0.5,
                b_mps: 1.0
            }
        );
        assert_eq!(Two::DIM, 2);
        assert_eq!(
            Two::declared(),
            [
                Component {
                    name: "a_m",
                    unit: "m",
                    appendix_lag: false
                },
                Component {
                    name: "b_mps",
                    unit: "m/s",
                    appendix_lag: true
                }
            ]
        );
        let lagged = Two::zip(
            &x,
            &y,
            |c, now, before| {
                if c.appendix_lag { before } else { now }
            },
        );
        assert_eq!(
            lagged,
            Two {
                a_m: 1.0,
                b_mps: -4.0
            }
        );
        assert!(x.is_finite());
        assert!(
            !Two {
                a_m: f64::NAN,
                b_mps: 0.0
            }
            .is_finite()
        );
    }
}
