//! GPU backend on wgpu: the registry's passes as pipelines over buffers shared with the WGSL
//! kernels, a whole batch of steps recorded into one command buffer, and read-backs only at
//! chunk ends (the 16-byte clock) and output times.

pub mod context;
mod encode;
mod profile;
pub mod resources;
pub mod shaders;

use wgpu::util::DeviceExt;

pub use context::{Adapter, GpuContext};

use crate::backend::{
    Backend, REPORT_EVERY, Report, SavedBuffers, check_saved, checkpointed, step_limit,
};
use crate::buffers::{Buf, Sizes};
use crate::case::Scene;
use crate::error::{Error, Result};
use crate::params::{params_for, sizes_for};
use crate::profile::PassTiming;
use crate::records::{RecordKind, RecordSet};
use crate::schedule::{self, Layout, PassDef, step_passes};
use crate::snapshot::Snapshot;
use crate::state::{Control, Head, Health, Params, Particle};
use resources::{DeviceBuffers, Kernel, Scan};

/// Most steps recorded into one command buffer.
const MAX_BATCH: u64 = 256;

/// The GPU backend.
pub struct GpuBackend {
    ctx: GpuContext,
    params: Params,
    sizes: Sizes,
    buffers: DeviceBuffers,
    /// The scene's record sets.
    records: Vec<RecordKind>,
    /// Copies of the particles and records at the last health check that passed.
    good: Vec<(Buf, wgpu::Buffer)>,
    /// Every registry pass, in `schedule::all()` order.
    kernels: Vec<Kernel>,
    scan: Scan,
    /// The scene's step passes and health passes, as indices into `kernels`.
    schedule: Vec<usize>,
    health_passes: Vec<usize>,
    step: u32,
    /// Upper bound of a step: the CFL limit at rest.
    dt_bound: f64,
    /// Mean step of the last chunk, to size the next batch.
    dt_mean: Option<f64>,
    /// Bytes read back so far.
    readback: std::cell::Cell<u64>,
    /// Set while a profile is taken.
    profiler: Option<profile::Profiler>,
}

/// Fails with the field to change when the scene does not fit the adapter's limits; else the
/// limits to open its device with.
pub fn check_limits(scene: &Scene, allowed: &wgpu::Limits, adapter: &str) -> Result<wgpu::Limits> {
    let params = params_for(scene);
    resources::required_limits(&sizes_for(scene, &params), allowed, adapter)
}

impl GpuBackend {
    /// Opens a device on `adapter` with the limits the scene needs, uploads the scene and
    /// builds every pass.
    pub fn new(scene: &Scene, adapter: Adapter) -> Result<Self> {
        let params = params_for(scene);
        let sizes = sizes_for(scene, &params);
        let limits = resources::required_limits(&sizes, &adapter.limits(), &adapter.name())?;
        let (_, host) = crate::memory::gpu_bytes(&sizes);
        let n = scene.particles.len() as u64;
        if let Some(why) =
            crate::memory::shortfall(host, "of host memory beside the GPU", scene.dx, n)
        {
            return Err(Error::Limits {
                field: "particle_spacing".into(),
                message: why,
            });
        }
        let ctx = GpuContext::open(adapter, limits)?;
        let device = &ctx.device;
        let buffers = resources::create_buffers(device, &sizes);
        let layout = Layout::of(scene, params.n_cells);
        let stride = ctx.limits.min_uniform_buffer_offset_alignment.max(16) as u64;
        let mut ranges = vec![0u8; stride as usize * schedule::all().count()];
        for (k, def) in schedule::all().enumerate() {
            let span = layout.span(def.over);
            let at = k * stride as usize;
            ranges[at..at + 16].copy_from_slice(bytemuck::bytes_of(&span));
        }
        let ranges = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("dispatch"),
            contents: &ranges,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let kernels = resources::kernels(device, &buffers, &ranges, stride, &layout)?;
        let scan = resources::scan(device, &buffers, params.n_cells)?;
        let index = |def: &PassDef| {
            kernels
                .iter()
                .position(|k| k.def == def)
                .expect("every pass is built")
        };
        let schedule = step_passes(scene).into_iter().map(index).collect();
        let health_passes = schedule::HEALTH.iter().map(index).collect();
        let records: Vec<RecordKind> = scene.records.iter().map(|set| set.kind).collect();
        let kept = std::iter::once(Buf::Particles).chain(records.iter().map(|k| k.buffer()));
        let good = kept
            .map(|buf| {
                let copy = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("last good"),
                    size: buffers[&buf].size(),
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                (buf, copy)
            })
            .collect();
        let gpu = GpuBackend {
            params,
            sizes,
            buffers,
            records,
            good,
            kernels,
            scan,
            schedule,
            health_passes,
            step: 0,
            dt_bound: scene.rest_dt_bound(),
            dt_mean: None,
            readback: Default::default(),
            profiler: None,
            ctx,
        };
        gpu.write(Buf::Params, bytemuck::bytes_of(&params));
        gpu.write(Buf::Particles, bytemuck::cast_slice(&scene.particles));
        for set in &scene.records {
            gpu.write(set.kind.buffer(), set.bytes());
        }
        gpu.keep_copies();
        gpu.ctx.check()?;
        Ok(gpu)
    }

    /// The device context.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// Uniform parameters in use.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The element counts of the buffers.
    pub fn sizes(&self) -> &Sizes {
        &self.sizes
    }

    /// Overwrites a buffer from its start (`Buf::Params` also replaces the parameters in use).
    pub fn write(&self, buf: Buf, bytes: &[u8]) {
        self.ctx.queue.write_buffer(&self.buffers[&buf], 0, bytes);
    }

    /// Reads a whole buffer back as `T`s.
    pub fn read<T: bytemuck::Pod>(&self, buf: Buf) -> Result<Vec<T>> {
        let buffer = &self.buffers[&buf];
        let bytes = self.ctx.read_buffer(buffer, buffer.size())?;
        self.readback.set(self.readback.get() + bytes.len() as u64);
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// Reads the control block.
    pub fn control(&self) -> Result<Control> {
        Ok(self.read::<Control>(Buf::Control)?[0])
    }

    /// Runs one pass and waits for it (kernel tests).
    pub fn run_pass(&self, pass: &PassDef) -> Result<()> {
        let k = self
            .kernels
            .iter()
            .position(|k| k.def == pass)
            .expect("every pass is built");
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.encode(&mut enc, &[k]);
        self.ctx.queue.submit([enc.finish()]);
        self.ctx.wait()?;
        self.ctx.check()
    }

    fn submit_steps(&mut self, steps: u64) -> Result<()> {
        if self.profiler.is_some() {
            return self.submit_steps_profiled(steps);
        }
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        for _ in 0..steps {
            self.encode(&mut enc, &self.schedule);
        }
        self.ctx.queue.submit([enc.finish()]);
        Ok(())
    }

    /// Copies the particles and records to their last-good copies, on the device.
    fn keep_copies(&self) {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        for (buf, copy) in &self.good {
            let from = &self.buffers[buf];
            enc.copy_buffer_to_buffer(from, 0, copy, 0, from.size());
        }
        self.ctx.queue.submit([enc.finish()]);
    }

    /// The particles and record sets, from their buffers or their last-good copies.
    fn read_state(&self, good: bool) -> Result<Snapshot> {
        let read = |buf: Buf| -> Result<Vec<u8>> {
            let buffer = match good {
                true => &self.good.iter().find(|(b, _)| *b == buf).expect("kept").1,
                false => &self.buffers[&buf],
            };
            let bytes = self.ctx.read_buffer(buffer, buffer.size())?;
            self.readback.set(self.readback.get() + bytes.len() as u64);
            Ok(bytes)
        };
        let records = self
            .records
            .iter()
            .map(|&kind| read(kind.buffer()).map(|bytes| RecordSet::from_bytes(kind, &bytes)));
        Ok(Snapshot {
            particles: bytemuck::pod_collect_to_vec(&read(Buf::Particles)?),
            records: records.collect::<Result<_>>()?,
        })
    }
}

impl Backend for GpuBackend {
    fn kind(&self) -> &'static str {
        "gpu"
    }

    fn adapter(&self) -> String {
        self.ctx.adapter_name()
    }

    fn software(&self) -> bool {
        self.ctx.is_software()
    }

    fn set_heads(&mut self, heads: &[Head]) {
        self.write(Buf::Heads, bytemuck::cast_slice(heads));
    }

    fn advance(&mut self, duration: f64, report: Report) -> Result<()> {
        let start = Control {
            elapsed: 0.0,
            dt: 0.0,
            target: duration as f32,
            step: self.step,
        };
        self.write(Buf::Control, bytemuck::bytes_of(&start));
        // The first batch cannot overshoot: no step is longer than the CFL limit at rest.
        let mut estimate = match self.dt_mean {
            Some(dt) => (duration / dt * 1.02).ceil() as u64 + 1,
            None => (duration / self.dt_bound).ceil() as u64,
        };
        let max_steps = step_limit(duration, self.dt_bound);
        let mut last = std::time::Instant::now();
        loop {
            let mut left = estimate.max(1);
            while left > 0 {
                let batch = left.min(MAX_BATCH);
                self.submit_steps(batch)?;
                left -= batch;
                // A long chunk reads its clock (16 bytes) to report, at most every few seconds.
                if left > 0 && last.elapsed().as_secs_f64() > REPORT_EVERY {
                    last = std::time::Instant::now();
                    let c = self.control()?;
                    report(c.elapsed as f64, c.step as u64);
                }
            }
            let c = self.control()?;
            let taken = (c.step - start.step) as u64;
            if c.done() {
                self.step = c.step;
                // An advance of one (clamped) step says nothing of the step size: one much
                // shorter than a step (the piece of a head schedule up to a breakpoint) would
                // set the next estimate to billions of steps.
                if taken > 1 {
                    self.dt_mean = Some(duration / taken as f64);
                }
                return Ok(());
            }
            if taken > max_steps {
                return Err(Error::Unstable(format!(
                    "the time step collapsed: {taken} steps covered only {} of {duration} s",
                    c.elapsed
                )));
            }
            let mean = if taken > 0 {
                c.elapsed as f64 / taken as f64
            } else {
                self.dt_bound
            };
            estimate = (((c.target - c.elapsed) as f64 / mean) * 1.02).ceil() as u64 + 1;
        }
    }

    fn steps(&mut self) -> Result<u64> {
        Ok(self.step as u64)
    }

    fn particles(&mut self) -> Result<Vec<Particle>> {
        self.read::<Particle>(Buf::Particles)
    }

    fn health(&mut self) -> Result<Health> {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.encode(&mut enc, &self.health_passes);
        self.ctx.queue.submit([enc.finish()]);
        Ok(self.read::<Health>(Buf::Health)?[0])
    }

    fn snapshot(&mut self) -> Result<Snapshot> {
        self.read_state(false)
    }

    fn keep_good(&mut self) -> Result<()> {
        self.keep_copies();
        Ok(())
    }

    fn last_good(&mut self) -> Result<Snapshot> {
        self.read_state(true)
    }

    fn save_buffers(&mut self) -> Result<SavedBuffers> {
        (checkpointed())
            .map(|buf| Ok((buf, self.read::<u8>(buf)?)))
            .collect()
    }

    fn restore_buffers(&mut self, saved: &[(Buf, Vec<u8>)]) -> Result<()> {
        check_saved(saved, |buf| self.buffers[&buf].size() as usize)?;
        for (buf, bytes) in saved {
            self.write(*buf, bytes);
        }
        self.ctx.wait()?;
        self.ctx.check()?;
        // Each advance writes the control block from the host's count of steps.
        self.step = self.control()?.step;
        Ok(())
    }

    fn readback_bytes(&self) -> u64 {
        self.readback.get()
    }

    fn start_profile(&mut self) -> String {
        self.begin_profile()
    }

    fn profile(&self) -> Vec<PassTiming> {
        self.profiler
            .as_ref()
            .map(|p| p.profile.timings().to_vec())
            .unwrap_or_default()
    }
}
