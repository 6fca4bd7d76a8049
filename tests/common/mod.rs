//! Helpers shared by the test files: GPU opening under SPH_REQUIRE_GPU, case loading with
//! overrides, loading a CPU state into the GPU backend.

#![allow(dead_code)]

use sph3::buffers::Buf;
use sph3::cpu::CpuBackend;
use sph3::gpu::{Adapter, GpuBackend};

/// The spatial hash's passes, in their order.
pub const HASH: [&str; 5] = [
    "clear_cells",
    "count_cells",
    "scan_cells",
    "scatter_cells",
    "sort_cells",
];

/// Sets a step of `dt` in a chunk of 1 s, hashes the particles, then runs the passes `then`
/// on the CPU path.
pub fn hash_then(cpu: &mut CpuBackend, dt: f32, then: &[&str]) {
    cpu.state.buf.control.target = 1.0;
    cpu.state.buf.control.dt = dt;
    for name in HASH.iter().chain(then) {
        cpu.run_pass(sph3::schedule::pass(name));
    }
}

/// Finds a GPU adapter; without one, fails when SPH_REQUIRE_GPU=1, else skips (None).
pub fn gpu() -> Option<Adapter> {
    // SAFETY: tests set this before any Vulkan loader thread exists; it only quiets warnings.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    match Adapter::find() {
        Ok(adapter) => Some(adapter),
        Err(e) => {
            if std::env::var("SPH_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("SPH_REQUIRE_GPU=1 but {e}");
            }
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

/// The CPU backend, and the GPU one where an adapter opens (with SPH_REQUIRE_GPU=1 it must).
pub fn backends() -> Vec<sph3::BackendChoice> {
    let mut out = vec![sph3::BackendChoice::Cpu];
    if gpu().is_some() {
        out.push(sph3::BackendChoice::Gpu);
    }
    out
}

/// Whether the GPU runs each validation case to its end: SPH_GPU_FULL=1 (a hardware GPU;
/// `benches/device.sh` sets it). Otherwise a validation runs to its end on the CPU path and
/// the GPU runs the case's first steps, compared there with the CPU path ([`gpu_window`]):
/// lavapipe runs the passes 10 to 30 times slower than the CPU path on CI's two cores.
pub fn gpu_full() -> bool {
    std::env::var("SPH_GPU_FULL").as_deref() == Ok("1")
}

/// The backends a validation case runs to its end on: the CPU path, and with SPH_GPU_FULL=1
/// the GPU (which must then open).
pub fn validation_backends() -> Vec<sph3::BackendChoice> {
    let mut out = vec![sph3::BackendChoice::Cpu];
    if gpu_full() {
        gpu().expect("SPH_GPU_FULL=1 needs a GPU adapter");
        out.push(sph3::BackendChoice::Gpu);
    }
    out
}

/// The largest differences of the GPU's moving particles from the CPU path's after the same
/// run.
#[derive(Debug, Clone, Copy)]
pub struct Agreement {
    pub steps: u64,
    /// Pa, m, m/s.
    pub pressure: f64,
    pub position: f64,
    pub velocity: f64,
    /// The particle of the largest pressure difference: its phase and CPU position.
    pub worst: (u32, [f32; 2]),
}

impl Agreement {
    /// Prints the differences and asserts each is within its bound (Pa, m, m/s).
    pub fn assert_within(&self, what: &str, pressure: f64, position: f64, velocity: f64) {
        eprintln!(
            "{what}: GPU against the CPU path after {} steps: pressure within {:.3e} Pa \
             (phase {} at {:?}), position {:.3e} m, velocity {:.3e} m/s",
            self.steps, self.pressure, self.worst.0, self.worst.1, self.position, self.velocity
        );
        assert!(
            self.pressure <= pressure && self.position <= position && self.velocity <= velocity,
            "{what}: the GPU is off the CPU path by {self:?}, bounds {pressure} Pa, {position} m, \
             {velocity} m/s"
        );
    }
}

/// Runs `scene` to `t` on the CPU path and on the GPU (None without an adapter, which
/// SPH_REQUIRE_GPU=1 makes a failure) and compares their particles.
pub fn gpu_window(scene: &sph3::Scene, t: f64) -> Option<Agreement> {
    gpu()?;
    let run = |backend| {
        let mut sim = sph3::Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(t)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        (sim.particles().unwrap(), sim.steps().unwrap())
    };
    let (cpu, steps) = run(sph3::BackendChoice::Cpu);
    let (gpu, _) = run(sph3::BackendChoice::Gpu);
    assert_eq!(cpu.len(), gpu.len());
    let mut a = Agreement {
        steps,
        pressure: 0.0,
        position: 0.0,
        velocity: 0.0,
        worst: (0, [0.0; 2]),
    };
    // The moving particles: a wall's state is rebuilt from them each step (a wall particle
    // whose only fluid neighbour sits at 2h, the support's edge, flips between that
    // neighbour's pressure and none as rounding moves it; its kernel gradient there is zero).
    let moving = cpu
        .iter()
        .zip(&gpu)
        .filter(|(c, _)| sph3::state::is_moving(c.phase()));
    for (c, g) in moving {
        let d = |u: [f32; 2], v: [f32; 2]| ((u[0] - v[0]) as f64).hypot((u[1] - v[1]) as f64);
        let dp = (c.p as f64 - g.p as f64).abs();
        if dp > a.pressure {
            (a.pressure, a.worst) = (dp, (c.phase(), c.pos));
        }
        a.position = a.position.max(d(c.pos, g.pos));
        a.velocity = a.velocity.max(d(c.vel, g.vel));
    }
    Some(a)
}

/// [`gpu_window`] to `t`, every difference within 1e-3 of the case's scales: a pressure
/// `p_scale` (Pa), the particle spacing and a speed `v_scale` (m/s). Rounding alone sets them
/// apart over a window, so a bound a thousand times tighter than the physics still holds.
pub fn assert_gpu_window(scene: &sph3::Scene, t: f64, what: &str, p_scale: f64, v_scale: f64) {
    if let Some(a) = gpu_window(scene, t) {
        let tol = 1e-3;
        a.assert_within(what, tol * p_scale, tol * scene.dx, tol * v_scale);
    }
}

/// Replaces the GPU backend's whole state with the CPU backend's, buffer by buffer (the same
/// layout); the per-pass ranges are the GPU's own, built from the same scene.
pub fn load_from(gpu: &GpuBackend, cpu: &CpuBackend) {
    for &buf in Buf::ALL {
        if buf != Buf::Dispatch {
            gpu.write(buf, cpu.state.buf.bytes(buf));
        }
    }
}

/// A fresh temporary output directory for a test run named by `tag`.
pub fn temp_out(tag: &str, backend: sph3::BackendChoice) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sph3-{tag}-{backend:?}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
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

/// Checks the appended raw blocks of a .vtu against its declared offsets and sizes, and that
/// every float in them is finite.
pub fn check_vtu(bytes: &[u8], n: usize) {
    let split = bytes.windows(2).position(|w| w == b">\n").unwrap();
    let start = bytes
        .windows(31)
        .position(|w| w == b"<AppendedData encoding=\"raw\">\n_")
        .unwrap()
        + 31;
    let header = String::from_utf8_lossy(&bytes[..start]);
    assert!(split < start);
    assert!(header.contains(&format!("NumberOfPoints=\"{n}\"")));
    // (offset, bytes per value x components, float?)
    let mut offsets: Vec<(usize, usize, bool)> = Vec::new();
    for part in header.split("<DataArray").skip(1) {
        let attr = |k: &str| {
            let i = part.find(&format!("{k}=\"")).unwrap() + k.len() + 2;
            part[i..].split('"').next().unwrap().to_string()
        };
        let ty = attr("type");
        let size = match ty.as_str() {
            "Float32" | "Int32" => 4,
            "UInt8" => 1,
            t => panic!("type {t}"),
        };
        let comps: usize = attr("NumberOfComponents").parse().unwrap();
        offsets.push((
            attr("offset").parse().unwrap(),
            size * comps,
            ty == "Float32",
        ));
    }
    assert_eq!(offsets.len(), 5 + 1 + 3, "fields + points + cells");
    for (off, width, float) in offsets {
        let at = start + off;
        let len = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        assert_eq!(len, width * n, "block at offset {off}");
        if float {
            for v in bytes[at + 4..at + 4 + len].chunks_exact(4) {
                let v = f32::from_le_bytes(v.try_into().unwrap());
                assert!(
                    v.is_finite(),
                    "non-finite value {v} in block at offset {off}"
                );
            }
        }
    }
}

/// The closed unit tank with free-slip walls.
pub fn closed_tank() -> serde_json::Value {
    serde_json::json!({
        "tank": { "min": [0.0, 0.0], "max": [1.0, 1.0] }, "open_top": false, "slip": "free"
    })
}

/// A closed unit tank of water (rho 1000, mu `mu`) at spacing `dx`, no gravity, holding the
/// Taylor-Green cell u = U (sin pi x cos pi y, -cos pi x sin pi y), an exact solution between
/// free-slip walls that decays as exp(-2 pi^2 nu t); the water shifts its particles with
/// coefficient `shifting`.
pub fn taylor_green(dx: f64, mu: f64, u: f32, shifting: f64) -> sph3::Scene {
    let json = serde_json::json!({
        "name": "taylor_green",
        "domain": { "min": [-0.1, -0.1], "max": [1.1, 1.1] },
        "particle_spacing": dx, "smoothing_ratio": 2.0, "kernel": "wendland_c2",
        "gravity": [0.0, 0.0], "background_pressure": 1000.0,
        "materials": { "water": {
            "kind": "water", "density": 1000.0, "viscosity": mu, "sound_speed": 10.0,
            "viscosity_alpha": 0.0, "delta": 0.1, "shifting": shifting
        } },
        "bodies": [
            { "material": "water", "rectangle": { "min": [0.0, 0.0], "max": [1.0, 1.0] } }
        ],
        "walls": [ closed_tank() ],
        "run": { "end_time": 1.0, "cfl": 0.25, "output_interval": 0.1 }
    });
    let mut scene = sph3::parse_scene(&json.to_string(), "taylor_green.json").unwrap();
    let pi = std::f32::consts::PI;
    for p in scene
        .particles
        .iter_mut()
        .filter(|p| p.phase() == sph3::state::WATER)
    {
        let [x, y] = p.pos;
        p.vel = [
            u * (pi * x).sin() * (pi * y).cos(),
            -u * (pi * x).cos() * (pi * y).sin(),
        ];
    }
    scene
}
