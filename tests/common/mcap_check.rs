//! Every message of a `run.mcap` against JSON Schemas: the schema the file
//! embeds for its channel, and for a `foxglove.*` message Foxglove's own
//! published schema (vendored in `tests/data/foxglove-schemas/`, whose README
//! names the source), with the `jsonschema` crate: for the integration tests
//! that check a recording (`tests/mcap_schemas.rs`, every preset's file;
//! `tests/seams.rs`, the file of a follower flown from outside).

use std::collections::BTreeMap;
use std::path::Path;

use jsonschema::Validator;
use serde_json::Value;

/// Foxglove's schemas the files use, by schema name.
pub const FOXGLOVE: [&str; 3] = [
    "foxglove.FrameTransforms",
    "foxglove.PoseInFrame",
    "foxglove.SceneUpdate",
];

/// Foxglove's published schema for a `foxglove.*` name.
fn foxglove_schema(name: &str) -> Validator {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/foxglove-schemas")
        .join(format!("{}.json", name.trim_start_matches("foxglove.")));
    let text = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e} (a schema not vendored?)", file.display()));
    let schema: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(schema["title"], name, "{}", file.display());
    jsonschema::validator_for(&schema).unwrap()
}

/// Foxglove's published schemas, by name.
pub fn foxglove_schemas() -> BTreeMap<&'static str, Validator> {
    FOXGLOVE.iter().map(|n| (*n, foxglove_schema(n))).collect()
}

/// What broke one schema: messages checked, messages that broke it, and its
/// errors by where (the instance path, array indices as `*`) and keyword,
/// each counted and with its first message.
#[derive(Default)]
pub struct Tally {
    pub checked: u64,
    pub broken: u64,
    errors: BTreeMap<String, (u64, String)>,
}

impl Tally {
    fn check(&mut self, v: &Validator, topic: &str, msg: &Value) {
        self.checked += 1;
        let mut errors = v.iter_errors(msg).peekable();
        if errors.peek().is_none() {
            return;
        }
        self.broken += 1;
        for e in errors {
            let path: Vec<&str> = e
                .instance_path()
                .as_str()
                .split('/')
                .map(|s| if s.parse::<u64>().is_ok() { "*" } else { s })
                .collect();
            let key = format!("{} ({})", path.join("/"), e.kind().keyword());
            let slot = self
                .errors
                .entry(key)
                .or_insert_with(|| (0, format!("{topic} {}: {e}", e.instance_path())));
            slot.0 += 1;
        }
    }

    /// The messages that broke it and why.
    pub fn report(&self) -> String {
        let mut s = format!("{} of {} messages break it:", self.broken, self.checked);
        for (k, (n, first)) in &self.errors {
            s.push_str(&format!("\n    {k}: {n} times, first {first}"));
        }
        s
    }
}

/// What checking a file found: per schema (`embedded NAME` or `foxglove
/// NAME`) its tally.
pub struct Checked {
    pub tallies: BTreeMap<String, Tally>,
}

impl Checked {
    /// Every schema some message broke, with why, each line prefixed by `what`.
    pub fn failures(&self, what: &str) -> Vec<String> {
        self.tallies
            .iter()
            .filter(|(_, t)| t.broken > 0)
            .map(|(schema, t)| format!("{what}: {schema}: {}", t.report()))
            .collect()
    }

    /// Messages checked against some schema (each is checked against its
    /// embedded one, so this is every message of the file).
    pub fn messages(&self) -> u64 {
        self.tallies
            .iter()
            .filter(|(k, _)| k.starts_with("embedded "))
            .map(|(_, t)| t.checked)
            .sum()
    }
}

/// Checks every message of the MCAP file `bytes` against the schema of its
/// channel and, for a `foxglove.*` one, Foxglove's; `each` sees every
/// message (its topic and JSON) too.
///
/// # Panics
/// If the file does not read, a channel has no JSON Schema or no JSON
/// messages, a message is not JSON, an embedded schema is not a JSON Schema,
/// a `foxglove.*` schema has no published schema in `foxglove`, or the
/// messages read are not as many as the file's statistics count.
pub fn check_mcap(
    bytes: &[u8],
    foxglove: &BTreeMap<&str, Validator>,
    mut each: impl FnMut(&str, &Value),
) -> Checked {
    let mut embedded: BTreeMap<u16, Validator> = BTreeMap::new();
    let mut tallies: BTreeMap<String, Tally> = BTreeMap::new();
    let mut read = 0;
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        read += 1;
        let topic = m.channel.topic.as_str();
        let s = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(
            (s.encoding.as_str(), m.channel.message_encoding.as_str()),
            ("jsonschema", "json"),
            "{topic}"
        );
        let msg: Value = serde_json::from_slice(&m.data).expect("a message is JSON");
        let v = embedded.entry(s.id).or_insert_with(|| {
            let schema: Value = serde_json::from_slice(&s.data).expect("a schema is JSON");
            jsonschema::validator_for(&schema)
                .unwrap_or_else(|e| panic!("{}: not a JSON Schema: {e}", s.name))
        });
        tallies
            .entry(format!("embedded {}", s.name))
            .or_default()
            .check(v, topic, &msg);
        if s.name.starts_with("foxglove.") {
            let v = foxglove
                .get(s.name.as_str())
                .unwrap_or_else(|| panic!("{}: no published schema vendored", s.name));
            tallies
                .entry(format!("foxglove {}", s.name))
                .or_default()
                .check(v, topic, &msg);
        }
        each(topic, &msg);
    }
    let summary = mcap::Summary::read(bytes).unwrap().expect("a summary");
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(read, stats.message_count, "messages read against the count");
    Checked { tallies }
}
