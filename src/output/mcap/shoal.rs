//! The `shoal.*` message types, each declared once as a list of [`Field`]s
//! (name, JSON type, whether it may be null, unit, doc, and how its value is
//! read from the run at a frame), from which both its JSON encoding
//! ([`Message::at`]) and its JSON Schema ([`Message::schema`]) are made, so
//! the two cannot disagree. A field that mirrors a trace column takes its
//! name, unit and doc from the record's declaration
//! ([`declared`]); one that converts a
//! column (radians to degrees) takes the column's doc.
//!
//! Missing values: every declared field is in every message (the schema
//! lists them all as `required`, and no others), and a field that can be
//! missing has the type `["number", "null"]` (or `["integer", "null"]`) and is
//! `null` where it is: NaN in the trace (a mission vehicle's range), or a
//! column the run does not record (`reports` without a modem or dead
//! reckoning). A field of a feature the run lacks altogether (the vertical
//! plane's) is not declared for that run, so neither its schema nor its
//! messages have it. A missing value in a field not declared to allow it is
//! an error of the writer, not written.

use std::borrow::Cow;

use serde::ser::{Error, Serialize, SerializeMap, Serializer};
use serde_json::{Value, json};

use crate::angle::{rad_to_deg, ssa};
use crate::output::run_dir::{DepthTrack, RunDir, Track, declared};
use crate::record::{Column, Kind};
use crate::sensor::ContactState;

/// Where a message is taken: vehicle `v` of the run at frame `f`.
#[derive(Clone, Copy)]
pub struct At<'a> {
    /// The run.
    pub run: &'a RunDir,
    /// The vehicle's index.
    pub v: usize,
    /// The frame.
    pub f: usize,
}

impl<'a> At<'a> {
    fn track(&self) -> &'a Track {
        &self.run.tracks[self.v]
    }

    /// The frame's value of an optional column of the track (NaN without it).
    fn of(&self, col: &Option<Vec<f64>>) -> f64 {
        col.as_ref().map_or(f64::NAN, |c| c[self.f])
    }

    /// The frame's value of a column of the vertical plane (NaN without one).
    fn depth(&self, col: fn(&DepthTrack) -> &Vec<f64>) -> f64 {
        self.track()
            .depth
            .as_ref()
            .map_or(f64::NAN, |d| col(d)[self.f])
    }
}

/// How a field's value is read, which is also its JSON type.
#[derive(Clone, Copy)]
pub enum Get {
    /// A JSON number; NaN or infinite is missing.
    Number(fn(&At) -> f64),
    /// A JSON integer; `None` is missing.
    Integer(fn(&At) -> Option<u64>),
    /// A JSON string.
    Text(fn(&At) -> &'static str),
}

impl Get {
    fn json_type(self) -> &'static str {
        match self {
            Get::Number(_) => "number",
            Get::Integer(_) => "integer",
            Get::Text(_) => "string",
        }
    }
}

/// One field of a message type.
#[derive(Clone)]
pub struct Field {
    /// Its name (with its unit where it has one, as the trace's columns).
    pub name: Cow<'static, str>,
    /// Its unit (empty for none).
    pub unit: &'static str,
    /// What it is.
    pub doc: Cow<'static, str>,
    /// Whether it may be null (a missing value).
    pub nullable: bool,
    /// When it is null, if the doc says (empty if not).
    pub when_null: &'static str,
    /// How its value is read, and so its JSON type.
    pub get: Get,
}

impl Field {
    /// A field of its own (not a trace column's), never null.
    fn new(
        name: &'static str,
        unit: &'static str,
        doc: impl Into<Cow<'static, str>>,
        get: Get,
    ) -> Field {
        Field {
            name: name.into(),
            unit,
            doc: doc.into(),
            nullable: false,
            when_null: "",
            get,
        }
    }

    /// The trace column `name` as it is: its name, unit and doc, null where
    /// it is missing (any column but the run's own may be).
    ///
    /// # Panics
    /// If the column's kind is not of `get`'s JSON type.
    fn column(name: &str, get: Get) -> Field {
        let c = declared(name);
        let fits = match get {
            Get::Number(_) => c.kind == Kind::Real,
            Get::Integer(_) => matches!(c.kind, Kind::Count | Kind::Index),
            Get::Text(_) => matches!(c.kind, Kind::Word | Kind::Vehicle),
        };
        assert!(
            fits,
            "column '{}' is not a JSON {}",
            c.name,
            get.json_type()
        );
        Field {
            name: c.name.into(),
            unit: c.unit,
            doc: c.doc.into(),
            nullable: c.provider != crate::record::Provider::Run,
            when_null: "",
            get,
        }
    }

    /// A trace column in radians (or radians a second) given in degrees:
    /// its doc, its name's unit suffix in degrees (`_rad` to `_deg`,
    /// `_radps` to `_degps`), null where it is missing.
    fn degrees(name: &str, get: fn(&At) -> f64) -> Field {
        let c: &Column = declared(name);
        let (stem, unit, suffix) = if let Some(s) = c.name.strip_suffix("_radps") {
            (s, "deg/s", "_degps")
        } else if let Some(s) = c.name.strip_suffix("_rad") {
            (s, "deg", "_deg")
        } else {
            panic!("column '{}' is not in radians", c.name)
        };
        Field {
            name: format!("{stem}{suffix}").into(),
            unit,
            doc: c.doc.into(),
            nullable: true,
            when_null: "",
            get: Get::Number(get),
        }
    }

    /// The field under another name.
    fn named(mut self, name: &'static str) -> Field {
        self.name = name.into();
        self
    }

    /// The field with another doc.
    fn doc(mut self, doc: impl Into<Cow<'static, str>>) -> Field {
        self.doc = doc.into();
        self
    }

    /// The field declared never null (the writer guarantees a value).
    fn never_null(mut self) -> Field {
        self.nullable = false;
        self
    }

    /// The field declared possibly null.
    fn or_null(mut self) -> Field {
        self.nullable = true;
        self
    }

    /// The field declared possibly null, its description saying when.
    fn null_when(mut self, when: &'static str) -> Field {
        self.when_null = when;
        self.or_null()
    }

    /// Its JSON Schema.
    fn schema(&self) -> Value {
        let ty = self.get.json_type();
        let mut description = self.doc.to_string();
        if !self.unit.is_empty() {
            description = format!("{description}, {}", self.unit);
        }
        if !self.when_null.is_empty() {
            description = format!("{description}; null {}", self.when_null);
        }
        json!({
            "type": if self.nullable { json!([ty, "null"]) } else { json!(ty) },
            "description": description,
        })
    }
}

/// A `shoal.*` message type: its schema name, doc and fields.
pub struct Message {
    /// The schema name (`shoal.FollowerSonar`).
    pub name: &'static str,
    /// What a message is.
    pub doc: &'static str,
    /// Its fields, in the order written.
    pub fields: Vec<Field>,
}

impl Message {
    /// Its JSON Schema: an object of exactly the declared fields.
    pub fn schema(&self) -> Value {
        let properties: serde_json::Map<String, Value> = self
            .fields
            .iter()
            .map(|f| (f.name.to_string(), f.schema()))
            .collect();
        let required: Vec<&str> = self.fields.iter().map(|f| f.name.as_ref()).collect();
        json!({
            "title": self.name,
            "description": self.doc,
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": false,
        })
    }

    /// The message at `at`, to serialise (its JSON encoding).
    pub fn at<'a>(&'a self, at: At<'a>) -> Encoded<'a> {
        Encoded { msg: self, at }
    }
}

/// A message's values at one place, serialised field by field as declared.
pub struct Encoded<'a> {
    msg: &'a Message,
    at: At<'a>,
}

impl Serialize for Encoded<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.msg.fields.len()))?;
        for f in &self.msg.fields {
            let name = f.name.as_ref();
            let present = match f.get {
                Get::Number(get) => {
                    let x = get(&self.at);
                    if x.is_finite() {
                        map.serialize_entry(name, &x)?;
                    }
                    x.is_finite()
                }
                Get::Integer(get) => match get(&self.at) {
                    Some(n) => {
                        map.serialize_entry(name, &n)?;
                        true
                    }
                    None => false,
                },
                Get::Text(get) => {
                    map.serialize_entry(name, get(&self.at))?;
                    true
                }
            };
            if !present {
                if !f.nullable {
                    return Err(S::Error::custom(format!(
                        "{}: field '{name}' is missing but declared never null",
                        self.msg.name
                    )));
                }
                map.serialize_entry(name, &None::<f64>)?;
            }
        }
        map.end()
    }
}

/// `shoal.VehicleState`: a vehicle at a frame, written for a vehicle whose
/// position and heading are recorded there; `depth`: the run has a vertical
/// plane (its fields are declared).
pub fn vehicle_state(depth: bool) -> Message {
    let mut fields = vec![
        Field::column("t_s", Get::Number(|a| a.run.t_s[a.f])),
        Field::column("x_m", Get::Number(|a| a.track().x_m[a.f]))
            .doc("north, a component of the vehicle's state")
            .never_null(),
        Field::column("y_m", Get::Number(|a| a.track().y_m[a.f]))
            .doc("east, a component of the vehicle's state")
            .never_null(),
        Field::degrees("psi_rad", |a| rad_to_deg(a.track().psi_rad[a.f]))
            .named("heading_deg")
            .doc("heading, clockwise from north (not wrapped)")
            .never_null(),
        Field::degrees("r_radps", |a| rad_to_deg(a.track().r_radps[a.f]))
            .named("yaw_rate_degps")
            .doc("yaw rate, positive clockwise"),
        Field::column("speed_mps", Get::Number(|a| a.track().speed_mps[a.f])),
        Field::degrees("rudder_rad", |a| rad_to_deg(a.track().rudder_rad[a.f])),
    ];
    if depth {
        fields.extend([
            Field::column("z_m", Get::Number(|a| a.depth(|d| &d.z_m)))
                .named("depth_m")
                .doc("depth, positive down"),
            Field::degrees("theta_rad", |a| rad_to_deg(a.depth(|d| &d.theta_rad)))
                .named("pitch_deg")
                .doc("pitch, positive nose up"),
            Field::column("depth_cmd_m", Get::Number(|a| a.depth(|d| &d.depth_cmd_m))),
            Field::column(
                "altitude_m",
                Get::Number(|a| {
                    let d = a.track().depth.as_ref();
                    d.map_or(f64::NAN, |d| a.of(&d.altitude_m))
                }),
            )
            .null_when("without a seabed"),
        ]);
    }
    Message {
        name: "shoal.VehicleState",
        doc: "a vehicle's state at a recorded step",
        fields,
    }
}

/// The contact codes written: `0 none, 1 direct, ...`.
fn contact_codes() -> String {
    let codes: Vec<String> = ContactState::ALL
        .iter()
        .map(|&c| format!("{} {}", c as u8, c.as_str()))
        .collect();
    format!("the contact state as a number: {}", codes.join(", "))
}

/// The follower's commanded range and bearing (NaN without them).
fn command(a: &At) -> (f64, f64) {
    a.run.vehicles[a.v].command.unwrap_or((f64::NAN, f64::NAN))
}

/// `shoal.FollowerSonar`: what a follower has of its target at a frame.
pub fn follower_sonar() -> Message {
    Message {
        name: "shoal.FollowerSonar",
        doc: "a follower's target, commands and contact at a recorded step",
        fields: vec![
            Field::column("t_s", Get::Number(|a| a.run.t_s[a.f])),
            Field::column("range_m", Get::Number(|a| a.track().range_m[a.f])),
            Field::degrees("bearing_rad", |a| {
                rad_to_deg(ssa(a.track().bearing_rad[a.f]))
            })
            .doc("true bearing to the target off own heading, wrapped to [-180, 180)"),
            Field::new(
                "range_cmd_m",
                "m",
                "commanded range R_com",
                Get::Number(|a| command(a).0),
            )
            .or_null(),
            Field::new(
                "bearing_cmd_deg",
                "deg",
                "commanded bearing B_com",
                Get::Number(|a| rad_to_deg(command(a).1)),
            )
            .or_null(),
            Field::new(
                "slot_error_m",
                "m",
                "distance from the follower to its slot",
                Get::Number(|a| a.run.slot_error_m(a.v, a.f)),
            )
            .or_null(),
            Field::new(
                "contact",
                "",
                contact_codes(),
                Get::Integer(|a| Some(a.track().contact[a.f] as u64)),
            ),
            Field::column("contact", Get::Text(|a| a.track().contact[a.f].as_str()))
                .named("contact_state")
                .never_null(),
            Field::column(
                "range_meas_m",
                Get::Number(|a| a.of(&a.track().range_meas_m)),
            )
            .null_when("without one"),
            Field::degrees("bearing_meas_rad", |a| {
                rad_to_deg(a.of(&a.track().bearing_meas_rad))
            })
            .null_when("without one"),
            Field::column(
                "reports",
                Get::Integer(|a| {
                    let r = a.of(&a.track().reports);
                    (r.is_finite() && r >= 0.0).then_some(r as u64)
                }),
            )
            .null_when("in a run without a modem or dead reckoning"),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schema_lists_the_fields_encoded_with_their_types() {
        let tmp = tempfile::tempdir().unwrap();
        crate::output::run_dir::tests::thesis_run_dir(tmp.path(), 500);
        let run = RunDir::load(tmp.path()).unwrap();
        for msg in [vehicle_state(false), vehicle_state(true), follower_sonar()] {
            let schema = msg.schema();
            let at = At {
                run: &run,
                v: 1,
                f: 3,
            };
            let v: Value = serde_json::to_value(msg.at(at)).unwrap();
            let props = schema["properties"].as_object().unwrap();
            let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
            assert_eq!(keys, props.keys().collect::<Vec<_>>(), "{}", msg.name);
            for (k, x) in v.as_object().unwrap() {
                let ty = &props[k]["type"];
                let want = match x {
                    Value::Null => "null",
                    Value::Number(n) if n.is_u64() => "integer",
                    Value::Number(_) => "number",
                    Value::String(_) => "string",
                    _ => panic!("{k}: {x}"),
                };
                let ok = ty == want
                    || ty.as_array().is_some_and(|t| t.iter().any(|t| t == want))
                    || (want == "integer" && ty.to_string().contains("number"));
                assert!(ok, "{}: {k} = {x} against {ty}", msg.name);
            }
        }
        // The follower's sonar of the thesis: no measurement, no reports.
        let v = serde_json::to_value(follower_sonar().at(At {
            run: &run,
            v: 1,
            f: 3,
        }))
        .unwrap();
        assert!(v["range_meas_m"].is_null() && v["reports"].is_null());
        assert_eq!(v["contact"], 1);
        assert_eq!(v["contact_state"], "direct");
        let s = follower_sonar().schema();
        assert_eq!(
            s["properties"]["range_m"]["description"],
            "true range to the target, m"
        );
        assert_eq!(
            s["properties"]["range_meas_m"]["type"],
            json!(["number", "null"])
        );
        assert_eq!(s["properties"]["contact_state"]["type"], "string");
        assert!(
            s["properties"]["contact"]["description"]
                .as_str()
                .unwrap()
                .ends_with("9 reckoned, 10 no-track")
        );
    }

    #[test]
    fn a_missing_value_where_none_is_declared_is_an_error() {
        let tmp = tempfile::tempdir().unwrap();
        crate::output::run_dir::tests::thesis_run_dir(tmp.path(), 500);
        let mut run = RunDir::load(tmp.path()).unwrap();
        run.tracks[0].x_m[2] = f64::NAN;
        let at = At {
            run: &run,
            v: 0,
            f: 2,
        };
        let e = serde_json::to_string(&vehicle_state(false).at(at)).unwrap_err();
        assert!(e.to_string().contains("field 'x_m' is missing"), "{e}");
    }
}
