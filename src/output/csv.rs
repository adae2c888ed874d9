//! The tidy trace: one row per vehicle per recorded step.

use std::fmt::Write as _;

use rayon::prelude::*;

use crate::run::{DetectionRow, TraceRow, VerticalRow};

/// Columns of `trace.csv`, in order. Units are in the names; angles in radians.
pub const TRACE_COLUMNS: &str = "t_s,vehicle,x_m,y_m,psi_rad,v_mps,r_radps,rudder_rad,speed_mps,waypoint,range_m,bearing_rad,contact,step,range_meas_m,bearing_meas_rad,range_est_m,bearing_est_rad,slot_x_m,slot_y_m";

/// Columns appended to `trace.csv` when a vehicle of the run has actuators
/// with dynamics (a fin servo, propulsion): what the pilot commanded, and the
/// propeller's thrust.
pub const COMMAND_COLUMNS: &str = "rudder_cmd_rad,speed_cmd_mps,thrust_n";
/// The columns a run with a vertical plane adds to `trace.csv`, after the others.
pub const VERTICAL_COLUMNS: &str = "z_m,theta_rad,w_mps,q_radps,stern_rad,depth_cmd_m";
/// Columns after [`TRACE_COLUMNS`] in a run that keeps beliefs (some vehicle
/// navigates by dead reckoning or has a modem): where each vehicle believes
/// it is, and the position reports of its target that reached it in the step.
pub const BELIEF_COLUMNS: &str = "x_est_m,y_est_m,reports";

/// Columns of `detections.csv`.
pub const DETECTION_COLUMNS: &str = "t_s,vehicle,range_m,bearing_rad,intensity_db,associated";

fn cell(out: &mut String, v: f64) {
    out.push(',');
    if !v.is_nan() {
        let _ = write!(out, "{v}");
    }
}

/// Renders the trace as CSV. Floats are printed with Rust's shortest
/// round-trip form (full precision); cells that do not apply are empty
/// (`waypoint` for followers; `range_m`, `bearing_rad`, `slot_x_m`, `slot_y_m`
/// for vehicles with no target; the measured and estimated range and bearing
/// when there is none). `contact` is a
/// [`ContactState`](crate::sensor::ContactState) word.
///
/// A run with physical actuators (whose rows record the commands) has the
/// [`COMMAND_COLUMNS`] after those, empty where they do not apply (a thrust
/// for a vehicle without propulsion); a run that keeps beliefs has the
/// [`BELIEF_COLUMNS`] after the others. A run with neither has exactly
/// [`TRACE_COLUMNS`].
pub fn write_trace_csv(rows: &[TraceRow], names: &[String]) -> String {
    let commands = has_commands(rows);
    let beliefs = has_beliefs(rows);
    let mut out = String::with_capacity(rows.len() * 160 + 128);
    out.push_str(TRACE_COLUMNS);
    if commands {
        out.push(',');
        out.push_str(COMMAND_COLUMNS);
    }
    if beliefs {
        out.push(',');
        out.push_str(BELIEF_COLUMNS);
    }
    out.push('\n');
    in_pieces(&mut out, rows, 160, |out, rows| {
        trace_rows(out, rows, names, commands, beliefs)
    });
    out
}

/// Renders the trace of a run with a vertical plane: the columns of
/// [`write_trace_csv`] (with the [`COMMAND_COLUMNS`] when its actuators are
/// physical and the [`BELIEF_COLUMNS`] when it keeps beliefs), then
/// [`VERTICAL_COLUMNS`] (`vertical[k]` is row k's), then
/// `altitude_m` when the run has a seabed (its altitudes are numbers).
pub fn write_trace_csv_vertical(
    rows: &[TraceRow],
    vertical: &[VerticalRow],
    names: &[String],
) -> String {
    assert_eq!(rows.len(), vertical.len(), "a vertical row per trace row");
    let commands = has_commands(rows);
    let beliefs = has_beliefs(rows);
    let mut out = String::with_capacity(rows.len() * 240 + 192);
    out.push_str(TRACE_COLUMNS);
    if commands {
        out.push(',');
        out.push_str(COMMAND_COLUMNS);
    }
    if beliefs {
        out.push(',');
        out.push_str(BELIEF_COLUMNS);
    }
    out.push(',');
    out.push_str(VERTICAL_COLUMNS);
    let seabed = vertical.first().is_some_and(|v| !v.altitude_m.is_nan());
    if seabed {
        out.push_str(",altitude_m");
    }
    out.push('\n');
    for (r, v) in rows.iter().zip(vertical) {
        trace_rows(&mut out, std::slice::from_ref(r), names, commands, beliefs);
        out.pop();
        let t = &r.telemetry;
        let _ = write!(
            out,
            ",{},{},{},{},{},{}",
            v.z_m, v.theta_rad, v.w_mps, v.q_radps, t.stern_rad, t.depth_cmd_m
        );
        if seabed {
            let _ = write!(out, ",{}", v.altitude_m);
        }
        out.push('\n');
    }
    out
}

/// Whether the rows come from a run with physical actuators (the commands
/// recorded).
fn has_commands(rows: &[TraceRow]) -> bool {
    rows.iter().any(|r| r.telemetry.rudder_cmd_rad.is_finite())
}

/// Whether the rows come from a run that keeps beliefs (own position
/// estimates recorded).
pub fn has_beliefs(rows: &[TraceRow]) -> bool {
    rows.iter().any(|r| !r.telemetry.x_est_m.is_nan())
}

/// Renders `rows` after the header in `out`: in pieces on all cores for long
/// tables, joined in order, so the text is the same as from one piece.
fn in_pieces<R: Sync>(
    out: &mut String,
    rows: &[R],
    row_bytes: usize,
    render: impl Fn(&mut String, &[R]) + Sync,
) {
    const PIECE: usize = 20_000;
    if rows.len() <= PIECE {
        render(out, rows);
        return;
    }
    let pieces: Vec<String> = rows
        .par_chunks(PIECE)
        .map(|rows| {
            let mut s = String::with_capacity(rows.len() * row_bytes);
            render(&mut s, rows);
            s
        })
        .collect();
    for p in pieces {
        out.push_str(&p);
    }
}

fn trace_rows(
    out: &mut String,
    rows: &[TraceRow],
    names: &[String],
    commands: bool,
    beliefs: bool,
) {
    for r in rows {
        let s = &r.state;
        let t = &r.telemetry;
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},",
            r.t_s,
            names[r.vehicle as usize],
            s.x_m,
            s.y_m,
            s.psi_rad,
            s.v_mps,
            s.r_radps,
            t.rudder_rad,
            t.speed_mps
        );
        if t.waypoint > 0 {
            let _ = write!(out, "{}", t.waypoint);
        }
        out.push(',');
        if t.range_m.is_nan() {
            let _ = write!(out, ",,{}", t.contact.as_str());
        } else {
            let _ = write!(
                out,
                "{},{},{}",
                t.range_m,
                t.bearing_rad,
                t.contact.as_str()
            );
        }
        let _ = write!(out, ",{}", r.step);
        cell(out, t.range_meas_m);
        cell(out, t.bearing_meas_rad);
        cell(out, t.range_est_m);
        cell(out, t.bearing_est_rad);
        cell(out, t.slot_x_m);
        cell(out, t.slot_y_m);
        if commands {
            cell(out, t.rudder_cmd_rad);
            cell(out, t.speed_cmd_mps);
            cell(out, t.thrust_n);
        }
        if beliefs {
            cell(out, t.x_est_m);
            cell(out, t.y_est_m);
            let _ = write!(out, ",{}", t.reports);
        }
        out.push('\n');
    }
}

/// Renders `detections.csv`: one row per detection per ping, `associated` 1 when
/// the observer's tracker used it for its target.
pub fn write_detections_csv(rows: &[DetectionRow], names: &[String]) -> String {
    let mut out = String::with_capacity(rows.len() * 64 + 64);
    out.push_str(DETECTION_COLUMNS);
    out.push('\n');
    in_pieces(&mut out, rows, 64, |out, rows| {
        detection_rows(out, rows, names)
    });
    out
}

fn detection_rows(out: &mut String, rows: &[DetectionRow], names: &[String]) {
    for r in rows {
        let d = &r.detection;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{}",
            r.t_s,
            names[r.vehicle as usize],
            d.range_m,
            d.bearing_rad,
            d.intensity_db,
            r.associated as u8
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_tables_render_the_same_in_pieces() {
        let rows: Vec<u32> = (0..65_432).collect();
        let render = |out: &mut String, rows: &[u32]| {
            for r in rows {
                let _ = writeln!(out, "{r},{}", r % 7);
            }
        };
        let mut whole = String::new();
        render(&mut whole, &rows);
        let mut pieces = String::new();
        in_pieces(&mut pieces, &rows, 8, render);
        assert_eq!(whole, pieces);
    }
}
