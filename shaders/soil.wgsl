// Soil stress update (Bui et al. 2008), once per step after the kick, like the continuity
// pass: the velocity gradient from v(n+1/2) at x(n), the Jaumann-rate elastic trial stress
// (plane strain, sigma_zz kept), the Drucker-Prager return (tension cut-off, then back to the
// yield surface), and the artificial stress of the new state. Each particle writes only its own
// record; neighbours are read from `particles` (and no-slip walls' soil velocity from `soil`).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read> particles: array<Particle>;
@group(0) @binding(9) var<storage, read> cell_count: array<u32>;
@group(0) @binding(10) var<storage, read> cell_start: array<u32>;
@group(0) @binding(12) var<storage, read> sorted: array<u32>;
@group(0) @binding(6) var<storage, read_write> soil: array<Soil>;
@group(0) @binding(20) var<storage, read> pore: array<Pore>;

struct Returned {
    stress: vec4<f32>,
    // Plastic multiplier of the return (0 when the trial state is elastic).
    dlambda: f32,
}

// Drucker-Prager f = sqrt(J2) + alpha_phi I1 - k_c <= 0 (tension positive). A trial state past
// the apex first has its mean stress shifted back to the apex (Bui's tension cut-off); a state
// outside the cone then returns along the plastic potential g = sqrt(J2) + alpha_psi I1:
// dlambda = f / (G + 9 K alpha_phi alpha_psi), the deviator scaled by 1 - G dlambda / sqrt(J2)
// and I1 lowered by 9 K alpha_psi dlambda. With alpha_psi = 0 this is Bui's scaling of the
// deviator by (k_c - alpha_phi I1) / sqrt(J2); a return that would cross the apex ends on it.
fn return_mapping(trial: vec4<f32>, m: MaterialParams) -> Returned {
    var sxx = trial.x;
    var syy = trial.y;
    let sxy = trial.z;
    var szz = trial.w;
    var i1 = sxx + syy + szz;
    if (m.alpha_phi > 0.0 && m.alpha_phi * i1 - m.k_c > 0.0) {
        let apex = m.k_c / m.alpha_phi;
        let shift = (i1 - apex) / 3.0;
        sxx = sxx - shift;
        syy = syy - shift;
        szz = szz - shift;
        i1 = apex;
    }
    let mean = i1 / 3.0;
    let dx = sxx - mean;
    let dy = syy - mean;
    let dz = szz - mean;
    let q = sqrt(0.5 * (dx * dx + dy * dy + dz * dz) + sxy * sxy);
    let f = q + m.alpha_phi * i1 - m.k_c;
    if (!(f > 0.0)) {
        return Returned(vec4<f32>(sxx, syy, sxy, szz), 0.0);
    }
    var dlambda = f / (m.shear + 9.0 * m.bulk * m.alpha_phi * m.alpha_psi);
    var scale = 0.0;
    var i1_new = m.k_c / max(m.alpha_phi, 1e-30);
    if (m.shear * dlambda < q) {
        scale = 1.0 - m.shear * dlambda / q;
        i1_new = i1 - 9.0 * m.bulk * m.alpha_psi * dlambda;
    } else {
        dlambda = q / m.shear;
    }
    let mean_new = i1_new / 3.0;
    return Returned(
        vec4<f32>(mean_new + scale * dx, mean_new + scale * dy, scale * sxy, mean_new + scale * dz),
        dlambda,
    );
}

// Elastic trial over dt from the velocity gradient l = (dvx/dx, dvx/dy, dvy/dx, dvy/dy):
// Jaumann rate sigma w^T + w sigma plus Hooke, lambda tr(e) I + 2 G e, with e_zz = 0.
fn elastic_trial(s: vec4<f32>, l: vec4<f32>, dt: f32, m: MaterialParams) -> vec4<f32> {
    let exx = l.x;
    let eyy = l.w;
    let exy = 0.5 * (l.y + l.z);
    let spin = 0.5 * (l.y - l.z);
    let tr = exx + eyy;
    let g2 = 2.0 * m.shear;
    let lame = m.bulk - g2 / 3.0;
    let rxx = 2.0 * s.z * spin + g2 * exx + lame * tr;
    let ryy = -2.0 * s.z * spin + g2 * eyy + lame * tr;
    let rxy = spin * (s.y - s.x) + g2 * exy;
    let rzz = lame * tr;
    return vec4<f32>(s.x + dt * rxx, s.y + dt * ryy, s.z + dt * rxy, s.w + dt * rzz);
}

// Artificial stress R / rho^2 against the tensile instability (Gray, Monaghan & Swift 2001):
// -eps sigma_k / rho^2 for each tensile principal stress sigma_k, rotated back to x, y.
fn artificial_stress(s: vec4<f32>, rho: f32, eps: f32) -> vec3<f32> {
    if (eps == 0.0) {
        return vec3<f32>(0.0);
    }
    let centre = 0.5 * (s.x + s.y);
    let half = 0.5 * (s.x - s.y);
    let radius = sqrt(half * half + s.z * s.z);
    var cos2 = 1.0;
    var sin2 = 0.0;
    if (radius > 0.0) {
        cos2 = half / radius;
        sin2 = s.z / radius;
    }
    let k = -eps / (rho * rho);
    let r1 = k * max(centre + radius, 0.0);
    let r2 = k * max(centre - radius, 0.0);
    let cc = 0.5 * (1.0 + cos2);
    let ss = 0.5 * (1.0 - cos2);
    return vec3<f32>(r1 * cc + r2 * ss, r1 * ss + r2 * cc, (r1 - r2) * 0.5 * sin2);
}

// Smallest det B of a corrected gradient (twin: MIN_MOMENT_DET).
const MIN_MOMENT_DET: f32 = 0.1;

// l B^-1 with the moment matrix B (Randles & Libersky 1996): first-order consistent, exact for
// linear velocity fields at free surfaces and walls too. Row-major 2x2 matrices in vec4s.
fn corrected_gradient(l: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    let det = b.x * b.w - b.y * b.z;
    if (!(abs(det) > MIN_MOMENT_DET)) {
        return l;
    }
    let inv = vec4<f32>(b.w / det, -b.y / det, -b.z / det, b.x / det);
    return vec4<f32>(
        l.x * inv.x + l.y * inv.z,
        l.x * inv.y + l.y * inv.w,
        l.z * inv.x + l.w * inv.z,
        l.z * inv.y + l.w * inv.w,
    );
}

@compute @workgroup_size(WG)
fn soil_stress(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    let dt = control.dt;
    if (i >= dispatch.end || dt == 0.0) {
        return;
    }
    let pi = particles[i];
    if (!is_moving(phase_of(pi.tag))) {
        return;
    }
    // Its own material's model; the velocity gradient over every soil material (a bonded
    // interface).
    let m = material(pi.tag);
    let sup = support();
    // Velocity gradient sum_j V_j (v_j - v_i) (x) grad_i W_ij, walls with their mirrored soil
    // velocity, and the moment matrix B = sum_j V_j (x_j - x_i) (x) grad_i W_ij that corrects it.
    var l = vec4<f32>(0.0);
    var b = vec4<f32>(0.0);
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
            var vj = pj.vel;
            let phase_j = phase_of(pj.tag);
            if (is_wall(phase_j)) {
                vj = soil[j].wall_vel;
            } else if (phase_j != SOIL) {
                continue;
            }
            let r = pi.pos - pj.pos;
            let r2 = dot(r, r);
            if (r2 >= sup.support2 || r2 == 0.0) {
                continue;
            }
            let rr = sqrt(r2);
            let grad = r * kernel_grad(rr, 1.0 / rr, sup.inv_h, sup.norm_h, params.kernel);
            let dv = (vj - pi.vel) * (pj.mass / pj.rho);
            l += vec4<f32>(dv.x * grad.x, dv.x * grad.y, dv.y * grad.x, dv.y * grad.y);
            let dr = -r * (pj.mass / pj.rho);
            b += vec4<f32>(dr.x * grad.x, dr.x * grad.y, dr.y * grad.x, dr.y * grad.y);
        }
    }
    l = corrected_gradient(l, b);
    var rec = soil[i];
    let ret = return_mapping(elastic_trial(rec.stress, l, dt, m), m);
    rec.stress = ret.stress;
    rec.plastic_strain = rec.plastic_strain + ret.dlambda / sqrt(3.0);
    rec.art = artificial_stress(ret.stress, pi.rho, m.art_stress);
    let shear = vec2<f32>(l.x - l.w, l.y + l.z);
    rec.shear_rate = sqrt(dot(shear, shear));
    soil[i] = rec;
}
