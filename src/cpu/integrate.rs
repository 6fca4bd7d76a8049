//! CPU twin of `shaders/integrate.wgsl`: leap-frog kick and drift.

use rayon::prelude::*;

use crate::kernel::eos_pressure;
use crate::state::{Control, Params, Particle, Rate, SOIL, Soil, is_wall};

/// v(n+1/2) = v(n-1/2) + a dt for every moving particle.
pub fn kick(params: &Params, control: &Control, particles: &mut [Particle], rates: &[Rate]) {
    let dt = control.dt;
    if dt == 0.0 {
        return;
    }
    let n = params.n_particles as usize;
    particles[..n]
        .par_iter_mut()
        .zip(rates.par_iter())
        .for_each(|(p, rate)| {
            if is_wall(p.phase) {
                return;
            }
            for k in 0..2 {
                p.vel[k] += rate.acc[k] * dt;
            }
        });
}

/// x += v dt, rho += drho dt and the pressure from the equation of state (soil: its mean
/// pressure).
pub fn drift(
    params: &Params,
    control: &Control,
    particles: &mut [Particle],
    rates: &[Rate],
    soil: &[Soil],
) {
    let dt = control.dt;
    if dt == 0.0 {
        return;
    }
    particles
        .par_iter_mut()
        .zip(rates.par_iter())
        .enumerate()
        .for_each(|(i, (p, rate))| {
            if is_wall(p.phase) {
                return;
            }
            for k in 0..2 {
                p.pos[k] += p.vel[k] * dt;
            }
            p.rho += rate.drho * dt;
            p.p = if p.phase == SOIL {
                soil[i].mean_pressure()
            } else {
                eos_pressure(p.rho, &params.materials[p.phase as usize])
            };
        });
}
