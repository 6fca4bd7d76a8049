//! Reading a case: JSON parsed with the path of a malformed value (`bodies[1].rectangle:
//! missing field max`), then validated and built into a [`Scene`].

use std::path::Path;

use super::build;
use super::checks::{Check, fail};
use super::geometry::{Lattice, Taken};
use super::scene::Scene;
use super::schema::CaseFile;
use super::{bodies, controls, heads, materials, observers, walls};
use crate::error::{Error, Result};
use crate::memory;
use crate::records::RecordSet;
use crate::state::SOIL;

/// How far a scene's set-up has come: lattice sites tested so far, of `total`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SetUp {
    pub tested: u64,
    pub total: u64,
}

/// Reads and validates a case file.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene> {
    load_scene_with(path, &mut |_| {})
}

/// [`load_scene`], reporting the filling of the particles to `progress` (row by row).
pub fn load_scene_with(path: impl AsRef<Path>, progress: &mut dyn FnMut(SetUp)) -> Result<Scene> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_scene_with(&text, &path.display().to_string(), progress)
}

/// Parses and validates case JSON; `origin` names the source in error messages.
pub fn parse_scene(text: &str, origin: &str) -> Result<Scene> {
    parse_scene_with(text, origin, &mut |_| {})
}

/// [`parse_scene`], reporting the filling of the particles to `progress` (row by row).
pub fn parse_scene_with(
    text: &str,
    origin: &str,
    progress: &mut dyn FnMut(SetUp),
) -> Result<Scene> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let case: CaseFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        Error::Case {
            path: origin.to_string(),
            field: if field == "." { "(case)".into() } else { field },
            message: inner.to_string(),
        }
    })?;
    scene(case, progress).map_err(|(field, message)| Error::Case {
        path: origin.to_string(),
        field,
        message,
    })
}

/// Validates a parsed case, checks that its particles fit this machine's memory, and fills them.
fn scene(case: CaseFile, progress: &mut dyn FnMut(SetUp)) -> Check<Scene> {
    if case.name.trim().is_empty() {
        return fail("name", "must not be empty");
    }
    let (dx, h) = bodies::spacing(&case)?;
    let regions = bodies::body_regions(&case)?;
    let materials = materials::materials(&case, &regions)?;
    let walls = walls::wall_regions(&case, dx, h)?;
    let background_pressure = materials::background_pressure(&case)?;
    let surface_tension = materials::surface_tension(&case, &materials)?;
    let interface_repulsion = materials::interface_repulsion(&case)?;

    // The particle count from the shapes' areas (overlaps counted twice), before any filling.
    let lattice = Lattice::new(dx);
    let shapes = || walls.iter().map(|w| &w.0).chain(&regions);
    let particles = shapes().map(|r| r.area()).sum::<f64>() / (dx * dx);
    let soil = materials.iter().any(|m| m.phase == SOIL);
    let need = memory::build_bytes(
        particles as u64,
        soil,
        2 * Taken::bytes(&lattice, &case.domain),
    );
    if let Some(why) = memory::shortfall(need, "to set up", dx, particles as u64) {
        return fail("particle_spacing", why);
    }
    let total = shapes().map(|r| lattice.scanned(r)).sum();
    let mut tested = 0;
    let mut report = |rows: u64| {
        tested += rows;
        progress(SetUp { tested, total });
    };
    let built = build::particles(
        &case,
        dx,
        h,
        &walls,
        &regions,
        &materials,
        background_pressure,
        &mut report,
    )?;
    let run = controls::run_controls(&case.run)?;
    let observers = observers::observers(&case, &materials)?;
    let heads = heads::heads(&case, &materials)?;
    let mut scene = Scene {
        name: case.name,
        description: case.description,
        domain: case.domain,
        dx,
        h,
        kernel: case.kernel,
        gravity: case.gravity,
        materials,
        particles: built.particles,
        records: built.records,
        wall_count: built.wall_count,
        wall_regions: walls,
        heads,
        background_pressure,
        surface_tension,
        interface_repulsion,
        run,
        observers,
    };
    scene.steps_to(scene.run.end_time)?;
    // The pore fluid fills n of its sites' volume: its mass and the pore records.
    if scene.drag() {
        let params = crate::params::params_for(&scene);
        let pores = crate::physics::pore::initial(&mut scene.particles, &params);
        scene.records.push(RecordSet::of(&pores));
    }
    Ok(scene)
}
