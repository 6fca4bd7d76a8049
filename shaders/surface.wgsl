// Surface tension of the water-air interface as a continuum surface force (Brackbill et al.
// 1992) in the SPH form of Adami et al. (2010). `colour_gradient`: each fluid particle's
// gradient of the other fluid's colour, grad c_i = sum_j (V_i^2 + V_j^2) / V_i grad W_ij over
// the other fluid's neighbours; it points into the other fluid, so water and air particles
// both see the interface. `surface_tension`: the curvature -div n of the unit normals (the other
// fluid's taken reversed), from the gradient of n corrected by the inverse of the kernel's
// moment matrix over the neighbours that have a normal (they fill a band along the interface,
// whose moment across it is smaller than along it: the trace alone overestimates the curvature
// by about 10 %), and the force -sigma (div n) grad c, shared between the fluids in proportion
// to their densities, so that its acceleration is alike on both sides.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(5) var<storage, read_write> rates: array<Rate>;
@group(0) @binding(19) var<storage, read_write> colour_grad: array<vec2<f32>>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

// A colour gradient below NORMAL_MIN / h gives no normal: the particle is too far from the
// interface (few of the other fluid's particles at the edge of its support) for a direction.
const NORMAL_MIN: f32 = 0.1;
// det M / tr(M)^2 below which the moment matrix is taken as singular (1/4 for an isotropic
// support).
const DET_MIN: f32 = 0.01;

// Whether particles of tags a and b are of the two fluids (water and air, any material of each).
fn other_fluid(a: u32, b: u32) -> bool {
    let pa = phase_of(a);
    let pb = phase_of(b);
    return pa != pb && is_fluid(pa) && is_fluid(pb);
}

@compute @workgroup_size(WG)
fn colour_gradient(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || chunk_done()) {
        return;
    }
    let pi = particles[i];
    if (!is_fluid(phase_of(pi.tag))) {
        return;
    }
    let sup = support();
    let vol_i = layer_volume(i, pi);
    var grad = vec2<f32>(0.0);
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
            if (!other_fluid(pi.tag, pj.tag)) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let rr = sqrt(r2);
            let s = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let vol_j = layer_volume(j, pj);
            grad += (vol_i * vol_i + vol_j * vol_j) * s * r;
        }
    }
    colour_grad[i] = grad / vol_i;
}

@compute @workgroup_size(WG)
fn surface_tension(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || chunk_done()) {
        return;
    }
    let pi = particles[i];
    let phase_i = phase_of(pi.tag);
    if (!is_fluid(phase_i)) {
        return;
    }
    let sup = support();
    let min_len = NORMAL_MIN * sup.inv_h;
    let gi = colour_grad[i];
    let len_i = length(gi);
    if (len_i < min_len) {
        return;
    }
    let ni = gi / len_i;
    // Over the neighbours with a normal: M = sum_j V_j s r r^T and G = sum_j V_j s r (n_j - n_i)^T,
    // so that grad n = -M^-1 G and div n = -tr(M^-1 G).
    var m = vec3<f32>(0.0); // xx, xy, yy
    var g = vec4<f32>(0.0); // xx, xy, yx, yy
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
            if (j == i || !is_fluid(phase_j)) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let gj = colour_grad[j];
            let len_j = length(gj);
            if (len_j < min_len) {
                continue;
            }
            // The other fluid's gradient points the other way: reversed, the normals form one
            // field across the interface.
            var nj = gj / len_j;
            if (phase_j != phase_i) {
                nj = -nj;
            }
            let rr = sqrt(r2);
            let s = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let w = layer_volume(j, pj) * s;
            let dn = nj - ni;
            m += w * vec3<f32>(r.x * r.x, r.x * r.y, r.y * r.y);
            g += w * vec4<f32>(r.x * dn.x, r.x * dn.y, r.y * dn.x, r.y * dn.y);
        }
    }
    let tr = m.x + m.z;
    if (tr >= 0.0) {
        return;
    }
    let det = m.x * m.z - m.y * m.y;
    // A nearly singular moment (a few neighbours in a line) falls back to its trace.
    var div_n = 2.0 * (g.x + g.w) / tr;
    if (det > DET_MIN * tr * tr) {
        div_n = -(m.z * g.x - m.y * (g.y + g.z) + m.x * g.w) / det;
    }
    // The force per volume -sigma (div n) grad c, weighted rho_i / (rho_i + rho_other) so that
    // the two sides' shares add to one jump, over rho_i.
    let other = material(pi.tag).other_rho0;
    rates[i].acc += -params.surface_tension * div_n / (pi.rho + other) * gi;
}
