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
use shoal::record::{Recorder, Schema, Table};
use shoal::scenario::{self, ErrorKind, Override, ScenarioError};
use shoal::sim::Sensors;
use shoal::sim::{MeasurementView, Observer, StepView};
use shoal::tracking::{Estimators, ReportFilter, ReportModel};

fn load(name: &str, sets: &[&str]) -> Result<scenario::Loaded, ScenarioError> {
    let p = scenario::preset(name).unwrap();
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(p.toml, &format!("preset {name}"), name, &o)
}

/// With no airtime, no travel time, no loss, no report noise and a report
/// every step, the modem follower and its report filter fly the ideal
/// sensor's trace.
#[test]
fn an_ideal_channel_reporting_every_step_flies_the_ideal_sensor_trace() {
    let sc = common::preset("thesis", &["vehicles.follower.sonar.kind=ideal"]);
    let mut ideal = scenario::build(&sc).unwrap().world;
    let mut modem = scenario::build(&sc).unwrap().world;
    {
        let mut f = modem.vehicle_mut(1);
        let channel = Arc::new(Channel::ideal(vec![0], sc.simulation.dt_s));
        f.sensor = Some(Sensors::Modem(Box::new(Modem::new(channel, 1, 1))));
        let model = ReportModel {
            position_sd_m: 0.0,
            velocity_sd_mps: 0.0,
            accel_psd_m2_per_s3: 0.01,
            coast_s: 1.0,
        };
        f.estimator = Some(Estimators::ReportFilter(Box::new(ReportFilter::new(model))));
    }
    let record = |w: &mut shoal::sim::World| {
        let schema = Schema::of(w);
        let table = Table::new(schema.clone(), shoal::run::names(w), 1, usize::MAX);
        let mut rec = Recorder::new(1, schema.state_dim(), table);
        w.run(&mut rec).unwrap();
        rec.finish().unwrap()
    };
    let (a, b) = (record(&mut ideal), record(&mut modem));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 17_000);
    let mut worst = 0.0f64;
    for ((_, p), (_, q)) in a.rows().zip(b.rows()) {
        let d = (p.state[0] - q.state[0]).hypot(p.state[1] - q.state[1]);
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

impl Observer for Tally {
    fn on_step(&mut self, _view: &StepView<'_>) {}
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
    // Slots every 64 steps of 1/16 s, from step 0: in a run of `steps`
    // steps, ceil(steps / 64) slots, the leader's the even ones.
    let slots = s.steps.div_ceil(64);
    let (lead, foll) = (slots.div_ceil(2), slots / 2);
    assert!(slots > 100, "{slots}");
    let sent: Vec<(&str, u64, u64)> = c
        .broadcasters
        .iter()
        .map(|b| (b.name.as_str(), b.packets_sent, b.bytes_sent))
        .collect();
    assert_eq!(
        sent,
        [("leader", lead, 32 * lead), ("follower", foll, 32 * foll)]
    );
    // The follower's own tally agrees, and it heard every leader packet.
    let m = s.followers[0].modem.as_ref().unwrap();
    assert_eq!(m.bytes_sent, 32 * foll);
    assert_eq!(m.packets_heard, lead);
    let lost = (m.packet_loss_fraction * lead as f64).round() as u64;
    assert_eq!(m.bytes_received, (lead - lost) * 32);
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
    // The report filter's noise: sds at least 0, the acceleration PSD above 0.
    let e = load("thesis-modem", &["modem.report_position_sd_m=-0.1"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("modem.report_position_sd_m"));
    assert_eq!(e.kind, ErrorKind::Negative { value: -0.1 });
    let e = load("thesis-modem", &["modem.report_velocity_sd_mps=nan"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("modem.report_velocity_sd_mps"));
    let e = load("thesis-modem", &["modem.target_accel_psd_m2_per_s3=0"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("modem.target_accel_psd_m2_per_s3"));
    assert_eq!(e.kind, ErrorKind::NotPositive { value: 0.0 });
    assert!(load("thesis-modem", &["modem.report_position_sd_m=0"]).is_ok());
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

/// Vehicle 1 listening to vehicle 0, `range_m` north of it, for `steps`
/// steps: (packets heard, packets lost).
fn listen_at(channel: &Arc<Channel>, range_m: f64, steps: u64, seed: u64) -> (u64, u64) {
    use shoal::model::{State, VehicleState};
    use shoal::scene::Scene;
    use shoal::sensor::{Contact, Look, Measurements, Sensor, TargetTruth};
    let poses = [
        VehicleState {
            x_m: range_m,
            ..Default::default()
        }
        .pose(),
        VehicleState::default().pose(),
    ];
    let mut modem = Modem::new(Arc::clone(channel), seed, 1);
    let mut m = Measurements::default();
    modem.prepare(1, &mut m);
    let (mut heard, mut lost) = (0, 0);
    for s in 0..steps {
        let scene = Scene::scanned(&poses, s as f64 * 0.0625, 0.0625);
        let target = Some(TargetTruth {
            id: 0,
            contact: Contact::between(&poses[1], &poses[0]),
            in_view: true,
        });
        m.clear();
        modem.sense(
            &Look {
                me: 1,
                scene: &scene,
                target,
            },
            &mut m,
        );
        heard += m.modem.packets_heard;
        lost += m.modem.packets_lost;
    }
    (heard, lost)
}

/// The loss rate over 20 000 packets at each of six ranges against the
/// configured curve, by hand: a 257-byte report at rate 5 fills two frames,
/// so P(lost) = 1 - (1 - FER)^2 with FER interpolated in the default table
/// (0.05 at 0 m, 0.1 at 1 km, 0.5 at 2 km, 1 at 3 km): 0.0975, 0.144375,
/// 0.19, 0.51, 0.75, 0.9375; each within four binomial standard deviations.
#[test]
fn the_loss_rate_over_many_packets_follows_the_configured_curve() {
    let p = shoal::modem::ModemParams {
        rate: 5,
        message_bytes: 257,
        slot_s: 0.0625,
        ..Default::default()
    };
    let c = Arc::new(Channel::new(&p, vec![0]));
    assert_eq!(c.frames, 2);
    let n = 20_000;
    let by_hand = [
        (0.0, 0.0975),
        (500.0, 0.144375),
        (1000.0, 0.19),
        (1500.0, 0.51),
        (2000.0, 0.75),
        (2500.0, 0.9375),
    ];
    for (i, &(range_m, want)) in by_hand.iter().enumerate() {
        assert!((c.loss_probability(range_m) - want).abs() < 1e-12);
        let (heard, lost) = listen_at(&c, range_m, n, 40 + i as u64);
        assert_eq!(heard, n);
        let frac = lost as f64 / n as f64;
        let sigma = (want * (1.0 - want) / n as f64).sqrt();
        assert!(
            (frac - want).abs() < 4.0 * sigma,
            "{range_m} m: {frac} vs {want}"
        );
    }
    // Past the table's end no packet survives.
    assert_eq!(listen_at(&c, 3500.0, 500, 9), (500, 500));
}

/// A report is sent in whole frames: at rate 1 (64-byte frames, 3 to a
/// packet) 150 bytes take 3 frames, 8 x 192 / 250 = 6.144 s on the air, and
/// a packet is lost unless all three frames survive; 193 bytes (more than a
/// packet) are refused with the key and the reason, as at every rate.
#[test]
fn a_report_is_split_into_whole_frames_or_refused_past_a_packet() {
    let sc = common::preset(
        "thesis-modem",
        &["modem.message_bytes=150", "modem.slot_s=7"],
    );
    let out = common::run(&sc);
    let c = out.summary.modem.as_ref().unwrap();
    assert_eq!((c.airtime_s, c.message_bytes), (6.144, 150));
    assert!((c.utilisation - 6.144 / 7.0).abs() < 1e-15);
    let b = &c.broadcasters[0];
    assert_eq!(b.bytes_sent, 150 * b.packets_sent);
    let ch = shoal::scenario::modem_channel(&sc).unwrap();
    assert_eq!(ch.frames, 3);
    assert!((ch.loss_probability(0.0) - (1.0 - 0.95f64.powi(3))).abs() < 1e-15);
    // Past a packet, at every rate.
    for (rate, capacity) in [(0, 32), (1, 192), (2, 192), (3, 512), (4, 512), (5, 2048)] {
        let ok = load(
            "thesis-modem",
            &[
                &format!("modem.rate={rate}"),
                &format!("modem.message_bytes={capacity}"),
                "modem.slot_s=30",
            ],
        );
        assert!(ok.is_ok(), "rate {rate}: {capacity} bytes fit");
        let e = load(
            "thesis-modem",
            &[
                &format!("modem.rate={rate}"),
                &format!("modem.message_bytes={}", capacity + 1),
                "modem.slot_s=30",
            ],
        )
        .unwrap_err();
        assert_eq!(e.key.as_deref(), Some("modem.message_bytes"));
        assert!(e.to_string().contains("not split over packets"), "{e}");
    }
}

/// A fused follower flies on its sonar's track near and its modem's reports
/// otherwise: on wedge-5-ideal it tracks with the sonar most of the time, hears its
/// target's reports, and keeps its slot about as well as the sonar alone.
#[test]
fn a_fused_follower_uses_its_sonar_near_and_its_modem_otherwise() {
    let sets = ["simulation.duration_s=300", "modem.slot_s=3"];
    let fused = common::run(&common::preset(
        "wedge-5-ideal",
        &[sets[0], sets[1], "formation.sonar.kind=fused"],
    ));
    let fls = common::run(&common::preset("wedge-5-ideal", &[sets[0]]));
    for f in &fused.summary.followers {
        let m = f
            .modem
            .as_ref()
            .expect("a fused follower's channel statistics");
        assert!(m.target_reports > 10, "{}", f.name);
        assert!(f.sonar.is_some());
    }
    let contacts = |o: &shoal::run::RunOutput| {
        let mut by = std::collections::BTreeMap::<&str, usize>::new();
        for r in common::rows(o).into_iter().filter(|r| r.vehicle > 0) {
            *by.entry(r.telemetry.contact.as_str()).or_default() += 1;
        }
        by
    };
    let c = contacts(&fused);
    let all: usize = c.values().sum();
    let sonar = c.get("tracking").copied().unwrap_or(0) + c.get("coasting").copied().unwrap_or(0);
    assert!(sonar as f64 > 0.5 * all as f64, "{c:?}");
    // With the leader behind it, out of its fan (lost-contact), the fused
    // follower flies on the reports until its sonar has a track.
    let behind = common::run(&common::preset(
        "lost-contact",
        &[
            "simulation.duration_s=300",
            "vehicles.follower.sonar.kind=fused",
            "modem.slot_s=3",
        ],
    ));
    let c = contacts(&behind);
    let modem = c.get("reported").copied().unwrap_or(0) + c.get("reckoned").copied().unwrap_or(0);
    assert!(
        modem > 0 && c.get("tracking").copied().unwrap_or(0) > 0,
        "{c:?}"
    );
    let rms = |o: &shoal::run::RunOutput| {
        let e: Vec<f64> = common::rows(o)
            .into_iter()
            .filter(|r| r.vehicle > 0 && r.t_s > 60.0)
            .map(|r| r.telemetry.slot_error_m(r.state.x_m, r.state.y_m))
            .collect();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
    };
    let (a, b) = (rms(&fused), rms(&fls));
    assert!(a < 2.0 * b + 0.5, "fused {a} m against fls {b} m");
    let _ = contacts(&fls);
}
