// Health of the state at a check interval, never per step: total energy (kinetic, potential,
// elastic: Tait for fluids, strain energy for soil), top speed, the lowest-indexed bad
// particle (non-finite state or stress, or outside the domain) and the particles removed. Each workgroup reduces
// its particles to a partial; one workgroup reduces the partials into `health`, the only thing
// the host reads (16 bytes).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read> particles: array<Particle>;
@group(0) @binding(15) var<storage, read_write> health_partials: array<Health>;
@group(0) @binding(2) var<storage, read_write> health: Health;
@group(0) @binding(6) var<storage, read> soil: array<Soil>;

var<workgroup> energy_sum: array<f32, WG>;
var<workgroup> speed_max: array<f32, WG>;
var<workgroup> bad_min: array<u32, WG>;
var<workgroup> removed_sum: array<u32, WG>;

// Bit test, so no compiler may assume the value finite and fold the check away.
fn finite(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7f800000u) != 0x7f800000u;
}

// Tait elastic energy per unit mass, B / rho0 (x^6 / 6 + 1 / x - 7 / 6), x = rho / rho0, written
// as (x - 1)^2 P(x) / (6 x) so that it does not cancel in f32 near rest.
fn tait_energy(rho: f32, m: MaterialParams) -> f32 {
    let x = rho / m.rho0;
    let d = x - 1.0;
    let poly = ((((x + 2.0) * x + 3.0) * x + 4.0) * x + 5.0) * x + 6.0;
    return m.stiffness / m.rho0 * d * d * poly / (6.0 * x);
}

// Elastic strain energy per unit mass of a soil stress, (p^2 / (2 K) + J2 / (2 G)) / rho.
fn soil_energy(s: vec4<f32>, rho: f32, m: MaterialParams) -> f32 {
    let mean = (s.x + s.y + s.w) / 3.0;
    let dx = s.x - mean;
    let dy = s.y - mean;
    let dz = s.w - mean;
    let j2 = 0.5 * (dx * dx + dy * dy + dz * dz) + s.z * s.z;
    return (mean * mean / (2.0 * m.bulk) + j2 / (2.0 * m.shear)) / rho;
}

// 8 * i + what is wrong with particle i, or HEALTHY.
fn particle_bad(i: u32, p: Particle) -> u32 {
    var code = 0u;
    if (!(finite(p.pos.x) && finite(p.pos.y))) {
        code = BAD_POSITION;
    } else if (!(finite(p.vel.x) && finite(p.vel.y))) {
        code = BAD_VELOCITY;
    } else if (!finite(p.rho) || !(p.rho > 0.0)) {
        code = BAD_DENSITY;
    } else if (!finite(p.p)) {
        code = BAD_PRESSURE;
    } else if (any(p.pos < params.grid_origin) || any(p.pos > params.domain_max)) {
        code = BAD_OUTSIDE;
    } else if (phase_of(p.tag) == SOIL) {
        let s = soil[i].stress;
        if (!(finite(s.x) && finite(s.y) && finite(s.z) && finite(s.w))) {
            code = BAD_STRESS;
        }
    }
    if (code == 0u) {
        return HEALTHY;
    }
    return 8u * i + code;
}

fn reduce(lid: u32) {
    for (var off = WG / 2u; off > 0u; off = off / 2u) {
        workgroupBarrier();
        if (lid < off) {
            energy_sum[lid] = energy_sum[lid] + energy_sum[lid + off];
            speed_max[lid] = max(speed_max[lid], speed_max[lid + off]);
            bad_min[lid] = min(bad_min[lid], bad_min[lid + off]);
            removed_sum[lid] = removed_sum[lid] + removed_sum[lid + off];
        }
    }
    workgroupBarrier();
}

@compute @workgroup_size(WG)
fn health_partial(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let i = dispatch_index(gid, nwg);
    var energy = 0.0;
    var speed = 0.0;
    var bad = HEALTHY;
    var removed = 0u;
    if (i < dispatch.end) {
        let p = particles[i];
        let phase = phase_of(p.tag);
        if (phase == REMOVED) {
            removed = 1u;
        } else if (!is_wall(phase)) {
            bad = particle_bad(i, p);
            if (bad == HEALTHY) {
                let m = material(p.tag);
                let v2 = dot(p.vel, p.vel);
                let height = p.pos - params.grid_origin;
                var elastic = 0.0;
                if (phase == SOIL) {
                    elastic = soil_energy(soil[i].stress, p.rho, m);
                } else {
                    elastic = tait_energy(p.rho, m);
                }
                energy = p.mass * (0.5 * v2 - dot(params.gravity, height) + elastic);
                speed = sqrt(v2);
            }
        }
    }
    energy_sum[lid] = energy;
    speed_max[lid] = speed;
    bad_min[lid] = bad;
    removed_sum[lid] = removed;
    reduce(lid);
    if (lid == 0u) {
        let partial = Health(energy_sum[0], speed_max[0], bad_min[0], removed_sum[0]);
        health_partials[wid.x + wid.y * nwg.x] = partial;
    }
}

@compute @workgroup_size(WG)
fn health_final(@builtin(local_invocation_index) lid: u32) {
    var energy = 0.0;
    var speed = 0.0;
    var bad = HEALTHY;
    var removed = 0u;
    for (var k = lid; k < params.n_partials; k += WG) {
        let h = health_partials[k];
        energy += h.energy;
        speed = max(speed, h.max_speed);
        bad = min(bad, h.bad);
        removed += h.removed;
    }
    energy_sum[lid] = energy;
    speed_max[lid] = speed;
    bad_min[lid] = bad;
    removed_sum[lid] = removed;
    reduce(lid);
    if (lid == 0u) {
        health = Health(energy_sum[0], speed_max[0], bad_min[0], removed_sum[0]);
    }
}
