//! CPU twin of `shaders/walls.wgsl`: wall pressure, density and velocity from the fluid, and
//! wall stress and velocity from the soil.

use super::{State, simd};
use crate::kernel::{
    Support, eos_density, for_neighbours_of, kernel_w, layer_volume, porosity, volume_weight,
};
use crate::state::{SOIL, WALL_NO_SLIP, WATER, is_fluid};

/// Extrapolates pressure (Adami et al. 2012), density and the laminar term's velocity (mirrored
/// on no-slip walls, reflected on free-slip ones) onto the wall particles, and writes each one's
/// unit normal into the fluid to its rate record.
pub fn wall_state(s: &mut State) {
    let b = &mut s.buf;
    if b.control.done() {
        return;
    }
    let (params, src) = (&b.params, &b.particles);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let Support { h, support2, .. } = Support::of(params);
    let walls = b.dispatch.range();
    let updates: Vec<(f32, f32, [f32; 2], [f32; 2])> = simd::par_map(
        walls.clone(),
        #[inline(always)]
        |i| {
            let pi = src[i];
            let mut sum_w = 0.0f32;
            let mut sum_pw = 0.0f32;
            let mut sum_rw = [0.0f32; 2];
            let mut sum_rho_r = [0.0f32; 2];
            let mut sum_vw = [0.0f32; 2];
            for_neighbours_of(&pi, src, params, cell_start, cell_count, sorted, |j| {
                let pj = src[j];
                if !is_fluid(pj.phase()) {
                    return;
                }
                let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                let r2 = r[0] * r[0] + r[1] * r[1];
                if r2 >= support2 {
                    return;
                }
                let w = kernel_w(r2.sqrt(), h, params.kernel_norm, params.kernel);
                sum_w += w;
                sum_pw += pj.p * w;
                for k in 0..2 {
                    sum_rw[k] += r[k] * w;
                    sum_rho_r[k] += pj.rho * w * r[k];
                    sum_vw[k] += pj.vel[k] * w;
                }
            });
            // The unit normal into the fluid: against the mean of x_w - x_j.
            let len = (sum_rw[0] * sum_rw[0] + sum_rw[1] * sum_rw[1]).sqrt();
            let normal = if len > 0.0 {
                [-sum_rw[0] / len, -sum_rw[1] / len]
            } else {
                [0.0; 2]
            };
            // The laminar term's wall velocity: -v_f (no-slip) or v_f - 2 (v_f . n) n
            // (free-slip), v_f the fluid's Shepard mean.
            let mut p = 0.0f32;
            let mut v = [0.0f32; 2];
            if sum_w > 0.0 {
                let g = params.gravity;
                p = ((sum_pw + (g[0] * sum_rho_r[0] + g[1] * sum_rho_r[1])) / sum_w).max(0.0);
                let vf = [sum_vw[0] / sum_w, sum_vw[1] / sum_w];
                v = if pi.phase() == WALL_NO_SLIP {
                    [-vf[0], -vf[1]]
                } else {
                    reflect_velocity(vf, normal)
                };
            }
            // The inverse equation of state (a power) in the parallel part.
            (
                p,
                eos_density(
                    p,
                    &params.materials[params.wall_material as usize],
                    params.background_pressure,
                ),
                v,
                normal,
            )
        },
    );
    let particles = b.particles[walls.clone()].iter_mut();
    for ((pi, rate), (p, rho, v, normal)) in particles.zip(&mut b.rates[walls]).zip(updates) {
        (pi.p, pi.rho, pi.vel, rate.acc) = (p, rho, v, normal);
    }
}

/// Reflection of a velocity across the plane of unit normal `n`: v - 2 (v . n) n.
fn reflect_velocity(v: [f32; 2], n: [f32; 2]) -> [f32; 2] {
    let vn = v[0] * n[0] + v[1] * n[1];
    [v[0] - 2.0 * vn * n[0], v[1] - 2.0 * vn * n[1]]
}

/// Reflection of a 2D stress (xx, yy, xy) across the plane of unit normal `n`: M sigma M,
/// M = I - 2 n n^T.
pub fn reflect_stress(s: [f32; 3], n: [f32; 2]) -> [f32; 3] {
    let t = [s[0] * n[0] + s[2] * n[1], s[2] * n[0] + s[1] * n[1]];
    let nn = n[0] * t[0] + n[1] * t[1];
    [
        s[0] - 4.0 * n[0] * t[0] + 4.0 * nn * n[0] * n[0],
        s[1] - 4.0 * n[1] * t[1] + 4.0 * nn * n[1] * n[1],
        s[2] - 2.0 * (n[0] * t[1] + n[1] * t[0]) + 4.0 * nn * n[0] * n[1],
    ]
}

/// Mirrors the soil's Shepard-mean stress and velocity onto wall particles: no-slip walls take
/// sigma_f and -v_f, free-slip walls their reflections across the wall plane (normal: the mean
/// of x_w - x_j), then the isotropic hydrostatic correction in the skeleton's effective weight
/// (its buoyant weight where water covers it).
pub fn wall_stress(s: &mut State) {
    let b = &mut s.buf;
    if b.control.done() {
        return;
    }
    let (params, particles, read, pore) = (&b.params, &b.particles, &b.soil, &b.pore);
    let (cell_start, cell_count, sorted) = (&b.cell_start, &b.cell_count, &b.sorted);
    let Support { h, support2, .. } = Support::of(params);
    let walls = b.dispatch.range();
    let updates: Vec<([f32; 4], [f32; 2])> = simd::par_map(
        walls.clone(),
        #[inline(always)]
        |i| {
            let pi = particles[i];
            let mut sum_w = 0.0f32;
            let mut sum_sw = [0.0f32; 4];
            let mut sum_rw = [0.0f32; 2];
            let mut sum_rho_r = [0.0f32; 2];
            let mut sum_rho_b_r = [0.0f32; 2];
            let mut sum_vw = [0.0f32; 2];
            let (mut water, mut own) = (0.0f32, 0.0f32);
            let sup = Support::of(params);
            for_neighbours_of(
                &pi,
                particles,
                params,
                cell_start,
                cell_count,
                sorted,
                |j| {
                    let pj = particles[j];
                    if pj.phase() == WATER {
                        water +=
                            volume_weight(pi.pos, &pj, porosity(pore, j, params), &sup, params);
                        return;
                    }
                    if pj.phase() != SOIL {
                        return;
                    }
                    let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
                    let r2 = r[0] * r[0] + r[1] * r[1];
                    if r2 >= support2 {
                        return;
                    }
                    let w = kernel_w(r2.sqrt(), h, params.kernel_norm, params.kernel);
                    sum_w += w;
                    for (sum, s) in sum_sw.iter_mut().zip(read[j].stress) {
                        *sum += s * w;
                    }
                    let buoyancy = params.materials[pj.material() as usize].buoyancy;
                    for k in 0..2 {
                        sum_rw[k] += r[k] * w;
                        sum_rho_r[k] += pj.rho * w * r[k];
                        sum_rho_b_r[k] += pj.rho * buoyancy * w * r[k];
                        sum_vw[k] += pj.vel[k] * w;
                    }
                    own += layer_volume(&pj, porosity(pore, j, params)) * w;
                },
            );
            let mut stress = [0.0f32; 4];
            let mut v = [0.0f32; 2];
            if sum_w > 0.0 {
                let g = params.gravity;
                let cover = (water / own).min(1.0);
                let rho_r = [
                    sum_rho_r[0] - cover * sum_rho_b_r[0],
                    sum_rho_r[1] - cover * sum_rho_b_r[1],
                ];
                let gr = (g[0] * rho_r[0] + g[1] * rho_r[1]) / sum_w;
                let mut sf = sum_sw.map(|s| s / sum_w);
                let vf = [sum_vw[0] / sum_w, sum_vw[1] / sum_w];
                if pi.phase() == WALL_NO_SLIP {
                    v = [-vf[0], -vf[1]];
                } else {
                    let len = (sum_rw[0] * sum_rw[0] + sum_rw[1] * sum_rw[1]).sqrt();
                    let n = if len > 0.0 {
                        [sum_rw[0] / len, sum_rw[1] / len]
                    } else {
                        [0.0; 2]
                    };
                    v = reflect_velocity(vf, n);
                    let m = reflect_stress([sf[0], sf[1], sf[2]], n);
                    sf = [m[0], m[1], m[2], sf[3]];
                }
                let iso = [gr, gr, 0.0, gr];
                for k in 0..4 {
                    stress[k] = sf[k] - iso[k];
                }
            }
            (stress, v)
        },
    );
    for (rec, (stress, v)) in b.soil[walls].iter_mut().zip(updates) {
        (rec.stress, rec.wall_vel) = (stress, v);
    }
}

#[cfg(test)]
mod tests {
    use super::reflect_stress;

    #[test]
    fn reflection_flips_the_shear_on_axis_planes_and_keeps_invariants() {
        let s = [-3.0f32, -5.0, 1.5];
        for n in [[0.0f32, -1.0], [1.0, 0.0]] {
            let m = reflect_stress(s, n);
            assert!((m[0] - s[0]).abs() < 1e-6 && (m[1] - s[1]).abs() < 1e-6);
            assert!((m[2] + s[2]).abs() < 1e-6, "{m:?}");
        }
        let n = [0.6f32, 0.8];
        let m = reflect_stress(s, n);
        assert!((m[0] + m[1] - s[0] - s[1]).abs() < 1e-5, "trace");
        let det = |s: [f32; 3]| s[0] * s[1] - s[2] * s[2];
        assert!((det(m) - det(s)).abs() < 1e-4, "determinant");
        // The traction M sigma M n on the plane is sigma's own normal traction, mirrored.
        let tn = |s: [f32; 3]| [s[0] * n[0] + s[2] * n[1], s[2] * n[0] + s[1] * n[1]];
        let (a, b) = (tn(s), tn(m));
        let normal = |t: [f32; 2]| t[0] * n[0] + t[1] * n[1];
        assert!((normal(a) - normal(b)).abs() < 1e-5);
    }
}
