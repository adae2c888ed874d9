//! A run's summary as flat columns: nested keys joined with `.`; array elements
//! named by their `name` (or `vehicle`) field when they have one, else by index.
//! Generic: any field added to [`Summary`](crate::run::Summary) becomes a column.

use super::table::Cell;

/// Flattens a JSON value into `(column, cell)` pairs, in field order.
pub fn flatten(value: &serde_json::Value) -> Vec<(String, Cell)> {
    let mut out = Vec::new();
    walk(value, String::new(), &mut out);
    out
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// The field that names an array element, if any.
fn label(v: &serde_json::Value) -> Option<(&'static str, &str)> {
    ["name", "vehicle"]
        .into_iter()
        .find_map(|k| v.get(k).and_then(|n| n.as_str()).map(|n| (k, n)))
}

fn walk(value: &serde_json::Value, prefix: String, out: &mut Vec<(String, Cell)>) {
    use serde_json::Value as J;
    match value {
        J::Object(map) => {
            for (k, v) in map {
                walk(v, join(&prefix, k), out);
            }
        }
        J::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                match (item, label(item)) {
                    (J::Object(map), Some((field, name))) => {
                        let p = join(&prefix, name);
                        for (k, v) in map.iter().filter(|(k, _)| k.as_str() != field) {
                            walk(v, join(&p, k), out);
                        }
                    }
                    _ => walk(item, join(&prefix, &i.to_string()), out),
                }
            }
        }
        leaf => out.push((prefix, Cell::from_json(leaf))),
    }
}

/// The columns a summary can flatten to: those it has, and the prefixes
/// under which other runs may have more (a null that another run fills with
/// an object, an empty list that another run fills).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    /// The columns, and whether each may hold numbers (not text).
    exact: Vec<(String, bool)>,
    open: Vec<String>,
}

impl Columns {
    /// The columns of one summary's JSON.
    pub fn of(value: &serde_json::Value) -> Columns {
        let mut c = Columns::default();
        for (name, cell) in flatten(value) {
            if cell == Cell::Empty {
                c.open.push(name.clone());
            }
            let numeric = matches!(cell, Cell::Empty | Cell::Int(_) | Cell::Float(_));
            c.exact.push((name, numeric));
        }
        empty_lists(value, String::new(), &mut c.open);
        c
    }

    /// True when a run may have a numeric column of that name.
    pub fn admits(&self, name: &str) -> bool {
        self.exact.iter().any(|(c, numeric)| *numeric && c == name)
            || self.open.iter().any(|p| {
                name.len() > p.len()
                    && name.starts_with(p.as_str())
                    && name.as_bytes()[p.len()] == b'.'
            })
    }

    /// The numeric columns it has, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.exact
            .iter()
            .filter(|(_, numeric)| *numeric)
            .map(|(c, _)| c.as_str())
    }
}

/// The column prefixes of empty lists.
fn empty_lists(value: &serde_json::Value, prefix: String, out: &mut Vec<String>) {
    use serde_json::Value as J;
    match value {
        J::Object(map) => {
            for (k, v) in map {
                empty_lists(v, join(&prefix, k), out);
            }
        }
        J::Array(items) if items.is_empty() => out.push(prefix),
        J::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                match (item, label(item)) {
                    (J::Object(map), Some((field, name))) => {
                        let p = join(&prefix, name);
                        for (k, v) in map.iter().filter(|(k, _)| k.as_str() != field) {
                            empty_lists(v, join(&p, k), out);
                        }
                    }
                    _ => empty_lists(item, join(&prefix, &i.to_string()), out),
                }
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn nests_names_and_indexes() {
        let v = json!({
            "steps": 10,
            "stop": "done",
            "followers": [{"name": "f1", "rms_m": 0.5, "after": {"n": 3}, "t_s": null}],
            "waypoints": [{"vehicle": "lead", "reached_s": [1.5, 2.0]}],
            "vehicles": ["lead", "f1"],
        });
        let got = flatten(&v);
        let names: Vec<&str> = got.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            names,
            vec![
                "steps",
                "stop",
                "followers.f1.rms_m",
                "followers.f1.after.n",
                "followers.f1.t_s",
                "waypoints.lead.reached_s.0",
                "waypoints.lead.reached_s.1",
                "vehicles.0",
                "vehicles.1",
            ]
        );
        assert_eq!(got[0].1, Cell::Int(10));
        assert_eq!(got[2].1, Cell::Float(0.5));
        assert_eq!(got[4].1, Cell::Empty);
        assert_eq!(got[1].1, Cell::Text("done".into()));
    }

    #[test]
    fn the_thesis_summary_flattens_with_units_in_the_names() {
        let p = crate::scenario::preset("thesis").unwrap();
        let sc = crate::scenario::load(p.toml, "preset thesis", "thesis", &[])
            .unwrap()
            .scenario;
        let s = crate::run::run_metrics_only(&sc).unwrap();
        let cols = flatten(&serde_json::to_value(&s).unwrap());
        let get = |k: &str| cols.iter().find(|(c, _)| c == k).map(|(_, v)| v.clone());
        assert_eq!(get("steps"), Some(Cell::Int(8690)));
        let rms = s.followers[0]
            .after_convergence
            .as_ref()
            .unwrap()
            .range_rms_error_m;
        assert_eq!(
            get("followers.follower.after_convergence.range_rms_error_m"),
            Some(Cell::Float(rms))
        );
        assert_eq!(
            get("final_states.leader.x_m"),
            Some(Cell::Float(s.final_states[0].state["x_m"]))
        );
        assert_eq!(
            get("waypoints.leader.reached_s.6"),
            Some(Cell::Float(543.0625))
        );
    }
}
