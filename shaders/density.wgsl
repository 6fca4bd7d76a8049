// Density: the continuity rate (over walls, the particle's own phase, every material of it,
// and, for water and air, the other fluid; in a soil's pores the fluid's own density follows
// the mixture's volume balance, n D rho / Dt = -rho div u, u = n v + (1 - n) v_s the mixture's
// volume flux (v_s the skeleton's velocity, `Pore`), so the storage of the pores is n / K_f and
// the skeleton's own compression loads the pore fluid, which pushes back on it through
// `pore_pressure_force`; with hydrostatically corrected delta-SPH diffusion within a material, so a tank at rest does not drift; it is off
// between pore-water pairs, where it would add a diffusive flux of its own to Darcy's:
// delta h c0 g / (c0^2 k) = 2.5x it for Toyoura sand), evaluated with the kicked velocities
// v(n+1/2) so density and velocity advance symplectically; and the paper's Eq. (5), a per-material Shepard-normalised summation
// (each neighbour's density carried to r_i along the hydrostatic gradient, so one-sided sums at
// walls and the surface stay unbiased) applied every `filter_interval` steps, which
// `commit_density` writes back with its pressure.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(5) var<storage, read_write> rates: array<Rate>;
@group(0) @binding(13) var<storage, read_write> rho_scratch: array<f32>;
@group(0) @binding(16) var<storage, read_write> drag_rate: array<f32>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

// Pore water: a water particle with soil around it (a drag rate this step); only in scenes whose
// soil and water exchange drag, where `drag_rate` holds every particle.
fn is_pore(j: u32) -> bool {
    return params.drag > 0.0 && drag_rate[j] > 0.0;
}

@compute @workgroup_size(WG)
fn continuity(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || control.dt == 0.0) {
        return;
    }
    let pi = particles[i];
    let phase_i = phase_of(pi.tag);
    if (!is_moving(phase_i)) {
        return;
    }
    let mat = material(pi.tag);
    let sup = support();
    let delta_coef = 2.0 * mat.delta * sup.h * mat.c0;
    let hydro_coef = hydrostatic_coef(mat);
    let pore_i = is_pore(i);
    let u_i = mixture_flux(i, pi.vel);
    var flux = 0.0;
    var drho = 0.0;
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            let j = sorted[k];
            if (j == i) {
                continue;
            }
            let pj = particles[j];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            let phase_j = phase_of(pj.tag);
            let wall_j = is_wall(phase_j);
            // Its own material: the same tag.
            let own = pj.tag == pi.tag;
            // A velocity divergence takes every material of the particle's phase (a bonded
            // interface between two soils, two waters mixing as one fluid) and, for a fluid, the
            // other fluid's particles too (the interface moves with both); soil and water stay on
            // their own layers.
            if (!wall_j && phase_j != phase_i && !(is_fluid(phase_i) && is_fluid(phase_j))) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let rr = sqrt(r2);
            // grad W = r s: the sums below take r . v and r . r times s, not grad W itself.
            let s = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let vol_j = layer_volume(j, pj);
            // Walls are at rest.
            var vj = pj.vel;
            if (wall_j) {
                vj = vec2<f32>(0.0);
            }
            let uj = mixture_flux(j, vj);
            flux += pi.rho * vol_j * (s * dot(u_i - uj, r));
            // Diffusion within one material only: the density jumps at an interface.
            if (own && mat.delta > 0.0 && !pore_i && !is_pore(j)) {
                // psi = (rho_j - rho_i) + hydrostatic_slope (g . r), times s^5 = (rho_i +
                // rho_j)^5 so that its division joins the one by r^2 + eps.
                let s5 = pow5(pi.rho + pj.rho);
                let psi_s5 = (pj.rho - pi.rho) * s5 + hydro_coef * dot(params.gravity, r);
                drho += delta_coef * psi_s5 * (-(r2 * s)) / (s5 * (r2 + sup.eps)) * vol_j;
            }
        }
    }
    rates[i].drho = flux / porosity(i) + drho;
}

// The mixture's volume flux at particle j moving at v, n v + (1 - n) v_s: v itself outside the
// soil, for soil and walls, and in scenes without drag.
fn mixture_flux(j: u32, v: vec2<f32>) -> vec2<f32> {
    if (params.drag > 0.0) {
        let q = pore[j];
        return q.porosity * v + (1.0 - q.porosity) * q.skeleton_vel;
    }
    return v;
}

fn filter_due() -> bool {
    return params.filter_interval > 0u && control.step % params.filter_interval == 0u
        && !chunk_done();
}

@compute @workgroup_size(WG)
fn normalize_density(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || !filter_due()) {
        return;
    }
    let pi = particles[i];
    if (!is_moving(phase_of(pi.tag))) {
        return;
    }
    let mat = material(pi.tag);
    let sup = support();
    var num = 0.0;
    var den = 0.0;
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            // The paper's "limited summation for a material focused": its own material only.
            let j = sorted[k];
            let pj = particles[j];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            if (pj.tag != pi.tag) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2) {
                continue;
            }
            let vol_w = layer_volume(j, pj) * kernel_w(sqrt(r2), sup.h, params.kernel_norm, params.kernel);
            let slope = hydrostatic_slope(pi.rho, pj.rho, mat);
            num += (pj.rho + slope * dot(params.gravity, r)) * vol_w;
            den += vol_w;
        }
    }
    rho_scratch[i] = num / den;
}

@compute @workgroup_size(WG)
fn commit_density(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || !filter_due()) {
        return;
    }
    let tag = particles[i].tag;
    let phase = phase_of(tag);
    if (!is_moving(phase)) {
        return;
    }
    let rho = rho_scratch[i];
    particles[i].rho = rho;
    // Soil's pressure is its mean stress, not a function of density.
    if (phase != SOIL) {
        particles[i].p = eos_pressure(rho, material(tag));
    }
}
