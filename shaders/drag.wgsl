// Soil-fluid coupling of the paper's Eq. (7), pairwise and implicit. The fluid layer (water and
// air) fills, inside the soil, the pores: a fluid particle of porosity n (`pore_state`) fills
// the volume V = m / (n rho), of which its fluid is n, and moves at the pore velocity v, so the
// Darcy flux is q = n (v - v_s). Per unit volume of the mixture the fluid and the skeleton
// exchange the drag n^2 mu_f (v - v_s) / K = n mu_f q / K, equal and opposite; with its share
// -n grad p of the pore pressure's gradient the fluid's own equation, Dv/Dt = -grad p / rho + g
// - n mu_f q / (rho K), holds Darcy's law, and with its share -(1 - n) grad p
// (`pore_pressure_force`) the skeleton carries the whole seepage force mu_f q / K. A soil
// particle i and a fluid particle j exchange n_j^2 kappa_ij (v_j - v_i), kappa_ij =
// C R_i R_j V_i V_j W_ij / max(M_i, M_j), C = rho_w |g| / k_ref (`params.drag`), R each
// particle's resistivity: its
// material's factor (a soil's k_ref / k, a fluid's mu / mu_w: the pair then takes the soil's
// permeability and the fluid's viscosity), times k / k(n) by Kozeny-Carman from a soil
// particle's density where its material asks for it; M the particle's own-layer sum of V W
// over its phase, every material of it (`Pore::own_volume`): 1 inside a layer,
// less where both layers' supports are cut by a wall, which would otherwise weaken the drag
// there (by 40 % next to a wall, which let the water seep along walls 28 % faster); the larger
// of the two keeps it at the surface of one layer inside the other (the soil's surface under
// water). `drag_coefficient` sums beta_i = sum_j n^2 kappa_ij / m_i; `drag` takes the exchange
// implicitly on the kicked velocities,
// f_ij = n^2 kappa_ij (v_j - v_i) / (1 + dt (beta_i + beta_j)): backward Euler for a uniform
// mixture and a convex combination of velocities everywhere (stable at any dt), f_ji = -f_ij
// (the momentum given equals the momentum taken); `commit_drag` adds the increments once every
// particle has read its neighbours, and `pore_state` then writes each fluid particle's porosity
// and the skeleton's velocity around it from the soil as it now moves.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(16) var<storage, read_write> drag_rate: array<f32>;
@group(0) @binding(17) var<storage, read_write> drag_dv: array<vec2<f32>>;
@group(0) @binding(20) var<storage, read_write> pore: array<Pore>;

// The phases a particle of `tag` exchanges drag with, as a mask of bits 1 << phase: the fluids
// (water and air) for soil, soil for a fluid, none (0) for walls and removed particles.
fn partners(tag: u32) -> u32 {
    let phase = phase_of(tag);
    if (phase == SOIL) {
        return (1u << WATER) | (1u << AIR);
    }
    return select(0u, 1u << SOIL, is_fluid(phase));
}

// Whether a neighbour of `tag` is of a phase of `mask`.
fn in_mask(mask: u32, tag: u32) -> bool {
    return ((mask >> phase_of(tag)) & 1u) != 0u;
}

// The solid fractions between which Kozeny-Carman is followed: a skeleton looser or denser
// than these keeps its conductivity there (k0 times 1700 and 1 / 1460 for Toyoura sand).
const SOLID_MIN: f32 = 0.05;
const SOLID_MAX: f32 = 0.95;

// A particle's resistivity R: its material's factor, and for a soil whose material follows
// Kozeny-Carman k / k(n) = (s / s0)^2 (n0 / n)^3 times it, s = s0 rho / rho0 its solid
// fraction, n = 1 - s its porosity. A pair's drag is C times both members'.
fn resistivity(p: Particle) -> f32 {
    let m = material(p.tag);
    let s0 = m.kozeny_solid;
    if (s0 == 0.0) {
        return m.resistivity;
    }
    let s = clamp(s0 * p.rho / m.rho0, SOLID_MIN, SOLID_MAX);
    let r = s / s0;
    let q = (1.0 - s0) / (1.0 - s);
    return m.resistivity * (r * r * q * q * q);
}

// What the porosity n of a soil-fluid pair's fluid makes of the pair's drag rate on i, n_i
// n_j^2 (the soil's n is 1): both take n^2 kappa_ij, the fluid per n rho V of its mass.
fn pair_porosity(n_i: f32, j: u32) -> f32 {
    let n_j = porosity(j);
    return n_i * (n_j * n_j);
}

// 1 / max(M_i, M_j): the pair's share of the drag, corrected where walls cut both layers.
fn pair_scale(i: u32, j: u32) -> f32 {
    return 1.0 / max(pore[i].own_volume, pore[j].own_volume);
}

@compute @workgroup_size(WG)
fn own_volume_sum(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || control.dt == 0.0) {
        return;
    }
    let pi = particles[i];
    let phase_i = phase_of(pi.tag);
    if (partners(pi.tag) == 0u) {
        return;
    }
    let sup = support();
    var own = 0.0;
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            let j = sorted[k];
            let pj = particles[j];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            if (phase_of(pj.tag) == phase_i) {
                own += volume_weight(pi.pos, j, pj, sup);
            }
        }
    }
    pore[i].own_volume = own;
}

@compute @workgroup_size(WG)
fn drag_coefficient(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    let dt = control.dt;
    if (i >= dispatch.end || dt == 0.0) {
        return;
    }
    let pi = particles[i];
    let other = partners(pi.tag);
    // A rigid skeleton is as if infinitely heavy: it takes no drag rate (and no increment).
    if (other == 0u || material(pi.tag).rigid > 0.0) {
        drag_rate[i] = 0.0;
        return;
    }
    let sup = support();
    var sum = 0.0;
    let res_i = resistivity(pi);
    let n_i = porosity(i);
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            let j = sorted[k];
            let pj = particles[j];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            if (in_mask(other, pj.tag)) {
                let res = res_i * resistivity(pj) * pair_porosity(n_i, j);
                sum += volume_weight(pi.pos, j, pj, sup) * pair_scale(i, j) * res;
            }
        }
    }
    // beta_i = sum_j n^2 kappa_ij / m_i = C sum_j n_i n_j^2 V_j W_ij / max(M_i, M_j) / rho_i
    // (m_i = n_i rho_i V_i).
    drag_rate[i] = params.drag * sum / pi.rho;
}

@compute @workgroup_size(WG)
fn drag(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    let dt = control.dt;
    if (i >= dispatch.end || dt == 0.0) {
        return;
    }
    let pi = particles[i];
    let other = partners(pi.tag);
    let sup = support();
    let beta_i = drag_rate[i];
    let res_i = resistivity(pi);
    let n_i = porosity(i);
    var sum = vec2<f32>(0.0);
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            let j = sorted[k];
            let pj = particles[j];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            if (!in_mask(other, pj.tag)) {
                continue;
            }
            let res = res_i * resistivity(pj) * pair_porosity(n_i, j);
            let vol_w = volume_weight(pi.pos, j, pj, sup) * pair_scale(i, j) * res;
            sum += vol_w / (1.0 + dt * (beta_i + drag_rate[j])) * (pj.vel - pi.vel);
        }
    }
    // dv_i = dt / m_i sum_j n^2 kappa_ij (...) = dt C / rho_i sum_j n_i n_j^2 V_j W_ij /
    // max(M_i, M_j) (...).
    drag_dv[i] = sum * (dt * params.drag / pi.rho);
}

@compute @workgroup_size(WG)
fn commit_drag(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || control.dt == 0.0) {
        return;
    }
    let tag = particles[i].tag;
    if (partners(tag) == 0u || material(tag).rigid > 0.0) {
        return;
    }
    particles[i].vel = particles[i].vel + drag_dv[i];
}

// A fluid particle's porosity n = 1 - S / max(M_i, sum_j V_j W_ij) and the skeleton's velocity
// F / S around it, S = sum_j s_j V_j W_ij and F = sum_j s_j V_j W_ij v_j over the soil, s_j =
// solid rho_j / rho0 a soil particle's solid fraction: inside the soil n is the skeleton's
// porosity, at the soil's surface it rises to 1 over 2h, outside it is 1 exactly (and v_s 0);
// M_i (its own layer's sum) keeps it where walls cut both layers' supports.
@compute @workgroup_size(WG)
fn pore_state(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || control.dt == 0.0) {
        return;
    }
    let pi = particles[i];
    if (!is_fluid(phase_of(pi.tag))) {
        return;
    }
    let sup = support();
    var cover = 0.0;
    var solid = 0.0;
    var flux = vec2<f32>(0.0);
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            let j = sorted[k];
            let pj = particles[j];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            if (phase_of(pj.tag) == SOIL) {
                let w = volume_weight(pi.pos, j, pj, sup);
                let m = material(pj.tag);
                let ws = w * (m.solid * pj.rho / m.rho0);
                cover += w;
                solid += ws;
                flux += ws * pj.vel;
            }
        }
    }
    let own = pore[i].own_volume;
    var skeleton = vec2<f32>(0.0);
    if (solid > 0.0) {
        skeleton = flux / solid;
    }
    pore[i] = Pore(skeleton, 1.0 - solid / max(own, cover), own);
}
