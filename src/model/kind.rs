//! Kinds of vehicle model a scenario can name (`[vehicles.NAME.model] kind =
//! "..."`): each one a [`ModelKind`], its parameters a serde type, its
//! vehicles' [`Model`]s made from them. The kinds are listed once, in
//! [`models!`](crate::models) (`model/mod.rs`); the scenario builder reaches
//! a kind by its name through [`with_kind`] and needs nothing else of it, so a
//! kind added there runs everywhere a world runs.

use std::fmt::Debug;

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::dynamics::Model;
use super::propulsion::PropulsionParams;
use super::surface::Surface;
use super::vertical::VerticalChoice;

/// What the scenario builder has made ready for one vehicle's model: its
/// parameters, and the actuators and propulsion its scenario entry gives.
#[derive(Debug, Clone, Copy)]
pub struct Parts<'a, P> {
    /// The model's parameters.
    pub params: &'a P,
    /// The rudder: its limit (the vehicle's control law's), and its servo
    /// with `[actuators]`.
    pub rudder: Surface,
    /// The stern planes, for a vehicle with a vertical plane (its depth
    /// autopilot's limit, a servo with `[actuators]`).
    pub stern: Option<Surface>,
    /// The vertical plane's coefficients, for a vehicle with one.
    pub vertical: Option<VerticalChoice>,
    /// Propulsion (`[propulsion]`: speed a state driven by thrust).
    pub propulsion: Option<PropulsionParams>,
}

/// What a kind hands its vehicles' models to: the scenario builder, which
/// makes the world of them.
pub trait Assemble {
    /// What it makes.
    type Out;
    /// The world of these models, one per vehicle in order, all of type `M`.
    fn world<M: Model>(self, models: Vec<M>) -> Self::Out;
}

/// A kind of vehicle model.
pub trait ModelKind: 'static {
    /// The name a scenario gives it (`kind = "..."`).
    const NAME: &'static str;
    /// One line on what it is.
    const SUMMARY: &'static str;
    /// Its parameters: the keys of `[vehicles.NAME.model]` besides `kind`,
    /// every one defaulted.
    type Params: Serialize + DeserializeOwned + Default + Clone + PartialEq + Debug + Send + Sync;

    /// The parameters' own checks: the key under the model table and what is
    /// wrong.
    fn check(params: &Self::Params) -> Result<(), (String, String)>;

    /// The mass the surge equation accelerates, kg (with `[propulsion]`).
    fn mass_kg(params: &Self::Params) -> f64;

    /// The linear steering plant on `[v, r, psi]` the heading autopilots are
    /// designed on ([`Model::heading_plant`], before the vehicle's actuators
    /// are known; its sway row, column and input zero for a model without
    /// sway).
    fn heading_plant(params: &Self::Params) -> Result<(Matrix3<f64>, Vector3<f64>), String>;

    /// The linear vertical plant on `[w, q, theta, z]` the depth autopilot is
    /// designed on, from the depth table's coefficients `vertical`; an error
    /// for a kind without a vertical plane.
    fn depth_plant(
        params: &Self::Params,
        vertical: &VerticalChoice,
    ) -> Result<(Matrix4<f64>, Vector4<f64>), String>;

    /// The vehicles' models, handed to `to` (which builds the world). The
    /// error names the vehicle (its index) and what is wrong.
    fn assemble<A: Assemble>(
        vehicles: &[Parts<'_, Self::Params>],
        to: A,
    ) -> Result<A::Out, (usize, String)>;
}

/// What is done with a kind once its name is known (the scenario builder's
/// checks and its build, generic over the kind).
pub trait KindVisitor {
    /// What it gives.
    type Out;
    /// Does it for kind `K`.
    fn visit<K: ModelKind>(self) -> Self::Out;
}

/// Lists the model kinds: the one place a kind is registered. Each entry is
/// `module::Kind`: the macro declares the module (the file
/// `src/model/module.rs`) and re-exports the kind from `model`, and
/// generates [`with_kind`], [`KINDS`] and [`DEFAULT_KIND`] (the first
/// listed).
#[macro_export]
macro_rules! models {
    ($first_mod:ident :: $first:ident $(, $module:ident :: $kind:ident)* $(,)?) => {
        pub mod $first_mod;
        pub use $first_mod::$first;
        $(
            pub mod $module;
            pub use $module::$kind;
        )*

        /// The kinds' names, the default first.
        pub const KINDS: &[(&str, &str)] = &[
            (<$first as $crate::model::ModelKind>::NAME, <$first as $crate::model::ModelKind>::SUMMARY),
            $( (<$kind as $crate::model::ModelKind>::NAME, <$kind as $crate::model::ModelKind>::SUMMARY), )*
        ];

        /// The kind a vehicle has when its model names none.
        pub const DEFAULT_KIND: &str = <$first as $crate::model::ModelKind>::NAME;

        /// `v` done for the kind named `name` (None: no kind has that name).
        pub fn with_kind<V: $crate::model::KindVisitor>(name: &str, v: V) -> Option<V::Out> {
            if name == <$first as $crate::model::ModelKind>::NAME {
                return Some(v.visit::<$first>());
            }
            $( if name == <$kind as $crate::model::ModelKind>::NAME {
                return Some(v.visit::<$kind>());
            } )*
            None
        }
    };
}
