//! CPU twin of `shaders/heads.wgsl`: the water in each head zone held at the hydrostatic
//! pressure of its level, with the mass that fills its volume at that density.

use super::{State, simd};
use crate::kernel::{Support, dot, eos_density, for_neighbours, kernel_w};
use crate::state::{Head, WATER, is_wall};

/// The first head zone that holds `pos`, if any.
pub fn zone_of(zones: &[Head], pos: [f32; 2]) -> Option<&Head> {
    (zones.iter()).find(|z| (0..2).all(|k| pos[k] >= z.min[k] && pos[k] <= z.max[k]))
}

/// p = rho_w |g| (level + rate elapsed - y), at least 0, its density, and the mass
/// rho_w lattice_sum / sum_j W_ij (water and walls), for the water in each head zone (the
/// first zone that holds a particle).
pub fn hold_heads(s: &mut State) {
    let b = &mut s.buf;
    if b.control.dt == 0.0 {
        return;
    }
    let (params, control, src) = (&b.params, &b.control, &b.particles);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let zones = &b.heads[..params.n_heads as usize];
    let g = dot(params.gravity, params.gravity).sqrt();
    let sup = Support::of(params);
    let span = b.dispatch.range();
    let held = simd::par_map(span.clone(), |i| {
        let pi = src[i];
        if pi.phase() != WATER {
            return None;
        }
        let z = zone_of(zones, pi.pos)?;
        let mat = &params.materials[pi.material() as usize];
        let mut sum_w = 0.0f32;
        for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
            let pj = &src[j];
            let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
            let r2 = dot(r, r);
            if (pj.phase() == WATER || is_wall(pj.phase())) && r2 < sup.support2 {
                sum_w += kernel_w(r2.sqrt(), sup.h, params.kernel_norm, params.kernel);
            }
        });
        let level = z.level + z.rate * control.elapsed;
        let pb = params.background_pressure;
        let pressure = (mat.rho0 * g * (level - pi.pos[1])).max(0.0) + pb;
        let rho = eos_density(pressure, mat, pb);
        Some((rho, pressure, mat.rho0 * z.lattice_sum / sum_w))
    });
    for (p, held) in b.particles[span].iter_mut().zip(held) {
        if let Some((rho, pressure, mass)) = held {
            (p.rho, p.p, p.mass) = (rho, pressure, mass);
        }
    }
}
