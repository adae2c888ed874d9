//! Every message of every preset's `run.mcap` against JSON Schemas: the
//! schema the file embeds for its channel, and for a `foxglove.*` message
//! Foxglove's own published schema (vendored in `tests/data/foxglove-schemas/`,
//! whose README names the source): each message is what its file says it is,
//! and what Foxglove expects of its type.
//!
//! The runs are the presets `shoal presets` lists (so a new preset is checked
//! without a change here), each run by the binary as a user does
//! (`shoal run P --no-plots --mcap`), `fleet-1000` shortened as in
//! `tests/preset_values.rs`. Every message of every file is checked.

mod common;
#[path = "common/mcap_check.rs"]
mod mcap_check;

use std::process::Command;

const SHOAL: &str = env!("CARGO_BIN_EXE_shoal");

/// Runs a preset with `--mcap` and returns its `run.mcap`.
fn run_mcap(preset: &str) -> Vec<u8> {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut cmd = Command::new(SHOAL);
    cmd.args(["run", preset, "--no-plots", "--mcap", "--out"])
        .arg(&out);
    for s in common::shortening(preset) {
        cmd.args(["--set", s]);
    }
    let r = cmd.output().expect("shoal run runs");
    assert!(
        r.status.success(),
        "{preset}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    std::fs::read(out.join("run.mcap")).unwrap()
}

#[test]
fn every_message_matches_its_embedded_schema_and_foxglove_s() {
    let foxglove = mcap_check::foxglove_schemas();
    let presets = common::preset_names();
    assert!(presets.len() > 1, "presets: {presets:?}");
    let mut failures = Vec::new();
    for preset in &presets {
        let checked = mcap_check::check_mcap(&run_mcap(preset), &foxglove, |_, _| {});
        assert!(checked.messages() > 0, "{preset}: no messages");
        for name in mcap_check::FOXGLOVE {
            assert!(
                checked.tallies.contains_key(&format!("foxglove {name}")),
                "{preset}: no {name} message"
            );
        }
        failures.extend(checked.failures(preset));
    }
    assert!(
        failures.is_empty(),
        "{} schemas broken:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The check fails where it should: a `null` against an embedded `number`,
/// and a `foxglove.PoseInFrame` whose pose lacks its orientation, which only
/// Foxglove's schema requires.
#[test]
fn a_message_its_schema_does_not_allow_is_caught() {
    use std::collections::BTreeMap;
    let mut w = mcap::Writer::new(std::io::Cursor::new(Vec::new())).unwrap();
    let num = br#"{"type": "object", "properties": {"x": {"type": "number"}}}"#;
    let own = w.add_schema("shoal.Test", "jsonschema", num).unwrap();
    let loose = br#"{"type": "object"}"#;
    let pose = w
        .add_schema("foxglove.PoseInFrame", "jsonschema", loose)
        .unwrap();
    let meta = BTreeMap::new();
    let a = w.add_channel(own, "/a", "json", &meta).unwrap();
    let b = w.add_channel(pose, "/b", "json", &meta).unwrap();
    let msgs: [(u16, &[u8]); 3] = [
        (a, br#"{"x": 1.5}"#),
        (a, br#"{"x": null}"#),
        (
            b,
            br#"{"timestamp": {"sec": 0, "nsec": 0}, "frame_id": "map", "pose": {"position": {"x": 0, "y": 0, "z": 0}}}"#,
        ),
    ];
    for (seq, (channel_id, data)) in msgs.into_iter().enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: seq as u32,
            log_time: seq as u64,
            publish_time: seq as u64,
        };
        w.write_to_known_channel(&header, data).unwrap();
    }
    w.finish().unwrap();
    let bytes = w.into_inner().into_inner();
    let checked = mcap_check::check_mcap(&bytes, &mcap_check::foxglove_schemas(), |_, _| {});
    assert_eq!(checked.messages(), 3);
    let broken: BTreeMap<&str, (u64, u64)> = checked
        .tallies
        .iter()
        .map(|(k, t)| (k.as_str(), (t.checked, t.broken)))
        .collect();
    assert_eq!(
        broken,
        BTreeMap::from([
            ("embedded shoal.Test", (2, 1)),
            ("embedded foxglove.PoseInFrame", (1, 0)),
            ("foxglove foxglove.PoseInFrame", (1, 1)),
        ])
    );
    let failures = checked.failures("test").join("\n");
    assert!(failures.contains("/x (type)"), "{failures}");
    assert!(failures.contains("orientation"), "{failures}");
}
