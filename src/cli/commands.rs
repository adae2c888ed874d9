//! The subcommands.

use std::path::Path;
use std::time::Instant;

use shoal::angle::{deg_to_rad, rad_to_deg};
use shoal::control::SlidingModeHeading;
use shoal::model::SteeringModel;
use shoal::output::run_writer::{MARKER, Refusal, RunWriter, WriteError, WriteOptions};
use shoal::run::{self, Timing};
use shoal::scenario::{self, Invalid, Loaded, Override, OverrideError, PRESETS, ScenarioError};

use shoal::output::limits::{self, Room};
use shoal::output::run_writer::trace_size;

use super::out::num;
use super::{RunArgs, ScenarioArgs};

/// Exit code: the simulation failed (it diverged).
pub const EXIT_DIVERGED: i32 = 1;
/// Exit code: bad input or usage (a scenario, a flag, an `--out` that shoal
/// will not replace).
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code: the output could not be written (a file system error), or
/// another failure of the system (threads that cannot be started).
pub const EXIT_IO: i32 = 3;

/// A failure: the message for stderr and the exit code.
pub struct Failure {
    pub message: String,
    pub code: i32,
}

pub(super) fn bad_input(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        code: EXIT_BAD_INPUT,
    }
}

pub(super) fn failed(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        code: EXIT_DIVERGED,
    }
}

pub(super) fn io_failure(message: impl Into<String>) -> Failure {
    Failure {
        message: message.into(),
        code: EXIT_IO,
    }
}

/// A `--set` argument that does not parse: `--set 'TEXT': what is wrong`.
pub(super) fn override_failure(e: &OverrideError) -> Failure {
    bad_input(format!("--set {e}"))
}

/// A scenario that does not load, on one line: `SOURCE[:LINE]: `, then
/// `--set KEY: ` when the value came from an override, `key 'KEY': ` for the
/// key (unless it is the override's), and the message.
pub(super) fn scenario_failure(e: &ScenarioError) -> Failure {
    let mut line = format!("{}: ", e.place());
    if let Some(k) = e.override_key() {
        line.push_str(&format!("--set {k}: "));
    }
    if let Some(k) = e.key_beyond_override() {
        line.push_str(&format!("key '{k}': "));
    }
    line.push_str(&e.message());
    bad_input(line)
}

/// Parses the `--set` arguments.
pub(super) fn overrides(args: &ScenarioArgs) -> Result<Vec<Override>, Failure> {
    args.set
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| override_failure(&e))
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
        // The default name (and output directory) of a file without a `name`:
        // its stem, made to follow the name rule.
        let stem = path
            .file_stem()
            .map(|s| scenario::scenario_name_from(&s.to_string_lossy()))
            .unwrap_or_else(|| "scenario".to_string());
        Ok((text, path.display().to_string(), stem))
    } else {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        Err(bad_input(format!(
            "'{scenario}' is neither a scenario file nor a preset (presets: {})",
            names.join(", ")
        )))
    }
}

/// A scenario loaded from the command line, with what it was loaded from.
struct Input {
    loaded: Loaded,
    text: String,
    overrides: Vec<Override>,
}

impl Input {
    /// A problem the build found, placed like a loading error.
    fn build_failure(&self, problem: Invalid) -> Failure {
        scenario_failure(&scenario::locate(
            &self.text,
            &self.loaded.source,
            &self.overrides,
            problem,
        ))
    }
}

/// Resolves a preset name or a file and loads it with the overrides.
fn load(args: &ScenarioArgs) -> Result<Input, Failure> {
    let overrides = overrides(args)?;
    let (text, source, default_name) = source_text(&args.scenario)?;
    let loaded = scenario::load(&text, &source, &default_name, &overrides)
        .map_err(|e| scenario_failure(&e))?;
    Ok(Input {
        loaded,
        text,
        overrides,
    })
}

pub fn run(a: &RunArgs) -> Result<(), Failure> {
    let (args, every, no_plots, viewers) = (&a.scenario, a.every, a.no_plots, a.viewers());
    let input = load(args)?;
    if every == Some(0) {
        return Err(bad_input("--every must be at least 1"));
    }
    // The scenario as run: scenario.toml then records the interval used.
    let mut sc = input.loaded.scenario.clone();
    if let Some(n) = every {
        sc.output.record_every = n;
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(sc.name()));
    // Refuse the directory before running, not after.
    let writer = RunWriter::prepare(&out).map_err(|e| write_failure(e, "--out"))?;
    let started = Instant::now();
    let built = scenario::build(&sc).map_err(|e| input.build_failure(e))?;
    check_room(&sc, &out, a).map_err(|e| bad_input(format!("{}: {e}", input.loaded.source)))?;
    let opts = WriteOptions {
        plots: !no_plots,
        html: viewers.html,
        mcap: viewers.mcap,
    };
    // The trace streams into the staging directory as the run goes.
    let mut staged = writer
        .start(&sc, &built.world, sc.output.record_every, opts)
        .map_err(|e| write_failure(e, "--out"))?;
    let mut done = run::execute(&sc, built, Some(staged.recording()), None)
        .map_err(|e| run_failure(&input.loaded.source, e))?;
    let wall = started.elapsed().as_secs_f64();
    let s = &mut done.summary;
    let n = s.vehicles.len() as f64;
    s.timing = Some(Timing {
        wall_time_s: wall,
        real_time_factor: s.end_time_s / wall.max(1e-12),
        vehicle_steps_per_s: s.steps as f64 * n / wall.max(1e-12),
    });
    let summary = done.summary.clone();
    let written = staged
        .finish(&sc, done)
        .map_err(|e| write_failure(e, "--out"))?;
    super::summary::print_summary(&summary, &written);
    Ok(())
}

/// Refuses a run whose trace files could outgrow the cap `--max-output` or,
/// unless `--allow-large`, the free disk space where they go.
fn check_room(sc: &scenario::Scenario, out: &Path, a: &RunArgs) -> Result<(), String> {
    if a.allow_large && a.max_output.is_none() {
        return Ok(());
    }
    let size = trace_size(sc);
    let mut room = Room::here(out);
    if a.allow_large {
        room.disk_bytes = None;
    }
    limits::check_disk(&size, &room, out, a.max_output).map_err(|e| {
        let pass = if matches!(e, limits::TooLarge::Cap { .. }) {
            "raise --max-output"
        } else {
            "pass --allow-large if the mission ends well before its time limit"
        };
        format!("{e}: record fewer steps (--every N), shorten simulation.duration_s, or {pass}")
    })
}

/// A run that did not finish: a scenario that cannot be built is bad input,
/// a diverged simulation the simulation's failure.
fn run_failure(source: &str, e: run::RunError) -> Failure {
    let message = format!("{source}: {e}");
    match e {
        run::RunError::Build(_) => bad_input(message),
        run::RunError::Sim(_) => failed(message),
        run::RunError::Record(_) => io_failure(message),
        run::RunError::Interrupted => failed(message),
    }
}

/// A run directory not written: a refused target is bad input (the message
/// says how to choose another with `flag`), a file system error exit code 3.
pub(super) fn write_failure(e: WriteError, flag: &str) -> Failure {
    match e {
        WriteError::Refused(r) => bad_input(refusal_message(&r, flag)),
        WriteError::ReadBack(e) => io_failure(e.to_string()),
        e @ (WriteError::Io { .. } | WriteError::Plot { .. }) => io_failure(e.to_string()),
    }
}

/// What a refused `--out` is and what to do instead.
pub(super) fn refusal_message(r: &Refusal, flag: &str) -> String {
    let p = r.path().display();
    match r {
        Refusal::NotShoals { entries, .. } => format!(
            "{p} holds {entries} entr{} that shoal did not write (it has no {MARKER} marker), so it is not replaced: choose another {flag}, or remove {p} yourself first",
            if *entries == 1 { "y" } else { "ies" }
        ),
        Refusal::NotADirectory { .. } => format!(
            "{p} is a file, not a directory: choose another {flag} (the file is left as it is)"
        ),
        Refusal::HoldsWorkingDirectory { .. } => format!(
            "{flag} {p} is the working directory or holds it, and a run directory cannot replace it: give a directory inside it, e.g. {flag} out/run"
        ),
        Refusal::Symlink { .. } => {
            format!("{p} is a symbolic link: give the directory itself, or another {flag}")
        }
    }
}

pub fn check(args: &ScenarioArgs) -> Result<(), Failure> {
    let input = load(args)?;
    scenario::build(&input.loaded.scenario).map_err(|e| input.build_failure(e))?;
    let loaded = &input.loaded;
    let sc = &loaded.scenario;
    say!(
        "{}: ok ({} vehicles, dt {} s, at most {} steps)",
        loaded.source,
        sc.vehicles.len(),
        sc.simulation.dt_s,
        sc.simulation.max_steps()
    );
    say!("  {}", super::steering_set::summary(sc));
    super::trace_size::print_trace_size(sc);
    for w in scenario::step_too_long(sc) {
        eprintln!("warning: {w}");
    }
    Ok(())
}

pub fn presets() -> Result<(), Failure> {
    let w = PRESETS.iter().map(|p| p.name.len()).max().unwrap_or(0);
    for p in PRESETS {
        say!("{:w$}  {}", p.name, p.summary);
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
    super::out::text(p.toml);
    Ok(())
}

pub fn model(args: &ScenarioArgs) -> Result<(), Failure> {
    let input = load(args)?;
    scenario::build(&input.loaded.scenario).map_err(|e| input.build_failure(e))?;
    let loaded = &input.loaded;
    let sc = &loaded.scenario;
    for (name, spec) in &sc.vehicles {
        let Some(params) = spec.steering_params() else {
            say!("vehicle {name}: model kind {}", spec.model.kind());
            continue;
        };
        let m = SteeringModel::new(params).map_err(|e| {
            bad_input(format!(
                "{}: key 'vehicles.{name}.model': {e}",
                loaded.source
            ))
        })?;
        say!("vehicle {name}");
        print_model(&m);
        // The autopilot of a mission vehicle, as designed at start-up.
        let autopilot = match &spec.mission {
            Some(_) => Some(
                SlidingModeHeading::design(&m.a, &m.b, &spec.autopilot.unwrap_or_default())
                    .map_err(|e| {
                        bad_input(format!(
                            "{}: key 'vehicles.{name}.autopilot.poles': {e}",
                            loaded.source
                        ))
                    })?,
            ),
            None => None,
        };
        if let Some(a) = &autopilot {
            print_autopilot(a, &m);
        }
        let limit = autopilot.map_or(deg_to_rad(9.0), |a| a.rudder_limit_rad);
        print_turn(&m, limit);
        if let Some(d) = &spec.depth {
            super::model_depth::print_vehicle(d, &params).map_err(|e| {
                bad_input(format!(
                    "{}: key 'vehicles.{name}.depth': {e}",
                    loaded.source
                ))
            })?;
        }
    }
    super::model_depth::print_sets();
    Ok(())
}

/// Mass, inertia, A, B and the open-loop poles.
fn print_model(m: &SteeringModel) {
    let p = &m.params;
    say!(
        "  steering coefficients: {}",
        super::steering_set::describe(p)
    );
    say!(
        "  mass m = W/g = {:.6} kg, Iz = {} kg m^2, V = {} m/s, mass matrix {:?}, speed dependence {:?}",
        p.mass_kg(),
        num(p.inertia_z_kgm2, 6),
        num(p.speed_mps, 6),
        p.mass_matrix,
        p.speed_dependence
    );
    say!("  A = inv(MM) AA, state [v, r, psi]:");
    for i in 0..3 {
        say!(
            "    [{:>12.6} {:>12.6} {:>12.6}]",
            m.a[(i, 0)],
            m.a[(i, 1)],
            m.a[(i, 2)]
        );
    }
    say!(
        "  B = inv(MM) BB = [{:.6}, {:.6}, {:.6}]",
        m.b[0],
        m.b[1],
        m.b[2]
    );
    let poles = m.open_loop_poles();
    let fmt = |(re, im): (f64, f64)| {
        if im == 0.0 {
            format!("{re:.5}")
        } else {
            format!("{re:.5}{im:+.5}i")
        }
    };
    say!(
        "  open-loop sway/yaw poles: {}, {} rad/s",
        fmt(poles[0]),
        fmt(poles[1])
    );
}

/// The sliding-mode heading autopilot's gains and surface.
fn print_autopilot(a: &SlidingModeHeading, m: &SteeringModel) {
    say!(
        "  pole placement k = [{:.5}, {:.5}, {:.5}]",
        a.k[0],
        a.k[1],
        a.k[2]
    );
    say!(
        "  sliding surface S = [{:.6}, {:.6}, {:.6}] (S.B = {:.6} < 0)",
        a.s[0],
        a.s[1],
        a.s[2],
        a.s.dot(&m.b)
    );
    say!(
        "  eta = {}, phi = {}, rudder limit {:.2} deg",
        num(a.eta, 6),
        num(a.phi(), 6),
        rad_to_deg(a.rudder_limit_rad)
    );
}

/// The steady turn at the rudder limit, and the radius of gyration.
fn print_turn(m: &SteeringModel, limit: f64) {
    let p = &m.params;
    if let Some(t) = m.steady_turn(limit) {
        say!(
            "  steady turn at {:.1} deg rudder and {} m/s: yaw rate {:.3} deg/s, radius {:.2} m, drift {:.2} deg, sway {:.4} m/s",
            rad_to_deg(limit),
            num(p.speed_mps, 6),
            rad_to_deg(t.r_radps),
            t.radius_m,
            rad_to_deg(t.drift_rad),
            t.v_mps
        );
    }
    say!(
        "  radius of gyration sqrt(Iz/m) = {:.4} m",
        (p.inertia_z_kgm2 / p.mass_kg()).sqrt()
    );
}
