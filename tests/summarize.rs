//! `run::summarize`: a caller that steps the world itself (as the Python
//! binding's `Sim` does) gets the summary `run::run` gives.

mod common;

use shoal::output::write_trace_csv;
use shoal::run::{self, TraceRecorder};

#[test]
fn a_world_stepped_from_outside_summarizes_as_run_does() {
    for preset in ["thesis", "thesis-sonar", "wedge-5-ideal"] {
        let sc = common::preset(preset, &[]);
        let want = run::run(&sc, None).unwrap();
        let built = shoal::scenario::build(&sc).unwrap();
        let (mut world, mut metrics) = (built.world, built.metrics);
        let mut trace = TraceRecorder::new(1, world.max_steps(), world.vehicles().len());
        let stop = loop {
            if let Some(stop) = world.step(&mut (&mut trace, &mut metrics)).unwrap() {
                break stop;
            }
        };
        let got = run::summarize(&sc, &world, stop, &metrics);
        assert_eq!(got, want.summary, "{preset}");
        assert_eq!(got.timing, None);
        // The rows hold NaN (no target): compared as the trace's text.
        let names = &want.summary.vehicles;
        assert!(
            write_trace_csv(&trace.rows, names) == write_trace_csv(&want.trace.rows, names),
            "{preset}"
        );
    }
}
