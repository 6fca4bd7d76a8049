//! The interface both backends (GPU and CPU reference) offer the driver.

use crate::buffers::Buf;
use crate::error::{Error, Result};
use crate::profile::PassTiming;
use crate::snapshot::Snapshot;
use crate::state::{Head, Health, Particle};

/// Most steps an advance of `duration` may take before the step is deemed collapsed: a thousand
/// times the count at the rest CFL limit `dt_bound`.
pub fn step_limit(duration: f64, dt_bound: f64) -> u64 {
    1000 * ((duration / dt_bound).ceil() as u64 + 1)
}

/// Seconds between progress reports inside an advance.
pub const REPORT_EVERY: f64 = 2.0;

/// What an advance reports while it runs: simulated seconds covered so far of this advance,
/// and steps taken since the start of the run.
pub type Report<'a> = &'a mut (dyn FnMut(f64, u64) + Send);

/// Buffers saved for a checkpoint: each with its bytes.
pub type SavedBuffers = Vec<(Buf, Vec<u8>)>;

/// The buffers a checkpoint holds: every one that carries state from one advance to the next,
/// scratch included so that a resumed run repeats the uninterrupted one bit for bit. The
/// parameters come from the scene; the pass ranges and the head levels are written before each
/// use.
pub fn checkpointed() -> impl Iterator<Item = Buf> {
    (Buf::ALL.iter().copied()).filter(|b| !matches!(b, Buf::Params | Buf::Dispatch | Buf::Heads))
}

/// A simulation backend holding the particle state.
pub trait Backend {
    /// `gpu` or `cpu`.
    fn kind(&self) -> &'static str;
    /// Name of the device that runs the kernels.
    fn adapter(&self) -> String;
    /// Whether that device is a software GPU (a rasteriser on the CPU such as lavapipe).
    fn software(&self) -> bool {
        false
    }
    /// Advances simulated time by `duration` seconds, stepping under the CFL limit and landing
    /// exactly on the end of the interval; calls `report` every `REPORT_EVERY` seconds of wall
    /// time while it runs.
    fn advance(&mut self, duration: f64, report: Report) -> Result<()>;
    /// The head zones' levels for the advances from now on (the `heads` buffer).
    fn set_heads(&mut self, heads: &[Head]);
    /// Steps taken since the start (a small read-back on the GPU).
    fn steps(&mut self) -> Result<u64>;
    /// A copy of all particles, walls included (a read-back on the GPU).
    fn particles(&mut self) -> Result<Vec<Particle>>;
    /// A copy of the particles and the scene's record sets (a read-back on the GPU).
    fn snapshot(&mut self) -> Result<Snapshot>;
    /// Energy, top speed and the first bad particle, reduced on the device (16 bytes read).
    fn health(&mut self) -> Result<Health>;
    /// Keeps a copy of the current state as the last good one (a device-side copy).
    fn keep_good(&mut self) -> Result<()>;
    /// The state last kept by `keep_good` (the initial state before any).
    fn last_good(&mut self) -> Result<Snapshot>;
    /// Bytes read back from the device so far (0 on the CPU path).
    fn readback_bytes(&self) -> u64;
    /// The bytes of every [`checkpointed`] buffer (a read-back on the GPU).
    fn save_buffers(&mut self) -> Result<SavedBuffers>;
    /// Writes buffers saved by `save_buffers` of the same scene back.
    fn restore_buffers(&mut self, saved: &[(Buf, Vec<u8>)]) -> Result<()>;
    /// Times every pass of the steps from now on; returns how they are timed.
    fn start_profile(&mut self) -> String;
    /// Count and time of each pass since `start_profile` (empty without it).
    fn profile(&self) -> Vec<PassTiming>;
}

/// Checks that `saved` holds a buffer of `len(buf)` bytes for each checkpointed buffer.
pub fn check_saved(saved: &[(Buf, Vec<u8>)], len: impl Fn(Buf) -> usize) -> Result<()> {
    for buf in checkpointed() {
        let Some((_, bytes)) = saved.iter().find(|(b, _)| *b == buf) else {
            return Err(Error::Checkpoint(format!(
                "it holds no `{}` buffer",
                buf.name()
            )));
        };
        if bytes.len() != len(buf) {
            return Err(Error::Checkpoint(format!(
                "its `{}` buffer holds {} bytes, the scene's {}",
                buf.name(),
                bytes.len(),
                len(buf)
            )));
        }
    }
    Ok(())
}
