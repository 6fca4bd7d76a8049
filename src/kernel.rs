//! SPH kernel, equation of state and grid helpers: the CPU twin of `shaders/common.wgsl` and
//! `shaders/neighbours.wgsl`.
//!
//! Same f32 arithmetic in the same order as the WGSL functions, so both backends agree to
//! rounding.

use crate::state::{
    FACE_MASK, FACE_SHIFT, IN_WALL, KERNEL_WENDLAND_C2, MaterialParams, Params, Particle, Pore,
};

/// Smoothing kernel W(r, h) in 2D, support 2h: the cubic B-spline of the paper's Eq. (3)
/// (`KERNEL_CUBIC_SPLINE`) or Wendland's C2 (`KERNEL_WENDLAND_C2`), which has no pairing
/// instability at h / dx up to 2. `norm` is [`kernel_norm`] of the same kind.
#[inline]
pub fn kernel_w(r: f32, h: f32, norm: f32, kind: u32) -> f32 {
    if r / h >= 2.0 {
        return 0.0;
    }
    if kind == KERNEL_WENDLAND_C2 {
        kernel_w_of::<true>(r, h, norm)
    } else {
        kernel_w_of::<false>(r, h, norm)
    }
}

/// (dW/dr) / r of [`kernel_w`], so grad W = r_vec * kernel_grad, from r and 1 / r, with
/// `inv_h` = 1 / h and `norm_h` = norm / h hoisted out of the neighbour loop (one division per
/// pair, the caller's 1 / r). Branch-free: both pieces are evaluated and selected, and the
/// clamped outer piece is zero past the support, so neighbour loops do not mispredict on it.
#[inline]
pub fn kernel_grad(r: f32, inv_r: f32, inv_h: f32, norm_h: f32, kind: u32) -> f32 {
    if kind == KERNEL_WENDLAND_C2 {
        kernel_grad_of::<true>(r, inv_r, inv_h, norm_h)
    } else {
        kernel_grad_of::<false>(r, inv_r, inv_h, norm_h)
    }
}

/// [`kernel_grad`] with the kernel kind fixed at compile time (Wendland C2 or the cubic
/// B-spline), for lane loops that must not branch on it.
#[inline(always)]
pub fn kernel_grad_of<const WENDLAND: bool>(r: f32, inv_r: f32, inv_h: f32, norm_h: f32) -> f32 {
    let s = r * inv_h;
    let dw = if WENDLAND {
        let t = (1.0 - 0.5 * s).max(0.0);
        norm_h * (-5.0 * s) * t * t * t
    } else {
        let t = (2.0 - s).max(0.0);
        let inner = norm_h * (-3.0 * s + 2.25 * s * s);
        let outer = norm_h * (-0.75 * t * t);
        if s < 1.0 { inner } else { outer }
    };
    dw * inv_r
}

/// [`kernel_w`] inside the support for a kernel known at compile time (`WENDLAND`: Wendland
/// C2, else the cubic B-spline), branch-free for lane loops (the caller masks r >= 2h).
#[inline(always)]
pub fn kernel_w_of<const WENDLAND: bool>(r: f32, h: f32, norm: f32) -> f32 {
    let s = r / h;
    if WENDLAND {
        let t = 1.0 - 0.5 * s;
        norm * t * t * t * t * (2.0 * s + 1.0)
    } else {
        let t = 2.0 - s;
        let inner = norm * (1.0 - 1.5 * s * s + 0.75 * s * s * s);
        let outer = norm * 0.25 * t * t * t;
        if s < 1.0 { inner } else { outer }
    }
}

/// Dot product in the order WGSL's `dot` is twinned with.
#[inline]
pub fn dot(a: [f32; 2], b: [f32; 2]) -> f32 {
    a[0] * b[0] + a[1] * b[1]
}

/// 2D normalisation of the cubic B-spline, 10 / (7 pi h^2).
pub fn kernel_norm(h: f32, kind: u32) -> f32 {
    let c = if kind == KERNEL_WENDLAND_C2 {
        7.0 / 4.0
    } else {
        10.0 / 7.0
    };
    c / (std::f32::consts::PI * h * h)
}

/// dx^2 sum_j W(r_ij) over a square lattice of spacing `dx` around one of its sites (itself
/// included): the kernel sum's value on the filled lattice, near but not exactly 1.
pub fn lattice_sum(dx: f32, h: f32, kind: u32) -> f32 {
    let norm = kernel_norm(h, kind);
    let reach = (2.0 * h / dx).ceil() as i32;
    let mut sum = 0.0f64;
    for a in -reach..=reach {
        for b in -reach..=reach {
            let r = dx * ((a * a + b * b) as f32).sqrt();
            sum += kernel_w(r, h, norm, kind) as f64;
        }
    }
    (sum * (dx * dx) as f64) as f32
}

/// Tait equation of state, gamma = 7, plus the background pressure `background`.
#[inline]
pub fn eos_pressure(rho: f32, m: &MaterialParams, background: f32) -> f32 {
    let x = rho / m.rho0;
    let x2 = x * x;
    let x4 = x2 * x2;
    m.stiffness * (x4 * x2 * x - 1.0) + background
}

/// d rho / d(g . r) of a fluid at rest between two particles of densities `rho_a` and `rho_b`:
/// rho / c^2 at their mean density, with c^2 = c0^2 (rho / rho0)^6 the Tait sound speed, i.e.
/// (rho0 / c0^2) x^-5, x = rho / rho0. The hydrostatic corrections of delta-SPH and of the
/// Eq. (5) filter use it so that they hold the Tait profile, not its linearisation. Written as
/// [`hydrostatic_coef`] / (rho_a + rho_b)^5: one division per pair.
#[inline]
pub fn hydrostatic_slope(rho_a: f32, rho_b: f32, m: &MaterialParams) -> f32 {
    hydrostatic_coef(m) / pow5(rho_a + rho_b)
}

/// The numerator of [`hydrostatic_slope`]: (rho0 / c0^2) (2 rho0)^5.
#[inline]
pub fn hydrostatic_coef(m: &MaterialParams) -> f32 {
    m.rho0 / (m.c0 * m.c0) * pow5(2.0 * m.rho0)
}

/// x^5, as WGSL's `pow5` computes it.
#[inline(always)]
pub fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2 * x
}

/// Inverse of [`eos_pressure`]: the density at pressure `p`.
#[inline]
pub fn eos_density(p: f32, m: &MaterialParams, background: f32) -> f32 {
    m.rho0
        * ((p - background) / m.stiffness + 1.0)
            .max(1e-6)
            .powf(1.0 / 7.0)
}

/// Cell coordinates of a position, clamped to the grid.
#[inline(always)]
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
#[inline(always)]
pub fn cell_id(c: [i32; 2], params: &Params) -> u32 {
    c[1] as u32 * params.grid_dim[0] + c[0] as u32
}

/// Constants of a neighbour loop (`neighbours.wgsl: support`): the squared support radius
/// (2h)^2, the 0.01 h^2 that keeps 1 / r^2 finite, and 1 / h and norm / h for [`kernel_grad`].
#[derive(Clone, Copy, Debug)]
pub struct Support {
    pub h: f32,
    pub support2: f32,
    pub eps: f32,
    pub inv_h: f32,
    pub norm_h: f32,
}

impl Support {
    /// The constants of `params`' kernel, as the WGSL computes them.
    #[inline]
    pub fn of(params: &Params) -> Self {
        let h = params.h;
        let inv_h = 1.0 / h;
        Support {
            h,
            support2: 4.0 * h * h,
            eps: 0.01 * h * h,
            inv_h,
            norm_h: params.kernel_norm * inv_h,
        }
    }
}

/// The porosity of particle `j` (`neighbours.wgsl: porosity`): its `Pore` record's in a scene
/// with drag, else 1.
#[inline(always)]
pub fn porosity(pore: &[Pore], j: usize, params: &Params) -> f32 {
    if params.drag > 0.0 {
        pore[j].porosity
    } else {
        1.0
    }
}

/// The volume a particle of porosity `n` fills, m / (n rho) (`neighbours.wgsl: layer_volume`).
#[inline(always)]
pub fn layer_volume(p: &Particle, n: f32) -> f32 {
    p.mass / (n * p.rho)
}

/// V_j W_ij of neighbour `pj`, of porosity `n_j`, at `pi_pos`: its volume (`layer_volume`)
/// times the kernel, 0 past the support (`neighbours.wgsl: volume_weight`).
#[inline(always)]
pub fn volume_weight(
    pi_pos: [f32; 2],
    pj: &Particle,
    n_j: f32,
    sup: &Support,
    params: &Params,
) -> f32 {
    let r = [pi_pos[0] - pj.pos[0], pi_pos[1] - pj.pos[1]];
    let r2 = dot(r, r);
    if r2 >= sup.support2 {
        return 0.0;
    }
    layer_volume(pj, n_j) * kernel_w(r2.sqrt(), sup.h, params.kernel_norm, params.kernel)
}

/// Whether particles i and j (positions and tags) interact across the scene's thin walls
/// (`walls`, from [`thin_walls`]): not when the segment between them crosses a wall's centre
/// line. A face particle of a wall stands in, on its face's side, for what the wall hides
/// there: the particles on that side see it where the wall hides its site from them (or
/// always, where it stands in the wall's own half: `state::IN_WALL`), and no other particle
/// sees it. So every site behind a face is seen from in front of it once: as what stands
/// there, or as the face. Symmetric in i and j. Twin of `neighbours.wgsl: sees`.
#[inline(always)]
pub fn sees(walls: &[[f32; 4]], pos_i: [f32; 2], tag_i: u32, pos_j: [f32; 2], tag_j: u32) -> bool {
    for (w, seg) in walls.iter().enumerate() {
        let a = [seg[0], seg[1]];
        let d = [seg[2] - seg[0], seg[3] - seg[1]];
        let ei = d[0] * (pos_i[1] - a[1]) - d[1] * (pos_i[0] - a[0]);
        let ej = d[0] * (pos_j[1] - a[1]) - d[1] * (pos_j[0] - a[0]);
        // The pair's segment crosses the line at x = i + t (j - i), t = ei / (ei - ej), within
        // the wall where 0 <= (x - a) . d <= d . d: times ei - ej (the sign of ei), without the
        // division.
        let mut hidden = false;
        if ei * ej < 0.0 {
            let de = ei - ej;
            let r = [pos_j[0] - pos_i[0], pos_j[1] - pos_i[1]];
            let s = dot([pos_i[0] - a[0], pos_i[1] - a[1]], d) * de + ei * dot(r, d);
            let (lo, hi) = if de > 0.0 {
                (0.0, dot(d, d) * de)
            } else {
                (dot(d, d) * de, 0.0)
            };
            hidden = s >= lo && s <= hi;
        }
        let (fi, fj) = (face_of(tag_i, w as u32), face_of(tag_j, w as u32));
        if fi == 0.0 && fj == 0.0 {
            if hidden {
                return false;
            }
            continue;
        }
        if fi != 0.0 && fj != 0.0 {
            if fi != fj {
                return false;
            }
            continue;
        }
        // One face particle: the other on its side, and its site hidden from there (or in the
        // wall's own half).
        let (f, e_other, tag_face) = if fi != 0.0 {
            (fi, ej, tag_i)
        } else {
            (fj, ei, tag_j)
        };
        if f * e_other <= 0.0 || (!hidden && tag_face & IN_WALL == 0) {
            return false;
        }
    }
    true
}

/// Whether particle i (position and tag) must have its pairs tested by [`sees`]: a face
/// particle, or one within `params.thin_reach` of a thin wall's centre line. Farther, the wall
/// hides none of its neighbours (their pairs' segments cannot reach the line) and it sees none
/// of the faces' particles (those on its side's face within 2h stand past the line, hidden
/// from nothing it can see through; those in the wall, farther than 2h), which [`sees_from`]
/// takes without the test. Twin of `neighbours.wgsl: near_thin_wall`.
#[inline(always)]
pub fn near_thin_wall(walls: &[[f32; 4]], reach: f32, pos: [f32; 2], tag: u32) -> bool {
    if (tag >> FACE_SHIFT) & FACE_MASK != 0 {
        return true;
    }
    walls.iter().any(|seg| {
        let a = [seg[0], seg[1]];
        let d = [seg[2] - seg[0], seg[3] - seg[1]];
        let r = [pos[0] - a[0], pos[1] - a[1]];
        let s = (dot(r, d) / dot(d, d)).clamp(0.0, 1.0);
        let off = [r[0] - s * d[0], r[1] - s * d[1]];
        dot(off, off) < reach * reach
    })
}

/// [`sees`] for a particle i [`near_thin_wall`] says is `near` (or not): the same answer, the
/// pair test only where it can matter.
#[inline(always)]
pub fn sees_from(
    near: bool,
    walls: &[[f32; 4]],
    pos_i: [f32; 2],
    tag_i: u32,
    pos_j: [f32; 2],
    tag_j: u32,
) -> bool {
    if near {
        sees(walls, pos_i, tag_i, pos_j, tag_j)
    } else {
        (tag_j >> FACE_SHIFT) & FACE_MASK == 0
    }
}

/// The face of thin wall `w` a tag's particle stands on: 1 its left face, -1 its right one, 0
/// none (`state::face_tag`).
#[inline(always)]
fn face_of(tag: u32, w: u32) -> f32 {
    let code = (tag >> FACE_SHIFT) & FACE_MASK;
    if code == 0 || (code - 1) / 2 != w {
        0.0
    } else if (code - 1).is_multiple_of(2) {
        1.0
    } else {
        -1.0
    }
}

/// The scene's thin walls, as [`sees`] takes them.
#[inline(always)]
pub fn thin_walls(params: &Params) -> &[[f32; 4]] {
    &params.thin_walls[..params.n_thin_walls as usize]
}

/// Cells are 2h / `CELL_REACH` wide, so the kernel support spans `CELL_REACH` cells each way.
pub const CELL_REACH: u32 = 2;

/// Visits the particles of the cell block around `pos`: rows bottom to top, each row's cells
/// (consecutive ids, so one run of `sorted`) left to right, particles in id order in each cell:
/// the loop order of every WGSL neighbour loop (`neighbours.wgsl: neighbour_row`).
#[inline(always)]
pub fn for_neighbours(
    pos: [f32; 2],
    params: &Params,
    cell_start: &[u32],
    cell_count: &[u32],
    sorted: &[u32],
    mut f: impl FnMut(usize),
) {
    let c = cell_coords(pos, params);
    for_neighbour_rows(
        c,
        params,
        cell_start,
        cell_count,
        #[inline(always)]
        |start, end| {
            for &j in &sorted[start..end] {
                f(j as usize);
            }
        },
    );
}

/// [`for_neighbours`] of particle `pi` among `particles`, less those it does not see across
/// the scene's thin walls ([`sees`]): the loop every gather twin runs.
#[inline(always)]
pub fn for_neighbours_of(
    pi: &Particle,
    particles: &[Particle],
    params: &Params,
    cell_start: &[u32],
    cell_count: &[u32],
    sorted: &[u32],
    mut f: impl FnMut(usize),
) {
    let walls = thin_walls(params);
    if walls.is_empty() {
        return for_neighbours(pi.pos, params, cell_start, cell_count, sorted, f);
    }
    let near = near_thin_wall(walls, params.thin_reach, pi.pos, pi.tag);
    for_neighbours(pi.pos, params, cell_start, cell_count, sorted, |j| {
        let pj = &particles[j];
        if sees_from(near, walls, pi.pos, pi.tag, pj.pos, pj.tag) {
            f(j)
        }
    });
}

/// The rows of the cell block around the cell with coordinates `c`, bottom to top: `f(start,
/// end)` with the row's slot range in `sorted` (`neighbours.wgsl: neighbour_row`).
#[inline(always)]
pub fn for_neighbour_rows(
    c: [i32; 2],
    params: &Params,
    cell_start: &[u32],
    cell_count: &[u32],
    mut f: impl FnMut(usize, usize),
) {
    let reach = CELL_REACH as i32;
    let nx = params.grid_dim[0] as i32;
    let ny = params.grid_dim[1] as i32;
    for y in c[1] - reach..=c[1] + reach {
        if y < 0 || y >= ny {
            continue;
        }
        let first = cell_id([(c[0] - reach).max(0), y], params) as usize;
        let last = cell_id([(c[0] + reach).min(nx - 1), y], params) as usize;
        let start = cell_start[first] as usize;
        let end = (cell_start[last] + cell_count[last]) as usize;
        f(start, end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::state::KERNEL_CUBIC_SPLINE;

    const KINDS: [u32; 2] = [KERNEL_CUBIC_SPLINE, KERNEL_WENDLAND_C2];

    #[test]
    fn kernel_integrates_to_one() {
        for kind in KINDS {
            integrates_to_one(kind);
        }
    }

    fn integrates_to_one(kind: u32) {
        let h = 0.013f32;
        let norm = kernel_norm(h, kind);
        let dx = h / 40.0;
        let mut sum = 0.0f64;
        let n = (2.0 * h / dx) as i32 + 2;
        for i in -n..=n {
            for j in -n..=n {
                let r = ((i as f32 * dx).powi(2) + (j as f32 * dx).powi(2)).sqrt();
                sum += kernel_w(r, h, norm, kind) as f64 * (dx * dx) as f64;
            }
        }
        assert!((sum - 1.0).abs() < 1e-3, "kernel {kind}: integral {sum}");
    }

    #[test]
    fn gradient_matches_finite_difference() {
        let h = 1.0f32;
        for kind in KINDS {
            let norm = kernel_norm(h, kind);
            for k in 1..40 {
                let r = k as f32 * 0.05;
                let e = 1e-3;
                let w = |r| kernel_w(r, h, norm, kind);
                let fd = (w(r + e) - w(r - e)) / (2.0 * e);
                let dw = kernel_grad(r, 1.0 / r, 1.0 / h, norm / h, kind) * r;
                assert!((fd - dw).abs() < 2e-3, "kernel {kind}, r {r}: {fd} vs {dw}");
            }
        }
    }
}
