//! CPU twin of `shaders/drag.wgsl`: the pairwise implicit drag of Eq. (7) between the soil and
//! its pore fluids (water and air) and the pore state of the fluid layer, its neighbour loops
//! in lanes (`lanes.rs`).

use rayon::prelude::*;

use super::State;
use super::lanes::{
    CellView, Fields, GROUP, Inputs, LANES, LaneLoop, Lanes, for_cell_chunks, lane_results,
    lane_sum, lanes, seen,
};
use crate::kernel::{Support, dot, kernel_w_of, porosity};
use crate::state::{AIR, Params, Particle, Pore, SOIL, WATER, is_fluid, phase_of};

/// The phases a particle of `tag` exchanges drag with, as a mask of bits `1 << phase`: the
/// fluids (water and air) for soil, soil for a fluid, none (0) for walls and removed particles.
pub fn partners(tag: u32) -> u32 {
    match phase_of(tag) {
        SOIL => (1 << WATER) | (1 << AIR),
        WATER | AIR => 1 << SOIL,
        _ => 0,
    }
}

/// The solid fractions between which Kozeny-Carman is followed: a skeleton looser or denser
/// than these keeps its conductivity there (k0 times 1700 and 1 / 1460 for Toyoura sand).
const SOLID_MIN: f32 = 0.05;
const SOLID_MAX: f32 = 0.95;

/// A particle's resistivity R: its material's factor (`MaterialParams::resistivity`), and for a
/// soil whose material follows Kozeny-Carman k / k(n) = (s / s0)^2 (n0 / n)^3 times it, s = s0
/// rho / rho0 its solid fraction, n = 1 - s its porosity. A pair's drag is C times both
/// members'.
pub fn resistivity(p: &Particle, params: &Params) -> f32 {
    let m = &params.materials[p.material() as usize];
    let s0 = m.kozeny_solid;
    if s0 == 0.0 {
        return m.resistivity;
    }
    let s = (s0 * p.rho / m.rho0).clamp(SOLID_MIN, SOLID_MAX);
    let r = s / s0;
    let q = (1.0 - s0) / (1.0 - s);
    m.resistivity * (r * r * q * q * q)
}

/// V_j W_ij of the lanes of the chunk at `k0` (a row ending at `end`) for particle `pi`, the
/// lanes outside the row, the support or the phases of `mask` (bits `1 << phase`, every
/// material of them), and those `pi` does not see across the thin `walls`, zero: bit for bit
/// the scalar `volume_weight` of each pair.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn volume_weights<const WENDLAND: bool, const WALLS: u8>(
    view: &CellView,
    k0: usize,
    end: usize,
    pi: &Particle,
    params: &Params,
    mask: u32,
    sup: &Support,
    norm: f32,
) -> Lanes {
    let pos = pi.pos;
    let seen = seen::<WALLS>(params, view, k0, pos, pi.tag);
    let (x, y) = (lanes(&view.x, k0), lanes(&view.y, k0));
    let (vol, bit) = (
        lanes(&view.vol, k0),
        lanes(&view.tag, k0).map(|t| 1 << phase_of(t)),
    );
    let in_row = (end - k0) as u32;
    let mut out = [0.0f32; LANES];
    for l in 0..LANES {
        let r = [pos[0] - x[l], pos[1] - y[l]];
        let r2 = dot(r, r);
        let keep = ((l as u32) < in_row) & (r2 < sup.support2) & (bit[l] & mask != 0) & seen[l];
        let w = vol[l] * kernel_w_of::<WENDLAND>(r2.sqrt(), sup.h, norm);
        out[l] = if keep { w } else { 0.0 };
    }
    out
}

/// R_i R_j of the lanes of the chunk at `k0` for a particle of resistivity `res_i`; where
/// resistivities do not `vary` (one soil and one water, a constant conductivity) every R is 1
/// and so is the product, left unread.
#[inline(always)]
fn pair_resistivity(view: &CellView, k0: usize, res_i: f32, varies: bool) -> Lanes {
    if !varies {
        return [1.0; LANES];
    }
    lanes(&view.resistivity, k0).map(|r| res_i * r)
}

/// R_i R_j n_i n_j^2 of the lanes of the chunk at `k0` for a particle of resistivity `res_i`
/// and porosity `n_i`: the pair's resistivity times what its fluid's porosity makes of the drag
/// rate on i (`drag.wgsl: pair_porosity`).
#[inline(always)]
fn pair_factor(view: &CellView, k0: usize, res_i: f32, varies: bool, n_i: f32) -> Lanes {
    let res = pair_resistivity(view, k0, res_i, varies);
    let n_j = lanes(&view.porosity, k0);
    std::array::from_fn(|l| res[l] * (n_i * (n_j[l] * n_j[l])))
}

/// The drag passes' lane loops: one per pass, over the first `N` of a cell's group.
#[derive(Clone, Copy)]
enum DragLoop {
    /// M_i over i's own layer.
    Own,
    /// beta_i, from each particle's M (and resistivity, where they `vary`).
    Coefficient { varies: bool },
    /// dv_i, from each particle's M and beta (and resistivity, where they `vary`), at step `dt`.
    Exchange { dt: f32, varies: bool },
}

impl LaneLoop for DragLoop {
    type Out = [f32; 2];

    #[inline(always)]
    fn sums<const N: usize, const WENDLAND: bool, const WALLS: u8>(
        &self,
        input: &Inputs,
        cell: [i32; 2],
        ids: [usize; GROUP],
    ) -> [[f32; 2]; GROUP] {
        let Inputs {
            params,
            particles,
            drag_rate: beta,
            pore,
            view,
            cell_count,
            cell_start,
        } = *input;
        let sup = Support::of(params);
        let norm = params.kernel_norm;
        let mut acc = [[[0.0f32; LANES]; 2]; N];
        let mut pis = [Particle::default(); N];
        // The phases each sum runs over: i's own, or its partners' (none: an empty sum).
        let mut target = [0u32; N];
        let mut inv_own = [0.0f32; N];
        let mut res = [0.0f32; N];
        let mut n_i = [1.0f32; N];
        for q in 0..N {
            pis[q] = particles[ids[q]];
            n_i[q] = porosity(pore, ids[q], params);
            res[q] = resistivity(&pis[q], params);
            inv_own[q] = 1.0 / pore.get(ids[q]).map_or(0.0, |p| p.own_volume);
            let mask = partners(pis[q].tag);
            target[q] = match self {
                DragLoop::Own if mask != 0 => 1 << pis[q].phase(),
                _ => mask,
            };
        }
        for_cell_chunks(
            cell,
            params,
            cell_start,
            cell_count,
            #[inline(always)]
            |k0, end| {
                for q in 0..N {
                    // Neither soil nor a fluid: an empty sum (and M_i may be zero).
                    if target[q] == 0 {
                        continue;
                    }
                    let i = ids[q];
                    let pi = pis[q];
                    let w = volume_weights::<WENDLAND, WALLS>(
                        view, k0, end, &pi, params, target[q], &sup, norm,
                    );
                    let [sx, sy] = &mut acc[q];
                    match *self {
                        DragLoop::Own => {
                            for l in 0..LANES {
                                sx[l] += w[l];
                            }
                        }
                        DragLoop::Coefficient { varies } => {
                            let inv_own_j = lanes(&view.inv_own, k0);
                            let res_j = pair_factor(view, k0, res[q], varies, n_i[q]);
                            for l in 0..LANES {
                                sx[l] += w[l] * inv_own[q].min(inv_own_j[l]) * res_j[l];
                            }
                        }
                        DragLoop::Exchange { dt, varies } => {
                            let inv_own_j = lanes(&view.inv_own, k0);
                            let beta_j = lanes(&view.beta, k0);
                            let res_j = pair_factor(view, k0, res[q], varies, n_i[q]);
                            let (vx, vy) = (lanes(&view.vx, k0), lanes(&view.vy, k0));
                            for l in 0..LANES {
                                let vol_w = w[l] * inv_own[q].min(inv_own_j[l]) * res_j[l];
                                let f = vol_w / (1.0 + dt * (beta[i] + beta_j[l]));
                                sx[l] += f * (vx[l] - pi.vel[0]);
                                sy[l] += f * (vy[l] - pi.vel[1]);
                            }
                        }
                    }
                }
            },
        );
        let mut out = [[0.0f32; 2]; GROUP];
        for q in 0..N {
            out[q] = [lane_sum(acc[q][0]), lane_sum(acc[q][1])];
        }
        out
    }
}

/// Whether any particle's resistivity may differ from 1: a material's factor other than 1 or a
/// Kozeny-Carman conductivity.
fn resistivities_vary(params: &Params) -> bool {
    (params.materials.iter()).any(|m| m.resistivity != 1.0 || m.kozeny_solid > 0.0)
}

/// M_i = sum_j V_j W_ij over each soil and fluid particle's own layer, every material of its
/// phase (itself included).
pub fn own_volume_sum(s: &mut State) {
    if s.buf.control.dt == 0.0 {
        return;
    }
    for (i, [own, _]) in lane_results(s, Fields::Drag, DragLoop::Own) {
        if partners(s.buf.particles[i].tag) != 0 {
            s.buf.pore[i].own_volume = own;
        }
    }
}

/// beta_i = C R_i sum_j R_j n_i n_j^2 V_j W_ij / max(M_i, M_j) / rho_i (R the `resistivity`, n
/// the porosity) over each soil and fluid particle's partners.
pub fn drag_coefficient(s: &mut State) {
    if s.buf.control.dt == 0.0 {
        return;
    }
    let c = s.buf.params.drag;
    let varies = resistivities_vary(&s.buf.params);
    let rates = lane_results(s, Fields::Drag, DragLoop::Coefficient { varies });
    // Every particle of the range gets a rate: zero unless the lane loop gives one.
    let b = &mut s.buf;
    b.drag_rate[b.dispatch.range()].fill(0.0);
    for (i, [sum, _]) in rates {
        // A rigid skeleton is as if infinitely heavy: it takes no drag rate.
        if b.params.materials[b.particles[i].material() as usize].rigid == 0.0 {
            b.drag_rate[i] = c * sum / b.particles[i].rho;
        }
    }
}

/// dv_i = dt C / rho_i sum_j R_i R_j n_i n_j^2 V_j W_ij / max(M_i, M_j) (v_j - v_i) / (1 + dt
/// (beta_i + beta_j)).
pub fn drag(s: &mut State) {
    let dt = s.buf.control.dt;
    if dt == 0.0 {
        return;
    }
    let c = s.buf.params.drag;
    let varies = resistivities_vary(&s.buf.params);
    let sums = lane_results(s, Fields::Drag, DragLoop::Exchange { dt, varies });
    let b = &mut s.buf;
    b.drag_dv[b.dispatch.range()].fill([0.0; 2]);
    for (i, sum) in sums {
        let scale = dt * c / b.particles[i].rho;
        b.drag_dv[i] = [sum[0] * scale, sum[1] * scale];
    }
}

/// v += dv for every soil and fluid particle.
pub fn commit_drag(s: &mut State) {
    let b = &mut s.buf;
    if b.control.dt == 0.0 {
        return;
    }
    let span = b.dispatch.range();
    let materials = &b.params.materials;
    b.particles[span.clone()]
        .par_iter_mut()
        .zip(b.drag_dv[span].par_iter())
        .for_each(|(p, dv)| {
            if partners(p.tag) != 0 && materials[p.material() as usize].rigid == 0.0 {
                p.vel[0] += dv[0];
                p.vel[1] += dv[1];
            }
        });
}

/// The lane loop of `pore_state`: sum_j V_j W_ij, S = sum_j s_j V_j W_ij and F = sum_j s_j
/// V_j W_ij v_j over the soil around each fluid particle.
struct PoreLoop;

impl LaneLoop for PoreLoop {
    type Out = [f32; 4];

    #[inline(always)]
    fn sums<const N: usize, const WENDLAND: bool, const WALLS: u8>(
        &self,
        input: &Inputs,
        cell: [i32; 2],
        ids: [usize; GROUP],
    ) -> [[f32; 4]; GROUP] {
        let Inputs {
            params,
            particles,
            view,
            cell_count,
            cell_start,
            ..
        } = *input;
        let sup = Support::of(params);
        let norm = params.kernel_norm;
        let mut acc = [[[0.0f32; LANES]; 4]; N];
        let fluid: [bool; N] = std::array::from_fn(|q| is_fluid(particles[ids[q]].phase()));
        for_cell_chunks(
            cell,
            params,
            cell_start,
            cell_count,
            #[inline(always)]
            |k0, end| {
                let (solid, vx, vy) = (
                    lanes(&view.solid, k0),
                    lanes(&view.vx, k0),
                    lanes(&view.vy, k0),
                );
                for q in 0..N {
                    if !fluid[q] {
                        continue;
                    }
                    let pi = &particles[ids[q]];
                    let w = volume_weights::<WENDLAND, WALLS>(
                        view,
                        k0,
                        end,
                        pi,
                        params,
                        1 << SOIL,
                        &sup,
                        norm,
                    );
                    let [cover, solid_sum, fx, fy] = &mut acc[q];
                    for l in 0..LANES {
                        let ws = w[l] * solid[l];
                        cover[l] += w[l];
                        solid_sum[l] += ws;
                        fx[l] += ws * vx[l];
                        fy[l] += ws * vy[l];
                    }
                }
            },
        );
        let mut out = [[0.0f32; 4]; GROUP];
        for q in 0..N {
            out[q] = acc[q].map(lane_sum);
        }
        out
    }
}

/// Each fluid particle's porosity n = 1 - S / max(M_i, sum_j V_j W_ij) and the skeleton's
/// velocity F / S around it (`PoreLoop`), from the soil as it moves after the drag.
pub fn pore_state(s: &mut State) {
    if s.buf.control.dt == 0.0 {
        return;
    }
    let sums = lane_results(s, Fields::Drag, PoreLoop);
    let b = &mut s.buf;
    for (i, [cover, solid, fx, fy]) in sums {
        if is_fluid(b.particles[i].phase()) {
            let own = b.pore[i].own_volume;
            let skeleton_vel = if solid > 0.0 {
                [fx / solid, fy / solid]
            } else {
                [0.0; 2]
            };
            b.pore[i] = Pore {
                skeleton_vel,
                porosity: 1.0 - solid / own.max(cover),
                own_volume: own,
            };
        }
    }
}
