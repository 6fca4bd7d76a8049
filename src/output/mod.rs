//! Run outputs: VTU frames with their `.pvd` series, `observables.csv` and `summary.json`.

pub mod font;
pub mod plot;
pub mod render;
pub mod vtu;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};

/// Contents of `summary.json`. The first keys are read by scripts outside the project: keep them.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub case: String,
    /// All moving particles.
    pub particles: usize,
    pub wall_particles: usize,
    pub steps: u64,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    /// `gpu` or `cpu`.
    pub backend: String,
    pub adapter: String,
    /// Moving particles per material.
    pub materials: BTreeMap<String, usize>,
    /// Moving particle-steps per wall-clock second.
    pub particle_steps_per_s: f64,
    pub particle_spacing: f64,
    pub smoothing_length: f64,
    pub frames: usize,
    /// Bytes read back from the device over the run (0 on the CPU path; profiling's own
    /// timestamp read-backs not counted).
    pub readback_bytes: u64,
    /// Health checks made (one per output interval, plus the start).
    pub health_checks: u64,
    /// Particles removed because they left the domain through an open side.
    pub particles_removed: u64,
    /// The run stopped on SIGINT or SIGTERM at `sim_time_s`, after writing a checkpoint.
    pub interrupted: bool,
    /// Per-pass counts and times, with `--profile`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<crate::profile::PassTiming>>,
}

/// Writes `summary.json`.
pub fn write_summary(dir: &Path, s: &Summary) -> Result<()> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(s).expect("summary serialises");
    std::fs::write(&path, text + "\n").map_err(|e| Error::io(path, e))
}

/// `observables.csv`, written row by row as the run goes.
pub struct ObservablesCsv {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    /// Rows written (the header not counted).
    rows: usize,
}

impl ObservablesCsv {
    /// Creates the file with the header `t,<observer>...`; names holding a comma (probes such as
    /// `p@0.5,0.1`) are quoted as CSV requires.
    pub fn create(dir: &Path, names: &[&str]) -> Result<Self> {
        let path = dir.join("observables.csv");
        let file = std::fs::File::create(&path).map_err(|e| Error::io(&path, e))?;
        let mut csv = ObservablesCsv {
            out: std::io::BufWriter::new(file),
            path,
            rows: 0,
        };
        let quote = |n: &str| {
            if n.contains([',', '"']) {
                format!("\"{}\"", n.replace('"', "\"\""))
            } else {
                n.to_string()
            }
        };
        let header: Vec<String> = std::iter::once("t".to_string())
            .chain(names.iter().map(|n| quote(n)))
            .collect();
        csv.line(&header.join(","))?;
        Ok(csv)
    }

    /// Reopens the file of a run resumed after `rows` rows: the header and those rows are
    /// kept, any written after them (before the run was stopped) dropped.
    pub fn resume(dir: &Path, rows: usize) -> Result<Self> {
        let path = dir.join("observables.csv");
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let kept: Vec<&str> = text.lines().take(rows + 1).collect();
        if kept.len() != rows + 1 {
            return Err(Error::Checkpoint(format!(
                "{} holds {} rows, the checkpoint {rows}",
                path.display(),
                kept.len().saturating_sub(1)
            )));
        }
        let mut body = kept.join("\n");
        body.push('\n');
        std::fs::write(&path, body).map_err(|e| Error::io(&path, e))?;
        let file = (std::fs::OpenOptions::new().append(true).open(&path))
            .map_err(|e| Error::io(&path, e))?;
        Ok(ObservablesCsv {
            out: std::io::BufWriter::new(file),
            path,
            rows,
        })
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    fn line(&mut self, s: &str) -> Result<()> {
        writeln!(self.out, "{s}").map_err(|e| Error::io(&self.path, e))
    }

    /// Appends one row.
    pub fn row(&mut self, t: f64, values: &[f64]) -> Result<()> {
        let mut s = format!("{t:.6}");
        for v in values {
            s.push_str(&format!(",{v:.6e}"));
        }
        self.line(&s)?;
        self.rows += 1;
        self.out.flush().map_err(|e| Error::io(&self.path, e))
    }
}
