//! CPU twin of `shaders/health.wgsl`: energy, top speed and the first bad particle, reduced in
//! the same tree order as the GPU's workgroups so both backends give the same sums.

use super::State;
use crate::kernel::dot;
use crate::physics::energy::{soil_energy, tait_energy};
use crate::state::{
    BAD_DENSITY, BAD_OUTSIDE, BAD_POSITION, BAD_PRESSURE, BAD_STRESS, BAD_VELOCITY, HEALTHY,
    Health, Params, Particle, REMOVED, SOIL, Soil, WORKGROUP, is_wall,
};

const WG: usize = WORKGROUP as usize;

fn particle_bad(params: &Params, i: usize, p: &Particle, soil: &[Soil]) -> u32 {
    let code = if !(p.pos[0].is_finite() && p.pos[1].is_finite()) {
        BAD_POSITION
    } else if !(p.vel[0].is_finite() && p.vel[1].is_finite()) {
        BAD_VELOCITY
    } else if !(p.rho.is_finite() && p.rho > 0.0) {
        BAD_DENSITY
    } else if !p.p.is_finite() {
        BAD_PRESSURE
    } else if (0..2).any(|k| p.pos[k] < params.grid_origin[k] || p.pos[k] > params.domain_max[k]) {
        BAD_OUTSIDE
    } else if p.phase() == SOIL && !soil[i].stress.iter().all(|s| s.is_finite()) {
        BAD_STRESS
    } else {
        return HEALTHY;
    };
    8 * i as u32 + code
}

/// The workgroup tree: lanes combined at offsets 32, 16, ..., 1.
fn reduce(lanes: &mut [Health; WG]) -> Health {
    let mut off = WG / 2;
    while off > 0 {
        for l in 0..off {
            let o = lanes[l + off];
            let a = &mut lanes[l];
            a.energy += o.energy;
            a.max_speed = a.max_speed.max(o.max_speed);
            a.bad = a.bad.min(o.bad);
            a.removed += o.removed;
        }
        off /= 2;
    }
    lanes[0]
}

fn empty() -> Health {
    Health {
        bad: HEALTHY,
        ..Health::default()
    }
}

/// One partial per workgroup of the moving particles.
pub fn health_partial(s: &mut State) {
    let b = &mut s.buf;
    let (params, particles, soil) = (&b.params, &b.particles, &b.soil);
    let span = b.dispatch.range();
    for (g, out) in b.health_partials.iter_mut().enumerate() {
        let mut lanes = [empty(); WG];
        for (l, lane) in lanes.iter_mut().enumerate() {
            let i = span.start + g * WG + l;
            if i >= span.end || is_wall(particles[i].phase()) {
                continue;
            }
            if particles[i].phase() == REMOVED {
                lane.removed = 1;
                continue;
            }
            let p = &particles[i];
            lane.bad = particle_bad(params, i, p, soil);
            if lane.bad == HEALTHY {
                let m = &params.materials[p.material() as usize];
                let v2 = dot(p.vel, p.vel);
                let height = [
                    p.pos[0] - params.grid_origin[0],
                    p.pos[1] - params.grid_origin[1],
                ];
                let elastic = if p.phase() == SOIL {
                    soil_energy(soil[i].stress, p.rho, m)
                } else {
                    tait_energy(p.rho, m)
                };
                lane.energy = p.mass * (0.5 * v2 - dot(params.gravity, height) + elastic);
                lane.max_speed = v2.sqrt();
            }
        }
        *out = reduce(&mut lanes);
    }
}

/// Reduces the partials into one `Health` (lane k takes partials k, k + 64, ...).
pub fn health_final(s: &mut State) {
    let b = &mut s.buf;
    let (params, health_partials) = (&b.params, &b.health_partials);
    let mut lanes = [empty(); WG];
    for (l, lane) in lanes.iter_mut().enumerate() {
        for h in health_partials[..params.n_partials as usize]
            .iter()
            .skip(l)
            .step_by(WG)
        {
            lane.energy += h.energy;
            lane.max_speed = lane.max_speed.max(h.max_speed);
            lane.bad = lane.bad.min(h.bad);
            lane.removed += h.removed;
        }
    }
    b.health = reduce(&mut lanes);
}
