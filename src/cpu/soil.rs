//! CPU twin of `shaders/soil.wgsl`: velocity gradient, Jaumann-rate elastic trial,
//! Drucker-Prager return mapping and artificial stress of every soil particle (Bui et al. 2008).

use super::{State, simd};
use crate::kernel::{Support, dot, for_neighbours_of, kernel_grad};
use crate::physics::soil::{artificial_stress, corrected_gradient, elastic_trial, return_mapping};
use crate::state::{SOIL, Soil, is_moving, is_wall};

/// Stress update over the step's dt of the soil particles.
pub fn soil_stress(s: &mut State) {
    let buf = &mut s.buf;
    let dt = buf.control.dt;
    if dt == 0.0 {
        return;
    }
    let (params, particles, read) = (&buf.params, &buf.particles, &buf.soil);
    let (cell_start, cell_count, sorted) = (&buf.cell_start, &buf.cell_count, &buf.sorted);
    let Support {
        support2,
        inv_h,
        norm_h,
        ..
    } = Support::of(params);
    let grains = buf.dispatch.range();
    let updates: Vec<Option<Soil>> = simd::par_map(
        grains.clone(),
        #[inline(always)]
        |i| {
            let pi = particles[i];
            if !is_moving(pi.phase()) {
                return None;
            }
            // Its own material's model; the velocity gradient over every soil material (a
            // bonded interface).
            let m = params.materials[pi.material() as usize];
            let mut l = [0.0f32; 4];
            let mut b = [0.0f32; 4];
            for_neighbours_of(
                &pi,
                particles,
                params,
                cell_start,
                cell_count,
                sorted,
                |j| {
                    if j == i {
                        return;
                    }
                    let pj = particles[j];
                    let vj = if is_wall(pj.phase()) {
                        read[j].wall_vel
                    } else if pj.phase() == SOIL {
                        pj.vel
                    } else {
                        return;
                    };
                    let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                    let r2 = dot(r, r);
                    if r2 >= support2 || r2 == 0.0 {
                        return;
                    }
                    let rr = r2.sqrt();
                    let s = kernel_grad(rr, 1.0 / rr, inv_h, norm_h, params.kernel);
                    let grad = [r[0] * s, r[1] * s];
                    let vol = pj.mass / pj.rho;
                    let dv = [(vj[0] - pi.vel[0]) * vol, (vj[1] - pi.vel[1]) * vol];
                    l[0] += dv[0] * grad[0];
                    l[1] += dv[0] * grad[1];
                    l[2] += dv[1] * grad[0];
                    l[3] += dv[1] * grad[1];
                    let dr = [-r[0] * vol, -r[1] * vol];
                    b[0] += dr[0] * grad[0];
                    b[1] += dr[0] * grad[1];
                    b[2] += dr[1] * grad[0];
                    b[3] += dr[1] * grad[1];
                },
            );
            let l = corrected_gradient(l, b);
            let mut rec = read[i];
            let ret = return_mapping(elastic_trial(rec.stress, l, dt, &m), &m);
            rec.stress = ret.stress;
            rec.plastic_strain += ret.dlambda / 3f32.sqrt();
            rec.art = artificial_stress(ret.stress, pi.rho, m.art_stress);
            let shear = [l[0] - l[3], l[1] + l[2]];
            rec.shear_rate = dot(shear, shear).sqrt();
            Some(rec)
        },
    );
    for (rec, update) in buf.soil[grains].iter_mut().zip(updates) {
        if let Some(update) = update {
            *rec = update;
        }
    }
}
