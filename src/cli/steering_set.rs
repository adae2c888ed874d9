//! Which steering coefficient set each vehicle flies with, for `shoal check`
//! and `shoal model`.

use shoal::model::{SteeringParams, SteeringSet};
use shoal::scenario::Scenario;

use super::out::num;

/// `thesis`, or `prestero at 1.543 m/s`, with the keys that replace the
/// set's values: `thesis, y_v and n_r replaced`.
pub fn describe(p: &SteeringParams) -> String {
    let mut s = match p.coefficients {
        SteeringSet::Thesis => "thesis".to_string(),
        SteeringSet::Prestero => format!("prestero at {} m/s", num(p.speed_mps, 6)),
    };
    let replaced = p.replaced();
    if !replaced.is_empty() {
        s.push_str(&format!(", {} replaced", replaced.join(", ")));
    }
    s
}

/// One line for the whole scenario: each description with the vehicles
/// that have it (three named, then a count).
pub fn summary(sc: &Scenario) -> String {
    let mut groups: Vec<(String, Vec<&str>)> = Vec::new();
    for (name, v) in &sc.vehicles {
        let d = match v.steering_params() {
            Some(p) => describe(&p),
            None => format!("model kind {}", v.model.kind()),
        };
        match groups.iter_mut().find(|g| g.0 == d) {
            Some(g) => g.1.push(name),
            None => groups.push((d, vec![name])),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(d, names)| {
            let mut who = names.iter().take(3).copied().collect::<Vec<_>>().join(", ");
            if names.len() > 3 {
                who.push_str(&format!(" and {} more", names.len() - 3));
            }
            format!("{d} ({who})")
        })
        .collect();
    format!("steering coefficients: {}", parts.join("; "))
}
