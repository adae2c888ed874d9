//! The gate sensor path must stay bit-exact with the appendix: the `thesis` and
//! `thesis-current` presets against the Octave golden traces (positions within
//! 1e-9 m, every step), after the FLS and tracker were added beside it.

mod common;

use common::TraceRow;

fn run(preset: &str) -> Vec<TraceRow> {
    common::rows(&common::run(&common::preset(preset, &[])))
}

fn check(preset: &str, golden: &str) {
    let rows = run(preset);
    let lines: Vec<&str> = golden.lines().skip(1).collect();
    assert_eq!(rows.len(), 2 * lines.len(), "{preset}: step count");
    for (k, line) in lines.iter().enumerate() {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (l, fo) = (&rows[2 * k], &rows[2 * k + 1]);
        for (got, want) in [
            (l.state.x_m, f[2]),
            (l.state.y_m, f[3]),
            (fo.state.x_m, f[9]),
            (fo.state.y_m, f[10]),
            (fo.telemetry.range_m, f[16]),
        ] {
            assert!(
                (got - want).abs() < 1e-9,
                "{preset} step {}: {got} vs {want}",
                k + 1
            );
        }
        assert_eq!(fo.telemetry.contact.as_str(), "direct");
        assert!(fo.telemetry.range_meas_m.is_nan() && fo.telemetry.range_est_m.is_nan());
    }
}

#[test]
fn thesis_matches_octave() {
    check("thesis", include_str!("data/appendix/no_current.csv"));
}

#[test]
fn thesis_current_matches_octave() {
    check(
        "thesis-current",
        include_str!("data/appendix/current_0.2_north.csv"),
    );
}
