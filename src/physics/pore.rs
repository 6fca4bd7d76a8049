//! The pore state a scene starts from: each fluid particle's porosity from the soil around it,
//! as `pore_state` computes it, its mass n rho V so that it fills its lattice site's volume V
//! with n of its fluid, and the scene's initial `Pore` records.

use crate::kernel::{kernel_w, sees, thin_walls};
use crate::observe::Bins;
use crate::state::{Params, Particle, Pore, SOIL, is_fluid};

/// Scales every fluid particle's mass by its porosity and returns the pore records (n = 1 for
/// soil, walls and fluid outside the soil). Before it every particle fills its volume m / rho.
pub fn initial(particles: &mut [Particle], params: &Params) -> Vec<Pore> {
    let h = params.h;
    let position = |p: &Particle| [p.pos[0] as f64, p.pos[1] as f64];
    let bins = Bins::new(particles.iter().map(position), 2.0 * h as f64);
    let walls = thin_walls(params);
    let mut pores = vec![Pore::default(); particles.len()];
    for (i, pi) in particles.iter().enumerate() {
        if !is_fluid(pi.phase()) {
            continue;
        }
        let (mut own, mut cover, mut solid) = (0.0f32, 0.0f32, 0.0f32);
        let mut flux = [0.0f32; 2];
        for j in bins.around(position(pi)) {
            let pj = &particles[j];
            let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
            let r2 = r[0] * r[0] + r[1] * r[1];
            if r2 >= 4.0 * h * h || !sees(walls, pi.pos, pi.tag, pj.pos, pj.tag) {
                continue;
            }
            let w = pj.mass / pj.rho * kernel_w(r2.sqrt(), h, params.kernel_norm, params.kernel);
            if pj.phase() == pi.phase() {
                own += w;
            } else if pj.phase() == SOIL {
                let m = &params.materials[pj.material() as usize];
                let ws = w * (m.solid * pj.rho / m.rho0);
                cover += w;
                solid += ws;
                flux = [flux[0] + ws * pj.vel[0], flux[1] + ws * pj.vel[1]];
            }
        }
        let skeleton_vel = if solid > 0.0 {
            [flux[0] / solid, flux[1] / solid]
        } else {
            [0.0; 2]
        };
        pores[i] = Pore {
            skeleton_vel,
            porosity: 1.0 - solid / own.max(cover),
            own_volume: own,
        };
    }
    for (p, pore) in particles.iter_mut().zip(&pores) {
        p.mass *= pore.porosity;
    }
    pores
}
