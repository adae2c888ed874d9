//! `run.mcap` read back with the `mcap` crate: topics, schemas, message
//! counts, time range and message contents match the run's `trace.csv`
//! (parsed here on its own, not through the writer's loader).

use std::collections::BTreeMap;
use std::process::Command;

use serde_json::Value;

const SHOAL: &str = env!("CARGO_BIN_EXE_shoal");

/// trace.csv rows as (step, t_s, vehicle, x_m, y_m, psi_rad, range_m).
fn trace_rows(text: &str) -> Vec<(u64, f64, String, f64, f64, f64, f64)> {
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cs, ct, cv, cx, cy, cp, cr) = (
        col("step"),
        col("t_s"),
        col("vehicle"),
        col("x_m"),
        col("y_m"),
        col("psi_rad"),
        col("range_m"),
    );
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let f = |i: usize| c[i].parse::<f64>().unwrap_or(f64::NAN);
            (
                c[cs].parse().unwrap(),
                f(ct),
                c[cv].to_string(),
                f(cx),
                f(cy),
                f(cp),
                f(cr),
            )
        })
        .collect()
}

fn run_with_mcap(every: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("thesis");
    let o = Command::new(SHOAL)
        .args([
            "run",
            "thesis",
            "--no-plots",
            "--mcap",
            "--every",
            every,
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (tmp, out)
}

#[test]
fn mcap_matches_the_thesis_run() {
    let (_tmp, out) = run_with_mcap("1");
    let rows = trace_rows(&std::fs::read_to_string(out.join("trace.csv")).unwrap());
    let bytes = std::fs::read(out.join("run.mcap")).unwrap();

    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut schemas: BTreeMap<String, (String, String, String)> = BTreeMap::new();
    let (mut t_min, mut t_max) = (u64::MAX, 0u64);
    let mut follower_poses = Vec::new();
    let mut follower_sonar = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.clone();
        let s = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        schemas.insert(
            topic.clone(),
            (
                s.name.clone(),
                s.encoding.clone(),
                m.channel.message_encoding.clone(),
            ),
        );
        serde_json::from_slice::<Value>(&s.data).expect("schema is JSON");
        *counts.entry(topic.clone()).or_default() += 1;
        t_min = t_min.min(m.log_time);
        t_max = t_max.max(m.log_time);
        let v: Value = serde_json::from_slice(&m.data).expect("message is JSON");
        match topic.as_str() {
            "/vehicles/follower/pose" => follower_poses.push((m.log_time, v)),
            "/followers/follower/sonar" => follower_sonar.push(v),
            _ => {}
        }
    }

    let frames = rows.iter().filter(|r| r.2 == "leader").count() as u64;
    assert_eq!(frames, 8690);
    let per_frame = [
        ("/tf", "foxglove.FrameTransforms"),
        ("/scene/sonar", "foxglove.SceneUpdate"),
        ("/vehicles/leader/pose", "foxglove.PoseInFrame"),
        ("/vehicles/leader/state", "shoal.VehicleState"),
        ("/vehicles/follower/pose", "foxglove.PoseInFrame"),
        ("/vehicles/follower/state", "shoal.VehicleState"),
        ("/followers/follower/sonar", "shoal.FollowerSonar"),
    ];
    let once = [
        ("/scene/static", "foxglove.SceneUpdate"),
        ("/scene/vehicles", "foxglove.SceneUpdate"),
    ];
    let mut want: BTreeMap<String, u64> = BTreeMap::new();
    for (t, _) in per_frame {
        want.insert(t.into(), frames);
    }
    for (t, _) in once {
        want.insert(t.into(), 1);
    }
    assert_eq!(counts, want, "topics and message counts");
    for (t, name) in per_frame.iter().chain(once.iter()) {
        assert_eq!(
            schemas[*t],
            (name.to_string(), "jsonschema".into(), "json".into()),
            "{t}"
        );
    }
    // Time range: the first and last recorded step, in ns of simulated time.
    let (t0, t1) = (rows[0].1, rows.last().unwrap().1);
    assert_eq!((t_min, t_max), (0, 543_062_500_000));
    assert_eq!(t1, 543.0625);
    assert_eq!(t0, 0.0);
    // The summary section agrees.
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary section");
    let stats = summary.stats.unwrap();
    assert_eq!(stats.message_count, 7 * frames + 2);
    assert_eq!(
        (stats.message_start_time, stats.message_end_time),
        (t_min, t_max)
    );
    assert_eq!(stats.channel_count, 9);
    assert_eq!((stats.attachment_count, stats.metadata_count), (2, 1));
    let names: Vec<&str> = summary
        .attachment_indexes
        .iter()
        .map(|a| a.name.as_str())
        .collect();
    assert_eq!(names, ["scenario.toml", "summary.json"]);
    let attached = mcap::read::attachment(&bytes, &summary.attachment_indexes[0]).unwrap();
    let scenario: toml::Table =
        toml::from_str(std::str::from_utf8(&attached.data).unwrap()).unwrap();
    assert_eq!(scenario["name"].as_str(), Some("thesis"));
    let meta = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(meta.name, "shoal");
    assert_eq!(meta.metadata["frames"], "8690");
    assert_eq!(meta.metadata["frame_stride"], "1");

    // Contents: the follower's poses are the trace's positions in east-north-up,
    // with yaw = pi/2 - psi; its sonar topic carries the trace's range.
    let follower: Vec<_> = rows.iter().filter(|r| r.2 == "follower").collect();
    for k in [0usize, 1234, 8689] {
        let (log_time, p) = &follower_poses[k];
        let r = follower[k];
        assert_eq!(*log_time, (r.1 * 1e9).round() as u64);
        let pos = &p["pose"]["position"];
        assert_eq!(pos["x"].as_f64().unwrap(), r.4, "east");
        assert_eq!(pos["y"].as_f64().unwrap(), r.3, "north");
        let q = &p["pose"]["orientation"];
        let yaw = 2.0 * q["z"].as_f64().unwrap().atan2(q["w"].as_f64().unwrap());
        let d = (yaw - (std::f64::consts::FRAC_PI_2 - r.5)).rem_euclid(std::f64::consts::TAU);
        assert!(
            d.min(std::f64::consts::TAU - d) < 1e-12,
            "yaw {yaw} for psi {}",
            r.5
        );
        assert_eq!(follower_sonar[k]["range_m"].as_f64().unwrap(), r.6);
        assert_eq!(follower_sonar[k]["contact_state"], "direct");
    }
}

#[test]
fn recording_interval_sets_the_message_count() {
    let (_tmp, out) = run_with_mcap("10");
    let bytes = std::fs::read(out.join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let stats = summary.stats.unwrap();
    // Steps 0, 10, ..., 8680: 869 frames.
    assert_eq!(stats.message_count, 7 * 869 + 2);
    assert_eq!(stats.message_end_time, 542_500_000_000);
}
