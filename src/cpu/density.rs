//! CPU twin of `shaders/density.wgsl`: continuity rate with delta-SPH, and the per-material
//! normalised density of the paper's Eq. (5).

use rayon::prelude::*;

use crate::kernel::{dot, eos_pressure, for_neighbours, hydrostatic_slope, kernel_grad, kernel_w};
use crate::state::{Control, Params, Particle, Rate, SOIL, is_wall};

/// Density rate from the kicked velocities, with hydrostatically corrected delta-SPH diffusion.
pub fn continuity(
    params: &Params,
    control: &Control,
    particles: &[Particle],
    cell_count: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
    rates: &mut [Rate],
) {
    if control.dt == 0.0 {
        return;
    }
    let h = params.h;
    let support2 = 4.0 * h * h;
    let eps = 0.01 * h * h;
    let inv_h = 1.0 / h;
    let norm_h = params.kernel_norm * inv_h;
    rates.par_iter_mut().enumerate().for_each(|(i, out)| {
        let pi = particles[i];
        if is_wall(pi.phase) {
            return;
        }
        let mat = params.materials[pi.phase as usize];
        let delta_coef = 2.0 * mat.delta * h * mat.c0;
        let mut drho = 0.0f32;
        for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
            if j == i {
                return;
            }
            let pj = particles[j];
            let wall_j = is_wall(pj.phase);
            if !wall_j && pj.phase != pi.phase {
                return;
            }
            let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
            let r2 = dot(r, r);
            if r2 >= support2 || r2 == 0.0 {
                return;
            }
            let rr = r2.sqrt();
            let s = kernel_grad(rr, 1.0 / rr, inv_h, norm_h, params.kernel);
            let grad = [r[0] * s, r[1] * s];
            let vol_j = pj.mass / pj.rho;
            let vj = if wall_j { [0.0, 0.0] } else { pj.vel };
            drho += pi.rho * vol_j * dot([pi.vel[0] - vj[0], pi.vel[1] - vj[1]], grad);
            if !wall_j && mat.delta > 0.0 {
                let slope = hydrostatic_slope(pi.rho, pj.rho, &mat);
                let psi = (pj.rho - pi.rho) + slope * dot(params.gravity, r);
                drho += delta_coef * psi * (-dot(r, grad)) / (r2 + eps) * vol_j;
            }
        });
        out.drho = drho;
    });
}

fn filter_due(params: &Params, control: &Control) -> bool {
    params.filter_interval > 0
        && control.step.is_multiple_of(params.filter_interval)
        && !control.done()
}

/// The paper's Eq. (5), rho_i = sum m_j W / sum (m_j / rho_j) W over the particle's own material,
/// with each rho_j first carried to r_i along the hydrostatic gradient (rho0 / c0^2) g, so the
/// one-sided sums next to walls and the surface keep a fluid at rest at rest. Into `rho_scratch`.
pub fn normalize_density(
    params: &Params,
    control: &Control,
    particles: &[Particle],
    cell_count: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
    rho_scratch: &mut [f32],
) {
    if !filter_due(params, control) {
        return;
    }
    let h = params.h;
    let support2 = 4.0 * h * h;
    rho_scratch.par_iter_mut().enumerate().for_each(|(i, out)| {
        let pi = particles[i];
        if is_wall(pi.phase) {
            return;
        }
        let mat = &params.materials[pi.phase as usize];
        let mut num = 0.0f32;
        let mut den = 0.0f32;
        for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
            let pj = particles[j];
            if pj.phase != pi.phase {
                return;
            }
            let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
            let r2 = r[0] * r[0] + r[1] * r[1];
            if r2 >= support2 {
                return;
            }
            let vol_w =
                pj.mass / pj.rho * kernel_w(r2.sqrt(), h, params.kernel_norm, params.kernel);
            let slope = hydrostatic_slope(pi.rho, pj.rho, mat);
            num += (pj.rho + slope * dot(params.gravity, r)) * vol_w;
            den += vol_w;
        });
        *out = num / den;
    });
}

/// Writes the normalised density back and updates the pressure from the equation of state.
pub fn commit_density(
    params: &Params,
    control: &Control,
    particles: &mut [Particle],
    rho_scratch: &[f32],
) {
    if !filter_due(params, control) {
        return;
    }
    particles
        .par_iter_mut()
        .zip(rho_scratch.par_iter())
        .for_each(|(p, &rho)| {
            if is_wall(p.phase) {
                return;
            }
            p.rho = rho;
            // Soil's pressure is its mean stress, not a function of density.
            if p.phase != SOIL {
                p.p = eos_pressure(rho, &params.materials[p.phase as usize]);
            }
        });
}
