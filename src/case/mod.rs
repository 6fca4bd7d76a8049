//! Cases: the JSON format and its checks, one module per part of a case (`materials`,
//! `bodies`, `walls`, `heads`, `observers`, `controls`: each holds the part's schema beside its
//! checks; `schema` the case file that gathers them), and the [`Scene`] built from it.
//!
//! Every bad value is a clear error naming its field: parsing reports the JSON path of a
//! malformed value, validation the field and the value it rejects.

mod bodies;
mod budget;
mod build;
mod checks;
mod controls;
pub mod geometry;
mod heads;
mod load;
mod materials;
mod observers;
pub mod scene;
pub mod schema;
mod walls;

pub use budget::{MAX_STEPS, StartStep};
pub use load::{SetUp, load_scene, load_scene_with, parse_scene, parse_scene_with};
pub use scene::{Material, Observer, Quantity, RunControls, Scene, Seepage, SoilModel};
pub use schema::{ConductivityLaw, InitialStress, KernelKind, Leaving, MaterialKind, Rect, Slip};
