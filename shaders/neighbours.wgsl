// Neighbour cells, prepended (after common.wgsl) to the kernels that loop over neighbours.
// Rust twin: `kernel::for_neighbours`. Needs `cell_start` and `cell_count` bound by the kernel.

// Particle range [x, y) in `sorted` of the n-th cell (n = 0..9: rows bottom to top, cells left
// to right) of the 3x3 block around cell c; empty outside the grid.
fn neighbour_cell(c: vec2<i32>, n: u32) -> vec2<u32> {
    let cc = c + vec2<i32>(i32(n % 3u) - 1, i32(n / 3u) - 1);
    let dim = vec2<i32>(params.grid_dim);
    if (cc.x < 0 || cc.y < 0 || cc.x >= dim.x || cc.y >= dim.y) {
        return vec2<u32>(0u, 0u);
    }
    let cell = cell_id(cc);
    let start = cell_start[cell];
    return vec2<u32>(start, start + cell_count[cell]);
}
