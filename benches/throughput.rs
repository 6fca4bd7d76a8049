//! Throughput: moving particle-steps per second of the dam break (or, with `--soil`, the
//! granular collapse) at several sizes, on every backend this machine has, with the device
//! memory each size takes per particle.
//!
//! `cargo bench --bench throughput [-- [--soil] [--gpu-only] [--profile] [--software-cap N]
//! SIZES...]`, sizes in moving particles (default 10000 40000 160000). `--profile` adds each
//! pass's share of a second, profiled stretch; `--software-cap N` skips sizes above N when the
//! GPU is a software one (lavapipe), for scripts that run on either (benches/device.sh).

mod common;

use std::time::Instant;

use common::{A, case};
use sph3::{BackendChoice, Scene, Simulation, memory, profile};

/// Dam break case at about `n` moving particles (spacing from the column area 2 a^2), or the
/// granular collapse (column area 0.2 x 0.1 m).
fn scene(n: usize, soil: bool) -> Scene {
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

struct Measured {
    moving: usize,
    particles: usize,
    steps: u64,
    wall: f64,
    adapter: String,
    /// Device bytes per particle (walls included) on the GPU path.
    device_bytes: f64,
    profile: Option<String>,
}

fn measure(n: usize, soil: bool, backend: BackendChoice, profiled: bool) -> Option<Measured> {
    let scene = scene(n, soil);
    let moving = scene.moving_count();
    let particles = scene.particles.len();
    let device_bytes = memory::needs(&scene).device as f64 / particles as f64;
    // About 100 steps at rest's CFL limit (the run steps a little more as the column moves).
    let stretch = 100.0 * scene.rest_dt_bound();
    let mut sim = match Simulation::new(scene, backend) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("skipping {backend:?} at {n}: {e}");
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
    // Profiling adds timestamp queries or timers: a stretch of its own, after the timed one.
    let profile = profiled.then(|| {
        let source = sim.start_profile();
        sim.advance_to(1.7 * stretch).unwrap();
        profile::table(&sim.profile(), &source)
    });
    Some(Measured {
        moving,
        particles,
        steps,
        wall,
        adapter: sim.adapter(),
        device_bytes,
        profile,
    })
}

/// Whether this machine's GPU is a software one (None: no GPU).
fn software_gpu(soil: bool) -> Option<bool> {
    Simulation::new(scene(1000, soil), BackendChoice::Gpu)
        .ok()
        .map(|s| s.software_gpu())
}

fn main() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: single-threaded here; only quiets the Vulkan loader.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let (soil, gpu_only, profiled) = (flag("--soil"), flag("--gpu-only"), flag("--profile"));
    let cap: Option<usize> = (args.iter().position(|a| a == "--software-cap")).map(|k| {
        args[k + 1]
            .parse()
            .expect("--software-cap N: a particle count")
    });
    let sizes: Vec<usize> = (args.iter().enumerate())
        .filter(|&(k, _)| k == 0 || args[k - 1] != "--software-cap")
        .filter_map(|(_, a)| a.parse().ok())
        .collect();
    let mut sizes = if sizes.is_empty() {
        vec![10_000, 40_000, 160_000]
    } else {
        sizes
    };
    if let Some(cap) = cap
        && software_gpu(soil) == Some(true)
    {
        let skipped: Vec<usize> = sizes.iter().copied().filter(|&n| n > cap).collect();
        if !skipped.is_empty() {
            eprintln!("software GPU: skipping sizes {skipped:?} (above {cap})");
        }
        sizes.retain(|&n| n <= cap);
    }
    let case = if soil {
        "granular collapse"
    } else {
        "dam break"
    };
    println!("\n{case}:\n");
    println!(
        "| backend | adapter | moving particles | steps | wall s | M particle-steps/s | device bytes/particle |"
    );
    println!("|---|---|---|---|---|---|---|");
    let backends: &[BackendChoice] = if gpu_only {
        &[BackendChoice::Gpu]
    } else {
        &[BackendChoice::Gpu, BackendChoice::Cpu]
    };
    let mut profiles = Vec::new();
    for &backend in backends {
        for &n in &sizes {
            let Some(m) = measure(n, soil, backend, profiled) else {
                continue;
            };
            let kind = if backend == BackendChoice::Gpu {
                "gpu"
            } else {
                "cpu"
            };
            println!(
                "| {kind} | {} | {} | {} | {:.2} | {:.2} | {:.0} |",
                m.adapter,
                m.moving,
                m.steps,
                m.wall,
                m.moving as f64 * m.steps as f64 / m.wall / 1e6,
                m.device_bytes,
            );
            if let Some(p) = m.profile {
                profiles.push(format!(
                    "{kind}, {} moving ({} with walls), {p}",
                    m.moving, m.particles
                ));
            }
        }
    }
    for p in profiles {
        println!("\n{p}");
    }
}
