//! The pass registry and the schedule of a step.
//!
//! One row per pass: its name (the WGSL entry point, and the name in profiles), its kernel
//! file, the particles or cells it runs over, the buffers it binds, its CPU twin, and when a
//! scene runs it. The GPU backend builds a pipeline per row, the CPU backend calls the twin,
//! profiles print the name; a scene runs only the rows whose condition it meets, in table order.

use crate::buffers::Buf::{self, *};
use crate::case::Scene;
use crate::cpu::{self, State};
use crate::state::{AIR, Dispatch, SOIL, WATER, WORKGROUP, is_wall};

/// What a pass runs over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Over {
    /// Every particle, walls included.
    All,
    /// The moving (non-wall) particles.
    Moving,
    /// The wall particles.
    Walls,
    /// The soil particles.
    Soil,
    /// The water and air particles.
    Fluid,
    /// Every grid cell.
    Cells,
    /// One workgroup (the second stage of a reduction).
    One,
    /// The cell counts, scanned level by level (`scan.wgsl`, several dispatches).
    ScanLevels,
}

/// One pass of the registry.
pub struct PassDef {
    /// WGSL entry point and profile name (the scan: the name of the whole multi-dispatch scan).
    pub name: &'static str,
    /// Kernel file stem in `shaders/`; the twin lives in `src/cpu/<shader>.rs`.
    pub shader: &'static str,
    pub over: Over,
    /// The buffers the entry point binds (besides its `dispatch` range).
    pub binds: &'static [Buf],
    /// The CPU twin.
    pub twin: fn(&mut State),
    /// Whether a scene runs the pass in its steps.
    pub when: fn(&Scene) -> bool,
}

impl std::fmt::Debug for PassDef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

impl PartialEq for PassDef {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

fn always(_: &Scene) -> bool {
    true
}
fn filtered(s: &Scene) -> bool {
    s.run.filter_interval > 0
}
fn fluid(s: &Scene) -> bool {
    s.has_phase(WATER) || s.has_phase(AIR)
}
fn soil(s: &Scene) -> bool {
    s.has_phase(SOIL)
}
fn drag(s: &Scene) -> bool {
    s.drag()
}
fn heads(s: &Scene) -> bool {
    s.heads.iter().any(|z| s.has_phase(z.phase))
}
fn capillary(s: &Scene) -> bool {
    s.has_surface_tension()
}
fn shifting(s: &Scene) -> bool {
    s.shifting()
}
fn walls_and_fluid(s: &Scene) -> bool {
    s.wall_count > 0 && fluid(s)
}
fn walls_and_soil(s: &Scene) -> bool {
    s.wall_count > 0 && soil(s)
}

/// The passes of a step, in order.
pub static STEP: &[PassDef] = &[
    PassDef {
        name: "clear_cells",
        shader: "hash",
        over: Over::Cells,
        binds: &[Control, CellCount],
        twin: cpu::hash::clear_cells,
        when: always,
    },
    PassDef {
        name: "count_cells",
        shader: "hash",
        over: Over::All,
        binds: &[Params, Control, Particles, ParticleCell, CellCount],
        twin: cpu::hash::count_cells,
        when: always,
    },
    PassDef {
        name: "scan_cells",
        shader: "scan",
        over: Over::ScanLevels,
        binds: &[CellCount, CellStart, CellCursor],
        twin: cpu::scan::scan_cells,
        when: always,
    },
    PassDef {
        name: "scatter_cells",
        shader: "hash",
        over: Over::All,
        binds: &[Control, ParticleCell, CellCursor, Sorted],
        twin: cpu::hash::scatter_cells,
        when: always,
    },
    PassDef {
        name: "sort_cells",
        shader: "hash",
        over: Over::Cells,
        binds: &[Control, CellCount, CellStart, Sorted],
        twin: cpu::hash::sort_cells,
        when: always,
    },
    PassDef {
        name: "normalize_density",
        shader: "density",
        over: Over::Moving,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, RhoScratch, Pore,
        ],
        twin: cpu::density::normalize_density,
        when: filtered,
    },
    PassDef {
        name: "commit_density",
        shader: "density",
        over: Over::Moving,
        binds: &[Params, Control, Particles, RhoScratch],
        twin: cpu::density::commit_density,
        when: filtered,
    },
    PassDef {
        name: "wall_state",
        shader: "walls",
        over: Over::Walls,
        binds: &[
            Params, Control, Particles, Rates, CellCount, CellStart, Sorted,
        ],
        twin: cpu::walls::wall_state,
        when: walls_and_fluid,
    },
    PassDef {
        name: "wall_stress",
        shader: "walls",
        over: Over::Walls,
        binds: &[
            Params, Control, Particles, Soil, CellCount, CellStart, Sorted, Pore,
        ],
        twin: cpu::walls::wall_stress,
        when: walls_and_soil,
    },
    PassDef {
        name: "momentum",
        shader: "momentum",
        over: Over::Fluid,
        binds: &[
            Params, Control, Particles, Rates, CellCount, CellStart, Sorted, Pore,
        ],
        twin: cpu::momentum::momentum,
        when: fluid,
    },
    PassDef {
        name: "soil_momentum",
        shader: "momentum",
        over: Over::Soil,
        binds: &[
            Params, Control, Particles, Rates, Soil, CellCount, CellStart, Sorted, Pore,
        ],
        twin: cpu::momentum::soil_momentum,
        when: soil,
    },
    PassDef {
        name: "colour_gradient",
        shader: "surface",
        over: Over::Fluid,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, ColourGrad, Pore,
        ],
        twin: cpu::surface::colour_gradient,
        when: capillary,
    },
    PassDef {
        name: "surface_tension",
        shader: "surface",
        over: Over::Fluid,
        binds: &[
            Params, Control, Particles, Rates, CellCount, CellStart, Sorted, ColourGrad, Pore,
        ],
        twin: cpu::surface::surface_tension,
        when: capillary,
    },
    PassDef {
        name: "dt_partial",
        shader: "timestep",
        over: Over::Moving,
        binds: &[Params, Particles, Rates, DtPartials],
        twin: cpu::timestep::dt_partial,
        when: always,
    },
    PassDef {
        name: "dt_final",
        shader: "timestep",
        over: Over::One,
        binds: &[Params, Control, DtPartials],
        twin: cpu::timestep::dt_final,
        when: always,
    },
    PassDef {
        name: "kick",
        shader: "integrate",
        over: Over::Moving,
        binds: &[Params, Control, Particles, Rates],
        twin: cpu::integrate::kick,
        when: always,
    },
    PassDef {
        name: "own_volume_sum",
        shader: "drag",
        over: Over::Moving,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, Pore,
        ],
        twin: cpu::drag::own_volume_sum,
        when: drag,
    },
    PassDef {
        name: "drag_coefficient",
        shader: "drag",
        over: Over::Moving,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, DragRate, Pore,
        ],
        twin: cpu::drag::drag_coefficient,
        when: drag,
    },
    PassDef {
        name: "drag",
        shader: "drag",
        over: Over::Moving,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, DragRate, DragDv, Pore,
        ],
        twin: cpu::drag::drag,
        when: drag,
    },
    PassDef {
        name: "commit_drag",
        shader: "drag",
        over: Over::Moving,
        binds: &[Params, Control, Particles, DragDv],
        twin: cpu::drag::commit_drag,
        when: drag,
    },
    PassDef {
        name: "pore_state",
        shader: "drag",
        over: Over::Fluid,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, Pore,
        ],
        twin: cpu::drag::pore_state,
        when: drag,
    },
    PassDef {
        name: "soil_stress",
        shader: "soil",
        over: Over::Soil,
        binds: &[
            Params, Control, Particles, Soil, CellCount, CellStart, Sorted,
        ],
        twin: cpu::soil::soil_stress,
        when: soil,
    },
    PassDef {
        name: "continuity",
        shader: "density",
        over: Over::Moving,
        binds: &[
            Params, Control, Particles, Rates, CellCount, CellStart, Sorted, DragRate, Pore,
        ],
        twin: cpu::density::continuity,
        when: always,
    },
    PassDef {
        name: "shift",
        shader: "shift",
        over: Over::Fluid,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, Carry, Pore,
        ],
        twin: cpu::shift::shift,
        when: shifting,
    },
    PassDef {
        name: "drift",
        shader: "integrate",
        over: Over::Moving,
        binds: &[Params, Control, Particles, Rates, Soil, Carry],
        twin: cpu::integrate::drift,
        when: always,
    },
    PassDef {
        name: "hold_heads",
        shader: "heads",
        over: Over::Fluid,
        binds: &[
            Params, Control, Particles, CellCount, CellStart, Sorted, Heads, Pore,
        ],
        twin: cpu::heads::hold_heads,
        when: heads,
    },
];

/// The passes of a health check, run at check intervals, not in the step.
pub static HEALTH: &[PassDef] = &[
    PassDef {
        name: "health_partial",
        shader: "health",
        over: Over::Moving,
        binds: &[Params, Particles, Soil, HealthPartials],
        twin: cpu::health::health_partial,
        when: always,
    },
    PassDef {
        name: "health_final",
        shader: "health",
        over: Over::One,
        binds: &[Params, Health, HealthPartials],
        twin: cpu::health::health_final,
        when: always,
    },
];

/// Every pass of the registry.
pub fn all() -> impl Iterator<Item = &'static PassDef> {
    STEP.iter().chain(HEALTH)
}

/// The pass of this name (for tests and benches; panics on an unknown name).
pub fn pass(name: &str) -> &'static PassDef {
    all()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no pass `{name}` in the registry"))
}

/// The passes of one step for `scene`, in order.
pub fn step_passes(scene: &Scene) -> Vec<&'static PassDef> {
    STEP.iter().filter(|p| (p.when)(scene)).collect()
}

/// Where each group of particles lies: walls first, then the moving particles material by
/// material, their phases in `state::GROUP_ORDER` (the soils, then the fluids), as the scene
/// stores them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Layout {
    pub particles: u32,
    pub walls: u32,
    /// End of the soil range, which starts after the walls; the fluids follow it.
    pub soil_end: u32,
    pub cells: u32,
}

impl Layout {
    /// The layout of a scene's particles over a grid of `cells`.
    pub fn of(scene: &Scene, cells: u32) -> Self {
        let walls = scene.wall_count as u32;
        let soil = (scene.particles.iter())
            .filter(|p| p.phase() == SOIL)
            .count() as u32;
        let layout = Layout {
            particles: scene.particles.len() as u32,
            walls,
            soil_end: walls + soil,
            cells,
        };
        debug_assert!(scene.particles.iter().enumerate().all(|(i, p)| {
            let i = i as u32;
            is_wall(p.phase()) == (i < walls)
                && (p.phase() == SOIL) == (walls <= i && i < walls + soil)
        }));
        layout
    }

    /// The range a pass over `over` covers.
    pub fn span(&self, over: Over) -> Dispatch {
        let (start, end) = match over {
            Over::All => (0, self.particles),
            Over::Moving => (self.walls, self.particles),
            Over::Walls => (0, self.walls),
            Over::Soil => (self.walls, self.soil_end),
            Over::Fluid => (self.soil_end, self.particles),
            Over::Cells | Over::ScanLevels => (0, self.cells),
            Over::One => (0, WORKGROUP),
        };
        Dispatch {
            start,
            end,
            _pad: [0; 2],
        }
    }

    /// Workgroups of a dispatch over `over`.
    pub fn workgroups(&self, over: Over) -> u32 {
        self.span(over).len().div_ceil(WORKGROUP)
    }
}
