//! CPU twin of `shaders/drag.wgsl`: the pairwise implicit soil-water drag of Eq. (7).

use rayon::prelude::*;

use super::{State, simd};
use crate::kernel::{Support, for_neighbours, volume_weight};
use crate::state::{SOIL, WATER};

/// The partner phase of a drag pair: water for soil, soil for water.
fn partner(phase: u32) -> Option<u32> {
    match phase {
        SOIL => Some(WATER),
        WATER => Some(SOIL),
        _ => None,
    }
}

/// 1 / max(M_i, M_j): a pair's share of the drag, corrected where walls cut both layers.
fn pair_scale(own: &[f32], i: usize, j: usize) -> f32 {
    1.0 / own[i].max(own[j])
}

/// M_i = sum_j V_j W_ij over each soil and water particle's own layer (itself included).
pub fn own_volume_sum(s: &mut State) {
    let b = &mut s.buf;
    if b.control.dt == 0.0 {
        return;
    }
    let (params, src) = (&b.params, &b.particles);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let sup = Support::of(params);
    let span = b.dispatch.range();
    let sums = simd::par_map(span.clone(), |i| {
        let pi = src[i];
        partner(pi.phase).map(|_| {
            let mut own = 0.0f32;
            for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
                if src[j].phase == pi.phase {
                    own += volume_weight(pi.pos, &src[j], &sup, params);
                }
            });
            own
        })
    });
    for (out, sum) in b.own_volume[span].iter_mut().zip(sums) {
        if let Some(sum) = sum {
            *out = sum;
        }
    }
}

/// beta_i = C sum_j V_j W_ij / max(M_i, M_j) / rho_i over each soil and water particle's
/// partners.
pub fn drag_coefficient(s: &mut State) {
    let b = &mut s.buf;
    if b.control.dt == 0.0 {
        return;
    }
    let (params, src, own) = (&b.params, &b.particles, &b.own_volume);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let sup = Support::of(params);
    let c = params.materials[SOIL as usize].drag;
    let span = b.dispatch.range();
    let rates = simd::par_map(span.clone(), |i| {
        let pi = src[i];
        let Some(other) = partner(pi.phase) else {
            return 0.0;
        };
        let mut partners = 0.0f32;
        for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
            if src[j].phase == other {
                partners += volume_weight(pi.pos, &src[j], &sup, params) * pair_scale(own, i, j);
            }
        });
        c * partners / pi.rho
    });
    b.drag_rate[span].copy_from_slice(&rates);
}

/// dv_i = dt C / rho_i sum_j V_j W_ij / max(M_i, M_j) (v_j - v_i) / (1 + dt (beta_i + beta_j)).
pub fn drag(s: &mut State) {
    let b = &mut s.buf;
    let dt = b.control.dt;
    if dt == 0.0 {
        return;
    }
    let (params, src, rate, own) = (&b.params, &b.particles, &b.drag_rate, &b.own_volume);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let sup = Support::of(params);
    let c = params.materials[SOIL as usize].drag;
    let span = b.dispatch.range();
    let sums = simd::par_map(span.clone(), |i| {
        let pi = src[i];
        let mut sum = [0.0f32; 2];
        let Some(other) = partner(pi.phase) else {
            return (sum, pi.rho);
        };
        for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
            let pj = src[j];
            if pj.phase != other {
                return;
            }
            let f = volume_weight(pi.pos, &pj, &sup, params) * pair_scale(own, i, j)
                / (1.0 + dt * (rate[i] + rate[j]));
            sum[0] += f * (pj.vel[0] - pi.vel[0]);
            sum[1] += f * (pj.vel[1] - pi.vel[1]);
        });
        (sum, pi.rho)
    });
    for (dv, (sum, rho)) in b.drag_dv[span].iter_mut().zip(sums) {
        let scale = dt * c / rho;
        *dv = [sum[0] * scale, sum[1] * scale];
    }
}

/// v += dv for every soil and water particle.
pub fn commit_drag(s: &mut State) {
    let b = &mut s.buf;
    if b.control.dt == 0.0 {
        return;
    }
    let span = b.dispatch.range();
    b.particles[span.clone()]
        .par_iter_mut()
        .zip(b.drag_dv[span].par_iter())
        .for_each(|(p, dv)| {
            if partner(p.phase).is_some() {
                p.vel[0] += dv[0];
                p.vel[1] += dv[1];
            }
        });
}
