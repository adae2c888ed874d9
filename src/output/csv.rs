//! The tidy trace: one row per vehicle per recorded step.

use std::fmt::Write as _;

use crate::run::TraceRow;

/// Columns of `trace.csv`, in order. Units are in the names; angles in radians.
pub const TRACE_COLUMNS: &str = "t_s,vehicle,x_m,y_m,psi_rad,v_mps,r_radps,rudder_rad,speed_mps,waypoint,range_m,bearing_rad,contact,step,slot_x_m,slot_y_m";

/// Renders the trace as CSV. Floats are printed with Rust's shortest
/// round-trip form (full precision); cells that do not apply are empty
/// (`waypoint` for followers; `range_m`, `bearing_rad`, `contact`, `slot_x_m`,
/// `slot_y_m` for vehicles with no target).
pub fn write_trace_csv(rows: &[TraceRow], names: &[String]) -> String {
    let mut out = String::with_capacity(rows.len() * 160 + 128);
    out.push_str(TRACE_COLUMNS);
    out.push('\n');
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
            out.push_str(",,");
        } else {
            let _ = write!(out, "{},{},{}", t.range_m, t.bearing_rad, t.contact as u8);
        }
        let _ = write!(out, ",{}", r.step);
        if t.slot_x_m.is_nan() {
            out.push_str(",,\n");
        } else {
            let _ = writeln!(out, ",{},{}", t.slot_x_m, t.slot_y_m);
        }
    }
    out
}
