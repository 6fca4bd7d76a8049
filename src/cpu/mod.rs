//! CPU reference backend: runs the registry's passes with the Rust twins of the WGSL kernels,
//! in the same order, with the same f32 arithmetic per pair, over buffers laid out as the
//! GPU's. The twins run in parallel over particles (rayon); the fluid neighbour sums run in
//! SIMD lanes (`lanes.rs`, AVX2 picked at run time by `simd.rs`), which add the same pair terms
//! in another order than the WGSL loops, so sums differ from the GPU's by rounding: the kernel
//! tests' tolerances are the contract.

pub mod density;
pub mod drag;
pub mod hash;
pub mod heads;
pub mod health;
pub mod integrate;
pub mod lanes;
pub mod momentum;
pub mod scan;
pub mod shift;
pub mod simd;
pub mod soil;
pub mod surface;
pub mod timestep;
pub mod walls;

use crate::backend::{
    Backend, REPORT_EVERY, Report, SavedBuffers, check_saved, checkpointed, step_limit,
};
use crate::buffers::{Buf, Buffers};
use crate::case::Scene;
use crate::error::{Error, Result};
use crate::params::{params_for, sizes_for};
use crate::profile::{PassTiming, Profile};
use crate::records::RecordSet;
use crate::schedule::{HEALTH, Layout, PassDef, step_passes};
use crate::snapshot::Snapshot;
use crate::state::{Head, Health, Particle};
use lanes::CellView;

/// What a twin reads and writes: the buffers as the GPU binds them (the range of the pass in
/// `buf.dispatch`), and the scratch the lane loops gather into.
#[derive(Clone)]
pub struct State {
    pub buf: Buffers,
    /// Cell-ordered copy of the particles for the lane loops, rebuilt by each pass that reads it.
    pub view: CellView,
}

/// The CPU backend.
#[derive(Clone)]
pub struct CpuBackend {
    pub state: State,
    pub layout: Layout,
    /// The last state that passed a health check.
    good: Snapshot,
    passes: Vec<&'static PassDef>,
    dt_bound: f64,
    /// Set while a profile is taken.
    profile: Option<Profile>,
}

impl CpuBackend {
    /// Builds the backend with the scene's initial particles.
    pub fn new(scene: &Scene) -> Self {
        let params = params_for(scene);
        let mut buf = Buffers::zeroed(&sizes_for(scene, &params));
        buf.params = params;
        buf.particles.copy_from_slice(&scene.particles);
        for set in &scene.records {
            buf.bytes_mut(set.kind.buffer())
                .copy_from_slice(set.bytes());
        }
        let good = Snapshot {
            particles: scene.particles.clone(),
            records: scene.records.clone(),
        };
        CpuBackend {
            layout: Layout::of(scene, params.n_cells),
            state: State {
                buf,
                view: CellView::default(),
            },
            good,
            passes: step_passes(scene),
            dt_bound: scene.rest_dt_bound(),
            profile: None,
        }
    }

    /// Runs one pass over its range.
    pub fn run_pass(&mut self, pass: &PassDef) {
        self.state.buf.dispatch = self.layout.span(pass.over);
        (pass.twin)(&mut self.state);
    }

    /// One full time step.
    pub fn step(&mut self) {
        for k in 0..self.passes.len() {
            let pass = self.passes[k];
            match self.profile.is_some() {
                false => self.run_pass(pass),
                true => {
                    let clock = std::time::Instant::now();
                    self.run_pass(pass);
                    let seconds = clock.elapsed().as_secs_f64();
                    self.profile.as_mut().expect("profiling").add(pass, seconds);
                }
            }
        }
    }
}

impl Backend for CpuBackend {
    fn kind(&self) -> &'static str {
        "cpu"
    }

    fn adapter(&self) -> String {
        format!("CPU reference ({} threads)", rayon::current_num_threads())
    }

    fn set_heads(&mut self, heads: &[Head]) {
        self.state.buf.heads[..heads.len()].copy_from_slice(heads);
    }

    fn advance(&mut self, duration: f64, report: Report) -> Result<()> {
        let control = &mut self.state.buf.control;
        control.elapsed = 0.0;
        control.dt = 0.0;
        control.target = duration as f32;
        let max_steps = step_limit(duration, self.dt_bound);
        // The steps run on a pool thread: a parallel pass started there costs a few
        // microseconds, one started from outside the pool several times that (the pool must
        // pick the job up and wake the caller), and a step has a dozen of them.
        rayon::scope(|_| {
            let mut taken = 0u64;
            let mut last = std::time::Instant::now();
            while !self.state.buf.control.done() {
                self.step();
                taken += 1;
                if last.elapsed().as_secs_f64() > REPORT_EVERY {
                    last = std::time::Instant::now();
                    let c = &self.state.buf.control;
                    report(c.elapsed as f64, c.step as u64);
                }
                if taken > max_steps {
                    return Err(Error::Unstable(format!(
                        "the time step collapsed: {taken} steps covered only {} of {duration} s",
                        self.state.buf.control.elapsed
                    )));
                }
            }
            Ok(())
        })
    }

    fn steps(&mut self) -> Result<u64> {
        Ok(self.state.buf.control.step as u64)
    }

    fn particles(&mut self) -> Result<Vec<Particle>> {
        Ok(self.state.buf.particles.clone())
    }

    fn health(&mut self) -> Result<Health> {
        for pass in HEALTH {
            self.run_pass(pass);
        }
        Ok(self.state.buf.health)
    }

    fn snapshot(&mut self) -> Result<Snapshot> {
        let buf = &self.state.buf;
        Ok(Snapshot {
            particles: buf.particles.clone(),
            records: (self.good.records.iter())
                .map(|set| RecordSet::from_bytes(set.kind, buf.bytes(set.kind.buffer())))
                .collect(),
        })
    }

    fn keep_good(&mut self) -> Result<()> {
        self.good = self.snapshot()?;
        Ok(())
    }

    fn last_good(&mut self) -> Result<Snapshot> {
        Ok(self.good.clone())
    }

    fn readback_bytes(&self) -> u64 {
        0
    }

    fn save_buffers(&mut self) -> Result<SavedBuffers> {
        let b = &self.state.buf;
        Ok(checkpointed()
            .map(|buf| (buf, b.bytes(buf).to_vec()))
            .collect())
    }

    fn restore_buffers(&mut self, saved: &[(Buf, Vec<u8>)]) -> Result<()> {
        check_saved(saved, |buf| self.state.buf.bytes(buf).len())?;
        for (buf, bytes) in saved {
            self.state.buf.bytes_mut(*buf).copy_from_slice(bytes);
        }
        Ok(())
    }

    fn start_profile(&mut self) -> String {
        self.profile = Some(Profile::default());
        format!(
            "wall time of each CPU twin, {} threads",
            rayon::current_num_threads()
        )
    }

    fn profile(&self) -> Vec<PassTiming> {
        self.profile
            .as_ref()
            .map(|p| p.timings().to_vec())
            .unwrap_or_default()
    }
}
