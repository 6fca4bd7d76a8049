// Neighbour cells, prepended (after common.wgsl) to the kernels that loop over neighbours.
// Rust twin: `kernel::for_neighbours`. Needs `cell_start`, `cell_count` and `pore` declared by
// the kernel.

// Cells are 2h / CELL_REACH wide, so the kernel support spans CELL_REACH cells each way.
const CELL_REACH: u32 = 2u;
const NEIGHBOUR_ROWS: u32 = 2u * CELL_REACH + 1u;

// Particle range [x, y) in `sorted` of the n-th row (n = 0..NEIGHBOUR_ROWS, bottom to top) of
// the cell block around cell c: the row's cells have consecutive ids, so their particles are
// one run of `sorted` (cells left to right, ids ascending in each). Empty outside the grid.
fn neighbour_row(c: vec2<i32>, n: u32) -> vec2<u32> {
    let reach = i32(CELL_REACH);
    let y = c.y + i32(n) - reach;
    let dim = vec2<i32>(params.grid_dim);
    if (y < 0 || y >= dim.y) {
        return vec2<u32>(0u, 0u);
    }
    let first = cell_id(vec2<i32>(max(c.x - reach, 0), y));
    let last = cell_id(vec2<i32>(min(c.x + reach, dim.x - 1), y));
    return vec2<u32>(cell_start[first], cell_start[last] + cell_count[last]);
}

// Constants of a neighbour loop: the squared support radius (2h)^2, the 0.01 h^2 that keeps
// 1 / r^2 finite, and 1 / h and norm / h for kernel_grad. Twin: `kernel::Support`.
struct Support {
    h: f32,
    support2: f32,
    eps: f32,
    inv_h: f32,
    norm_h: f32,
}

fn support() -> Support {
    let h = params.h;
    let inv_h = 1.0 / h;
    return Support(h, 4.0 * h * h, 0.01 * h * h, inv_h, params.kernel_norm * inv_h);
}

// The porosity n of particle j (`Pore`): the share of its volume its fluid fills; 1 outside
// the soil, for soil and walls, and in scenes without drag (where `pore` holds one record).
// Twin: `kernel::porosity`.
fn porosity(j: u32) -> f32 {
    if (params.drag > 0.0) {
        return pore[j].porosity;
    }
    return 1.0;
}

// The volume particle j fills, m / (n rho): in a soil's pores its fluid fills n of it.
fn layer_volume(j: u32, pj: Particle) -> f32 {
    return pj.mass / (porosity(j) * pj.rho);
}

// V_j W_ij of neighbour j at pi_pos: its volume (`layer_volume`) times the kernel, 0 past the
// support. Twin: `kernel::volume_weight`.
fn volume_weight(pi_pos: vec2<f32>, j: u32, pj: Particle, sup: Support) -> f32 {
    let r = pi_pos - pj.pos;
    let r2 = dot(r, r);
    if (r2 >= sup.support2) {
        return 0.0;
    }
    return layer_volume(j, pj) * kernel_w(sqrt(r2), sup.h, params.kernel_norm, params.kernel);
}

// Whether particles i and j interact across the thin walls: not where the segment between them
// crosses a wall's centre line; a wall's face particle only for the particles on its face's
// side, where the wall hides its site from them (or always, in the wall's own half: IN_WALL).
// Twin: `kernel::sees`.
fn sees(pos_i: vec2<f32>, tag_i: u32, pos_j: vec2<f32>, tag_j: u32) -> bool {
    for (var w = 0u; w < params.n_thin_walls; w++) {
        let seg = params.thin_walls[w];
        let a = seg.xy;
        let d = seg.zw - seg.xy;
        let ei = d.x * (pos_i.y - a.y) - d.y * (pos_i.x - a.x);
        let ej = d.x * (pos_j.y - a.y) - d.y * (pos_j.x - a.x);
        // The crossing x = i + t (j - i), t = ei / (ei - ej), within the wall, times ei - ej.
        var hidden = false;
        if (ei * ej < 0.0) {
            let de = ei - ej;
            let s = dot(pos_i - a, d) * de + ei * dot(pos_j - pos_i, d);
            let dd = dot(d, d) * de;
            hidden = s >= min(dd, 0.0) && s <= max(dd, 0.0);
        }
        let fi = face_of(tag_i, w);
        let fj = face_of(tag_j, w);
        if (fi == 0.0 && fj == 0.0) {
            if (hidden) {
                return false;
            }
            continue;
        }
        if (fi != 0.0 && fj != 0.0) {
            if (fi != fj) {
                return false;
            }
            continue;
        }
        // One face particle: the other on its side, and its site hidden from there (or in the
        // wall's own half).
        let f = fi + fj;
        let e_other = select(ei, ej, fi != 0.0);
        let tag_face = select(tag_j, tag_i, fi != 0.0);
        if (f * e_other <= 0.0 || (!hidden && (tag_face & IN_WALL) == 0u)) {
            return false;
        }
    }
    return true;
}

// Whether particle i must have its pairs tested by `sees`: a face particle, or one within
// params.thin_reach of a thin wall's centre line (farther, it sees every neighbour but the
// faces' particles). Twin: `kernel::near_thin_wall`.
fn near_thin_wall(pos: vec2<f32>, tag: u32) -> bool {
    if (((tag >> FACE_SHIFT) & FACE_MASK) != 0u) {
        return true;
    }
    let reach2 = params.thin_reach * params.thin_reach;
    for (var w = 0u; w < params.n_thin_walls; w++) {
        let seg = params.thin_walls[w];
        let a = seg.xy;
        let d = seg.zw - seg.xy;
        let r = pos - a;
        let s = clamp(dot(r, d) / dot(d, d), 0.0, 1.0);
        let off = vec2<f32>(r.x - s * d.x, r.y - s * d.y);
        if (dot(off, off) < reach2) {
            return true;
        }
    }
    return false;
}

// `sees` for a particle i `near_thin_wall` says is `near` (or not): the same answer, the pair
// test only where it can matter. Twin: `kernel::sees_from`.
fn sees_from(near: bool, pos_i: vec2<f32>, tag_i: u32, pos_j: vec2<f32>, tag_j: u32) -> bool {
    if (!near) {
        return ((tag_j >> FACE_SHIFT) & FACE_MASK) == 0u;
    }
    return sees(pos_i, tag_i, pos_j, tag_j);
}

// The face of thin wall w a tag's particle stands on: 1 its left face, -1 its right one, 0
// none. Twin: `kernel::face_of`.
fn face_of(tag: u32, w: u32) -> f32 {
    let code = (tag >> FACE_SHIFT) & FACE_MASK;
    if (code == 0u || (code - 1u) / 2u != w) {
        return 0.0;
    }
    return select(-1.0, 1.0, (code - 1u) % 2u == 0u);
}
