//! CPU twin of `shaders/surface.wgsl`: the colour gradient of each fluid particle and the
//! continuum surface force of the water-air interface (Adami et al. 2010).

use super::{State, simd};
use crate::kernel::{Support, dot, for_neighbours_of, kernel_grad, layer_volume, porosity};
use crate::state::{is_fluid, phase_of};

/// A colour gradient below `NORMAL_MIN / h` gives no normal (the WGSL `NORMAL_MIN`).
pub const NORMAL_MIN: f32 = 0.1;
/// det M / tr(M)^2 below which the moment matrix counts as singular (the WGSL `DET_MIN`).
pub const DET_MIN: f32 = 0.01;

fn other_fluid(a: u32, b: u32) -> bool {
    let (a, b) = (phase_of(a), phase_of(b));
    a != b && is_fluid(a) && is_fluid(b)
}

/// grad c_i = sum_j (V_i^2 + V_j^2) / V_i grad W_ij over the other fluid's neighbours of every
/// fluid particle.
pub fn colour_gradient(s: &mut State) {
    let b = &mut s.buf;
    if b.control.done() {
        return;
    }
    let (params, src, pore) = (&b.params, &b.particles, &b.pore);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let sup = Support::of(params);
    let span = b.dispatch.range();
    let grads = simd::par_map(
        span.clone(),
        #[inline(always)]
        |i| {
            let pi = src[i];
            if !is_fluid(pi.phase()) {
                return None;
            }
            let vol_i = layer_volume(&pi, porosity(pore, i, params));
            let mut grad = [0.0f32; 2];
            for_neighbours_of(&pi, src, params, cell_start, cell_count, sorted, |j| {
                let pj = src[j];
                if !other_fluid(pi.tag, pj.tag) {
                    return;
                }
                let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                let r2 = dot(r, r);
                if r2 >= sup.support2 || r2 == 0.0 {
                    return;
                }
                let rr = r2.sqrt();
                let s = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
                let vol_j = layer_volume(&pj, porosity(pore, j, params));
                let f = (vol_i * vol_i + vol_j * vol_j) * s;
                grad = [grad[0] + f * r[0], grad[1] + f * r[1]];
            });
            Some([grad[0] / vol_i, grad[1] / vol_i])
        },
    );
    for (out, g) in b.colour_grad[span].iter_mut().zip(grads) {
        if let Some(g) = g {
            *out = g;
        }
    }
}

/// Adds the surface force's acceleration -sigma (div n) grad c_i / (rho_i + rho_other) to
/// every fluid particle with a normal, div n = -tr(M^-1 G) from the moment-corrected gradient
/// of the normals.
pub fn surface_tension(s: &mut State) {
    let b = &mut s.buf;
    if b.control.done() {
        return;
    }
    let (params, src, colour, pore) = (&b.params, &b.particles, &b.colour_grad, &b.pore);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let sup = Support::of(params);
    let min_len = NORMAL_MIN * sup.inv_h;
    let span = b.dispatch.range();
    let accs = simd::par_map(
        span.clone(),
        #[inline(always)]
        |i| {
            let pi = src[i];
            if !is_fluid(pi.phase()) {
                return None;
            }
            let gi = colour[i];
            let len_i = dot(gi, gi).sqrt();
            if len_i < min_len {
                return None;
            }
            let ni = [gi[0] / len_i, gi[1] / len_i];
            // M = sum_j V_j s r r^T (xx, xy, yy), G = sum_j V_j s r (n_j - n_i)^T (xx, xy, yx, yy).
            let (mut m, mut g) = ([0.0f32; 3], [0.0f32; 4]);
            for_neighbours_of(&pi, src, params, cell_start, cell_count, sorted, |j| {
                let pj = src[j];
                if j == i || !is_fluid(pj.phase()) {
                    return;
                }
                let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                let r2 = dot(r, r);
                if r2 >= sup.support2 || r2 == 0.0 {
                    return;
                }
                let gj = colour[j];
                let len_j = dot(gj, gj).sqrt();
                if len_j < min_len {
                    return;
                }
                let mut nj = [gj[0] / len_j, gj[1] / len_j];
                if pj.phase() != pi.phase() {
                    nj = [-nj[0], -nj[1]];
                }
                let rr = r2.sqrt();
                let s = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
                let w = layer_volume(&pj, porosity(pore, j, params)) * s;
                let dn = [nj[0] - ni[0], nj[1] - ni[1]];
                let mr = [r[0] * r[0], r[0] * r[1], r[1] * r[1]];
                let gr = [r[0] * dn[0], r[0] * dn[1], r[1] * dn[0], r[1] * dn[1]];
                for k in 0..3 {
                    m[k] += w * mr[k];
                }
                for k in 0..4 {
                    g[k] += w * gr[k];
                }
            });
            let tr = m[0] + m[2];
            if tr >= 0.0 {
                return None;
            }
            let det = m[0] * m[2] - m[1] * m[1];
            let div_n = if det > DET_MIN * tr * tr {
                -(m[2] * g[0] - m[1] * (g[1] + g[2]) + m[0] * g[3]) / det
            } else {
                2.0 * (g[0] + g[3]) / tr
            };
            let other = params.materials[pi.material() as usize].other_rho0;
            let f = -params.surface_tension * div_n / (pi.rho + other);
            Some([f * gi[0], f * gi[1]])
        },
    );
    for (rate, acc) in b.rates[span].iter_mut().zip(accs) {
        if let Some(a) = acc {
            rate.acc = [rate.acc[0] + a[0], rate.acc[1] + a[1]];
        }
    }
}
