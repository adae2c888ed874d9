//! The acoustic-modem baseline end to end: the ideal channel flies the ideal
//! sensor's trace, the slot schedule in a whole run, the channel's summary,
//! and the scenario keys' errors.
#![allow(
    clippy::result_large_err,
    reason = "test helpers pass load's result on"
)]

mod common;

use std::sync::Arc;

use shoal::modem::{Channel, Modem};
use shoal::run::TraceRecorder;
use shoal::scenario::{self, ErrorKind, Override, ScenarioError};
use shoal::sensor::Sensors;
use shoal::sim::{MeasurementView, Observer, StepView};
use shoal::tracking::{DeadReckoning, Estimators};

fn load(name: &str, sets: &[&str]) -> Result<scenario::Loaded, ScenarioError> {
    let p = scenario::preset(name).unwrap();
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(p.toml, &format!("preset {name}"), name, &o)
}

/// With no airtime, no travel time, no loss and a report every step, the
/// modem follower and its dead reckoning fly the ideal sensor's trace.
#[test]
fn an_ideal_channel_reporting_every_step_flies_the_ideal_sensor_trace() {
    let sc = common::preset("thesis", &["vehicles.follower.sonar.kind=ideal"]);
    let mut ideal = scenario::build(&sc).unwrap().world;
    let mut modem = scenario::build(&sc).unwrap().world;
    {
        let mut f = modem.vehicle_mut(1);
        let channel = Arc::new(Channel::ideal(vec![0], sc.simulation.dt_s));
        f.sensor = Some(Sensors::Modem(Box::new(Modem::new(channel, 1, 1))));
        f.estimator = Some(Estimators::DeadReckoning(DeadReckoning::new(1.0)));
    }
    let record = |w: &mut shoal::sim::World| {
        let mut rec = TraceRecorder::new(1, w.max_steps(), 2);
        w.run(&mut rec).unwrap();
        rec
    };
    let (a, b) = (record(&mut ideal), record(&mut modem));
    assert_eq!(a.rows.len(), b.rows.len());
    assert!(a.rows.len() > 17_000);
    let mut worst = 0.0f64;
    for (p, q) in a.rows.iter().zip(&b.rows) {
        let d = (p.state.x_m - q.state.x_m).hypot(p.state.y_m - q.state.y_m);
        worst = worst.max(d);
    }
    assert!(worst <= 1e-9, "largest difference {worst} m");
}

/// Who sent and who heard in each step, from the modems' tallies.
#[derive(Default)]
struct Tally {
    sent: Vec<(u64, usize)>,
    heard: Vec<(u64, usize, u64)>,
    reports: Vec<(u64, usize, f64)>,
}

impl<S> Observer<S> for Tally {
    fn on_step(&mut self, _view: &StepView<'_, S>) {}
    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        let t = &m.measurements.modem;
        if t.bytes_sent > 0 {
            self.sent.push((m.step, m.vehicle));
        }
        if t.packets_heard > 0 {
            self.heard.push((m.step, m.vehicle, t.packets_heard));
        }
        for r in &m.measurements.reports {
            self.reports.push((m.step, m.vehicle, r.t_s));
        }
    }
}

/// Five broadcasters, 0.45 s slots on 0.0625 s steps (7.2 steps a slot):
/// slot k is sent in step ceil(36 k / 5) by vehicle k mod 5, in integers.
#[test]
fn transmissions_follow_the_slot_schedule_exactly() {
    let sc = load(
        "wedge-5-modem",
        &[
            "modem.rate=5",
            "modem.slot_s=0.45",
            "simulation.duration_s=60",
        ],
    )
    .unwrap()
    .scenario;
    let mut world = scenario::build(&sc).unwrap().world;
    let mut tally = Tally::default();
    world.run(&mut tally).unwrap();
    let steps = world.steps();
    let expected: Vec<(u64, usize)> = (0u64..)
        .map(|k| ((36 * k).div_ceil(5), (k % 5) as usize))
        .take_while(|&(s, _)| s < steps)
        .filter(|&(_, v)| v != 0) // the leader has no modem sensor to count it
        .collect();
    assert_eq!(tally.sent, expected);
    // In every slot each of the other followers hears one packet.
    let slots = (0u64..)
        .take_while(|k| (36 * k).div_ceil(5) < steps)
        .count();
    let heard: u64 = tally.heard.iter().map(|h| h.2).sum();
    let own = expected.len() as u64;
    assert_eq!(heard, 4 * slots as u64 - own);
    // Each delivered report was sent in one of its target's slots.
    for &(_, _, t_s) in &tally.reports {
        let step = (t_s / 0.0625).round() as u64;
        assert!(
            (0u64..)
                .take_while(|k| (36 * k).div_ceil(5) <= step)
                .any(|k| (36 * k).div_ceil(5) == step)
        );
    }
    assert!(!tally.reports.is_empty());
}

#[test]
fn the_summary_counts_each_broadcasters_bytes_and_the_channels_use() {
    let out = common::run(&common::preset("thesis-modem", &[]));
    let s = &out.summary;
    let c = s.modem.as_ref().expect("a channel summary");
    // 32-byte reports at rate 1: one 64-byte frame, 512 bits at 250 bit/s.
    assert_eq!((c.airtime_s, c.slot_s, c.cycle_s), (2.048, 4.0, 8.0));
    assert_eq!(c.utilisation, 2.048 / 4.0);
    // 8690 steps of 1/16 s: slots at 0, 4, .. 540 s (136); leader 68, follower 68.
    let sent: Vec<(&str, u64, u64)> = c
        .broadcasters
        .iter()
        .map(|b| (b.name.as_str(), b.packets_sent, b.bytes_sent))
        .collect();
    assert_eq!(sent, [("leader", 68, 2176), ("follower", 68, 2176)]);
    // The follower's own tally agrees, and it heard every leader packet.
    let m = s.followers[0].modem.as_ref().unwrap();
    assert_eq!(m.bytes_sent, 2176);
    assert_eq!(m.packets_heard, 68);
    let lost = (m.packet_loss_fraction * 68.0).round() as u64;
    assert_eq!(m.bytes_received, (68 - lost) * 32);
    // Reports arrive 2.048 s plus 10-35 m of travel (7-24 ms) late, rounded
    // up to the step.
    let age = m.report_age_mean_s.unwrap();
    assert!(age > 2.048 && age < 2.048 + 0.024 + 0.0625, "{age}");
}

#[test]
fn modem_keys_are_checked_with_their_key_and_line() {
    let e = load("thesis-modem", &["modem.rate=6"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("modem.rate"));
    assert!(matches!(e.kind, ErrorKind::OutOfRange { .. }));
    let e = load("thesis-modem", &["modem.message_bytes=193"]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::MessageTooLarge {
            bytes: 193,
            rate: 1,
            frames: 3,
            frame_bytes: 64
        }
    );
    let e = load("thesis-modem", &["modem.slot_s=2"]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::SlotShorterThanAirtime {
            slot_s: 2.0,
            airtime_s: 2.048
        }
    );
    let e = load("thesis-modem", &["modem.broadcasters=[\"follower\"]"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles.follower.follow.target"));
    let e = load(
        "thesis-modem",
        &["modem.broadcasters=[\"leader\",\"leader\"]"],
    )
    .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("modem.broadcasters[1]"));
    let e = load(
        "thesis-modem",
        &["modem.frame_error.probability=[0.1, 1.5, 0.2, 0.3]"],
    )
    .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("modem.frame_error.probability[1]"));
    let e = load(
        "thesis-modem",
        &["modem.frame_error.range_m=[0, 10, 10, 20]"],
    )
    .unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::NotIncreasing {
            index: 2,
            value: 10.0
        }
    );
    let e = load("thesis", &["vehicles.follower.sonar.kind=modem"]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::ModemWithoutChannel);
    assert_eq!(e.key.as_deref(), Some("vehicles.follower.sonar.kind"));
    // From the text: the line of the key in the file.
    let text = scenario::preset("thesis-modem")
        .unwrap()
        .toml
        .replace("slot_s = 4.0 ", "slot_s = -4.0");
    let e = scenario::load(&text, "m.toml", "m", &[]).unwrap_err();
    let line = text.lines().position(|l| l.starts_with("slot_s")).unwrap() + 1;
    assert_eq!(e.line, Some(line));
    assert_eq!(e.kind, ErrorKind::NotPositive { value: -4.0 });
    assert!(
        e.to_string()
            .starts_with(&format!("m.toml:{line}: key 'modem.slot_s'"))
    );
}
