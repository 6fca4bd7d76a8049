//! Throughput: moving particle-steps per second of the dam break (or, with `--soil`, the
//! granular collapse) at several sizes, on every backend this machine has.
//! `cargo bench --bench throughput [-- [--soil] SIZES...]`, sizes in moving particles (default
//! 10000 40000 160000).

mod common;

use std::time::Instant;

use common::{A, case};
use sph3::{BackendChoice, Simulation};

/// Dam break case at about `n` moving particles (spacing from the column area 2 a^2), or the
/// granular collapse (column area 0.2 x 0.1 m).
fn scene(n: usize, soil: bool) -> sph3::Scene {
    if soil {
        let dx = (0.02 / n as f64).sqrt();
        return case("granular_collapse", |v| {
            v["particle_spacing"] = serde_json::json!(dx)
        });
    }
    let dx = (2.0 * A * A / n as f64).sqrt();
    case("dam_break", |v| {
        v["particle_spacing"] = serde_json::json!(dx)
    })
}

fn measure(n: usize, soil: bool, backend: BackendChoice) -> Option<(usize, u64, f64, String)> {
    let scene = scene(n, soil);
    let moving = scene.moving_count();
    // About 100 steps at rest's CFL limit (the run steps a little more as the column moves).
    let stretch = 100.0 * scene.rest_dt_bound();
    let mut sim = match Simulation::new(scene, backend) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("skipping {backend:?}: {e}");
            return None;
        }
    };
    // Warm up (pipelines, caches), then time a fixed stretch of simulated time.
    sim.advance_to(0.2 * stretch).unwrap();
    let s0 = sim.steps().unwrap();
    let t0 = Instant::now();
    sim.advance_to(1.2 * stretch).unwrap();
    let steps = sim.steps().unwrap() - s0;
    let wall = t0.elapsed().as_secs_f64();
    Some((moving, steps, wall, sim.adapter()))
}

fn main() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: single-threaded here; only quiets the Vulkan loader.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    let soil = std::env::args().any(|a| a == "--soil");
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![10_000, 40_000, 160_000]
    } else {
        sizes
    };
    println!("| backend | adapter | moving particles | steps | wall s | M particle-steps/s |");
    println!("|---|---|---|---|---|---|");
    for backend in [BackendChoice::Gpu, BackendChoice::Cpu] {
        for &n in &sizes {
            if let Some((moving, steps, wall, adapter)) = measure(n, soil, backend) {
                let kind = if backend == BackendChoice::Gpu {
                    "gpu"
                } else {
                    "cpu"
                };
                println!(
                    "| {kind} | {adapter} | {moving} | {steps} | {wall:.2} | {:.2} |",
                    moving as f64 * steps as f64 / wall / 1e6
                );
            }
        }
    }
}
