//! SPH kernel, equation of state and grid helpers: the CPU twin of `shaders/common.wgsl` and
//! `shaders/neighbours.wgsl`.
//!
//! Same f32 arithmetic in the same order as the WGSL functions, so both backends agree to
//! rounding.

use crate::state::{MaterialParams, Params};

/// Cubic B-spline of the paper's Eq. (3), 2D, support 2h.
#[inline]
pub fn kernel_w(r: f32, h: f32, norm: f32) -> f32 {
    let s = r / h;
    if s < 1.0 {
        return norm * (1.0 - 1.5 * s * s + 0.75 * s * s * s);
    }
    if s < 2.0 {
        let t = 2.0 - s;
        return norm * 0.25 * t * t * t;
    }
    0.0
}

/// dW/dr of the cubic B-spline.
#[inline]
pub fn kernel_dw(r: f32, h: f32, norm: f32) -> f32 {
    let s = r / h;
    if s < 1.0 {
        return norm / h * (-3.0 * s + 2.25 * s * s);
    }
    if s < 2.0 {
        let t = 2.0 - s;
        return norm / h * (-0.75 * t * t);
    }
    0.0
}

/// Dot product in the order WGSL's `dot` is twinned with.
#[inline]
pub fn dot(a: [f32; 2], b: [f32; 2]) -> f32 {
    a[0] * b[0] + a[1] * b[1]
}

/// 2D normalisation of the cubic B-spline, 10 / (7 pi h^2).
pub fn kernel_norm(h: f32) -> f32 {
    10.0 / (7.0 * std::f32::consts::PI * h * h)
}

/// Tait equation of state, gamma = 7.
#[inline]
pub fn eos_pressure(rho: f32, m: &MaterialParams) -> f32 {
    let x = rho / m.rho0;
    let x2 = x * x;
    let x4 = x2 * x2;
    m.stiffness * (x4 * x2 * x - 1.0)
}

/// Inverse Tait equation: the density at pressure `p`.
#[inline]
pub fn eos_density(p: f32, m: &MaterialParams) -> f32 {
    m.rho0 * (p / m.stiffness + 1.0).max(1e-6).powf(1.0 / 7.0)
}

/// Cell coordinates of a position, clamped to the grid.
#[inline]
pub fn cell_coords(pos: [f32; 2], params: &Params) -> [i32; 2] {
    let mut c = [0i32; 2];
    for k in 0..2 {
        let f = (pos[k] - params.grid_origin[k]) * params.inv_cell_size;
        let hi = params.grid_dim[k] as f32 - 1.0;
        c[k] = f.floor().clamp(0.0, hi) as i32;
    }
    c
}

/// Linear cell index.
#[inline]
pub fn cell_id(c: [i32; 2], params: &Params) -> u32 {
    c[1] as u32 * params.grid_dim[0] + c[0] as u32
}

/// Visits the particles of the 3x3 cell block around `pos`, rows bottom to top, cells left to
/// right, particles in id order: the loop order of every WGSL neighbour loop.
#[inline]
pub fn for_neighbours(
    pos: [f32; 2],
    params: &Params,
    cell_start: &[u32],
    cell_count: &[u32],
    sorted: &[u32],
    mut f: impl FnMut(usize),
) {
    let c = cell_coords(pos, params);
    let nx = params.grid_dim[0] as i32;
    let ny = params.grid_dim[1] as i32;
    for dy in -1..=1 {
        let cy = c[1] + dy;
        if cy < 0 || cy >= ny {
            continue;
        }
        for dx in -1..=1 {
            let cx = c[0] + dx;
            if cx < 0 || cx >= nx {
                continue;
            }
            let cell = cell_id([cx, cy], params) as usize;
            let start = cell_start[cell] as usize;
            let end = start + cell_count[cell] as usize;
            for &j in &sorted[start..end] {
                f(j as usize);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_integrates_to_one() {
        let h = 0.013f32;
        let norm = kernel_norm(h);
        let dx = h / 40.0;
        let mut sum = 0.0f64;
        let n = (2.0 * h / dx) as i32 + 2;
        for i in -n..=n {
            for j in -n..=n {
                let r = ((i as f32 * dx).powi(2) + (j as f32 * dx).powi(2)).sqrt();
                sum += kernel_w(r, h, norm) as f64 * (dx * dx) as f64;
            }
        }
        assert!((sum - 1.0).abs() < 1e-3, "integral {sum}");
    }

    #[test]
    fn gradient_matches_finite_difference() {
        let h = 1.0f32;
        let norm = kernel_norm(h);
        for k in 1..40 {
            let r = k as f32 * 0.05;
            let e = 1e-3;
            let fd = (kernel_w(r + e, h, norm) - kernel_w(r - e, h, norm)) / (2.0 * e);
            assert!((fd - kernel_dw(r, h, norm)).abs() < 2e-3, "r {r}");
        }
    }
}
