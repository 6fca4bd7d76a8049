//! CPU twin of `shaders/integrate.wgsl`: leap-frog kick and drift (positions and density
//! compensated).

use rayon::prelude::*;

use super::State;
use crate::kernel::eos_pressure;
use crate::state::{
    OPEN_BOTTOM, OPEN_LEFT, OPEN_RIGHT, OPEN_TOP, PHASE_MASK, REMOVED, SOIL, is_moving,
};

/// v(n+1/2) = v(n-1/2) + a dt for every moving particle.
pub fn kick(s: &mut State) {
    let b = &mut s.buf;
    let dt = b.control.dt;
    if dt == 0.0 {
        return;
    }
    let span = b.dispatch.range();
    let materials = &b.params.materials;
    b.particles[span.clone()]
        .par_iter_mut()
        .zip(b.rates[span].par_iter())
        .for_each(|(p, rate)| {
            // A rigid skeleton stays at rest.
            if !is_moving(p.phase()) || materials[p.material() as usize].rigid > 0.0 {
                return;
            }
            for k in 0..2 {
                p.vel[k] += rate.acc[k] * dt;
            }
        });
}

/// x += v dt, rho += drho dt and the pressure from the equation of state (soil: its mean
/// pressure). Both updates are compensated (Fast2Sum): `carry` keeps the part of each step's
/// displacement and density change that f32 could not take, and adds it to the next, so a slow
/// quasi-static motion or drainage below the resolution per step still accumulates. A
/// particle that leaves the domain is removed: phase `REMOVED` (its material id kept), at rest.
pub fn drift(s: &mut State) {
    let b = &mut s.buf;
    let dt = b.control.dt;
    if dt == 0.0 {
        return;
    }
    let (params, soil) = (&b.params, &b.soil);
    let span = b.dispatch.range();
    let start = span.start;
    b.particles[span.clone()]
        .par_iter_mut()
        .zip(b.rates[span.clone()].par_iter())
        .zip(b.carry[span].par_iter_mut())
        .enumerate()
        .for_each(|(k, ((p, rate), carry))| {
            if !is_moving(p.phase()) {
                return;
            }
            // The XOR with a runtime zero keeps the GPU twin's compiler from folding the
            // compensation away; here it is a plain no-op.
            let add = |v: &mut f32, d: f32, c: &mut f32| {
                let d = d + *c;
                let x = f32::from_bits((*v + d).to_bits() ^ params.opaque_zero);
                *c = d - (x - *v);
                *v = x;
            };
            for k in 0..2 {
                add(&mut p.pos[k], p.vel[k] * dt, &mut carry.pos[k]);
            }
            // Out through an open side: removed (the health check counts it). Through a closed
            // side (a wall along it) it stays, and the health check stops the run.
            let (lo, hi) = (params.grid_origin, params.domain_max);
            let side = |out: bool, bit: u32| if out { bit } else { 0 };
            let exits = side(p.pos[0] < lo[0], OPEN_LEFT)
                | side(p.pos[0] > hi[0], OPEN_RIGHT)
                | side(p.pos[1] < lo[1], OPEN_BOTTOM)
                | side(p.pos[1] > hi[1], OPEN_TOP);
            if exits & params.open_sides != 0 {
                p.tag = (p.tag & !PHASE_MASK) | REMOVED;
                p.vel = [0.0; 2];
                return;
            }
            add(&mut p.rho, rate.drho * dt, &mut carry.rho);
            p.p = if p.phase() == SOIL {
                soil[start + k].mean_pressure()
            } else {
                eos_pressure(
                    p.rho,
                    &params.materials[p.material() as usize],
                    params.background_pressure,
                )
            };
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::buffers::{Buffers, Sizes};
    use crate::cpu::lanes::CellView;
    use crate::state::Particle;

    /// A displacement per step far below half an f32 ULP of the position still accumulates.
    #[test]
    fn slow_drift_below_the_position_resolution_accumulates() {
        let sizes = Sizes {
            particles: 1,
            ..Default::default()
        };
        let mut state = State {
            buf: Buffers::zeroed(&sizes),
            view: CellView::default(),
        };
        let b = &mut state.buf;
        b.control.dt = 1e-5;
        b.dispatch.end = 1;
        // ULP of 0.2 is 1.5e-8; each step moves 1e-9.
        b.particles[0] = Particle {
            pos: [0.2, 0.2],
            vel: [1e-4, -1e-4],
            rho: 1000.0,
            mass: 1.0,
            ..Default::default()
        };
        b.params.materials[0].rho0 = 1000.0;
        for _ in 0..10_000 {
            drift(&mut state);
        }
        let ps = &state.buf.particles;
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
