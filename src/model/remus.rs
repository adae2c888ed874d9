//! REMUS 100 steering parameters (thesis Table 2 and Appendix A).
//!
//! Coefficients are dimensional, from the MIT REMUS thesis (Prestero 2001) as the
//! appendix lists them; Y_delta and N_delta are divided by 3.5 "to align with
//! experimental data" (appendix comment).

use serde::{Deserialize, Serialize};

/// The thesis's speed, m/s: the appendix's `Uo`, REMUS 100's linearisation
/// speed V, the leader's mission speed and the follower's nominal speed (3 knots).
pub const THESIS_SPEED_MPS: f64 = 1.543;

/// Which mass matrix the model is built with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MassMatrix {
    /// `MM = [m - Yvdot, -Yrdot; -Nvdot, Iz - Nrdot]`, as the appendix codes it.
    #[default]
    Coupled,
    /// The thesis text's Eq. 29, which drops the added-mass cross terms.
    Diagonal,
}

/// How the hydrodynamic terms depend on the vehicle's actual speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedDependence {
    /// A and B built once at the linearisation speed and used at any speed
    /// (the appendix: the follower uses the leader's model whatever its speed).
    #[default]
    Fixed,
    /// Damping and Coriolis terms scale with U/V, rudder terms with (U/V)^2,
    /// the standard dependence of dimensional linear coefficients on speed.
    Scaled,
}

/// Which published set a vehicle's steering coefficients start from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteeringSet {
    /// The thesis's Table 2 and appendix ([`SteeringParams::REMUS100`]).
    #[default]
    Thesis,
    /// Prestero 2001's horizontal plane linearised at the model's speed
    /// ([`SteeringParams::prestero_at`]).
    Prestero,
}

impl SteeringSet {
    /// The set's parameters for a model linearised at `speed_mps`: the
    /// thesis's as the appendix gives them (built at 1.543 m/s; the speed
    /// is left for the caller to set), Prestero's linearised at `speed_mps`.
    pub fn params(self, speed_mps: f64) -> SteeringParams {
        match self {
            SteeringSet::Thesis => SteeringParams::REMUS100,
            SteeringSet::Prestero => SteeringParams::prestero_at(speed_mps),
        }
    }
}

/// A vehicle's horizontal-plane parameters, SI units throughout.
///
/// In a scenario (`[vehicles.NAME.model]`) `coefficients` picks the set
/// ([`SteeringSet`], the thesis's by default), linearised at `speed_mps` when
/// it is Prestero's (the key's value, else 1.543 m/s); then every other key
/// given replaces the set's value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "spec::SteeringSpec")]
pub struct SteeringParams {
    /// The set the coefficients were taken from before any key replaced one.
    pub coefficients: SteeringSet,
    /// Weight W, N (appendix: 2.99e2).
    pub weight_n: f64,
    /// Gravity g, m/s^2 (9.81); mass m = W/g.
    pub gravity_mps2: f64,
    /// Yaw moment of inertia Iz, kg m^2 (appendix: 3.45, "from MIT thesis").
    pub inertia_z_kgm2: f64,
    /// Speed V the model is linearised at, m/s (appendix: 1.543).
    pub speed_mps: f64,
    /// Added mass Y_vdot, kg (-35.5).
    pub y_vdot: f64,
    /// Added mass Y_rdot, kg m (1.93).
    pub y_rdot: f64,
    /// Added inertia N_vdot, kg m (1.93).
    pub n_vdot: f64,
    /// Added inertia N_rdot, kg m^2 (-4.88).
    pub n_rdot: f64,
    /// Sway damping Y_v, kg/s (-66.6).
    pub y_v: f64,
    /// Sway-yaw coupling Y_r, kg m/s (2.2).
    pub y_r: f64,
    /// Yaw-sway coupling N_v, kg m/s (-4.47).
    pub n_v: f64,
    /// Yaw damping N_r, kg m^2/s (-6.87).
    pub n_r: f64,
    /// Rudder sway force Y_delta before the divisor, N/rad (50.6).
    pub y_delta: f64,
    /// Rudder yaw moment N_delta before the divisor, N m/rad (-34.6).
    pub n_delta: f64,
    /// Divisor applied to Y_delta and N_delta (appendix: 3.5).
    pub delta_divisor: f64,
    /// Mass matrix form.
    pub mass_matrix: MassMatrix,
    /// Speed dependence of the coefficients.
    pub speed_dependence: SpeedDependence,
}

impl SteeringParams {
    /// REMUS 100 as the thesis appendix defines it.
    pub const REMUS100: SteeringParams = SteeringParams {
        coefficients: SteeringSet::Thesis,
        weight_n: 2.99e02,
        gravity_mps2: 9.81,
        inertia_z_kgm2: 3.45,
        speed_mps: THESIS_SPEED_MPS,
        y_vdot: -3.55e01,
        y_rdot: 1.93,
        n_vdot: 1.93,
        n_rdot: -4.88,
        y_v: -6.66e01,
        y_r: 2.2,
        n_v: -4.47,
        n_r: -6.87,
        y_delta: 5.06e01,
        n_delta: -3.46e01,
        delta_divisor: 3.5,
        mass_matrix: MassMatrix::Coupled,
        speed_dependence: SpeedDependence::Fixed,
    };

    /// Prestero's REMUS 100 horizontal plane (Prestero 2001, MIT/WHOI MS
    /// thesis; the same values as public code built on it), linearised at
    /// U = 1.543 m/s as the thesis set is: `Y_v = Y_uv U` (Y_uv -28.6),
    /// `Y_r = Y_ur U` (5.22), `N_v = N_uv U` (-24.0), `N_r = N_ur U` (-2.0),
    /// `Y_delta = Y_uudr U^2` (9.64), `N_delta = N_uudr U^2` (-6.15), no divisor;
    /// the added masses are the thesis's (his).
    pub const PRESTERO: SteeringParams = SteeringParams::prestero_at(THESIS_SPEED_MPS);

    /// Prestero's horizontal set linearised at `u` m/s.
    pub const fn prestero_at(u: f64) -> SteeringParams {
        SteeringParams {
            coefficients: SteeringSet::Prestero,
            speed_mps: u,
            y_v: -2.86e1 * u,
            y_r: 5.22 * u,
            n_v: -2.40e1 * u,
            n_r: -2.0 * u,
            y_delta: 9.64 * u * u,
            n_delta: -6.15 * u * u,
            delta_divisor: 1.0,
            ..SteeringParams::REMUS100
        }
    }

    /// Mass m = W / g, kg.
    pub fn mass_kg(&self) -> f64 {
        self.weight_n / self.gravity_mps2
    }

    /// The numeric fields, by key.
    pub fn numbers(&self) -> [(&'static str, f64); 15] {
        [
            ("weight_n", self.weight_n),
            ("gravity_mps2", self.gravity_mps2),
            ("inertia_z_kgm2", self.inertia_z_kgm2),
            ("speed_mps", self.speed_mps),
            ("y_vdot", self.y_vdot),
            ("y_rdot", self.y_rdot),
            ("n_vdot", self.n_vdot),
            ("n_rdot", self.n_rdot),
            ("y_v", self.y_v),
            ("y_r", self.y_r),
            ("n_v", self.n_v),
            ("n_r", self.n_r),
            ("y_delta", self.y_delta),
            ("n_delta", self.n_delta),
            ("delta_divisor", self.delta_divisor),
        ]
    }

    /// The keys whose values differ from those of the set the coefficients
    /// were taken from (at this model's speed).
    pub fn replaced(&self) -> Vec<&'static str> {
        let base = self.coefficients.params(self.speed_mps);
        let mut out: Vec<&'static str> = self
            .numbers()
            .iter()
            .zip(base.numbers())
            .filter(|(a, b)| a.1.to_bits() != b.1.to_bits())
            .map(|(a, _)| a.0)
            .collect();
        if self.mass_matrix != base.mass_matrix {
            out.push("mass_matrix");
        }
        if self.speed_dependence != base.speed_dependence {
            out.push("speed_dependence");
        }
        out
    }

    /// Checks physical sense; returns the offending field and why.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        for (k, v) in self.numbers() {
            if !v.is_finite() {
                return Err((k, format!("must be a finite number, got {v}")));
            }
        }
        for (k, v) in [
            ("weight_n", self.weight_n),
            ("gravity_mps2", self.gravity_mps2),
            ("inertia_z_kgm2", self.inertia_z_kgm2),
            ("speed_mps", self.speed_mps),
        ] {
            if v <= 0.0 {
                return Err((k, format!("must be positive, got {v}")));
            }
        }
        if self.delta_divisor == 0.0 {
            return Err(("delta_divisor", "must not be zero".into()));
        }
        Ok(())
    }
}

impl Default for SteeringParams {
    fn default() -> Self {
        Self::REMUS100
    }
}

mod spec;
