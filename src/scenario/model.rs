//! A vehicle's model in a scenario: `[vehicles.NAME.model]`, its `kind`
//! naming a registered model kind ([`model::KINDS`](crate::model::KINDS);
//! the thesis's `linear` when absent) and its other keys the kind's
//! parameters, read by the kind's own serde type.
//!
//! ```toml
//! [vehicles.leader.model]
//! kind = "linear"              # the default
//! coefficients = "prestero"    # a key of the linear kind's parameters
//! ```
//!
//! Every vehicle of a scenario has the same kind (a world steps one model
//! type). Once loaded, the table holds every parameter the kind resolved, so
//! the run directory's `scenario.toml` says what was run.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::{self, KindVisitor, ModelKind, SteeringParams};

use super::error::{ErrorKind, Invalid};
use super::{Scenario, VehicleSpec};

/// `[vehicles.NAME.model]` as written: the kind, and its parameters.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelSpec {
    /// The kind's name (absent: [`model::DEFAULT_KIND`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    /// The kind's parameters.
    #[serde(flatten)]
    pub params: toml::Table,
}

impl ModelSpec {
    /// The kind's name.
    pub fn kind(&self) -> &str {
        self.kind.as_deref().unwrap_or(model::DEFAULT_KIND)
    }

    /// The parameters as kind `K` reads them; an error names the key under
    /// `at` (the model table's path).
    pub fn params<K: ModelKind>(&self, at: &str) -> Result<K::Params, Invalid> {
        let value = toml::Value::Table(self.params.clone());
        serde_path_to_error::deserialize::<_, K::Params>(value).map_err(|e| {
            let path = e.path().to_string();
            let key = if path == "." || path.is_empty() {
                at.to_string()
            } else {
                format!("{at}.{path}")
            };
            Invalid::at(
                key,
                ErrorKind::Parse {
                    message: e.into_inner().message().to_string(),
                },
            )
        })
    }

    /// A model table of kind `kind` with its defaults.
    pub fn of_kind(kind: &str) -> ModelSpec {
        ModelSpec {
            kind: (kind != model::DEFAULT_KIND).then(|| kind.to_string()),
            params: toml::Table::new(),
        }
    }
}

impl Scenario {
    /// The model kind of the scenario's vehicles (validated: they share one).
    pub fn model_kind(&self) -> &str {
        self.vehicles
            .values()
            .next()
            .map_or(model::DEFAULT_KIND, |v| v.model.kind())
    }

    /// The model checks: a known kind, the same for every vehicle, parameters
    /// the kind reads and accepts.
    pub(super) fn check_models(&self) -> Result<(), Invalid> {
        let kind = self.model_kind().to_string();
        for (name, v) in &self.vehicles {
            let k = v.model.kind();
            if model::with_kind(k, Known).is_none() {
                let known: Vec<&str> = model::KINDS.iter().map(|(n, _)| *n).collect();
                return Err(Invalid::new(
                    format!("vehicles.{name}.model.kind"),
                    format!(
                        "unknown model kind `{k}`, expected one of: {}",
                        known.join(", ")
                    ),
                ));
            }
            if k != kind {
                let first = self.vehicles.keys().next().map_or("", String::as_str);
                return Err(Invalid::new(
                    format!("vehicles.{name}.model.kind"),
                    format!(
                        "every vehicle of a scenario has the same model kind: {first} has `{kind}`, this one `{k}`"
                    ),
                ));
            }
        }
        for (name, v) in &self.vehicles {
            v.model.resolved(&format!("vehicles.{name}.model"))?;
        }
        Ok(())
    }

    /// Every vehicle's model table resolved to every parameter its kind has
    /// (after validation).
    pub(super) fn resolve_models(&mut self) -> Result<(), Invalid> {
        for (name, v) in self.vehicles.iter_mut() {
            v.model.params = v.model.resolved(&format!("vehicles.{name}.model"))?;
        }
        Ok(())
    }
}

impl ModelSpec {
    /// The parameters read and checked by the kind, written back as a table
    /// of all of them; an error names the key under `at`.
    fn resolved(&self, at: &str) -> Result<toml::Table, Invalid> {
        model::with_kind(self.kind(), Resolve { spec: self, at })
            .unwrap_or_else(|| Err(Invalid::new(format!("{at}.kind"), "unknown model kind")))
    }

    /// The mass the surge equation accelerates, kg (None when the parameters
    /// do not read).
    pub fn mass_kg(&self) -> Option<f64> {
        model::with_kind(self.kind(), Mass(self)).flatten()
    }
}

/// Whether a kind is known.
struct Known;

impl KindVisitor for Known {
    type Out = ();
    fn visit<K: ModelKind>(self) {}
}

/// Reads, checks and writes back one model table's parameters.
struct Resolve<'a> {
    spec: &'a ModelSpec,
    at: &'a str,
}

impl KindVisitor for Resolve<'_> {
    type Out = Result<toml::Table, Invalid>;
    fn visit<K: ModelKind>(self) -> Result<toml::Table, Invalid> {
        let at = self.at;
        let p = self.spec.params::<K>(at)?;
        K::check(&p).map_err(|(key, message)| {
            Invalid::at(format!("{at}.{key}"), ErrorKind::Model { message })
        })?;
        toml::Table::try_from(&p)
            .map_err(|e| Invalid::new(at.to_string(), format!("cannot be written: {e}")))
    }
}

/// A model table's mass.
struct Mass<'a>(&'a ModelSpec);

impl KindVisitor for Mass<'_> {
    type Out = Option<f64>;
    fn visit<K: ModelKind>(self) -> Option<f64> {
        self.0.params::<K>("model").ok().map(|p| K::mass_kg(&p))
    }
}

/// A model table's heading plant.
struct Plant<'a>(&'a ModelSpec);

impl KindVisitor for Plant<'_> {
    type Out = Option<(Matrix3<f64>, Vector3<f64>)>;
    fn visit<K: ModelKind>(self) -> Self::Out {
        K::heading_plant(&self.0.params::<K>("model").ok()?).ok()
    }
}

impl VehicleSpec {
    /// The linear steering plant on `[v, r, psi]` its autopilots are
    /// designed on (None when its model does not read or build).
    pub fn heading_plant(&self) -> Option<(Matrix3<f64>, Vector3<f64>)> {
        model::with_kind(self.model.kind(), Plant(&self.model)).flatten()
    }

    /// The thesis's steering coefficients of a vehicle of the `linear` kind
    /// (None for another kind, or parameters that do not read).
    pub fn steering_params(&self) -> Option<SteeringParams> {
        (self.model.kind() == model::Linear::NAME)
            .then(|| self.model.params::<model::Linear>("model").ok())
            .flatten()
    }
}
