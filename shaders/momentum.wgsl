// Momentum (the paper's Eq. 6): `momentum` for water and air with sigma = -p I, Monaghan's
// artificial viscosity between particles of one fluid and the laminar viscosity of the material
// as a central pair force (Morris et al.'s weights on the velocity along the pair); between
// water and air the volume form of Hu & Adams (2006), stable at a density ratio of 1000.
// `soil_momentum` for soil with its full stress tensor plus the artificial stress, over every
// soil material's particles (a bonded interface between two soils: the pair's artificial
// viscosity takes the mean of their alpha c0); a saturated soil adds its share of the pore
// pressure's gradient. Fluids of one
// kind share their equation of state and viscosities, so two of their materials meet as one
// fluid. Walls contribute their extrapolated pressure or
// stress; walls carry the fluid's laminar viscosity with the fluid's velocity mirrored (no-slip)
// or reflected (free-slip). Mass-proportional damping where a material asks. In a soil's pores a
// fluid particle of porosity n fills the volume V = m / (n rho) and its fluid is m / n per
// volume of fluid (`layer_volume`): the sums take each fluid particle with the mass m / n, so
// it accelerates by -grad p / rho with its own fluid's density (the grains take the rest of
// the pressure gradient, `pore_pressure_force`).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(5) var<storage, read_write> rates: array<Rate>;
@group(0) @binding(6) var<storage, read> soil: array<Soil>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

// Exponent n of the artificial stress's f^n, f = W(r) / W(dx) (Bui et al. 2008).
const ART_EXPONENT: f32 = 2.55;

// Acceleration of soil particle i by the stress divergence, sum_j m_j (sigma_i / rho_i^2 +
// sigma_j / rho_j^2 - Pi_ij I + f^n (R_i + R_j)) . grad_i W_ij, over soil and wall neighbours.
// Walls take the soil's reference density with their own volume, so their mass is that of a
// soil particle whatever the wall's fluid density.
fn soil_acceleration(i: u32, pi: Particle) -> vec2<f32> {
    let mat = material(pi.tag);
    let sup = support();
    let visc_coef = -mat.alpha * mat.c0 * sup.h;
    let si = soil[i];
    let ti = si.stress.xyz / (pi.rho * pi.rho);
    let has_art_i = any(si.art != vec3<f32>(0.0));
    var acc = vec2<f32>(0.0);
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
            if (!wall_j && phase_j != SOIL) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let rr = sqrt(r2);
            let grad = r * kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let sj = soil[j];
            var mj = pj.mass;
            var rho_j = pj.rho;
            var vj = pj.vel;
            var art_j = sj.art;
            if (wall_j) {
                rho_j = mat.rho0;
                mj = mat.rho0 * (pj.mass / pj.rho);
                vj = sj.wall_vel;
                art_j = vec3<f32>(0.0);
            }
            // Two soils meet with the mean of their alpha c0, and their stresses as
            // (sigma_i + sigma_j) / (rho_i rho_j): across their density jump the
            // sigma / rho^2 form pushes a uniform stress (sum_j V_j (rho_j / rho_i^2 + 1 / rho_j)
            // grad W is not zero there), which set rows beside the interface oscillating.
            let across = !wall_j && pj.tag != pi.tag;
            var coef = visc_coef;
            var stress_term = ti + sj.stress.xyz / (rho_j * rho_j);
            if (across) {
                let mj_params = material(pj.tag);
                coef = -(0.5 * (mat.alpha * mat.c0 + mj_params.alpha * mj_params.c0)) * sup.h;
                stress_term = (si.stress.xyz + sj.stress.xyz) / (pi.rho * rho_j);
            }
            // Walls carry the mirrored soil velocity (free-slip: the normal part only).
            let vr = min(dot(pi.vel - vj, r), 0.0);
            let visc = coef * vr / ((r2 + sup.eps) * (0.5 * (pi.rho + rho_j)));
            var t = stress_term - vec3<f32>(visc, visc, 0.0);
            if (has_art_i || any(art_j != vec3<f32>(0.0))) {
                let f = kernel_w(rr, sup.h, params.kernel_norm, params.kernel) * mat.inv_w_dx;
                t += pow(f, ART_EXPONENT) * (si.art + art_j);
            }
            acc += mj * vec2<f32>(t.x * grad.x + t.z * grad.y, t.z * grad.x + t.y * grad.y);
        }
    }
    return acc;
}

// The pair's relative velocity as the laminar viscosity takes it: its part along r, times
// d + 2 = 4, (d + 2) (v . r) r / (r^2 + eps). Summed with Morris et al.'s weights it is
// mu (lap v + 2 grad div v), the Laplacian of an incompressible flow, but as a central force it
// carries the whole viscous stress mu (grad v + grad v^T) across a change of viscosity or a wall
// (Morris's v_ij carries mu grad v only, a stress that rotation alone sets up) and keeps the
// angular momentum.
fn central_velocity(v: vec2<f32>, r: vec2<f32>, r2: f32, eps: f32) -> vec2<f32> {
    return 4.0 * dot(v, r) / (r2 + eps) * r;
}

// Gravity and the material's mass-proportional damping.
fn body_force(pi: Particle) -> vec2<f32> {
    return params.gravity - material(pi.tag).damping * pi.vel;
}

// Below this det L / tr(L)^2 the moment matrix of `pore_pressure_force` is taken as singular
// (1/4 for a full support) and the gradient left uncorrected.
const MOMENT_DET_MIN: f32 = 0.01;

// A saturated soil's share of the pore fluid's pressure gradient, -(1 - n) grad p per unit
// volume of the mixture: -grad p / rho_g per unit mass of the skeleton, rho_g = rho0 / solid the
// grains' density. Its hydrostatic part is the buoyancy -(rho_w / rho_g) g times the water's
// cover of the skeleton c_w (its volume around it over the soil's, every material of each, at
// most 1), which takes it to zero across a water table; the rest, -grad p_e / rho_g times c^2
// (c the cover of both fluids), comes from the excess p_e of the fluids' pressure over each
// one's hydrostatic, p_j + rho_j g . (x_i - x_j), its gradient corrected to be exact for a
// linear field: L^-1 sum_j V_j (p_e,j - pm) grad W_ij, pm their Shepard mean and L = sum_j V_j
// grad W_ij (x_j - xm)^T the moments about the centroid xm. The excess vanishes at a free
// water table, where the pore water's own pressure departs from hydrostatic over its surface
// rows. With the drag n^2 mu / K per unit volume on both, the skeleton thus carries the whole
// seepage force mu q / K in steady flow, and the pressure's work on it balances the pore
// fluid's storage of the skeleton's own compression (`continuity`).
fn pore_pressure_force(pi: Particle) -> vec2<f32> {
    let sup = support();
    var fluid = 0.0;
    var water = 0.0;
    var own = 0.0;
    var sum_pw = 0.0;
    var sum_rw = vec2<f32>(0.0);
    var sum_g = vec2<f32>(0.0);
    var sum_pg = vec2<f32>(0.0);
    var moments = vec4<f32>(0.0); // sum V grad W (x_j - x_i)^T: xx, xy, yx, yy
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
            if (phase_j != SOIL && !is_fluid(phase_j)) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2) {
                continue;
            }
            let rr = sqrt(r2);
            let vol = layer_volume(j, pj);
            let vw = vol * kernel_w(rr, sup.h, params.kernel_norm, params.kernel);
            if (phase_j == SOIL) {
                own += vw;
                continue;
            }
            fluid += vw;
            if (phase_j == WATER) {
                water += vw;
            }
            let p_e = pj.p + pj.rho * dot(params.gravity, r);
            sum_pw += vw * p_e;
            sum_rw -= vw * r;
            if (r2 > 0.0) {
                let g = vol * kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel) * r;
                sum_g += g;
                sum_pg += p_e * g;
                moments -= vec4<f32>(g.x * r.x, g.x * r.y, g.y * r.x, g.y * r.y);
            }
        }
    }
    if (fluid == 0.0) {
        return vec2<f32>(0.0);
    }
    let pm = sum_pw / fluid;
    let xm = sum_rw / fluid;
    let l = moments - vec4<f32>(sum_g.x * xm.x, sum_g.x * xm.y, sum_g.y * xm.x, sum_g.y * xm.y);
    let rhs = sum_pg - pm * sum_g;
    var grad = rhs;
    let det = l.x * l.w - l.y * l.z;
    let tr = l.x + l.w;
    if (det > MOMENT_DET_MIN * tr * tr) {
        grad = vec2<f32>(l.w * rhs.x - l.y * rhs.y, l.x * rhs.y - l.z * rhs.x) / det;
    }
    let mat = material(pi.tag);
    let cover = min(fluid / own, 1.0);
    let excess = cover * cover * mat.solid / mat.rho0;
    return -mat.buoyancy * min(water / own, 1.0) * params.gravity - excess * grad;
}

@compute @workgroup_size(WG)
fn soil_momentum(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || chunk_done()) {
        return;
    }
    let pi = particles[i];
    if (!is_moving(phase_of(pi.tag))) {
        return;
    }
    var acc = soil_acceleration(i, pi) + body_force(pi);
    if (params.drag > 0.0 && material(pi.tag).solid > 0.0) {
        acc += pore_pressure_force(pi);
    }
    rates[i].acc = acc;
}

@compute @workgroup_size(WG)
fn momentum(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    if (i >= dispatch.end || chunk_done()) {
        return;
    }
    let pi = particles[i];
    let phase_i = phase_of(pi.tag);
    if (!is_moving(phase_i)) {
        return;
    }
    let mat = material(pi.tag);
    let sup = support();
    let visc_coef = 2.0 * (-mat.alpha * mat.c0 * sup.h);
    let lam_coef = 2.0 * mat.viscosity / pi.rho;
    let p_over_rho2_i = pi.p / (pi.rho * pi.rho);
    let n_i = porosity(i);
    let vol_i = layer_volume(i, pi);
    let fluid_mass_i = pi.mass / n_i;
    var acc = vec2<f32>(0.0);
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
            if (!wall_j && !is_fluid(phase_j)) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let rr = sqrt(r2);
            let s = kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let grad = r * s;
            let v = pi.vel - pj.vel;
            let vol_j = layer_volume(j, pj);
            if (!wall_j && phase_j != phase_i) {
                // The other fluid (Hu & Adams 2006): (V_i^2 + V_j^2) / m_i times the pair's
                // density-weighted pressure (rho_j p_i + rho_i p_j) / (rho_i + rho_j) and
                // harmonic-mean viscosity 2 mu_i mu_j / (mu_i + mu_j); no artificial viscosity.
                // The pressure gains the interface repulsion epsilon (|p_i| + |p_j|) (Monaghan
                // & Rafiee 2013's term): each fluid's density only answers its own particles'
                // approach, so without it nothing stops the other fluid's closing in.
                let vv = (vol_i * vol_i + vol_j * vol_j) / fluid_mass_i;
                let p_ij = (pj.rho * pi.p + pi.rho * pj.p) / (pi.rho + pj.rho)
                    + params.interface_repulsion * (abs(pi.p) + abs(pj.p));
                let mu_j = mat.other_viscosity;
                let mu_sum = mat.viscosity + mu_j;
                var mu_ij = 0.0;
                if (mu_sum > 0.0) {
                    mu_ij = 2.0 * mat.viscosity * mu_j / mu_sum;
                }
                acc -= vv * p_ij * grad;
                acc += vv * mu_ij * (r2 * s) / (r2 + sup.eps) * central_velocity(v, r, r2, sup.eps);
                continue;
            }
            // A wall meets the fluid as the fluid at the wall's pressure: its density in i's
            // material (`wall_state` wrote the wall material's), with its own volume.
            var rho_j = pj.rho;
            var m_j = pj.mass / porosity(j);
            if (wall_j) {
                if (material_of(pi.tag) != params.wall_material) {
                    rho_j = eos_density(pj.p, mat);
                }
                m_j = rho_j * vol_j;
            }
            // Artificial viscosity, -alpha c0 mu / rho_mean with mu = h min(vr, 0) / (r^2 + eps):
            // approaching pairs only, without a branch. On a wall pair it takes the particle's
            // velocity along the wall's normal n only, vr = (v_i . n)(r . n): it damps the
            // approach to the wall, not the flow along it (that is the laminar term's). The
            // division 1 / ((r^2 + eps) (rho_i + rho_j)) serves it and the laminar term.
            let rho_sum = pi.rho + rho_j;
            let d = 1.0 / ((r2 + sup.eps) * rho_sum);
            var vr = dot(v, r);
            if (wall_j) {
                let nrm = rates[j].acc;
                vr = dot(pi.vel, nrm) * dot(r, nrm);
            }
            vr = min(vr, 0.0);
            let visc = visc_coef * vr * d;
            let p_over_rho2_j = pj.p / (rho_j * rho_j);
            acc -= m_j * (p_over_rho2_i + p_over_rho2_j + visc) * grad;
            // Laminar viscosity with Morris et al.'s (1997) weights and the central velocity:
            // m_j (mu_i + mu_j) (r . grad W) u_ij / (rho_i rho_j (r^2 + eps)) with r . grad W =
            // r^2 s and u_ij = `central_velocity`, written as V_j (2 mu / rho_i) r^2 s
            // (rho_i + rho_j) d; a wall carries the fluid's viscosity and the velocity
            // `wall_state` gave it (mirrored on a no-slip wall, reflected on a free-slip one).
            let lam = vol_j * lam_coef * (r2 * s) * rho_sum * d;
            acc += lam * central_velocity(v, r, r2, sup.eps);
        }
    }
    rates[i].acc = acc + body_force(pi);
}
