//! CPU twin of `shaders/momentum.wgsl`: Eq. (6) with artificial viscosity; the scalar pressure
//! sum for water and air with the volume form between them (`momentum`, in lanes, `lanes.rs`),
//! the stress-tensor sum with artificial stress for soil (`soil_momentum`).

use super::lanes::{
    Fields, GROUP, Inputs, LANES, LaneLoop, for_cell_chunks, lane_pass, lane_sum, lanes, seen,
};
use super::{State, simd};
use crate::kernel::{
    Support, dot, for_neighbours_of, kernel_grad, kernel_grad_of, kernel_w, layer_volume, porosity,
};
use crate::state::{
    AIR, Params, Particle, Pore, SOIL, Soil, WATER, is_fluid, is_moving, is_wall, phase_of,
};

/// Exponent n of the artificial stress's f^n, f = W(r) / W(dx) (Bui et al. 2008).
pub const ART_EXPONENT: f32 = 2.55;

/// Stress-divergence acceleration of soil particle `i` (the WGSL `soil_acceleration`).
#[inline(always)]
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
    let mat = params.materials[pi.material() as usize];
    let Support {
        h,
        support2,
        eps,
        inv_h,
        norm_h,
    } = Support::of(params);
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
            let wall_j = is_wall(pj.phase());
            if !wall_j && pj.phase() != SOIL {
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
            // Two soils meet with the mean of their alpha c0, and their stresses as (sigma_i +
            // sigma_j) / (rho_i rho_j) (the WGSL loop says why).
            let rho2_j = rho_j * rho_j;
            let (coef, stress_term) = if !wall_j && pj.tag != pi.tag {
                let mj_params = &params.materials[pj.material() as usize];
                let rho_ij = pi.rho * rho_j;
                (
                    -(0.5 * (mat.alpha * mat.c0 + mj_params.alpha * mj_params.c0)) * h,
                    [0, 1, 2].map(|k| (si.stress[k] + sj.stress[k]) / rho_ij),
                )
            } else {
                (visc_coef, [0, 1, 2].map(|k| ti[k] + sj.stress[k] / rho2_j))
            };
            // Walls carry the mirrored soil velocity (free-slip: the normal part only).
            let vr = dot([pi.vel[0] - vj[0], pi.vel[1] - vj[1]], r).min(0.0);
            let visc = coef * vr / ((r2 + eps) * (0.5 * (pi.rho + rho_j)));
            let mut t = [
                stress_term[0] - visc,
                stress_term[1] - visc,
                stress_term[2] - 0.0,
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
        },
    );
    acc
}

/// Gravity and the material's mass-proportional damping (`body_force`).
fn body_force(params: &Params, pi: &Particle) -> [f32; 2] {
    let damping = params.materials[pi.material() as usize].damping;
    [
        params.gravity[0] - damping * pi.vel[0],
        params.gravity[1] - damping * pi.vel[1],
    ]
}

/// Below this det L / tr(L)^2 the moment matrix of `pore_pressure_force` is taken as singular.
const MOMENT_DET_MIN: f32 = 0.01;

/// A saturated soil's share of the pore fluid's pressure gradient per unit mass, -grad p / rho_g
/// (rho_g = rho0 / solid): its buoyancy times the water's cover and the gradient of the fluids'
/// excess over hydrostatic, corrected to be exact for a linear field, times the square of the
/// fluids' cover (the WGSL `pore_pressure_force`).
#[inline(always)]
fn pore_pressure_force(
    params: &Params,
    pi: &Particle,
    particles: &[Particle],
    pore: &[Pore],
    cell_count: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
) -> [f32; 2] {
    let sup = Support::of(params);
    let (mut fluid, mut water, mut own, mut sum_pw) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    let (mut sum_rw, mut sum_g, mut sum_pg) = ([0.0f32; 2], [0.0f32; 2], [0.0f32; 2]);
    // sum V grad W (x_j - x_i)^T: xx, xy, yx, yy.
    let mut moments = [0.0f32; 4];
    for_neighbours_of(pi, particles, params, cell_start, cell_count, sorted, |j| {
        let pj = &particles[j];
        if pj.phase() != SOIL && !is_fluid(pj.phase()) {
            return;
        }
        let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
        let r2 = dot(r, r);
        if r2 >= sup.support2 {
            return;
        }
        let rr = r2.sqrt();
        let vol = layer_volume(pj, porosity(pore, j, params));
        let vw = vol * kernel_w(rr, sup.h, params.kernel_norm, params.kernel);
        if pj.phase() == SOIL {
            own += vw;
            return;
        }
        fluid += vw;
        if pj.phase() == WATER {
            water += vw;
        }
        let p_e = pj.p + pj.rho * dot(params.gravity, r);
        sum_pw += vw * p_e;
        sum_rw = [sum_rw[0] - vw * r[0], sum_rw[1] - vw * r[1]];
        if r2 > 0.0 {
            let s = vol * kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let g = [s * r[0], s * r[1]];
            sum_g = [sum_g[0] + g[0], sum_g[1] + g[1]];
            sum_pg = [sum_pg[0] + p_e * g[0], sum_pg[1] + p_e * g[1]];
            let m = [g[0] * r[0], g[0] * r[1], g[1] * r[0], g[1] * r[1]];
            for k in 0..4 {
                moments[k] -= m[k];
            }
        }
    });
    if fluid == 0.0 {
        return [0.0; 2];
    }
    let pm = sum_pw / fluid;
    let xm = [sum_rw[0] / fluid, sum_rw[1] / fluid];
    let l = [
        moments[0] - sum_g[0] * xm[0],
        moments[1] - sum_g[0] * xm[1],
        moments[2] - sum_g[1] * xm[0],
        moments[3] - sum_g[1] * xm[1],
    ];
    let rhs = [sum_pg[0] - pm * sum_g[0], sum_pg[1] - pm * sum_g[1]];
    let det = l[0] * l[3] - l[1] * l[2];
    let tr = l[0] + l[3];
    let grad = if det > MOMENT_DET_MIN * tr * tr {
        [
            (l[3] * rhs[0] - l[1] * rhs[1]) / det,
            (l[0] * rhs[1] - l[2] * rhs[0]) / det,
        ]
    } else {
        rhs
    };
    let mat = &params.materials[pi.material() as usize];
    let b = mat.buoyancy * (water / own).min(1.0);
    let c = (fluid / own).min(1.0);
    let f = c * c * mat.solid / mat.rho0;
    [
        -b * params.gravity[0] - f * grad[0],
        -b * params.gravity[1] - f * grad[1],
    ]
}

/// Acceleration of every soil particle: the tensor sum of `soil_acceleration`, gravity, and a
/// saturated soil's share of the pore pressure's gradient.
pub fn soil_momentum(s: &mut State) {
    let b = &mut s.buf;
    if b.control.done() {
        return;
    }
    let (params, particles, soil, pore) = (&b.params, &b.particles, &b.soil, &b.pore);
    let (cell_count, cell_start, sorted) = (&b.cell_count, &b.cell_start, &b.sorted);
    let span = b.dispatch.range();
    let accs = simd::par_map(
        span.clone(),
        #[inline(always)]
        |i| {
            let pi = &particles[i];
            is_moving(pi.phase()).then(|| {
                let acc =
                    soil_acceleration(params, i, particles, soil, cell_count, cell_start, sorted);
                let g = body_force(params, pi);
                let mut acc = [acc[0] + g[0], acc[1] + g[1]];
                if params.drag > 0.0 && params.materials[pi.material() as usize].solid > 0.0 {
                    let b = pore_pressure_force(
                        params, pi, particles, pore, cell_count, cell_start, sorted,
                    );
                    acc = [acc[0] + b[0], acc[1] + b[1]];
                }
                acc
            })
        },
    );
    for (rate, acc) in b.rates[span].iter_mut().zip(accs) {
        if let Some(acc) = acc {
            rate.acc = acc;
        }
    }
}

/// Acceleration of every water and air particle. Gathers `view` from the particles first, then
/// runs the lane loop of `fluid_accelerations`.
pub fn momentum(s: &mut State) {
    if s.buf.control.done() {
        return;
    }
    // A scene without air gathers and compiles the loop without air's terms.
    let span = s.buf.dispatch.range();
    let air = (s.buf.particles[span].iter())
        .find(|p| p.phase() == AIR)
        .map(|p| p.material());
    lane_pass(
        s,
        Fields::Momentum { air },
        FluidMomentum { air: air.is_some() },
        |rate, acc| rate.acc = acc,
    );
}

/// The fluid momentum lane loop, with the body force.
struct FluidMomentum {
    air: bool,
}

impl LaneLoop for FluidMomentum {
    type Out = [f32; 2];

    #[inline(always)]
    fn sums<const N: usize, const WENDLAND: bool, const WALLS: u8>(
        &self,
        input: &Inputs,
        cell: [i32; 2],
        ids: [usize; GROUP],
    ) -> [[f32; 2]; GROUP] {
        let mut accs = if self.air {
            fluid_accelerations::<N, WENDLAND, true, WALLS>(input, cell, ids)
        } else {
            fluid_accelerations::<N, WENDLAND, false, WALLS>(input, cell, ids)
        };
        for q in 0..N {
            let g = body_force(input.params, &input.particles[ids[q]]);
            accs[q] = [accs[q][0] + g[0], accs[q][1] + g[1]];
        }
        accs
    }
}

/// A chunk's density, p / rho^2 and mass as one fluid meets them (a wall as that fluid at the
/// wall's pressure).
#[derive(Clone, Copy)]
struct Met {
    rho: [f32; LANES],
    p_over_rho2: [f32; LANES],
    mass: [f32; LANES],
}

/// One chunk of candidates for the fluid momentum sums, loaded once for a cell's group.
struct Chunk {
    in_row: u32,
    x: [f32; LANES],
    y: [f32; LANES],
    vx: [f32; LANES],
    vy: [f32; LANES],
    vol: [f32; LANES],
    /// The candidates' phases.
    phase: [u32; LANES],
    nx: [f32; LANES],
    ny: [f32; LANES],
    /// As water meets the candidates, and as air does (in a scene with air, else water's).
    water: Met,
    air: Met,
    /// Pressure (in a scene with air, for the cross-fluid terms).
    p: [f32; LANES],
}

/// The pair's relative velocity as the laminar viscosity takes it, (d + 2) (v . r) r / (r^2 +
/// eps) in 2D: a central force (the WGSL `central_velocity`).
#[inline(always)]
fn central(v: [f32; 2], r: [f32; 2], r2: f32, eps: f32) -> [f32; 2] {
    let q = 4.0 * dot(v, r) / (r2 + eps);
    [q * r[0], q * r[1]]
}

/// What the pair terms need of particle i.
#[derive(Clone, Copy, Default)]
struct Owner {
    pi: Particle,
    phase: u32,
    air: bool,
    visc_coef: f32,
    lam_coef: f32,
    p_over_rho2: f32,
    /// Its volume m / (n rho) and its fluid's mass per volume of fluid, m / n.
    vol: f32,
    fluid_mass: f32,
    /// The other fluid's phase, and the pair's harmonic-mean viscosity with it.
    other: u32,
    mu_other: f32,
    /// The water-air interface repulsion epsilon.
    repulsion: f32,
}

/// Adds the pair terms of one chunk to particle i's lane sums: the WGSL loop's terms (its own
/// fluid and walls, `met` as i's fluid meets them; with `CROSS`, the other fluid's volume form
/// too), branch-free, over the lanes it `seen`s across the thin walls.
#[inline(always)]
fn chunk_terms<const CROSS: bool, const WENDLAND: bool>(
    o: &Owner,
    c: &Chunk,
    met: &Met,
    seen: &[bool; LANES],
    sup: &Support,
    acc: &mut [[f32; LANES]; 2],
) {
    let Support {
        support2,
        eps,
        inv_h,
        norm_h,
        ..
    } = *sup;
    let pi = o.pi;
    let [acc_x, acc_y] = acc;
    for l in 0..LANES {
        let r = [pi.pos[0] - c.x[l], pi.pos[1] - c.y[l]];
        let r2 = dot(r, r);
        let wall_j = is_wall(c.phase[l]);
        let same = wall_j | (c.phase[l] == o.phase);
        let other = CROSS & (c.phase[l] == o.other);
        let pair = ((l as u32) < c.in_row) & (r2 < support2) & (r2 != 0.0) & seen[l];
        // Masked lanes take r = 2h so nothing below divides by zero.
        let near = pair & (same | other);
        let same = pair & same;
        let r2 = if near { r2 } else { support2 };
        let rr = r2.sqrt();
        let s = kernel_grad_of::<WENDLAND>(rr, 1.0 / rr, inv_h, norm_h);
        let grad = [r[0] * s, r[1] * s];
        let v = [pi.vel[0] - c.vx[l], pi.vel[1] - c.vy[l]];
        let vc = central(v, r, r2, eps);
        // The WGSL loop's terms: artificial viscosity (on a wall pair along the wall's normal
        // only), laminar viscosity (Morris's weights, the central velocity; a wall with the
        // velocity `wall_state` gave it), one division shared.
        let rho_sum = pi.rho + met.rho[l];
        let d = 1.0 / ((r2 + eps) * rho_sum);
        let normal = [c.nx[l], c.ny[l]];
        let vr = if wall_j {
            dot(pi.vel, normal) * dot(r, normal)
        } else {
            dot(v, r)
        };
        let visc = o.visc_coef * vr.min(0.0) * d;
        let f = met.mass[l] * (o.p_over_rho2 + met.p_over_rho2[l] + visc);
        let f = if same { f } else { 0.0 };
        acc_x[l] -= f * grad[0];
        acc_y[l] -= f * grad[1];
        let lam = c.vol[l] * o.lam_coef * (r2 * s) * rho_sum * d;
        let lam = if same { lam } else { 0.0 };
        acc_x[l] += lam * vc[0];
        acc_y[l] += lam * vc[1];
        if CROSS {
            // The other fluid (Hu & Adams 2006), as the WGSL loop writes it.
            let vv = (o.vol * o.vol + c.vol[l] * c.vol[l]) / o.fluid_mass;
            let p_ij = (met.rho[l] * pi.p + pi.rho * c.p[l]) / (pi.rho + met.rho[l])
                + o.repulsion * (pi.p.abs() + c.p[l].abs());
            let f = if pair & other { vv * p_ij } else { 0.0 };
            acc_x[l] -= f * grad[0];
            acc_y[l] -= f * grad[1];
            let lam = vv * o.mu_other * (r2 * s) / (r2 + eps);
            let lam = if pair & other { lam } else { 0.0 };
            acc_x[l] += lam * vc[0];
            acc_y[l] += lam * vc[1];
        }
    }
}

/// Pressure and viscous accelerations of the first `N` of the water or air particles `ids`,
/// which share the cell with coordinates `cell`, from their own material, the other fluid and
/// the walls: the WGSL loop's pair terms, summed in lanes, each chunk loaded once for all of
/// them (and their sums independent, so the core overlaps their divisions). Without `AIR` (a
/// scene of water only) the loop reads nothing of air's; a chunk without the other fluid skips
/// its terms.
#[inline(always)]
fn fluid_accelerations<
    const N: usize,
    const WENDLAND: bool,
    const WITH_AIR: bool,
    const WALLS: u8,
>(
    input: &Inputs,
    cell: [i32; 2],
    ids: [usize; GROUP],
) -> [[f32; 2]; GROUP] {
    let Inputs {
        params,
        particles,
        pore,
        view,
        cell_count,
        cell_start,
        ..
    } = *input;
    let sup = Support::of(params);
    let mut owners = [Owner::default(); N];
    for q in 0..N {
        let pi = particles[ids[q]];
        let n_i = porosity(pore, ids[q], params);
        let mat = params.materials[pi.material() as usize];
        let other = WATER + AIR - pi.phase();
        let mu_j = mat.other_viscosity;
        let mu_sum = mat.viscosity + mu_j;
        owners[q] = Owner {
            pi,
            phase: pi.phase(),
            air: pi.phase() == AIR,
            visc_coef: 2.0 * (-mat.alpha * mat.c0 * sup.h),
            lam_coef: 2.0 * mat.viscosity / pi.rho,
            p_over_rho2: pi.p / (pi.rho * pi.rho),
            vol: layer_volume(&pi, n_i),
            fluid_mass: pi.mass / n_i,
            other,
            mu_other: if mu_sum > 0.0 {
                2.0 * mat.viscosity * mu_j / mu_sum
            } else {
                0.0
            },
            repulsion: params.interface_repulsion,
        };
    }
    let mut acc = [[[0.0f32; LANES]; 2]; N];
    for_cell_chunks(
        cell,
        params,
        cell_start,
        cell_count,
        #[inline(always)]
        |k0, end| {
            let water = Met {
                rho: lanes(&view.rho, k0),
                p_over_rho2: lanes(&view.p_over_rho2, k0),
                mass: lanes(&view.mass, k0),
            };
            let air = if WITH_AIR {
                Met {
                    rho: lanes(&view.rho_air, k0),
                    p_over_rho2: lanes(&view.p_over_rho2_air, k0),
                    mass: lanes(&view.mass_air, k0),
                }
            } else {
                water
            };
            // Lanes of this row (a 32-bit bound, like the other lane tests: no mask packing).
            let c = Chunk {
                in_row: (end - k0) as u32,
                x: lanes(&view.x, k0),
                y: lanes(&view.y, k0),
                vx: lanes(&view.vx, k0),
                vy: lanes(&view.vy, k0),
                vol: lanes(&view.vol, k0),
                phase: lanes(&view.tag, k0).map(phase_of),
                nx: lanes(&view.nx, k0),
                ny: lanes(&view.ny, k0),
                water,
                air,
                p: if WITH_AIR {
                    lanes(&view.p, k0)
                } else {
                    [0.0; LANES]
                },
            };
            for q in 0..N {
                let o = &owners[q];
                let seen = seen::<WALLS>(params, view, k0, o.pi.pos, o.pi.tag);
                if !WITH_AIR {
                    chunk_terms::<false, WENDLAND>(o, &c, &c.water, &seen, &sup, &mut acc[q]);
                } else {
                    let met = if o.air { &c.air } else { &c.water };
                    if c.phase.contains(&o.other) {
                        chunk_terms::<true, WENDLAND>(o, &c, met, &seen, &sup, &mut acc[q]);
                    } else {
                        chunk_terms::<false, WENDLAND>(o, &c, met, &seen, &sup, &mut acc[q]);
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
