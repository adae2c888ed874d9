//! `run::summarize`: a caller that steps the world itself (as the Python
//! binding's `Sim` does) gets the summary `run::run` gives.

mod common;

use shoal::output::trace_csv;
use shoal::record::{Recorder, Schema, Table};
use shoal::run;

#[test]
fn a_world_stepped_from_outside_summarizes_as_run_does() {
    for preset in ["thesis", "thesis-sonar", "wedge-5-ideal"] {
        let sc = common::preset(preset, &[]);
        let want = run::run(&sc, None).unwrap();
        let built = shoal::scenario::build(&sc).unwrap();
        let (mut world, mut metrics) = (built.world, built.metrics);
        let schema = Schema::of(&world);
        let table = Table::new(schema.clone(), run::names(&world), 1, usize::MAX);
        let mut trace = Recorder::new(1, schema.state_dim(), table);
        let stop = loop {
            if let Some(stop) = world.step(&mut (&mut trace, &mut metrics)).unwrap() {
                break stop;
            }
        };
        let got = run::summarize(&sc, &world, stop, &metrics);
        assert_eq!(got, want.summary, "{preset}");
        assert_eq!(got.timing, None);
        // The rows hold NaN (no target): compared as the trace's text.
        let trace = trace.finish().unwrap();
        assert!(trace_csv(&trace) == trace_csv(&want.trace), "{preset}");
    }
}
