//! `shoal report DIR` and the `--html`/`--mcap` flags of `shoal run`, end to end.

mod common;

use std::path::Path;

use common::shoal;

fn files(dir: &Path) -> Vec<String> {
    let mut f: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    f.sort();
    f
}

#[test]
fn run_with_viewers_then_report_rewrites_them() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &[
            "run",
            "thesis",
            "--out",
            "d",
            "--no-plots",
            "--every",
            "20",
            "--html",
            "--mcap",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("  and report.html, run.mcap, foxglove-layout.json\n"),
        "{out}"
    );
    let d = tmp.path().join("d");
    assert_eq!(
        files(&d),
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
    // `report` alone rewrites the page only; `--mcap` alone the recording only.
    std::fs::remove_file(d.join("report.html")).unwrap();
    std::fs::remove_file(d.join("run.mcap")).unwrap();
    let o = shoal(&["report", "d"], tmp.path());
    assert!(o.status.success());
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        "wrote d/: report.html\n"
    );
    assert!(d.join("report.html").exists() && !d.join("run.mcap").exists());
    let o = shoal(&["report", "d", "--mcap"], tmp.path());
    assert!(o.status.success());
    assert!(d.join("run.mcap").exists());
    // Nothing half-written is left beside them.
    assert_eq!(files(&d).len(), 7, "{:?}", files(&d));
}

#[test]
fn report_on_a_bad_directory_is_one_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(&["report", "nowhere"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(o.stderr).unwrap(),
        "error: nowhere: not a run directory\n"
    );
    std::fs::create_dir(tmp.path().join("half")).unwrap();
    std::fs::write(
        tmp.path().join("half/scenario.toml"),
        "name = \"x\"\nvehicles = 3\n",
    )
    .unwrap();
    let o = shoal(&["report", "half"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.starts_with("error: half/scenario.toml: "), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert_eq!(files(&tmp.path().join("half")), ["scenario.toml"]);
}
