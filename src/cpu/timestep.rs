//! CPU twin of `shaders/timestep.wgsl`: CFL and force limits reduced to one step size.

use rayon::prelude::*;

use crate::state::{Control, Params, Particle, Rate, is_wall};

/// Workgroup size of the partial reduction.
pub const DT_GROUP: usize = 64;
const BIG: f32 = 1e30;

fn particle_dt(params: &Params, p: &Particle, rate: &Rate) -> f32 {
    if is_wall(p.phase) {
        return BIG;
    }
    let h = params.h;
    let c0 = params.materials[p.phase as usize].c0;
    let speed = (p.vel[0] * p.vel[0] + p.vel[1] * p.vel[1]).sqrt();
    let mut dt = params.cfl * h / (c0 + speed);
    let a = (rate.acc[0] * rate.acc[0] + rate.acc[1] * rate.acc[1]).sqrt();
    if a > 0.0 {
        dt = dt.min(0.25 * (h / a).sqrt());
    }
    dt
}

/// Minimum step limit of each group of `DT_GROUP` particles.
pub fn dt_partial(
    params: &Params,
    particles: &[Particle],
    rates: &[Rate],
    dt_partials: &mut [f32],
) {
    dt_partials.par_iter_mut().enumerate().for_each(|(g, out)| {
        let lo = (g * DT_GROUP).min(particles.len());
        let hi = ((g + 1) * DT_GROUP).min(particles.len());
        *out = (lo..hi)
            .map(|i| particle_dt(params, &particles[i], &rates[i]))
            .fold(BIG, f32::min);
    });
}

/// Reduces the partials, clamps the step to the chunk's target time and advances the clock.
pub fn dt_final(params: &Params, control: &mut Control, dt_partials: &[f32]) {
    let mut dt = dt_partials.iter().copied().fold(BIG, f32::min);
    if dt >= BIG {
        dt = params.cfl * params.h / params.materials[0].c0;
    }
    if control.done() {
        dt = 0.0;
    } else {
        let remaining = control.target - control.elapsed;
        // A NaN step also ends the chunk: the chunk ends and the host's checks see it.
        if dt.is_nan() || dt >= remaining {
            dt = remaining;
            control.elapsed = control.target;
        } else {
            control.elapsed += dt;
        }
        control.step += 1;
    }
    control.dt = dt;
}
