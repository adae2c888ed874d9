//! The thesis's vehicle, `kind = "linear"` (the default): REMUS 100's
//! linear steering model built from its coefficients ([`SteeringParams`],
//! thesis Ch. II), with the vertical plane ([`VerticalModel`]) when the
//! scenario has depth tables, and surge driven by thrust ([`Propelled`]) for
//! the vehicles with `[propulsion]`.
//!
//! A world's vehicles share one model type, so the kind picks it from what
//! they need: [`Steering`] or [`SteeringDepth`], inside [`Propelled`] when
//! some vehicle has propulsion (the others' speed then stays set directly).

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use super::depth::SteeringDepth;
use super::dynamics::Model;
use super::horizontal::Steering;
use super::kind::{Assemble, ModelKind, Parts};
use super::propelled::Propelled;
use super::propulsion::Surge;
use super::remus::SteeringParams;
use super::steering::SteeringModel;
use super::surface::Surface;
use super::vertical::{VerticalChoice, VerticalModel};

/// The thesis's linear vehicle model (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct Linear;

impl ModelKind for Linear {
    const NAME: &'static str = "linear";
    const SUMMARY: &'static str = "REMUS 100's linear steering model from its coefficients (thesis Ch. II), with the vertical plane when the scenario has depth tables";
    type Params = SteeringParams;

    fn check(p: &SteeringParams) -> Result<(), (String, String)> {
        p.validate().map_err(|(k, m)| (k.to_string(), m))
    }

    fn mass_kg(p: &SteeringParams) -> f64 {
        p.mass_kg()
    }

    fn heading_plant(p: &SteeringParams) -> Result<(Matrix3<f64>, Vector3<f64>), String> {
        let m = SteeringModel::new(*p)?;
        Ok((m.a, m.b))
    }

    fn depth_plant(
        p: &SteeringParams,
        vertical: &VerticalChoice,
    ) -> Result<(Matrix4<f64>, Vector4<f64>), String> {
        let v = VerticalModel::new(vertical.params(p))?;
        Ok((v.a, v.b))
    }

    fn assemble<A: Assemble>(
        vehicles: &[Parts<'_, SteeringParams>],
        to: A,
    ) -> Result<A::Out, (usize, String)> {
        let vertical = vehicles.iter().any(|p| p.vertical.is_some());
        let propelled = vehicles.iter().any(|p| p.propulsion.is_some());
        let flat = |i: usize, p: &Parts<'_, SteeringParams>| {
            let plant = SteeringModel::new(*p.params).map_err(|m| (i, m))?;
            Ok(Steering::new(plant, p.rudder))
        };
        let deep = |i: usize, p: &Parts<'_, SteeringParams>| {
            let steering = SteeringModel::new(*p.params).map_err(|m| (i, m))?;
            let choice = p.vertical.unwrap_or_default();
            let vertical = VerticalModel::new(choice.params(p.params)).map_err(|m| (i, m))?;
            Ok(SteeringDepth {
                steering,
                vertical,
                rudder: p.rudder,
                stern: p.stern.unwrap_or(Surface::ideal(f64::INFINITY)),
            })
        };
        match (vertical, propelled) {
            (false, false) => Ok(to.world(each(vehicles, flat)?)),
            (false, true) => Ok(to.world(each(vehicles, propel(flat))?)),
            (true, false) => Ok(to.world(each(vehicles, deep)?)),
            (true, true) => Ok(to.world(each(vehicles, propel(deep))?)),
        }
    }
}

/// Every vehicle's model by `make`, in order.
fn each<'a, M>(
    vehicles: &[Parts<'a, SteeringParams>],
    make: impl Fn(usize, &Parts<'a, SteeringParams>) -> Result<M, (usize, String)>,
) -> Result<Vec<M>, (usize, String)> {
    vehicles
        .iter()
        .enumerate()
        .map(|(i, p)| make(i, p))
        .collect()
}

/// `make`'s body inside [`Propelled`], with the vehicle's surge when it has
/// propulsion.
fn propel<'a, M: Model>(
    make: impl Fn(usize, &Parts<'a, SteeringParams>) -> Result<M, (usize, String)>,
) -> impl Fn(usize, &Parts<'a, SteeringParams>) -> Result<Propelled<M>, (usize, String)> {
    move |i, p| {
        let surge = p
            .propulsion
            .map(|prop| Surge::new(&prop, p.params.mass_kg()));
        Ok(Propelled::new(make(i, p)?, surge))
    }
}
