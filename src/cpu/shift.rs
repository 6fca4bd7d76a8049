//! CPU twin of `shaders/shift.wgsl`: particle shifting against the gradient of the particle
//! concentration (Lind et al. 2012's Fickian form, diffusivity A c0 h with c0 the slowest
//! fluid's sound speed), none within the support of the other fluid or of a free surface, into
//! `carry` with the density's first-order correction.

use super::{State, simd};
use crate::kernel::{
    Support, dot, for_neighbours_of, kernel_grad, kernel_w, layer_volume, porosity,
};
use crate::state::{is_fluid, is_wall};

/// Lind et al.'s anti-clumping weight (the WGSL `CLUMP_R`).
pub const CLUMP_R: f32 = 0.2;
/// A divergence of position below this marks a particle within the support of a free surface
/// (the WGSL `SURFACE_DIV`; 2 in the bulk).
pub const SURFACE_DIV: f32 = 1.95;
/// The largest shift of one step, in h (the WGSL `MAX_SHIFT`).
pub const MAX_SHIFT: f32 = 0.05;

/// Adds each moving fluid particle's shift dr = -A c0 h dt grad C (`shifting` holds A c0) to its
/// carried displacement, and dr . grad rho to its carried density.
pub fn shift(s: &mut State) {
    let b = &mut s.buf;
    let dt = b.control.dt;
    if dt == 0.0 {
        return;
    }
    let (params, src, pore) = (&b.params, &b.particles, &b.pore);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let sup = Support::of(params);
    let span = b.dispatch.range();
    let shifts = simd::par_map(
        span.clone(),
        #[inline(always)]
        |i| {
            let pi = src[i];
            if !is_fluid(pi.phase()) {
                return None;
            }
            let mat = &params.materials[pi.material() as usize];
            if mat.shifting == 0.0 {
                return None;
            }
            let (mut grad_c, mut grad_rho) = ([0.0f32; 2], [0.0f32; 2]);
            let (mut div_r, mut beside_other) = (0.0f32, false);
            for_neighbours_of(&pi, src, params, cell_start, cell_count, sorted, |j| {
                let pj = src[j];
                let wall_j = is_wall(pj.phase());
                if j == i || !(wall_j || is_fluid(pj.phase())) {
                    return;
                }
                let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                let r2 = dot(r, r);
                if r2 >= sup.support2 || r2 == 0.0 {
                    return;
                }
                let rr = r2.sqrt();
                let w = kernel_w(rr, sup.h, params.kernel_norm, params.kernel);
                let g = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
                let gw = [g * r[0], g * r[1]];
                let f = w * mat.inv_w_dx;
                let f2 = f * f;
                let c = 1.0 + CLUMP_R * f2 * f2;
                grad_c = [grad_c[0] + c * gw[0], grad_c[1] + c * gw[1]];
                div_r -= g * r2;
                if pj.phase() == pi.phase() {
                    let d = layer_volume(&pj, porosity(pore, j, params)) * (pj.rho - pi.rho);
                    grad_rho = [grad_rho[0] + d * gw[0], grad_rho[1] + d * gw[1]];
                } else if !wall_j {
                    beside_other = true;
                }
            });
            // Every lattice has the spacing dx, so each neighbour counts the rest volume dx^2.
            let vol0 = pi.mass / (porosity(pore, i, params) * mat.rho0);
            if beside_other || vol0 * div_r < SURFACE_DIV {
                return None;
            }
            let k = -(mat.shifting * sup.h * dt * vol0);
            let mut dr = [k * grad_c[0], k * grad_c[1]];
            let len = dot(dr, dr).sqrt();
            let most = MAX_SHIFT * sup.h;
            if len > most {
                let k = most / len;
                dr = [dr[0] * k, dr[1] * k];
            }
            Some((dr, dot(dr, grad_rho)))
        },
    );
    for (carry, shift) in b.carry[span].iter_mut().zip(shifts) {
        if let Some((dr, drho)) = shift {
            carry.pos = [carry.pos[0] + dr[0], carry.pos[1] + dr[1]];
            carry.rho += drho;
        }
    }
}
