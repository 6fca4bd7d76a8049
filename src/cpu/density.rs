//! CPU twin of `shaders/density.wgsl`: continuity rate with delta-SPH, and the per-material
//! normalised density of the paper's Eq. (5).

use rayon::prelude::*;

use super::State;
use super::lanes::{
    Fields, GROUP, Inputs, LANES, LaneLoop, for_cell_chunks, lane_pass, lane_sum, lanes, seen,
};
use crate::kernel::{
    self, Support, dot, eos_pressure, for_neighbours_of, hydrostatic_coef, hydrostatic_slope,
    kernel_grad_of, kernel_w, layer_volume, pow5,
};
use crate::state::{Control, Params, Particle, Pore, SOIL, is_fluid, is_moving, is_wall, phase_of};

/// Density rate from the kicked velocities (over walls, the own phase, every material of it,
/// and, for a fluid, the other fluid; in a soil's pores -(rho / n) div u, u the mixture's flux
/// `mixture_flux`), with hydrostatically corrected delta-SPH diffusion within a material (off
/// between pore-water pairs).
/// Gathers `view` from the particles first, then runs the lane loop of `continuity_rates`.
pub fn continuity(s: &mut State) {
    if s.buf.control.dt == 0.0 {
        return;
    }
    lane_pass(s, Fields::Continuity, Continuity, |rate, drho| {
        rate.drho = drho
    });
}

/// The continuity lane loop.
struct Continuity;

impl LaneLoop for Continuity {
    type Out = f32;

    #[inline(always)]
    fn sums<const N: usize, const WENDLAND: bool, const WALLS: u8>(
        &self,
        input: &Inputs,
        cell: [i32; 2],
        ids: [usize; GROUP],
    ) -> [f32; GROUP] {
        continuity_rates::<N, WENDLAND, WALLS>(input, cell, ids)
    }
}

/// d rho / dt of the first `N` of the moving particles `ids`, which share the cell with
/// coordinates `cell`: the WGSL loop's pair terms, summed in lanes, each chunk loaded once for
/// all of them.
#[inline(always)]
fn continuity_rates<const N: usize, const WENDLAND: bool, const WALLS: u8>(
    input: &Inputs,
    cell: [i32; 2],
    ids: [usize; GROUP],
) -> [f32; GROUP] {
    let Inputs {
        params,
        particles,
        drag_rate,
        pore,
        view,
        cell_count,
        cell_start,
        ..
    } = *input;
    let Support {
        h,
        support2,
        eps,
        inv_h,
        norm_h,
    } = Support::of(params);
    let g = params.gravity;
    let mut pis = [Particle::default(); N];
    let (mut delta_coef, mut delta_on, mut hydro_coef) = ([0.0f32; N], [false; N], [0.0f32; N]);
    let mut fluid_i = [false; N];
    let (mut u_i, mut n_i) = ([[0.0f32; 2]; N], [1.0f32; N]);
    for q in 0..N {
        let pi = particles[ids[q]];
        n_i[q] = kernel::porosity(pore, ids[q], params);
        u_i[q] = mixture_flux(pi.vel, pore, ids[q], params);
        let mat = params.materials[pi.material() as usize];
        pis[q] = pi;
        delta_coef[q] = 2.0 * mat.delta * h * mat.c0;
        // Pore water diffuses through Darcy's law, not delta-SPH.
        let pore_i = drag_rate.len() == particles.len() && drag_rate[ids[q]] > 0.0;
        delta_on[q] = mat.delta > 0.0 && !pore_i;
        hydro_coef[q] = hydrostatic_coef(&mat);
        fluid_i[q] = is_fluid(pi.phase());
    }
    // Flux and diffusion in separate lanes: two short add chains instead of one long one.
    let mut flux_sum = [[0.0f32; LANES]; N];
    let mut diffusion_sum = [[0.0f32; LANES]; N];
    for_cell_chunks(
        cell,
        params,
        cell_start,
        cell_count,
        #[inline(always)]
        |k0, end| {
            // Lanes of this row (a 32-bit bound, like the other lane tests: no mask packing).
            let in_row = (end - k0) as u32;
            let (x, y) = (lanes(&view.x, k0), lanes(&view.y, k0));
            let (vx, vy) = (lanes(&view.vx, k0), lanes(&view.vy, k0));
            let (rho, vol, tag, pore) = (
                lanes(&view.rho, k0),
                lanes(&view.vol, k0),
                lanes(&view.tag, k0),
                lanes(&view.pore, k0),
            );
            for q in 0..N {
                let pi = pis[q];
                let phase_i = pi.phase();
                let seen = seen::<WALLS>(params, view, k0, pi.pos, pi.tag);
                for l in 0..LANES {
                    let phase_j = phase_of(tag[l]);
                    let wall_j = is_wall(phase_j);
                    // Its own material, and its own phase (every material of it).
                    let own = tag[l] == pi.tag;
                    let same = phase_j == phase_i;
                    let r = [pi.pos[0] - x[l], pi.pos[1] - y[l]];
                    let r2 = dot(r, r);
                    // Walls, its own phase and, for a fluid, the other fluid.
                    let pair = ((l as u32) < in_row)
                        & (r2 < support2)
                        & (r2 != 0.0)
                        & (wall_j | same | (fluid_i[q] & is_fluid(phase_j)))
                        & seen[l];
                    // Masked lanes take r = 2h so nothing below divides by zero.
                    let r2 = if pair { r2 } else { support2 };
                    let rr = r2.sqrt();
                    // grad W = r s: the sums take r . v and r . r times s (as the WGSL loop does).
                    let s = kernel_grad_of::<WENDLAND>(rr, 1.0 / rr, inv_h, norm_h);
                    // The view holds the mixture's flux, walls at rest, as the WGSL loop sets them.
                    let u = u_i[q];
                    let flux = pi.rho * vol[l] * (s * dot([u[0] - vx[l], u[1] - vy[l]], r));
                    // psi = (rho_j - rho_i) + hydrostatic_slope (g . r), times s^5 = (rho_i +
                    // rho_j)^5 so that its division joins the one by r^2 + eps.
                    let s5 = pow5(pi.rho + rho[l]);
                    let psi_s5 = (rho[l] - pi.rho) * s5 + hydro_coef[q] * dot(g, r);
                    let diffusion =
                        delta_coef[q] * psi_s5 * (-(r2 * s)) / (s5 * (r2 + eps)) * vol[l];
                    flux_sum[q][l] += if pair { flux } else { 0.0 };
                    let diffuse = pair & own & delta_on[q] & (pore[l] == 0.0);
                    diffusion_sum[q][l] += if diffuse { diffusion } else { 0.0 };
                }
            }
        },
    );
    let mut out = [0.0f32; GROUP];
    for q in 0..N {
        out[q] = lane_sum(flux_sum[q]) / n_i[q] + lane_sum(diffusion_sum[q]);
    }
    out
}

/// The mixture's volume flux at particle `j` moving at `v`, n v + (1 - n) v_s (`density.wgsl:
/// mixture_flux`): `v` itself outside the soil, for soil and walls, and in scenes without drag.
#[inline(always)]
pub fn mixture_flux(v: [f32; 2], pore: &[Pore], j: usize, params: &Params) -> [f32; 2] {
    if params.drag > 0.0 {
        let q = pore[j];
        let s = 1.0 - q.porosity;
        [
            q.porosity * v[0] + s * q.skeleton_vel[0],
            q.porosity * v[1] + s * q.skeleton_vel[1],
        ]
    } else {
        v
    }
}

fn filter_due(params: &Params, control: &Control) -> bool {
    params.filter_interval > 0
        && control.step.is_multiple_of(params.filter_interval)
        && !control.done()
}

/// The paper's Eq. (5), rho_i = sum m_j W / sum (m_j / rho_j) W over the particle's own material
/// (its tag),
/// with each rho_j first carried to r_i along the hydrostatic gradient (rho0 / c0^2) g, so the
/// one-sided sums next to walls and the surface keep a fluid at rest at rest. Into `rho_scratch`.
pub fn normalize_density(s: &mut State) {
    let b = &mut s.buf;
    if !filter_due(&b.params, &b.control) {
        return;
    }
    let (params, particles, pore) = (&b.params, &b.particles, &b.pore);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let Support { h, support2, .. } = Support::of(params);
    let span = b.dispatch.range();
    let start = span.start;
    b.rho_scratch[span]
        .par_iter_mut()
        .enumerate()
        .for_each(|(k, out)| {
            let pi = particles[start + k];
            if !is_moving(pi.phase()) {
                return;
            }
            let mat = &params.materials[pi.material() as usize];
            let mut num = 0.0f32;
            let mut den = 0.0f32;
            for_neighbours_of(
                &pi,
                particles,
                params,
                cell_start,
                cell_count,
                sorted,
                |j| {
                    let pj = particles[j];
                    if pj.tag != pi.tag {
                        return;
                    }
                    let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                    let r2 = r[0] * r[0] + r[1] * r[1];
                    if r2 >= support2 {
                        return;
                    }
                    let vol_w = layer_volume(&pj, kernel::porosity(pore, j, params))
                        * kernel_w(r2.sqrt(), h, params.kernel_norm, params.kernel);
                    let slope = hydrostatic_slope(pi.rho, pj.rho, mat);
                    num += (pj.rho + slope * dot(params.gravity, r)) * vol_w;
                    den += vol_w;
                },
            );
            *out = num / den;
        });
}

/// Writes the normalised density back and updates the pressure from the equation of state.
pub fn commit_density(s: &mut State) {
    let b = &mut s.buf;
    if !filter_due(&b.params, &b.control) {
        return;
    }
    let params = &b.params;
    let span = b.dispatch.range();
    b.particles[span.clone()]
        .par_iter_mut()
        .zip(b.rho_scratch[span].par_iter())
        .for_each(|(p, &rho)| {
            if !is_moving(p.phase()) {
                return;
            }
            p.rho = rho;
            // Soil's pressure is its mean stress, not a function of density.
            if p.phase() != SOIL {
                p.p = eos_pressure(
                    rho,
                    &params.materials[p.material() as usize],
                    params.background_pressure,
                );
            }
        });
}
