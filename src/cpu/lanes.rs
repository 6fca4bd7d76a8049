//! Cell-ordered structure-of-arrays view of the particles, and the lane-wise neighbour loop the
//! CPU twins of the fluid passes (`momentum`, `continuity`) and the drag passes use.
//!
//! The WGSL loops read each candidate as `particles[sorted[k]]`, one at a time. The twins visit
//! the same candidates (the same rows, cells and order) but read them from cell-ordered arrays,
//! one per field, in chunks of [`LANES`] consecutive slots: every lane is computed branch-free
//! and those outside the row, the support or the material are masked to zero. Lane `l` sums the
//! candidates `k0 + l` of every chunk and the lanes are added at the end, so a sum differs from
//! the GPU's sequential one by rounding only; each pair's terms are bit-identical. LLVM turns
//! the lane loops into SIMD where the target has 256-bit vectors (`.cargo/config.toml` builds
//! for the host CPU). Two particles of one cell share their neighbour block ([`by_cell`]): each
//! chunk is loaded once for both, and their independent sums let the core overlap the
//! divisions, which bound a single particle's loop by their latency.

use rayon::prelude::*;

use super::{State, simd};
use crate::kernel::for_neighbour_rows;
use std::ops::Range;

use crate::kernel::{self, eos_density};
use crate::state::{
    FACE_MASK, FACE_SHIFT, KERNEL_WENDLAND_C2, Params, Particle, Pore, Rate, SOIL, is_moving,
    is_wall,
};

/// Width of a lane chunk.
pub const LANES: usize = 8;

/// One value per lane.
pub type Lanes = [f32; LANES];

/// Particle fields in cell order (slot k holds particle `sorted[k]`), padded by [`LANES`]
/// slots so a chunk starting at any slot is in bounds. Each pass that reads it first gathers the
/// fields it needs from the particles as they are then.
#[derive(Clone, Default)]
pub struct CellView {
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    pub vx: Vec<f32>,
    pub vy: Vec<f32>,
    pub rho: Vec<f32>,
    /// p / rho^2, bit-identical to the per-pair quotient of the WGSL loop.
    pub p_over_rho2: Vec<f32>,
    /// The volume m / (n rho) (`kernel::layer_volume`), likewise.
    pub vol: Vec<f32>,
    /// Momentum: the mass water meets, m / n (its fluid per volume of fluid), rho V for a wall
    /// (the fluid at the wall's pressure).
    pub mass: Vec<f32>,
    /// Walls: their unit normal into the fluid (`wall_state`); zero for the rest.
    pub nx: Vec<f32>,
    pub ny: Vec<f32>,
    /// Continuity: 1 for pore water (a drag rate this step, `drag_coefficient`), else 0.
    pub pore: Vec<f32>,
    /// Drag: each particle's 1 / M, M its own-layer sum (`own_volume_sum`; 1 / max(M_i, M_j)
    /// is min(1 / M_i, 1 / M_j) to the bit, rounding being monotone), and its drag rate beta.
    pub inv_own: Vec<f32>,
    pub beta: Vec<f32>,
    /// Drag: each particle's resistivity (`drag::resistivity`).
    pub resistivity: Vec<f32>,
    /// Drag: each particle's porosity (`Pore`; 1 for soil and walls), and a soil particle's
    /// solid fraction solid rho / rho0 (0 for the rest).
    pub porosity: Vec<f32>,
    pub solid: Vec<f32>,
    /// Momentum in a scene with air: pressure; a wall's density in air at its pressure (the
    /// density an air particle meets it with), p / rho^2 and rho V at it; the others' own.
    pub p: Vec<f32>,
    pub rho_air: Vec<f32>,
    pub p_over_rho2_air: Vec<f32>,
    pub mass_air: Vec<f32>,
    /// Tags: phase and material (`state::tag_of`).
    pub tag: Vec<u32>,
}

/// The fields of a [`CellView`] a pass reads: each pass gathers only what it needs.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Fields {
    /// Momentum: positions, velocities, density, p / rho^2, mass, volume, wall normals and
    /// tag; with `air` (a scene with air: the id of an air material, whose equation of state
    /// every air material shares), pressure and what air meets at a wall too.
    Momentum { air: Option<u32> },
    /// Continuity: positions, the mixture's flux n v + (1 - n) v_s in place of the velocities
    /// (zero for walls), density, volume, pore flag and tag.
    Continuity,
    /// The drag passes: positions, velocities, volume, own-layer sum, drag rate, resistivity,
    /// porosity, solid fraction and tag.
    Drag,
}

/// The view's fields over one range of slots.
struct FieldsMut<'a> {
    f32s: [&'a mut [f32]; 20],
    tag: &'a mut [u32],
}

impl<'a> FieldsMut<'a> {
    fn split_at(self, mid: usize) -> (FieldsMut<'a>, FieldsMut<'a>) {
        let mut lo: [&'a mut [f32]; 20] = Default::default();
        let mut hi: [&'a mut [f32]; 20] = Default::default();
        for (k, v) in self.f32s.into_iter().enumerate() {
            (lo[k], hi[k]) = v.split_at_mut(mid);
        }
        let (tlo, thi) = self.tag.split_at_mut(mid);
        let lo = FieldsMut { f32s: lo, tag: tlo };
        (lo, FieldsMut { f32s: hi, tag: thi })
    }
}

/// Slots per task of the parallel gather.
const GATHER_GRAIN: usize = 4096;

/// What the view is gathered from.
#[derive(Clone, Copy)]
pub struct Sources<'a> {
    pub params: &'a Params,
    pub particles: &'a [Particle],
    /// Walls' normals (`wall_state`).
    pub rates: &'a [Rate],
    /// Drag rates: one per particle in scenes with drag, else none.
    pub drag_rate: &'a [f32],
    /// The pore records with the own-layer sums (one in a scene without drag).
    pub pore: &'a [Pore],
}

/// Writes `particles[sorted[k]]` (and, for momentum, a wall's normal from `rates`) into slot k
/// of `out`, the range split across threads.
fn gather_range(out: FieldsMut, src: Sources, sorted: &[u32], fields: Fields) {
    if sorted.len() > GATHER_GRAIN {
        let mid = sorted.len() / 2;
        let (lo, hi) = out.split_at(mid);
        rayon::join(
            || gather_range(lo, src, &sorted[..mid], fields),
            || gather_range(hi, src, &sorted[mid..], fields),
        );
        return;
    }
    let Sources {
        params,
        particles,
        rates,
        drag_rate,
        pore,
    } = src;
    let coupled = drag_rate.len() == particles.len();
    let [
        x,
        y,
        vx,
        vy,
        rho,
        p_over_rho2,
        vol,
        mass,
        nx,
        ny,
        pore_flag,
        pressure,
        rho_air,
        p_over_rho2_air,
        mass_air,
        inv_own,
        beta,
        resistivity,
        porosity,
        solid,
    ] = out.f32s;
    for (k, &j) in sorted.iter().enumerate() {
        let p = particles[j as usize];
        (x[k], y[k], vx[k], vy[k], rho[k]) = (p.pos[0], p.pos[1], p.vel[0], p.vel[1], p.rho);
        out.tag[k] = p.tag;
        let n = kernel::porosity(pore, j as usize, params);
        match fields {
            Fields::Momentum { air } => {
                p_over_rho2[k] = p.p / (p.rho * p.rho);
                vol[k] = kernel::layer_volume(&p, n);
                let wall = is_wall(p.phase());
                // The WGSL loop's rho_j (m_j / rho_j) for a wall, as water meets it.
                mass[k] = if wall { p.rho * vol[k] } else { p.mass / n };
                let normal = if wall {
                    rates[j as usize].acc
                } else {
                    [0.0; 2]
                };
                (nx[k], ny[k]) = (normal[0], normal[1]);
                if let Some(air) = air {
                    pressure[k] = p.p;
                    (rho_air[k], mass_air[k]) = if wall {
                        let air = &params.materials[air as usize];
                        let rho = eos_density(p.p, air, params.background_pressure);
                        (rho, rho * vol[k])
                    } else {
                        (p.rho, p.mass / n)
                    };
                    p_over_rho2_air[k] = p.p / (rho_air[k] * rho_air[k]);
                }
            }
            Fields::Continuity => {
                vol[k] = kernel::layer_volume(&p, n);
                pore_flag[k] = if coupled && drag_rate[j as usize] > 0.0 {
                    1.0
                } else {
                    0.0
                };
                // Walls are at rest in the continuity equation.
                [vx[k], vy[k]] = if is_wall(p.phase()) {
                    [0.0; 2]
                } else {
                    super::density::mixture_flux(p.vel, pore, j as usize, params)
                };
            }
            Fields::Drag => {
                vol[k] = kernel::layer_volume(&p, n);
                let own = pore.get(j as usize).map_or(0.0, |q| q.own_volume);
                let beta_j = drag_rate.get(j as usize).copied().unwrap_or(0.0);
                (inv_own[k], beta[k]) = (1.0 / own, beta_j);
                resistivity[k] = super::drag::resistivity(&p, params);
                porosity[k] = n;
                let m = &params.materials[p.material() as usize];
                solid[k] = if p.phase() == SOIL {
                    m.solid * p.rho / m.rho0
                } else {
                    0.0
                };
            }
        }
    }
}

impl CellView {
    /// Fills `fields` from `src` in the order of `sorted` (the others keep stale values).
    pub fn gather(&mut self, src: Sources, sorted: &[u32], fields: Fields) {
        let n = sorted.len();
        let len = n + LANES;
        if self.tag.len() != len {
            // Padding: massless particles of unit density, masked by the row bound anyway.
            self.tag.resize(len, u32::MAX);
            for v in [
                &mut self.x,
                &mut self.y,
                &mut self.vx,
                &mut self.vy,
                &mut self.rho,
                &mut self.p_over_rho2,
                &mut self.vol,
                &mut self.mass,
                &mut self.nx,
                &mut self.ny,
                &mut self.pore,
                &mut self.p,
                &mut self.rho_air,
                &mut self.p_over_rho2_air,
                &mut self.mass_air,
                &mut self.inv_own,
                &mut self.beta,
                &mut self.resistivity,
                &mut self.porosity,
                &mut self.solid,
            ] {
                v.resize(len, 0.0);
            }
            self.rho[n..].fill(1.0);
        }
        let out = FieldsMut {
            f32s: [
                &mut self.x[..n],
                &mut self.y[..n],
                &mut self.vx[..n],
                &mut self.vy[..n],
                &mut self.rho[..n],
                &mut self.p_over_rho2[..n],
                &mut self.vol[..n],
                &mut self.mass[..n],
                &mut self.nx[..n],
                &mut self.ny[..n],
                &mut self.pore[..n],
                &mut self.p[..n],
                &mut self.rho_air[..n],
                &mut self.p_over_rho2_air[..n],
                &mut self.mass_air[..n],
                &mut self.inv_own[..n],
                &mut self.beta[..n],
                &mut self.resistivity[..n],
                &mut self.porosity[..n],
                &mut self.solid[..n],
            ],
            tag: &mut self.tag[..n],
        };
        gather_range(out, src, sorted, fields);
    }
}

/// The [`LANES`] values of `v` from slot `k0`.
#[inline(always)]
pub fn lanes<T: Copy + Default>(v: &[T], k0: usize) -> [T; LANES] {
    let mut out = [T::default(); LANES];
    out.copy_from_slice(&v[k0..k0 + LANES]);
    out
}

/// A lane loop's thin-wall mode (its `WALLS` parameter): the scene has none; its particles are
/// all far from them (`kernel::near_thin_wall`: they only must not see the faces' particles);
/// or one is near one (every pair tested).
pub const NO_WALLS: u8 = 0;
pub const FAR_WALLS: u8 = 1;
pub const NEAR_WALLS: u8 = 2;

/// Which lanes of the chunk at `k0` a particle at `pos` with tag `tag` sees across the thin
/// walls in mode `WALLS` (`kernel::sees_from`): every lane without them, all but the faces'
/// particles far from them, the pairs `kernel::sees` keeps near one.
#[inline(always)]
pub fn seen<const WALLS: u8>(
    params: &Params,
    view: &CellView,
    k0: usize,
    pos: [f32; 2],
    tag: u32,
) -> [bool; LANES] {
    match WALLS {
        NO_WALLS => [true; LANES],
        FAR_WALLS => lanes(&view.tag, k0).map(|t| (t >> FACE_SHIFT) & FACE_MASK == 0),
        _ => {
            // Only the lanes in the support: the rest are masked by the pass.
            let (x, y, t) = (lanes(&view.x, k0), lanes(&view.y, k0), lanes(&view.tag, k0));
            let support2 = 4.0 * params.h * params.h;
            let walls = kernel::thin_walls(params);
            std::array::from_fn(|l| {
                let r = [pos[0] - x[l], pos[1] - y[l]];
                r[0] * r[0] + r[1] * r[1] >= support2
                    || kernel::sees(walls, pos, tag, [x[l], y[l]], t[l])
            })
        }
    }
}

/// Visits the cell block around the cell with coordinates `c` as `kernel::for_neighbours`
/// does, but in chunks: `f(k0, end)` for each chunk of [`LANES`] slots starting at `k0` in a
/// row whose slots end at `end` (lanes at `end` and beyond belong to the next row and must be
/// masked).
#[inline(always)]
pub fn for_cell_chunks(
    c: [i32; 2],
    params: &Params,
    cell_start: &[u32],
    cell_count: &[u32],
    mut f: impl FnMut(usize, usize),
) {
    for_neighbour_rows(
        c,
        params,
        cell_start,
        cell_count,
        #[inline(always)]
        |start, end| {
            let mut k0 = start;
            while k0 < end {
                f(k0, end);
                k0 += LANES;
            }
        },
    );
}

/// Most particles of one cell whose sums share the chunk loads of [`by_cell`].
pub const GROUP: usize = 2;

/// Slots per parallel task of [`by_cell`].
const BLOCK: usize = 256;

/// Runs `group(cell, ids, out)` over the particles in cell order, in parallel: `ids` are up to
/// [`GROUP`] consecutive cell-ordered particles of the cell with coordinates `cell` (they share
/// its neighbour block, so one chunk load serves them all), `out` their results, `None` on
/// entry (a group leaves the particles it skips so). Then hands each `Some` result to
/// `write(i, value)`. A particle's sums do not depend on its group. `particle_cell` holds each
/// particle's cell id from this step's `count_cells` (the cell of its current position). Each
/// parallel block runs compiled for `simd::isa()`: pass `group` as an `#[inline(always)]`
/// closure so that it is compiled into the block.
pub fn by_cell<T: Send + Copy>(
    params: &Params,
    particle_cell: &[u32],
    sorted: &[u32],
    group: impl Fn([i32; 2], &[usize], &mut [Option<T>]) + Sync,
    mut write: impl FnMut(usize, T),
) {
    let nx = params.grid_dim[0];
    let isa = simd::isa();
    let mut results: Vec<Option<T>> = vec![None; sorted.len()];
    results
        .par_chunks_mut(BLOCK)
        .zip(sorted.par_chunks(BLOCK))
        .for_each(|(out, ids)| {
            // The whole block compiled for the CPU's instruction set, `group` inlined into it.
            simd::run(
                isa,
                #[inline(always)]
                || {
                    let mut k = 0;
                    while k < ids.len() {
                        let cell = particle_cell[ids[k] as usize];
                        let mut members = [ids[k] as usize; GROUP];
                        let mut m = 1;
                        while m < GROUP
                            && k + m < ids.len()
                            && particle_cell[ids[k + m] as usize] == cell
                        {
                            members[m] = ids[k + m] as usize;
                            m += 1;
                        }
                        let coords = [(cell % nx) as i32, (cell / nx) as i32];
                        group(coords, &members[..m], &mut out[k..k + m]);
                        k += m;
                    }
                },
            )
        });
    for (&i, result) in sorted.iter().zip(results) {
        if let Some(value) = result {
            write(i as usize, value);
        }
    }
}

/// What a lane loop reads: the parameters, the particles, their cell-ordered view and the
/// cell ranges.
#[derive(Clone, Copy)]
pub struct Inputs<'a> {
    pub params: &'a Params,
    pub particles: &'a [Particle],
    /// Drag rates: one per particle in scenes with drag, else none.
    pub drag_rate: &'a [f32],
    /// The pore records with the own-layer sums (one in a scene without drag).
    pub pore: &'a [Pore],
    pub view: &'a CellView,
    pub cell_count: &'a [u32],
    pub cell_start: &'a [u32],
}

/// A lane loop: the sums of the first `N` of the particles `ids`, which share the cell with
/// coordinates `cell`, under the cubic B-spline or (`WENDLAND`) Wendland C2, with the pairs
/// thin walls hide masked as the `WALLS` mode has it ([`seen`]: the test compiled only into the
/// groups near a thin wall). Implementations are `#[inline(always)]`, so that they compile into
/// each block of [`by_cell`].
pub trait LaneLoop: Sync {
    type Out: Copy + Send;
    fn sums<const N: usize, const WENDLAND: bool, const WALLS: u8>(
        &self,
        input: &Inputs,
        cell: [i32; 2],
        ids: [usize; GROUP],
    ) -> [Self::Out; GROUP];
}

/// A fluid pass in lanes: gathers the view's `fields`, runs `lane` over the pass's range and
/// hands each particle's rate record and sums to `write`.
pub fn lane_pass<L: LaneLoop>(
    s: &mut State,
    fields: Fields,
    lane: L,
    write: impl Fn(&mut Rate, L::Out),
) {
    for (i, sums) in lane_results(s, fields, lane) {
        write(&mut s.buf.rates[i], sums);
    }
}

/// Gathers the view's `fields`, runs `lane` over the pass's range and returns each particle's
/// index and sums, in cell order.
pub fn lane_results<L: LaneLoop>(s: &mut State, fields: Fields, lane: L) -> Vec<(usize, L::Out)> {
    let State { buf: b, view } = s;
    let src = Sources {
        params: &b.params,
        particles: &b.particles,
        rates: &b.rates,
        drag_rate: &b.drag_rate,
        pore: &b.pore,
    };
    view.gather(src, &b.sorted, fields);
    let input = Inputs {
        params: &b.params,
        particles: &b.particles,
        drag_rate: &b.drag_rate,
        pore: &b.pore,
        view,
        cell_count: &b.cell_count,
        cell_start: &b.cell_start,
    };
    let mut out = Vec::with_capacity(b.sorted.len());
    let write = |i: usize, sums| out.push((i, sums));
    run_lanes(
        &input,
        &b.particle_cell,
        &b.sorted,
        b.dispatch.range(),
        lane,
        write,
    );
    out
}

/// Runs `lane` over the particles of `span`, a cell's particles in groups of up to [`GROUP`],
/// and hands each particle's sums to `write(i, sums)`.
pub fn run_lanes<L: LaneLoop>(
    input: &Inputs,
    particle_cell: &[u32],
    sorted: &[u32],
    span: Range<usize>,
    lane: L,
    write: impl FnMut(usize, L::Out),
) {
    let params = input.params;
    let wendland = params.kernel == KERNEL_WENDLAND_C2;
    let thin = params.n_thin_walls > 0;
    let near = |i: usize| {
        let p = &input.particles[i];
        kernel::near_thin_wall(kernel::thin_walls(params), params.thin_reach, p.pos, p.tag)
    };
    by_cell(
        input.params,
        particle_cell,
        sorted,
        #[inline(always)]
        |cell: [i32; 2], ids: &[usize], out: &mut [Option<L::Out>]| {
            // The group's particles in the span (not removed), and their places in the group.
            let (mut kept, mut at, mut n) = ([0usize; GROUP], [0usize; GROUP], 0);
            for (m, &i) in ids.iter().enumerate() {
                if span.contains(&i) && is_moving(input.particles[i].phase()) {
                    (kept[n], at[n]) = (i, m);
                    n += 1;
                }
            }
            let walls = match thin {
                false => NO_WALLS,
                true if kept[..n].iter().any(|&i| near(i)) => NEAR_WALLS,
                true => FAR_WALLS,
            };
            let sums = match (n, wendland, walls) {
                (0, _, _) => return,
                (1, true, NO_WALLS) => lane.sums::<1, true, NO_WALLS>(input, cell, kept),
                (1, false, NO_WALLS) => lane.sums::<1, false, NO_WALLS>(input, cell, kept),
                (_, true, NO_WALLS) => lane.sums::<2, true, NO_WALLS>(input, cell, kept),
                (_, false, NO_WALLS) => lane.sums::<2, false, NO_WALLS>(input, cell, kept),
                (1, true, FAR_WALLS) => lane.sums::<1, true, FAR_WALLS>(input, cell, kept),
                (1, false, FAR_WALLS) => lane.sums::<1, false, FAR_WALLS>(input, cell, kept),
                (_, true, FAR_WALLS) => lane.sums::<2, true, FAR_WALLS>(input, cell, kept),
                (_, false, FAR_WALLS) => lane.sums::<2, false, FAR_WALLS>(input, cell, kept),
                (1, true, _) => lane.sums::<1, true, NEAR_WALLS>(input, cell, kept),
                (1, false, _) => lane.sums::<1, false, NEAR_WALLS>(input, cell, kept),
                (_, true, _) => lane.sums::<2, true, NEAR_WALLS>(input, cell, kept),
                (_, false, _) => lane.sums::<2, false, NEAR_WALLS>(input, cell, kept),
            };
            for q in 0..n {
                out[at[q]] = Some(sums[q]);
            }
        },
        write,
    );
}

/// Sum of the lanes, in lane order.
#[inline(always)]
pub fn lane_sum(v: Lanes) -> f32 {
    v.iter().fold(0.0, |s, &x| s + x)
}
