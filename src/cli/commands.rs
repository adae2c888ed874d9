//! The subcommands.

use std::path::{Path, PathBuf};
use std::time::Instant;

use shoal::angle::rad_to_deg;
use shoal::output::{self, OutputDir, plots};
use shoal::run::{self, Timing};
use shoal::scenario::{self, Loaded, Override, PRESETS};
use shoal::sim::Pilot;

use super::ScenarioArgs;

/// A failure: the message for stderr and the exit code.
pub struct Failure {
    pub message: String,
    pub code: i32,
}

pub(super) fn bad_input(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        code: 2,
    }
}

pub(super) fn failed(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        code: 1,
    }
}

/// Parses the `--set` arguments.
pub(super) fn overrides(args: &ScenarioArgs) -> Result<Vec<Override>, Failure> {
    args.set
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(bad_input)
}

/// Resolves a preset name or a file: its text, how errors name it, its default name.
pub(super) fn source_text(scenario: &str) -> Result<(String, String, String), Failure> {
    let path = Path::new(scenario);
    if let Some(p) = scenario::preset(scenario) {
        Ok((
            p.toml.to_string(),
            format!("preset {}", p.name),
            p.name.to_string(),
        ))
    } else if path.exists() {
        let text = std::fs::read_to_string(path)
            .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario")
            .to_string();
        Ok((text, path.display().to_string(), stem))
    } else {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        Err(bad_input(format!(
            "'{scenario}' is neither a scenario file nor a preset (presets: {})",
            names.join(", ")
        )))
    }
}

/// Resolves a preset name or a file and loads it with the overrides.
fn load(args: &ScenarioArgs) -> Result<Loaded, Failure> {
    let overrides = overrides(args)?;
    let (text, source, default_name) = source_text(&args.scenario)?;
    scenario::load(&text, &source, &default_name, &overrides).map_err(|e| bad_input(e.to_string()))
}

pub fn run(
    args: &ScenarioArgs,
    out: Option<PathBuf>,
    every: Option<u64>,
    no_plots: bool,
    viewers: super::report::Viewers,
) -> Result<(), Failure> {
    let loaded = load(args)?;
    let sc = &loaded.scenario;
    if every == Some(0) {
        return Err(bad_input("--every must be at least 1"));
    }
    let out = out.unwrap_or_else(|| Path::new("out").join(sc.name()));
    let started = Instant::now();
    let mut result = run::run(sc, every).map_err(|e| failed(format!("{}: {e}", loaded.source)))?;
    let wall = started.elapsed().as_secs_f64();
    let s = &mut result.summary;
    let n = s.vehicles.len() as f64;
    s.timing = Some(Timing {
        wall_time_s: wall,
        real_time_factor: s.end_time_s / wall.max(1e-12),
        vehicle_steps_per_s: s.steps as f64 * n / wall.max(1e-12),
    });
    let dir = OutputDir::create(&out)
        .map_err(|e| failed(format!("{}: cannot create: {e}", out.display())))?;
    let io = |e: std::io::Error| failed(format!("{}: {e}", out.display()));
    dir.write(
        "trace.csv",
        output::write_trace_csv(&result.trace.rows, &s.vehicles).as_bytes(),
    )
    .map_err(io)?;
    let json = serde_json::to_string_pretty(&result.summary).expect("summary serialises");
    dir.write("summary.json", json.as_bytes()).map_err(io)?;
    dir.write("scenario.toml", loaded.resolved_toml.as_bytes())
        .map_err(io)?;
    let mut plotted = Vec::new();
    if sc.output.plots && !no_plots {
        let input = plot_input(sc, &result);
        plotted = plots::write_all(&dir.path(""), &input)
            .map_err(|e| failed(format!("plotting: {e}")))?;
    }
    let viewers = super::report::write_viewers(&dir.path(""), viewers)?;
    let out = dir.commit().map_err(io)?;
    print_summary(&result.summary, &out, &plotted);
    if !viewers.is_empty() {
        println!("  and {}", viewers.join(", "));
    }
    Ok(())
}

fn plot_input<'a>(sc: &'a scenario::Scenario, r: &'a run::RunOutput) -> plots::PlotInput<'a> {
    let waypoints = sc
        .vehicles
        .values()
        .filter_map(|v| v.mission.as_ref().map(|m| m.waypoints.clone()))
        .collect();
    let commands = sc
        .vehicles
        .values()
        .map(|v| {
            v.follow
                .as_ref()
                .map(|f| (f.range_m, shoal::angle::deg_to_rad(f.bearing_deg)))
        })
        .collect();
    plots::PlotInput {
        title: sc.name(),
        series: plots::series(&r.trace.rows, &r.summary.vehicles),
        waypoints,
        commands,
        current: (sc.current.north, sc.current.east),
        summary: &r.summary,
    }
}

fn print_summary(s: &run::Summary, out: &Path, plotted: &[String]) {
    println!(
        "{}: {} steps of {} s, ended at t = {} s ({:?})",
        s.scenario, s.steps, s.dt_s, s.end_time_s, s.stop_reason
    );
    for w in &s.waypoints {
        let t: Vec<String> = w.reached_s.iter().map(|t| format!("{t:.2}")).collect();
        println!(
            "  {} reached waypoints at t = {} s",
            w.vehicle,
            t.join(", ")
        );
    }
    for f in &s.followers {
        print!(
            "  {} -> {}: initial range {:.3} m, bearing {:.1} deg; ",
            f.name, f.target, f.initial_range_m, f.initial_bearing_deg
        );
        match (f.time_to_converge_s, &f.after_convergence) {
            (Some(t), Some(a)) => println!(
                "within {} m of {} m from t = {t} s; then range {:.3}-{:.3} m (RMS error {:.3} m), bearing RMS {:.2} deg",
                f.converge_tol_m,
                f.range_cmd_m,
                a.range_min_m,
                a.range_max_m,
                a.range_rms_error_m,
                a.bearing_rms_error_deg
            ),
            _ => println!("never within {} m of {} m", f.converge_tol_m, f.range_cmd_m),
        }
    }
    if let Some(t) = &s.timing {
        println!(
            "  simulated in {:.3} ms: {:.0}x real time, {:.2e} vehicle-steps/s",
            t.wall_time_s * 1e3,
            t.real_time_factor,
            t.vehicle_steps_per_s
        );
    }
    let plots = if plotted.is_empty() {
        String::new()
    } else {
        format!(", plots: {}", plotted.join(", "))
    };
    println!(
        "  wrote {}/: trace.csv, summary.json, scenario.toml{plots}",
        out.display()
    );
}

pub fn check(args: &ScenarioArgs) -> Result<(), Failure> {
    let loaded = load(args)?;
    scenario::build(&loaded.scenario)
        .map_err(|e| bad_input(format!("{}: key '{}': {}", loaded.source, e.key, e.message)))?;
    let sc = &loaded.scenario;
    println!(
        "{}: ok ({} vehicles, dt {} s, at most {} steps)",
        loaded.source,
        sc.vehicles.len(),
        sc.simulation.dt_s,
        sc.simulation.max_steps()
    );
    Ok(())
}

pub fn presets() -> Result<(), Failure> {
    let w = PRESETS.iter().map(|p| p.name.len()).max().unwrap_or(0);
    for p in PRESETS {
        println!("{:w$}  {}", p.name, p.summary);
    }
    Ok(())
}

pub fn show(name: &str) -> Result<(), Failure> {
    let p = scenario::preset(name).ok_or_else(|| {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        bad_input(format!(
            "no preset named '{name}' (presets: {})",
            names.join(", ")
        ))
    })?;
    print!("{}", p.toml);
    Ok(())
}

pub fn model(args: &ScenarioArgs) -> Result<(), Failure> {
    let loaded = load(args)?;
    let built = scenario::build(&loaded.scenario)
        .map_err(|e| bad_input(format!("{}: key '{}': {}", loaded.source, e.key, e.message)))?;
    for v in built.world.vehicles() {
        let m = &v.model;
        let p = &m.params;
        println!("vehicle {}", v.name);
        println!(
            "  mass m = W/g = {:.6} kg, Iz = {} kg m^2, V = {} m/s, mass matrix {:?}, speed dependence {:?}",
            p.mass_kg(),
            p.inertia_z_kgm2,
            p.speed_mps,
            p.mass_matrix,
            p.speed_dependence
        );
        println!("  A = inv(MM) AA, state [v, r, psi]:");
        for i in 0..3 {
            println!(
                "    [{:>12.6} {:>12.6} {:>12.6}]",
                m.a[(i, 0)],
                m.a[(i, 1)],
                m.a[(i, 2)]
            );
        }
        println!(
            "  B = inv(MM) BB = [{:.6}, {:.6}, {:.6}]",
            m.b[0], m.b[1], m.b[2]
        );
        let poles = m.open_loop_poles();
        let fmt = |(re, im): (f64, f64)| {
            if im == 0.0 {
                format!("{re:.5}")
            } else {
                format!("{re:.5}{im:+.5}i")
            }
        };
        println!(
            "  open-loop sway/yaw poles: {}, {} rad/s",
            fmt(poles[0]),
            fmt(poles[1])
        );
        let limit = match &v.pilot {
            Pilot::Mission { autopilot, .. } => {
                println!(
                    "  pole placement k = [{:.5}, {:.5}, {:.5}]",
                    autopilot.k[0], autopilot.k[1], autopilot.k[2]
                );
                println!(
                    "  sliding surface S = [{:.6}, {:.6}, {:.6}] (S.B = {:.6} < 0)",
                    autopilot.s[0],
                    autopilot.s[1],
                    autopilot.s[2],
                    autopilot.s.dot(&m.b)
                );
                println!(
                    "  eta = {}, phi = {}, rudder limit {:.2} deg",
                    autopilot.eta,
                    autopilot.phi,
                    rad_to_deg(autopilot.rudder_limit_rad)
                );
                autopilot.rudder_limit_rad
            }
            Pilot::Follow { .. } => shoal::angle::deg_to_rad(9.0),
        };
        if let Some(t) = m.steady_turn(limit) {
            println!(
                "  steady turn at {:.1} deg rudder and {} m/s: yaw rate {:.3} deg/s, radius {:.2} m, drift {:.2} deg, sway {:.4} m/s",
                rad_to_deg(limit),
                p.speed_mps,
                rad_to_deg(t.r_radps),
                t.radius_m,
                rad_to_deg(t.drift_rad),
                t.v_mps
            );
        }
        println!(
            "  radius of gyration sqrt(Iz/m) = {:.4} m",
            (p.inertia_z_kgm2 / p.mass_kg()).sqrt()
        );
    }
    Ok(())
}
