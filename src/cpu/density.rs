//! CPU twin of `shaders/density.wgsl`: continuity rate with delta-SPH, and the per-material
//! normalised density of the paper's Eq. (5).

use rayon::prelude::*;

use super::lanes::{CellView, Fields, LANES, Lanes, for_neighbour_chunks, lane_sum, lanes};
use crate::kernel::{
    dot, eos_pressure, for_neighbours, hydrostatic_coef, hydrostatic_slope, kernel_grad_of,
    kernel_w, pow5,
};
use crate::state::{Control, KERNEL_WENDLAND_C2, Params, Particle, Rate, SOIL, is_wall};

/// Density rate from the kicked velocities, with hydrostatically corrected delta-SPH diffusion.
/// Gathers `view` from the particles first, then runs the lane loop of [`continuity_at`].
#[allow(clippy::too_many_arguments)] // one argument per binding of the shader it twins
pub fn continuity(
    params: &Params,
    control: &Control,
    particles: &[Particle],
    view: &mut CellView,
    cell_count: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
    rates: &mut [Rate],
) {
    if control.dt == 0.0 {
        return;
    }
    view.gather(particles, sorted, Fields::Continuity);
    let view: &CellView = view;
    rates.par_iter_mut().enumerate().for_each(|(i, out)| {
        let pi = particles[i];
        if is_wall(pi.phase) {
            return;
        }
        out.drho = match params.kernel == KERNEL_WENDLAND_C2 {
            true => continuity_at::<true>(params, pi, view, cell_count, cell_start),
            false => continuity_at::<false>(params, pi, view, cell_count, cell_start),
        };
    });
}

/// d rho / dt of fluid particle `pi`: the WGSL loop's pair terms, summed in lanes.
#[inline(always)]
fn continuity_at<const WENDLAND: bool>(
    params: &Params,
    pi: Particle,
    view: &CellView,
    cell_count: &[u32],
    cell_start: &[u32],
) -> f32 {
    let h = params.h;
    let support2 = 4.0 * h * h;
    let eps = 0.01 * h * h;
    let inv_h = 1.0 / h;
    let norm_h = params.kernel_norm * inv_h;
    let g = params.gravity;
    let mat = params.materials[pi.phase as usize];
    let delta_coef = 2.0 * mat.delta * h * mat.c0;
    let delta_on = mat.delta > 0.0;
    let hydro_coef = hydrostatic_coef(&mat);
    // Flux and diffusion in separate lanes: two short add chains instead of one long one.
    let mut flux_sum: Lanes = [0.0; LANES];
    let mut diffusion_sum: Lanes = [0.0; LANES];
    for_neighbour_chunks(pi.pos, params, cell_start, cell_count, |k0, end| {
        let (x, y) = (lanes(&view.x, k0), lanes(&view.y, k0));
        let (vx, vy) = (lanes(&view.vx, k0), lanes(&view.vy, k0));
        let (rho, vol, phase) = (
            lanes(&view.rho, k0),
            lanes(&view.vol, k0),
            lanes(&view.phase, k0),
        );
        for l in 0..LANES {
            let wall_j = is_wall(phase[l]);
            let r = [pi.pos[0] - x[l], pi.pos[1] - y[l]];
            let r2 = dot(r, r);
            let pair =
                (k0 + l < end) & (r2 < support2) & (r2 != 0.0) & (wall_j | (phase[l] == pi.phase));
            // Masked lanes take r = 2h so nothing below divides by zero.
            let r2 = if pair { r2 } else { support2 };
            let rr = r2.sqrt();
            let s = kernel_grad_of::<WENDLAND>(rr, 1.0 / rr, inv_h, norm_h);
            let grad = [r[0] * s, r[1] * s];
            let vj = if wall_j { [0.0, 0.0] } else { [vx[l], vy[l]] };
            let flux = pi.rho * vol[l] * dot([pi.vel[0] - vj[0], pi.vel[1] - vj[1]], grad);
            // psi = (rho_j - rho_i) + hydrostatic_slope (g . r), times s^5 = (rho_i +
            // rho_j)^5 so that its division joins the one by r^2 + eps.
            let s5 = pow5(pi.rho + rho[l]);
            let psi_s5 = (rho[l] - pi.rho) * s5 + hydro_coef * dot(g, r);
            let diffusion = delta_coef * psi_s5 * (-dot(r, grad)) / (s5 * (r2 + eps)) * vol[l];
            flux_sum[l] += if pair { flux } else { 0.0 };
            diffusion_sum[l] += if pair & !wall_j & delta_on {
                diffusion
            } else {
                0.0
            };
        }
    });
    lane_sum(flux_sum) + lane_sum(diffusion_sum)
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
