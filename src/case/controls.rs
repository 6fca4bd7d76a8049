//! Run controls: their JSON form (`run` of a case) and its checks, with their defaults.

use serde::Deserialize;

use super::checks::{Check, OUTPUTS_MAX, fail, number, positive};
use super::scene::RunControls;

/// Run controls.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub end_time: f64,
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Seconds between rows of observables.csv (default end_time / 100).
    pub output_interval: Option<f64>,
    /// Seconds between VTU frames (default end_time / 20).
    pub frame_interval: Option<f64>,
    /// Steps between per-material density normalisations, Eq. (5) (default 20; 0 = never).
    #[serde(default = "default_filter_interval")]
    pub density_filter_interval: u32,
    /// What happens to a particle that leaves the domain through an open side.
    #[serde(default)]
    pub leaving_particles: Leaving,
}

/// What happens to a particle that leaves the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Leaving {
    /// It is removed and counted; the run goes on.
    #[default]
    Remove,
    /// The run stops, naming it.
    Stop,
}

fn default_cfl() -> f64 {
    0.2
}
fn default_filter_interval() -> u32 {
    20
}

/// Run controls with their defaults.
pub(super) fn run_controls(r: &RunSpec) -> Check<RunControls> {
    let end_time = positive("run.end_time", r.end_time)?;
    if !(r.cfl.is_finite() && r.cfl > 0.0 && r.cfl <= 4.0) {
        return fail(
            "run.cfl",
            format!(
                "must lie in (0, 4], got {} (explicit SPH is stable up to about 1)",
                r.cfl
            ),
        );
    }
    // Each interval is a row or a frame to write: a million of them is past any use.
    let interval = |field: &str, v: Option<f64>, default: f64| match v {
        Some(v) if positive(field, v)? < end_time / OUTPUTS_MAX => fail(
            field,
            format!(
                "{} s would write {} outputs to run.end_time {} s: at most {OUTPUTS_MAX:e}",
                number(v),
                number(end_time / v),
                number(end_time)
            ),
        ),
        Some(v) => Ok(v),
        None => Ok(end_time / default),
    };
    let output_interval = interval("run.output_interval", r.output_interval, 100.0)?;
    let frame_interval = interval("run.frame_interval", r.frame_interval, 20.0)?;
    Ok(RunControls {
        end_time,
        cfl: r.cfl,
        output_interval,
        frame_interval,
        filter_interval: r.density_filter_interval,
        remove_leaving: r.leaving_particles == Leaving::Remove,
    })
}
