//! The report page in a real browser: headless Chromium opens `report.html`,
//! the page's self-test (`report.html#selftest`) plays it, moves the slider
//! and samples the canvas, and writes what it saw into the DOM, which
//! `--dump-dom` hands back. A second run takes a screenshot, kept as
//! `target/test-artifacts/report.png`.
//!
//! Chromium's own command line is enough for this (no DevTools client): the
//! page drives itself, and the test reads the DOM it leaves and the console
//! lines Chromium logs to stderr.
//!
//! Without a Chromium binary the tests say so and skip, except under CI
//! (`CI=true`), where they fail: `.ci/install-chromium` installs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

const SHOAL: &str = env!("CARGO_BIN_EXE_shoal");

/// The Chromium binary: `$SHOAL_CHROMIUM`, else the first of the usual names on PATH.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SHOAL_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for name in [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ] {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// The browser, or None after printing why the test skips (panics under CI).
fn browser_or_skip(test: &str) -> Option<PathBuf> {
    match chromium() {
        Some(p) => Some(p),
        None if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("{test}: no chromium binary on PATH under CI (run .ci/install-chromium)")
        }
        None => {
            // Straight to stderr, past the test harness's capture, so the skip shows.
            use std::io::Write as _;
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED {test}: no chromium binary on PATH (apt-get install chromium, or set SHOAL_CHROMIUM)"
            );
            None
        }
    }
}

/// Runs Chromium headless on `url` with extra arguments; returns stdout and stderr.
fn run_chromium(bin: &Path, url: &str, extra: &[&str]) -> (String, String) {
    let profile = tempfile::tempdir().unwrap();
    let mut cmd = Command::new(bin);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.path().display()))
    .args(extra)
    .arg(url)
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("chromium starts");
    // Read both pipes on threads so a chatty browser cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).ok();
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err, &mut s).ok();
        s
    });
    let deadline = Instant::now() + Duration::from_secs(180);
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 180 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    (t_out.join().unwrap(), t_err.join().unwrap())
}

/// The page's console lines that report errors (Chromium logs them as `CONSOLE`).
fn console_errors(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.contains("CONSOLE") && (l.contains("Uncaught") || l.contains("Error")))
        .collect()
}

/// Runs the page's self-test and returns its result.
fn self_test(bin: &Path, page: &Path, budget_ms: u32) -> Value {
    let url = format!("file://{}#selftest", page.display());
    let (dom, stderr) = run_chromium(
        bin,
        &url,
        &[
            "--window-size=1400,1000",
            &format!("--virtual-time-budget={budget_ms}"),
            "--dump-dom",
        ],
    );
    let errors = console_errors(&stderr);
    assert!(errors.is_empty(), "the page logged errors: {errors:#?}");
    let marker = r#"data-done="1">"#;
    let start = dom.find(marker).unwrap_or_else(|| {
        panic!(
            "the self-test did not finish; DOM tail: {}",
            &dom[dom.len().saturating_sub(400)..]
        )
    }) + marker.len();
    let end = start + dom[start..].find("</pre>").unwrap();
    let text = dom[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("self-test result {text}: {e}"))
}

fn shoal(args: &[&str]) {
    let out = Command::new(SHOAL).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "shoal {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `preset` into `dir` with its report and no plots; the report's path.
fn html_report(dir: &Path, preset: &str) -> PathBuf {
    shoal(&[
        "run",
        preset,
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
        "--html",
    ]);
    dir.join("report.html")
}

/// A screenshot of `page` opened at `fragment` in a `window` ("W,H") kept as
/// the artefact `name`, the page logging no error; its bytes.
fn screenshot(bin: &Path, page: &Path, fragment: &str, window: &str, name: &str) -> Vec<u8> {
    let png = artefacts().join(name);
    let _ = std::fs::remove_file(&png);
    let url = format!("file://{}#{fragment}", page.display());
    let (_, stderr) = run_chromium(
        bin,
        &url,
        &[
            &format!("--window-size={window}"),
            "--virtual-time-budget=3000",
            &format!("--screenshot={}", png.display()),
        ],
    );
    assert!(console_errors(&stderr).is_empty(), "{stderr}");
    std::fs::read(&png).expect("screenshot written")
}

fn artefacts() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .unwrap()
        .join("test-artifacts");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn thesis_report_plays_in_headless_chromium() {
    let Some(bin) = browser_or_skip("thesis_report_plays_in_headless_chromium") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let page = html_report(&tmp.path().join("thesis"), "thesis");
    let r = self_test(&bin, &page, 15_000);
    eprintln!("self-test: {r}");
    assert_eq!(r["errors"], serde_json::json!([]), "page errors");
    assert_eq!(r["vehicles"], 2);
    assert_eq!(r["frames"], 8690, "full rate");
    // Both vehicles are drawn in their colours at the start, where they are apart.
    assert_eq!(r["start"]["on_screen"], 2);
    assert_eq!(
        r["start"]["drawn"], 2,
        "vehicles drawn at t = 0: {}",
        r["start"]
    );
    assert!(r["mid"]["drawn"].as_u64().unwrap() >= 1, "{}", r["mid"]);
    // The slider moved the replay: the time follows it, the vehicles moved
    // on screen, and many pixels changed.
    let (sv, t) = (
        r["slider_value"].as_f64().unwrap(),
        r["t_after_slider"].as_f64().unwrap(),
    );
    assert!((sv - 271.53).abs() < 0.1, "slider at {sv}");
    assert!(
        (t - sv).abs() < 1e-9,
        "replay time {t} after the slider at {sv}"
    );
    assert_ne!(r["start"]["at"], r["mid"]["at"], "vehicles moved on screen");
    let changed = r["pixels_changed"].as_u64().unwrap();
    assert!(
        changed > 2000,
        "only {changed} pixels changed between t = 0 and mid-run"
    );
    // Play advanced the time, pause stopped it.
    assert_eq!(r["playing"], true);
    assert_eq!(r["paused"], true);
    let (t0, t1) = (
        r["t_before_play"].as_f64().unwrap(),
        r["t_after_play"].as_f64().unwrap(),
    );
    // At the default 10x for at least 0.5 s of page time.
    assert!(
        t1 - t0 > 0.5,
        "playing did not advance the time ({t0} -> {t1})"
    );

    // The screenshot kept as an artefact (and the README's picture).
    let bytes = screenshot(
        &bin,
        &page,
        "t=238&follow=follower&zoom=5",
        "1500,820",
        "report.png",
    );
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 20_000, "screenshot of {} bytes", bytes.len());
}

/// A run with depth over a seabed: the side view draws each vehicle at its
/// depth in its colour, and the depth and altitude plots are there.
#[test]
fn a_depth_report_shows_the_side_view_in_headless_chromium() {
    let Some(bin) = browser_or_skip("a_depth_report_shows_the_side_view_in_headless_chromium")
    else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let page = html_report(&tmp.path().join("dive"), "dive-wedge");
    let r = self_test(&bin, &page, 15_000);
    eprintln!("self-test: {r}");
    assert_eq!(r["errors"], serde_json::json!([]), "page errors");
    assert_eq!(r["vehicles"], 5);
    // At the fitted zoom the wedge's vehicles are a few pixels apart, and one
    // may sit under a neighbour, in the side view as in the view from above.
    let side = r["side"]["drawn"].as_u64().unwrap();
    assert!(side >= 4, "side view: {}", r["side"]);
    let plots = r["plots"].as_array().unwrap();
    for id in ["depth", "altitude"] {
        assert!(plots.iter().any(|p| p == id), "no {id} plot in {plots:?}");
    }
    let png = screenshot(&bin, &page, "t=150", "1500,900", "report-depth.png");
    assert!(png.len() > 20_000);
}

/// A 1,000-vehicle fleet: one leader, 999 followers in a tree (each follows
/// an earlier vehicle at 10 m and +/-30 deg), recorded every 40th step.
fn fleet_scenario() -> String {
    let mut s = String::from(
        "name = \"fleet1000\"\n[simulation]\nduration_s = 300.0\n[output]\nplots = false\n\
         [vehicles.v0]\nstart = { x_m = 0.0, y_m = 0.0, heading_deg = 0.0 }\n\
         [vehicles.v0.mission]\nwaypoints = [[300.0, 0.0], [300.0, 300.0], [600.0, 300.0]]\n",
    );
    for k in 1..1000 {
        let parent = (k - 1) / 2;
        let depth = (k as f64 + 1.0).log2().floor();
        let bearing = if k % 2 == 0 { 30.0 } else { -30.0 };
        s.push_str(&format!(
            "[vehicles.v{k}]\nstart = {{ x_m = {x}, y_m = {y}, heading_deg = 0.0 }}\n\
             [vehicles.v{k}.follow]\ntarget = \"v{parent}\"\nrange_m = 10.0\nbearing_deg = {bearing}\n",
            x = -9.0 * depth,
            y = (k as f64 - 2f64.powf(depth)) * 3.0 - 1.5 * 2f64.powf(depth),
        ));
    }
    s
}

#[test]
fn a_thousand_vehicle_report_loads_in_headless_chromium() {
    let Some(bin) = browser_or_skip("a_thousand_vehicle_report_loads_in_headless_chromium") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let sc = tmp.path().join("fleet1000.toml");
    std::fs::write(&sc, fleet_scenario()).unwrap();
    let out = tmp.path().join("fleet");
    shoal(&[
        "run",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--every",
        "40",
        "--html",
    ]);
    let page = out.join("report.html");
    let size = std::fs::metadata(&page).unwrap().len();
    eprintln!("1000-vehicle report.html: {size} bytes");
    let r = self_test(&bin, &page, 30_000);
    eprintln!(
        "self-test: {}",
        serde_json::to_string(&r)
            .unwrap()
            .chars()
            .take(600)
            .collect::<String>()
    );
    assert_eq!(r["errors"], serde_json::json!([]), "page errors");
    assert_eq!(r["vehicles"], 1000);
    // 4800 steps recorded every 40th: 120 frames, kept whole (120,000 vehicle-frames).
    assert_eq!(r["frames"], 120);
    assert!(r["pixels_changed"].as_u64().unwrap() > 2000);
    // They start 3 m apart, so most overlap at the fitted scale: all are on
    // screen and some show their own colour on top.
    assert_eq!(r["start"]["on_screen"], 1000);
    assert!(r["start"]["drawn"].as_u64().unwrap() >= 1, "{}", r["start"]);
    let (t0, t1) = (
        r["t_before_play"].as_f64().unwrap(),
        r["t_after_play"].as_f64().unwrap(),
    );
    assert!(t1 > t0, "playing did not advance the time ({t0} -> {t1})");
}

/// Rewrites a thesis run's trace the way a sensor model with a tracker will:
/// measured range and bearing columns, track-state words in `contact`, slot
/// columns, an unknown extra column, and a `detections.csv`.
fn add_sensor_columns(dir: &Path) {
    let text = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap();
    let cols: Vec<&str> = head.split(',').collect();
    let at = |n: &str| cols.iter().position(|c| *c == n).unwrap();
    let (cv, ct, cr, cb, cc, cx, cy) = (
        at("vehicle"),
        at("t_s"),
        at("range_m"),
        at("bearing_rad"),
        at("contact"),
        at("x_m"),
        at("y_m"),
    );
    let states = [
        "tentative",
        "tracking",
        "tracking",
        "coasting",
        "lost",
        "searching",
        "direct",
        "unseen",
    ];
    let mut out = format!(
        "{head},range_meas_m,bearing_meas_rad,range_est_m,bearing_est_rad,slot_x_m,slot_y_m,future\n"
    );
    let mut det = String::from("t_s,vehicle,range_m,bearing_rad,intensity_db,associated\n");
    for (k, l) in lines.enumerate() {
        let mut c: Vec<String> = l.split(',').map(str::to_string).collect();
        if c[cv] == "follower" {
            let (r, b): (f64, f64) = (c[cr].parse().unwrap(), c[cb].parse().unwrap());
            c[cc] = states[(k / 400) % states.len()].to_string();
            let wobble = ((k as f64) * 0.37).sin();
            let (x, y): (f64, f64) = (c[cx].parse().unwrap(), c[cy].parse().unwrap());
            c.push(format!(
                "{},{},{},{},{},{},x",
                r + 0.3 * wobble,
                b + 0.01 * wobble,
                r,
                b,
                x + 2.0,
                y
            ));
            if k % 8 == 1 {
                det.push_str(&format!(
                    "{},follower,{},{},-20,1\n",
                    c[ct],
                    r + 0.2 * wobble,
                    b
                ));
                det.push_str(&format!(
                    "{},follower,{},{},-31,0\n",
                    c[ct],
                    40.0 + 20.0 * wobble,
                    0.5 * wobble
                ));
            }
        } else {
            c.push(",,,,,,x".to_string());
        }
        out.push_str(&c.join(","));
        out.push('\n');
    }
    std::fs::write(dir.join("trace.csv"), out).unwrap();
    std::fs::write(dir.join("detections.csv"), det).unwrap();
}

#[test]
fn report_of_a_run_with_sensor_columns_and_detections_plays() {
    let Some(bin) = browser_or_skip("report_of_a_run_with_sensor_columns_and_detections_plays")
    else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("thesis");
    shoal(&[
        "run",
        "thesis",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "--every",
        "4",
    ]);
    add_sensor_columns(&out);
    shoal(&["report", out.to_str().unwrap(), "--html", "--mcap"]);
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        page.contains(r#""meas":{"#)
            && page.contains(r#""slot":{"#)
            && page.contains(r#""detections":{"#)
    );
    let r = self_test(&bin, &out.join("report.html"), 15_000);
    assert_eq!(r["errors"], serde_json::json!([]), "page errors");
    assert_eq!(r["frames"], 8690usize.div_ceil(4));
    assert_eq!(r["start"]["drawn"], 2, "{}", r["start"]);
    assert!(r["pixels_changed"].as_u64().unwrap() > 2000);
    let (t0, t1) = (
        r["t_before_play"].as_f64().unwrap(),
        r["t_after_play"].as_f64().unwrap(),
    );
    assert!(
        t1 - t0 > 0.5,
        "playing did not advance the time ({t0} -> {t1})"
    );
    let png = screenshot(
        &bin,
        &out.join("report.html"),
        "t=150&follow=follower&zoom=4",
        "1500,820",
        "report-sensor.png",
    );
    assert!(png.len() > 20_000);
}
