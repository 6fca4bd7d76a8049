//! The step a scene starts with, which of its limits sets it, and the refusal of a run whose
//! steps to its end pass [`MAX_STEPS`]: a magnitude that collapses the step is refused with the
//! field that sets it, not left to crawl.

use super::checks::{Check, OUTPUTS_MAX, fail, number};
use super::scene::Scene;
use crate::state::SOIL;

/// The most steps a run may take to its end: at a hundred million particle-steps a second, a
/// run of 10,000 particles would take more than a day.
pub const MAX_STEPS: f64 = 1e9;

/// The step at rest and what sets it.
#[derive(Debug, Clone, PartialEq)]
pub struct StartStep {
    /// Seconds.
    pub dt: f64,
    /// The limit, in words with its value (`cfl h / c0 of water, c0 40.00 m/s`).
    pub limit: String,
    /// The case field that sets it.
    pub field: String,
}

impl Scene {
    /// The step of the scene at rest, as the step pass takes it: the least of cfl h / c0 over
    /// its materials, 0.25 sqrt(h / |g|), the viscous limit and the capillary one (each 1e30 s
    /// where it does not apply, so it never sets the step).
    pub fn start_step(&self) -> StartStep {
        let mut best = StartStep {
            dt: f64::INFINITY,
            limit: String::new(),
            field: String::new(),
        };
        let mut take = |dt: f64, limit: String, field: String| {
            if dt < best.dt {
                best = StartStep { dt, limit, field };
            }
        };
        let cfl = self.run.cfl;
        for m in (self.materials.iter()).filter(|m| self.has_material(m.id)) {
            let (what, field) = match m.phase {
                SOIL => ("its wave speed", "youngs_modulus"),
                _ => ("c0", "sound_speed"),
            };
            take(
                cfl * self.h / m.c0,
                format!("cfl h / c0 of {}, {what} {:.2} m/s", m.name, m.c0),
                format!("materials.{}.{field}", m.name),
            );
            take(
                self.viscous_dt(m),
                format!(
                    "the viscous limit of {}, viscosity {:e} Pa s",
                    m.name, m.viscosity
                ),
                format!("materials.{}.viscosity", m.name),
            );
        }
        let g = self.gravity[0].hypot(self.gravity[1]);
        if g > 0.0 {
            take(
                0.25 * (self.h / g).sqrt(),
                format!("0.25 sqrt(h / |g|), |g| = {g:e} m/s^2"),
                "gravity".into(),
            );
        }
        take(
            self.capillary_dt_limit(),
            format!("the capillary limit, {:e} N/m", self.surface_tension),
            "surface_tension".into(),
        );
        best
    }

    /// The steps to `end` seconds from the start's step, or the field that sets a step too
    /// small for it and why.
    pub fn steps_to(&self, end: f64) -> Check<f64> {
        let step = self.start_step();
        let steps = end / step.dt;
        if steps > MAX_STEPS || steps.is_nan() {
            return fail(
                step.field,
                format!(
                    "sets a step of {:.3e} s ({}): the {} s to the end would take {steps:.2e} \
                     steps, past the limit of {MAX_STEPS:e}",
                    step.dt,
                    step.limit,
                    number(end)
                ),
            );
        }
        Ok(steps)
    }

    /// [`Scene::steps_to`] for an end other than the case's, and its outputs at the case's
    /// intervals within [`OUTPUTS_MAX`].
    pub fn check_end(&self, end: f64) -> Check<()> {
        self.steps_to(end)?;
        let outputs = end / self.run.output_interval.min(self.run.frame_interval);
        if outputs > OUTPUTS_MAX {
            return fail(
                "end_time",
                format!(
                    "{} s would write {} rows or frames at the case's intervals, past the limit \
                     of {OUTPUTS_MAX:e}",
                    number(end),
                    number(outputs)
                ),
            );
        }
        Ok(())
    }
}
