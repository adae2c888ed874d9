//! `report.html`: one self-contained page (no network) with an animated
//! top-down replay, time-series plots linked to the replay's time, and the
//! summary table. The page's script and style are `report.js` and
//! `report.css` beside this file; the run is embedded as JSON with its long
//! columns as base64 `Float32Array`s, decimated to fixed budgets so a large
//! fleet stays light (see [`Budgets`]).

mod decimate;
mod encode;

pub use decimate::{min_max_decimate, stride_for};

use serde_json::{Value, json};

use super::run_dir::{RunDir, Track};
use crate::angle::{rad_to_deg, ssa};
use crate::sensor::ContactState;

const PAGE_JS: &str = include_str!("report.js");
const PAGE_CSS: &str = include_str!("report.css");
const PAGE_HTML: &str = include_str!("report.html");

/// How much of a run the page carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budgets {
    /// Vehicle-frames in the replay; frames are strided to stay under it
    /// (the thesis mission, 2 x 8690, is kept whole).
    pub replay_samples: usize,
    /// Points per time-series plot, shared among its series (min/max per bucket).
    pub plot_points: usize,
}

impl Default for Budgets {
    fn default() -> Self {
        Budgets {
            replay_samples: 1_000_000,
            plot_points: 200_000,
        }
    }
}

/// Renders the report page for a loaded run.
pub fn report_html(run: &RunDir, budgets: Budgets) -> String {
    let data = payload(run, budgets);
    // Inside <script>, "<" must not start "</script>": escape it (valid JSON).
    let json = serde_json::to_string(&data)
        .expect("payload serialises")
        .replace('<', "\\u003c");
    let title = html_escape(&run.name);
    PAGE_HTML
        .replace("{{TITLE}}", &title)
        .replace("{{CSS}}", PAGE_CSS)
        .replace("{{JS}}", PAGE_JS)
        .replacen("{{DATA}}", &json, 1)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Modem reports each vehicle received since the replay's previous frame,
/// frame-major (None when the trace has no `reports` column).
fn reports(run: &RunDir, frames: &[usize]) -> Option<Vec<f64>> {
    let cols: Vec<Option<&Vec<f64>>> = run.tracks.iter().map(|t| t.reports.as_ref()).collect();
    if cols.iter().all(Option::is_none) {
        return None;
    }
    let mut out = Vec::with_capacity(frames.len() * cols.len());
    let mut from = 0;
    for &f in frames {
        for c in &cols {
            let n = c.map_or(0.0, |c| {
                c[from..=f].iter().filter(|x| x.is_finite()).sum::<f64>()
            });
            out.push(n);
        }
        from = f + 1;
    }
    Some(out)
}

/// The frames the replay keeps: every `stride`-th, and always the last.
pub fn replay_frames(run: &RunDir, budgets: Budgets) -> Vec<usize> {
    let n = run.frames();
    let stride = stride_for(n * run.vehicles.len().max(1), budgets.replay_samples);
    let mut f: Vec<usize> = (0..n).step_by(stride).collect();
    if f.last() != Some(&(n - 1)) {
        f.push(n - 1);
    }
    f
}

fn payload(run: &RunDir, budgets: Budgets) -> Value {
    let frames = replay_frames(run, budgets);
    let nv = run.vehicles.len();
    let frame_major = |col: &dyn Fn(usize, usize) -> f64| {
        encode::f32_base64(
            frames
                .iter()
                .flat_map(|&f| (0..nv).map(move |v| (f, v)))
                .map(|(f, v)| col(v, f)),
        )
    };
    let tr = &run.tracks;
    let has_meas = tr.iter().any(|t| t.range_meas_m.is_some());
    let has_slot = tr.iter().any(|t| t.slot_m.is_some());
    let vehicles: Vec<Value> = run
        .vehicles
        .iter()
        .map(|v| {
            let m = run.scenario.vehicles.get(&v.name);
            json!({
                "name": v.name,
                "target": v.target,
                "cmd": v.command.map(|(r, b)| json!([r, rad_to_deg(b)])),
                "waypoints": v.waypoints,
                "watch_m": m.and_then(|m| m.mission.as_ref()).map(|m| m.watch_radius_m),
                "start": v.start,
                "sonar": v.sonar.map(|s| json!({
                    "fov_deg": s.fov_deg, "max_range_m": s.max_range_m, "min_range_m": s.min_range_m
                })),
            })
        })
        .collect();
    let detections = (!run.detections.is_empty()).then(|| {
        let d = &run.detections;
        json!({
            "t": encode::f32_base64(d.iter().map(|d| d.t_s)),
            "v": encode::u32_base64(d.iter().map(|d| d.vehicle as u32)),
            "r": encode::f32_base64(d.iter().map(|d| d.range_m)),
            "b": encode::f32_base64(d.iter().map(|d| d.bearing_rad)),
            "a": encode::u8_base64(d.iter().map(|d| d.associated as u8)),
        })
    });
    json!({
        "name": run.name,
        "frames": frames.len(),
        "source_frames": run.frames(),
        "stride": if frames.len() > 1 { frames[1] - frames[0] } else { 1 },
        "frame_dt_s": run.frame_dt_s(),
        "t": encode::f32_base64(frames.iter().map(|&f| run.t_s[f])),
        "vehicles": vehicles,
        "x": frame_major(&|v, f| tr[v].x_m[f]),
        "y": frame_major(&|v, f| tr[v].y_m[f]),
        "psi": frame_major(&|v, f| tr[v].psi_rad[f]),
        // Depth, m, positive down, and the seabed's depth under each vehicle
        // (depth plus altitude), for the side view of a run with a vertical plane.
        "z": run.has_depth().then(|| frame_major(&|v, f| {
            tr[v].depth.as_ref().map_or(f64::NAN, |d| d.z_m[f])
        })),
        "bottom": run.has_altitude().then(|| frame_major(&|v, f| {
            tr[v].depth.as_ref().map_or(f64::NAN, |d| {
                d.altitude_m.as_ref().map_or(f64::NAN, |a| d.z_m[f] + a[f])
            })
        })),
        "contact": encode::u8_base64(
            frames.iter().flat_map(|&f| tr.iter().map(move |t| t.contact[f] as u8))
        ),
        "contact_states": ContactState::ALL.map(ContactState::as_str),
        "contact_held": ContactState::ALL.map(ContactState::held),
        "meas": has_meas.then(|| json!({
            "r": frame_major(&|v, f| tr[v].range_meas_m.as_ref().map_or(f64::NAN, |c| c[f])),
            "b": frame_major(&|v, f| tr[v].bearing_meas_rad.as_ref().map_or(f64::NAN, |c| c[f])),
        })),
        "slot": has_slot.then(|| json!({
            "x": frame_major(&|v, f| run.slot(v, f).map_or(f64::NAN, |s| s[0])),
            "y": frame_major(&|v, f| run.slot(v, f).map_or(f64::NAN, |s| s[1])),
        })),
        "detections": detections,
        "obstacles": run.scenario.obstacle_outlines(),
        "reports": reports(run, &frames).map(|r| encode::f32_base64(r.into_iter())),
        "plots": plots(run, budgets),
        "summary": run.summary,
    })
}

/// One plotted quantity of one vehicle, in display units.
fn series(run: &RunDir, v: usize, points: usize, y: impl Fn(usize) -> f64) -> Value {
    let ys: Vec<f64> = (0..run.frames()).map(y).collect();
    let kept = min_max_decimate(&run.t_s, &ys, points);
    json!({
        "v": v,
        "t": encode::f32_base64(kept.iter().map(|&i| run.t_s[i])),
        "y": encode::f32_base64(kept.iter().map(|&i| ys[i])),
    })
}

fn plots(run: &RunDir, budgets: Budgets) -> Vec<Value> {
    let nv = run.vehicles.len();
    let followers: Vec<usize> = (0..nv)
        .filter(|&v| run.vehicles[v].target.is_some())
        .collect();
    let all: Vec<usize> = (0..nv).collect();
    let per = |n: usize| (budgets.plot_points / n.max(1)).max(64);
    let make = |id: &str,
                title: &str,
                unit: &str,
                who: &[usize],
                refs: Vec<f64>,
                y: &dyn Fn(usize, usize) -> f64| {
        let p = per(who.len());
        json!({
            "id": id, "title": title, "unit": unit, "refs": refs, "down": id == "depth",
            "series": who.iter().map(|&v| series(run, v, p, |f| y(v, f))).collect::<Vec<_>>(),
        })
    };
    let cmds = |pick: fn((f64, f64)) -> f64| -> Vec<f64> {
        let mut r: Vec<f64> = followers
            .iter()
            .filter_map(|&v| run.vehicles[v].command.map(pick))
            .collect();
        r.sort_by(f64::total_cmp);
        r.dedup();
        r.truncate(8);
        r
    };
    let tr = &run.tracks;
    let mut plots = vec![
        make(
            "range",
            "Range to target",
            "m",
            &followers,
            cmds(|c| c.0),
            &|v, f| tr[v].range_m[f],
        ),
        make(
            "bearing",
            "Bearing to target",
            "deg",
            &followers,
            cmds(|c| rad_to_deg(c.1)),
            &|v, f| rad_to_deg(ssa(tr[v].bearing_rad[f])),
        ),
        make("speed", "Speed", "m/s", &all, vec![], &|v, f| {
            tr[v].speed_mps[f]
        }),
        make("rudder", "Rudder", "deg", &all, vec![0.0], &|v, f| {
            rad_to_deg(tr[v].rudder_rad[f])
        }),
        make("slot", "Slot error", "m", &followers, vec![0.0], &|v, f| {
            run.slot_error_m(v, f)
        }),
    ];
    // With physical actuators, what was commanded, beside what was applied.
    let commanded = |pick: fn(&Track) -> Option<&Vec<f64>>| tr.iter().all(|t| pick(t).is_some());
    if commanded(|t| t.speed_cmd_mps.as_ref()) {
        let speed = make(
            "speed_cmd",
            "Speed commanded",
            "m/s",
            &all,
            vec![],
            &|v, f| tr[v].speed_cmd_mps.as_ref().map_or(f64::NAN, |c| c[f]),
        );
        plots.insert(3, speed);
    }
    if commanded(|t| t.rudder_cmd_rad.as_ref()) {
        let at = plots
            .iter()
            .position(|p| p["id"] == "rudder")
            .map_or(0, |i| i + 1);
        let rudder = make(
            "rudder_cmd",
            "Rudder commanded",
            "deg",
            &all,
            vec![0.0],
            &|v, f| rad_to_deg(tr[v].rudder_cmd_rad.as_ref().map_or(f64::NAN, |c| c[f])),
        );
        plots.insert(at, rudder);
    }
    // The vertical plane: depth (drawn increasing downwards) and, over a
    // seabed, the height above it.
    let depth_of = |v: usize| tr[v].depth.as_ref();
    if run.has_depth() {
        plots.push(make("depth", "Depth", "m", &all, vec![], &|v, f| {
            depth_of(v).map_or(f64::NAN, |d| d.z_m[f])
        }));
    }
    if run.has_altitude() {
        plots.push(make(
            "altitude",
            "Altitude",
            "m",
            &all,
            vec![0.0],
            &|v, f| {
                depth_of(v)
                    .and_then(|d| d.altitude_m.as_ref())
                    .map_or(f64::NAN, |a| a[f])
            },
        ));
    }
    plots
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::run_dir::RunDir;

    fn thesis(every: u64) -> (tempfile::TempDir, RunDir) {
        let tmp = tempfile::tempdir().unwrap();
        crate::output::run_dir::tests::thesis_run_dir(tmp.path(), every);
        let r = RunDir::load(tmp.path()).unwrap();
        (tmp, r)
    }

    /// A test is given the same page structure for a run with depth: the
    /// depth, the seabed under each vehicle, and depth and altitude plots.
    #[test]
    fn a_depth_run_carries_depth_seabed_and_their_plots() {
        let tmp = tempfile::tempdir().unwrap();
        let text = format!(
            "{}\n[seabed]\ndepth_m = 40.0\n",
            crate::scenario::preset("thesis-depth").unwrap().toml
        );
        crate::output::run_dir::tests::scenario_run_dir(tmp.path(), &text, 8);
        let run = RunDir::load(tmp.path()).unwrap();
        let d = data_of(&report_html(&run, Budgets::default()));
        let frames = d["frames"].as_u64().unwrap() as usize;
        let z = f32s(d["z"].as_str().unwrap());
        let bottom = f32s(d["bottom"].as_str().unwrap());
        assert_eq!(z.len(), 2 * frames);
        // Frame-major: the leader's depth at the last frame is the trace's.
        let depth = run.tracks[0].depth.as_ref().unwrap();
        let last = *replay_frames(&run, Budgets::default()).last().unwrap();
        assert_eq!(z[2 * (frames - 1)], depth.z_m[last] as f32);
        // Over a flat seabed, depth plus altitude is its depth everywhere.
        assert!(bottom.iter().all(|b| (b - 40.0).abs() < 1e-3), "{bottom:?}");
        let ids: Vec<&str> = d["plots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["id"].as_str().unwrap())
            .collect();
        assert!(
            ids.contains(&"depth") && ids.contains(&"altitude"),
            "{ids:?}"
        );
        let depth_plot = d["plots"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["id"] == "depth");
        assert_eq!(depth_plot.unwrap()["down"], true);
        // A 2D run has neither.
        let (_t, flat) = thesis(8);
        let d = data_of(&report_html(&flat, Budgets::default()));
        assert!(d["z"].is_null() && d["bottom"].is_null());
    }

    /// Decodes the page's base64 little-endian f32 arrays (RFC 4648).
    fn f32s(s: &str) -> Vec<f32> {
        let abc = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut bytes = Vec::new();
        let (mut acc, mut bits) = (0u32, 0);
        for c in s.bytes().filter(|&c| c != b'=') {
            acc = (acc << 6) | abc.iter().position(|&a| a == c).unwrap() as u32;
            bits += 6;
            if bits >= 8 {
                bits -= 8;
                bytes.push((acc >> bits) as u8);
                acc &= (1 << bits) - 1;
            }
        }
        bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    }

    fn data_of(page: &str) -> Value {
        let start = page
            .find(r#"<script type="application/json" id="shoal-data">"#)
            .unwrap();
        let body = &page[start..];
        let open = body.find('>').unwrap() + 1;
        let close = body.find("</script>").unwrap();
        serde_json::from_str(&body[open..close]).unwrap()
    }

    #[test]
    fn the_page_is_self_contained_and_carries_the_whole_thesis_run() {
        let (_tmp, run) = thesis(1);
        let page = report_html(&run, Budgets::default());
        for bad in [
            "<script src",
            "<link",
            "@import",
            "http://",
            "https://",
            "{{",
        ] {
            assert!(!page.contains(bad), "page contains {bad:?}");
        }
        let d = data_of(&page);
        assert_eq!(d["frames"], 8690, "the thesis mission is kept at full rate");
        assert_eq!(d["stride"], 1);
        // 8690 frames x 2 vehicles x 4 bytes, in base64.
        assert_eq!(
            d["x"].as_str().unwrap().len(),
            (8690 * 2 * 4usize).div_ceil(3) * 4
        );
        assert_eq!(d["plots"].as_array().unwrap().len(), 5);
        assert_eq!(d["vehicles"][1]["target"], 0);
        // The trace carries the slot columns, and the page uses them.
        assert!(!d["slot"].is_null(), "the slot columns reach the page");
    }

    #[test]
    fn replay_and_plots_stay_within_their_budgets() {
        let (_tmp, run) = thesis(1);
        let b = Budgets {
            replay_samples: 1000,
            plot_points: 300,
        };
        let frames = replay_frames(&run, b);
        // 17380 vehicle-frames into 1000: stride 18, 483 frames plus the last.
        assert_eq!(frames[1], 18);
        assert_eq!(frames.len(), 8690usize.div_ceil(18) + 1);
        assert_eq!(*frames.last().unwrap(), 8689);
        let d = data_of(&report_html(&run, b));
        assert_eq!(d["frames"], frames.len());
        for p in d["plots"].as_array().unwrap() {
            let n_series = p["series"].as_array().unwrap().len();
            let points: usize = p["series"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s["y"].as_str().unwrap().len() / 4 * 3 / 4)
                .sum();
            assert!(points <= 300.max(64 * n_series), "{}: {points}", p["id"]);
        }
    }

    #[test]
    fn names_cannot_break_out_of_the_page() {
        let (_tmp, mut run) = thesis(200);
        run.name = "</script><b>x&y".into();
        run.vehicles[0].name = "</script>".into();
        let page = report_html(&run, Budgets::default());
        assert_eq!(page.matches("</script>").count(), 3, "only the page's own");
        assert!(page.contains("&lt;/script&gt;&lt;b&gt;x&amp;y"));
        assert_eq!(data_of(&page)["vehicles"][0]["name"], "</script>");
    }
}
