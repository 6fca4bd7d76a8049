//! CPU twin of `shaders/hash.wgsl`: cell of each particle, counts, scatter, canonical order.

use crate::kernel::{cell_coords, cell_id};
use crate::state::{Control, Params, Particle};

/// Zeroes the per-cell counts.
pub fn clear_cells(control: &Control, cell_count: &mut [u32]) {
    if control.done() {
        return;
    }
    cell_count.fill(0);
}

/// Computes each particle's cell and counts particles per cell.
pub fn count_cells(
    params: &Params,
    control: &Control,
    particles: &[Particle],
    particle_cell: &mut [u32],
    cell_count: &mut [u32],
) {
    if control.done() {
        return;
    }
    for (i, p) in particles.iter().enumerate() {
        let c = cell_id(cell_coords(p.pos, params), params);
        particle_cell[i] = c;
        cell_count[c as usize] += 1;
    }
}

/// Scatters particle ids into cell order; `cell_cursor` holds a copy of `cell_start` on entry.
pub fn scatter_cells(
    control: &Control,
    particle_cell: &[u32],
    cell_cursor: &mut [u32],
    sorted: &mut [u32],
) {
    if control.done() {
        return;
    }
    for (i, &c) in particle_cell.iter().enumerate() {
        let slot = &mut cell_cursor[c as usize];
        sorted[*slot as usize] = i as u32;
        *slot += 1;
    }
}

/// Sorts each cell's particle ids ascending (the GPU's scatter order is arbitrary).
pub fn sort_cells(control: &Control, cell_start: &[u32], cell_count: &[u32], sorted: &mut [u32]) {
    if control.done() {
        return;
    }
    for (&start, &count) in cell_start.iter().zip(cell_count) {
        if count > 1 {
            let start = start as usize;
            sorted[start..start + count as usize].sort_unstable();
        }
    }
}
