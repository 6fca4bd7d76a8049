//! CPU twin of `shaders/integrate.wgsl`: leap-frog kick and drift (positions compensated).

use rayon::prelude::*;

use crate::kernel::eos_pressure;
use crate::state::{Control, Params, Particle, Rate, SOIL, Soil, is_wall};

/// v(n+1/2) = v(n-1/2) + a dt for every moving particle.
pub fn kick(params: &Params, control: &Control, particles: &mut [Particle], rates: &[Rate]) {
    let dt = control.dt;
    if dt == 0.0 {
        return;
    }
    let n = params.n_particles as usize;
    particles[..n]
        .par_iter_mut()
        .zip(rates.par_iter())
        .for_each(|(p, rate)| {
            if is_wall(p.phase) {
                return;
            }
            for k in 0..2 {
                p.vel[k] += rate.acc[k] * dt;
            }
        });
}

/// x += v dt, rho += drho dt and the pressure from the equation of state (soil: its mean
/// pressure). The position update is compensated (Fast2Sum): `pos_carry` keeps the part of
/// each step's displacement that f32 positions could not take, and adds it to the next, so a
/// slow quasi-static motion below the positions' resolution per step still accumulates.
pub fn drift(
    params: &Params,
    control: &Control,
    particles: &mut [Particle],
    rates: &[Rate],
    soil: &[Soil],
    pos_carry: &mut [[f32; 2]],
) {
    let dt = control.dt;
    if dt == 0.0 {
        return;
    }
    particles
        .par_iter_mut()
        .zip(rates.par_iter())
        .zip(pos_carry.par_iter_mut())
        .enumerate()
        .for_each(|(i, ((p, rate), carry))| {
            if is_wall(p.phase) {
                return;
            }
            for ((pos, v), c) in p.pos.iter_mut().zip(p.vel).zip(carry.iter_mut()) {
                let d = v * dt + *c;
                let x = f32::from_bits((*pos + d).to_bits() ^ params.opaque_zero);
                *c = d - (x - *pos);
                *pos = x;
            }
            p.rho += rate.drho * dt;
            p.p = if p.phase == SOIL {
                soil[i].mean_pressure()
            } else {
                eos_pressure(p.rho, &params.materials[p.phase as usize])
            };
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A displacement per step far below half an f32 ULP of the position still accumulates.
    #[test]
    fn slow_drift_below_the_position_resolution_accumulates() {
        let params = Params {
            n_particles: 1,
            ..Default::default()
        };
        let control = Control {
            dt: 1e-5,
            ..Default::default()
        };
        // ULP of 0.2 is 1.5e-8; each step moves 1e-9.
        let mut ps = [Particle {
            pos: [0.2, 0.2],
            vel: [1e-4, -1e-4],
            rho: 1000.0,
            mass: 1.0,
            ..Default::default()
        }];
        let mut carry = [[0.0f32; 2]];
        for _ in 0..10_000 {
            drift(
                &params,
                &control,
                &mut ps,
                &[Rate::default()],
                &[],
                &mut carry,
            );
        }
        let moved = [
            ps[0].pos[0] as f64 - 0.2f32 as f64,
            ps[0].pos[1] as f64 - 0.2f32 as f64,
        ];
        assert!(
            (moved[0] - 1e-5).abs() < 2e-8 && (moved[1] + 1e-5).abs() < 2e-8,
            "{moved:?}"
        );
    }
}
