//! Export (`E`): the current view written into a new folder named after the
//! preset and the time (`<preset>-YYYYMMDD-HHMMSS`, UTC, in
//! `$GEARSCOPE_EXPORT_DIR` or the working directory): the figure as SVG
//! (the CLI's own figure code) and PNG (`gearscope::png`; skipped, and the
//! status line says why, in a build without the `png` feature or on a
//! system without fonts), its data as CSV, and the preset as TOML. The work runs in the background ([`worker`]); the status line says
//! where the files went.
//!
//! What each view writes:
//! - the charts: `simulation.svg`/`.png` (trace, phase plane, Poincaré,
//!   spectrum of the full simulation of the preset), `trace.csv`
//!   (`tau_periods,x,v`), `poincare.csv` (`x,v`: the dense section when one
//!   is on screen) and `spectrum.csv` (`f_over_fmesh,amplitude`);
//! - the bifurcation view: `bifurcation.svg`/`.png` and `bifurcation.csv`
//!   (`direction,value,regime,period,poincare_x`, one row per point);
//! - the map: `map.csv` (one row per computed cell).
//!
//! Files are written with `gearscope::atomic_write` (never half-written).

pub mod worker;

use std::path::PathBuf;
use std::sync::Arc;

use gearscope::bifurcation::Sweep;
use gearscope::preset::Preset;
use gearscope::regime_map::Cell;

use super::job::{Job, JobMsg};

/// What is exported.
#[derive(Debug, Clone, PartialEq)]
pub enum ExportView {
    /// The charts of the current point, with its dense section if any.
    Charts {
        /// The dense Poincaré section on screen.
        dense: Option<Vec<(f64, f64)>>,
    },
    /// The bifurcation diagram on screen, with the current value.
    Bifurcation {
        /// The finished sweep.
        sweep: Arc<Sweep>,
        /// The current value of the swept key.
        value: f64,
    },
    /// The map's computed cells.
    Map {
        /// The cells, row-major.
        cells: Vec<Cell>,
        /// The x and y keys.
        keys: [String; 2],
    },
}

/// One export to write.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportJob {
    /// The preset shown.
    pub preset: Preset,
    /// Its name (the folder's and the figures' title).
    pub name: String,
    /// The view.
    pub view: ExportView,
    /// The folder to export into; `None`: `$GEARSCOPE_EXPORT_DIR`, else the
    /// working directory (a served session's runtime sets its own folder).
    pub base: Option<std::path::PathBuf>,
}

/// Where an export went.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportReport {
    /// The new folder.
    pub dir: PathBuf,
    /// The files written in it, in order.
    pub files: Vec<String>,
    /// Why a figure was written without its PNG (this build or system
    /// cannot render one), if it was.
    pub no_png: Option<String>,
}

/// The export's job state.
pub type ExportState = Job<ExportReport>;

/// What the export worker posts: its end.
pub type ExportMsg = JobMsg<f64, Box<ExportReport>>;

/// A name usable in a folder name: letters, digits, `-`, `_`, `.` (others
/// become `_`), never empty or starting with `.`.
pub fn folder_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    let s = s.trim_start_matches('.').to_string();
    if s.is_empty() { "preset".into() } else { s }
}

/// `YYYYMMDD-HHMMSS` of `secs` seconds after the Unix epoch (UTC).
pub fn stamp(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folder_names() {
        assert_eq!(stamp(0), "19700101-000000");
        // 2026-12-20 01:02:03 UTC
        assert_eq!(stamp(1_797_728_523), "20261220-010203");
        // 2000-02-29 (a leap day) 23:59:59
        assert_eq!(stamp(951_868_799), "20000229-235959");
        assert_eq!(folder_stem("point-fe-0.1"), "point-fe-0.1");
        assert_eq!(folder_stem("a/b c"), "a_b_c");
        assert_eq!(folder_stem("../x"), "_x");
        assert_eq!(folder_stem(""), "preset");
    }
}
