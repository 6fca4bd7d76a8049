//! Derives the uniform [`Params`] block (grid, kernel, the material table) from a [`Scene`].

use crate::buffers::Sizes;
use crate::case::{ConductivityLaw, Scene};
use crate::kernel::{CELL_REACH, kernel_norm, kernel_w, lattice_sum};
use crate::state::{
    AIR, Head, MAX_MATERIALS, MAX_THIN_WALLS, MaterialParams, Params, WATER, WORKGROUP,
};

/// Grid cells and parameters for a scene: cells of 2h / `CELL_REACH` over the domain.
pub fn params_for(scene: &Scene) -> Params {
    let cell = 2.0 * scene.h / CELL_REACH as f64;
    let nx = (((scene.domain.max[0] - scene.domain.min[0]) / cell).ceil() as u32).max(1);
    let ny = (((scene.domain.max[1] - scene.domain.min[1]) / cell).ceil() as u32).max(1);
    let n = scene.particles.len() as u32;
    let h = scene.h as f32;
    let norm = kernel_norm(h, scene.kernel.id());
    let w_dx = kernel_w(scene.dx as f32, h, norm, scene.kernel.id());
    // Unused entries, and the soil fields of fluids, get harmless values so no kernel divides
    // by zero.
    let placeholder = MaterialParams {
        rho0: 1000.0,
        c0: 10.0,
        stiffness: 1000.0 * 10.0 * 10.0 / 7.0,
        bulk: 1.0,
        shear: 1.0,
        resistivity: 1.0,
        ..Default::default()
    };
    let mut materials = [placeholder; MAX_MATERIALS];
    // Shifting's sound speed: the slowest fluid's, the one set from the flow (a light fluid's is
    // raised only to match the water's stiffness), so both fluids shift alike.
    let shift_c0 = (scene.materials.iter())
        .filter(|m| m.soil.is_none() && scene.has_material(m.id))
        .map(|m| m.c0)
        .fold(f64::INFINITY, f64::min);
    let drag = scene.drag_reference();
    for m in &scene.materials {
        // The other fluid's rest density (fluids of one kind share theirs).
        let other = match m.phase {
            WATER => scene.first_of(AIR),
            AIR => scene.first_of(WATER),
            _ => None,
        };
        let mut mp = MaterialParams {
            rho0: m.rho0 as f32,
            c0: m.c0 as f32,
            stiffness: (m.rho0 * m.c0 * m.c0 / 7.0) as f32,
            alpha: m.alpha as f32,
            delta: m.delta as f32,
            damping: m.damping as f32,
            viscosity: m.viscosity as f32,
            shifting: if m.shifting > 0.0 && shift_c0.is_finite() {
                (m.shifting * shift_c0) as f32
            } else {
                0.0
            },
            inv_w_dx: 1.0 / w_dx,
            other_rho0: other.map_or(0.0, |o| o.rho0 as f32),
            other_viscosity: other.map_or(0.0, |o| o.viscosity as f32),
            ..placeholder
        };
        if let Some(reference) = &drag {
            mp.resistivity = reference.resistivity(m) as f32;
        }
        if let Some(s) = &m.soil {
            // Drag and buoyancy only where the drag passes run: `continuity` reads `drag_rate`
            // when the drag coefficient is set.
            if let (Some(seepage), Some(reference)) = (s.seepage, &drag) {
                mp.buoyancy = seepage.buoyancy(reference.rho_w) as f32;
                mp.solid = (1.0 - seepage.porosity) as f32;
                // The skeleton feels the pore water's stiffness through its share of the pore
                // pressure: its step and its artificial viscosity take the coupled speed
                // sqrt(c0^2 + K_w / (n rho0)) (at the skeleton's own c0 the layered column's
                // coarse sand oscillated at cfl 0.5 and settled at 0.4).
                if let Some(w) = scene.first_of(WATER) {
                    let n = seepage.porosity;
                    let k_w = w.rho0 * w.c0 * w.c0;
                    let extra = k_w / (n * m.rho0);
                    mp.c0 = (m.c0 * m.c0 + extra).sqrt() as f32;
                }
                if seepage.law == ConductivityLaw::KozenyCarman {
                    mp.kozeny_solid = (1.0 - seepage.porosity) as f32;
                }
            }
            mp.bulk = s.bulk as f32;
            mp.shear = s.shear as f32;
            mp.alpha_phi = s.alpha_phi() as f32;
            mp.alpha_psi = s.alpha_psi() as f32;
            mp.k_c = s.k_c() as f32;
            mp.art_stress = s.artificial_stress as f32;
            mp.rigid = if s.rigid { 1.0 } else { 0.0 };
        }
        materials[m.id as usize] = mp;
    }
    Params {
        grid_origin: [scene.domain.min[0] as f32, scene.domain.min[1] as f32],
        cell_size: cell as f32,
        inv_cell_size: (1.0 / cell) as f32,
        grid_dim: [nx, ny],
        n_particles: n,
        n_cells: nx * ny,
        gravity: [scene.gravity[0] as f32, scene.gravity[1] as f32],
        h,
        kernel_norm: norm,
        cfl: scene.run.cfl as f32,
        filter_interval: scene.run.filter_interval,
        n_partials: scene.moving_count().div_ceil(WORKGROUP as usize).max(1) as u32,
        kernel: scene.kernel.id(),
        materials,
        domain_max: [scene.domain.max[0] as f32, scene.domain.max[1] as f32],
        opaque_zero: 0,
        dt_limit: scene.dt_limit() as f32,
        open_sides: scene.open_sides(),
        n_heads: scene.heads.len() as u32,
        background_pressure: scene.background_pressure as f32,
        surface_tension: scene.surface_tension as f32,
        interface_repulsion: scene.interface_repulsion as f32,
        drag: drag.map_or(0.0, |d| d.coefficient as f32),
        wall_material: scene.wall_material(),
        n_thin_walls: scene.thin_walls().len() as u32,
        thin_reach: (scene.thin_walls().iter())
            .map(|w| 2.0 * scene.h + 0.5 * w.thickness + 1e-3 * scene.h)
            .fold(0.0, f64::max) as f32,
        _pad: [0; 3],
        thin_walls: thin_walls(scene),
    }
}

/// The centre lines of the scene's thin walls (a.x, a.y, b.x, b.y), each end moved out by
/// dx / 1000 along it (a tie breaker: see `Params::thin_walls`), as `kernel::sees` takes them.
pub fn thin_wall_lines(scene: &Scene) -> Vec<[f32; 4]> {
    (scene.thin_walls().iter())
        .map(|wall| {
            let (a, b) = (wall.from, wall.to);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let e = 1e-3 * scene.dx / len;
            let d = [(b[0] - a[0]) * e, (b[1] - a[1]) * e];
            [a[0] - d[0], a[1] - d[1], b[0] + d[0], b[1] + d[1]].map(|v| v as f32)
        })
        .collect()
}

fn thin_walls(scene: &Scene) -> [[f32; 4]; MAX_THIN_WALLS] {
    let mut out = [[0.0f32; 4]; MAX_THIN_WALLS];
    for (slot, line) in out.iter_mut().zip(thin_wall_lines(scene)) {
        *slot = line;
    }
    out
}

/// The scene's head zones as the `hold_heads` pass reads them, with their levels at `t` and
/// their rates from there.
pub fn head_levels(scene: &Scene, t: f64) -> Vec<Head> {
    let lattice_sum = lattice_sum(scene.dx as f32, scene.h as f32, scene.kernel.id());
    (scene.heads.iter())
        .map(|z| {
            let (level, rate) = z.level_at(t);
            Head {
                min: z.min.map(|v| v as f32),
                max: z.max.map(|v| v as f32),
                level: level as f32,
                rate: rate as f32,
                lattice_sum,
                phase: z.phase,
            }
        })
        .collect()
}

/// The element counts of a scene's buffers.
pub fn sizes_for(scene: &Scene, params: &Params) -> Sizes {
    Sizes {
        particles: scene.particles.len(),
        cells: params.n_cells as usize,
        partials: params.n_partials as usize,
        records: scene.records.iter().map(|set| set.kind).collect(),
        coupled: scene.drag(),
        capillary: scene.has_surface_tension(),
        heads: scene.heads.len(),
    }
}
