// Time step on the GPU: each workgroup reduces the CFL and force limits of its particles to one
// partial; one workgroup then reduces the partials, takes the viscous limit of the scene's
// materials, clamps the step to the host chunk's target time and advances the clock. Nothing is
// read back.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read_write> control: Control;
@group(0) @binding(4) var<storage, read> particles: array<Particle>;
@group(0) @binding(5) var<storage, read> rates: array<Rate>;
@group(0) @binding(14) var<storage, read_write> dt_partials: array<f32>;

const BIG: f32 = 1e30;

var<workgroup> mins: array<f32, WG>;

fn particle_dt(i: u32) -> f32 {
    let pi = particles[i];
    if (!is_moving(phase_of(pi.tag))) {
        return BIG;
    }
    let h = params.h;
    let c0 = material(pi.tag).c0;
    var dt = params.cfl * h / (c0 + length(pi.vel));
    let a = length(rates[i].acc);
    if (a > 0.0) {
        dt = min(dt, 0.25 * sqrt(h / a));
    }
    return dt;
}

fn reduce_min(lid: u32) {
    for (var off = WG / 2u; off > 0u; off = off / 2u) {
        workgroupBarrier();
        if (lid < off) {
            mins[lid] = min(mins[lid], mins[lid + off]);
        }
    }
    workgroupBarrier();
}

@compute @workgroup_size(WG)
fn dt_partial(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let i = dispatch_index(gid, nwg);
    var dt = BIG;
    if (i < dispatch.end) {
        dt = particle_dt(i);
    }
    mins[lid] = dt;
    reduce_min(lid);
    if (lid == 0u) {
        dt_partials[wid.x + wid.y * nwg.x] = mins[0];
    }
}

@compute @workgroup_size(WG)
fn dt_final(@builtin(local_invocation_index) lid: u32) {
    var dt = BIG;
    for (var k = lid; k < params.n_partials; k += WG) {
        dt = min(dt, dt_partials[k]);
    }
    mins[lid] = dt;
    reduce_min(lid);
    if (lid == 0u) {
        var step_dt = mins[0];
        if (step_dt >= BIG) {
            step_dt = params.cfl * params.h / params.materials[params.wall_material].c0;
        }
        step_dt = min(step_dt, params.dt_limit);
        if (chunk_done()) {
            step_dt = 0.0;
        } else {
            let remaining = control.target_time - control.elapsed;
            // `!(dt < remaining)` also catches a NaN step: the chunk ends and the host's checks see it.
            if (!(step_dt < remaining)) {
                step_dt = remaining;
                control.elapsed = control.target_time;
            } else {
                control.elapsed = control.elapsed + step_dt;
            }
            control.step = control.step + 1u;
        }
        control.dt = step_dt;
    }
}
