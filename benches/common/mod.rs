//! Helpers shared by the bench targets: case loading with JSON edits, the reference scales of
//! the water and soil cases and the tank's bulk pressure error.

#![allow(dead_code)]

use sph3::Scene;
use sph3::state::{Particle, is_wall};

/// Martin & Moyce column width (2.25 in), m.
pub const A: f64 = 0.05715;
/// Depth of the hydrostatic tank, m.
pub const H: f64 = 0.1;
pub const G: f64 = 9.81;
/// Height of the frictional column of the granular collapse (Bui et al. 2008), m.
pub const H0: f64 = 0.1;

/// Loads `cases/<name>.json`, applies `edit` to the JSON, and validates it.
pub fn case(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> Scene {
    let path = format!("{}/cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    edit(&mut v);
    sph3::parse_scene(&v.to_string(), &path).unwrap_or_else(|e| panic!("{e}"))
}

/// RMS of (p - rho0 g (H - y)) / (rho0 g H) over the tank's particles 2h clear of walls and
/// surface.
pub fn tank_bulk_error(scene: &Scene, ps: &[Particle]) -> f64 {
    let (rho_g_h, h2) = (1000.0 * G * H, 2.0 * scene.h);
    let errs: Vec<f64> = ps
        .iter()
        .filter(|p| !is_wall(p.phase()))
        .filter(|p| {
            let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
            x > h2 && x < 2.0 * H - h2 && y > h2 && y < H - h2
        })
        .map(|p| ((p.p as f64 - 1000.0 * G * (H - p.pos[1] as f64)) / rho_g_h).powi(2))
        .collect();
    (errs.iter().sum::<f64>() / errs.len() as f64).sqrt()
}
