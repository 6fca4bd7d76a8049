// Virtual boundary particles: pressure extrapolated from the fluid with the hydrostatic
// correction of Adami et al. (2012), density from the inverse equation of state, the mirrored
// (no-slip) or reflected (free-slip) fluid velocity used by the laminar viscous term, and the
// wall's normal into the fluid, which the artificial viscosity of a wall pair takes
// (`wall_state`); and, for soil, the stress tensor extrapolated the same way with the mirrored
// soil velocity (`wall_stress`).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(5) var<storage, read_write> rates: array<Rate>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(6) var<storage, read_write> soil: array<Soil>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

@compute @workgroup_size(WG)
fn wall_state(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || chunk_done()) {
        return;
    }
    let pi = particles[i];
    let sup = support();
    var sum_w = 0.0;
    var sum_pw = 0.0;
    var sum_rw = vec2<f32>(0.0);
    var sum_rho_r = vec2<f32>(0.0);
    var sum_vw = vec2<f32>(0.0);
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
            if (!is_fluid(phase_of(pj.tag))) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2) {
                continue;
            }
            let w = kernel_w(sqrt(r2), sup.h, params.kernel_norm, params.kernel);
            sum_w += w;
            sum_pw += pj.p * w;
            sum_rw += r * w;
            sum_rho_r += pj.rho * w * r;
            sum_vw += pj.vel * w;
        }
    }
    // The unit normal into the fluid: against the mean of x_w - x_j (zero without fluid).
    let len = length(sum_rw);
    var nrm = vec2<f32>(0.0);
    if (len > 0.0) {
        nrm = -sum_rw / len;
    }
    // The velocity the laminar term meets at the wall, from the Shepard mean v_f of the fluid
    // around it: -v_f on a no-slip wall (zero velocity at the wall), the reflection
    // v_f - 2 (v_f . n) n on a free-slip one (no normal velocity, no shear stress).
    var p = 0.0;
    var v = vec2<f32>(0.0);
    if (sum_w > 0.0) {
        p = max((sum_pw + dot(params.gravity, sum_rho_r)) / sum_w, 0.0);
        let vf = sum_vw / sum_w;
        if (phase_of(pi.tag) == WALL_NO_SLIP) {
            v = -vf;
        } else {
            v = reflect_velocity(vf, nrm);
        }
    }
    particles[i].p = p;
    particles[i].rho = eos_density(p, params.materials[params.wall_material]);
    particles[i].vel = v;
    rates[i].acc = nrm;
}

// Reflection of a velocity across the plane of unit normal n: v - 2 (v . n) n.
fn reflect_velocity(v: vec2<f32>, n: vec2<f32>) -> vec2<f32> {
    return v - 2.0 * dot(v, n) * n;
}

// Reflection of a 2D stress (xx, yy, xy) across the plane of unit normal n: M sigma M with
// M = I - 2 n n^T, so that sigma + M sigma M carries no shear traction on the plane.
fn reflect_stress(s: vec3<f32>, n: vec2<f32>) -> vec3<f32> {
    let t = vec2<f32>(s.x * n.x + s.z * n.y, s.z * n.x + s.y * n.y);
    let nn = dot(n, t);
    return vec3<f32>(
        s.x - 4.0 * n.x * t.x + 4.0 * nn * n.x * n.x,
        s.y - 4.0 * n.y * t.y + 4.0 * nn * n.y * n.y,
        s.z - 2.0 * (n.x * t.y + n.y * t.x) + 4.0 * nn * n.x * n.y,
    );
}

// The soil's stress and velocity mirrored onto a wall particle. With the Shepard means sigma_f
// and v_f of the soil neighbours and the wall normal n (the mean of x_w - x_j, pointing into the
// wall): no-slip walls carry sigma_f and -v_f, free-slip walls the reflections M sigma_f M and
// v_f - 2 (v_f . n) n (no shear traction, no tangential drag, the normal approach resisted).
// Both then take the isotropic hydrostatic correction of Adami et al. in the skeleton's
// effective weight, sigma_w -= (g . sum_j rho_j (1 - b_j c) r W / sum_j W) I, b_j = rho_w / rho_s
// a saturated soil's buoyancy and c the water's cover of the soil at the wall (its volume over
// the soil's, at most 1): a submerged skeleton's effective stress grows by its buoyant weight
// (with its dry weight the floor pushed back too hard and the sand beside a corner crept).
@compute @workgroup_size(WG)
fn wall_stress(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || chunk_done()) {
        return;
    }
    let pi = particles[i];
    let sup = support();
    var sum_w = 0.0;
    var sum_sw = vec4<f32>(0.0);
    var sum_rw = vec2<f32>(0.0);
    var sum_rho_r = vec2<f32>(0.0);
    var sum_rho_b_r = vec2<f32>(0.0);
    var sum_vw = vec2<f32>(0.0);
    var water = 0.0;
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
            let phase_j = phase_of(pj.tag);
            if (phase_j == WATER) {
                water += volume_weight(pi.pos, j, pj, sup);
                continue;
            }
            if (phase_j != SOIL) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2) {
                continue;
            }
            let w = kernel_w(sqrt(r2), sup.h, params.kernel_norm, params.kernel);
            sum_w += w;
            sum_sw += soil[j].stress * w;
            sum_rw += r * w;
            sum_rho_r += pj.rho * w * r;
            sum_rho_b_r += pj.rho * material(pj.tag).buoyancy * w * r;
            sum_vw += pj.vel * w;
            own += layer_volume(j, pj) * w;
        }
    }
    var stress = vec4<f32>(0.0);
    var v = vec2<f32>(0.0);
    if (sum_w > 0.0) {
        let cover = min(water / own, 1.0);
        let gr = dot(params.gravity, sum_rho_r - cover * sum_rho_b_r) / sum_w;
        var sf = sum_sw / sum_w;
        let vf = sum_vw / sum_w;
        if (phase_of(pi.tag) == WALL_NO_SLIP) {
            v = -vf;
        } else {
            let len = length(sum_rw);
            var nrm = vec2<f32>(0.0);
            if (len > 0.0) {
                nrm = sum_rw / len;
            }
            v = reflect_velocity(vf, nrm);
            let m = reflect_stress(sf.xyz, nrm);
            sf = vec4<f32>(m, sf.w);
        }
        stress = sf - vec4<f32>(gr, gr, 0.0, gr);
    }
    soil[i].stress = stress;
    soil[i].wall_vel = v;
}
