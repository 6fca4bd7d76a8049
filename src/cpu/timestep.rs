//! CPU twin of `shaders/timestep.wgsl`: CFL and force limits reduced to one step size.

use rayon::prelude::*;

use super::State;
use crate::state::{MAX_MATERIALS, Params, Particle, Rate, WORKGROUP, is_moving};

/// Particles per partial: one workgroup.
const DT_GROUP: usize = WORKGROUP as usize;
const BIG: f32 = 1e30;

/// Minimum step limit of each workgroup of the moving particles: the WGSL pass's per-particle
/// min(cfl h / (c0 + |v|), 0.25 sqrt(h / |a|)), reduced without a root or a division per
/// particle. Both limits are non-increasing in |v|^2 and |a|^2, and every f32 operation in
/// them is correctly rounded and monotone, so the minimum over particles is, bit for bit, the
/// limit at the largest |v|^2 of each material and the largest |a|^2.
pub fn dt_partial(s: &mut State) {
    let b = &mut s.buf;
    let span = b.dispatch.range();
    partials_of(
        &b.params,
        &b.particles[span.clone()],
        &b.rates[span],
        &mut b.dt_partials,
    );
}

/// The partials of `dt_partial` over `particles`, `DT_GROUP` to a partial.
fn partials_of(params: &Params, particles: &[Particle], rates: &[Rate], dt_partials: &mut [f32]) {
    let h = params.h;
    dt_partials.par_iter_mut().enumerate().for_each(|(g, out)| {
        let lo = (g * DT_GROUP).min(particles.len());
        let hi = ((g + 1) * DT_GROUP).min(particles.len());
        // -1: no particle of the material. f32::max skips a NaN |v|^2 as f32::min skips the
        // NaN limit it gives.
        let mut v2_max = [-1.0f32; MAX_MATERIALS];
        let mut a2_max = 0.0f32;
        for (p, rate) in particles[lo..hi].iter().zip(&rates[lo..hi]) {
            // Walls and removed particles set no limit (a range of moving particles holds no
            // walls).
            if !is_moving(p.phase()) {
                continue;
            }
            let v2 = p.vel[0] * p.vel[0] + p.vel[1] * p.vel[1];
            let max = &mut v2_max[p.material() as usize];
            *max = max.max(v2);
            a2_max = a2_max.max(rate.acc[0] * rate.acc[0] + rate.acc[1] * rate.acc[1]);
        }
        let mut dt = BIG;
        for (mat, &v2) in params.materials.iter().zip(&v2_max) {
            if v2 >= 0.0 {
                dt = dt.min(params.cfl * h / (mat.c0 + v2.sqrt()));
            }
        }
        let a = a2_max.sqrt();
        if a > 0.0 {
            dt = dt.min(0.25 * (h / a).sqrt());
        }
        *out = dt;
    });
}

/// Reduces the partials, clamps the step to the chunk's target time and advances the clock.
pub fn dt_final(s: &mut State) {
    let b = &mut s.buf;
    let (params, control, dt_partials) = (&b.params, &mut b.control, &b.dt_partials);
    let mut dt = dt_partials[..params.n_partials as usize]
        .iter()
        .copied()
        .fold(BIG, f32::min);
    if dt >= BIG {
        dt = params.cfl * params.h / params.materials[params.wall_material as usize].c0;
    }
    dt = dt.min(params.dt_limit);
    if control.done() {
        dt = 0.0;
    } else {
        let remaining = control.target - control.elapsed;
        // A NaN step also ends the chunk: the chunk ends and the host's checks see it.
        if dt.is_nan() || dt >= remaining {
            dt = remaining;
            control.elapsed = control.target;
        } else {
            control.elapsed += dt;
        }
        control.step += 1;
    }
    control.dt = dt;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::{AIR, SOIL, WALL_NO_SLIP, WATER, is_wall, tag_of};

    /// The WGSL pass's limit of one particle.
    fn particle_dt(params: &Params, p: &Particle, rate: &Rate) -> f32 {
        if is_wall(p.phase()) {
            return BIG;
        }
        let h = params.h;
        let c0 = params.materials[p.material() as usize].c0;
        let speed = (p.vel[0] * p.vel[0] + p.vel[1] * p.vel[1]).sqrt();
        let mut dt = params.cfl * h / (c0 + speed);
        let a = (rate.acc[0] * rate.acc[0] + rate.acc[1] * rate.acc[1]).sqrt();
        if a > 0.0 {
            dt = dt.min(0.25 * (h / a).sqrt());
        }
        dt
    }

    /// The reduction over squared magnitudes gives the per-particle minimum bit for bit, for
    /// mixed materials, walls, particles at rest and groups of walls only.
    #[test]
    fn partials_equal_the_per_particle_minimum() {
        let mut params = Params {
            h: 0.013,
            cfl: 0.2,
            ..Default::default()
        };
        // Two soils (ids 0 and 3), a water and an air.
        for (m, c0) in [(0, 300.0), (1, 40.0), (2, 55.0), (3, 120.0)] {
            params.materials[m].c0 = c0;
        }
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let n = 50 * DT_GROUP + 17;
        let mut particles = vec![Particle::default(); n];
        let mut rates = vec![Rate::default(); n];
        for (i, (p, r)) in particles.iter_mut().zip(rates.iter_mut()).enumerate() {
            let group = i / DT_GROUP;
            p.tag = match (group % 7, (next() * 5.0) as u32) {
                (0, _) => WALL_NO_SLIP,
                (_, 0) => tag_of(WATER, 1),
                (_, 1) => tag_of(SOIL, 0),
                (_, 2) => tag_of(AIR, 2),
                (_, 3) => tag_of(SOIL, 3),
                _ => WALL_NO_SLIP,
            };
            let scale = 10f32.powi((next() * 8.0) as i32 - 4);
            p.vel = [scale * (next() - 0.5), scale * (next() - 0.5)];
            if group % 5 != 1 {
                r.acc = [1e3 * scale * (next() - 0.5), 1e3 * scale * (next() - 0.5)];
            }
        }
        // A NaN velocity (the health check's business) is skipped, as its NaN limit is.
        particles[3 * DT_GROUP + 5].vel[0] = f32::NAN;
        particles[3 * DT_GROUP + 5].tag = tag_of(WATER, 1);
        let mut partials = vec![0.0f32; n.div_ceil(DT_GROUP)];
        partials_of(&params, &particles, &rates, &mut partials);
        for (g, &got) in partials.iter().enumerate() {
            let range = g * DT_GROUP..((g + 1) * DT_GROUP).min(n);
            let want = range
                .map(|i| particle_dt(&params, &particles[i], &rates[i]))
                .fold(BIG, f32::min);
            assert_eq!(got.to_bits(), want.to_bits(), "group {g}: {got} vs {want}");
        }
        assert!(partials.contains(&BIG) && partials.iter().any(|&d| d < BIG));
    }
}
