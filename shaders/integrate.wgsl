// Leap-frog (kick-drift) with the step the GPU chose: `kick` sets v(n+1/2) = v(n-1/2) + a dt
// before the continuity pass; `drift` then moves x += v(n+1/2) dt, rho += drho dt and updates
// the pressure from the equation of state (soil: the mean pressure of its stress, which the
// soil pass has already advanced). Both run over the moving particles; walls do not move. The
// position and density updates are compensated (Fast2Sum): `carry` keeps what f32 could not
// take of a step's displacement and density change and adds it to the next, so slow
// quasi-static motions and drainage below their resolution still accumulate. A
// particle that leaves the domain (an open side) is removed: phase REMOVED, at rest.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<uniform> dispatch: Dispatch;
@group(0) @binding(1) var<storage, read> control: Control;
@group(0) @binding(4) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(5) var<storage, read> rates: array<Rate>;
@group(0) @binding(6) var<storage, read> soil: array<Soil>;
@group(0) @binding(7) var<storage, read_write> carry: array<Carry>;

@compute @workgroup_size(WG)
fn kick(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    let dt = control.dt;
    if (i >= dispatch.end || dt == 0.0) {
        return;
    }
    let tag = particles[i].tag;
    if (!is_moving(phase_of(tag))) {
        return;
    }
    // A rigid skeleton stays at rest.
    if (material(tag).rigid > 0.0) {
        return;
    }
    particles[i].vel = particles[i].vel + rates[i].acc * dt;
}

@compute @workgroup_size(WG)
fn drift(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = dispatch_index(gid, nwg);
    let dt = control.dt;
    if (i >= dispatch.end || dt == 0.0) {
        return;
    }
    var p = particles[i];
    if (!is_moving(phase_of(p.tag))) {
        return;
    }
    var c = carry[i];
    let d = p.vel * dt + c.pos;
    // The XOR with a runtime zero hides from the compiler that x - pos is d.
    let x = bitcast<vec2<f32>>(bitcast<vec2<u32>>(p.pos + d) ^ vec2<u32>(params.opaque_zero));
    c.pos = d - (x - p.pos);
    p.pos = x;
    // Out through an open side: removed (the health check counts it). Through a closed side
    // (a wall along it) it stays, and the health check stops the run.
    let low = x < params.grid_origin;
    let high = x > params.domain_max;
    let exits = select(0u, OPEN_LEFT, low.x) | select(0u, OPEN_RIGHT, high.x)
        | select(0u, OPEN_BOTTOM, low.y) | select(0u, OPEN_TOP, high.y);
    if ((exits & params.open_sides) != 0u) {
        // It keeps its material id.
        p.tag = (p.tag & ~PHASE_MASK) | REMOVED;
        p.vel = vec2<f32>(0.0);
        particles[i] = p;
        carry[i] = c;
        return;
    }
    let dr = rates[i].drho * dt + c.rho;
    let rho = bitcast<f32>(bitcast<u32>(p.rho + dr) ^ params.opaque_zero);
    c.rho = dr - (rho - p.rho);
    p.rho = rho;
    carry[i] = c;
    if (phase_of(p.tag) == SOIL) {
        let s = soil[i].stress;
        p.p = -(s.x + s.y + s.w) / 3.0;
    } else {
        p.p = eos_pressure(p.rho, material(p.tag));
    }
    particles[i] = p;
}
