//! The study the thesis implies: formation keeping from acoustic-modem
//! position reports against a forward-looking sonar, as the fleet grows and
//! as the TDMA slot lengthens (docs/modem.md, "The study").
//!
//! The `wedge-5-ideal` scenario (a wedge on the thesis mission, slot law with
//! collision avoidance) with 2 to 20 vehicles, every one navigating by dead
//! reckoning (heading bias sd 0.3 degrees, speed scale sd 0.3 %, position walk
//! 0.01 m/sqrt(s): about 0.6 % of distance), its followers on
//!
//! - `fls`: their own sonar and tracker (wedge-5-ideal's),
//! - `modem`: the reports of their targets over one shared TDMA channel
//!   (Micro-Modem rate 1, 32-byte reports, 2.048 s on the air),
//! - `fused`: both, the sonar's track near and the reports otherwise;
//!
//! 3 seeds each (the sonars' noise and clutter, the packets lost, the
//! navigation errors drawn). The slot error is every follower's true distance
//! from its slot, RMS over the followers and the steps after the first 120 s
//! of a 600 s run. The bandwidth is measured from the followers' modems: the
//! bits each sent and received (decoded packets), per second of the run and
//! averaged over the followers; each sends `8 message_bytes / (N slot_s)`
//! bit/s, and the channel is busy `airtime / slot_s` of the time.
//!
//! ```text
//! cargo run --release --example modem_vs_fls            # writes out/modem-vs-fls/
//! cargo run --release --example modem_vs_fls -- DIR     # or DIR/
//! ```
//!
//! It writes `results.csv` (a row a run) and `modem_vs_fls.png` (the figure
//! in the README and docs/modem.md: the slot error above, the bit rates
//! below, each the mean over the seeds with the seeds' range as bars), and
//! prints the table of the means.

use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

use plotters::prelude::*;
use rayon::prelude::*;

use shoal::scenario::{self, Override};
use shoal::sim::{MeasurementView, Observer, StepView};

const KINDS: [&str; 3] = ["modem", "fls", "fused"];
const FLEETS: [usize; 5] = [2, 5, 10, 15, 20];
const SLOTS_S: [f64; 4] = [2.5, 5.0, 10.0, 20.0];
const FLEET_SLOT_S: f64 = 2.5;
const SLOT_FLEET: usize = 10;
const SEEDS: [u64; 3] = [1, 2, 3];
const DURATION_S: f64 = 600.0;
const SETTLE_S: f64 = 120.0;
const MESSAGE_BYTES: f64 = 32.0;

/// Sum of squared slot errors over followers and steps after the settling
/// time, and the bytes the followers' modems sent and received.
#[derive(Default)]
struct SlotError {
    sum2: f64,
    n: u64,
    sent_bytes: u64,
    received_bytes: u64,
}

impl Observer for SlotError {
    fn on_step(&mut self, view: &StepView<'_>) {
        if view.t_s < SETTLE_S {
            return;
        }
        for (s, t) in view.poses.iter().zip(view.telemetry) {
            let e = t.slot_error_m(s.x_m, s.y_m);
            if e.is_finite() {
                self.sum2 += e * e;
                self.n += 1;
            }
        }
    }

    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        let t = &m.measurements.modem;
        self.sent_bytes += t.bytes_sent;
        self.received_bytes += t.bytes_received;
    }
}

#[derive(Clone, Copy)]
struct Run {
    kind: &'static str,
    vehicles: usize,
    slot_s: f64,
    seed: u64,
}

struct Result_ {
    run: Run,
    rms_m: f64,
    /// Bits a follower sent per second, mean over the followers.
    sent_bps: f64,
    /// Bits a follower received (decoded) per second, mean over the followers.
    received_bps: f64,
    /// Fraction of the time the channel is busy (0 without one).
    utilisation: f64,
    diverged: bool,
}

fn one(r: Run) -> Result_ {
    let p = scenario::preset("wedge-5-ideal").expect("the wedge-5 preset");
    let sets = [
        format!("formation.count={}", r.vehicles - 1),
        format!("formation.sonar.kind={}", r.kind),
        format!("modem.slot_s={}", r.slot_s),
        "modem.rate=1".to_string(),
        format!("modem.message_bytes={MESSAGE_BYTES}"),
        "modem.coast_s=60".to_string(),
        "navigation.heading_bias_sd_deg=0.3".to_string(),
        "navigation.speed_scale_sd=0.003".to_string(),
        "navigation.position_walk_m_per_sqrt_s=0.01".to_string(),
        format!("simulation.seed={}", r.seed),
        format!("simulation.duration_s={DURATION_S}"),
    ];
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    let sc = scenario::load(p.toml, "preset wedge-5", "wedge-5-ideal", &o)
        .expect("a valid study scenario")
        .scenario;
    let mut world = scenario::build(&sc).expect("builds").world;
    let mut obs = SlotError::default();
    let diverged = world.run(&mut obs).is_err();
    let utilisation = if r.kind == "fls" {
        0.0
    } else {
        let c = scenario::modem_channel(&sc).expect("a channel");
        c.airtime_s / c.slot_s
    };
    let per_follower_s = (r.vehicles - 1) as f64 * world.steps() as f64 * sc.simulation.dt_s;
    Result_ {
        run: r,
        rms_m: (obs.sum2 / obs.n.max(1) as f64).sqrt(),
        sent_bps: 8.0 * obs.sent_bytes as f64 / per_follower_s,
        received_bps: 8.0 * obs.received_bytes as f64 / per_follower_s,
        utilisation,
        diverged,
    }
}

/// Mean, min and max over the seeds of `value` for one kind at each x.
fn series<'a>(
    results: &'a [Result_],
    kind: &str,
    pick: impl Fn(&Run) -> Option<f64> + 'a,
    value: impl Fn(&Result_) -> f64,
) -> Vec<(f64, f64, f64, f64)> {
    let mut xs: Vec<f64> = results
        .iter()
        .filter(|r| r.run.kind == kind)
        .filter_map(|r| pick(&r.run))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.iter()
        .map(|&x| {
            let v: Vec<f64> = results
                .iter()
                .filter(|r| r.run.kind == kind && pick(&r.run) == Some(x))
                .map(&value)
                .collect();
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(0.0, f64::max);
            (x, mean, lo, hi)
        })
        .collect()
}

fn colour(kind: &str) -> RGBColor {
    match kind {
        "modem" => RGBColor(200, 60, 40),
        "fls" => RGBColor(30, 90, 180),
        _ => RGBColor(40, 150, 70),
    }
}

fn label(kind: &str) -> &'static str {
    match kind {
        "modem" => "modem reports",
        "fls" => "FLS",
        _ => "fused (FLS near, modem far)",
    }
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

fn panel(
    area: &Area<'_>,
    results: &[Result_],
    caption: &str,
    x_label: &str,
    pick: &dyn Fn(&Run) -> Option<f64>,
    x_range: (f64, f64),
) -> Result<(), Box<dyn Error>> {
    let top = results.iter().map(|r| r.rms_m).fold(0.0, f64::max) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(x_range.0..x_range.1, 0.0..top.max(1.0))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("slot error RMS (m)")
        .label_style(("sans-serif", 14))
        .draw()?;
    for kind in KINDS {
        let c = colour(kind);
        let s = series(results, kind, pick, |r| r.rms_m);
        chart
            .draw_series(LineSeries::new(
                s.iter().map(|&(x, m, _, _)| (x, m)),
                c.stroke_width(2),
            ))?
            .label(label(kind))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        chart.draw_series(
            s.iter()
                .map(|&(x, m, _, _)| Circle::new((x, m), 3, c.filled())),
        )?;
        chart
            .draw_series(s.iter().map(|&(x, _, lo, hi)| {
                PathElement::new(vec![(x, lo), (x, hi)], c.stroke_width(1))
            }))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

/// The bit rates a follower sent and received (modem and fused; the FLS
/// uses no channel), on a log scale, each point labelled with the channel's
/// busy fraction.
fn bandwidth_panel(
    area: &Area<'_>,
    results: &[Result_],
    caption: &str,
    x_label: &str,
    pick: &dyn Fn(&Run) -> Option<f64>,
    x_range: (f64, f64),
) -> Result<(), Box<dyn Error>> {
    let heard = |r: &&Result_| r.run.kind != "fls" && pick(&r.run).is_some();
    let top = results
        .iter()
        .filter(heard)
        .map(|r| r.received_bps.max(r.sent_bps))
        .fold(1.0, f64::max);
    let bottom = results
        .iter()
        .filter(heard)
        .map(|r| r.sent_bps)
        .fold(top, f64::min);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(x_range.0..x_range.1, (bottom / 2.0..top * 3.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("bit/s per follower")
        .y_label_formatter(&|v| format!("{v}"))
        .label_style(("sans-serif", 14))
        .draw()?;
    for kind in ["modem", "fused"] {
        let c = colour(kind);
        for (what, dashed) in [("sent", false), ("received", true)] {
            let value = move |r: &Result_| if dashed { r.received_bps } else { r.sent_bps };
            let s = series(results, kind, pick, value);
            let pts: Vec<(f64, f64)> = s.iter().map(|&(x, m, _, _)| (x, m)).collect();
            let style = c.stroke_width(2);
            let name = format!("{}: {what}", label(kind));
            if dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 7, y)], c.stroke_width(2))
                    });
            } else {
                chart
                    .draw_series(LineSeries::new(pts.clone(), style))?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                    });
            }
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
            chart.draw_series(s.iter().map(|&(x, _, lo, hi)| {
                PathElement::new(vec![(x, lo), (x, hi)], c.stroke_width(1))
            }))?;
        }
    }
    // The channel's busy fraction under each point of the sent line.
    let busy = series(results, "modem", pick, |r| r.utilisation);
    let sent = series(results, "modem", pick, |r| r.sent_bps);
    chart.draw_series(
        busy.iter()
            .zip(&sent)
            .map(|(&(x, u, _, _), &(_, m, _, _))| {
                Text::new(
                    format!("{:.0}%", 100.0 * u),
                    (x, m / 1.6),
                    ("sans-serif", 13).into_font().color(&BLACK.mix(0.7)),
                )
            }),
    )?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or("out/modem-vs-fls".into()));
    std::fs::create_dir_all(&dir)?;
    let mut runs = Vec::new();
    for kind in KINDS {
        for seed in SEEDS {
            for &n in &FLEETS {
                runs.push(Run {
                    kind,
                    vehicles: n,
                    slot_s: FLEET_SLOT_S,
                    seed,
                });
            }
            for &slot_s in &SLOTS_S {
                if slot_s != FLEET_SLOT_S {
                    runs.push(Run {
                        kind,
                        vehicles: SLOT_FLEET,
                        slot_s,
                        seed,
                    });
                }
            }
        }
    }
    let results: Vec<Result_> = runs.par_iter().map(|&r| one(r)).collect();
    let mut csv = String::from(
        "kind,vehicles,slot_s,seed,slot_error_rms_m,sent_bps,received_bps,channel_busy,diverged\n",
    );
    for r in &results {
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.4},{:.3},{:.3},{:.4},{}",
            r.run.kind,
            r.run.vehicles,
            r.run.slot_s,
            r.run.seed,
            r.rms_m,
            r.sent_bps,
            r.received_bps,
            r.utilisation,
            r.diverged
        );
    }
    std::fs::write(dir.join("results.csv"), &csv)?;
    let by_fleet = |r: &Run| (r.slot_s == FLEET_SLOT_S).then_some(r.vehicles as f64);
    let by_slot = |r: &Run| (r.vehicles == SLOT_FLEET).then_some(r.slot_s);
    let png = dir.join("modem_vs_fls.png");
    {
        let font: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, font);
        let root = BitMapBackend::new(&png, (1400, 1000)).into_drawing_area();
        root.fill(&WHITE)?;
        let (upper, lower) = root.split_vertically(560);
        let (a, b) = upper.split_horizontally(700);
        let (c, d) = lower.split_horizontally(700);
        let fleet_x = "vehicles (all broadcasting)";
        let slot_x = "slot length (s)";
        panel(
            &a,
            &results,
            &format!("Against fleet size ({FLEET_SLOT_S} s slots)"),
            fleet_x,
            &by_fleet,
            (1.0, 21.0),
        )?;
        panel(
            &b,
            &results,
            &format!("Against TDMA slot length ({SLOT_FLEET} vehicles)"),
            slot_x,
            &by_slot,
            (0.0, 21.0),
        )?;
        bandwidth_panel(
            &c,
            &results,
            "Bandwidth used (% = channel busy)",
            fleet_x,
            &by_fleet,
            (1.0, 21.0),
        )?;
        bandwidth_panel(
            &d,
            &results,
            "Bandwidth used (% = channel busy)",
            slot_x,
            &by_slot,
            (0.0, 21.0),
        )?;
        root.present()?;
    }
    // The table for the text: means over the seeds (the seeds' range of the
    // slot error in brackets).
    println!(
        "kind,vehicles,slot_s,mean_slot_error_rms_m,sent_bps_per_follower,received_bps_per_follower,channel_busy"
    );
    for kind in KINDS {
        for (pick, fleet) in [
            (&by_fleet as &dyn Fn(&Run) -> Option<f64>, true),
            (&by_slot, false),
        ] {
            let rms = series(&results, kind, pick, |r| r.rms_m);
            let sent = series(&results, kind, pick, |r| r.sent_bps);
            let received = series(&results, kind, pick, |r| r.received_bps);
            let busy = series(&results, kind, pick, |r| r.utilisation);
            for i in 0..rms.len() {
                let (x, m, lo, hi) = rms[i];
                let (n, slot) = if fleet {
                    (x as usize, FLEET_SLOT_S)
                } else {
                    (SLOT_FLEET, x)
                };
                println!(
                    "{kind},{n},{slot},{m:.3} ({lo:.3}-{hi:.3}),{:.2},{:.2},{:.3}",
                    sent[i].1, received[i].1, busy[i].1
                );
            }
        }
    }
    let diverged = results.iter().filter(|r| r.diverged).count();
    if diverged > 0 {
        println!("{diverged} runs diverged");
    }
    println!(
        "wrote {} and {}",
        dir.join("results.csv").display(),
        png.display()
    );
    Ok(())
}
