//! CPU twin of `shaders/momentum.wgsl`: Eq. (6) with artificial viscosity; the scalar pressure
//! sum for water and air, the stress-tensor sum with artificial stress for soil.

use rayon::prelude::*;

use crate::kernel::{dot, for_neighbours, kernel_grad, kernel_w};
use crate::state::{Control, Params, Particle, Rate, SOIL, Soil, WALL_FREE_SLIP, is_wall};

/// Exponent n of the artificial stress's f^n, f = W(r) / W(dx) (Bui et al. 2008).
pub const ART_EXPONENT: f32 = 2.55;

/// Stress-divergence acceleration of soil particle `i` (the WGSL `soil_acceleration`).
fn soil_acceleration(
    params: &Params,
    i: usize,
    particles: &[Particle],
    soil: &[Soil],
    cell_count: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
) -> [f32; 2] {
    let pi = particles[i];
    let mat = params.materials[SOIL as usize];
    let h = params.h;
    let support2 = 4.0 * h * h;
    let eps = 0.01 * h * h;
    let inv_h = 1.0 / h;
    let norm_h = params.kernel_norm * inv_h;
    let visc_coef = -mat.alpha * mat.c0 * h;
    let si = soil[i];
    let rho2_i = pi.rho * pi.rho;
    let ti = [
        si.stress[0] / rho2_i,
        si.stress[1] / rho2_i,
        si.stress[2] / rho2_i,
    ];
    let has_art_i = si.art != [0.0; 3];
    let mut acc = [0.0f32; 2];
    for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
        if j == i {
            return;
        }
        let pj = particles[j];
        let wall_j = is_wall(pj.phase);
        if !wall_j && pj.phase != SOIL {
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
        let sj = soil[j];
        let (mut mj, mut rho_j, mut vj, mut art_j) = (pj.mass, pj.rho, pj.vel, sj.art);
        if wall_j {
            rho_j = mat.rho0;
            mj = mat.rho0 * (pj.mass / pj.rho);
            vj = sj.wall_vel;
            art_j = [0.0; 3];
        }
        // Walls carry the mirrored soil velocity (free-slip: the normal part only).
        let vr = dot([pi.vel[0] - vj[0], pi.vel[1] - vj[1]], r).min(0.0);
        let visc = visc_coef * vr / ((r2 + eps) * (0.5 * (pi.rho + rho_j)));
        let rho2_j = rho_j * rho_j;
        let mut t = [
            ti[0] + sj.stress[0] / rho2_j - visc,
            ti[1] + sj.stress[1] / rho2_j - visc,
            ti[2] + sj.stress[2] / rho2_j - 0.0,
        ];
        if has_art_i || art_j != [0.0; 3] {
            let f = kernel_w(rr, h, params.kernel_norm, params.kernel) * mat.inv_w_dx;
            let fe = f.powf(ART_EXPONENT);
            for k in 0..3 {
                t[k] += fe * (si.art[k] + art_j[k]);
            }
        }
        acc[0] += mj * (t[0] * grad[0] + t[2] * grad[1]);
        acc[1] += mj * (t[2] * grad[0] + t[1] * grad[1]);
    });
    acc
}

/// Acceleration of every moving particle.
#[allow(clippy::too_many_arguments)] // one argument per binding of the shader it twins
pub fn momentum(
    params: &Params,
    control: &Control,
    particles: &[Particle],
    cell_count: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
    soil: &[Soil],
    rates: &mut [Rate],
) {
    if control.done() {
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
        let g = [
            params.gravity[0] - mat.damping * pi.vel[0],
            params.gravity[1] - mat.damping * pi.vel[1],
        ];
        if pi.phase == SOIL {
            let acc = soil_acceleration(params, i, particles, soil, cell_count, cell_start, sorted);
            out.acc = [acc[0] + g[0], acc[1] + g[1]];
            return;
        }
        let visc_coef = -mat.alpha * mat.c0 * h;
        let p_over_rho2_i = pi.p / (pi.rho * pi.rho);
        let mut acc = [0.0f32; 2];
        for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
            if j == i {
                return;
            }
            let pj = particles[j];
            if !is_wall(pj.phase) && pj.phase != pi.phase {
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
            // -alpha c0 mu / rho_mean, mu = h min(vr, 0) / (r^2 + eps): approaching pairs only,
            // without a branch.
            let vr = dot([pi.vel[0] - pj.vel[0], pi.vel[1] - pj.vel[1]], r).min(0.0);
            let mut visc = visc_coef * vr / ((r2 + eps) * (0.5 * (pi.rho + pj.rho)));
            if pj.phase == WALL_FREE_SLIP {
                visc = 0.0;
            }
            let p_over_rho2_j = pj.p / (pj.rho * pj.rho);
            let f = pj.mass * (p_over_rho2_i + p_over_rho2_j + visc);
            acc[0] -= f * grad[0];
            acc[1] -= f * grad[1];
        });
        out.acc = [acc[0] + g[0], acc[1] + g[1]];
    });
}
