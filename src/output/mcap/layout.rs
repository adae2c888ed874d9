//! `foxglove-layout.json`: a layout to import into Foxglove for `run.mcap`.

use serde_json::json;

use crate::output::run_dir::RunDir;

/// A Foxglove layout for `run.mcap` (`foxglove-layout.json`, imported from
/// Foxglove's layout menu): a top-down 3D panel on `map` with the scene
/// topics, and plot panels of range, bearing, slot error, contact state,
/// speed and rudder (at most eight series each), and in a run with a vertical
/// plane a plot of depth.
pub fn foxglove_layout(run: &RunDir) -> String {
    const MAX_SERIES: usize = 8;
    let followers: Vec<&str> = run
        .vehicles
        .iter()
        .filter(|v| v.target.is_some())
        .map(|v| v.name.as_str())
        .take(MAX_SERIES)
        .collect();
    let all: Vec<&str> = run
        .vehicles
        .iter()
        .map(|v| v.name.as_str())
        .take(MAX_SERIES)
        .collect();
    let plot = |title: &str, paths: Vec<String>, names: &[&str]| {
        json!({
            "title": title, "showLegend": true, "legendDisplay": "floating",
            "paths": paths.iter().zip(names).map(|(p, n)| json!({
                "value": p, "enabled": true, "timestampMethod": "receiveTime", "label": n,
            })).collect::<Vec<_>>(),
        })
    };
    let sonar = |field: &str| -> Vec<String> {
        followers
            .iter()
            .map(|f| format!("/followers/{f}/sonar.{field}"))
            .collect()
    };
    let state = |field: &str| -> Vec<String> {
        all.iter()
            .map(|v| format!("/vehicles/{v}/state.{field}"))
            .collect()
    };
    // Centre and span of everything recorded, in ENU.
    let (mut n0, mut n1, mut e0, mut e1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for tr in &run.tracks {
        for (x, y) in tr.x_m.iter().zip(&tr.y_m) {
            if x.is_finite() && y.is_finite() {
                (n0, n1, e0, e1) = (n0.min(*x), n1.max(*x), e0.min(*y), e1.max(*y));
            }
        }
    }
    let (cx, cy, span) = if n0 <= n1 {
        (
            (e0 + e1) / 2.0,
            (n0 + n1) / 2.0,
            (n1 - n0).max(e1 - e0).max(50.0),
        )
    } else {
        (0.0, 0.0, 100.0)
    };
    let mut topics = serde_json::Map::new();
    for t in ["/scene/static", "/scene/vehicles", "/scene/sonar"] {
        topics.insert(t.into(), json!({"visible": true}));
    }
    let mut layout = json!({
        "configById": {
            "3D!shoal-scene": {
                "followTf": "map",
                "followMode": "follow-none",
                "cameraState": {
                    "perspective": false, "distance": 1.6 * span, "phi": 0.0, "thetaOffset": 0.0,
                    "targetOffset": [cx, cy, 0.0], "target": [0.0, 0.0, 0.0],
                    "targetOrientation": [0.0, 0.0, 0.0, 1.0], "fovy": 45.0, "near": 0.5, "far": 20.0 * span,
                },
                "layers": {"grid": {
                    "layerId": "foxglove.Grid", "instanceId": "grid", "label": "Grid", "visible": true,
                    "frameId": "map", "size": 10.0 * (span / 10.0).ceil() * 2.0, "divisions": 40,
                    "lineWidth": 1, "color": "#248eff40", "position": [cx, cy, 0.0], "rotation": [0.0, 0.0, 0.0],
                }},
                "topics": topics,
            },
            "Plot!shoal-range": plot("Range to target (m)", sonar("range_m"), &followers),
            "Plot!shoal-bearing": plot("Bearing to target (deg)", sonar("bearing_deg"), &followers),
            "Plot!shoal-slot": plot("Slot error (m)", sonar("slot_error_m"), &followers),
            "Plot!shoal-contact": plot("Contact state (0 none, 1 direct, 2 unseen, ...)", sonar("contact"), &followers),
            "Plot!shoal-speed": plot("Speed (m/s)", state("speed_mps"), &all),
            "Plot!shoal-rudder": plot("Rudder (deg)", state("rudder_deg"), &all),
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": {
            "direction": "row", "splitPercentage": 55,
            "first": "3D!shoal-scene",
            "second": {
                "direction": "column", "splitPercentage": 33.3,
                "first": {"direction": "row", "first": "Plot!shoal-range", "second": "Plot!shoal-bearing"},
                "second": {
                    "direction": "column", "splitPercentage": 50,
                    "first": {"direction": "row", "first": "Plot!shoal-slot", "second": "Plot!shoal-contact"},
                    "second": {"direction": "row", "first": "Plot!shoal-speed", "second": "Plot!shoal-rudder"},
                },
            },
        },
    });
    if run.has_depth() {
        layout["configById"]["Plot!shoal-depth"] =
            plot("Depth (m, positive down)", state("depth_m"), &all);
        let row = &mut layout["layout"]["second"]["second"]["second"];
        let rudder = row["second"].take();
        row["second"] = json!({"direction": "row", "first": rudder, "second": "Plot!shoal-depth"});
    }
    serde_json::to_string_pretty(&layout).expect("layout serialises")
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde_json::Value;

    use super::*;
    use crate::output::mcap::{DEFAULT_SAMPLE_BUDGET, write_mcap};

    #[test]
    fn layout_plots_only_topics_and_fields_the_recording_has() {
        let tmp = tempfile::tempdir().unwrap();
        crate::output::run_dir::tests::thesis_run_dir(tmp.path(), 50);
        let run = RunDir::load(tmp.path()).unwrap();
        let layout: Value = serde_json::from_str(&foxglove_layout(&run)).unwrap();
        let bytes = write_mcap(&run, DEFAULT_SAMPLE_BUDGET).unwrap();
        // First message of each topic, to check the fields.
        let mut first: BTreeMap<String, Value> = BTreeMap::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            first
                .entry(m.channel.topic.clone())
                .or_insert_with(|| serde_json::from_slice(&m.data).unwrap());
        }
        let mut checked = 0;
        for (id, panel) in layout["configById"].as_object().unwrap() {
            if let Some(paths) = panel["paths"].as_array() {
                assert!(!paths.is_empty(), "{id} plots nothing");
                for p in paths {
                    let (topic, field) = p["value"].as_str().unwrap().split_once('.').unwrap();
                    let msg = first
                        .get(topic)
                        .unwrap_or_else(|| panic!("{id}: no topic {topic}"));
                    assert!(
                        msg.get(field).is_some(),
                        "{id}: {topic} has no field {field}"
                    );
                    checked += 1;
                }
            }
            if let Some(topics) = panel["topics"].as_object() {
                for t in topics.keys() {
                    assert!(first.contains_key(t), "{id}: no topic {t}");
                }
            }
        }
        assert_eq!(
            checked,
            4 + 2 * 2,
            "four follower plots, two plots of both vehicles"
        );
        // Every panel in the tree is configured.
        let tree = layout["layout"].to_string();
        for id in layout["configById"].as_object().unwrap().keys() {
            assert!(tree.contains(&format!("\"{id}\"")), "{id} not placed");
        }
    }
}
