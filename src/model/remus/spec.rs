//! `[vehicles.NAME.model]` as a scenario writes it: a coefficient set, then
//! any key given replacing the set's value.

use serde::Deserialize;

use super::{MassMatrix, SpeedDependence, SteeringParams, SteeringSet, THESIS_SPEED_MPS};

/// Every key optional; [`From`] resolves them on the chosen set.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SteeringSpec {
    coefficients: Option<SteeringSet>,
    weight_n: Option<f64>,
    gravity_mps2: Option<f64>,
    inertia_z_kgm2: Option<f64>,
    speed_mps: Option<f64>,
    y_vdot: Option<f64>,
    y_rdot: Option<f64>,
    n_vdot: Option<f64>,
    n_rdot: Option<f64>,
    y_v: Option<f64>,
    y_r: Option<f64>,
    n_v: Option<f64>,
    n_r: Option<f64>,
    y_delta: Option<f64>,
    n_delta: Option<f64>,
    delta_divisor: Option<f64>,
    mass_matrix: Option<MassMatrix>,
    speed_dependence: Option<SpeedDependence>,
}

impl From<SteeringSpec> for SteeringParams {
    /// The set (the thesis's unless named) at `speed_mps` (1.543 m/s unless
    /// given), then each key given in place of the set's value.
    fn from(s: SteeringSpec) -> SteeringParams {
        let set = s.coefficients.unwrap_or_default();
        let b = set.params(s.speed_mps.unwrap_or(THESIS_SPEED_MPS));
        SteeringParams {
            coefficients: set,
            weight_n: s.weight_n.unwrap_or(b.weight_n),
            gravity_mps2: s.gravity_mps2.unwrap_or(b.gravity_mps2),
            inertia_z_kgm2: s.inertia_z_kgm2.unwrap_or(b.inertia_z_kgm2),
            speed_mps: s.speed_mps.unwrap_or(b.speed_mps),
            y_vdot: s.y_vdot.unwrap_or(b.y_vdot),
            y_rdot: s.y_rdot.unwrap_or(b.y_rdot),
            n_vdot: s.n_vdot.unwrap_or(b.n_vdot),
            n_rdot: s.n_rdot.unwrap_or(b.n_rdot),
            y_v: s.y_v.unwrap_or(b.y_v),
            y_r: s.y_r.unwrap_or(b.y_r),
            n_v: s.n_v.unwrap_or(b.n_v),
            n_r: s.n_r.unwrap_or(b.n_r),
            y_delta: s.y_delta.unwrap_or(b.y_delta),
            n_delta: s.n_delta.unwrap_or(b.n_delta),
            delta_divisor: s.delta_divisor.unwrap_or(b.delta_divisor),
            mass_matrix: s.mass_matrix.unwrap_or(b.mass_matrix),
            speed_dependence: s.speed_dependence.unwrap_or(b.speed_dependence),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(text: &str) -> SteeringParams {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn no_keys_and_the_thesis_set_are_the_appendix() {
        assert_eq!(model(""), SteeringParams::REMUS100);
        assert_eq!(model("coefficients = \"thesis\""), SteeringParams::REMUS100);
        assert!(SteeringParams::REMUS100.replaced().is_empty());
    }

    #[test]
    fn prestero_is_his_set_linearised_at_the_model_speed() {
        let p = model("coefficients = \"prestero\"");
        assert_eq!(p, SteeringParams::prestero_at(THESIS_SPEED_MPS));
        // By hand at 1.543 m/s: Y_v = -28.6 U, N_r = -2.0 U, Y_delta = 9.64 U^2.
        assert!((p.y_v - -44.1298).abs() < 1e-12);
        assert!((p.n_r - -3.086).abs() < 1e-12);
        assert!((p.y_delta - 22.95138436).abs() < 1e-12);
        assert_eq!(p.delta_divisor, 1.0);
        assert!(p.replaced().is_empty());
        let q = model("coefficients = \"prestero\"\nspeed_mps = 2.0");
        assert_eq!(q, SteeringParams::prestero_at(2.0));
        assert_eq!((q.n_v, q.n_delta), (-48.0, -6.15 * 4.0));
    }

    #[test]
    fn keys_given_replace_the_sets_values() {
        let p = model("coefficients = \"prestero\"\nn_r = -6.87\nmass_matrix = \"diagonal\"");
        let want = SteeringParams {
            n_r: -6.87,
            mass_matrix: MassMatrix::Diagonal,
            ..SteeringParams::prestero_at(THESIS_SPEED_MPS)
        };
        assert_eq!(p, want);
        assert_eq!(p.replaced(), ["n_r", "mass_matrix"]);
        let t = model("y_v = -50.0");
        assert_eq!(t.coefficients, SteeringSet::Thesis);
        assert_eq!(t.replaced(), ["y_v"]);
    }

    #[test]
    fn the_resolved_model_reads_back_as_itself() {
        for p in [
            model("coefficients = \"prestero\"\nspeed_mps = 1.8\ny_r = 3.0"),
            model("n_v = -5.0"),
        ] {
            let text = toml::to_string(&p).unwrap();
            assert_eq!(model(&text), p, "{text}");
        }
    }

    #[test]
    fn an_unknown_set_is_refused() {
        let e = toml::from_str::<SteeringParams>("coefficients = \"fossen\"").unwrap_err();
        assert!(
            e.message().contains("unknown variant `fossen`")
                && e.message().contains("expected `thesis` or `prestero`"),
            "{e}"
        );
    }
}
