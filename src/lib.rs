//! # shoal
//!
//! A simulator for formations of autonomous underwater vehicles that keep station
//! on each other with forward-looking sonar. It starts from J. Grabelle's 2005 NPS
//! thesis "Follow the Leader: formation control of multiple AUVs using forward
//! looking sonar" and reproduces its MATLAB appendix exactly (the `thesis`
//! preset), with every departure from textbook form a named, documented choice.
//!
//! ## Architecture
//!
//! Data flows one way:
//!
//! ```text
//! scenario (TOML, presets, --set) -> validated Scenario -> World --step--> Observers -> writers
//!        (edge: scenario)                                  (core: sim)    (core)      (edge: output)
//! ```
//!
//! The core does no IO and reads no clock. Its step is a pipeline of stages
//! (sense, estimate, command, actuate, advance, observe; [`sim`] gives the
//! order and why), and each plug point is one trait with its built-in kinds:
//! - [`model`]: vehicle dynamics behind [`model::Model`] (a declared state
//!   vector, inputs for every surface and the propeller, actuator and
//!   propulsion dynamics inside), and the kinds a scenario names behind
//!   [`model::ModelKind`], registered in one list; the REMUS horizontal-plane
//!   steering model from its coefficients (Ch. II), with or without the
//!   vertical plane and propulsion, is the `linear` kind;
//! - [`sensor`]: what a vehicle measures, behind [`sensor::Sensor`]; the
//!   sensors themselves are in [`sonar`] (Ch. III, V.C): the thesis's geometric
//!   gate, and a real FLS with pings, noise, clutter and occlusion, and in
//!   [`modem`]; [`sim::Sensors`] holds the built-in kinds;
//! - [`tracking`]: a follower's estimate of its target, behind
//!   [`tracking::Estimator`]: the gate's fix passed on, an alpha-beta filter,
//!   and Kalman tracks of the contacts in an FLS's fan, one named the target;
//! - [`control`]: pole placement, sliding surface, sliding-mode heading autopilot (Ch. IV.C);
//! - [`guidance`]: waypoint missions with line-of-sight guidance (Ch. IV.D);
//! - [`formation`]: where a follower should be, its laws (the thesis's
//!   range/bearing law, Ch. IV.E; a slot in the target's frame) and its search;
//! - [`ocean`]: currents, uniform now;
//! - [`scene`]: the start-of-step scene every stage reads, and the neighbour
//!   queries over the fleet;
//! - [`spatial`]: the uniform grids those queries, the separation metric and
//!   the obstacle index use (points dense or hashed; boxes);
//! - [`sim`]: the [`World`](sim::World) arena, its pilots (a mission, a follow
//!   law, or commands set from outside, behind [`sim::Controller`]), the
//!   integration schemes, the stages;
//! - [`record`]: the run's columns declared once ([`record::Schema`]), and
//!   the recorder that streams them in chunks to its sinks (CSV files, a
//!   table in memory);
//! - [`metrics`]: statistics computed as the run goes; [`run`]: a run with its
//!   recorder and statistics, and its summary.
//!
//! The edges: [`scenario`] (files, presets, overrides, validation), [`sweep`]
//! (plans of many runs, their table) and [`output`]: the run directory,
//! written whole by [`output::run_writer`] and read back by
//! [`output::run_dir`] (trace CSV, summary JSON, plots, and the HTML replay and
//! MCAP recording, which read a finished run directory back), the sweep
//! directory, atomic writes. The binary `shoal` is the command line, the only
//! place that prints or exits.
//!
//! ## Example
//!
//! ```
//! use shoal::scenario;
//! let p = scenario::preset("thesis").unwrap();
//! let loaded = scenario::load(p.toml, "preset thesis", "thesis", &[]).unwrap();
//! let mut built = scenario::build(&loaded.scenario).unwrap();
//! let stop = built.world.run(&mut built.metrics).unwrap();
//! assert_eq!(built.world.steps(), 8690);
//! assert_eq!(stop, shoal::sim::StopReason::MissionComplete);
//! ```

#![warn(missing_docs)]

pub mod angle;
pub mod avoidance;
pub mod control;
pub mod formation;
pub mod guidance;
pub mod metrics;
pub mod model;
pub mod modem;
pub mod navigation;
pub mod obstacle;
pub mod ocean;
pub mod output;
pub mod record;
pub mod run;
pub mod scenario;
pub mod scene;
pub mod sensor;
pub mod sim;
pub mod sonar;
pub mod spatial;
pub mod sweep;
pub mod tracking;
