//! Every preset's `trace.csv` and `detections.csv`, byte for byte, against the
//! files the code before the core was reshaped into its stage pipeline wrote
//! (commit edfa019, `shoal run PRESET --no-plots`, and the variants below with
//! their `--set`s). The reference is that earlier implementation, not this
//! one: a change that moves any value by one ulp fails here. (The preset that
//! was then `thesis-corrected` is `thesis-corrected-ideal` now; the name
//! `thesis-corrected` went to the same mission with physical actuators.)

use sha2::{Digest, Sha256};
use shoal::output::{write_detections_csv, write_trace_csv};

mod common;

/// (preset, overrides, SHA-256 of trace.csv, of detections.csv if written).
const GOLDEN: &[(&str, &[&str], &str, Option<&str>)] = &[
    (
        "thesis",
        &[],
        "8de4796d3a3127dd98864a3f01d135a8cedfb0a7633700ab888f9956c0937e37",
        None,
    ),
    (
        "thesis-current",
        &[],
        "54e3f4e025468e732b5eb7d94fcb9c010141fe275137fdfa149fe91fb92ff6cd",
        None,
    ),
    (
        "thesis-corrected-ideal",
        &[],
        "e40a961dbe202c21d92902856b0071db6a7de21325202b71d4fe2009684e1557",
        None,
    ),
    (
        "thesis-sonar",
        &[],
        "18594605fa124be6933566bafc63773a0610e332c9fc783243e523f15aea6596",
        Some("0a50c7f31849f8e62db8fe5fc751c187e16f3de4a7483587fb0a8d6a4d96d6c7"),
    ),
    (
        "lost-contact",
        &[],
        "bd30dbdf3755b068e659acdaae11d93edc1715fd11a6fa14329632f7a25099ba",
        Some("f5bfd9e63961a6eb02506e00003198b494a8441ad8d5c5ec07b369f77f92a953"),
    ),
    (
        "wedge-5-ideal",
        &[],
        "5ef4f592e2643f52a5517dbaf906a1011abec1a0161004d891c8245761c4e3c0",
        Some("5e66e5fcb7b552bd5f98a0eeb244e900f44eba852f6db384dbb9f771506c0624"),
    ),
    (
        "chain-10",
        &[],
        "e7dbd23b5f7f871aaa0e9f593b5c23c9943362ef5ae572ce93f468713ed86db9",
        None,
    ),
    (
        "fleet-1000",
        &["simulation.duration_s=10", "output.record_every=8"],
        "64cfd321a2022ceda10f2bc3a1d83178785d633e21fd28be46d6eff1df806637",
        Some("d10126a4f57f35f3d5cb4e64f1d8cbfd0b2e55c308b0f9c4cd6782fde61a5bee"),
    ),
    (
        "thesis",
        &["simulation.integrator=euler"],
        "4d680d21b358df373851db23e47c3482c47a16911b75156e5f9abb1461de8044",
        None,
    ),
    (
        "thesis",
        &["simulation.integrator=rk4", "simulation.angle_wrap=ssa"],
        "03648ad38033d3ac1861e940e29974eb5fe1b078ae97a813c85c1f3532ff8abd",
        None,
    ),
    // (The speed-scaled models with the appendix's unsaturated follower
    // rudder reach yaw rates of 35 rad/s, which the divergence envelope now
    // stops; the corrected mission saturates its rudder and stays physical.)
    (
        "thesis-corrected-ideal",
        &[
            "vehicles.follower.model.speed_dependence=scaled",
            "vehicles.leader.model.speed_dependence=scaled",
            "current.north=0.2",
        ],
        "f67a0de4738dcc85a64a4e4b51931c5c273588a3e693d65f635414147deed08a",
        None,
    ),
    (
        "thesis-sonar",
        &[
            "vehicles.follower.follow.frame=target",
            "vehicles.follower.follow.angle_deg=180",
        ],
        "e04ad2eab7c74367e10f002ada9c06987f86e0331411535e398ccfd5b7d81eef",
        Some("6a371bb8624a7ba6df673ce2a9713ee68224ec4b9dee5bddca9ce1d48e36e006"),
    ),
];

fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn check(preset: &str, sets: &[&str], trace: &str, detections: Option<&str>) {
    let sc = common::preset(preset, sets);
    let out = shoal::run::run(&sc, None).expect("run succeeds");
    let names = &out.summary.vehicles;
    assert_eq!(
        sha256(&write_trace_csv(&out.trace.rows, names)),
        trace,
        "{preset} {sets:?}: trace.csv differs from the reference"
    );
    let dets = (!out.trace.detections.is_empty())
        .then(|| sha256(&write_detections_csv(&out.trace.detections, names)));
    assert_eq!(
        dets.as_deref(),
        detections,
        "{preset} {sets:?}: detections.csv differs from the reference"
    );
}

#[test]
fn thesis_presets_keep_their_traces() {
    for (p, sets, t, d) in GOLDEN.iter().filter(|g| g.0.starts_with("thesis")) {
        check(p, sets, t, *d);
    }
}

#[test]
fn lost_contact_keeps_its_trace() {
    let (p, sets, t, d) = GOLDEN[4];
    check(p, sets, t, d);
}

#[test]
fn fleet_presets_keep_their_traces() {
    for (p, sets, t, d) in GOLDEN
        .iter()
        .filter(|g| !g.0.starts_with("thesis") && g.0 != "lost-contact")
    {
        check(p, sets, t, *d);
    }
}
