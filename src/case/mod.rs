//! Cases: the JSON format (`schema`), its validation, and the [`Scene`] built from it.
//!
//! Every bad value is a clear error naming its field: parsing reports the JSON path of a
//! malformed value, validation the field and the value it rejects.

mod build;
pub mod geometry;
mod load;
pub mod scene;
pub mod schema;
mod validate;

pub use load::{SetUp, load_scene, load_scene_with, parse_scene, parse_scene_with};
pub use scene::{Material, Observer, Quantity, RunControls, Scene, Seepage, SoilModel};
pub use schema::{ConductivityLaw, InitialStress, KernelKind, Leaving, MaterialKind, Rect, Slip};
