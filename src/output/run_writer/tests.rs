use super::*;
use crate::output::run_dir::RunDir;
use crate::scenario;

fn thesis(every: u64) -> (Scenario, RunOutput) {
    let p = scenario::preset("thesis").unwrap();
    let mut sc = scenario::load(p.toml, "preset thesis", "thesis", &[])
        .unwrap()
        .scenario;
    sc.output.record_every = every;
    let run = crate::run::run(&sc, None).unwrap();
    (sc, run)
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

#[test]
fn the_written_directory_reads_back_as_the_same_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let (sc, run) = thesis(50);
    let w = write_run(&dir, &run, &sc, WriteOptions::data_only()).unwrap();
    assert_eq!(w.dir, dir);
    assert_eq!(w.files, ["trace.csv", "summary.json", "scenario.toml"]);
    assert!(w.plots.is_empty() && w.viewers.is_empty());
    assert!(is_marked(&dir));
    let back = RunDir::load(&dir).unwrap();
    assert_eq!(back.frames(), run.trace.len() / 2);
    assert_eq!(back.scenario, sc, "scenario.toml is the scenario as run");
    assert_eq!(back.scenario.output.record_every, 50);
    assert_eq!(back.summary, serde_json::to_value(&run.summary).unwrap());
    // Nothing but the directory is left in its parent.
    assert_eq!(entries(tmp.path()), ["run"]);
}

#[test]
fn a_directory_it_wrote_is_replaced_with_its_viewers() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let (sc, run) = thesis(200);
    write_run(&dir, &run, &sc, WriteOptions::data_only()).unwrap();
    std::fs::write(dir.join("stale.txt"), "from an older run").unwrap();
    let opts = WriteOptions {
        plots: false,
        html: true,
        mcap: true,
    };
    let w = write_run(&dir, &run, &sc, opts).unwrap();
    assert_eq!(
        w.viewers,
        ["report.html", "run.mcap", "foxglove-layout.json"]
    );
    assert_eq!(
        entries(&dir),
        [
            ".shoal-run",
            "foxglove-layout.json",
            "report.html",
            "run.mcap",
            "scenario.toml",
            "summary.json",
            "trace.csv"
        ]
    );
}

#[test]
fn a_directory_of_the_users_files_is_refused_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("mine");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("notes.md"), "mine").unwrap();
    // Looking like a run is not enough: only the marker counts.
    std::fs::write(dir.join("summary.json"), "{}").unwrap();
    let e = RunWriter::prepare(&dir).unwrap_err();
    assert!(
        matches!(
            e,
            WriteError::Refused(Refusal::NotShoals { entries: 2, .. })
        ),
        "{e:?}"
    );
    let (sc, run) = thesis(500);
    assert!(write_run(&dir, &run, &sc, WriteOptions::data_only()).is_err());
    assert_eq!(entries(&dir), ["notes.md", "summary.json"]);
    assert_eq!(entries(tmp.path()), ["mine"], "no staging left behind");
}

#[test]
fn a_file_the_working_directory_and_a_link_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("notes.txt");
    std::fs::write(&file, "mine").unwrap();
    let refused = |p: &Path| match RunWriter::prepare(p) {
        Err(WriteError::Refused(r)) => r,
        other => panic!("{}: {other:?}", p.display()),
    };
    assert!(matches!(refused(&file), Refusal::NotADirectory { .. }));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    assert!(matches!(
        refused(Path::new(".")),
        Refusal::HoldsWorkingDirectory { .. }
    ));
    assert!(matches!(
        refused(Path::new("..")),
        Refusal::HoldsWorkingDirectory { .. }
    ));
    #[cfg(unix)]
    {
        let link = tmp.path().join("link");
        std::os::unix::fs::symlink(tmp.path(), &link).unwrap();
        assert!(matches!(refused(&link), Refusal::Symlink { .. }));
    }
    // An empty directory holds nothing to lose.
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    assert!(RunWriter::prepare(&empty).is_ok());
}
