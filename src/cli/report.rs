//! `shoal report DIR`, and the `--html` / `--mcap` outputs of `shoal run`:
//! both read a run directory back and write the viewers into it.

use std::path::Path;

use shoal::output::run_dir::RunDir;
use shoal::output::{html, mcap, write_atomic};

use super::commands::Failure;

/// Which viewer files to write.
#[derive(Debug, Clone, Copy)]
pub struct Viewers {
    pub html: bool,
    pub mcap: bool,
}

/// Reads the run in `dir` and writes `report.html` and/or `run.mcap` (with
/// `foxglove-layout.json`) into `dir`; returns the names written.
pub fn write_viewers(dir: &Path, what: Viewers) -> Result<Vec<String>, Failure> {
    let mut written = Vec::new();
    if !what.html && !what.mcap {
        return Ok(written);
    }
    let run = RunDir::load(dir).map_err(|e| Failure {
        message: e.to_string(),
        code: 2,
    })?;
    let io = |file: &str, e: std::io::Error| Failure {
        message: format!("{}: {e}", dir.join(file).display()),
        code: 1,
    };
    if what.html {
        let page = html::report_html(&run, html::Budgets::default());
        write_atomic(&dir.join("report.html"), page.as_bytes())
            .map_err(|e| io("report.html", e))?;
        written.push("report.html".to_string());
    }
    if what.mcap {
        let bytes = mcap::write_mcap(&run, mcap::DEFAULT_SAMPLE_BUDGET).map_err(|e| Failure {
            message: format!("{}: {e}", dir.join("run.mcap").display()),
            code: 1,
        })?;
        write_atomic(&dir.join("run.mcap"), &bytes).map_err(|e| io("run.mcap", e))?;
        written.push("run.mcap".to_string());
        write_atomic(
            &dir.join("foxglove-layout.json"),
            mcap::foxglove_layout(&run).as_bytes(),
        )
        .map_err(|e| io("foxglove-layout.json", e))?;
        written.push("foxglove-layout.json".to_string());
    }
    Ok(written)
}

/// `shoal report DIR`: writes the viewers for a finished run (the report when
/// no flag is given).
pub fn report(dir: &Path, html: bool, mcap: bool) -> Result<(), Failure> {
    if !dir.is_dir() {
        return Err(Failure {
            message: format!("{}: not a run directory", dir.display()),
            code: 2,
        });
    }
    let what = Viewers {
        html: html || !mcap,
        mcap,
    };
    let written = write_viewers(dir, what)?;
    println!("wrote {}/: {}", dir.display(), written.join(", "));
    Ok(())
}
