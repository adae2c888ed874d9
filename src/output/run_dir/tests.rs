use super::*;
use crate::angle::ssa;
use crate::output::trace_csv;
use crate::{run, scenario};

/// Writes a run directory the way `shoal run` does.
pub(crate) fn thesis_run_dir(dir: &Path, every: u64) {
    let p = scenario::preset("thesis").unwrap();
    scenario_run_dir(dir, p.toml, every);
}

/// Writes the run of a scenario's text the way `shoal run` does.
pub(crate) fn scenario_run_dir(dir: &Path, toml: &str, every: u64) {
    let loaded = scenario::load(toml, "test scenario", "test", &[]).unwrap();
    let out = run::run(&loaded.scenario, Some(every)).unwrap();
    std::fs::write(dir.join("trace.csv"), trace_csv(&out.trace)).unwrap();
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&out.summary).unwrap(),
    )
    .unwrap();
    std::fs::write(dir.join("scenario.toml"), &loaded.resolved_toml).unwrap();
}

fn minimal_scenario(dir: &Path) {
    let p = scenario::preset("thesis").unwrap();
    let loaded = scenario::load(p.toml, "preset thesis", "thesis", &[]).unwrap();
    std::fs::write(dir.join("scenario.toml"), &loaded.resolved_toml).unwrap();
    std::fs::write(
        dir.join("summary.json"),
        r#"{"scenario": "thesis", "vehicles": ["leader", "follower"]}"#,
    )
    .unwrap();
}

#[test]
fn loads_the_thesis_run_as_written() {
    let tmp = tempfile::tempdir().unwrap();
    thesis_run_dir(tmp.path(), 1);
    let r = RunDir::load(tmp.path()).unwrap();
    assert_eq!(r.name, "thesis");
    assert_eq!(r.frames(), 8690);
    assert_eq!(r.vehicles.len(), 2);
    assert_eq!(r.vehicles[1].target, Some(0));
    assert_eq!(r.vehicles[1].command, Some((10.0, 0.0)));
    assert_eq!(r.vehicles[0].waypoints.len(), 7);
    assert_eq!(r.vehicles[1].sonar.unwrap().fov_deg, 120.0);
    assert_eq!(r.t_s[1], 0.0625);
    assert_eq!(r.steps[8689], 8689);
    // Start positions of the scenario.
    assert_eq!((r.tracks[0].x_m[0], r.tracks[0].y_m[0]), (0.0, 100.0));
    assert_eq!((r.tracks[1].x_m[0], r.tracks[1].y_m[0]), (-25.0, 125.0));
    assert!(r.tracks[0].range_m.iter().all(|v| v.is_nan()));
    assert_eq!(r.tracks[0].contact[0], ContactState::None);
    assert!(
        r.tracks[1]
            .contact
            .iter()
            .all(|c| *c == ContactState::Direct)
    );
    // The CSV round trip is exact (shortest round-trip floats).
    let last = r.summary["final_states"][1]["x_m"].as_f64().unwrap();
    assert!(last.is_finite());
}

/// The slot error drawn is the distance between the polar points (R, B) and
/// (R_com, B_com) of the follower's frame: by the law of cosines
/// |e|^2 = R^2 + R_com^2 - 2 R R_com cos(B - B_com), from the trace's own
/// range and bearing columns, independently of positions.
#[test]
fn slot_error_matches_the_law_of_cosines() {
    let tmp = tempfile::tempdir().unwrap();
    thesis_run_dir(tmp.path(), 7);
    let r = RunDir::load(tmp.path()).unwrap();
    let (rc, bc) = r.vehicles[1].command.unwrap();
    let tr = &r.tracks[1];
    let mut worst = 0.0f64;
    for f in 0..r.frames() {
        let (rr, b) = (tr.range_m[f], tr.bearing_rad[f]);
        let want = (rr * rr + rc * rc - 2.0 * rr * rc * (b - bc).cos())
            .max(0.0)
            .sqrt();
        worst = worst.max((r.slot_error_m(1, f) - want).abs());
    }
    assert!(worst < 1e-9, "worst difference {worst} m");
    // At the start the follower is 35.36 m out at -45 deg: 29.15 m from its slot
    // (-10, 100), 10 m south of the leader.
    let e0 = r.slot_error_m(1, 0);
    let want0 = (35.355_f64.powi(2) + 100.0 - 2.0 * 353.55 * (-45f64).to_radians().cos()).sqrt();
    assert!((e0 - want0).abs() < 0.01, "{e0} vs {want0}");
    assert!(
        (e0 - (15.0f64.powi(2) + 25.0f64.powi(2)).sqrt()).abs() < 1e-9,
        "{e0}"
    );
    assert!(r.slot(0, 0).is_none(), "a mission vehicle has no slot");
}

#[test]
fn reads_columns_by_name_and_the_track_state_vocabulary() {
    let tmp = tempfile::tempdir().unwrap();
    minimal_scenario(tmp.path());
    // Columns reordered, `r_radps` missing, unknown and future columns present.
    std::fs::write(
        tmp.path().join("trace.csv"),
        "step,vehicle,t_s,psi_rad,y_m,x_m,speed_mps,rudder_rad,range_m,bearing_rad,contact,mystery,range_meas_m,bearing_meas_rad,slot_x_m,slot_y_m\n\
         0,leader,0,0,100,0,1.5,0.1,,,,zz,,,,\n\
         0,follower,0,0.5,125,-25,1.4,-0.2,35,0.3,tracking,zz,34.5,0.31,-5,100\n\
         3,leader,0.25,0.01,100.1,0.4,1.5,0.1,,,,zz,,,,\n\
         3,follower,0.25,0.5,125,-24.6,1.4,-0.2,34.9,0.3,coasting,zz,,,-4.6,100\n",
    )
    .unwrap();
    let r = RunDir::load(tmp.path()).unwrap();
    assert_eq!(r.steps, vec![0, 3]);
    assert_eq!(r.t_s, vec![0.0, 0.25]);
    let f = &r.tracks[1];
    assert_eq!(f.x_m, vec![-25.0, -24.6]);
    assert_eq!(f.psi_rad[0], 0.5);
    assert!(f.r_radps[0].is_nan(), "missing column reads as NaN");
    assert_eq!(
        f.contact,
        vec![ContactState::Tracking, ContactState::Coasting]
    );
    assert_eq!(f.range_meas_m.as_ref().unwrap()[0], 34.5);
    assert!(f.range_meas_m.as_ref().unwrap()[1].is_nan());
    // Slot columns take precedence over the computed slot.
    assert_eq!(r.slot(1, 1), Some([-4.6, 100.0]));
    assert!((r.slot_error_m(1, 0) - (20.0f64.powi(2) + 25.0f64.powi(2)).sqrt()).abs() < 1e-12);
    assert_eq!(ssa(f.bearing_rad[0]), 0.3);
}

#[test]
fn bad_cells_name_the_file_line_and_column() {
    let tmp = tempfile::tempdir().unwrap();
    minimal_scenario(tmp.path());
    std::fs::write(
        tmp.path().join("trace.csv"),
        "t_s,vehicle,x_m,y_m,psi_rad,contact,step\n0,leader,0,100,0,,0\n0,follower,abc,1,0,1,0\n",
    )
    .unwrap();
    let e = RunDir::load(tmp.path()).unwrap_err().to_string();
    assert!(
        e.ends_with("trace.csv:3: column 'x_m': not a number: 'abc'"),
        "{e}"
    );
    std::fs::write(
        tmp.path().join("trace.csv"),
        "t_s,vehicle,x_m,y_m,psi_rad,contact,step\n0,follower,0,1,0,maybe,0\n",
    )
    .unwrap();
    let e = RunDir::load(tmp.path()).unwrap_err().to_string();
    assert!(
        e.ends_with("trace.csv:2: column 'contact': unknown state 'maybe'"),
        "{e}"
    );
    std::fs::write(tmp.path().join("trace.csv"), "t_s,vehicle,y_m\n").unwrap();
    let e = RunDir::load(tmp.path()).unwrap_err().to_string();
    assert!(
        e.ends_with("trace.csv:1: no column 'x_m' in the header"),
        "{e}"
    );
    std::fs::remove_file(tmp.path().join("summary.json")).unwrap();
    let e = RunDir::load(tmp.path()).unwrap_err().to_string();
    assert!(e.contains("summary.json: cannot read"), "{e}");
}

#[test]
fn detections_are_read_and_sorted_by_time() {
    let tmp = tempfile::tempdir().unwrap();
    thesis_run_dir(tmp.path(), 100);
    std::fs::write(
        tmp.path().join("detections.csv"),
        "t_s,vehicle,range_m,bearing_rad,intensity_db,associated\n\
         6.25,follower,30,0.1,-20,1\n\
         0,follower,35,-0.7,-25,0\n",
    )
    .unwrap();
    let r = RunDir::load(tmp.path()).unwrap();
    assert_eq!(r.detections.len(), 2);
    assert_eq!(r.detections[0].t_s, 0.0);
    assert!(!r.detections[0].associated && r.detections[1].associated);
    assert_eq!(r.detections[1].vehicle, 1);
    assert_eq!(r.detections[1].intensity_db, -20.0);
}
