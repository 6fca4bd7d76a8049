//! The JSON case format as written (serde): `docs/case-format.md` describes every field.
//! Nothing here is checked beyond its JSON type; `validate` checks the values.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::state;

pub use super::bodies::BodySpec;
pub use super::controls::{Leaving, RunSpec};
pub use super::heads::{HeadSpec, LevelSpec};
pub use super::materials::{ConductivityLaw, InitialStress, MaterialKind, MaterialSpec};
pub use super::observers::{ObserverKind, ObserverSpec};
pub use super::walls::{Slip, WallSpec};

/// A case file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub domain: Rect,
    pub particle_spacing: f64,
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    #[serde(default)]
    pub kernel: KernelKind,
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
    pub materials: BTreeMap<String, MaterialSpec>,
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Regions whose water is held at a piezometric level.
    #[serde(default)]
    pub heads: Vec<HeadSpec>,
    /// Background pressure p_b of the fluids' equation of state, Pa (default 0): keeps the
    /// pressure positive at a water-air interface in a closed domain.
    pub background_pressure: Option<f64>,
    /// Repulsion epsilon between water and air particles (default 0): an extra pair pressure
    /// epsilon (|p_i| + |p_j|) across the interface that keeps the two fluids' particles apart.
    pub interface_repulsion: Option<f64>,
    /// Surface tension of fluid interfaces, one entry per pair of materials.
    #[serde(default)]
    pub surface_tension: Vec<SurfaceTensionSpec>,
    pub run: RunSpec,
    #[serde(default)]
    pub observers: Vec<ObserverSpec>,
}

fn default_smoothing_ratio() -> f64 {
    1.3
}
fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}

/// The surface tension coefficient of the interface between two fluid materials.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceTensionSpec {
    /// The two materials (their names).
    pub between: [String; 2],
    /// Coefficient sigma, N/m.
    pub coefficient: f64,
}

/// A circle: centre and radius, m.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    pub center: [f64; 2],
    pub radius: f64,
}

/// Axis-aligned rectangle.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

/// Smoothing kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// The paper's cubic B-spline (Eq. 3).
    #[default]
    CubicSpline,
    /// Wendland C2: free of the pairing instability, suited to h / dx of 1.5..2.
    WendlandC2,
}

impl KernelKind {
    /// Id in the GPU parameter block.
    pub fn id(self) -> u32 {
        match self {
            KernelKind::CubicSpline => state::KERNEL_CUBIC_SPLINE,
            KernelKind::WendlandC2 => state::KERNEL_WENDLAND_C2,
        }
    }
}
