//! CPU twin of `shaders/heads.wgsl`: the water in each head zone held at the hydrostatic
//! pressure of its level (the air in an air zone at its pressure), with the mass that fills its
//! volume at that density.

use super::{State, simd};
use crate::kernel::{Support, dot, eos_density, for_neighbours_of, kernel_w, porosity};
use crate::state::{AIR, Head, is_fluid, is_wall};

/// The first head zone of `phase` that holds `pos`, if any.
pub fn zone_of(zones: &[Head], phase: u32, pos: [f32; 2]) -> Option<&Head> {
    (zones.iter())
        .find(|z| z.phase == phase && (0..2).all(|k| pos[k] >= z.min[k] && pos[k] <= z.max[k]))
}

/// p = rho_w |g| (level + rate elapsed - y), at least 0, for the water in a water zone, p =
/// level + rate elapsed + rho_a g . (x - min) for the air in an air zone (the first zone of its
/// phase that holds a particle); its density, and the mass rho_0 lattice_sum / sum_j W_ij (its
/// fluid and walls).
pub fn hold_heads(s: &mut State) {
    let b = &mut s.buf;
    if b.control.dt == 0.0 {
        return;
    }
    let (params, control, src, pore) = (&b.params, &b.control, &b.particles, &b.pore);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let zones = &b.heads[..params.n_heads as usize];
    let g = dot(params.gravity, params.gravity).sqrt();
    let sup = Support::of(params);
    let span = b.dispatch.range();
    let held = simd::par_map(span.clone(), |i| {
        let pi = src[i];
        let phase = pi.phase();
        if !is_fluid(phase) {
            return None;
        }
        let z = zone_of(zones, phase, pi.pos)?;
        let mat = &params.materials[pi.material() as usize];
        let mut sum_w = 0.0f32;
        for_neighbours_of(&pi, src, params, cell_start, cell_count, sorted, |j| {
            let pj = &src[j];
            let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
            let r2 = dot(r, r);
            if (pj.phase() == phase || is_wall(pj.phase())) && r2 < sup.support2 {
                sum_w += kernel_w(r2.sqrt(), sup.h, params.kernel_norm, params.kernel);
            }
        });
        let level = z.level + z.rate * control.elapsed;
        let pb = params.background_pressure;
        let pressure = if phase == AIR {
            let rise = [pi.pos[0] - z.min[0], pi.pos[1] - z.min[1]];
            level + mat.rho0 * dot(params.gravity, rise)
        } else {
            (mat.rho0 * g * (level - pi.pos[1])).max(0.0)
        } + pb;
        let rho = eos_density(pressure, mat, pb);
        // In a soil's pores its fluid fills n of that volume.
        let n = porosity(pore, i, params);
        Some((rho, pressure, n * mat.rho0 * z.lattice_sum / sum_w))
    });
    for (p, held) in b.particles[span].iter_mut().zip(held) {
        if let Some((rho, pressure, mass)) = held {
            (p.rho, p.p, p.mass) = (rho, pressure, mass);
        }
    }
}
