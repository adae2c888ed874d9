//! `run.mcap`: the recorded run for Foxglove, written with the `mcap` crate.
//!
//! Messages are JSON (`message_encoding = "json"`) with JSON Schemas
//! (`schema encoding = "jsonschema"`). The scene topics use Foxglove's
//! well-known schema names (`foxglove.FrameTransforms`, `foxglove.PoseInFrame`,
//! `foxglove.SceneUpdate`), so its 3D panel draws them; the numeric topics
//! (`shoal.VehicleState`, `shoal.FollowerSonar`) feed plot panels. The
//! `foxglove.*` schemas embedded give the names and types of Foxglove's
//! published schemas for the fields written, no more (every message also
//! validates against Foxglove's own, `tests/mcap_schemas.rs`). The `shoal.*`
//! message types are declared once, field by field (`mcap/shoal.rs`), and
//! their messages and schemas are both made from that declaration: every
//! declared field is in every message, `null` where its value is missing, and
//! its schema type says so (`["number", "null"]`).
//!
//! Frames: `map` is east-north-up (x east, y north, z up, as Foxglove and
//! REP-103 expect), so a top-down view shows north up and east right. Each
//! vehicle has a frame named after it (x forward, y to port), placed by `/tf`
//! with yaw = pi/2 - psi. In a run with a vertical plane the vehicles sit at
//! z = -depth (the thesis's z is down, the map's up) and their frames are
//! pitched too: `q = q_z(pi/2 - psi) q_y(-theta)`, theta positive nose up
//! ([`messages::Quat::heading_pitch`]). Log time = simulated time (ns from t = 0).
//!
//! Topics (one message per kept frame unless noted):
//! - `/tf`: `foxglove.FrameTransforms`, `map` -> every vehicle;
//! - `/vehicles/<name>/pose`: `foxglove.PoseInFrame` in `map`;
//! - `/vehicles/<name>/state`: `shoal.VehicleState` (position, heading, yaw
//!   rate, speed, rudder; depth, pitch, commanded depth and altitude in a run
//!   with a vertical plane);
//! - `/followers/<name>/sonar`: `shoal.FollowerSonar` (range, bearing, commands,
//!   slot error, contact state, measured range and bearing, modem reports received);
//! - `/scene/static` (once, at the start): waypoints, mission tracks, every
//!   vehicle's recorded track and the outline of every obstacle as lines;
//! - `/scene/vehicles` (once): hulls, names and sonar fans, locked to the vehicles' frames;
//! - `/scene/sonar`: each follower's contact (or the detections of
//!   `detections.csv` within the last recording interval), its slot, and a
//!   pulse (a yellow sphere around it) in a step where a modem report of its
//!   target arrived (the trace's `reports` column).
//!
//! The file also carries the run's `scenario.toml` and `summary.json` as
//! attachments, and a `shoal` metadata record (scenario name, frames kept,
//! stride).

use std::collections::BTreeMap;
use std::io::Cursor;

use serde_json::{Value, json};

use super::html::stride_for;

use super::run_dir::RunDir;
use crate::sensor::ContactState;

mod layout;
mod messages;
mod shoal;
use messages as m;

pub use layout::foxglove_layout;

/// Vehicle-frames written at most; frames are strided to stay under it.
pub const DEFAULT_SAMPLE_BUDGET: usize = 500_000;

/// Points per recorded track in `/scene/static`, at most.
const TRACK_POINTS: usize = 4000;

/// The frames written: every `stride`-th of the run, and always the last.
pub fn mcap_frames(run: &RunDir, sample_budget: usize) -> Vec<usize> {
    let n = run.frames();
    let stride = stride_for(n * run.vehicles.len().max(1), sample_budget);
    let mut f: Vec<usize> = (0..n).step_by(stride).collect();
    if f.last() != Some(&(n - 1)) {
        f.push(n - 1);
    }
    f
}

/// Nanoseconds from the start of the run (simulated time).
pub fn time_ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

fn stamp(t_s: f64) -> Value {
    let ns = time_ns(t_s);
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

/// ENU position of a point given north and east, m.
fn enu(x_m: f64, y_m: f64) -> Value {
    json!({"x": y_m, "y": x_m, "z": 0.0})
}

/// ENU position of a point given north, east and depth (positive down), m.
fn enu_depth(x_m: f64, y_m: f64, z_m: f64) -> Value {
    json!({"x": y_m, "y": x_m, "z": 0.0 - z_m})
}

/// A vehicle's depth at a frame, m (0 in a run without a vertical plane).
fn depth_of(run: &RunDir, v: usize, f: usize) -> f64 {
    run.tracks[v].depth.as_ref().map_or(0.0, |d| d.z_m[f])
}

fn identity_pose() -> Value {
    json!({"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}})
}

fn color(rgb: [f64; 3], a: f64) -> Value {
    json!({"r": rgb[0], "g": rgb[1], "b": rgb[2], "a": a})
}

/// Obstacle outlines: sand.
const OBSTACLE_RGB: [f64; 3] = [0.78, 0.70, 0.56];
const LEADER_RGB: [f64; 3] = [0.96, 0.65, 0.14];
const FOLLOWER_RGB: [[f64; 3]; 6] = [
    [0.22, 0.74, 0.97],
    [0.65, 0.55, 0.98],
    [0.20, 0.83, 0.60],
    [0.96, 0.45, 0.71],
    [0.98, 0.80, 0.08],
    [0.98, 0.44, 0.52],
];

fn rgb_of(run: &RunDir, v: usize) -> [f64; 3] {
    if run.vehicles[v].target.is_none() {
        LEADER_RGB
    } else {
        let k = (0..v).filter(|&u| run.vehicles[u].target.is_some()).count();
        FOLLOWER_RGB[k % FOLLOWER_RGB.len()]
    }
}

/// A scene entity with every primitive list present (empty unless given).
fn entity(t_s: f64, frame: &str, id: &str, frame_locked: bool, parts: Value) -> Value {
    let mut e = json!({
        "timestamp": stamp(t_s), "frame_id": frame, "id": id,
        "lifetime": {"sec": 0, "nsec": 0}, "frame_locked": frame_locked, "metadata": [],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
        "triangles": [], "texts": [], "models": [],
    });
    if let (Some(e), Some(p)) = (e.as_object_mut(), parts.as_object()) {
        for (k, v) in p {
            e.insert(k.clone(), v.clone());
        }
    }
    e
}

fn line(kind: u8, points: Vec<Value>, thickness: f64, c: Value) -> Value {
    json!({
        "type": kind, "pose": identity_pose(), "thickness": thickness, "scale_invariant": true,
        "points": points, "color": c, "colors": [], "indices": [],
    })
}

fn sphere(x_m: f64, y_m: f64, size: f64, c: Value) -> Value {
    json!({
        "pose": {"position": enu(x_m, y_m), "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
        "size": {"x": size, "y": size, "z": size}, "color": c,
    })
}

/// JSON Schemas for the `foxglove.*` messages written: the field names and
/// types of Foxglove's schemas, for the fields written (the `shoal.*` ones
/// are made from their messages' declarations, [`shoal::Message::schema`]).
fn foxglove_schemas() -> Vec<(&'static str, Value)> {
    let num = json!({"type": "number"});
    let time = json!({"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}});
    let vec3 = json!({"type": "object", "properties": {"x": num, "y": num, "z": num}});
    let quat = json!({"type": "object", "properties": {"x": num, "y": num, "z": num, "w": num}});
    let pose = json!({"type": "object", "properties": {"position": vec3, "orientation": quat}});
    let color = json!({"type": "object", "properties": {"r": num, "g": num, "b": num, "a": num}});
    let arr = |items: &Value| json!({"type": "array", "items": items});
    let obj = |props: Value| json!({"type": "object", "properties": props});
    let transform = obj(json!({
        "timestamp": time, "parent_frame_id": {"type": "string"}, "child_frame_id": {"type": "string"},
        "translation": vec3, "rotation": quat,
    }));
    let line = obj(json!({
        "type": {"type": "integer", "description": "0 line strip, 1 line loop, 2 line list"},
        "pose": pose, "thickness": num, "scale_invariant": {"type": "boolean"},
        "points": arr(&vec3), "color": color, "colors": arr(&color), "indices": arr(&json!({"type": "integer"})),
    }));
    let sphere = obj(json!({"pose": pose, "size": vec3, "color": color}));
    let arrow = obj(json!({
        "pose": pose, "shaft_length": num, "shaft_diameter": num, "head_length": num,
        "head_diameter": num, "color": color,
    }));
    let triangles = obj(json!({
        "pose": pose, "points": arr(&vec3), "color": color, "colors": arr(&color), "indices": arr(&json!({"type": "integer"})),
    }));
    let text = obj(json!({
        "pose": pose, "billboard": {"type": "boolean"}, "font_size": num,
        "scale_invariant": {"type": "boolean"}, "color": color, "text": {"type": "string"},
    }));
    let entity = obj(json!({
        "timestamp": time, "frame_id": {"type": "string"}, "id": {"type": "string"}, "lifetime": time,
        "frame_locked": {"type": "boolean"},
        "metadata": arr(&obj(json!({"key": {"type": "string"}, "value": {"type": "string"}}))),
        "arrows": arr(&arrow), "cubes": arr(&sphere), "spheres": arr(&sphere), "cylinders": arr(&json!({"type": "object"})),
        "lines": arr(&line), "triangles": arr(&triangles), "texts": arr(&text), "models": arr(&json!({"type": "object"})),
    }));
    vec![
        (
            "foxglove.FrameTransforms",
            obj(json!({"transforms": arr(&transform)})),
        ),
        (
            "foxglove.PoseInFrame",
            obj(json!({"timestamp": time, "frame_id": {"type": "string"}, "pose": pose})),
        ),
        (
            "foxglove.SceneUpdate",
            obj(json!({
                "deletions": arr(&obj(json!({"timestamp": time, "type": {"type": "integer"}, "id": {"type": "string"}}))),
                "entities": arr(&entity),
            })),
        ),
    ]
}

/// Renders the run as MCAP bytes, keeping at most `sample_budget` vehicle-frames.
pub fn write_mcap(run: &RunDir, sample_budget: usize) -> Result<Vec<u8>, mcap::McapError> {
    let opts = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_level(1)
        .profile("")
        .library(concat!("shoal ", env!("CARGO_PKG_VERSION")));
    let mut out = Sink {
        w: opts.create(Cursor::new(Vec::new()))?,
        seq: BTreeMap::new(),
        buf: Vec::with_capacity(4096),
    };
    let ch = Channels::add(&mut out.w, run)?;
    let frames = mcap_frames(run, sample_budget);
    let t0 = run.t_s[frames[0]];
    out.put(ch.scene_static, t0, &static_scene(run, t0))?;
    out.put(ch.scene_vehicles, t0, &vehicle_scene(run, t0))?;
    let mut transforms: Vec<m::FrameTransform> = Vec::with_capacity(run.vehicles.len());
    for &f in &frames {
        write_frame(&mut out, &ch, run, f, &mut transforms)?;
    }
    write_description(&mut out.w, run, &frames)?;
    out.w.finish()?;
    Ok(out.w.into_inner().into_inner())
}

/// The writer, with each channel's sequence number and a message buffer.
struct Sink {
    w: mcap::Writer<Cursor<Vec<u8>>>,
    seq: BTreeMap<u16, u32>,
    buf: Vec<u8>,
}

impl Sink {
    /// Writes one message on a channel, stamped with simulated time.
    fn put(&mut self, ch: u16, t_s: f64, msg: &dyn erased::Json) -> Result<(), mcap::McapError> {
        let s = self.seq.entry(ch).or_insert(0);
        *s += 1;
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: *s,
            log_time: time_ns(t_s),
            publish_time: time_ns(t_s),
        };
        self.buf.clear();
        msg.write_json(&mut self.buf);
        self.w.write_to_known_channel(&header, &self.buf)
    }
}

/// The channels: the scene topics, and per vehicle its pose, state and (for a
/// follower) sonar, and the `shoal.*` message types.
struct Channels {
    vehicle_state: shoal::Message,
    follower_sonar: shoal::Message,
    tf: u16,
    scene_static: u16,
    scene_vehicles: u16,
    /// `/scene/sonar`, when there are followers.
    scene_sonar: Option<u16>,
    /// The followers' vehicle indices.
    followers: Vec<usize>,
    pose: Vec<u16>,
    state: Vec<u16>,
    sonar: Vec<Option<u16>>,
}

impl Channels {
    /// Adds the schemas and channels to the writer.
    fn add(
        w: &mut mcap::Writer<Cursor<Vec<u8>>>,
        run: &RunDir,
    ) -> Result<Channels, mcap::McapError> {
        let vehicle_state = shoal::vehicle_state(run.has_depth());
        let follower_sonar = shoal::follower_sonar();
        let mut ids = BTreeMap::new();
        let shoal_schemas = [&vehicle_state, &follower_sonar].map(|m| (m.name, m.schema()));
        for (name, schema) in foxglove_schemas().into_iter().chain(shoal_schemas) {
            let text = serde_json::to_vec(&schema).expect("schema serialises");
            ids.insert(name, w.add_schema(name, "jsonschema", &text)?);
        }
        let no_meta = BTreeMap::new();
        let mut chan =
            |schema: &str, topic: &str| w.add_channel(ids[schema], topic, "json", &no_meta);
        let nv = run.vehicles.len();
        let tf = chan("foxglove.FrameTransforms", "/tf")?;
        let scene_static = chan("foxglove.SceneUpdate", "/scene/static")?;
        let scene_vehicles = chan("foxglove.SceneUpdate", "/scene/vehicles")?;
        let followers: Vec<usize> = (0..nv)
            .filter(|&v| run.vehicles[v].target.is_some())
            .collect();
        let scene_sonar = if followers.is_empty() {
            None
        } else {
            Some(chan("foxglove.SceneUpdate", "/scene/sonar")?)
        };
        let mut pose = Vec::with_capacity(nv);
        let mut state = Vec::with_capacity(nv);
        let mut sonar = vec![None; nv];
        for (v, info) in run.vehicles.iter().enumerate() {
            let base = format!("/vehicles/{}", info.name);
            pose.push(chan("foxglove.PoseInFrame", &format!("{base}/pose"))?);
            state.push(chan("shoal.VehicleState", &format!("{base}/state"))?);
            if info.target.is_some() {
                sonar[v] = Some(chan(
                    "shoal.FollowerSonar",
                    &format!("/followers/{}/sonar", info.name),
                )?);
            }
        }
        Ok(Channels {
            vehicle_state,
            follower_sonar,
            tf,
            scene_static,
            scene_vehicles,
            scene_sonar,
            followers,
            pose,
            state,
            sonar,
        })
    }
}

/// One kept frame: every vehicle's pose and state, each follower's sonar, the
/// transforms, and the sonar scene.
fn write_frame<'a>(
    out: &mut Sink,
    ch: &Channels,
    run: &'a RunDir,
    f: usize,
    transforms: &mut Vec<m::FrameTransform<'a>>,
) -> Result<(), mcap::McapError> {
    let t = run.t_s[f];
    let stamp = m::Time::of(t);
    transforms.clear();
    for (v, info) in run.vehicles.iter().enumerate() {
        let tr = &run.tracks[v];
        let (x, y, psi) = (tr.x_m[f], tr.y_m[f], tr.psi_rad[f]);
        if !(x.is_finite() && y.is_finite() && psi.is_finite()) {
            continue;
        }
        let pose = match &tr.depth {
            Some(d) if d.z_m[f].is_finite() && d.theta_rad[f].is_finite() => m::Pose {
                position: m::Vec3::enu_depth(x, y, d.z_m[f]),
                orientation: m::Quat::heading_pitch(psi, d.theta_rad[f]),
            },
            _ => m::Pose {
                position: m::Vec3::enu(x, y),
                orientation: m::Quat::heading(psi),
            },
        };
        transforms.push(m::FrameTransform {
            timestamp: stamp,
            parent_frame_id: "map",
            child_frame_id: &info.name,
            translation: pose.position,
            rotation: pose.orientation,
        });
        let msg = m::PoseInFrame {
            timestamp: stamp,
            frame_id: "map",
            pose,
        };
        out.put(ch.pose[v], t, &msg)?;
        let at = shoal::At { run, v, f };
        out.put(ch.state[v], t, &ch.vehicle_state.at(at))?;
        if let Some(c) = ch.sonar[v] {
            out.put(c, t, &ch.follower_sonar.at(at))?;
        }
    }
    out.put(
        ch.tf,
        t,
        &m::FrameTransforms {
            transforms: transforms.as_slice(),
        },
    )?;
    if let Some(c) = ch.scene_sonar {
        out.put(c, t, &sonar_scene(run, &ch.followers, f, run.frame_dt_s()))?;
    }
    Ok(())
}

/// The run's own description beside the messages: its scenario and summary
/// as attachments, and what was kept as metadata.
fn write_description(
    w: &mut mcap::Writer<Cursor<Vec<u8>>>,
    run: &RunDir,
    frames: &[usize],
) -> Result<(), mcap::McapError> {
    let t_end = time_ns(run.t_s[*frames.last().expect("a run has frames")]);
    let scenario = toml::to_string(&run.scenario).expect("scenario serialises");
    let summary = serde_json::to_string_pretty(&run.summary).expect("summary serialises");
    for (name, media, data) in [
        ("scenario.toml", "application/toml", scenario.as_bytes()),
        ("summary.json", "application/json", summary.as_bytes()),
    ] {
        w.attach(&mcap::Attachment {
            log_time: t_end,
            create_time: t_end,
            name: name.into(),
            media_type: media.into(),
            data: std::borrow::Cow::Borrowed(data),
        })?;
    }
    let stride = if frames.len() > 1 {
        frames[1] - frames[0]
    } else {
        1
    };
    w.write_metadata(&mcap::records::Metadata {
        name: "shoal".into(),
        metadata: BTreeMap::from([
            ("scenario".to_string(), run.name.clone()),
            ("recorded_frames".to_string(), run.frames().to_string()),
            ("frames".to_string(), frames.len().to_string()),
            ("frame_stride".to_string(), stride.to_string()),
            (
                "frame_map".to_string(),
                if run.has_depth() {
                    "ENU: x east, y north, z up (z = -depth)"
                } else {
                    "ENU: x east, y north, z up"
                }
                .to_string(),
            ),
        ]),
    })
}

fn static_scene(run: &RunDir, t0: f64) -> Value {
    let mut entities = Vec::new();
    for (v, info) in run.vehicles.iter().enumerate() {
        let rgb = rgb_of(run, v);
        if !info.waypoints.is_empty() {
            let mut pts = vec![enu(info.start[0], info.start[1])];
            pts.extend(info.waypoints.iter().map(|w| enu(w[0], w[1])));
            let spheres: Vec<Value> = info
                .waypoints
                .iter()
                .map(|w| sphere(w[0], w[1], 4.0, color(rgb, 0.6)))
                .collect();
            let texts: Vec<Value> = info.waypoints.iter().enumerate().map(|(k, w)| json!({
                "pose": {"position": {"x": w[1] + 3.0, "y": w[0] + 3.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                "billboard": true, "font_size": 14.0, "scale_invariant": true, "color": color(rgb, 1.0), "text": format!("{}", k + 1),
            })).collect();
            entities.push(entity(
                t0,
                "map",
                &format!("mission/{}", info.name),
                false,
                json!({"lines": [line(0, pts, 1.5, color(rgb, 0.5))], "spheres": spheres, "texts": texts}),
            ));
        }
        let tr = &run.tracks[v];
        let step = stride_for(run.frames(), TRACK_POINTS);
        let pts: Vec<Value> = (0..run.frames())
            .step_by(step)
            .filter(|&f| tr.x_m[f].is_finite() && tr.y_m[f].is_finite())
            .map(|f| match &tr.depth {
                Some(d) => enu_depth(tr.x_m[f], tr.y_m[f], d.z_m[f]),
                None => enu(tr.x_m[f], tr.y_m[f]),
            })
            .collect();
        entities.push(entity(
            t0,
            "map",
            &format!("track/{}", info.name),
            false,
            json!({"lines": [line(0, pts, 1.0, color(rgb, 0.35))]}),
        ));
    }
    let obstacles: Vec<Value> = run
        .scenario
        .obstacle_outlines()
        .into_iter()
        .map(|ring| {
            let pts = ring.iter().map(|q| enu(q[0], q[1])).collect();
            line(1, pts, 2.0, color(OBSTACLE_RGB, 0.9))
        })
        .collect();
    if !obstacles.is_empty() {
        entities.push(entity(
            t0,
            "map",
            "obstacles",
            false,
            json!({ "lines": obstacles }),
        ));
    }
    json!({"deletions": [], "entities": entities})
}

fn vehicle_scene(run: &RunDir, t0: f64) -> Value {
    let mut entities = Vec::new();
    for (v, info) in run.vehicles.iter().enumerate() {
        let rgb = rgb_of(run, v);
        let mut parts = json!({
            "arrows": [{
                "pose": {"position": {"x": -0.8, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                "shaft_length": 1.1, "shaft_diameter": 0.19, "head_length": 0.5, "head_diameter": 0.4,
                "color": color(rgb, 1.0),
            }],
            "texts": [{
                "pose": {"position": {"x": 0.0, "y": 0.0, "z": 1.5}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                "billboard": true, "font_size": 14.0, "scale_invariant": true, "color": color(rgb, 1.0), "text": info.name,
            }],
        });
        if let Some(s) = info.sonar {
            let half = s.fov_deg.min(360.0).to_radians() / 2.0;
            let k = 24usize;
            let arc = |r: f64| -> Vec<[f64; 2]> {
                (0..=k)
                    .map(|i| {
                        let a = -half + 2.0 * half * i as f64 / k as f64;
                        [r * a.cos(), r * a.sin()]
                    })
                    .collect()
            };
            let (outer, inner) = (arc(s.max_range_m), arc(s.min_range_m));
            let p = |q: [f64; 2]| json!({"x": q[0], "y": q[1], "z": 0.0});
            let mut tri = Vec::with_capacity(6 * k);
            for i in 0..k {
                for q in [
                    inner[i],
                    outer[i],
                    outer[i + 1],
                    inner[i],
                    outer[i + 1],
                    inner[i + 1],
                ] {
                    tri.push(p(q));
                }
            }
            let mut outline: Vec<Value> = outer.iter().map(|&q| p(q)).collect();
            outline.extend(inner.iter().rev().map(|&q| p(q)));
            parts["triangles"] = json!([{
                "pose": identity_pose(), "points": tri, "color": color(rgb, 0.12), "colors": [], "indices": [],
            }]);
            parts["lines"] = json!([line(1, outline, 1.0, color(rgb, 0.5))]);
        }
        entities.push(entity(
            t0,
            &info.name,
            &format!("vehicle/{}", info.name),
            true,
            parts,
        ));
    }
    json!({"deletions": [], "entities": entities})
}

fn sonar_scene<'a>(run: &'a RunDir, followers: &[usize], f: usize, dt: f64) -> m::SceneUpdate<'a> {
    let t = run.t_s[f];
    let mut entities = Vec::with_capacity(followers.len());
    for &v in followers {
        let info = &run.vehicles[v];
        let tr = &run.tracks[v];
        let rgb = rgb_of(run, v);
        let mut spheres = Vec::new();
        let mut lines = Vec::new();
        let (x, y, psi) = (tr.x_m[f], tr.y_m[f], tr.psi_rad[f]);
        let z = depth_of(run, v, f);
        let at = |r: f64, b: f64| (x + r * (psi + b).cos(), y + r * (psi + b).sin());
        // The contact at its target's depth; detections at the follower's.
        let zt = info.target.map_or(z, |g| depth_of(run, g, f));
        // The contact: measured range/bearing if recorded, else the true target
        // position while the sensor holds it.
        // (A geometric sensor has the measured columns but leaves them empty.)
        let contact = match (&tr.range_meas_m, &tr.bearing_meas_rad) {
            (Some(r), Some(b)) if r[f].is_finite() && b[f].is_finite() => Some(at(r[f], b[f])),
            _ if tr.contact[f] == ContactState::Direct => info
                .target
                .map(|g| (run.tracks[g].x_m[f], run.tracks[g].y_m[f])),
            (Some(_), Some(_)) => None,
            _ if tr.contact[f].held() => info
                .target
                .map(|g| (run.tracks[g].x_m[f], run.tracks[g].y_m[f])),
            _ => None,
        };
        if let Some((cx, cy)) = contact {
            spheres.push(m::Sphere::at(cx, cy, zt, 1.2, m::Color::rgb([1.0; 3], 0.9)));
            lines.push(m::Line {
                kind: 0,
                pose: m::Pose {
                    position: m::Vec3::enu(0.0, 0.0),
                    orientation: m::Quat::IDENTITY,
                },
                thickness: 1.0,
                scale_invariant: true,
                points: vec![m::Vec3::enu_depth(x, y, z), m::Vec3::enu_depth(cx, cy, zt)],
                color: m::Color::rgb(rgb, 0.6),
                colors: [],
                indices: [],
            });
        }
        let lo = run.detections.partition_point(|d| d.t_s <= t - dt);
        for d in run.detections[lo..]
            .iter()
            .take_while(|d| d.t_s <= t + 1e-9)
            .filter(|d| d.vehicle == v)
        {
            let (dx, dy) = at(d.range_m, d.bearing_rad);
            let c = if d.associated {
                m::Color::rgb([1.0; 3], 1.0)
            } else {
                m::Color::rgb([0.7, 0.75, 0.8], 0.6)
            };
            spheres.push(m::Sphere::at(dx, dy, z, 0.8, c));
        }
        if let Some(s) = run.slot(v, f) {
            // At the depth the follower is commanded to, in a depth run.
            let zs = tr.depth.as_ref().map_or(0.0, |d| d.depth_cmd_m[f]);
            let zs = if zs.is_finite() { zs } else { z };
            spheres.push(m::Sphere::at(s[0], s[1], zs, 0.9, m::Color::rgb(rgb, 0.9)));
        }
        // A modem report of the target arrived: a pulse around the follower.
        if tr.reports.as_ref().is_some_and(|r| r[f] > 0.0) {
            spheres.push(m::Sphere::at(
                x,
                y,
                z,
                4.0,
                m::Color::rgb([1.0, 0.85, 0.2], 0.45),
            ));
        }
        entities.push(m::SceneEntity {
            timestamp: m::Time::of(t),
            frame_id: "map",
            id: format!("sonar/{}", info.name),
            lifetime: m::Time::ZERO,
            frame_locked: false,
            metadata: [],
            arrows: [],
            cubes: [],
            spheres,
            cylinders: [],
            lines,
            triangles: [],
            texts: [],
            models: [],
        });
    }
    m::SceneUpdate {
        deletions: [],
        entities,
    }
}

/// Serialising either a `serde_json::Value` or a typed message through one
/// `&dyn` (serde's `Serialize` is not object-safe).
mod erased {
    pub trait Json {
        fn write_json(&self, out: &mut Vec<u8>);
    }
    impl<T: serde::Serialize> Json for T {
        fn write_json(&self, out: &mut Vec<u8>) {
            serde_json::to_writer(out, self).expect("message serialises");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sonar_messages(bytes: &[u8]) -> Vec<Value> {
        mcap::MessageStream::new(bytes)
            .unwrap()
            .map(|m| m.unwrap())
            .filter(|m| m.channel.topic == "/scene/sonar")
            .map(|m| serde_json::from_slice(&m.data).unwrap())
            .collect()
    }

    #[test]
    fn frames_are_strided_to_the_budget_and_keep_the_last() {
        let tmp = tempfile::tempdir().unwrap();
        crate::output::run_dir::tests::thesis_run_dir(tmp.path(), 1);
        let run = RunDir::load(tmp.path()).unwrap();
        assert_eq!(mcap_frames(&run, DEFAULT_SAMPLE_BUDGET).len(), 8690);
        // 17380 vehicle-frames into 1000: every 18th frame, and the last.
        let f = mcap_frames(&run, 1000);
        assert_eq!(f.len(), 8690usize.div_ceil(18) + 1);
        assert_eq!((f[1], *f.last().unwrap()), (18, 8689));
        let bytes = write_mcap(&run, 1000).unwrap();
        let stats = mcap::Summary::read(&bytes).unwrap().unwrap().stats.unwrap();
        assert_eq!(stats.message_count, 7 * f.len() as u64 + 2);
        assert_eq!(stats.message_end_time, time_ns(run.t_s[8689]));
    }

    #[test]
    fn detections_of_the_last_interval_are_drawn_in_the_sonar_scene() {
        let tmp = tempfile::tempdir().unwrap();
        crate::output::run_dir::tests::thesis_run_dir(tmp.path(), 16);
        // Frames every 1 s; three detections at 2.0 s, one at 2.5 s, one at 3.0 s.
        std::fs::write(
            tmp.path().join("detections.csv"),
            "t_s,vehicle,range_m,bearing_rad,intensity_db,associated\n\
             2.0,follower,30,0,-20,1\n2.0,follower,50,0.2,-30,0\n2.0,follower,60,-0.2,-30,0\n\
             2.5,follower,31,0,-20,1\n3.0,follower,32,0,-20,1\n",
        )
        .unwrap();
        let run = RunDir::load(tmp.path()).unwrap();
        assert_eq!(run.t_s[2], 2.0);
        let msgs = sonar_messages(&write_mcap(&run, DEFAULT_SAMPLE_BUDGET).unwrap());
        let spheres = |f: usize| msgs[f]["entities"][0]["spheres"].as_array().unwrap().len();
        // Each frame has the contact and the slot; plus the detections in (t - 1 s, t].
        assert_eq!(spheres(1), 2);
        assert_eq!(spheres(2), 2 + 3);
        assert_eq!(spheres(3), 2 + 2);
        assert_eq!(spheres(4), 2);
        // The 30 m detection straight ahead of the follower, in ENU.
        let tr = &run.tracks[1];
        let d = &msgs[2]["entities"][0]["spheres"][1]["pose"]["position"];
        let (x, y) = (
            tr.x_m[2] + 30.0 * tr.psi_rad[2].cos(),
            tr.y_m[2] + 30.0 * tr.psi_rad[2].sin(),
        );
        assert!(
            (d["x"].as_f64().unwrap() - y).abs() < 1e-9
                && (d["y"].as_f64().unwrap() - x).abs() < 1e-9
        );
    }
}
