// Particle shifting (Lind et al. 2012's Fickian form): each step a fluid particle moves by
// dr = -A c0 h dt grad C against the gradient of the particle concentration, grad C = dx^2
// sum_j (1 + R (W_ij / W(dx))^4) grad W_ij over the fluids and the walls (R = 0.2 keeps pairs
// from clumping; every lattice has the spacing dx, so C counts particles, not the fluid's
// compression, and is uniform on a lattice at rest). A c0 h is a diffusivity, like
// delta-SPH's delta c0 h, which vanishes with h; c0 is the slowest sound speed of the scene's
// fluids (the one set from the flow), so both fluids shift alike, and `shifting` holds A c0.
// Within a kernel's reach of the other fluid there is none, so the interface's particles move
// only with the flow (shifted along the interface, particles of one fluid were left in the
// other); nor within the support of a free surface (the divergence of position
// -dx^2 sum_j r_ij . grad W_ij below SURFACE_DIV), where the missing neighbours would push the
// particles out. The particle's density follows it, rho += dr . grad rho over its own
// material. Both go into `carry`, which `drift` adds to this step's update, so the pass writes
// only its own particle.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(7) var<storage, read_write> carry: array<Carry>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

// Lind et al.'s anti-clumping weight.
const CLUMP_R: f32 = 0.2;
// A divergence of position below this marks a particle within the support of a free surface
// (2 in the bulk).
const SURFACE_DIV: f32 = 1.95;
// The largest shift of one step, in h.
const MAX_SHIFT: f32 = 0.05;

@compute @workgroup_size(WG)
fn shift(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || control.dt == 0.0) {
        return;
    }
    let pi = particles[i];
    let phase_i = phase_of(pi.tag);
    if (!is_fluid(phase_i)) {
        return;
    }
    let mat = material(pi.tag);
    if (mat.shifting == 0.0) {
        return;
    }
    let sup = support();
    var grad_c = vec2<f32>(0.0);
    var grad_rho = vec2<f32>(0.0);
    var div_r = 0.0;
    var beside_other = false;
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
            let wall_j = is_wall(phase_j);
            if (j == i || !(wall_j || is_fluid(phase_j))) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let rr = sqrt(r2);
            let w = kernel_w(rr, sup.h, params.kernel_norm, params.kernel);
            let g = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let gw = g * r;
            let f = w * mat.inv_w_dx;
            let f2 = f * f;
            grad_c += (1.0 + CLUMP_R * f2 * f2) * gw;
            div_r -= g * r2;
            if (phase_j == phase_i) {
                grad_rho += layer_volume(j, pj) * (pj.rho - pi.rho) * gw;
            } else if (!wall_j) {
                beside_other = true;
            }
        }
    }
    // Every lattice has the spacing dx, so each neighbour counts the rest volume dx^2.
    let vol0 = pi.mass / (porosity(i) * mat.rho0);
    if (beside_other || vol0 * div_r < SURFACE_DIV) {
        return;
    }
    var dr = -(mat.shifting * sup.h * control.dt * vol0) * grad_c;
    let len = length(dr);
    let most = MAX_SHIFT * sup.h;
    if (len > most) {
        dr *= most / len;
    }
    var cr = carry[i];
    cr.pos += dr;
    cr.rho += dot(dr, grad_rho);
    carry[i] = cr;
}
