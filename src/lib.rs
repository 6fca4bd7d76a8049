//! sph3: three-phase (soil-water-air) SPH after Sakai & Maeda (2008) on wgpu compute
//! shaders, with a CPU reference path that twins every kernel.
//!
//! Load a case ([`load_scene`], the JSON format of `docs/case-format.md`), build a
//! [`Simulation`] on a backend, advance it and read [`Snapshot`]s back; [`run::run_case`] does
//! all of that and writes frames, observables and a summary.
//!
//! ```
//! use sph3::{BackendChoice, Simulation};
//!
//! let scene = sph3::load_scene("cases/dam_break.json")?;
//! let mut sim = Simulation::new(scene, BackendChoice::Cpu)?;
//! sim.advance_to(0.002)?;
//! let state = sim.snapshot()?;
//! let water = sph3::observe::Select::Phase(sph3::state::WATER);
//! let front = sph3::observe::front(sim.scene(), &state.particles, water);
//! assert!(front > 0.05);
//! # Ok::<(), sph3::Error>(())
//! ```
//!
//! The modules hidden from these docs (the backends, the pass and buffer registries, the
//! kernels' twins) are public only for the project's own tests and benches; they are not a
//! stable interface.

#[doc(hidden)]
pub mod backend;
#[doc(hidden)]
pub mod buffers;
pub mod case;
pub mod checkpoint;
pub mod consolidation;
pub mod contour;
#[doc(hidden)]
pub mod cpu;
pub mod error;
#[doc(hidden)]
pub mod gpu;
#[doc(hidden)]
pub mod kernel;
pub mod laplace;
pub mod memory;
pub mod observe;
pub mod output;
#[doc(hidden)]
pub mod params;
#[doc(hidden)]
pub mod physics;
pub mod profile;
pub mod records;
pub mod reference;
pub mod run;
#[doc(hidden)]
pub mod schedule;
pub mod snapshot;
pub mod state;

pub use case::{Scene, load_scene, parse_scene};
pub use error::{Error, Result};
pub use snapshot::Snapshot;

use backend::Backend;

/// Which backend to run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackendChoice {
    /// A hardware GPU, else the CPU path (a software adapter is slower than the CPU path).
    Auto,
    /// Any wgpu adapter (hardware or software); an error when there is none.
    Gpu,
    /// The CPU reference path.
    Cpu,
}

/// A running simulation of a scene on one backend.
pub struct Simulation {
    scene: Scene,
    backend: Box<dyn Backend>,
    time: f64,
    /// How the backend was chosen, for the user.
    pub notice: String,
}

impl Simulation {
    /// Builds the simulation, opening a GPU adapter as `choice` asks. A scene whose backend
    /// would not fit this machine's memory is refused with the estimate.
    pub fn new(scene: Scene, choice: BackendChoice) -> Result<Self> {
        let cpu = |scene: &Scene| -> Result<Box<dyn Backend>> {
            let need = memory::cpu_bytes(&params::sizes_for(scene, &params::params_for(scene)));
            let n = scene.particles.len() as u64;
            match memory::shortfall(need, "on the CPU path", scene.dx, n) {
                Some(why) => Err(Error::Limits {
                    field: "particle_spacing".into(),
                    message: why,
                }),
                None => Ok(Box::new(cpu::CpuBackend::new(scene))),
            }
        };
        let (backend, notice): (Box<dyn Backend>, String) = match choice {
            BackendChoice::Cpu => (cpu(&scene)?, "backend: cpu (requested)".into()),
            BackendChoice::Gpu => {
                let b = gpu::GpuBackend::new(&scene, gpu::Adapter::find()?)?;
                let n = format!("backend: gpu on {} (requested)", b.adapter());
                (Box::new(b), n)
            }
            BackendChoice::Auto => match gpu::Adapter::find() {
                Ok(adapter) if !adapter.is_software() => {
                    let b = gpu::GpuBackend::new(&scene, adapter)?;
                    let n = format!("backend: gpu on {} (hardware GPU)", b.adapter());
                    (Box::new(b), n)
                }
                Ok(adapter) => (
                    cpu(&scene)?,
                    format!(
                        "backend: cpu (the only GPU adapter, {}, is a software one, slower than \
                         the CPU path; --backend gpu uses it)",
                        adapter.name()
                    ),
                ),
                Err(e) => (cpu(&scene)?, format!("backend: cpu ({e})")),
            },
        };
        Ok(Simulation {
            scene,
            backend,
            time: 0.0,
            notice,
        })
    }

    /// The scene being simulated.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated time, seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// `gpu` or `cpu`.
    pub fn backend_kind(&self) -> &'static str {
        self.backend.kind()
    }

    /// The device running the kernels.
    pub fn adapter(&self) -> String {
        self.backend.adapter()
    }

    /// Whether the kernels run on a software GPU (lavapipe and the like), where large runs take
    /// CPU time at GPU-path cost.
    pub fn software_gpu(&self) -> bool {
        self.backend.software()
    }

    /// Advances simulated time to `t` (no-op when already there).
    pub fn advance_to(&mut self, t: f64) -> Result<()> {
        self.advance_to_with(t, &mut |_, _| {})
    }

    /// [`Simulation::advance_to`], calling `report(time, steps)` with the simulated time and
    /// the steps taken every few seconds of wall time while it runs.
    pub fn advance_to_with(
        &mut self,
        t: f64,
        report: &mut (dyn FnMut(f64, u64) + Send),
    ) -> Result<()> {
        // One advance per linear piece of the head schedules, each started with its levels.
        while self.time < t {
            let start = self.time;
            let end = (self.scene.next_head_break(start)).map_or(t, |b| b.min(t));
            if !self.scene.heads.is_empty() {
                self.backend
                    .set_heads(&params::head_levels(&self.scene, start));
            }
            self.backend
                .advance(end - start, &mut |done, steps| report(start + done, steps))?;
            self.time = end;
        }
        Ok(())
    }

    /// The state a resumed run needs: the simulated time and every checkpointed buffer (a
    /// read-back on the GPU).
    pub fn save(&mut self) -> Result<(f64, backend::SavedBuffers)> {
        Ok((self.time, self.backend.save_buffers()?))
    }

    /// Takes up the state `save` gave, of a simulation of the same scene.
    pub fn restore(&mut self, time: f64, saved: &[(buffers::Buf, Vec<u8>)]) -> Result<()> {
        self.backend.restore_buffers(saved)?;
        self.time = time;
        Ok(())
    }

    /// Steps taken so far.
    pub fn steps(&mut self) -> Result<u64> {
        self.backend.steps()
    }

    /// All particles (walls first, as in the scene).
    pub fn particles(&mut self) -> Result<Vec<state::Particle>> {
        self.backend.particles()
    }

    /// All particles and the scene's per-phase record sets.
    pub fn snapshot(&mut self) -> Result<Snapshot> {
        self.backend.snapshot()
    }

    /// Energy, top speed and the first bad particle, reduced on the device (16 bytes read).
    pub fn health(&mut self) -> Result<state::Health> {
        self.backend.health()
    }

    /// Keeps the current state as the last good one (a copy on the device).
    pub fn keep_good(&mut self) -> Result<()> {
        self.backend.keep_good()
    }

    /// The state last kept by [`Simulation::keep_good`] (the initial state before any).
    pub fn last_good(&mut self) -> Result<Snapshot> {
        self.backend.last_good()
    }

    /// Bytes read back from the device so far (0 on the CPU path).
    pub fn readback_bytes(&self) -> u64 {
        self.backend.readback_bytes()
    }

    /// Times every pass from now on; returns how.
    pub fn start_profile(&mut self) -> String {
        self.backend.start_profile()
    }

    /// Count and time of each pass since [`Simulation::start_profile`].
    pub fn profile(&self) -> Vec<profile::PassTiming> {
        self.backend.profile()
    }
}
