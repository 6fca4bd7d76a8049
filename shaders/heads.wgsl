// Head boundaries: after the drift, the water in each head zone is held at the hydrostatic
// pressure of the zone's piezometric level, p = rho_w |g| (level - y) (0 above the level), its
// density set from the equation of state, and its mass set to rho_w V, V = lattice_sum /
// sum_j W_ij the volume its particle fills among the water and the walls around it (as the
// set-up gives every water particle rho_w dx^2, dx^2 the lattice's volume; n rho_w V in a soil's
// pores of porosity n). The water
// keeps its motion, so it flows out of the zone or into it as the pressures around it drive
// it, and the zone supplies (or takes) the mass its spreading (or crowding) particles would
// otherwise lose from the pressure they hold: a reservoir whose level does not move.
// `level + rate elapsed` follows the head schedule, which the host splits into the linear
// pieces of its advances. An air zone (phase AIR) holds its air at the pressure `level` at the
// zone's lower corner, hydrostatic in the air's weight, p = level + rho_a g . (x - min), with the
// mass rho_a V of its air and walls.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(18) var<storage, read> heads: array<Head>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

@compute @workgroup_size(WG)
fn hold_heads(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || control.dt == 0.0) {
        return;
    }
    let pi = particles[i];
    let phase_i = phase_of(pi.tag);
    if (!is_fluid(phase_i)) {
        return;
    }
    // The first zone of the particle's phase that holds it.
    var zone = params.n_heads;
    for (var z = 0u; z < params.n_heads; z++) {
        let h = heads[z];
        if (h.phase == phase_i && all(pi.pos >= h.min) && all(pi.pos <= h.max)) {
            zone = z;
            break;
        }
    }
    if (zone == params.n_heads) {
        return;
    }
    let head = heads[zone];
    // The cell lists are this step's, built before the drift: a particle moves far less than a
    // cell in a step, and a neighbour so missed lies at the support's edge, where W is ~0.
    let sup = support();
    var sum_w = 0.0;
    let c = cell_coords(pi.pos);
    let near_i = near_thin_wall(pi.pos, pi.tag);
    for (var n = 0u; n < NEIGHBOUR_ROWS; n++) {
        let range = neighbour_row(c, n);
        for (var k = range.x; k < range.y; k++) {
            let pj = particles[sorted[k]];
            if (!sees_from(near_i, pi.pos, pi.tag, pj.pos, pj.tag)) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            let phase_j = phase_of(pj.tag);
            if ((phase_j == phase_i || is_wall(phase_j)) && r2 < sup.support2) {
                sum_w += kernel_w(sqrt(r2), sup.h, params.kernel_norm, params.kernel);
            }
        }
    }
    let mat = material(pi.tag);
    let level = head.level + head.rate * control.elapsed;
    var pressure = max(mat.rho0 * length(params.gravity) * (level - pi.pos.y), 0.0);
    if (phase_i == AIR) {
        pressure = level + mat.rho0 * dot(params.gravity, pi.pos - head.min);
    }
    pressure += params.background_pressure;
    let rho = eos_density(pressure, mat);
    particles[i].rho = rho;
    particles[i].p = pressure;
    // In a soil's pores its fluid fills n of that volume.
    particles[i].mass = porosity(i) * mat.rho0 * head.lattice_sum / sum_w;
}
