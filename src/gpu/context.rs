//! Adapter selection (hardware GPUs before software ones such as lavapipe or WARP) and device
//! creation with the limits a scene needs; errors raised by wgpu are captured, not panicked on.

use std::sync::{Arc, Mutex};

use crate::error::{Error, Result};

/// A wgpu adapter, before a device is opened on it.
pub struct Adapter {
    adapter: wgpu::Adapter,
    pub info: wgpu::AdapterInfo,
}

fn rank(t: wgpu::DeviceType) -> u32 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

impl Adapter {
    /// The best adapter: hardware GPUs before software ones.
    pub fn find() -> Result<Self> {
        let backends = wgpu::Backends::PRIMARY;
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let mut adapters = pollster::block_on(instance.enumerate_adapters(backends));
        adapters.sort_by_key(|a| rank(a.get_info().device_type));
        let adapter = adapters.into_iter().next().ok_or_else(|| {
            Error::NoAdapter(
                "wgpu found no Vulkan, Metal or DirectX 12 adapter (for a software GPU on Linux \
                 install mesa-vulkan-drivers and libvulkan1; or run with --backend cpu)"
                    .into(),
            )
        })?;
        let info = adapter.get_info();
        Ok(Adapter { adapter, info })
    }

    /// True for a software rasteriser running on the CPU.
    pub fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// The adapter's limits: the most a device on it may ask for.
    pub fn limits(&self) -> wgpu::Limits {
        self.adapter.limits()
    }

    /// A short description for summaries: name and backend.
    pub fn name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }
}

/// An opened wgpu device with its queue and adapter description.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    /// The limits the device was opened with.
    pub limits: wgpu::Limits,
    pub features: wgpu::Features,
    errors: Arc<Mutex<Option<String>>>,
}

impl GpuContext {
    /// Opens a device with `limits` (within the adapter's) and, where the adapter has them,
    /// timestamp queries for profiles.
    pub fn open(adapter: Adapter, limits: wgpu::Limits) -> Result<Self> {
        let info = adapter.info.clone();
        let features = adapter.adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) =
            pollster::block_on(adapter.adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("sph3"),
                required_features: features,
                required_limits: limits.clone(),
                ..Default::default()
            }))
            .map_err(|e| Error::Gpu(format!("cannot open {}: {e}", info.name)))?;
        let errors: Arc<Mutex<Option<String>>> = Arc::default();
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let mut slot = sink.lock().unwrap();
            if slot.is_none() {
                *slot = Some(e.to_string());
            }
        }));
        Ok(GpuContext {
            device,
            queue,
            info,
            limits,
            features,
            errors,
        })
    }

    /// A short adapter description for summaries: name and backend.
    pub fn adapter_name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    /// True on a software rasteriser running on the CPU.
    pub fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// Fails with the first error wgpu reported since the last check.
    pub fn check(&self) -> Result<()> {
        match self.errors.lock().unwrap().take() {
            Some(e) => Err(Error::Gpu(e)),
            None => Ok(()),
        }
    }

    /// Blocks until the queue is idle.
    pub fn wait(&self) -> Result<()> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Gpu(e.to_string()))?;
        Ok(())
    }

    /// Copies `size` bytes of `buffer` back to the host.
    pub fn read_buffer(&self, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>> {
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
        self.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.wait()?;
        rx.recv()
            .map_err(|e| Error::Gpu(e.to_string()))?
            .map_err(|e| Error::Gpu(format!("map failed: {e}")))?;
        let bytes = staging
            .get_mapped_range(..)
            .map_err(|e| Error::Gpu(format!("map range: {e:?}")))?
            .to_vec();
        staging.unmap();
        self.check()?;
        Ok(bytes)
    }
}
