//! Helpers shared by the test files: GPU opening under SPH_REQUIRE_GPU, case loading with
//! overrides.

#![allow(dead_code)]

use sph3::gpu::GpuContext;

/// Opens a GPU context; without one, fails when SPH_REQUIRE_GPU=1, else skips (None).
pub fn gpu() -> Option<GpuContext> {
    // SAFETY: tests set this before any Vulkan loader thread exists; it only quiets warnings.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    match GpuContext::open() {
        Ok(ctx) => Some(ctx),
        Err(e) => {
            if std::env::var("SPH_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("SPH_REQUIRE_GPU=1 but {e}");
            }
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

/// Loads `cases/<name>.json`, applies `edit` to the JSON, and validates it.
pub fn case_with(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> sph3::Scene {
    let path = format!("{}/cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    edit(&mut v);
    sph3::parse_scene(&v.to_string(), &path).unwrap_or_else(|e| panic!("{e}"))
}

/// Deterministic pseudo-random numbers in [-1, 1).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }
}
